"""The move path as main 21d8b33 had it (numpy's small arrays, no early stops): what tests/test_exact_paths.py
holds each cheaper path of the move to, bit for bit. Copied verbatim but for the imports."""

from __future__ import annotations

import math

import numpy as np

from ur10_catch.exceptions import MoveRefused
from ur10_catch.robot.kinematics import (
    _UNWRAP_SNAP_RAD,
    REACH_ROUNDING_M,
    UR10,
    WRIST_SINGULARITY,
    Ur10Model,
    WristSingularity,
    _dh_columns,
    _dh_inverse,
    _hypot,
    _shoulder_pans,
    _singular_solutions,
    _wrapped,
)
from ur10_catch.robot.transforms import Pose


def pose_matrix(pose: Pose) -> np.ndarray:
    """Pose.matrix."""
    T = np.eye(4)
    T[:3, :3] = quat_to_matrix(pose.orientation)
    T[:3, 3] = pose.position
    return T


def pose_from_matrix(T: np.ndarray) -> Pose:
    """Pose.from_matrix."""
    return Pose(np.array(T[:3, 3], dtype=float), matrix_to_quat(T[:3, :3]))


def checked_pose(position, orientation) -> Pose:
    """A Pose from raw numbers, normalising the quaternion; refuses NaN/inf and a zero or subnormal quaternion.

    The quaternion is scaled by its largest |component| before its norm is taken, so that neither 1e200
    (the squares overflow) nor 1e-300 (they underflow) lose the direction asked for.
    """
    p = np.asarray(position, dtype=float).reshape(-1)
    q = np.asarray(orientation, dtype=float).reshape(-1)
    if p.shape != (3,) or q.shape != (4,):
        raise MoveRefused("a pose needs 3 position values and 4 quaternion values")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
        raise MoveRefused("the pose contains NaN or infinite values")
    largest = float(np.max(np.abs(q)))
    if largest == 0.0:
        raise MoveRefused("the orientation quaternion is zero")
    if largest < np.finfo(float).tiny:
        raise MoveRefused(f"the orientation quaternion is too small to give a direction (largest |component| "
                          f"{largest:.3g} is subnormal)")
    q = q / largest
    return Pose(p, q / np.linalg.norm(q))


