"""The coursework's strategy: the best home waypoint, then greedy coordinate loops (Table 1), then rotations.

Faithful to the report, including its log lines (Figures 8 and 9) and its known limitation (a step
back can leave the error slightly higher), which the move budget keeps from hanging.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import CatchConfig
from ..game.arm import Arm
from ..game.feedback import MoveResult
from ..robot.transforms import Pose, frame_with_z, matrix_to_quat
from .base import Log, Strategy, ThrowCaught

# (while distance error > threshold m, step forward m, step back m): the report's Table 1.
TABLE_1 = ((0.25, 0.10, -0.20), (0.10, 0.05, -0.10), (0.05, 0.02, -0.04))


def home_pose(position, hand) -> Pose:
    """A home waypoint: tool0 at ``position`` (m) with the hand vector along ``hand``."""
    return Pose(np.array(position, dtype=float), matrix_to_quat(frame_with_z(hand)))


# The four home waypoints, tool0 facing +X, -X, +Y and -Y (the report's Figures 4-7), in front of the
# robot at 0.6 m height: close to where throws are reachable (catch points: median y 0.71 m, z 0.71 m),
# leaving the wrist room to rotate. Higher homes (z = 1.0-1.2 m) caught markedly fewer throws.
HOMES = (
    home_pose((0.3, 0.6, 0.6), (1, 0, 0)),
    home_pose((-0.3, 0.6, 0.6), (-1, 0, 0)),
    home_pose((0.0, 0.5, 0.6), (0, 1, 0)),
    home_pose((0.0, 0.8, 0.6), (0, -1, 0)),
)
HOME_3 = 2  # facing +Y: the report's final choice

# The report's final home (home 3, facing +Y), as joints (rad), and the other three: the same arm turned
# about the base axis to face +X, -X and -Y. With the course's model (profile coursework) the flight starts
# above the base and falls forward: these are the homes the report's strategy was tuned on.
COURSE_HOME_3 = (1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031)
COURSE_HOMES = tuple((pan, *COURSE_HOME_3[1:]) for pan in (0.0, np.pi, COURSE_HOME_3[0], -np.pi / 2))
HOMES_BY_PROFILE = {"exact": HOMES, "coursework": COURSE_HOMES}
HOME_SELECTIONS = ("all", "fixed")   # every home, best kept; or home 3 only


_CATCH = CatchConfig()   # the simulation's default thresholds: greedy's loops stop at the same ones


@dataclass(frozen=True)
class GreedyConfig:
    """``home_selection``: 'all' (try four homes, keep the best) or 'fixed' (home 3 only).

    ``homes``: the waypoints facing +X, -X, +Y, -Y, each a tool0 Pose or joints (rad); ``for_profile``
    picks those made for a profile. The last tier of Table 1 and the rotation loop run down to the
    simulation's catch thresholds (``distance_threshold_m``, ``rotation_threshold_deg``; the report's 0.05 m
    and 5 deg by default).
    """

    home_selection: str = "all"
    homes: tuple = HOMES
    tiers: tuple = TABLE_1
    distance_threshold_m: float = _CATCH.distance_threshold_m
    rotation_threshold_deg: float = _CATCH.angle_threshold_deg
    rotation_step_rad: float = 0.1
    rotation_back_rad: float = -0.2

    def __post_init__(self):
        if self.home_selection not in HOME_SELECTIONS:
            raise ValueError(f"home_selection must be {' or '.join(map(repr, HOME_SELECTIONS))}, "
                             f"got {self.home_selection!r}")
        if len(self.homes) != 4:
            raise ValueError(f"greedy needs four homes (facing +X, -X, +Y, -Y), got {len(self.homes)}")

    @staticmethod
    def for_profile(profile_name: str, **options) -> GreedyConfig:
        """The config with the homes made for the profile called ``profile_name`` (exact | coursework)."""
        return GreedyConfig(homes=HOMES_BY_PROFILE[profile_name], **options)


class GreedyStrategy(Strategy):
    """Home waypoint selection, distance loops per Table 1, a rotation loop, repeated until caught."""

    name = "greedy"

    def __init__(self, config: GreedyConfig = GreedyConfig(), log: Log = print):
        super().__init__(log)
        self.config = config
        self._moves = 0   # moves asked for on the current throw

    def catch(self, arm: Arm) -> None:
        self._moves = 0
        try:
            self.go_home(arm)
            while True:
                before = self._moves
                self.reduce_distance(arm)
                self.reduce_rotation(arm)
                if arm.caught():
                    break
                if self._moves == before:   # both loops content, yet not caught: nothing left to try
                    self.log("STUCK: both thresholds met but the throw is not caught; giving up on it")
                    return
        except ThrowCaught:
            pass
        self.log("THE BALL HAS BEEN CAUGHT")

    def go_home(self, arm: Arm) -> None:
        """Visit the home waypoints and return to the one with the smallest distance error."""
        homes = self.config.homes if self.config.home_selection == "all" else (self.config.homes[HOME_3],)
        errors = []
        for home in homes:
            self._moves += 1
            result = _go_to(arm, home)
            errors.append(result.feedback.distance_error_m if result.success else np.inf)
        best = int(np.argmin(errors))
        if len(homes) > 1 and best != len(homes) - 1 and np.isfinite(errors[best]):
            self._moves += 1
            _go_to(arm, homes[best])

    def reduce_distance(self, arm: Arm) -> None:
        """Table 1: per tier, step along x, y, z; step back where the error grew."""
        *coarse, (_, fine_forward, fine_back) = self.config.tiers
        for threshold, forward, back in (*coarse, (self.config.distance_threshold_m, fine_forward, fine_back)):
            while arm.errors()[0] > threshold:
                for axis in "xyz":
                    before = arm.errors()[0]
                    if not self._improved(self._translate(arm, axis, forward), before, 0):
                        self._translate(arm, axis, back)
        self.log("##### --- Distance Threshold Reached! --- #####")

    def reduce_rotation(self, arm: Arm) -> None:
        """Rotate about roll, pitch, yaw in turn; rotate back where the angular error grew."""
        c = self.config
        while arm.errors()[1] > c.rotation_threshold_deg:
            for dimension in ("roll", "pitch", "yaw"):
                before = arm.errors()[1]
                if not self._improved(self._rotate(arm, dimension, c.rotation_step_rad), before, 1):
                    self._rotate(arm, dimension, c.rotation_back_rad)

    @staticmethod
    def _improved(result: MoveResult, before: float, which: int) -> bool:
        """A refused move counts as 'the error grew'."""
        after = (result.feedback.distance_error_m, result.feedback.angular_error_deg)[which]
        return result.success and after <= before

    def _translate(self, arm: Arm, axis: str, distance: float) -> MoveResult:
        self._moves += 1
        self.log(f"MOVE:\tAxis: {axis}\tDistance: {distance}")
        result = arm.move_relative(axis, distance)
        self._report_refusal(result)
        self.log(f"Distance Error:\t{result.feedback.distance_error_m}")
        return self._stop_if_caught(result)

    def _rotate(self, arm: Arm, dimension: str, angle: float) -> MoveResult:
        self._moves += 1
        self.log(f"MOVE:\tDimension: {dimension}\tDeviation: {angle}")
        result = arm.rotate_relative(dimension, angle)
        self._report_refusal(result)
        self.log(f"Rotational Error:\t{result.feedback.angular_error_deg}")
        return self._stop_if_caught(result)

    @staticmethod
    def _stop_if_caught(result: MoveResult) -> MoveResult:
        """End the loops at the catching move, as the report's checks would, not a round later."""
        if result.caught:
            raise ThrowCaught("caught")
        return result

    def _report_refusal(self, result: MoveResult) -> None:
        """One ``REFUSED: <reason>`` line."""
        if not result.success:
            self.log(f"REFUSED: {result.reason}")


def _go_to(arm: Arm, home) -> MoveResult:
    """A home waypoint: a Pose by move_j_pose, joints by move_joints."""
    return arm.move_j_pose(home) if isinstance(home, Pose) else arm.move_joints(home)
