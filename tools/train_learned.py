"""Train the learned strategy's policy (PPO, Stable-Baselines3) and ship it as ur10_catch/data/learned_policy.npz.

``make train`` runs it in build/venv-train (requirements-train.txt). The environment is Catch-v0 with the learned
strategy's observation (``history``), action (``scaled``) and reward (``progress``) on the course's profile;
``--observation/--control/--reward-type`` give the ablations (docs/learned.md). Every ``--eval-every`` env steps
the policy so far, exported to numpy exactly as it ships, plays ``--eval-throws`` held-out throws deterministically:
those rows (env steps, wall time s, catch rate, median moves per catch) are the learning curve, written to
OUT/curve.csv and plotted. The best exported policy by that catch rate (of equals, the later) is OUT/policy.npz,
copied to ``--ship``.

  build/venv-train/bin/python tools/train_learned.py --minutes 55 --ship src/ur10_catch/data/learned_policy.npz
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np

EVAL_SEED = 900_000   # held-out throws: the env seeds EVAL_SEED + i (training seeds its envs from --seed)


def exported(model, config: dict):
    """The PPO actor as the numpy MlpPolicy that ships (the mean action; the value net and the noise dropped)."""
    import torch

    from ur10_catch.strategies.learned.policy import MlpPolicy

    linears = [m for m in model.policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    linears.append(model.policy.action_net)
    weights = tuple(m.weight.detach().cpu().numpy().astype(np.float32) for m in linears)
    biases = tuple(m.bias.detach().cpu().numpy().astype(np.float32) for m in linears)
    return MlpPolicy(weights, biases, "tanh", config)


def evaluate(policy, env_kwargs: dict, throws: int, budget: int) -> tuple:
    """(catch rate, median moves per catch or nan) of ``policy`` on the held-out throws EVAL_SEED + i."""
    from ur10_catch.envs import CatchEnv

    env = CatchEnv(**env_kwargs)
    moves = []
    try:
        for i in range(throws):
            obs, _ = env.reset(seed=EVAL_SEED + i)
            for move in range(1, budget + 1):
                obs, _, terminated, _, info = env.step(policy.act(obs))
                if info["caught"]:
                    moves.append(move)
                if terminated:
                    break
    finally:
        env.close()
    return len(moves) / throws, float(np.median(moves)) if moves else float("nan")


def title_of(run_json: Path) -> str:
    """A curve's title from its run's record: the env's settings, the processes, the seed, the steps."""
    run = json.loads(run_json.read_text())
    env = run["env"]
    return (f"PPO on {env['profile']}: {env['observation']} / {env['control']} / {env['reward_type']}, "
            f"{run['envs']} env processes, seed {run['seed']}, {run['env_steps']:,} steps in "
            f"{run['wall_s'] / 60:.0f} min")


