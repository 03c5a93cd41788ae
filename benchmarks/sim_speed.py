"""How fast the core simulation runs, headless, in one process: IK, collision checks, feedback and moves.

Each measurement repeats its operation for ``--seconds`` of wall time on seeded random inputs:
  IK solves/s     kinematics.nearest_solution on random reachable poses (FK of random joints), with the
                  success rate and the position / orientation error of each solution (p50, p90, max);
  collision/s     BulletScene.is_free on random joint vectors;
  feedback/s      feedback.measure on random throws and tool poses;
  moves/s         World.move_j_pose on small relative moves (2-10 cm along x, y or z, like the greedy
                  strategy's steps), IK, path checks and feedback included;
  greedy moves/s  whole greedy throws (runner.run_throw), moves per second of wall time.
Issue 4's target: >= 250 moves/s per core.

    build/venv/bin/python benchmarks/sim_speed.py --seconds 3 --seed 0 [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from collections.abc import Callable

import numpy as np

from ur10_catch import kinematics
from ur10_catch.arm import InProcessArm
from ur10_catch.bullet import BulletScene
from ur10_catch.config import CatchConfig, SimConfig, ThrowConfig
from ur10_catch.feedback import measure
from ur10_catch.runner import run_throw
from ur10_catch.strategies import make_strategy
from ur10_catch.strategies.greedy import HOME_3, HOMES
from ur10_catch.throws import ThrowSampler
from ur10_catch.transforms import Pose
from ur10_catch.world import World

POOL = 4096            # random inputs drawn up front, cycled through while timing
MAX_MOVES = 300        # greedy's per-throw move budget (issue 3's default)
STEP_RANGE_M = (0.02, 0.10)
WANDER_M = 0.3         # relative moves return home when tool0 strays this far from it
TARGET_MOVES_PER_S = 250.0


def repeat(operation: Callable[[int], None], seconds: float) -> tuple:
    """Call operation(i) for i = 0, 1, ... until ``seconds`` have passed; (calls, elapsed s)."""
    calls, start = 0, time.perf_counter()
    while True:
        operation(calls)
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return calls, elapsed


def random_joints(rng: np.random.Generator, n: int) -> np.ndarray:
    """n x 6 joint vectors (rad) uniform inside the UR10's position limits."""
    return rng.uniform(kinematics.UR10.lower, kinematics.UR10.upper, size=(n, 6))


