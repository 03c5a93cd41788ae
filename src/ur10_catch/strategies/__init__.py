"""Catch strategies, by name or import path: ``make_strategy("greedy")``, ``make_strategy("my_pkg.search:Search")``."""

from __future__ import annotations

from collections.abc import Mapping

from ..config import NoiseConfig
from ..game.profiles import DEFAULT_PROFILE, Profile
from .base import Strategy
from .greedy import GreedyConfig, GreedyStrategy
from .learned.strategy import LearnedConfig, LearnedStrategy
from .loading import StrategyError, configured, constructed, options_by_strategy, parse_options, strategy_class
from .model.strategy import ModelConfig, ModelStrategy

STRATEGIES = {"greedy": GreedyStrategy, "model": ModelStrategy, "learned": LearnedStrategy}


def make_strategy(name: str, log=print, profile: Profile = DEFAULT_PROFILE, options: Mapping | None = None,
                  noise: NoiseConfig | None = None, **keywords) -> Strategy:
    """The strategy ``name`` (built-in, or ``module:Class``) for the simulation's ``profile`` and sensor
    ``noise`` (when known; the model strategy weighs its readings by it).

    A built-in's options set its config's fields (e.g. home_selection='fixed'; fit={'loss': 'linear'} sets
    ModelConfig.fit's); a user class gets them as constructor keywords, with log (and profile and noise, each
    if it takes one). ``options`` (a mapping, e.g. parsed YAML) and ``keywords`` are merged. StrategyError (a
    ValueError and a ConfigError) for a bad name or option, before anything is made.
    """
    options = {**(options or {}), **keywords}
    cls = strategy_class(name, STRATEGIES)
    if cls is GreedyStrategy:
        return GreedyStrategy(configured(GreedyConfig.for_profile(profile.name), options, name), log=log)
    if cls is ModelStrategy:
        config = configured(ModelConfig(profile=profile, noise=noise or NoiseConfig()), options, name,
                            reserved=("profile", "noise"))
        return ModelStrategy(config, log=log)
    if cls is LearnedStrategy:
        config = configured(LearnedConfig(profile=profile), options, name, reserved=("profile",))
        return LearnedStrategy(config, log=log)
    return constructed(cls, name, options, log=log, profile=profile, noise=noise or NoiseConfig())


__all__ = ["Strategy", "GreedyStrategy", "GreedyConfig", "LearnedStrategy", "LearnedConfig", "ModelStrategy",
           "ModelConfig", "STRATEGIES",
           "StrategyError", "make_strategy", "options_by_strategy", "parse_options", "strategy_class"]
