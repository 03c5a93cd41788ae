"""Speed of the in-process simulation, one process: moves, IK solves, collision checks, feedback per second,
and the exact errors of many throws at many poses at once.

Seeded and headless; each figure is a count divided by the wall time (perf_counter) of one loop.
``python tools/speed.py moves [--json FILE]``. ``--compare TREE ...`` measures checkouts side by side (each
``TREE/src`` on the path, in its own process, rounds interleaved, medians), so a speed-up is measured against
the same machine load; a tree from before tools/ had this in its bench (OLD_MODULE), which is run there.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ur10_catch.bench.tasks import fresh_world
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.feedback import errors_grid
from ur10_catch.game.profiles import EXACT
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.robot import kinematics
from ur10_catch.robot.bullet import BulletScene
from ur10_catch.robot.transforms import Pose, rotation_angle
from ur10_catch.strategies.model.forward import ThrowSpace


@dataclass(frozen=True)
class SpeedOptions:
    """Loop sizes and the seed of the random joints, poses and moves."""

    seed: int = 0
    ik_solves: int = 2000
    collision_checks: int = 3000
    feedbacks: int = 5000
    moves: int = 600
    move_step_m: float = 0.05
    error_throws: int = 250      # the model strategy's forward model: throws x tool poses at once
    error_poses: int = 160
    error_calls: int = 20


@dataclass(frozen=True)
class SpeedFigures:
    """Per second, one process: relative moves (planned, checked, measured), IK, collision checks, feedback."""

    moves_per_s: float
    refused_moves: int
    ik_solves_per_s: float
    ik_success_rate: float
    ik_max_error_m: float
    ik_max_error_deg: float
    collision_checks_per_s: float
    feedbacks_per_s: float
    error_pairs_per_s: float

    def as_dict(self) -> dict:
        return asdict(self)


def _rate(count: int, loop) -> float:
    start = time.perf_counter()
    loop()
    return count / (time.perf_counter() - start)


def _random_joints(rng, n: int, model=kinematics.UR10) -> np.ndarray:
    lower, upper = np.maximum(model.lower, -np.pi), np.minimum(model.upper, np.pi)
    return rng.uniform(lower, upper, size=(n, 6))


def ik_figures(rng, n: int) -> tuple:
    """(IK solves per s, success rate, worst position error m, worst orientation error deg) on poses of
    random in-limit joints, each solved for the solution nearest a perturbed reference."""
    qs = _random_joints(rng, n)
    targets = [kinematics.forward(q) for q in qs]
    refs = qs + rng.normal(0.0, 0.1, qs.shape)
    out = []
    rate = _rate(n, lambda: out.extend(kinematics.nearest_solution(T, r) for T, r in zip(targets, refs)))
    solved = [(kinematics.forward(q), T) for q, T in zip(out, targets) if q is not None]
    position = max(np.linalg.norm(F[:3, 3] - T[:3, 3]) for F, T in solved)
    turn = max(rotation_angle(F[:3, :3], T[:3, :3]) for F, T in solved)
    return rate, len(solved) / n, float(position), float(np.degrees(turn))


def error_pairs_rate(rng, options: SpeedOptions) -> float:
    """Throw-pose pairs per second of the exact errors for many throws at many poses at once
    (feedback.errors_grid), on throws of the exact profile's ranges and random tool poses."""
    space = ThrowSpace(EXACT)
    p0, v0 = space.launch_state(space.params(space.sample(rng, options.error_throws)))
    points = rng.uniform([-0.5, 0.3, 0.5], [0.5, 1.0, 1.5], (options.error_poses, 3))
    hands = rng.normal(size=(options.error_poses, 3))
    hands /= np.linalg.norm(hands, axis=1, keepdims=True)
    pairs = options.error_throws * options.error_poses * options.error_calls
    return _rate(pairs, lambda: [errors_grid(p0, v0, 9.81, points, hands) for _ in range(options.error_calls)])


def measure_speed(options: SpeedOptions = SpeedOptions(), sim: SimConfig = SimConfig(profile=EXACT)) -> SpeedFigures:
    """Run every loop once and return the figures."""
    rng = np.random.default_rng(options.seed)
    ik_rate, ik_success, ik_error_m, ik_error_deg = ik_figures(rng, options.ik_solves)
    scene = BulletScene()
    try:
        configs = _random_joints(rng, options.collision_checks)
        checks = _rate(len(configs), lambda: [scene.is_free(q) for q in configs])
        world = fresh_world(sim, None, scene=scene)
        throw, poses = world.throw, [world.pose] * options.feedbacks
        poses = [Pose(p.position + d, p.orientation) for p, d in zip(poses, rng.normal(0, 0.2, (len(poses), 3)))]
        feedbacks = _rate(len(poses), lambda: [sim.profile.measure(throw, p, sim.catch) for p in poses])
        arm = InProcessArm(world)
        axes = rng.choice(list("xyz"), options.moves)
        steps = rng.choice([-options.move_step_m, options.move_step_m], options.moves)
        moves = _rate(options.moves, lambda: [arm.move_relative(a, s) for a, s in zip(axes, steps)])
        refused = world.refused
    finally:
        scene.close()
    error_pairs = error_pairs_rate(np.random.default_rng(options.seed), options)   # its own draws: the rest as before
    return SpeedFigures(moves, int(refused), ik_rate, ik_success, ik_error_m, ik_error_deg, checks, feedbacks,
                        error_pairs)


