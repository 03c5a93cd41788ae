"""The UR10's numbers and its closed-form kinematics (standard DH, base_link frame, angles in rad).

Forward kinematics is the DH chain; inverse kinematics is the UR family's analytic solution (up to eight
configurations per pose), from which the one nearest the current joints and inside the limits is chosen.
"""

from __future__ import annotations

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
        """Whether joint vector q (rad) lies inside the position limits."""
        return bool(np.all(q >= np.array(self.lower) - 1e-9) and np.all(q <= np.array(self.upper) + 1e-9))


UR10 = Ur10Model()


def in_reach(points, model: Ur10Model = UR10) -> np.ndarray:
    """Per point (n x 3, m, base_link): whether it lies within the arm's length of the shoulder point.

    A cheap necessary condition for tool0 to get there, which spares IK on points too far away.
    """
    shoulder = np.array([0.0, 0.0, model.d1])
    return np.linalg.norm(np.atleast_2d(points) - shoulder, axis=1) <= model.max_reach_m


def _dh_matrix(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def forward(q, model: Ur10Model = UR10) -> np.ndarray:
    """4x4 transform base_link -> tool0 for joint angles q (rad)."""
    T = np.eye(4)
    for theta, (d, a, alpha) in zip(q, model.dh):
        T = T @ _dh_matrix(theta, d, a, alpha)
    return T


def inverse_all(T: np.ndarray, model: Ur10Model = UR10) -> np.ndarray:
    """Every analytic IK solution (n x 6, rad, each in (-pi, pi]) for the tool0 transform T; may be empty."""
    d1, a2, a3, d4, d5, d6 = model.d1, model.a2, model.a3, model.d4, model.d5, model.d6
    R, p = T[:3, :3], T[:3, 3]
    p5 = p - d6 * R[:, 2]
    r = np.hypot(p5[0], p5[1])
    if r < abs(d4):
        return np.empty((0, 6))
    phi = np.arctan2(p5[1], p5[0])
    psi = np.arccos(np.clip(d4 / r, -1.0, 1.0))
    solutions = []
    for t1 in (phi + psi + np.pi / 2, phi - psi + np.pi / 2):
        s1, c1 = np.sin(t1), np.cos(t1)
        c5 = (p[0] * s1 - p[1] * c1 - d4) / d6
        if abs(c5) > 1.0 + 1e-9:
            continue
        for t5 in (np.arccos(np.clip(c5, -1, 1)), -np.arccos(np.clip(c5, -1, 1))):
            s5 = np.sin(t5)
            if abs(s5) < 1e-9:
                t6 = 0.0  # wrist singularity: wrist 1 and 3 align; any split works, take wrist 3 = 0
            else:
                t6 = np.arctan2((-R[0, 1] * s1 + R[1, 1] * c1) / s5, (R[0, 0] * s1 - R[1, 0] * c1) / s5)
            T01 = _dh_matrix(t1, d1, 0.0, np.pi / 2)
            T45 = _dh_matrix(t5, d5, 0.0, -np.pi / 2)
            T56 = _dh_matrix(t6, d6, 0.0, 0.0)
            T14 = np.linalg.inv(T01) @ T @ np.linalg.inv(T45 @ T56)
            px, pz = T14[0, 3], T14[1, 3]
            # In frame 1 the shoulder-elbow plane is x-y (z1 is the shoulder axis): planar 2R + wrist 1.
            c3 = (px * px + pz * pz - a2 * a2 - a3 * a3) / (2 * a2 * a3)
            if abs(c3) > 1.0 + 1e-9:
                continue
            for t3 in (np.arccos(np.clip(c3, -1, 1)), -np.arccos(np.clip(c3, -1, 1))):
                t2 = np.arctan2(pz, px) - np.arctan2(a3 * np.sin(t3), a2 + a3 * np.cos(t3))
                phi4 = np.arctan2(T14[1, 0], T14[0, 0])
                t4 = phi4 - t2 - t3
                solutions.append((t1, t2, t3, t4, t5, t6))
    if not solutions:
        return np.empty((0, 6))
    return np.angle(np.exp(1j * np.array(solutions)))


def nearest_solution(T: np.ndarray, q_ref, model: Ur10Model = UR10) -> np.ndarray | None:
    """The IK solution for T inside the limits nearest q_ref (each joint shifted by 2 pi as allowed)."""
    q_ref = np.asarray(q_ref, dtype=float)
    best, best_cost = None, np.inf
    lower, upper = np.array(model.lower), np.array(model.upper)
    for q in inverse_all(T, model):
        q = unwrap_near(q, q_ref, lower, upper)
        if q is None:
            continue
        cost = float(np.sum(np.abs(q - q_ref)))
        if cost < best_cost:
            best, best_cost = q, cost
    return best


def unwrap_near(q, q_ref, lower, upper) -> np.ndarray | None:
    """q with each joint moved by multiples of 2 pi to lie nearest q_ref within [lower, upper]; None if not."""
    out = q_ref + np.angle(np.exp(1j * (q - q_ref)))
    too_low, too_high = out < lower - 1e-9, out > upper + 1e-9
    out = np.where(too_low, out + 2 * np.pi, out)
    out = np.where(too_high, out - 2 * np.pi, out)
    if np.any(out < lower - 1e-9) or np.any(out > upper + 1e-9):
        return None
    return out
