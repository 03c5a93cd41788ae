"""The URDF against the published DH chain (as PyBullet computes it), and the closed-form IK's round trips."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import LOWER, UPPER, random_joints, rotation_angle_deg
from oracles import urdf_link_pose
from scipy.spatial.transform import Rotation

from ur10_catch.robot import kinematics
from ur10_catch.robot.bullet import URDF_PATH

# The UR10 CB3's published standard DH parameters, written out here, not imported.
DH_D = (0.1273, 0.0, 0.0, 0.163941, 0.1157, 0.0922)
DH_A = (0.0, -0.612, -0.5723, 0.0, 0.0, 0.0)
DH_ALPHA = (np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0)
JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
          "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")
# The UR10's joint speed limits: shoulder pan and lift 120 deg/s, elbow and wrists 180 deg/s.
VELOCITY_LIMITS = np.radians([120.0, 120.0, 180.0, 180.0, 180.0, 180.0])


def dh_forward(q) -> np.ndarray:
    """base_link -> tool0 by the standard DH product Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    T = np.eye(4)
    for theta, d, a, alpha in zip(q, DH_D, DH_A, DH_ALPHA):
        rz = np.eye(4)
        rz[:3, :3] = Rotation.from_euler("z", theta).as_matrix()
        tz = np.eye(4)
        tz[2, 3] = d
        tx = np.eye(4)
        tx[0, 3] = a
        rx = np.eye(4)
        rx[:3, :3] = Rotation.from_euler("x", alpha).as_matrix()
        T = T @ rz @ tz @ tx @ rx
    return T


def urdf_joints() -> dict:
    """The URDF's joints by name: {name: element}."""
    root = ET.parse(URDF_PATH).getroot()
    return {j.get("name"): j for j in root.findall("joint")}


def test_dh_reference_puts_the_flange_where_the_ur10_datasheet_does():
    # At q = 0 the UR arm lies stretched along -x: x = a2 + a3, y = -(d4 + d6), z = d1 - d5 (sanity check of
    # the test's own DH product before it is used as the reference).
    T = dh_forward(np.zeros(6))
    assert T[:3, 3] == pytest.approx([-0.612 - 0.5723, -0.163941 - 0.0922, 0.1273 - 0.1157], abs=1e-12)


def test_pybullet_forward_kinematics_matches_the_dh_chain(scene, rng):
    for q in random_joints(rng, 250):
        scene.set_joints(q)
        pose = urdf_link_pose(scene, "tool0")
        expected = dh_forward(q)
        got = Rotation.from_quat(pose.orientation).as_matrix()   # PyBullet's (x, y, z, w)
        assert np.linalg.norm(pose.position - expected[:3, 3]) < 1e-3, q
        assert rotation_angle_deg(got, expected[:3, :3]) < 0.1, q


def test_core_forward_kinematics_matches_the_dh_chain(rng):
    for q in random_joints(rng, 200):
        np.testing.assert_allclose(kinematics.forward(q), dh_forward(q), atol=1e-12)


def test_model_numbers_are_the_published_ones():
    m = kinematics.UR10
    assert (m.d1, 0.0, 0.0, m.d4, m.d5, m.d6) == DH_D
    assert (m.a2, m.a3) == DH_A[1:3]
    assert kinematics.JOINT_NAMES == JOINTS


def test_urdf_joint_position_limits():
    joints = urdf_joints()
    for name, low, high in zip(JOINTS, LOWER, UPPER):
        limit = joints[name].find("limit")
        assert joints[name].get("type") == "revolute"
        assert float(limit.get("lower")) == pytest.approx(low, abs=1e-8), name
        assert float(limit.get("upper")) == pytest.approx(high, abs=1e-8), name
    np.testing.assert_allclose(kinematics.UR10.lower, LOWER, atol=1e-8)
    np.testing.assert_allclose(kinematics.UR10.upper, UPPER, atol=1e-8)


def test_urdf_joint_velocity_limits():
    joints = urdf_joints()
    urdf = [float(joints[name].find("limit").get("velocity")) for name in JOINTS]
    np.testing.assert_allclose(urdf, VELOCITY_LIMITS, atol=1e-4)
    np.testing.assert_allclose(kinematics.UR10.max_velocity, VELOCITY_LIMITS, atol=1e-4)


def test_urdf_ends_in_tool0_fixed_to_wrist_3():
    tool = urdf_joints()["tool0_fixed_joint"]
    assert tool.get("type") == "fixed"
    assert tool.find("parent").get("link") == "wrist_3_link"
    assert tool.find("child").get("link") == "tool0"


def test_ik_round_trips_to_the_generating_joints(rng):
    for q in random_joints(rng, 300):
        T = kinematics.forward(q)
        solution = kinematics.nearest_solution(T, q)
        assert solution is not None, q
        np.testing.assert_allclose(solution, q, atol=1e-6)


