"""The UR10's numbers and its closed-form kinematics (standard DH, base frame, angles in rad).

Forward kinematics is the DH chain; inverse kinematics is the UR family's analytic solution (up to eight
configurations per pose), from which the one nearest the current joints and inside the limits is chosen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

BASE_FRAME = "base"     # the UR controller's frame: z up, y forward, x lateral; every pose here is in it
TOOL_FRAME = "tool0"    # the flange
ROOT_FRAME = "base_link"  # REP-103, the URDF's root: base turned pi about z

JOINT_NAMES = (
    "shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
    "wrist_1_joint", "wrist_2_joint", "wrist_3_joint",
)


@dataclass(frozen=True)
class Ur10Model:
    """The UR10 CB3: DH lengths in m, limits in rad and rad/s (sources in urdf/ur10.urdf)."""

    d1: float = 0.1273
    a2: float = -0.612
    a3: float = -0.5723
    d4: float = 0.163941
    d5: float = 0.1157
    d6: float = 0.0922
    lower: tuple = (-2 * np.pi, -2 * np.pi, -np.pi, -2 * np.pi, -2 * np.pi, -2 * np.pi)
    upper: tuple = (2 * np.pi, 2 * np.pi, np.pi, 2 * np.pi, 2 * np.pi, 2 * np.pi)
    max_velocity: tuple = (2.0944, 2.0944, 3.1416, 3.1416, 3.1416, 3.1416)

    @property
    def dh(self) -> tuple:
        """(d, a, alpha) per joint, standard DH."""
        return ((self.d1, 0.0, np.pi / 2), (0.0, self.a2, 0.0), (0.0, self.a3, 0.0),
                (self.d4, 0.0, np.pi / 2), (self.d5, 0.0, -np.pi / 2), (self.d6, 0.0, 0.0))

    @property
    def max_reach_m(self) -> float:
        """An upper bound (m) on tool0's distance from the shoulder point (0, 0, d1): the links' lengths."""
        return abs(self.a2) + abs(self.a3) + self.d4 + self.d5 + self.d6

    def within_limits(self, q: np.ndarray) -> bool:
        """Whether joint vector q (rad) lies inside the position limits, exactly (a limit itself is inside)."""
        return all(lo <= v <= hi for v, lo, hi in zip(np.asarray(q, dtype=float).reshape(-1).tolist(),
                                                      self.lower, self.upper))


UR10 = Ur10Model()


def in_reach(points, model: Ur10Model = UR10, reach_m: float | None = None) -> np.ndarray:
    """Per point (n x 3, m, base): whether it lies within ``reach_m`` (default the arm's length,
    ``model.max_reach_m``) of the shoulder point: the one reach test (workspace.point_may_be_reached is it with
    a tighter radius).

    A cheap necessary condition for tool0 to get there, which spares IK on points too far away.
    """
    shoulder = np.array([0.0, 0.0, model.d1])
    radius_m = model.max_reach_m if reach_m is None else reach_m
    return np.linalg.norm(np.atleast_2d(points) - shoulder, axis=1) <= radius_m


def _dh_matrix(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def forward(q, model: Ur10Model = UR10) -> np.ndarray:
    """4x4 transform base -> tool0 for joint angles q (rad).

    The six DH matrices are built in one go (the same products as _dh_matrix's) and chained with numpy's
    matmul, bit for bit the chain of _dh_matrix (starting from the identity is exact).
    """
    M = _dh_matrices(q, model)
    T = M[0]
    for i in range(1, 6):
        T = T @ M[i]
    return T


def position_jacobian(q, model: Ur10Model = UR10) -> np.ndarray:
    """d tool0 position / d q (3 x 6, m/rad), exactly: joint i turns about frame i-1's z axis through its origin."""
    M = _dh_matrices(q, model)
    frames = [np.eye(4)]
    for i in range(6):
        frames.append(frames[-1] @ M[i])
    F = np.array(frames[:6])
    z, arm = F[:, :3, 2], frames[6][:3, 3] - F[:, :3, 3]                 # 6 x 3 each
    return (z[:, [1, 2, 0]] * arm[:, [2, 0, 1]] - z[:, [2, 0, 1]] * arm[:, [1, 2, 0]]).T   # z x arm


def position_manipulabilities(Q, model: Ur10Model = UR10) -> np.ndarray:
    """Yoshikawa's sqrt(det(J J^T)) (m^3) of position_jacobian at n joint vectors Q (n x 6, rad), in closed
    form: equal to it to rounding (within 2e-13 m^3 near singularities, 1e-15 elsewhere), not bit for bit, at
    a fifth to a tenth of the cost of the DH chain.

    In frame 1 (turned with the shoulder pan, which leaves the determinant alone) the shoulder-lift, elbow and
    wrist-1 axes are all z, the shoulder pan's is y through the origin, wrist 2's lies in the x-y plane at
    angle theta = q2 + q3 + q4, and wrist 3's passes through tool0 (a zero column). With o2, o3 the elbow's and
    wrist 1's points and p tool0's, the columns are y x p, z x p, z x (p - o2), z x (p - o3) and wrist 2's."""
    Q = np.asarray(Q, dtype=float).reshape(-1, 6)
    return manipulabilities_at(Q[:, 1], Q[:, 1] + Q[:, 2], Q[:, 1] + Q[:, 2] + Q[:, 3], Q[:, 4], model)


def manipulabilities_at(q2, q23, theta, q5, model: Ur10Model = UR10) -> np.ndarray:
    """position_manipulabilities from the angles it depends on (rad, arrays that broadcast): shoulder lift q2,
    q2 + elbow, theta = q2 + elbow + wrist 1 and wrist 2 q5."""
    a2, a3, d4, d5, d6 = model.a2, model.a3, model.d4, model.d5, model.d6
    ct, st, c5, s5 = np.cos(theta), np.sin(theta), np.cos(q5), np.sin(q5)
    o2x, o2y = a2 * np.cos(q2), a2 * np.sin(q2)
    o3x, o3y = o2x + a3 * np.cos(q23), o2y + a3 * np.sin(q23)
    wx, wy = d5 * st - d6 * s5 * ct, -d5 * ct - d6 * s5 * st             # p - o3 in the x-y plane
    px, py, pz = o3x + wx, o3y + wy, d4 + d6 * c5
    ux, uy = px - o2x, py - o2y                                           # p - o2
    ex, ey, ez = -d6 * c5 * ct, -d6 * c5 * st, -d6 * s5                   # wrist 2's column
    # J J^T of the columns (pz, 0, -px), (-py, px, 0), (-uy, ux, 0), (-wy, wx, 0), (ex, ey, ez)
    m00 = pz * pz + py * py + uy * uy + wy * wy + ex * ex
    m11 = px * px + ux * ux + wx * wx + ey * ey
    m22 = px * px + ez * ez
    m01 = ex * ey - (py * px + uy * ux + wy * wx)
    m02 = ex * ez - pz * px
    m12 = ey * ez
    det = m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02) + m02 * (m01 * m12 - m11 * m02)
    return np.sqrt(np.maximum(det, 0.0))


