"""Where to put the hand: reachable, collision-free joint targets, for probe poses and for catch poses.

Uses the robot's own model only: closed-form IK, the strategy's own BulletScene for collision checks of
the goal and of the straight joint path to it (the simulation refuses colliding moves; checking first
saves a refused move), and manipulability to keep away from badly conditioned configurations.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import islice

import numpy as np

from ...config import MotionConfig
from ...game.profiles import DEFAULT_PROFILE, Profile
from ...game.reach import MANIPULABILITY_BOUND, at_least, best_manipulabilities, manipulabilities, manipulability
from ...game.throws import Throw
from ...robot import kinematics
from ...robot.bullet import BulletScene
from ...robot.kinematics import Ur10Model
from ...robot.motion import sampled_segment


@dataclass(frozen=True)
class AimConfig:
    """Catch-pose search on a fitted throw.

    ``samples`` flight times from the launch down to ``min_height_m`` above the floor; a candidate's cost
    is its largest joint change (rad, what a movej's time follows); the cheapest one whose manipulability
    is at least ``min_manipulability`` (m^3; about 0.3 at the start pose, 0 at a singularity) and whose
    path is collision-free wins. Catch poses near the base's axis (short coursework throws) are only reached
    worse conditioned: when none is well conditioned, ``fallback_manipulability`` is the bar instead.
    """

    samples: int = 16
    min_height_m: float = 0.2
    min_manipulability: float = 0.1
    fallback_manipulability: float = 0.005
    check_step_rad: float = MotionConfig().check_step_rad   # joint step of the path check, as the simulation's
    max_checked: int = 12            # candidates collision-checked before giving up
    max_tried: int = 40              # catch poses (in a given order) tried for IK before giving up


@dataclass(frozen=True)
class Target:
    """Joints (rad) putting tool0 at ``position`` (m) with the hand along ``hand``; ``t_s``: flight time aimed at."""

    position: np.ndarray
    hand: np.ndarray
    joints: np.ndarray
    t_s: float = float("nan")


class Aim:
    """Finds joint targets that the arm reaches from where it is without collision.

    Only tool0's position and hand vector matter to the feedback. Where the hand is tool0's +z (profile
    exact), neither depends on wrist 3, so every target keeps wrist 3 where it is: the roll costs no motion.
    Where it is not (coursework's -R^T z), the rolls that keep the hand are tried (``rolls`` of them).
    """

    def __init__(self, scene: BulletScene, model: Ur10Model = kinematics.UR10, config: AimConfig = AimConfig(),
                 profile: Profile = DEFAULT_PROFILE, rolls: int = 8):
        self.scene = scene
        self.model = model
        self.config = config
        self.profile = profile
        self._rolls = [0.0] if profile.hand_is_tool_z else np.linspace(0.0, 2 * np.pi, rolls, endpoint=False)
        self._lower, self._upper = np.array(model.lower), np.array(model.upper)

    def solutions(self, position, hand, q_now) -> list:
        """In-limit IK solutions for tool0 at ``position`` with the hand along ``hand``, cheapest move first."""
        Ts = self._transforms([position], [hand])
        return self._solved(Ts[0], self._may_solve(Ts)[0], q_now)

    def _transforms(self, positions, hands) -> np.ndarray:
        """Tool0 transforms (n x rolls x 4 x 4) at n positions (m) with the hands along n ``hands``, a roll each."""
        Ts = np.repeat(np.eye(4)[None, None], len(positions), axis=0).repeat(len(self._rolls), axis=1)
        Ts[:, :, :3, 3] = np.reshape(positions, (-1, 1, 3))
        for i, hand in enumerate(hands):
            Ts[i, :, :3, :3] = self.profile.catch_rotations(hand, self._rolls)
        return Ts

    def _solved(self, Ts, may, q_now) -> list:
        """solutions() of one pose's roll transforms Ts (rolls x 4 x 4), from the rolls where ``may`` (rolls,):
        kinematics.may_solve's, or first_catch's bounds."""
        if not np.any(may):
            return []
        q_now = np.asarray(q_now, dtype=float)
        Q = kinematics.inverse_all_many(Ts[may], self.model, q_now)
        if self.profile.hand_is_tool_z:
            Q[:, 5] = q_now[5]
        Q, fits = kinematics.unwrap_rows(Q, q_now, self._lower, self._upper)   # row by row: unwrap_near's
        Q = Q[fits]
        return list(Q[np.argsort(np.max(np.abs(Q - q_now), axis=1), kind="stable")])   # by _travel, stably

    def _may_solve(self, Ts) -> np.ndarray:
        """kinematics.may_solve of roll transforms Ts (n x rolls x 4 x 4), n x rolls; with one roll a pose
        (a hand along tool0's +z) all True: the test cost more than the IK it would spare there."""
        if Ts.shape[1] == 1:
            return np.ones(Ts.shape[:2], dtype=bool)
        return kinematics.may_solve(Ts.reshape(-1, 4, 4), self.model).reshape(Ts.shape[:2])

    def path_free(self, q_now, q_goal) -> bool:
        """Whether the straight joint path q_now -> q_goal (rad) is free of self- and floor collision."""
        path = sampled_segment(np.asarray(q_now, dtype=float), q_goal, self.config.check_step_rad)
        return self.scene.first_collision(path) is None

    def reach(self, position, hand, q_now) -> Target | None:
        """The cheapest collision-free target with tool0 at ``position`` and the hand along ``hand``, or None."""
        q_now = np.asarray(q_now, dtype=float)
        candidates = [Target(position, hand, q) for q in self.solutions(position, hand, q_now)]
        return self._first_good(candidates, q_now, conditioned=False)

    def catch_target(self, throw: Throw, q_now) -> Target | None:
        """A collision-free, well-conditioned target on ``throw`` with the hand along the flight: short move."""
        q_now = np.asarray(q_now, dtype=float)
        times, points, directions = self.profile.flight_targets(throw, self.config.samples, self.config.min_height_m)
        near = kinematics.in_reach(points, self.model)
        candidates = []
        for t, position, hand in zip(times[near], points[near], directions[near]):
            candidates.extend(Target(position, hand, q, float(t)) for q in self.solutions(position, hand, q_now))
        return self._first_good(candidates, q_now, conditioned=True)

    def first_catch(self, positions, hands, times, q_now) -> Target | None:
        """The first of these catch poses (in the order given: best first) that the arm reaches, well
        conditioned and collision-free; each pose's cheapest IK solution first. Checks a few; with none
        well conditioned, the first one reached at the fallback conditioning.

        The tried poses' rolls are bounded first, in one batch (_roll_bounds): only the rolls that may reach
        the bar are solved, and a pose with none is passed over, as its solutions would add no candidate
        there. That spares most of the search's IK on coursework, where most poses tried are reached only
        badly conditioned; the candidates left keep their order (by travel, stably), so the same one wins."""
        c = self.config
        tried = list(zip(positions, hands, times))[:c.max_tried]
        bounds = self._roll_bounds([p for p, _, _ in tried], [h for _, h, _ in tried])
        seen: dict = {}       # pose index: the rolls solved, their candidates and manipulabilities (both bars ask)
        target = self._first_catch(tried, bounds, q_now, c.min_manipulability, seen)
        if target is None and c.fallback_manipulability < c.min_manipulability:
            target = self._first_catch(tried, bounds, q_now, c.fallback_manipulability, seen)
        return target

    def _first_catch(self, tried: list, bounds: np.ndarray, q_now, min_manipulability: float,
                     seen: dict) -> Target | None:
        """first_catch at one conditioning bar (m^3) over the (position, hand, time) poses ``tried`` and their
        rolls' ``bounds``; ``seen`` keeps each pose's solutions and manipulabilities (in one batch, decided as
        the scalar's: reach.at_least) for the next bar, which solves the rolls still missing."""
        q_now = np.asarray(q_now, dtype=float)
        checked = 0
        for i, (position, hand, t) in enumerate(tried):
            rolls = bounds[i] >= min_manipulability - MANIPULABILITY_BOUND
            if not rolls.any():
                continue
            if i not in seen or np.any(rolls & ~seen[i][0]):
                solutions = self._solved(self._transforms([position], [hand])[0], rolls, q_now)
                seen[i] = (rolls, [Target(position, hand, q, float(t)) for q in solutions],
                           manipulabilities(np.reshape(solutions, (-1, 6)), self.model))
            _, candidates, rated = seen[i]
            good = list(islice((c for c, m in zip(candidates, rated)
                                if at_least(c.joints, m, min_manipulability, self.model)), 2))
            for target in good:
                if self.path_free(q_now, target.joints):
                    return target
            checked += bool(good)
            if checked >= self.config.max_checked:
                break
        return None

    def _roll_bounds(self, positions, hands) -> np.ndarray:
        """Per pose and roll (n x rolls): reach.best_manipulabilities of its transform (-inf: no IK solution,
        +inf: in doubt), all in one batch. With one roll a pose (a hand along tool0's +z) all +inf: there the
        batch cost more than the IK it would spare."""
        if len(self._rolls) == 1 or not len(positions):
            return np.full((len(positions), len(self._rolls)), np.inf)
        rows = np.empty((len(positions), len(self._rolls), 3, 4))                    # the transforms' top rows
        rows[..., :3] = self.profile.catch_rotations_many(hands, self._rolls)
        rows[..., 3] = np.reshape(positions, (-1, 1, 3))
        return best_manipulabilities(rows.reshape(-1, 3, 4), self.model).reshape(len(positions), -1)

    def _first_good(self, candidates: list, q_now: np.ndarray, conditioned: bool) -> Target | None:
        """The cheapest candidate that is well conditioned (if asked) and collision-free, checking a few."""
        checked = 0
        for target in sorted(candidates, key=lambda c: _travel(c.joints, q_now)):
            if conditioned and manipulability(target.joints, self.model) < self.config.min_manipulability:
                continue
            if self.path_free(q_now, target.joints):
                return target
            checked += 1
            if checked >= self.config.max_checked:
                break
        return None


def _travel(q, q_now) -> float:
    """The largest joint change (rad): what a movej's duration follows."""
    return float(np.max(np.abs(q - q_now)))
