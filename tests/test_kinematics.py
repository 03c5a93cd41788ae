"""The URDF against the published DH chain (as PyBullet computes it), and the closed-form IK's round trips."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import LOWER, UPPER, random_joints, rotation_angle_deg
from scipy.spatial.transform import Rotation

from ur10_catch import kinematics
from ur10_catch.bullet import URDF_PATH

# The UR10 CB3's published standard DH parameters (issue 2), written out here, not imported.
DH_D = (0.1273, 0.0, 0.0, 0.163941, 0.1157, 0.0922)
DH_A = (0.0, -0.612, -0.5723, 0.0, 0.0, 0.0)
DH_ALPHA = (np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0)
JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
          "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")
# Issue 2: shoulder pan and lift 120 deg/s, elbow and wrists 180 deg/s.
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
        pose = scene.link_pose("tool0")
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