def _dh_matrices(q, model: Ur10Model) -> np.ndarray:
    """_dh_matrix of every joint (6 x 4 x 4) for joint angles q (rad): the cosines and sines from numpy on the
    six angles at once, the products in scalar math (the same IEEE operations), one array built from them."""
    d, a, ca, sa = _dh_lists(model)
    theta = np.asarray(q, dtype=float).reshape(6)
    return np.array([[[ct, -st * ca_i, st * sa_i, a_i * ct], [st, ct * ca_i, -ct * sa_i, a_i * st],
                      [0.0, sa_i, ca_i, d_i], [0.0, 0.0, 0.0, 1.0]]
                     for ct, st, d_i, a_i, ca_i, sa_i in zip(np.cos(theta).tolist(), np.sin(theta).tolist(),
                                                             d, a, ca, sa)])


def _dh_lists(model: Ur10Model) -> tuple:
    """_dh_columns as lists of floats."""
    key = ("lists", model)
    if key not in _DH_COLUMNS:
        _DH_COLUMNS[key] = tuple(c.tolist() for c in _dh_columns(model))
    return _DH_COLUMNS[key]


_DH_COLUMNS: dict = {}


def _dh_columns(model: Ur10Model) -> tuple:
    """(d, a, cos alpha, sin alpha) per joint as arrays (6,), cached per model."""
    if model not in _DH_COLUMNS:
        d, a, alpha = (np.array(c, dtype=float) for c in zip(*model.dh))
        _DH_COLUMNS[model] = (d, a, np.cos(alpha), np.sin(alpha))
    return _DH_COLUMNS[model]