def plot(curves: dict, out: Path, title: str) -> None:
    """Learning curves (label -> curve.csv): the held-out catch rate and the median moves per catch against env
    steps, with the first curve's wall time (min) along the top."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (rate_ax, moves_ax) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5))
    first = None
    for label, curve_csv in curves.items():
        with open(curve_csv) as f:
            rows = list(csv.DictReader(f))
        steps = np.array([float(r["env_steps"]) for r in rows]) / 1e6
        rate_ax.plot(steps, 100 * np.array([float(r["catch_rate"]) for r in rows]), marker=".", label=label)
        moves_ax.plot(steps, [float(r["median_moves"]) for r in rows], marker=".", label=label)
        first = first or (steps, np.array([float(r["wall_s"]) for r in rows]) / 60)
    rate_ax.set_ylabel("held-out throws caught, %")
    rate_ax.set_ylim(0, 102)
    moves_ax.set_ylabel("median moves per catch")
    moves_ax.set_ylim(bottom=0)
    moves_ax.set_xlabel("env steps (millions)")
    for ax in (rate_ax, moves_ax):
        ax.grid(alpha=0.3)
    if len(curves) > 1:
        rate_ax.legend(fontsize=8)
    else:
        steps, minutes = first
        top = rate_ax.secondary_xaxis("top", functions=(lambda x: np.interp(x, steps, minutes),
                                                        lambda m: np.interp(m, minutes, steps)))
        top.set_xlabel("wall time (min)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=55.0, help="training wall time at most (min)")
    parser.add_argument("--steps", type=int, default=20_000_000, help="env steps at most")
    parser.add_argument("--profile", default="coursework")
    parser.add_argument("--observation", default="history")
    parser.add_argument("--control", default="scaled")
    parser.add_argument("--reward-type", default="progress")
    parser.add_argument("--envs", type=int, default=os.cpu_count() or 1, help="env processes (default: one a core)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--gamma", type=float, default=0.95)
    parser.add_argument("--eval-every", type=int, default=100_000, help="env steps between evaluations")
    parser.add_argument("--eval-throws", type=int, default=100)
    parser.add_argument("--out", type=Path, default=Path("build/train/learned"))
    parser.add_argument("--ship", type=Path, default=None, help="copy the best policy here (the package's data)")
    parser.add_argument("--plot", type=Path, default=None, help="draw the learning curve here (.png)")
    parser.add_argument("--compare", nargs="+", type=Path, default=None, metavar="DIR",
                        help="no training: draw the curves of these earlier --out folders into --plot")
    parser.add_argument("--no-slopes", action="store_true",
                        help="ablation: the history's least-squares slopes read 0 (envs in this process only)")
    args = parser.parse_args(argv)
    if args.compare:
        title = title_of(args.compare[0] / "run.json") if len(args.compare) == 1 else "PPO: the ablations"
        plot({d.name: d / "curve.csv" for d in args.compare}, args.plot or args.out / "compare.png", title)
        return 0

    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    import ur10_catch.envs  # noqa: F401  (registers ur10_catch/Catch-v0)
    from ur10_catch.envs import DEFAULT_BUDGET, ENV_ID, EnvConfig
    from ur10_catch.strategies.learned import features

    torch.set_num_threads(1)
    if args.no_slopes:   # patched here, so the envs must live in this process
        features.slope = lambda steps, changes: np.zeros(steps.shape[1])
        args.envs = 1
    args.out.mkdir(parents=True, exist_ok=True)
    env_kwargs = {"profile": args.profile, "observation": args.observation, "control": args.control,
                  "reward_type": args.reward_type}
    step = EnvConfig().action.scaled
    config = {"features": features.VERSION if args.observation == "history" else args.observation,
              "slopes": not args.no_slopes,
              "step": dataclasses.asdict(step),
              "env": env_kwargs, "budget_moves": DEFAULT_BUDGET, "algorithm": "PPO (stable-baselines3)",
              "seed": args.seed, "gamma": args.gamma}
    venv = make_vec_env(f"ur10_catch.envs:{ENV_ID}", n_envs=args.envs, seed=args.seed, env_kwargs=env_kwargs,
                        vec_env_cls=SubprocVecEnv if args.envs > 1 else None)
    model = PPO("MlpPolicy", venv, seed=args.seed, device="cpu", gamma=args.gamma, n_steps=1024, batch_size=256,
                policy_kwargs={"net_arch": {"pi": [64, 64], "vf": [64, 64]}}, verbose=0)
    curve_path = args.out / "curve.csv"
    started = time.monotonic()
    best = {"rate": -1.0}

    class Curve(BaseCallback):
        """Evaluates the exported policy every eval_every steps; stops at the wall-time limit."""

        def __init__(self):
            super().__init__()
            self.next_eval = 0

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next_eval:
                self.next_eval += args.eval_every
                record(self.model)
            return time.monotonic() - started < 60 * args.minutes

    def record(trained) -> None:
        train_s = time.monotonic() - started
        policy = exported(trained, {**config, "env_steps": int(trained.num_timesteps), "train_wall_s": round(train_s)})
        rate, median = evaluate(policy, env_kwargs, args.eval_throws, DEFAULT_BUDGET)
        with open(curve_path, "a", newline="") as f:
            csv.writer(f).writerow([trained.num_timesteps, round(train_s, 1), rate, median])
        print(f"{trained.num_timesteps:>9} steps {train_s:7.0f} s  caught {100 * rate:5.1f}%  median moves {median}",
              flush=True)
        if rate >= best["rate"]:
            best["rate"] = rate
            policy.save(args.out / "policy.npz")

    with open(curve_path, "w", newline="") as f:
        csv.writer(f).writerow(["env_steps", "wall_s", "catch_rate", "median_moves"])
    model.learn(args.steps, callback=Curve())
    record(model)
    venv.close()
    run = {**config, "args": sys.argv[1:], "envs": args.envs, "env_steps": int(model.num_timesteps),
           "best_eval_rate": best["rate"], "wall_s": round(time.monotonic() - started)}
    (args.out / "run.json").write_text(json.dumps(run, indent=1))
    if args.plot:
        plot({"run": curve_path}, args.plot, title_of(args.out / "run.json"))
    if args.ship:
        shutil.copyfile(args.out / "policy.npz", args.ship)
        print(f"shipped {args.out / 'policy.npz'} -> {args.ship}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
