"""Latency tails of the simulation's services, in process (no ROS): ``new_throw`` per profile, and
``move_l`` / ``move_j_pose`` over a seeded fuzz of targets (valid, far, unreachable, colliding, long).

Prints p50 / p95 / p99 / max per case in ms (perf_counter around each call); ``--cprofile`` adds where the
time goes; ``--record FILE`` writes every outcome (throws, success, message, joints, duration) as JSON, so
two versions of the code can be compared call for call. ``python tools/speed.py latency --help``.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import pstats
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ur10_catch.game.profiles import PROFILES
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.robot import kinematics
from ur10_catch.robot.transforms import Pose

TARGET_KINDS = ("valid", "far", "unreachable", "colliding", "long")


@dataclass(frozen=True)
class LatencyOptions:
    """The seed of the worlds and targets, throws drawn per profile, and move targets per kind."""

    seed: int = 0
    draws: int = 300
    moves_per_kind: int = 60


def percentiles_ms(times_s) -> dict:
    """p50, p95, p99 and max (ms) of call times (s)."""
    t = 1000.0 * np.asarray(times_s, dtype=float)
    return {"n": int(t.size), "p50": float(np.percentile(t, 50)), "p95": float(np.percentile(t, 95)),
            "p99": float(np.percentile(t, 99)), "max": float(np.max(t))}


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def _target(kind: str, rng: np.random.Generator) -> Pose:
    """One tool0 pose (m, base) of ``kind``; valid ones are the forward kinematics of random joints."""
    shoulder = np.array([0.0, 0.0, kinematics.UR10.d1])
    if kind == "valid":
        q = np.array(SimConfig().start_joints_rad) + rng.uniform(-1.2, 1.2, size=6)
        return Pose.from_matrix(kinematics.forward(q))
    if kind == "far":
        direction = rng.normal(size=3)
        point = shoulder + rng.uniform(1.6, 3.0) * direction / np.linalg.norm(direction)
    elif kind == "unreachable":     # within the arm's length, on the base axis, where IK has no solution
        point = np.array([*rng.uniform(-0.08, 0.08, size=2), rng.uniform(0.3, 1.2)])
    elif kind == "colliding":       # below or at the floor, within reach
        point = np.array([rng.uniform(-0.9, 0.9), rng.uniform(0.3, 0.9), rng.uniform(-0.3, 0.02)])
    else:                           # long: across the workspace, behind the base to in front or side to side
        angle = rng.uniform(0.0, 2 * np.pi)
        point = np.array([1.1 * np.cos(angle), 1.1 * np.sin(angle), rng.uniform(0.2, 0.9)])
    return Pose(point, _random_rotation(rng))


def move_targets(options: LatencyOptions) -> list:
    """(kind, pose) pairs, kinds interleaved, seeded."""
    rng = np.random.default_rng(options.seed)
    return [(kind, _target(kind, rng)) for _ in range(options.moves_per_kind) for kind in TARGET_KINDS]


def _timed(call: Callable[[], object]) -> tuple:
    start = time.perf_counter()
    result = call()
    return time.perf_counter() - start, result


def time_throws(profile_name: str, options: LatencyOptions) -> tuple:
    """Call times (s) of ``new_throw`` and the throws handed out ([x0, y0, z0, vx, vy, vz] each)."""
    world = World(SimConfig(seed=options.seed, profile=PROFILES[profile_name]))
    try:
        times, throws = [], []
        for _ in range(options.draws):
            elapsed, _ = _timed(world.new_throw)
            times.append(elapsed)
            throws.append(world.throw.as_array().tolist())
        return times, throws
    finally:
        world.scene.close()


def time_moves(service: str, options: LatencyOptions) -> tuple:
    """Call times (s) per target kind of ``service`` (move_l | move_j_pose) on one world, and each outcome."""
    world = World(SimConfig(seed=options.seed, profile=PROFILES["exact"]))   # the moves as measured before
    try:
        times, outcomes = {kind: [] for kind in TARGET_KINDS}, []
        for kind, pose in move_targets(options):
            elapsed, result = _timed(lambda pose=pose: getattr(world, service)(pose))
            times[kind].append(elapsed)
            outcomes.append([kind, bool(result.success), result.message, np.round(result.joints, 12).tolist(),
                             round(float(result.duration_s), 12)])
        return times, outcomes
    finally:
        world.scene.close()


def _profiled(call: Callable[[], object], lines: int) -> tuple:
    profiler = cProfile.Profile()
    result = profiler.runcall(call)
    text = io.StringIO()
    pstats.Stats(profiler, stream=text).sort_stats("tottime").print_stats(lines)
    return result, text.getvalue()


def run(options: LatencyOptions, cprofile_lines: int = 0) -> tuple:
    """Every case's percentiles, every outcome, and (with ``cprofile_lines``) each case's profile text."""
    figures, outcomes, profiles = {}, {}, {}
    cases = [(f"new_throw[{name}]", lambda name=name: time_throws(name, options)) for name in PROFILES]
    cases += [(service, lambda service=service: time_moves(service, options)) for service in ("move_l", "move_j_pose")]
    for case, call in cases:
        (times, outcome), text = _profiled(call, cprofile_lines) if cprofile_lines else (call(), "")
        outcomes[case], profiles[case] = outcome, text
        if isinstance(times, dict):
            figures.update({f"{case}[{kind}]": percentiles_ms(t) for kind, t in times.items()})
            figures[f"{case}[all]"] = percentiles_ms(sum(times.values(), []))
        else:
            figures[case] = percentiles_ms(times)
    return figures, outcomes, profiles


def table(figures: dict) -> str:
    """The figures as an aligned text table (ms)."""
    rows = [f"{'case':32s} {'n':>5s} {'p50':>8s} {'p95':>8s} {'p99':>8s} {'max':>8s}"]
    rows += [f"{case:32s} {f['n']:5d} {f['p50']:8.1f} {f['p95']:8.1f} {f['p99']:8.1f} {f['max']:8.1f}"
             for case, f in figures.items()]
    return "\n".join(rows)


PROG = "python tools/speed.py latency"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=LatencyOptions.seed)
    parser.add_argument("--draws", type=int, default=LatencyOptions.draws, help="new_throw calls per profile")
    parser.add_argument("--moves-per-kind", type=int, default=LatencyOptions.moves_per_kind)
    parser.add_argument("--cprofile", type=int, default=0, metavar="LINES", help="print each case's top functions")
    parser.add_argument("--record", metavar="FILE", help="write the figures and every outcome as JSON")
    args = parser.parse_args(argv)
    options = LatencyOptions(args.seed, args.draws, args.moves_per_kind)
    figures, outcomes, profiles = run(options, args.cprofile)
    print(table(figures))
    for case, text in profiles.items():
        if text:
            print(f"\n== {case}\n{text}")
    if args.record:
        with open(args.record, "w") as f:
            json.dump({"figures": figures, "outcomes": outcomes}, f)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