def speed_lines(figures: SpeedFigures) -> list:
    """The figures as short human-readable lines."""
    f = figures
    return [f"moves/s (relative moves of {SpeedOptions().move_step_m} m: IK, path checks, errors): "
            f"{f.moves_per_s:.0f} ({f.refused_moves} refused)",
            f"IK solves/s (all 8 solutions, nearest chosen): {f.ik_solves_per_s:.0f} "
            f"({100 * f.ik_success_rate:.1f}% solved; worst error {f.ik_max_error_m:.1e} m, "
            f"{f.ik_max_error_deg:.1e} deg)",
            f"collision checks/s (self and floor, one configuration): {f.collision_checks_per_s:.0f}",
            f"feedback evaluations/s (exact closest point and angle): {f.feedbacks_per_s:.0f}",
            f"throw-pose error pairs/s ({SpeedOptions().error_throws} throws x {SpeedOptions().error_poses} poses "
            f"at once, the model strategy's forward model): {f.error_pairs_per_s:.3g}"]


PROG = "python tools/speed.py moves"
OLD_MODULE = "ur10_catch.bench.speed"   # where a tree from before tools/ kept this
# Run inside another checkout's interpreter: its measure_speed as JSON on stdout (older trees have no --json):
# this module there (tools/measure/moves.py), or in a tree from before tools/, OLD_MODULE.
_CHILD = ("import json; from {module} import measure_speed; "
          "print(json.dumps(measure_speed().as_dict()))")


def child_command(tree: Path) -> tuple:
    """(the command, PYTHONPATH) that measures the checkout at ``tree`` in a fresh process."""
    tree = Path(tree).resolve()
    if (tree / "tools" / "measure" / "moves.py").is_file():
        path, module = [tree / "src", tree / "tools"], "measure.moves"
    else:
        path, module = [tree / "src"], OLD_MODULE
    return [sys.executable, "-c", _CHILD.format(module=module)], os.pathsep.join(map(str, path))


def measure_tree(tree: Path) -> dict:
    """The SpeedFigures (as a dict) of the checkout at ``tree``, measured in a fresh process."""
    command, pythonpath = child_command(tree)
    env = {**os.environ, "PYTHONPATH": pythonpath}
    out = subprocess.run(command, env=env, check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def compare_trees(trees: list, rounds: int = 3) -> dict:
    """Per tree, the median of each figure over ``rounds`` interleaved rounds (tree 1, 2, ..., 1, 2, ...)."""
    runs = {str(t): [] for t in trees}
    for _ in range(rounds):
        for tree in trees:
            runs[str(tree)].append(measure_tree(tree))
    return {tree: {k: statistics.median(r[k] for r in rs) for k in rs[0]} for tree, rs in runs.items()}


def comparison_lines(medians: dict) -> list:
    """A line per tree: moves/s, IK solves/s, collision checks/s, feedback/s, and moves/s against the first."""
    first = next(iter(medians.values()))["moves_per_s"]
    return [f"{tree}: moves/s {m['moves_per_s']:.0f} ({m['moves_per_s'] / first:.2f}x the first), IK/s "
            f"{m['ik_solves_per_s']:.0f}, checks/s {m['collision_checks_per_s']:.0f}, "
            f"feedback/s {m['feedbacks_per_s']:.0f}" for tree, m in medians.items()]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("--json", metavar="FILE", help="also write the figures (or the comparison) as JSON")
    p.add_argument("--compare", nargs="+", metavar="TREE", help="checkouts to measure side by side")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds of --compare (default 3)")
    args = p.parse_args(argv)
    if args.compare:
        doc = {"rounds": args.rounds, "medians": compare_trees(args.compare, args.rounds)}
        lines = comparison_lines(doc["medians"])
    else:
        doc = measure_speed().as_dict()
        lines = speed_lines(SpeedFigures(**doc))
    print("speed of the simulation, one process:\n  " + "\n  ".join(lines))
    if args.json:
        Path(args.json).write_text(json.dumps(doc, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