def bench_ik(rng: np.random.Generator, seconds: float) -> dict:
    targets = [kinematics.forward(q) for q in random_joints(rng, POOL)]
    refs = random_joints(rng, POOL)
    solutions = []
    calls, elapsed = repeat(lambda i: solutions.append(
        kinematics.nearest_solution(targets[i % POOL], refs[i % POOL])), seconds)
    pos_err, rot_err = [], []
    for i, q in enumerate(solutions):
        if q is None:
            continue
        T, got = targets[i % POOL], kinematics.forward(q)
        pos_err.append(np.linalg.norm(got[:3, 3] - T[:3, 3]))
        c = (np.trace(T[:3, :3].T @ got[:3, :3]) - 1.0) / 2.0
        rot_err.append(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
    return {
        "rate_per_s": calls / elapsed, "calls": calls, "success_rate": len(pos_err) / calls,
        "position_error_mm": percentiles(1000.0 * np.array(pos_err)),
        "orientation_error_deg": percentiles(np.array(rot_err)),
    }


def percentiles(values: np.ndarray) -> dict:
    if values.size == 0:
        return {"p50": None, "p90": None, "max": None}
    return {"p50": float(np.percentile(values, 50)), "p90": float(np.percentile(values, 90)),
            "max": float(values.max())}


def bench_collision(rng: np.random.Generator, seconds: float) -> dict:
    scene = BulletScene()
    try:
        pool = random_joints(rng, POOL)
        free = []
        calls, elapsed = repeat(lambda i: free.append(scene.is_free(pool[i % POOL])), seconds)
    finally:
        scene.close()
    return {"rate_per_s": calls / elapsed, "calls": calls, "free_fraction": float(np.mean(free))}


def bench_feedback(rng: np.random.Generator, seconds: float) -> dict:
    sampler = ThrowSampler(ThrowConfig(), rng)
    throws = [sampler.draw_any() for _ in range(POOL)]
    quats = rng.normal(size=(POOL, 4))
    poses = [Pose(p, q / np.linalg.norm(q)) for p, q in zip(rng.uniform([-1, -0.5, 0], [1, 1.5, 2], (POOL, 3)), quats)]
    config = CatchConfig()
    calls, elapsed = repeat(lambda i: measure(throws[i % POOL], poses[i % POOL], config), seconds)
    return {"rate_per_s": calls / elapsed, "calls": calls}


def bench_relative_moves(seed: int, rng: np.random.Generator, seconds: float) -> dict:
    arm = InProcessArm(_world(seed))
    home = HOMES[HOME_3]
    arm.move_j_pose(home)
    refused = []

    def step(_):
        if np.linalg.norm(arm.tool_pose().position - home.position) > WANDER_M:
            result = arm.move_j_pose(home)
        else:
            distance = rng.uniform(*STEP_RANGE_M) * rng.choice([-1.0, 1.0])
            result = arm.move_relative("xyz"[rng.integers(3)], distance)
        refused.append(not result.success)

    try:
        calls, elapsed = repeat(step, seconds)
    finally:
        arm.world.scene.close()
    return {"rate_per_s": calls / elapsed, "calls": calls, "refused_fraction": float(np.mean(refused))}


def bench_greedy(seed: int, seconds: float) -> dict:
    arm = InProcessArm(_world(seed))
    strategy = make_strategy("greedy", log=lambda s: None)
    records = []

    def throw(_):
        if records:
            arm.new_throw()
        records.append(run_throw(strategy, arm, MAX_MOVES, index=len(records)))

    try:
        _, elapsed = repeat(throw, seconds)
    finally:
        arm.world.scene.close()
    moves = sum(r.moves for r in records)
    return {"rate_per_s": moves / elapsed, "moves": moves, "throws": len(records),
            "caught": sum(r.caught for r in records), "refused": sum(r.refused for r in records),
            "moves_per_throw_median": float(np.median([r.moves for r in records]))}


def _world(seed: int) -> World:
    return World(SimConfig(seed=seed))


def run(seconds: float, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    return {
        "ik": bench_ik(rng, seconds),
        "collision": bench_collision(rng, seconds),
        "feedback": bench_feedback(rng, seconds),
        "relative_moves": bench_relative_moves(seed, rng, seconds),
        "greedy_throws": bench_greedy(seed, seconds),
    }


def table(results: dict) -> str:
    ik, rel, greedy = results["ik"], results["relative_moves"], results["greedy_throws"]
    pe, oe = ik["position_error_mm"], ik["orientation_error_deg"]
    rows = [
        ("IK solves", ik["rate_per_s"], f"success {100 * ik['success_rate']:.2f}%; position error mm "
         f"p50 {pe['p50']:.1e} p90 {pe['p90']:.1e} max {pe['max']:.1e}; orientation error deg "
         f"p50 {oe['p50']:.1e} p90 {oe['p90']:.1e} max {oe['max']:.1e}"),
        ("collision checks", results["collision"]["rate_per_s"],
         f"{100 * results['collision']['free_fraction']:.0f}% of random configurations free"),
        ("feedback evaluations", results["feedback"]["rate_per_s"], ""),
        ("move_j_pose 2-10 cm", rel["rate_per_s"], f"{100 * rel['refused_fraction']:.1f}% refused "
         f"(target >= {TARGET_MOVES_PER_S:.0f}/s)"),
        ("greedy throw moves", greedy["rate_per_s"], f"{greedy['caught']}/{greedy['throws']} throws caught, "
         f"median {greedy['moves_per_throw_median']:.0f} moves, {greedy['refused']} refused"),
    ]
    lines = [f"{'measurement':<22} {'per second':>12}  notes", "-" * 100]
    lines += [f"{name:<22} {rate:>12,.0f}  {notes}" for name, rate, notes in rows]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="wall time per measurement (s)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random inputs and the throws")
    parser.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    args = parser.parse_args(argv)
    results = run(args.seconds, args.seed)
    print(f"ur10_catch simulation speed: one process, headless, {args.seconds:g} s per measurement, "
          f"seed {args.seed}; {platform.python_implementation()} {platform.python_version()} on "
          f"{platform.machine()}")
    print(table(results))
    if args.json:
        meta = {"seconds": args.seconds, "seed": args.seed, "python": platform.python_version(),
                "machine": platform.machine(), "processor": platform.processor()}
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "results": results}, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