@dataclass(frozen=True)
class WristSingularity:
    """How IK treats wrist 2 at or near 0 or pi, where wrist 3's axis is parallel to the shoulder-lift,
    elbow and wrist-1 axes and the solutions of a branch become a one-parameter family (over wrist 3).

    Below ``near_sin`` of |sin(wrist 2)| wrist 3 from arctan2 is rounding over sin(wrist 2) (about
    1e-16 / |sin| rad), which can put the arm just out of reach at a straight or folded elbow. There wrist 3
    is searched instead, within the turn that changes the pose by at most ``pose_tolerance_rad`` (a full
    turn at the singularity): on a grid of ``samples`` around the arctan2 value (q_ref's own wrist 3 at the
    singularity), then on ``zoom`` points around each of the ``starts`` most promising samples (the best,
    and where reach begins or ends), ``rounds`` times; the member nearest q_ref (L1) within the limits wins.
    Each round narrows the spacing by (zoom - 1) / 2: 73, 61 and 4 reach 1e-7 rad.
    """

    near_sin: float = 1e-6
    pose_tolerance_rad: float = 1e-10
    samples: int = 73
    zoom: int = 61
    rounds: int = 4
    starts: int = 4


WRIST_SINGULARITY = WristSingularity()
# How far (m) a point may seem out of reach by rounding (the wrist centre inside the shoulder's cylinder
# of radius d4, the planar arm's target beyond its straight or folded length), and still be reached.
REACH_ROUNDING_M = 1e-10


def inverse_all(T: np.ndarray, model: Ur10Model = UR10, q_ref=None,
                wrist: WristSingularity = WRIST_SINGULARITY) -> np.ndarray:
    """Every analytic IK solution (n x 6, rad, each in (-pi, pi]) for the tool0 transform T; may be empty.

    At the wrist singularity (wrist 2 at 0 or pi) a branch's solutions are a one-parameter family; the
    member within the limits nearest ``q_ref`` (rad, default zeros) stands for it (see WristSingularity).
    """
    solutions = _solutions(T, model, q_ref, wrist)
    return np.array(solutions) if solutions else np.empty((0, 6))


def inverse_all_many(Ts, model: Ur10Model = UR10, q_ref=None,
                     wrist: WristSingularity = WRIST_SINGULARITY) -> np.ndarray:
    """inverse_all of each of n tool0 transforms Ts (n x 4 x 4), their solutions stacked in order (m x 6, rad):
    one array for all of them, not one each."""
    solutions = [q for T in Ts for q in _solutions(T, model, q_ref, wrist)]
    return np.array(solutions) if solutions else np.empty((0, 6))


def _solutions(T: np.ndarray, model: Ur10Model, q_ref, wrist: WristSingularity) -> list:
    """inverse_all's solutions as a list of 6-lists of floats (rad, wrapped into (-pi, pi]).

    Scalar ``math`` for the 6x6 work (far cheaper so than in numpy), bit for bit the numpy formulas: the same
    IEEE operations in the same order, numpy's own hypot (math.hypot rounds differently) and frame 1's
    transform from numpy's matmul (its FMA kernels cannot be reproduced in scalar Python). Bit for bit,
    because a strategy comparing errors (greedy's ``after <= before``) turns an ulp into another throw.
    Only the wrist singularity's family search (``_nearest_in_family``) works on arrays.
    """
    T = np.asarray(T, dtype=float)
    rows = T.tolist()
    p5 = [rows[i][3] - model.d6 * rows[i][2] for i in range(3)]   # p - d6 z, as numpy's elementwise ops
    solutions = []
    for t1 in _shoulder_pans(p5[0], p5[1], model):
        T1 = (_frame1_inverse(t1, model) @ T).tolist()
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