def quat_to_matrix(q) -> np.ndarray:
    """3x3 rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a 3x3 rotation matrix, with w >= 0 (Shepperd's method)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, 0.25 * s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s, (R[1, 0] - R[0, 1]) / s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def _solutions(T: np.ndarray, model: Ur10Model, q_ref, wrist: WristSingularity) -> list:
    """inverse_all's solutions as a list of 6-lists of floats (rad, wrapped into (-pi, pi]).

    Scalar ``math`` for the 6x6 work (far cheaper so than in numpy), bit for bit the numpy formulas: the same
    IEEE operations in the same order, numpy's own hypot (math.hypot rounds differently) and frame 1's
    transform from numpy's matmul (its FMA kernels cannot be reproduced in scalar Python). Bit for bit,
    because a strategy comparing errors (greedy's ``after <= before``) turns an ulp into another throw.
    Only the wrist singularity's family search (``_nearest_in_family``) works on arrays.
    """
    T = np.asarray(T, dtype=float)
    R, p = T[:3, :3], T[:3, 3]
    p5 = (p - model.d6 * R[:, 2]).tolist()
    solutions = []
    for t1 in _shoulder_pans(p5[0], p5[1], model):
        T1 = (_dh_inverse(t1, model.d1, 0.0, np.pi / 2) @ T).tolist()
        # Along frame 1's z (the shoulder-lift axis) tool0's axes read z: cos(wrist 2), and (x, y):
        # sin(wrist 2) times (cos, -sin)(wrist 3).
        xn, yn, zn = T1[2][0], T1[2][1], T1[2][2]
        s5_abs = _hypot(xn, yn)   # |sin(wrist 2)|: well conditioned near 0 and pi, where arccos is not
        if s5_abs < wrist.near_sin:
            solutions.extend(_wrapped(q.tolist()) for q in _singular_solutions(T, t1, q_ref, model, wrist))
            continue
        # wrist 2 on either side (sign +-1), wrist 3 turned to match: atan2(+-s5, zn), atan2(-+yn, +-xn)
        solutions.extend(_arm_rows_scalar(T1, t1, math.atan2(s5_abs, zn), math.atan2(-yn, xn),
                                          math.atan2(-s5_abs, zn), math.atan2(yn, -xn), model))
    return solutions


def _arm_rows_scalar(T1, t1: float, t5a: float, t6a: float, t5b: float, t6b: float, model: Ur10Model) -> list:
    """_arm_rows for the two wrist pairs (t5a, t6a), (t5b, t6b) in scalar math, wrapped: the reachable rows
    in its order (elbow up for a then b, elbow down for a then b)."""
    a2, a3, d5, d6 = model.a2, model.a3, model.d5, model.d6
    arms = []
    for t5, t6 in ((t5a, t6a), (t5b, t6b)):
        c5, s5, c6, s6 = math.cos(t5), math.sin(t5), math.cos(t6), math.sin(t6)
        x0, x1 = T1[0][0], T1[1][0]
        y0, y1 = T1[0][1], T1[1][1]
        z0, z1 = T1[0][2], T1[1][2]
        x4_0 = (x0 * c6 - y0 * s6) * c5 - z0 * s5
        x4_1 = (x1 * c6 - y1 * s6) * c5 - z1 * s5
        px = (x0 * s6 + y0 * c6) * d5 + (T1[0][3] - d6 * z0)
        pz = (x1 * s6 + y1 * c6) * d5 + (T1[1][3] - d6 * z1)
        arms.append((t5, t6, px, pz, math.atan2(x4_1, x4_0)))
    rows = []
    for elbow in (1.0, -1.0):
        for t5, t6, px, pz, phi4 in arms:
            c3 = (px * px + pz * pz - a2 * a2 - a3 * a3) / (2 * a2 * a3)
            slack = _hypot(px, pz) * REACH_ROUNDING_M / (a2 * a3)
            if abs(c3) > 1.0 + slack:
                continue
            t3 = elbow * math.acos(min(max(c3, -1.0), 1.0))
            t2 = math.atan2(pz, px) - math.atan2(a3 * math.sin(t3), a2 + a3 * math.cos(t3))
            rows.append(_wrapped((t1, t2, t3, phi4 - t2 - t3, t5, t6)))
    return rows


def nearest_solution(T: np.ndarray, q_ref, model: Ur10Model = UR10) -> np.ndarray | None:
    """The IK solution for T inside the limits nearest q_ref (each joint shifted by 2 pi as allowed)."""
    q_ref = [float(v) for v in np.asarray(q_ref, dtype=float).reshape(-1)]
    best, best_cost = None, math.inf
    lower, upper = model.lower, model.upper
    for q in _solutions(T, model, q_ref, WRIST_SINGULARITY):
        unwrapped = _unwrap_scalar(q, q_ref, lower, upper)
        if unwrapped is None:
            continue
        cost = sum(abs(u - r) for u, r in zip(unwrapped, q_ref))
        if cost < best_cost:   # the first of equal costs, as argmin picks it
            best, best_cost = unwrapped, cost
    return None if best is None else np.array(best)


def _unwrap_scalar(q, q_ref, lower, upper) -> list | None:
    """unwrap_near for one solution (6 floats, rad) in scalar math: None if it does not fit the limits."""
    out = []
    for a, r, lo, hi in zip(q, q_ref, lower, upper):
        d = a - r
        u = r + math.atan2(math.sin(d), math.cos(d))
        if u < lo - _UNWRAP_SNAP_RAD:
            u += 2 * math.pi
        if u > hi + _UNWRAP_SNAP_RAD:
            u -= 2 * math.pi
        if not lo - _UNWRAP_SNAP_RAD <= u <= hi + _UNWRAP_SNAP_RAD:
            return None
        out.append(min(max(u, lo), hi))
    return out


def lead_speed_cap(delta: np.ndarray, model: Ur10Model) -> float:
    """The fastest lead-joint speed (rad/s) of a synchronous joint move with joint travels ``delta`` (rad)
    at which no joint exceeds its velocity limit."""
    delta = np.abs(delta)
    moving = delta > 0.0
    if not np.any(moving):
        return np.inf
    return float(np.min(np.array(model.max_velocity)[moving] * np.max(delta) / delta[moving]))


def sampled_segment(q0: np.ndarray, q1: np.ndarray, step_rad: float) -> np.ndarray:
    """Straight joint-space samples from q0 to q1, no joint changing more than ``step_rad`` per step; the last
    is q1 itself (q0 + 1.0 (q1 - q0) can round an ulp past it, and so past a joint limit)."""
    n = max(1, int(np.ceil(np.max(np.abs(q1 - q0)) / step_rad)))
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    path = q0 + s * (q1 - q0)
    path[-1] = q1
    return path




def _dh_matrices(q, model: Ur10Model) -> np.ndarray:
    """_dh_matrix of every joint (6 x 4 x 4) for joint angles q (rad)."""
    d, a, ca, sa = _dh_columns(model)
    theta = np.asarray(q, dtype=float).reshape(6)
    ct, st = np.cos(theta), np.sin(theta)
    M = np.zeros((6, 4, 4))
    M[:, 0, 0], M[:, 0, 1], M[:, 0, 2], M[:, 0, 3] = ct, -st * ca, st * sa, a * ct
    M[:, 1, 0], M[:, 1, 1], M[:, 1, 2], M[:, 1, 3] = st, ct * ca, -ct * sa, a * st
    M[:, 2, 1], M[:, 2, 2], M[:, 2, 3] = sa, ca, d
    M[:, 3, 3] = 1.0
    return M

