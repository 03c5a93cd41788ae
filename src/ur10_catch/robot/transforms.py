"""Rigid transforms: the Pose record and quaternion / rotation-matrix helpers (quaternions x, y, z, w)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import MoveRefused


@dataclass(frozen=True)
class Pose:
    """A tool0 pose in base: ``position`` (x, y, z) in m, ``orientation`` quaternion (x, y, z, w)."""

    position: np.ndarray
    orientation: np.ndarray

    @staticmethod
    def from_matrix(T: np.ndarray) -> Pose:
        """The pose of a 4x4 homogeneous transform."""
        return Pose(np.array(T[:3, 3], dtype=float), matrix_to_quat(T[:3, :3]))

    def matrix(self) -> np.ndarray:
        """This pose as a 4x4 homogeneous transform (built in one array from quat_to_matrix's entries)."""
        (r0, r1, r2), (px, py, pz) = _rotation_rows(self.orientation), np.asarray(self.position, dtype=float).tolist()
        return np.array([[*r0, px], [*r1, py], [*r2, pz], [0.0, 0.0, 0.0, 1.0]])

    @property
    def hand(self) -> np.ndarray:
        """The hand vector: tool0's +z axis in base (unit)."""
        return quat_to_matrix(self.orientation)[:, 2]


def checked_pose(position, orientation) -> Pose:
    """A Pose from raw numbers, normalising the quaternion; refuses NaN/inf and a zero or subnormal quaternion.

    The quaternion is scaled by its largest |component| before its norm is taken, so that neither 1e200
    (the squares overflow) nor 1e-300 (they underflow) lose the direction asked for.
    """
    p = np.asarray(position, dtype=float).reshape(-1)
    q = np.asarray(orientation, dtype=float).reshape(-1)
    if p.shape != (3,) or q.shape != (4,):
        raise MoveRefused("a pose needs 3 position values and 4 quaternion values")
    if not all(map(math.isfinite, [*p.tolist(), *q.tolist()])):
        raise MoveRefused("the pose contains NaN or infinite values")
    largest = max(map(abs, q.tolist()))
    if largest == 0.0:
        raise MoveRefused("the orientation quaternion is zero")
    if largest < _TINY:
        raise MoveRefused(f"the orientation quaternion is too small to give a direction (largest |component| "
                          f"{largest:.3g} is subnormal)")
    q = q / largest
    return Pose(p, q / _norm(q))


_TINY = float(np.finfo(float).tiny)


def _norm(v: np.ndarray) -> float:
    """np.linalg.norm of a 1-D float array without its dispatch: sqrt of the dot product, as it computes it."""
    return math.sqrt(v.dot(v))


def quat_to_matrix(q) -> np.ndarray:
    """3x3 rotation matrix of a unit quaternion (x, y, z, w)."""
    return np.array(_rotation_rows(q))


def _rotation_rows(q) -> tuple:
    """quat_to_matrix's rows as tuples of floats (scalar math: the same IEEE operations as on numpy scalars)."""
    x, y, z, w = np.asarray(q, dtype=float).tolist()
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a 3x3 rotation matrix, with w >= 0 (Shepperd's method).

    In scalar math, bit for bit numpy's scalars; what only numpy can give (a division by zero or the root of a
    negative number, of a matrix that is no rotation) is left to ``_matrix_to_quat_numpy``.
    """
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = np.asarray(R, dtype=float)[:3, :3].tolist()
    tr = r00 + r11 + r22
    try:
        if tr > 0:
            s = 2.0 * math.sqrt(tr + 1.0)
            q = [(r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s, 0.25 * s]
        elif r00 > r11 and r00 > r22:
            s = 2.0 * math.sqrt(1.0 + r00 - r11 - r22)
            q = [0.25 * s, (r01 + r10) / s, (r02 + r20) / s, (r21 - r12) / s]
        elif r11 > r22:
            s = 2.0 * math.sqrt(1.0 + r11 - r00 - r22)
            q = [(r01 + r10) / s, 0.25 * s, (r12 + r21) / s, (r02 - r20) / s]
        else:
            s = 2.0 * math.sqrt(1.0 + r22 - r00 - r11)
            q = [(r02 + r20) / s, (r12 + r21) / s, 0.25 * s, (r10 - r01) / s]
    except (ZeroDivisionError, ValueError):
        return _matrix_to_quat_numpy(np.asarray(R, dtype=float))
    q = np.array(q)
    q /= _norm(q)
    return -q if q[3] < 0 else q


def _matrix_to_quat_numpy(R: np.ndarray) -> np.ndarray:
    """matrix_to_quat on numpy scalars (inf and NaN where Python's floats raise)."""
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


def axis_rotation(axis: int, angle_rad: float) -> np.ndarray:
    """3x3 rotation by ``angle_rad`` about the x (0), y (1) or z (2) axis."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = np.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> float:
    """The angle (rad) of the rotation that takes Ra to Rb."""
    c = (np.trace(Ra.T @ Rb) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def slerp(qa: np.ndarray, qb: np.ndarray, s: float) -> np.ndarray:
    """Spherical interpolation between unit quaternions, s in [0, 1], along the shorter arc."""
    d = float(np.dot(qa, qb))
    if d < 0:
        qb, d = -qb, -d
    if d > 0.9995:
        q = qa + s * (qb - qa)
        return q / np.linalg.norm(q)
    theta = np.arccos(d)
    return (np.sin((1 - s) * theta) * qa + np.sin(s * theta) * qb) / np.sin(theta)


def frame_with_z(z_axis, roll_rad: float = 0.0) -> np.ndarray:
    """A rotation matrix whose +z is ``z_axis``; ``roll_rad`` turns the frame about that axis."""
    z = np.asarray(z_axis, dtype=float)
    z = z / np.linalg.norm(z)
    helper = (1.0, 0.0, 0.0) if abs(z[0]) < 0.9 else (0.0, 1.0, 0.0)
    x = np.array(_cross(helper, z.tolist()))
    x /= np.linalg.norm(x)
    y = _cross(z.tolist(), x.tolist())
    R = np.column_stack([x, y, z])
    return R @ axis_rotation(2, roll_rad)


def frames_with_z(z_axes) -> np.ndarray:
    """frame_with_z (no roll) of each of n axes (n x 3) in one batch: n x 3 x 3, equal to it to rounding (its
    cross products in numpy's array arithmetic), for bounds over many poses, not for a pose a move is sent to."""
    z = np.asarray(z_axes, dtype=float).reshape(-1, 3)
    z = z / np.linalg.norm(z, axis=1, keepdims=True)
    zx, zy, zz = z[:, 0], z[:, 1], z[:, 2]
    along_x = np.abs(zx) < 0.9                                   # helper x (else y), as frame_with_z picks it
    x = np.stack([np.where(along_x, 0.0, zz), np.where(along_x, -zz, 0.0), np.where(along_x, zy, -zx)], axis=1)
    x /= np.sqrt(np.sum(x * x, axis=1, keepdims=True))
    xx, xy, xz = x[:, 0], x[:, 1], x[:, 2]
    y = np.stack([zy * xz - zz * xy, zz * xx - zx * xz, zx * xy - zy * xx], axis=1)   # z x x
    return np.stack([x, y, z], axis=2)


def _cross(a, b) -> tuple:
    """a x b of two 3-sequences of floats: np.cross's operations in scalar math, without its array overhead."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def rotvec_to_quat(rotvec) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a rotation vector (axis * angle, rad); exact near zero too."""
    v = np.asarray(rotvec, dtype=float).reshape(3)
    angle = float(np.linalg.norm(v))
    if angle < 1e-6:   # sin(a/2)/a by its series: no 0/0, and exact to double precision here
        half_sinc = 0.5 - angle * angle / 48.0
    else:
        half_sinc = np.sin(angle / 2.0) / angle
    q = np.append(v * half_sinc, np.cos(angle / 2.0))
    return q / np.linalg.norm(q)


def quat_product(a, b) -> tuple:
    """The Hamilton product a b of quaternions (x, y, z, w), renormalised: b's rotation after a's, in a's frame
    (scalar math, for speed)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    q = (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
         aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def quat_to_rotvec(q) -> np.ndarray:
    """Rotation vector (axis * angle, rad, angle in [0, pi]) of a quaternion (x, y, z, w; normalised here)."""
    q = np.asarray(q, dtype=float).reshape(4)
    q = q / np.linalg.norm(q)
    if q[3] < 0.0:     # q and -q are one rotation: take the one turning at most pi
        q = -q
    n = float(np.linalg.norm(q[:3]))
    if n < 1e-9:       # angle / sin(angle / 2) -> 2 / w as the angle goes to zero
        return 2.0 * q[:3] / q[3]
    return q[:3] * (2.0 * np.arctan2(n, q[3]) / n)


def pose_from_urscript(values) -> Pose:
    """The Pose of a URScript pose p[x, y, z, rx, ry, rz] (m; rotation vector in rad, base frame)."""
    v = np.asarray(values, dtype=float).reshape(-1)
    if v.shape != (6,):
        raise MoveRefused(f"a URScript pose needs 6 values, got {v.size}")
    if not np.all(np.isfinite(v)):
        raise MoveRefused("the pose contains NaN or infinite values")
    return Pose(v[:3].copy(), rotvec_to_quat(v[3:]))


def pose_to_urscript(pose: Pose) -> list:
    """The URScript pose [x, y, z, rx, ry, rz] (m, rad) of a Pose, as plain floats."""
    return [float(x) for x in (*pose.position, *quat_to_rotvec(pose.orientation))]
