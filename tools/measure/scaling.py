"""How the bench's wall time grows with the throws and shrinks with the workers, in-process.

``python tools/scaling.py [--throws 100,200,400] [--workers 1,2] [--strategies ...]``: the default
suite (seed 2026, profile exact) at each size, built and run in each number of worker processes
(``worker.run_seeded``: one pool checks the suite's throws, then runs them); prints a markdown table of the
wall time (suite, runs, all), ms per throw, the CPU time (which a shared machine's load does not change) and
the speed-up over one worker, and checks that every worker
count gives the same records (wall times left out).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from ur10_catch.bench.options import BenchOptions
from ur10_catch.bench.suite import throw_to_list
from ur10_catch.bench.table import markdown_table
from ur10_catch.bench.worker import run_seeded
from ur10_catch.game.profiles import EXACT
from ur10_catch.game.sim_config import SimConfig

WALL_TIMES = ("wall_time_s", "move_wall_time_s")


@dataclass(frozen=True)
class ScalingRow:
    """One run: ``throws`` of the suite for every strategy in ``workers`` processes; wall times in s."""

    throws: int
    workers: int
    suite_s: float
    runs_s: float
    cpu_s: float           # CPU time of this process and its workers, user + system: not stretched by others' load
    same_records: bool     # the same suite and records as with the first worker count

    @property
    def wall_s(self) -> float:
        return self.suite_s + self.runs_s


def outcomes(suite: list, records: list) -> list:
    """What must not depend on the workers: the suite and the records without their wall times."""
    return [throw_to_list(t) for t in suite] + [
        {k: v for k, v in r.as_dict().items() if k not in WALL_TIMES} for r in records]


def cpu_s() -> float:
    """CPU time (s, user + system) of this process and of its workers that have ended (the pool's, once joined)."""
    own, ended = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + ended.ru_utime + ended.ru_stime


def measure(throws: list, workers: list, strategies: tuple | None = None) -> list:
    """A ScalingRow per (throws, workers), sizes in the order given, worker counts interleaved within each."""
    rows = []
    for n in throws:
        first = None
        for w in workers:
            options = BenchOptions(throws=n, workers=w, progress=False, sim=SimConfig(profile=EXACT),
                                   **({"strategies": strategies} if strategies else {}))
            timing, cpu_before = {}, cpu_s()
            found = outcomes(*run_seeded(options, timing))
            first = found if first is None else first
            rows.append(ScalingRow(n, w, timing["suite_s"], timing["runs_s"], cpu_s() - cpu_before, found == first))
            print(f"throws {n}, workers {w}: {timing['suite_s'] + timing['runs_s']:.1f} s", file=sys.stderr,
                  flush=True)
    return rows


COLUMNS = (
    ("throws", lambda r, _: f"{r.throws}"),
    ("workers", lambda r, _: f"{r.workers}"),
    ("suite s", lambda r, _: f"{r.suite_s:.1f}"),
    ("runs s", lambda r, _: f"{r.runs_s:.1f}"),
    ("wall s", lambda r, _: f"{r.wall_s:.1f}"),
    ("ms per throw", lambda r, _: f"{1000 * r.wall_s / r.throws:.0f}"),
    ("CPU s", lambda r, _: f"{r.cpu_s:.1f}"),
    ("CPU ms per throw", lambda r, _: f"{1000 * r.cpu_s / r.throws:.0f}"),
    ("speed-up over 1 worker", lambda r, one: f"{one.wall_s / r.wall_s:.2f}x" if one else "-"),
    ("same records", lambda r, _: "yes" if r.same_records else "NO"),
)


def table(rows: list) -> str:
    """The rows as a markdown table; the speed-up against the one-worker row of the same size, if any."""
    ones = {r.throws: r for r in rows if r.workers == 1}
    return markdown_table([], ([h for h, _ in COLUMNS],
                             [[show(r, ones.get(r.throws)) for _, show in COLUMNS] for r in rows]))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python tools/scaling.py", description=__doc__.splitlines()[0])
    p.add_argument("--throws", default="100,200,400", help="suite sizes, comma-separated (default 100,200,400)")
    p.add_argument("--workers", default="1,2", help="worker counts, comma-separated (default 1,2)")
    p.add_argument("--strategies", help="comma-separated (default: all)")
    p.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    args = p.parse_args(argv)
    start = time.perf_counter()
    rows = measure([int(n) for n in args.throws.split(",")], [int(w) for w in args.workers.split(",")],
                   tuple(args.strategies.split(",")) if args.strategies else None)
    print(f"{os.cpu_count()} cores; {time.perf_counter() - start:.0f} s in all\n")
    print(table(rows))
    if args.json:
        Path(args.json).write_text(json.dumps([{**r.__dict__, "wall_s": r.wall_s} for r in rows], indent=1) + "\n")
    return 0 if all(r.same_records for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
