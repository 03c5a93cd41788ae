"""What only the tests ask of the product: views over its internals, kept here so that the package ships no
function that nothing in it calls.

- ``cubic_real_roots``: every real root of the closest-approach cubics, from feedback's own root finder;
- ``errors_pairs``: the errors of K (throw, pose) pairs, from feedback's own closest approach and angle;
- ``closest_time``: when a throw passes nearest a point;
- ``pose_list``: a Pose as seven plain floats, for equality checks;
- ``catch_scores``: a posterior's catch score of N tool poses;
- ``inverse_batch``: every IK solution of many poses at once, from batched_ik's branches;
- ``urdf_link_pose``: a link's frame as pybullet computes it from the URDF, the independent answer our
  kinematics is held to.
"""

from __future__ import annotations

import numpy as np

from ur10_catch.game import feedback
from ur10_catch.game.throws import Throw, fall_time
from ur10_catch.robot import batched_ik
from ur10_catch.robot.bullet import BulletScene
from ur10_catch.robot.kinematics import Ur10Model
from ur10_catch.robot.transforms import Pose


def cubic_real_roots(a, b, c) -> np.ndarray:
    """Real roots (3 x ...; NaN where absent) of t^3 + a t^2 + b t + c: feedback's closed form, Newton-polished."""
    shape = np.broadcast(a, b, c).shape
    first, three, others = feedback._cubic_roots(*(np.reshape(x, (-1, 1)) for x in np.broadcast_arrays(a, b, c)))
    roots = np.full((3, first.size), np.nan)
    roots[0], roots[1:, three] = first.ravel(), others
    return roots.reshape((3,) + shape)


def errors_pairs(launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """The errors of K (throw, pose) pairs (launch points, velocities, tool positions, hands K x 3 each): the
    distances (K, m) and angles (K, deg), by feedback's own steps taken pair by pair."""
    p0, v = np.atleast_2d(launch_points), np.atleast_2d(velocities)
    q, h = np.atleast_2d(np.asarray(points, dtype=float)), np.atleast_2d(np.asarray(hands, dtype=float))
    r = [p0[:, i:i + 1] - q[:, i:i + 1] for i in range(3)]                            # K x 1 each, m
    vx, vy, vz = v[:, 0:1], v[:, 1:2], v[:, 2:3]
    t, distance = feedback._closest(*r, vx, vy, vz, fall_time(p0[:, 2:3], vz, gravity_mps2), gravity_mps2)
    angle = feedback._angle(vx, vy, vz - gravity_mps2 * t, h[:, 0:1], h[:, 1:2], h[:, 2:3])
    return distance[:, 0], angle[:, 0]


def closest_time(throw: Throw, point) -> float:
    """The time (s) in [0, flight time] at which the object is nearest ``point`` (m), exactly."""
    t, _ = feedback.closest_approach(throw.launch_point, throw.launch_velocity, throw.gravity_mps2, point)
    return float(t[0, 0])


def pose_list(pose: Pose) -> list:
    """[x, y, z, qx, qy, qz, qw] as plain floats."""
    return [float(v) for v in (*pose.position, *pose.orientation)]


def catch_scores(posterior, positions, hands, catch, soft: float, sample: int) -> np.ndarray:
    """A posterior's catch score of N tool poses: the weighted mean over (up to ``sample``) particles of
    clip(min(1 - d / d_max, 1 - a / a_max) / soft, 0, 1): 1 well inside both thresholds, 0 outside."""
    w, _, caught = posterior.catch_matrix(positions, hands, catch, soft, sample)
    return w @ caught


def inverse_batch(Ts, model: Ur10Model) -> tuple:
    """(Q, doubtful) for n tool0 transforms Ts (n x 4 x 4, base): Q (n x 8 x 6, rad, not wrapped) holds each
    pose's solutions from batched_ik.branches, NaN rows where a pan, wrist and elbow combination has none;
    ``doubtful`` (n,) marks the poses where only kinematics.inverse_all is to be trusted."""
    b = batched_ik.branches(Ts, model)
    shape = b.t3.shape     # elbow x wrist x pan x n
    Q = np.stack([np.broadcast_to(a, shape) for a in (b.t1, b.t2, b.t3, b.phi4 - b.t2 - b.t3, b.t5, b.t6)], axis=-1)
    Q = np.where(np.broadcast_to(b.ok, shape)[..., None], Q, np.nan)              # elbow x wrist x pan x n x 6
    return np.moveaxis(Q, 3, 0).reshape(shape[-1], batched_ik.SOLUTIONS, 6), b.doubtful


def urdf_link_pose(scene: BulletScene, link: str) -> Pose:
    """The URDF frame of ``link`` in base (the scene's world frame) at the scene's current joints, as pybullet
    computes it (reads the scene's client and link table)."""
    index = scene._link_index[link]
    if index == -1:
        pos, orn = scene._p.getBasePositionAndOrientation(scene.robot)
    else:
        state = scene._p.getLinkState(scene.robot, index, computeForwardKinematics=True)
        pos, orn = state[4], state[5]
    return Pose(np.array(pos), np.array(orn))
