"""The model strategy against its four target cells: ``python tools/targets.py [--throws 1000]``.

Each cell (profile x sensor noise) runs the model strategy, made with the cell's noise, over a seeded suite
in this process and prints pass/fail with caught %, moves mean / median / p95 / max and wall ms per throw.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np

from ur10_catch.bench.suite import make_suite
from ur10_catch.bench.tasks import fresh_world, quiet
from ur10_catch.config import NoiseConfig
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.profiles import profile_named
from ur10_catch.game.runner import run_throw
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.strategies import make_strategy

NOISY = NoiseConfig(distance_m=0.005, angle_deg=0.5)


@dataclass(frozen=True)
class Cell:
    """One target: a profile and noise, and the bounds (caught share, moves) it must meet."""

    profile: str
    noise: NoiseConfig
    min_caught: float
    max_mean: float = np.inf
    max_median: float = np.inf
    max_p95: float = np.inf
    max_max: float = np.inf

    def passes(self, caught: float, moves: np.ndarray) -> bool:
        return bool(caught >= self.min_caught and moves.mean() <= self.max_mean and np.median(moves) <= self.max_median
                    and np.percentile(moves, 95) <= self.max_p95 and moves.max() <= self.max_max)


CELLS = (Cell("exact", NoiseConfig(), 1.0, max_mean=1.75, max_max=3),
         Cell("exact", NOISY, 0.99, max_median=4),
         Cell("coursework", NoiseConfig(), 1.0, max_median=1, max_p95=3),
         Cell("coursework", NOISY, 0.99, max_median=3))


def run_cell(cell: Cell, throws: int, seed: int, calibration: bool = False) -> str:
    """The cell, pass/fail and its figures, on one line; with ``calibration``, more lines: per attempt, how
    many throws got that far, its mean catch score (the posterior's own forecast) and the share it caught."""
    sim = SimConfig(profile=profile_named(cell.profile), noise=cell.noise)
    records, forecasts = [], []     # forecasts: per throw, (attempt's catch score, whether it caught)
    with make_strategy("model", log=quiet, profile=sim.profile, noise=cell.noise) as strategy:
        for i, throw in enumerate(make_suite(throws, seed, sim)):
            record = run_throw(strategy, InProcessArm(fresh_world(sim, throw, seed=seed, index=i)), 300, i)
            records.append(record)
            forecasts.append([(score, record.caught and move == record.moves) for move, score in strategy.scores
                              if move <= record.moves])
    moves = np.array([r.moves for r in records])
    caught = float(np.mean([r.caught for r in records]))
    wall_ms = 1000.0 * float(np.mean([r.wall_time_s for r in records]))
    noise = f"noise {cell.noise.distance_m:g} m {cell.noise.angle_deg:g} deg"
    line = (f"{cell.profile:10s} {noise:22s} {'PASS' if cell.passes(caught, moves) else 'FAIL'}  caught "
            f"{100 * caught:5.1f}%  moves mean {moves.mean():.2f} median {np.median(moves):g} p95 "
            f"{np.percentile(moves, 95):g} max {moves.max()}  {wall_ms:.1f} ms/throw")
    return line + ("\n" + calibration_table(forecasts) if calibration else "")


def calibration_table(forecasts: list) -> str:
    """Per attempt k: throws that reached it, the mean catch score forecast and the share caught there."""
    lines = []
    for k in range(max((len(f) for f in forecasts), default=0)):
        at = np.array([f[k] for f in forecasts if len(f) > k], dtype=float)
        lines.append(f"  attempt {k + 1}: {len(at)} throws, forecast {at[:, 0].mean():.2f}, "
                     f"caught {at[:, 1].mean():.2f}")
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python tools/targets.py", description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=100, help="per cell (the targets are on 1000)")
    parser.add_argument("--seed", type=int, default=31337, help="of the suites (tuned on 123456 and 2026)")
    parser.add_argument("--cells", default="0,1,2,3", help="which cells, by index: exact, exact noisy, "
                        "coursework, coursework noisy")
    parser.add_argument("--calibration", action="store_true", help="per attempt: the posterior's forecast "
                        "catch score beside the share caught")
    args = parser.parse_args(argv)
    print(f"{args.throws} throws per cell, seed {args.seed}")
    for k in (int(k) for k in args.cells.split(",")):
        print(run_cell(CELLS[k], args.throws, args.seed, args.calibration), flush=True)


if __name__ == "__main__":
    main()