def test_ik_is_exact_from_a_distant_reference(rng):
    for q, q_ref in zip(random_joints(rng, 300), random_joints(rng, 300)):
        T = dh_forward(q)
        solution = kinematics.nearest_solution(T, q_ref)
        assert solution is not None, q
        got = dh_forward(solution)
        assert np.linalg.norm(got[:3, 3] - T[:3, 3]) < 1e-4, q
        assert rotation_angle_deg(got[:3, :3], T[:3, :3]) < 0.01, q
        assert np.all(solution >= LOWER - 1e-9) and np.all(solution <= UPPER + 1e-9)


def l1_to_nearest_shift(q, q_ref) -> float:
    """The L1 joint distance from q_ref to the nearest in-limit 2 pi shift of each joint of q."""
    total = 0.0
    for j in range(6):
        shifts = q[j] + 2 * np.pi * np.arange(-3, 4)
        shifts = shifts[(shifts >= LOWER[j] - 1e-9) & (shifts <= UPPER[j] + 1e-9)]
        total += np.min(np.abs(shifts - q_ref[j]))
    return total


def test_ik_chooses_the_solution_nearest_the_reference(rng):
    # Nearest is checked by brute force over every 2 pi shift of every analytic solution, and against the
    # generating joints (a solution the IK did not produce).
    for q, q_ref in zip(random_joints(rng, 200), random_joints(rng, 200)):
        T = dh_forward(q)
        solution = kinematics.nearest_solution(T, q_ref)
        cost = np.sum(np.abs(solution - q_ref))
        brute = min(l1_to_nearest_shift(s, q_ref) for s in kinematics.inverse_all(T))
        assert cost == pytest.approx(brute, abs=1e-9)
        assert cost <= l1_to_nearest_shift(q, q_ref) + 1e-9


def test_ik_keeps_the_configuration_of_a_nearby_reference(rng):
    for q in random_joints(rng, 200, elbow_margin=0.2):
        q_ref = q + rng.normal(scale=0.05, size=6)
        solution = kinematics.nearest_solution(dh_forward(q), q_ref)
        np.testing.assert_allclose(solution, q, atol=1e-6)


@pytest.mark.parametrize("position", [(3.0, 0.0, 0.5), (0.0, 3.0, 0.0), (0.0, 0.0, 3.0), (1.2, 1.2, 1.2)])
def test_unreachable_pose_has_no_solution(position):
    T = np.eye(4)
    T[:3, 3] = position
    assert kinematics.nearest_solution(T, np.zeros(6)) is None
    assert len(kinematics.inverse_all(T)) == 0


def test_pose_inside_the_shoulder_cylinder_has_no_solution():
    # Hand down with the wrist centre on the base axis: no shoulder angle puts the wrist there (r < d4).
    T = np.diag([1.0, -1.0, -1.0, 1.0])
    T[:3, 3] = (0.0, 0.0, 0.8)
    assert kinematics.nearest_solution(T, np.zeros(6)) is None


# The IK at its singularities: the wrist's (wrist 2 at 0 or +-pi, and just off it), the elbow's (straight or
# folded) and the shoulder's (wrist centre at d4 from the base axis: both pan solutions coincide).
WRIST_2_CASES = {"random": None, "0": 0.0, "pi": np.pi, "-pi": -np.pi, "1e-8": 1e-8, "-1e-8": -1e-8,
                 "1e-12": 1e-12, "-1e-12": -1e-12}


def shoulder_singular(rng: np.random.Generator, n: int) -> np.ndarray:
    """n joint vectors with the wrist centre exactly d4 from the base axis (its reach in the arm plane 0)."""
    q = random_joints(rng, n)
    a2, a3, d5 = -0.612, -0.5723, 0.1157
    q[:, 1] = rng.uniform(-np.pi / 2 - 0.05, -np.pi / 2 + 0.05, n)   # upper arm about vertical ...
    q[:, 2] = rng.uniform(-0.1, 0.1, n)                              # ... and the forearm along it
    reach = a2 * np.cos(q[:, 1]) + a3 * np.cos(q[:, 1] + q[:, 2])
    q[:, 3] = np.arcsin(-reach / d5) - q[:, 1] - q[:, 2]   # wrist 1 cancels the remaining reach
    return q


def joint_cases(rng: np.random.Generator, wrist_2, n: int) -> np.ndarray:
    """n random joint vectors; a third of them with the elbow at or near 0 or +-pi (straight, folded), a third
    shoulder-singular."""
    q = random_joints(rng, n)
    third = n // 3
    q[:third, 2] = rng.choice([0.0, np.pi, -np.pi, 1e-3, -1e-3, np.pi - 1e-3, 1e-9 - np.pi], third)
    q[third:2 * third] = shoulder_singular(rng, third)
    if wrist_2 is not None:
        q[:, 4] = wrist_2
    return q


def assert_same_pose(got: np.ndarray, expected: np.ndarray, what) -> None:
    """Within 1e-9 m and 1e-7 rad (the angle from the rotation vector: accurate near zero, unlike arccos)."""
    assert np.linalg.norm(got[:3, 3] - expected[:3, 3]) < 1e-9, what
    assert Rotation.from_matrix(got[:3, :3].T @ expected[:3, :3]).magnitude() < 1e-7, what


