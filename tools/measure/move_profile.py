"""Where a move's time goes: ``moves``' relative moves with IK, path collision checks, feedback and forward
kinematics timed apart (perf_counter around each call), the rest by difference: ``python tools/speed.py profile``.

The parts are timed by wrapping the functions for the measurement only (restored after); the wrapping
adds its own small cost to each part, so the figures are for comparing parts, not for the moves/s.
"""

from __future__ import annotations

import argparse
import time
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from ur10_catch.bench.tasks import fresh_world
from ur10_catch.game import world
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.robot import kinematics

from .moves import SpeedOptions

# (part, owner of the function, its name): none of them calls another during a move.
PARTS = (("IK (kinematics.nearest_solution)", kinematics, "nearest_solution"),
         ("path collision checks (World._check_path)", world.World, "_check_path"),
         ("feedback (World.measure)", world.World, "measure"),
         ("forward kinematics (kinematics.forward)", kinematics, "forward"))
REST = "the rest (planning, timing, records)"


@dataclass(frozen=True)
class PartTime:
    """One part of a move: its name, mean µs per move and share of the move's time (0..1)."""

    part: str
    us_per_move: float
    share: float


@contextmanager
def _timed(owner, name: str, totals: dict, key: str):
    original = getattr(owner, name)

    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            totals[key] += time.perf_counter() - start

    setattr(owner, name, timed)
    try:
        yield
    finally:
        setattr(owner, name, original)


def profile_moves(options: SpeedOptions | None = None, sim: SimConfig = SimConfig()) -> list:
    """PartTime per part (PARTS, then REST) over ``options.moves`` (default SpeedOptions) seeded relative moves."""
    options = options or SpeedOptions()
    rng = np.random.default_rng(options.seed)
    arm = InProcessArm(fresh_world(sim, None))
    axes = rng.choice(list("xyz"), options.moves)
    steps = rng.choice([-options.move_step_m, options.move_step_m], options.moves)
    totals = {part: 0.0 for part, _, _ in PARTS}
    with _timed(*PARTS[0][1:], totals, PARTS[0][0]), _timed(*PARTS[1][1:], totals, PARTS[1][0]), \
            _timed(*PARTS[2][1:], totals, PARTS[2][0]), _timed(*PARTS[3][1:], totals, PARTS[3][0]):
        start = time.perf_counter()
        for axis, step in zip(axes, steps):
            arm.move_relative(axis, step)
        wall = time.perf_counter() - start
    totals[REST] = max(wall - sum(totals.values()), 0.0)
    return [PartTime(part, 1e6 * seconds / options.moves, seconds / wall) for part, seconds in totals.items()]


def table_lines(parts: list) -> list:
    """The parts as a Markdown table (µs per move and share), with the whole move's line last."""
    total = sum(p.us_per_move for p in parts)
    return ["| part of a move | µs per move | share |", "|---|---:|---:|",
            *[f"| {p.part} | {p.us_per_move:.0f} | {100 * p.share:.0f}% |" for p in parts],
            f"| whole move | {total:.0f} | 100% |"]


PROG = "python tools/speed.py profile"


def main(argv=None) -> int:
    argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0]).parse_args(argv)
    print("\n".join(table_lines(profile_moves())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
