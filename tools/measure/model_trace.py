"""Every log line and record of the model strategy over eight configurations, as JSON, so a refactor of the
model can be shown to change nothing: run it in two checkouts and compare the files byte for byte.

    PYTHONPATH=OLD/src python tools/model_trace.py old.json && python tools/model_trace.py new.json
    cmp old.json new.json

The configurations exercise every phase (strategies.model.strategy.Phase) and transition: both profiles,
sensor noise known and not known to the strategy, throw ranges that explain nothing (the local search),
first probes, few attempts, and the exact model on coursework throws. Wall times are left out.
"""

from __future__ import annotations

import argparse
import json

from ur10_catch.config import NoiseConfig, ThrowConfig
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.profiles import COURSEWORK, EXACT, ExactProfile
from ur10_catch.game.runner import run_throws
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.strategies.model.probes import ProbeConfig
from ur10_catch.strategies.model.strategy import ModelConfig, ModelStrategy

SEED = 7
WALL_TIMES = ("wall_time_s", "move_wall_time_s")
NOISE = NoiseConfig(distance_m=0.01, angle_deg=1.0)
UNKNOWN_NOISE = NoiseConfig(distance_m=0.03, angle_deg=3.0)
WRONG_RANGES = ExactProfile(ThrowConfig(x_range_m=(2.0, 2.2), speed_range_mps=(0.1, 0.2)))


def cases() -> dict:
    """name -> (the world's profile, the strategy's config, throws, move budget, the world's noise)."""
    none = NoiseConfig()
    return {
        "exact": (EXACT, ModelConfig(profile=EXACT), 8, 300, none),
        "coursework": (COURSEWORK, ModelConfig(profile=COURSEWORK), 8, 100, none),
        "probes2": (EXACT, ModelConfig(profile=EXACT, probes=ProbeConfig(initial=2)), 4, 300, none),
        "wrong": (EXACT, ModelConfig(profile=WRONG_RANGES), 2, 40, none),
        "noisy": (EXACT, ModelConfig(profile=EXACT, noise=NOISE), 6, 300, NOISE),
        "few_attempts": (COURSEWORK, ModelConfig(profile=COURSEWORK, posterior_attempts=1, max_attempts=2,
                                                 poor_fits=1), 6, 60, none),
        "noise_unknown": (EXACT, ModelConfig(profile=EXACT), 6, 120, UNKNOWN_NOISE),
        "wrong_model": (COURSEWORK, ModelConfig(profile=EXACT), 4, 60, none),
    }


def trace(names=None) -> dict:
    """{case: {lines, records, fallbacks}} for the named cases (all by default)."""
    out = {}
    for name, (profile, config, throws, moves, noise) in cases().items():
        if names is not None and name not in names:
            continue
        world = World(SimConfig(seed=SEED, profile=profile, noise=noise))
        lines = []
        strategy = ModelStrategy(config, log=lines.append)
        records = run_throws(strategy, InProcessArm(world), throws=throws, max_moves=moves, log=lines.append)
        out[name] = {"lines": lines, "fallbacks": strategy.fallbacks,
                     "records": [{k: v for k, v in r.as_dict().items() if k not in WALL_TIMES} for r in records]}
        strategy.close()
        world.scene.close()
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="the JSON file to write")
    parser.add_argument("--cases", default="", help="comma-separated case names (default: all eight)")
    args = parser.parse_args(argv)
    names = set(args.cases.split(",")) if args.cases else None
    with open(args.out, "w") as f:
        json.dump(trace(names), f, indent=0, default=str)
    return 0