# may_solve's margin (m, and in cos(elbow)): far beyond the rounding between its batched formulas and
# _solutions' scalar ones (about 1e-15), so that it never calls a reachable pose unreachable.
MAY_SOLVE_MARGIN = 1e-7


def may_solve(T, model: Ur10Model = UR10, wrist: WristSingularity = WRIST_SINGULARITY) -> np.ndarray:
    """Whether inverse_all may find solutions for each of n tool0 transforms T (n x 4 x 4): False only where it
    certainly finds none, as may_pass_within is for the errors. _solutions' own tests, batched: no shoulder
    pan (the wrist centre inside the shoulder's cylinder), or on each pan neither wrist pair's planar arm
    reaching (|cos(elbow)| past 1); each with MAY_SOLVE_MARGIN to spare, and near the wrist singularity (the
    family search) always True."""
    T = np.asarray(T, dtype=float).reshape(-1, 4, 4)
    a2, a3, d4, d5, d6, m = model.a2, model.a3, model.d4, model.d5, model.d6, MAY_SOLVE_MARGIN
    if a2 * a3 <= 0.0:
        return np.ones(len(T), dtype=bool)
    p5x, p5y = (T[:, i, 3] - d6 * T[:, i, 2] for i in (0, 1))
    r = np.hypot(p5x, p5y)
    edge = abs(d4) - REACH_ROUNDING_M
    may = np.abs(r - edge) <= m                                  # in doubt whether a shoulder pan exists
    pans = r > edge + m
    phi = np.arctan2(p5y, p5x)
    psi = np.arccos(np.clip(d4 / np.where(pans, r, 1.0), -1.0, 1.0))
    rows = [T[:, i, :] for i in range(3)]                                            # n x 4 each
    for t1 in (phi + psi + np.pi / 2, phi - psi + np.pi / 2):
        ct, st = np.cos(t1)[:, None], np.sin(t1)[:, None]
        ca, sa = _COS_ALPHA1, _SIN_ALPHA1
        t = [np.zeros(1), -sa * model.d1, -ca * model.d1]                             # _frame1_inverse's
        rt = [(ct, st, 0.0), (-st * ca, ct * ca, sa), (st * sa, -ct * sa, ca)]
        T1 = [r0 * rows[0] + r1 * rows[1] + r2 * rows[2] for r0, r1, r2 in rt]      # frame 1's rows 0-2
        T1[0][:, 3] += t[0]
        T1[1][:, 3] += t[1]
        xn, yn = T1[2][:, 0], T1[2][:, 1]
        s5 = np.hypot(xn, yn)
        reach = s5 < wrist.near_sin * (1.0 + 1e-6) + m                              # the family search's
        for t6 in (np.arctan2(-yn, xn), np.arctan2(yn, -xn)):          # each wrist pair's wrist 3 (its reach)
            c6, s6 = np.cos(t6), np.sin(t6)
            px = (T1[0][:, 0] * s6 + T1[0][:, 1] * c6) * d5 + (T1[0][:, 3] - d6 * T1[0][:, 2])
            pz = (T1[1][:, 0] * s6 + T1[1][:, 1] * c6) * d5 + (T1[1][:, 3] - d6 * T1[1][:, 2])
            c3 = (px * px + pz * pz - a2 * a2 - a3 * a3) / (2 * a2 * a3)
            reach |= np.abs(c3) <= 1.0 + np.hypot(px, pz) * REACH_ROUNDING_M / (a2 * a3) + m
        may |= pans & reach
    return may


def _hypot(x: float, y: float) -> float:
    """numpy's hypot (the C library's) of two floats: math.hypot can differ from it by an ulp."""
    return float(np.hypot(x, y))