def test_shoulder_singular_cases_are_shoulder_singular(rng):
    for q in shoulder_singular(rng, 50):
        T = kinematics.forward(q)
        p5 = T[:3, 3] - 0.0922 * T[:3, 2]
        assert np.hypot(p5[0], p5[1]) == pytest.approx(0.163941, abs=1e-12)


@pytest.mark.parametrize("wrist_2", WRIST_2_CASES.values(), ids=WRIST_2_CASES.keys())
def test_ik_round_trip_keeps_the_pose_at_and_near_singularities(rng, wrist_2):
    for q, q_ref in zip(joint_cases(rng, wrist_2, 150), random_joints(rng, 150)):
        T = kinematics.forward(q)
        for reference in (q, q_ref):
            solution = kinematics.nearest_solution(T, reference)
            assert solution is not None, (q, reference)
            assert_same_pose(kinematics.forward(solution), T, (q, reference))
            assert kinematics.UR10.within_limits(solution)


@pytest.mark.parametrize("wrist_2", WRIST_2_CASES.values(), ids=WRIST_2_CASES.keys())
def test_ik_nearest_the_generating_joints_is_those_joints(rng, wrist_2):
    # At (and within 1e-9 of) the singularity q's own wrist 3 is tried first, so q comes back to rounding.
    # Just off it (1e-8) wrist 3 is arctan2 of rounding over sin(wrist 2): q comes back within a small
    # move along the near-family (up to ~1e-4 rad where the shoulder is near-singular as well).
    tolerance = 1e-3 if wrist_2 in (1e-8, -1e-8) else 1e-6
    for q in joint_cases(rng, wrist_2, 200):
        solution = kinematics.nearest_solution(kinematics.forward(q), q)
        np.testing.assert_allclose(solution, q, atol=tolerance, err_msg=str(q.tolist()))


@pytest.mark.parametrize("wrist_2", [0.0, np.pi, -np.pi])
def test_singular_ik_picks_the_family_member_nearest_the_reference(rng, wrist_2):
    # Against members of the same family found from other references, and against q itself (one of them).
    for q, q_ref in zip(joint_cases(rng, wrist_2, 40), random_joints(rng, 40)):
        T = kinematics.forward(q)
        solution = kinematics.nearest_solution(T, q_ref)
        cost = np.sum(np.abs(solution - q_ref))
        others = [kinematics.nearest_solution(T, r) for r in random_joints(rng, 10)]
        assert cost <= min(l1_to_nearest_shift(s, q_ref) for s in [q, *others]) + 1e-6


def test_ik_reaches_a_pose_with_wrist_2_exactly_at_zero():
    q = np.array([1.2715017700173172, -0.7299156698475548, 0.04011211531509096, -0.6546276886933673, 0.0,
                  0.588047060029719])
    solution = kinematics.nearest_solution(kinematics.forward(q), q)
    np.testing.assert_allclose(solution, q, atol=1e-9)


def test_joint_limits_hold_exactly():
    m = kinematics.UR10
    at_upper, at_lower = np.array(m.upper), np.array(m.lower)
    assert m.within_limits(at_upper) and m.within_limits(at_lower)
    for j in range(6):
        over, under = at_upper.copy(), at_lower.copy()
        over[j] = np.nextafter(over[j], np.inf)
        under[j] = np.nextafter(under[j], -np.inf)
        assert not m.within_limits(over), j
        assert not m.within_limits(under), j
    assert not m.within_limits(np.array([6.283185308179586, 0, 0, 0, 0, 0]))   # 2 pi rounded up, 1e-9 past it


def test_unwrap_puts_rounding_past_a_limit_onto_it_and_shifts_more():
    lower, upper = np.array(kinematics.UR10.lower), np.array(kinematics.UR10.upper)
    q = np.zeros(6)
    q[0], q[1] = 2 * np.pi + 5e-13, -2 * np.pi - 5e-13
    snapped = kinematics.unwrap_near(q, np.array([6.0, -6.0, 0, 0, 0, 0]), lower, upper)
    assert snapped[0] == 2 * np.pi and snapped[1] == -2 * np.pi
    q[0], q[1] = 2 * np.pi + 1e-9, -2 * np.pi - 1e-9   # more than rounding: a turn back inside, not a clip
    shifted = kinematics.unwrap_near(q, np.array([6.0, -6.0, 0, 0, 0, 0]), lower, upper)
    assert shifted[:2] == pytest.approx([1e-9, -1e-9], abs=1e-15)


@pytest.mark.parametrize("limit", [2 * np.pi, -2 * np.pi])
def test_ik_finds_solutions_at_plus_minus_two_pi(rng, limit):
    for q in random_joints(rng, 50):
        q[[0, 1, 3, 5]] = limit
        solution = kinematics.nearest_solution(kinematics.forward(q), q)
        assert solution is not None and kinematics.UR10.within_limits(solution), q
        np.testing.assert_allclose(solution, q, atol=1e-6)
