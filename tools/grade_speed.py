#!/usr/bin/env python3
"""The grader at several clock speeds, side by side: whether each submission's outcome at X is its outcome
at 1x, and the wall time it took; and the throughput of a class of copies.

    python tools/grade_speed.py outcomes --speeds 1,10,20 --out build/grade_speed
    python tools/grade_speed.py throughput --copies 20 --throws 10 --speed 20 --workers 2 --out build/grade_tp

Run in a sourced workspace, as root (the grader's sandbox). Each speed grades the same class with the same
suite (``python -m ur10_catch.grade``); the table compares status and catches per submission against the
first speed's. ``throughput`` grades ``--copies`` copies of one submission (tests/grading/class/good) and
reports submissions an hour.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from ur10_catch.grade import report  # noqa: E402

CLASS = ROOT / "tests" / "grading" / "class"
MANIFEST = ROOT / "tests" / "grading" / "manifest.csv"


def grade(klass: Path, out: Path, speed: float, args) -> tuple:
    """Grade ``klass`` at ``speed``: ({submission: record}, wall s)."""
    shutil.rmtree(out, ignore_errors=True)
    command = [sys.executable, "-m", "ur10_catch.grade", str(klass), "--out", str(out), "--seed", str(args.seed),
               "--throws", str(args.throws), "--speed", f"{speed:g}", "--time-limit", str(args.time_limit),
               "--hang-after", str(args.hang_after), "--workers", str(args.workers), "--entry", "catch.py",
               "--manifest", str(MANIFEST), "--memory-mb", "1024", "--processes", "128", "--output-mb", "4",
               "--disk-mb", "64"]
    started = time.monotonic()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    wall = time.monotonic() - started
    return {r.submission: r for r in report.read_results(out / "results.json")[1]}, wall


def outcomes(args) -> dict:
    speeds = [float(s) for s in args.speeds.split(",")]
    runs = {s: grade(Path(args.klass), Path(args.out) / f"x{s:g}", s, args) for s in speeds}
    base, (base_records, _) = speeds[0], runs[speeds[0]]
    print(f"| submission | {' | '.join(f'x{s:g}: status, caught, wall s' for s in speeds)} | same as x{base:g} |")
    print(f"|---|{'---|' * len(speeds)}---|")
    same_all = {}
    for name in sorted(base_records):
        cells, same = [], []
        for s in speeds:
            r = runs[s][0][name]
            cells.append(f"{r.status}, {r.caught}, {r.wall_s:.1f}")
            b = base_records[name]
            same.append((r.status, r.caught) == (b.status, b.caught))
        same_all[name] = same
        differ = ", ".join(f"x{s:g}" for s, ok in zip(speeds, same) if not ok)
        print(f"| {name} | {' | '.join(cells)} | {'no: ' + differ if differ else 'yes'} |")
    for s in speeds:
        print(f"x{s:g}: the class in {runs[s][1]:.0f} s of wall time ({runs[base][1] / runs[s][1]:.1f}x faster "
              f"than x{base:g})")
    return {f"x{s:g}": {"wall_s": runs[s][1], "records": {n: r.as_dict() for n, r in runs[s][0].items()}}
            for s in speeds}


def throughput(args) -> dict:
    klass = Path(args.out) / "class"
    shutil.rmtree(klass, ignore_errors=True)
    for k in range(args.copies):
        shutil.copytree(CLASS / "good", klass / f"good_{k:03d}")
    records, wall = grade(klass, Path(args.out) / "graded", args.speed, args)
    caught = sum(r.caught for r in records.values())
    rate = 3600.0 * len(records) / wall
    print(f"{len(records)} submissions x {args.throws} throws at x{args.speed:g}, {args.workers} workers: "
          f"{wall:.0f} s of wall time, {rate:.0f} submissions an hour; {caught} of "
          f"{len(records) * args.throws} throws caught; statuses {sorted({r.status for r in records.values()})}")
    return {"copies": args.copies, "wall_s": wall, "per_hour": rate, "caught": caught}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("outcomes", "throughput"))
    parser.add_argument("--class", dest="klass", default=str(CLASS), help="the class to grade (outcomes)")
    parser.add_argument("--speeds", default="1,10,20", help="outcomes: the speeds, the first the reference")
    parser.add_argument("--speed", type=float, default=20.0, help="throughput: the speed")
    parser.add_argument("--copies", type=int, default=20, help="throughput: copies of the good submission")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--throws", type=int, default=2)
    parser.add_argument("--time-limit", type=float, default=150.0)
    parser.add_argument("--hang-after", type=float, default=40.0)
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    result = outcomes(args) if args.what == "outcomes" else throughput(args)
    Path(args.out).mkdir(parents=True, exist_ok=True)
    (Path(args.out) / f"{args.what}.json").write_text(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
