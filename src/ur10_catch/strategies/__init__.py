"""Catch strategies, by name: ``make_strategy("greedy")``."""

from __future__ import annotations

from ..config import NoiseConfig
from ..profiles import EXACT, Profile
from .base import Strategy
from .greedy import GreedyConfig, GreedyStrategy
from .model import ModelConfig, ModelStrategy

STRATEGIES = {"greedy": GreedyStrategy, "model": ModelStrategy}


def make_strategy(name: str, log=print, profile: Profile = EXACT, noise: NoiseConfig | None = None,
                  **options) -> Strategy:
    """The strategy called ``name`` for the simulation's ``profile`` and sensor ``noise`` (None: exact or
    unknown; the model strategy uses it); options go to its config (e.g. home_selection='fixed', throw=...)."""
    if name not in STRATEGIES:
        raise ValueError(f"unknown strategy {name!r}: choose one of {', '.join(sorted(STRATEGIES))}")
    if name == "greedy":
        return GreedyStrategy(GreedyConfig.for_profile(profile.name, **options), log=log)
    if name == "model":
        noise_option = {} if noise is None else {"noise": noise}
        return ModelStrategy(ModelConfig(profile=profile, **noise_option, **options), log=log)
    return STRATEGIES[name](log=log, **options)


__all__ = ["Strategy", "GreedyStrategy", "GreedyConfig", "ModelStrategy", "ModelConfig", "STRATEGIES",
           "make_strategy"]
