"""What the learned policy sees: the readings now and how they and the tool pose changed over the last moves.

The history enters scale free, so one policy serves a throw 1 m away and one 5 cm away: a past tool position
enters as its offset from the current one divided by the current distance reading, a past reading as its
ratio to the current one. From K such (offset, reading) pairs the direction to the flight follows (the
distance's gradient is the unit vector from the flight's nearest point to the tool), and the same for the
hand's turn and the angle: the features hold that least-squares estimate too (``slope``), which the network
would otherwise have to learn to compute. The absolute pose (m, unit hand vector) is there as well: the throws
come from one region, and the arm's reach has edges.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from ...config import EPISODE_MOVES, CatchConfig
from ...game.feedback import Feedback
from ...robot.transforms import Pose, quat_product, quat_to_rotvec

CATCH = CatchConfig()             # the log features measure the readings in the catch thresholds (0.05 m, 5 deg)
HISTORY_MOVES = 4                 # past poses (before each of the last moves) the features compare with
DISTANCE_UNIT_M = 0.5             # the distance reading's scale in the features (m)
ANGLE_UNIT_DEG = 90.0             # the angle reading's scale (deg)
DISTANCE_FLOOR_M = 0.01           # offsets are divided by max(distance, this) (m)
ANGLE_FLOOR_RAD = np.radians(1.0)  # turns by max(angle, this) (rad)
BOUND = 5.0                       # every feature is clipped to +-this (offsets, turns, reading ratios can be larger)
PER_PAST_MOVE = 9                 # offset (3), turn (3), distance ratio, angle ratio, refused
HEAD = 12                         # readings (2), their logs (2), position (3), hand (3), moves, last refused
SLOPES = 6                        # least-squares gradients of the distance (by position) and angle (by turn)
SIZE = HEAD + SLOPES + HISTORY_MOVES * PER_PAST_MOVE
VERSION = f"history-{HISTORY_MOVES}/v2"   # what a policy file names as the features it was trained on


@dataclass(frozen=True)
class PoseReading:
    """One pose of tool0 and the feedback there; ``refused``: the move to it was refused (the arm stayed)."""

    pose: Pose
    hand: np.ndarray
    distance_m: float
    angle_deg: float
    refused: bool = False


def pose_reading(pose: Pose, hand, feedback: Feedback, refused: bool = False) -> PoseReading:
    """A PoseReading of ``feedback`` at ``pose`` with the profile's ``hand`` vector there."""
    return PoseReading(pose, np.asarray(hand, dtype=float), max(float(feedback.distance_error_m), 0.0),
                   max(float(feedback.angular_error_deg), 0.0), refused)


class ReadingsHistory:
    """The readings of one throw, newest last (at most HISTORY_MOVES + 1), and its moves so far."""

    def __init__(self, budget_moves: int = EPISODE_MOVES):
        self.budget_moves = budget_moves
        self.readings: deque = deque(maxlen=HISTORY_MOVES + 1)
        self.moves = 0

    def start(self, first: PoseReading) -> None:
        """Begin a throw at ``first`` (the arm's pose before any move)."""
        self.readings.clear()
        self.readings.append(first)
        self.moves = 0

    def add(self, after_move: PoseReading) -> None:
        """Record the reading after one more move."""
        self.readings.append(after_move)
        self.moves += 1

    @property
    def now(self) -> PoseReading:
        return self.readings[-1]

    def features(self) -> np.ndarray:
        """The policy's input (SIZE float32): see the module docstring and docs/learned.md's table."""
        now = self.now
        d, a = now.distance_m, now.angle_deg
        angle_rad = np.radians(a)
        head = [min(d / DISTANCE_UNIT_M, 4.0), a / ANGLE_UNIT_DEG,
                np.log(max(d, 1e-3) / CATCH.distance_threshold_m) / 3.0,
                np.log(max(a, 0.1) / CATCH.angle_threshold_deg) / 3.0,
                *now.pose.position, *now.hand, min(self.moves / self.budget_moves, 1.0), float(now.refused)]
        past = np.zeros((HISTORY_MOVES, PER_PAST_MOVE))
        for row, old in zip(past, reversed(list(self.readings)[:-1])):
            row[0:3] = (old.pose.position - now.pose.position) / max(d, DISTANCE_FLOOR_M)
            row[3:6] = turn_between(now.pose, old.pose) / max(angle_rad, ANGLE_FLOOR_RAD)
            row[6] = old.distance_m / max(d, DISTANCE_FLOOR_M) - 1.0
            row[7] = old.angle_deg / max(a, np.degrees(ANGLE_FLOOR_RAD)) - 1.0
            row[8] = float(old.refused)
        known = past[: len(self.readings) - 1]
        slopes = [*slope(known[:, 0:3], known[:, 6]), *slope(known[:, 3:6], known[:, 7])]
        return np.clip(np.concatenate([head, slopes, past.ravel()]), -BOUND, BOUND).astype(np.float32)


def slope(steps: np.ndarray, changes: np.ndarray) -> np.ndarray:
    """The least-squares (minimum-norm) g with steps @ g = changes: a reading's gradient in the scaled units
    (the distance's is about a unit vector away from the flight), zeros before any move."""
    if not len(steps) or not np.any(steps):
        return np.zeros(steps.shape[1])
    return np.linalg.lstsq(steps, changes, rcond=None)[0]


def turn_between(frm: Pose, to: Pose) -> np.ndarray:
    """The rotation vector (rad, base axes) that turns ``frm``'s orientation into ``to``'s."""
    q = np.asarray(frm.orientation, dtype=float)
    inverse = [-q[0], -q[1], -q[2], q[3]]
    return quat_to_rotvec(np.array(quat_product(np.asarray(to.orientation, dtype=float).tolist(), inverse)))
