"""The reward of one move (see ``RewardConfig``): sparse -1 a move, dense from the two errors; 0 on the
catch; a refused move costs the refusal penalty more."""

from __future__ import annotations

from ..game.feedback import MoveResult
from .config import RewardConfig


def reward(result: MoveResult, reward_type: str, config: RewardConfig) -> float:
    """The reward for ``result`` under ``reward_type`` (sparse | dense)."""
    if result.caught:
        return 0.0
    if reward_type == "sparse":
        value = -1.0
    else:
        f = result.feedback
        value = -(max(f.distance_error_m, 0.0) / config.distance_scale_m
                  + max(f.angular_error_deg, 0.0) / config.angle_scale_deg)
    return value - (0.0 if result.success else config.refusal_penalty)