def _singular_solutions(T: np.ndarray, t1: float, q_ref, model: Ur10Model, wrist: WristSingularity) -> list:
    """The solutions with shoulder pan t1 at or near the wrist singularity (the family search), in numpy: an
    ulp in frame 1's transform moves these ill-conditioned solutions by more than 1e-9 rad, so it is formed
    exactly as it always was."""
    q_ref = np.zeros(6) if q_ref is None else np.asarray(q_ref, dtype=float)
    T1 = _dh_inverse(t1, model.d1, 0.0, np.pi / 2) @ T
    xn, yn, zn = T1[2, 0], T1[2, 1], T1[2, 2]
    s5_abs = np.hypot(xn, yn)
    signs = np.array([1.0, -1.0])
    t5, t6 = np.arctan2(signs * s5_abs, zn), np.arctan2(-signs * yn, signs * xn)
    half_turn = wrist.pose_tolerance_rad / s5_abs if s5_abs > 0.0 else np.inf
    if half_turn >= np.pi:   # the singularity: one family (both signs give it), wrist 3 free
        t5, t6, half_turn = t5[:1], np.array([q_ref[5]]), np.pi
    found = []
    for t5_i, t6_i in zip(t5, t6):
        found.extend(_nearest_in_family(T1, t1, t5_i, t6_i, half_turn, q_ref, model, wrist))
    return found


