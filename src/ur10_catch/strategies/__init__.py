"""Catch strategies, by name: ``make_strategy("greedy")``."""

from __future__ import annotations

from ..profiles import EXACT, Profile
from .base import Strategy
from .greedy import GreedyConfig, GreedyStrategy
from .model import ModelConfig, ModelStrategy

STRATEGIES = {"greedy": GreedyStrategy, "model": ModelStrategy}


def make_strategy(name: str, log=print, profile: Profile = EXACT, **options) -> Strategy:
    """The strategy called ``name`` for the simulation's ``profile``; options go to its config (e.g.
    home_selection='fixed', throw=...)."""
    if name not in STRATEGIES:
        raise ValueError(f"unknown strategy {name!r}: choose one of {', '.join(sorted(STRATEGIES))}")
    if name == "greedy":
        return GreedyStrategy(GreedyConfig.for_profile(profile.name, **options), log=log)
    if name == "model":
        return ModelStrategy(ModelConfig(profile=profile, **options), log=log)
    return STRATEGIES[name](log=log, **options)


__all__ = ["Strategy", "GreedyStrategy", "GreedyConfig", "ModelStrategy", "ModelConfig", "STRATEGIES",
           "make_strategy"]
