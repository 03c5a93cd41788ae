"""Env steps per second, one process: ``python tools/speed.py env [--steps N] [--profile P] [--control C]
[--observation O] [--reward-type R]`` (``--control scaled --observation history --reward-type progress``: what
trains the learned strategy).

Seeded random actions (drawn before the loop) through ``gymnasium.make`` (its wrappers included), resetting
on every episode's end; the figures are the steps divided by the loop's wall time (perf_counter) and by its
CPU time (process_time: the per-core figure, the same on a machine other jobs share), resets included.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

from ur10_catch.envs import ENV_ID


def steps_per_s(steps: int = 5000, seed: int = 0, **kwargs) -> tuple:
    """Env steps per second of wall time and of CPU time over ``steps`` random steps of
    ``gymnasium.make(ENV_ID, **kwargs)``."""
    env = gym.make(ENV_ID, **kwargs)
    actions = np.random.default_rng(seed).uniform(-1.0, 1.0, (steps, *env.action_space.shape))
    env.reset(seed=seed)
    start, cpu_start = time.perf_counter(), time.process_time()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    env.close()
    return steps / elapsed, steps / cpu


def speed_lines(steps: int = 5000, profiles=("exact", "coursework"), controls=("tool", "joints"),
                observation: str = "state", reward_type: str = "sparse") -> list:
    """One line per (profile, control): its env steps/s of wall time and per CPU second."""
    lines = []
    for profile in profiles:
        for control in controls:
            wall, cpu = steps_per_s(steps, profile=profile, control=control, observation=observation,
                                    reward_type=reward_type)
            lines.append(f"profile {profile:<10} control {control:<6} observation {observation:<7} "
                         f"{wall:7.0f} steps/s wall, {cpu:7.0f} per CPU second")
    return lines


PROG = "python tools/speed.py env"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--profile", nargs="+", default=["exact", "coursework"])
    parser.add_argument("--control", nargs="+", default=["tool", "joints"])
    parser.add_argument("--observation", default="state")
    parser.add_argument("--reward-type", default="sparse")
    args = parser.parse_args(argv)
    print("\n".join(speed_lines(args.steps, args.profile, args.control, args.observation, args.reward_type)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
