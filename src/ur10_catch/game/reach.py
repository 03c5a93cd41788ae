"""Where the arm can catch: configurations that put tool0 on a trajectory with the hand along the flight.

Used by the simulation to hand out only catchable throws; the model strategy's aim reuses its conditioning
measure (manipulability).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..config import CatchConfig, ReachConfig
from ..robot import batched_ik, kinematics, workspace
from ..robot.bullet import BulletScene
from ..robot.kinematics import Ur10Model
from ..robot.transforms import Pose
from .profiles import DEFAULT_PROFILE, Profile
from .throws import Throw


@dataclass(frozen=True)
class CatchOption:
    """A catch configuration: flight time t (s), the tool0 pose there and joints q (rad)."""

    t_s: float
    pose: Pose
    joints: np.ndarray


def manipulability(q, model: Ur10Model) -> float:
    """Yoshikawa's measure sqrt(det(J J^T)) (m^3) of the positional Jacobian: larger is better conditioned."""
    J = kinematics.position_jacobian(q, model)
    return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))


def manipulabilities(Q, model: Ur10Model) -> np.ndarray:
    """manipulability (m^3) of n joint vectors Q (n x 6, rad) in one batch (kinematics.position_manipulabilities,
    a closed form): equal to it to rounding, so a decision against a bar should take ``manipulability`` itself
    within MANIPULABILITY_ROUNDING of it (``at_least``)."""
    return kinematics.position_manipulabilities(Q, model)


# Bounds |manipulabilities - manipulability| (m^3) with a wide margin: measured below 2e-13 over the
# joint space, singular and limit configurations included (tests/test_fast_paths.py).
MANIPULABILITY_ROUNDING = 1e-9


def at_least(q, batched: float, bar: float, model: Ur10Model) -> bool:
    """manipulability(q) >= bar (m^3), decided on its batched value where that is farther from the bar than
    its rounding can reach, else on manipulability itself: the same decision, for one scalar Jacobian in
    a thousand or fewer."""
    if abs(batched - bar) > MANIPULABILITY_ROUNDING:
        return batched >= bar
    return manipulability(q, model) >= bar


def best_manipulabilities(Ts, model: Ur10Model) -> np.ndarray:
    """Per tool0 transform (n x 4 x 4, base): the greatest manipulability (m^3) among its IK solutions, to
    within MANIPULABILITY_BOUND of the scalar IK's and manipulability's; -inf where it has none, +inf where
    only the scalar IK can tell (batched_ik's doubtful poses). Joint limits are ignored: an upper bound for
    the solutions within them. In one batch, for pruning many poses: a pose whose bound is below a bar by
    more than MANIPULABILITY_BOUND has no solution at the bar (tests/test_fast_paths.py)."""
    b = batched_ik.branches(Ts, model)
    m = kinematics.manipulabilities_at(b.t2, b.t2 + b.t3, b.phi4, b.t5, model)        # elbow x wrist x pan x n
    best = np.where(b.ok, m, -np.inf).reshape(batched_ik.SOLUTIONS, -1).max(axis=0)
    return np.where(b.doubtful, np.inf, best)


# Bounds |best_manipulabilities - the scalar IK's greatest manipulability| (m^3) outside the doubtful poses,
# with a wide margin: measured below 1e-14 over random, singular and limit poses (tests/test_fast_paths.py),
# where the batch's joints are within 1e-13 rad of the scalar IK's and manipulability changes by at most a
# few m^3 a rad.
MANIPULABILITY_BOUND = 1e-7


class Reach:
    """Finds collision-free, in-limit joint solutions for catch poses along a throw, as ``profile`` measures
    the errors (its flight directions and hand vector). ``catch`` gives the catch rule's thresholds and mode
    each time an option is judged: the World passes its own (``~distance_only`` may change it at run time);
    alone, CatchConfig's defaults."""

    def __init__(self, scene: BulletScene, model: Ur10Model = kinematics.UR10,
                 config: ReachConfig = ReachConfig(), profile: Profile = DEFAULT_PROFILE,
                 catch: Callable[[], CatchConfig] = CatchConfig):
        self.scene = scene
        self.model = model
        self.config = config
        self.profile = profile
        self.catch = catch

    def free_solutions(self, pose: Pose, q_ref=None) -> list:
        """Every in-limit, collision-free IK solution for ``pose``, each unwrapped nearest ``q_ref``."""
        q_ref = np.zeros(6) if q_ref is None else np.asarray(q_ref, dtype=float)
        lower, upper = np.array(self.model.lower), np.array(self.model.upper)
        found = []
        for q in kinematics.inverse_all(pose.matrix(), self.model, q_ref):
            q = kinematics.unwrap_near(q, q_ref, lower, upper)
            if q is not None and self.scene.is_free(q):
                found.append(q)
        return found

    def catch_poses(self, point, direction) -> list:
        """Poses at ``point`` (m) with the hand along ``direction``, one per roll about the hand axis."""
        rolls = np.linspace(0.0, 2 * np.pi, self.config.rolls, endpoint=False)
        return [Pose.from_matrix(_transform(R, point)) for R in self.profile.catch_rotations(direction, rolls)]

    def options(self, throw: Throw, q_ref=None, first_only: bool = False) -> list:
        """Catch options along the flight (evenly spread, launch to the floor), each checked with the
        profile's own errors at the joints' forward kinematics. Points and poses that certainly have no IK
        solution (``workspace``) are skipped without solving: they would add no option."""
        targets = self.profile.flight_targets(throw, self.config.samples_along_flight)
        near = self._points_may_be_caught(targets[1], targets[2])
        found = []
        for t, point, direction in zip(*(a[near] for a in targets)):
            for pose in self._solvable(self.catch_poses(point, direction)):
                for q in self.free_solutions(pose, q_ref):
                    if not self._catches(throw, q):
                        continue
                    found.append(CatchOption(float(t), pose, q))
                    if first_only:
                        return found
        return found

    def _points_may_be_caught(self, points, directions) -> np.ndarray:
        """Per flight point (n x 3, m) and direction (n x 3): False where no catch pose has an IK solution.

        Where the hand is tool0's +z, every roll shares the wrist centre, so the whole point is ruled out at
        once; otherwise only points too far for any orientation are.
        """
        if not self.profile.hand_is_tool_z:
            return workspace.point_may_be_reached(points, self.model)
        with np.errstate(invalid="ignore", divide="ignore"):
            tool_z = np.asarray(directions, dtype=float) / np.linalg.norm(directions, axis=1)[:, None]
        undefined = ~np.all(np.isfinite(tool_z), axis=1)     # a zero direction: leave it to the IK
        return workspace.may_have_ik(points, tool_z, self.model) | undefined

    def _solvable(self, poses: list) -> list:
        """The poses not ruled out by ``workspace.may_have_ik``: the others have no IK solution to try."""
        matrices = [pose.matrix() for pose in poses]
        keep = workspace.may_have_ik([T[:3, 3] for T in matrices], [T[:3, 2] for T in matrices], self.model)
        return [pose for pose, k in zip(poses, keep) if k]

    def _catches(self, throw: Throw, q) -> bool:
        return self.profile.measure(throw, Pose.from_matrix(kinematics.forward(q, self.model)), self.catch()).caught

    def is_catchable(self, throw: Throw) -> bool:
        """Whether some point of the throw can be reached with the hand along the flight."""
        return bool(self.options(throw, first_only=True))


def _transform(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T
