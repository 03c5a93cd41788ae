"""The move path's cheaper code against main 21d8b33's (tests/reference_main.py), bit for bit (signed zeros too)
on thousands of seeded inputs, singular, limit and degenerate cases mixed in: a greedy strategy turns one ulp
into another throw, so no tolerance here."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import reference_main as ref
from test_fast_paths import poses, special_joints

from ur10_catch.exceptions import MoveRefused
from ur10_catch.robot import kinematics, motion, transforms
from ur10_catch.robot.transforms import Pose

LOWER, UPPER = np.array(kinematics.UR10.lower), np.array(kinematics.UR10.upper)


def same_bits(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


@pytest.fixture(scope="module")
def ik_cases():
    rng = np.random.default_rng(21)
    targets = poses(rng, 900)
    far = [rng.uniform(LOWER, UPPER) if k % 3 else special_joints(rng, 1)[0] for k in range(len(targets))]
    near = [np.clip(q + rng.normal(0.0, 0.05, 6), LOWER, UPPER) for q in special_joints(rng, len(targets))]
    return targets, far, near


def test_ik_solutions_equal_main_s_bit_for_bit(ik_cases):
    targets, far, _ = ik_cases
    found = 0
    for T, q_ref in zip(targets, far):
        got = kinematics._solutions(T, kinematics.UR10, list(q_ref), kinematics.WRIST_SINGULARITY)
        want = ref._solutions(T, kinematics.UR10, list(q_ref), kinematics.WRIST_SINGULARITY)
        assert same_bits(np.array(got), np.array(want)), (T, q_ref)
        found += len(want)
    assert found > 1500   # the cases reach the solver's branches, not only the refusals


def test_nearest_solution_equals_main_s_bit_for_bit(ik_cases):
    targets, far, near = ik_cases
    solved = 0
    for T, q_far, q_near in zip(targets, far, near):
        for q_ref in (q_far, q_near):
            got, want = kinematics.nearest_solution(T, q_ref), ref.nearest_solution(T, q_ref)
            assert (got is None) == (want is None), (T, q_ref)
            if want is not None:
                solved += 1
                assert same_bits(got, want), (T, q_ref, got, want)
    assert solved > 600


def test_frame1_inverse_equals_the_dh_inverse_bit_for_bit():
    rng = np.random.default_rng(22)
    special = [0.0, -0.0, np.pi, -np.pi, np.pi / 2, -np.pi / 2, 2 * np.pi, 1e-300, -5e-324, 3 * np.pi / 2]
    for t1 in [*special, *rng.uniform(-4 * np.pi, 4 * np.pi, 5000).tolist()]:
        got = kinematics._frame1_inverse(t1, kinematics.UR10)
        assert same_bits(got, kinematics._dh_inverse(t1, kinematics.UR10.d1, 0.0, np.pi / 2)), t1


def quaternions(rng, n: int) -> np.ndarray:
    """Unit, unnormalised, huge and tiny quaternions, with axis-aligned ones (every Shepperd branch)."""
    q = rng.normal(size=(n, 4))
    q[: n // 2] /= np.linalg.norm(q[: n // 2], axis=1)[:, None]
    q[n // 2: 3 * n // 4] *= rng.choice([1e-150, 1e150, 1e-3, 1e3], (n // 4, 1))
    axes = np.eye(4)[rng.integers(0, 4, n // 8)] * rng.choice([-1.0, 1.0], (n // 8, 1))
    q[-(n // 8):] = axes + rng.choice([0.0, 1e-9], (n // 8, 1)) * rng.normal(size=(n // 8, 4))
    return q


def test_rotation_helpers_equal_main_s_bit_for_bit():
    rng = np.random.default_rng(23)
    for q in quaternions(rng, 4000):
        R = transforms.quat_to_matrix(q)
        assert same_bits(R, ref.quat_to_matrix(q)), q
        assert same_bits(transforms.matrix_to_quat(R), ref.matrix_to_quat(R)), q
        pose = Pose(rng.uniform(-2.0, 2.0, 3), q)
        T = pose.matrix()
        assert same_bits(T, ref.pose_matrix(pose)), q
        back, want = Pose.from_matrix(T), ref.pose_from_matrix(T)
        assert same_bits(back.position, want.position) and same_bits(back.orientation, want.orientation), q
    assert same_bits(transforms.quat_to_matrix([0, 0, 0, 1]), ref.quat_to_matrix(np.array([0.0, 0.0, 0.0, 1.0])))


def test_matrix_to_quat_of_no_rotation_equals_main_s():
    """Matrices that are no rotation (zero, negative roots, NaN) go where main's numpy scalars went."""
    rng = np.random.default_rng(24)
    cases = [np.zeros((3, 3)), -np.eye(3), np.diag([-1.0, -2.0, -3.0]), np.full((3, 3), np.nan),
             np.diag([np.inf, 1.0, 1.0]), *rng.normal(size=(500, 3, 3))]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for R in cases:
            assert same_bits(transforms.matrix_to_quat(R), ref.matrix_to_quat(R)), R


