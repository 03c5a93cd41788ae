"""Every analytic IK solution of many tool0 poses at once, in numpy arrays, equal to kinematics' to rounding.

For bounds over many poses (the catch search's conditioning bound, game.reach.best_manipulabilities), never
for joints a move is sent to: those come from kinematics' scalar IK, bit for bit. The formulas are
kinematics._solutions' (the UR family's closed form: two shoulder pans, two wrists, two elbows); where
rounding can decide whether a solution exists, or the scalar IK searches the wrist singularity's family, a
pose is marked ``doubtful``, and only kinematics.inverse_all's answer counts there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import REACH_ROUNDING_M, Ur10Model

# Within these of an edge, rounding may decide whether a solution exists (the batch and the scalar IK may
# disagree there), or the scalar IK works differently (its family search): the shoulder's cylinder (m,
# |wrist centre from the base axis| - d4), a straight or folded elbow (|cos(elbow)| - 1), and wrist 2 near 0
# or pi (|sin(wrist 2)|; the family search begins at 1e-6). Outside them the batch's joints are within 1e-13
# rad of the scalar IK's (tests/test_fast_paths.py).
DOUBT_SHOULDER_M = 1e-6
DOUBT_ELBOW_COS = 1e-6
DOUBT_WRIST_SIN = 1e-4

SOLUTIONS = 8   # per pose at most: two shoulder pans x two wrists x two elbows

@dataclass(frozen=True)
class Branches:
    """The IK's angles (rad) on every branch as arrays that broadcast to elbow x wrist x pan x n (2 x 2 x 2 x n):
    shoulder pan t1, shoulder lift t2, elbow t3, wrist 2 t5, wrist 3 t6, and phi4 = t2 + t3 + t4 (wrist 1
    is phi4 - t2 - t3); ``ok`` (wrist x pan x n) where the branch has a solution; ``doubtful`` (n,) marks
    the poses where only kinematics.inverse_all is to be trusted (near an edge, see the DOUBT_ constants).
    Not wrapped into (-pi, pi]."""

    t1: np.ndarray
    t2: np.ndarray
    t3: np.ndarray
    phi4: np.ndarray
    t5: np.ndarray
    t6: np.ndarray
    ok: np.ndarray
    doubtful: np.ndarray


def branches(Ts, model: Ur10Model) -> Branches:
    """kinematics._solutions' closed form on n tool0 transforms Ts (n x 4 x 4, base; or their top rows, n x 3
    x 4) at once, each branch an array axis: a few dozen array operations whatever n."""
    T = np.asarray(Ts, dtype=float)
    T = T.reshape(-1, *T.shape[-2:])
    a2, a3, d4, d5, d6 = model.a2, model.a3, model.d4, model.d5, model.d6
    p5x, p5y = T[:, 0, 3] - d6 * T[:, 0, 2], T[:, 1, 3] - d6 * T[:, 1, 2]
    r = np.hypot(p5x, p5y)
    pans = r >= abs(d4) - REACH_ROUNDING_M
    psi = np.arccos(_clip1(d4 / np.where(pans, r, 1.0)))
    t1 = np.arctan2(p5y, p5x) + _SIGNS[:, None] * psi + np.pi / 2                    # pan x n
    (x0, y0, z0, w0), (x1, y1, z1, w1), (xn, yn, zn, _) = _in_frame1(T, t1, model)   # pan x n each
    s5_abs = np.hypot(xn, yn)
    sign = _SIGNS[:, None, None]                                                      # wrist x pan x n
    t5, t6 = np.arctan2(sign * s5_abs, zn), np.arctan2(-sign * yn, sign * xn)
    c5, s5, c6, s6 = np.cos(t5), np.sin(t5), np.cos(t6), np.sin(t6)
    phi4 = np.arctan2((x1 * c6 - y1 * s6) * c5 - z1 * s5, (x0 * c6 - y0 * s6) * c5 - z0 * s5)
    px = (x0 * s6 + y0 * c6) * d5 + (w0 - d6 * z0)
    pz = (x1 * s6 + y1 * c6) * d5 + (w1 - d6 * z1)
    c3 = (px * px + pz * pz - a2 * a2 - a3 * a3) / (2 * a2 * a3)
    ok = pans & (np.abs(c3) <= 1.0) if a2 * a3 > 0.0 else np.zeros(c3.shape, dtype=bool)
    t3 = _SIGNS[:, None, None, None] * np.arccos(_clip1(c3))                          # elbow x wrist x pan x n
    t2 = np.arctan2(pz, px) - np.arctan2(a3 * np.sin(t3), a2 + a3 * np.cos(t3))
    doubtful = (np.abs(r - abs(d4)) <= DOUBT_SHOULDER_M) | np.any(pans & (s5_abs < DOUBT_WRIST_SIN), axis=0) \
        | np.any(pans & (np.abs(np.abs(c3) - 1.0) <= DOUBT_ELBOW_COS), axis=(0, 1)) | (a2 * a3 <= 0.0)
    return Branches(t1, t2, t3, phi4, t5, t6, ok, doubtful)     # (a2 a3 > 0 is the reach test's, the UR family's)


_SIGNS = np.array([1.0, -1.0])
_COS_ALPHA1, _SIN_ALPHA1 = float(np.cos(np.pi / 2)), float(np.sin(np.pi / 2))


def _clip1(x: np.ndarray) -> np.ndarray:
    """x clipped into [-1, 1] (np.clip's own overhead is most of its cost on these small arrays)."""
    return np.minimum(np.maximum(x, -1.0), 1.0)


def _in_frame1(T: np.ndarray, t1: np.ndarray, model: Ur10Model) -> tuple:
    """Rows 0-2 of the transforms T (n x 4 x 4) in frame 1 for each shoulder pan t1 (pan x n), as three
    4-tuples of pan x n arrays (the x, y, z and translation columns): the inverse of joint 1's DH matrix
    times T, written out."""
    ca, sa = _COS_ALPHA1, _SIN_ALPHA1
    ct, st = np.cos(t1)[..., None], np.sin(t1)[..., None]                            # pan x n x 1
    r0, r1, r2 = T[:, 0, :], T[:, 1, :], T[:, 2, :]                                  # n x 4 each
    across = st * r0 - ct * r1
    rows = (ct * r0 + st * r1, sa * r2 - ca * across, sa * across + ca * r2)         # pan x n x 4 each
    rows[1][..., 3] -= sa * model.d1
    rows[2][..., 3] -= ca * model.d1
    return tuple(tuple(row[..., k] for k in range(4)) for row in rows)
