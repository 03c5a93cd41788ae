"""Train PPO (Stable-Baselines3) on ur10_catch/Catch-v0 for a bounded time and plot its learning curve.

An optional extra (requirements-train.txt, its own venv; see docs/envs.md), on one core:
  taskset -c 1 build/venv-train/bin/python examples/train_sb3.py --minutes 14
writes build/train/monitor.csv (one line per episode: return, length, caught) and the curve,
docs/img/envs_learning_curve.png (episode return and catch rate against the env steps).
"""

import argparse
import csv
import time
from pathlib import Path

import gymnasium as gym
import matplotlib
import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor

import ur10_catch.envs  # noqa: F401  (registers ur10_catch/Catch-v0)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


class WallClockLimit(BaseCallback):
    """Stops training once ``seconds`` of wall time have passed: the run stays bounded on a slow machine."""

    def __init__(self, seconds: float):
        super().__init__()
        self.deadline = time.monotonic() + seconds

    def _on_step(self) -> bool:
        return time.monotonic() < self.deadline


def episodes(monitor_csv: Path) -> tuple:
    """Per episode from a Monitor file: the env steps at its end, its return and whether it caught."""
    with open(monitor_csv) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    lengths = np.array([int(r["l"]) for r in rows])
    return np.cumsum(lengths), np.array([float(r["r"]) for r in rows]), np.array([r["caught"] == "True" for r in rows])


def plot(monitor_csv: Path, out: Path, title: str, window: int = 200) -> None:
    """The learning curve: the mean over ``window`` episodes of the return and of the catch rate."""
    steps, returns, caught = episodes(monitor_csv)
    window = max(1, min(window, len(returns)))
    kernel = np.ones(window) / window
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    top.plot(steps[window - 1:], np.convolve(returns, kernel, "valid"))
    top.set_ylabel(f"episode return\n(mean of {window})")
    bottom.plot(steps[window - 1:], 100 * np.convolve(caught, kernel, "valid"))
    bottom.set_ylabel(f"catch rate, %\n(mean of {window})")
    bottom.set_xlabel("env steps (moves)")
    top.set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1_000_000, help="env steps at most")
    parser.add_argument("--minutes", type=float, default=14.0, help="wall time at most (min)")
    parser.add_argument("--profile", default="exact")
    parser.add_argument("--reward-type", default="dense")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("docs/img/envs_learning_curve.png"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    work = Path("build/train")
    work.mkdir(parents=True, exist_ok=True)
    env = Monitor(gym.make("ur10_catch/Catch-v0", profile=args.profile, reward_type=args.reward_type),
                  str(work / "monitor"), info_keywords=("caught",))
    model = PPO("MlpPolicy", env, seed=args.seed, device="cpu", verbose=0)
    start = time.monotonic()
    model.learn(args.steps, callback=WallClockLimit(60 * args.minutes))
    print(f"{model.num_timesteps} steps in {time.monotonic() - start:.0f} s")
    model.save(work / "ppo_catch")
    env.close()
    plot(work / "monitor.monitor.csv", args.out,
         f"PPO on Catch-v0 (profile {args.profile}, {args.reward_type} reward, seed {args.seed})")


if __name__ == "__main__":
    main()
