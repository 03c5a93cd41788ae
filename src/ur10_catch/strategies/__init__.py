"""Catch strategies, by name: ``make_strategy("greedy")``."""

from __future__ import annotations

from .base import Strategy
from .greedy import GreedyConfig, GreedyStrategy

STRATEGIES = {"greedy": GreedyStrategy}


def make_strategy(name: str, log=print, **options) -> Strategy:
    """The strategy called ``name``; options go to its config (e.g. home_selection='fixed')."""
    if name not in STRATEGIES:
        raise ValueError(f"unknown strategy {name!r}: choose one of {', '.join(sorted(STRATEGIES))}")
    if name == "greedy":
        return GreedyStrategy(GreedyConfig(**options), log=log)
    return STRATEGIES[name](log=log, **options)


__all__ = ["Strategy", "GreedyStrategy", "GreedyConfig", "STRATEGIES", "make_strategy"]
