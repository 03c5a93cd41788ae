"""Env steps per second, one process: ``python -m ur10_catch.envs.speed [--steps N] [--profile P] [--control C]``.

Seeded random actions (drawn before the loop) through ``gymnasium.make`` (its wrappers included), resetting
on every episode's end; the figure is the steps divided by the wall time (perf_counter) of the loop, resets included.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

from . import ENV_ID


def steps_per_s(steps: int = 5000, seed: int = 0, **kwargs) -> float:
    """Env steps per second over ``steps`` random steps of ``gymnasium.make(ENV_ID, **kwargs)``."""
    env = gym.make(ENV_ID, **kwargs)
    actions = np.random.default_rng(seed).uniform(-1.0, 1.0, (steps, *env.action_space.shape))
    env.reset(seed=seed)
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    elapsed = time.perf_counter() - start
    env.close()
    return steps / elapsed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--profile", nargs="+", default=["exact", "coursework"])
    parser.add_argument("--control", nargs="+", default=["tool", "joints"])
    args = parser.parse_args(argv)
    for profile in args.profile:
        for control in args.control:
            rate = steps_per_s(args.steps, profile=profile, control=control)
            print(f"profile {profile:<10} control {control:<6} {rate:7.0f} steps/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