def refusal_or_pose(check, position, orientation):
    try:
        pose = check(position, orientation)
    except MoveRefused as refusal:
        return str(refusal)
    return pose.position.tobytes(), pose.orientation.tobytes()


def test_checked_pose_equals_main_s_bit_for_bit():
    rng = np.random.default_rng(25)
    odd = [np.nan, np.inf, -np.inf, 0.0, 1e-310, 1e-300, 1e200, -0.0]
    for k in range(4000):
        p, q = rng.uniform(-2.0, 2.0, 3), quaternions(rng, 8)[k % 8]
        if k % 5 == 0:
            (p if k % 2 else q)[rng.integers(0, 3)] = odd[k % len(odd)]
        if k % 97 == 0:
            q = np.full(4, odd[k % len(odd)])
        args = (p, q) if k % 3 else (p.tolist(), tuple(q.tolist()))
        assert refusal_or_pose(transforms.checked_pose, *args) == refusal_or_pose(ref.checked_pose, *args), args
    assert refusal_or_pose(transforms.checked_pose, [1, 2], [0, 0, 0, 1]) == \
        refusal_or_pose(ref.checked_pose, [1, 2], [0, 0, 0, 1])


def test_planning_helpers_equal_main_s_bit_for_bit():
    rng = np.random.default_rng(26)
    model = kinematics.UR10
    for k in range(4000):
        q0, q1 = rng.uniform(LOWER, UPPER), rng.uniform(LOWER, UPPER)
        if k % 4 == 0:
            q1 = q0 + rng.choice([0.0, 1e-12, 0.05], 6) * rng.choice([0.0, 1.0], 6)
        if k % 50 == 0:
            q1 = q0.copy()
        assert motion.lead_speed_cap(q1 - q0, model) == ref.lead_speed_cap(q1 - q0, model), (q0, q1)
        step = rng.choice([0.05, 0.01, 1.0])
        got = motion.sampled_segment(q0, q1, step)
        assert same_bits(got, ref.sampled_segment(q0, q1, step)), (q0, q1, step)
        got[0, 0] = 99.0   # the cached fractions are not the path: a caller may change the path freely
        assert motion.sampled_segment(q0, q1, step)[0, 0] != 99.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        nan = np.array([np.nan, 0.1, 0.0, 0.0, 0.0, 0.0])
        assert np.isnan(motion.lead_speed_cap(nan, model)) == np.isnan(ref.lead_speed_cap(nan, model))


def test_dh_matrices_and_forward_equal_main_s_bit_for_bit():
    rng = np.random.default_rng(27)
    for q in np.vstack([special_joints(rng, 2000), rng.uniform(-50.0, 50.0, (500, 6)), np.zeros((1, 6)),
                        np.full((1, 6), -0.0)]):
        M, want = kinematics._dh_matrices(q, kinematics.UR10), ref._dh_matrices(q, kinematics.UR10)
        assert same_bits(M, want), q
        T = want[0]
        for i in range(1, 6):
            T = T @ want[i]
        assert same_bits(kinematics.forward(q), T), q
