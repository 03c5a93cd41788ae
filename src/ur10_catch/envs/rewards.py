"""The reward of one move (see ``RewardConfig``): sparse -1 a move, dense from the two errors, progress from
their change; a refused move costs the refusal penalty more."""

from __future__ import annotations

import math

from ..config import CatchConfig
from ..game.feedback import Feedback, MoveResult
from .config import RewardConfig

CATCH = CatchConfig()   # the thresholds the progress potential is measured against (0.05 m, 5 deg)


def potential(feedback: Feedback, catch: CatchConfig = CATCH) -> float:
    """-(log(distance / threshold) + log(angle / threshold)), each log held at 0 or above: 0 where both errors
    are under their thresholds (the catch), and the same gain for halving an error at any size."""
    d = max(feedback.distance_error_m, catch.distance_threshold_m) / catch.distance_threshold_m
    a = max(feedback.angular_error_deg, catch.angle_threshold_deg) / catch.angle_threshold_deg
    return -(math.log(d) + math.log(a))


def reward(result: MoveResult, reward_type: str, config: RewardConfig, before: Feedback) -> float:
    """The reward for ``result`` (made from the readings ``before``) under ``reward_type``."""
    penalty = 0.0 if result.success else config.refusal_penalty
    if reward_type == "progress":
        gain = potential(result.feedback) - potential(before) - config.move_cost
        return gain + (config.catch_bonus if result.caught else 0.0) - penalty
    if result.caught:
        return 0.0
    if reward_type == "sparse":
        value = -1.0
    else:
        f = result.feedback
        value = -(max(f.distance_error_m, 0.0) / config.distance_scale_m
                  + max(f.angular_error_deg, 0.0) / config.angle_scale_deg)
    return value - penalty
