"""Gymnasium environments over the core World, registered on import:
``gymnasium.make("ur10_catch/Catch-v0", profile=..., control=..., reward_type=..., distance_noise=...,
angle_noise=..., max_episode_steps=...)``. The default budget, 100 moves, is the report's restart point."""

try:
    from gymnasium.envs.registration import register, registry
except ImportError as missing:      # an optional extra: the core and the bench do without it
    raise ImportError("ur10_catch.envs needs gymnasium 0.26 or later (and so numpy 1.21 or later): "
                      "pip install 'ur10_catch[env]', or pip install gymnasium") from missing

from .catch_env import CatchEnv
from .config import DEFAULT_BUDGET, ActionScale, EnvConfig, RewardConfig

ENV_ID = "ur10_catch/Catch-v0"

if ENV_ID not in registry:
    register(id=ENV_ID, entry_point="ur10_catch.envs.catch_env:CatchEnv", max_episode_steps=DEFAULT_BUDGET)

__all__ = ["ENV_ID", "DEFAULT_BUDGET", "CatchEnv", "ActionScale", "EnvConfig", "RewardConfig"]