def _dh_inverse(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """The inverse of _dh_matrix (a rigid transform: transposed rotation, rotated negated translation)."""
    M = _dh_matrix(theta, d, a, alpha)
    inv = np.eye(4)
    inv[:3, :3] = M[:3, :3].T
    inv[:3, 3] = -M[:3, :3].T @ M[:3, 3]
    return inv


_ALPHA1 = np.pi / 2
_COS_ALPHA1, _SIN_ALPHA1 = float(np.cos(_ALPHA1)), float(np.sin(_ALPHA1))


def _frame1_inverse(t1: float, model: Ur10Model) -> np.ndarray:
    """_dh_inverse(t1, model.d1, 0.0, pi / 2) from scalar math (one small array, not five): its rotated
    translation has a single product that is not an exact zero, so no order of summation or FMA changes it."""
    ct, st, ca, sa, d = math.cos(t1), math.sin(t1), _COS_ALPHA1, _SIN_ALPHA1, model.d1
    px, py = 0.0 * ct, 0.0 * st       # _dh_matrix's a * ct, a * st with a = 0: signed zeros
    rt = ((ct, st, 0.0), (-st * ca, ct * ca, sa), (st * sa, -ct * sa, ca))   # the rotation, transposed
    t = [((0.0 + (-r[0]) * px) + (-r[1]) * py) + (-r[2]) * d for r in rt]   # matmul's sum starts at +0
    return np.array([[*rt[0], t[0]], [*rt[1], t[1]], [*rt[2], t[2]], [0.0, 0.0, 0.0, 1.0]])


def _wrapped(q) -> list:
    """Each angle (rad) wrapped into (-pi, pi] as np.angle(np.exp(1j * angle)) does it."""
    return [math.atan2(math.sin(a), math.cos(a)) for a in q]


def _arm_rows_scalar(T1, t1: float, t5a: float, t6a: float, t5b: float, t6b: float, model: Ur10Model) -> list:
    """_arm_rows for the two wrist pairs (t5a, t6a), (t5b, t6b) in scalar math, wrapped: the reachable rows
    in its order (elbow up for a then b, elbow down for a then b). What both elbows share (the reach test,
    arccos of the elbow, the wrapped t1, t5, t6) is computed once; the rounding slack of the reach test
    (hypot) only where |cos(elbow)| > 1, as only there can it decide (it is >= 0 for a2 a3 > 0)."""
    a2, a3, d5, d6 = model.a2, model.a3, model.d5, model.d6
    x0, x1 = T1[0][0], T1[1][0]
    y0, y1 = T1[0][1], T1[1][1]
    z0, z1 = T1[0][2], T1[1][2]
    w1 = math.atan2(math.sin(t1), math.cos(t1))
    arms = []
    for t5, t6 in ((t5a, t6a), (t5b, t6b)):
        c5, s5, c6, s6 = math.cos(t5), math.sin(t5), math.cos(t6), math.sin(t6)
        x4_0 = (x0 * c6 - y0 * s6) * c5 - z0 * s5
        x4_1 = (x1 * c6 - y1 * s6) * c5 - z1 * s5
        px = (x0 * s6 + y0 * c6) * d5 + (T1[0][3] - d6 * z0)
        pz = (x1 * s6 + y1 * c6) * d5 + (T1[1][3] - d6 * z1)
        c3 = (px * px + pz * pz - a2 * a2 - a3 * a3) / (2 * a2 * a3)
        if (abs(c3) > 1.0 or a2 * a3 < 0.0) and abs(c3) > 1.0 + _hypot(px, pz) * REACH_ROUNDING_M / (a2 * a3):
            continue
        arms.append((px, pz, math.atan2(x4_1, x4_0), math.acos(min(max(c3, -1.0), 1.0)),
                     math.atan2(math.sin(t5), math.cos(t5)), math.atan2(math.sin(t6), math.cos(t6))))
    rows = []
    for elbow in (1.0, -1.0):
        for px, pz, phi4, acos3, w5, w6 in arms:
            t3 = elbow * acos3
            t2 = math.atan2(pz, px) - math.atan2(a3 * math.sin(t3), a2 + a3 * math.cos(t3))
            rows.append([w1, *_wrapped((t2, t3, phi4 - t2 - t3)), w5, w6])
    return rows


def _shoulder_pans(p5x: float, p5y: float, model: Ur10Model) -> tuple:
    """The two shoulder-pan angles (rad) that put the wrist centre (p5x, p5y, .) (m) at offset d4 from the
    arm plane."""
    r = _hypot(p5x, p5y)
    if r < abs(model.d4) - REACH_ROUNDING_M:
        return ()
    phi = math.atan2(p5y, p5x)
    psi = math.acos(min(max(model.d4 / r, -1.0), 1.0))
    return (phi + psi + math.pi / 2, phi - psi + math.pi / 2)


def _arm_rows(T1: np.ndarray, t1: float, t5, t6, model: Ur10Model) -> np.ndarray:
    """Solutions (2k x 6, rad) for tool0 at T1 (in frame 1) with shoulder pan t1 and wrists 2 and 3 at each
    pair of t5, t6 (k,): elbow up in the first k rows, elbow down in the rest; NaN where it cannot reach."""
    a2, a3 = model.a2, model.a3
    t5, t6 = np.broadcast_arrays(np.atleast_1d(t5), np.atleast_1d(t6))
    c5, s5, c6, s6 = np.cos(t5), np.sin(t5), np.cos(t6), np.sin(t6)
    # Frame 4 = T1 inv(T56) inv(T45), written out: its x axis and origin are all the planar arm needs.
    x, y, z = T1[:3, 0, None], T1[:3, 1, None], T1[:3, 2, None]
    x4 = (x * c6 - y * s6) * c5 - z * s5
    o4 = (x * s6 + y * c6) * model.d5 + (T1[:3, 3] - model.d6 * T1[:3, 2])[:, None]
    px, pz = np.concatenate([o4[0], o4[0]]), np.concatenate([o4[1], o4[1]])
    # In frame 1 the shoulder-elbow plane is x-y (z1 is the shoulder axis): planar 2R + wrist 1.
    c3 = (px * px + pz * pz - a2 * a2 - a3 * a3) / (2 * a2 * a3)
    slack = np.hypot(px, pz) * REACH_ROUNDING_M / (a2 * a3)   # c3's change for REACH_ROUNDING_M of reach
    t3 = np.where(np.abs(c3) > 1.0 + slack, np.nan, np.arccos(np.clip(c3, -1, 1)))
    t3[len(t5):] *= -1.0
    t2 = np.arctan2(pz, px) - np.arctan2(a3 * np.sin(t3), a2 + a3 * np.cos(t3))
    phi4 = np.arctan2(x4[1], x4[0])
    t4 = np.concatenate([phi4, phi4]) - t2 - t3
    return np.column_stack([np.full_like(t2, t1), t2, t3, t4, np.concatenate([t5, t5]), np.concatenate([t6, t6])])


def _nearest_in_family(T1: np.ndarray, t1: float, t5: float, t6: float, half_turn: float, q_ref: np.ndarray,
                       model: Ur10Model, wrist: WristSingularity) -> list:
    """Per elbow branch, the solution with wrist 3 within ``half_turn`` (rad) of t6 nearest q_ref (L1) in
    the limits (see WristSingularity)."""
    lower, upper = np.array(model.lower), np.array(model.upper)
    step = 2 * half_turn / (wrist.samples - 1)
    edges = t6 + np.angle(np.exp(1j * (_reach_edges(T1, model) - t6)))   # nearest t6 by whole turns
    edges = edges[np.abs(edges - t6) <= half_turn]
    first = np.sort(np.concatenate([[t6], t6 + np.linspace(-half_turn, half_turn, wrist.samples), edges]))
    grids = [[first], [first]]          # per elbow branch (up, down): the wrist-3 sub-grids to evaluate
    best, best_cost = [None, None], [np.inf, np.inf]
    zoom = np.linspace(-1.0, 1.0, wrist.zoom)
    for _ in range(wrist.rounds + 1):
        flat = [np.concatenate(g) if g else np.empty(0) for g in grids]
        if not len(flat[0]) + len(flat[1]):
            break   # nothing within reach on either branch
        rows = _arm_rows(T1, t1, t5, np.concatenate(flat), model)
        n0, n = len(flat[0]), len(flat[0]) + len(flat[1])
        for b, candidates in enumerate((rows[:n0], rows[n + n0:])):   # elbow up on grid 0, down on grid 1
            unwrapped, ok = unwrap_rows(candidates, q_ref, lower, upper)
            cost = np.where(ok, np.sum(np.abs(unwrapped - q_ref), axis=1), np.inf)
            i = int(np.argmin(cost))
            if cost[i] <= best_cost[b]:
                best[b], best_cost[b] = candidates[i], cost[i]
            centres = flat[b][_promising(cost, [len(g) for g in grids[b]], wrist.starts)]
            grids[b] = [np.clip(c + step * zoom, t6 - half_turn, t6 + half_turn) for c in centres]
        step = 2 * step / (wrist.zoom - 1)
    return [q for q in best if q is not None]


def _reach_edges(T1: np.ndarray, model: Ur10Model) -> np.ndarray:
    """Wrist-3 angles (rad) where a singular wrist's planar arm is exactly straight or folded: where the
    family's reach begins or ends (a reachable stretch can be narrower than the grid's spacing).

    Frame 4's origin in frame 1's x-y plane is o5 + d5 (x s6 + y c6), with tool0's x and y in that plane;
    its distance from the shoulder-lift axis is |a2 + a3| (straight) or |a2 - a3| (folded) where
    o5 . (x s6 + y c6) = rho sin(t6 + phi) equals k below.
    """
    o5 = T1[:2, 3] - model.d6 * T1[:2, 2]
    a, b = o5 @ T1[:2, 0], o5 @ T1[:2, 1]
    rho, phi = np.hypot(a, b), np.arctan2(b, a)
    edges = []
    for reach in (abs(model.a2 + model.a3), abs(model.a2 - model.a3)):
        k = (reach * reach - o5 @ o5 - model.d5 * model.d5) / (2 * model.d5)
        if rho > 0.0 and abs(k) <= rho + reach * REACH_ROUNDING_M / model.d5:   # a tangent, to rounding
            s = np.arcsin(np.clip(k / rho, -1.0, 1.0))
            edges += [s - phi, np.pi - s - phi]
    return np.array(edges)


def _promising(cost: np.ndarray, sizes: list, starts: int) -> np.ndarray:
    """Indices of costs worth refining: each sub-grid's least cost, and where reach begins or ends in it (the
    nearest member often lies at such an edge, where the elbow is straight); the ``starts`` cheapest."""
    picks, offset = [], 0
    for size in sizes:
        c = cost[offset:offset + size]
        finite = np.isfinite(c)
        edges = finite & ~(np.roll(finite, 1) & np.roll(finite, -1))
        picks.extend(offset + i for i in {int(np.argmin(c)), *np.flatnonzero(edges).tolist()} if finite[i])
        offset += size
    picks.sort(key=lambda i: cost[i])
    return np.array(picks[:starts], dtype=int)


def nearest_solution(T: np.ndarray, q_ref, model: Ur10Model = UR10) -> np.ndarray | None:
    """The IK solution for T inside the limits nearest q_ref (each joint shifted by 2 pi as allowed)."""
    q_ref = np.asarray(q_ref, dtype=float).reshape(-1).tolist()
    best, best_cost = None, math.inf
    lower, upper = model.lower, model.upper
    for q in _solutions(T, model, q_ref, WRIST_SINGULARITY):
        unwrapped, cost = _unwrap_scalar(q, q_ref, lower, upper, best_cost)
        if unwrapped is not None and cost < best_cost:   # the first of equal costs, as argmin picks it
            best, best_cost = unwrapped, cost
    return None if best is None else np.array(best)


def _unwrap_scalar(q, q_ref, lower, upper, bound: float = math.inf) -> tuple:
    """unwrap_near for one solution (6 floats, rad) in scalar math, and its L1 cost from q_ref (by sum(), as
    before: Python 3.12+ sums floats with compensation, so a running total would differ there in the last
    bit); (None, cost) if it does not fit the limits, or as soon as the running total clearly passes
    ``bound`` (the terms are >= 0, so the whole cost would too: that solution cannot be the nearest)."""
    out, terms, cost = [], [], 0.0
    for a, r, lo, hi in zip(q, q_ref, lower, upper):
        d = a - r
        u = r + math.atan2(math.sin(d), math.cos(d))
        if u < lo - _UNWRAP_SNAP_RAD:
            u += 2 * math.pi
        if u > hi + _UNWRAP_SNAP_RAD:
            u -= 2 * math.pi
        if not lo - _UNWRAP_SNAP_RAD <= u <= hi + _UNWRAP_SNAP_RAD:
            return None, cost
        u = min(max(u, lo), hi)
        out.append(u)
        terms.append(abs(u - r))
        cost += terms[-1]
        if cost > bound * (1.0 + 1e-9):     # past any rounding of the two sums: it cannot tie
            return None, cost
    return out, sum(terms)


# A joint (rad) this little outside a limit after the 2 pi shifts is rounding (of a solution at +-2 pi),
# and is put onto the limit; the pose moves by at most about this times the arm's length (1.5 m).
_UNWRAP_SNAP_RAD = 1e-12


def unwrap_near(q, q_ref, lower, upper) -> np.ndarray | None:
    """q with each joint moved by multiples of 2 pi to lie nearest q_ref within [lower, upper]; None if not.

    A joint within 1e-12 rad outside a limit (rounding of a solution at +-2 pi) is clipped onto it, so the
    result lies exactly inside the limits.
    """
    out, ok = unwrap_rows(np.atleast_2d(q), q_ref, lower, upper)
    return out[0] if ok[0] else None


def unwrap_rows(Q: np.ndarray, q_ref, lower, upper) -> tuple:
    """(unwrap_near of each row of Q (n x 6, rad), whether it fits the limits (n,)); NaN rows do not fit."""
    out = q_ref + np.angle(np.exp(1j * (Q - q_ref)))
    out = np.where(out < lower - _UNWRAP_SNAP_RAD, out + 2 * np.pi, out)
    out = np.where(out > upper + _UNWRAP_SNAP_RAD, out - 2 * np.pi, out)
    ok = np.all((out >= lower - _UNWRAP_SNAP_RAD) & (out <= upper + _UNWRAP_SNAP_RAD), axis=1)
    return np.clip(out, lower, upper), ok
