"""``python -m ur10_catch.grade`` / ``ur10-catch-grade``: grade a class of course programs.

Each submission (a folder or a .zip; or a folder of them, a learning platform's export) runs as typed:
``python3 ENTRY`` in a private copy of its folder, beside the course's launch, in a sandbox of its own, on
a clock ``--speed`` times real time, against the same hidden throws (``--seed``, ``--throws``). The
results go to ``--out``: results.json and .csv, report.md and .html, gradescope/, junit.xml and each run's
log (docs/grading.md). Exit status: 0 when every submission was graded, 1 when the grader could not run
some (each is named), 2 for bad arguments or a sandbox that cannot be made.
"""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path

from . import clock, report, sandbox
from .backends import run_local, run_ray
from .options import BACKENDS, COURSE_LAUNCH, GradeOptions
from .plan import Limits
from .record import GradeRecord, Suite
from .run import GraderFault
from .submissions import Unpacking, discover, read_manifest

BAD_ARGUMENTS, GRADER_FAULTS = 2, 1


def parser() -> argparse.ArgumentParser:
    suite, limits = Suite(seed=0, throws=1), Limits()
    p = argparse.ArgumentParser(prog="ur10-catch-grade", description=__doc__.splitlines()[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("submissions", nargs="+", type=Path, help="submission folders or .zip files, or class folders")
    p.add_argument("--out", type=Path, required=True, help="the results folder")
    p.add_argument("--entry", help="every submission's entry script (default: its only top-level .py)")
    p.add_argument("--manifest", type=Path, help="CSV 'submission,entry': per-submission entry scripts")
    p.add_argument("--seed", type=int, required=True, help="seed of the hidden throws (the same for all)")
    p.add_argument("--throws", type=int, default=10, help="throws a submission is given")
    p.add_argument("--time-limit", type=float, default=suite.time_limit_s, help="program seconds per submission")
    p.add_argument("--hang-after", type=float, default=suite.hang_after_s,
                   help="program seconds without a command (while a throw is open) that make it hung")
    p.add_argument("--speed", type=float, default=suite.speed, help="the clock's rate: program s per wall s")
    p.add_argument("--distance-only", action="store_true", help="ball_traj judges the distance alone")
    p.add_argument("--launch", default=" ".join(COURSE_LAUNCH),
                   help="the launch, 'PACKAGE FILE [arg:=value ...]' (it must start the ur10_catch simulation)")
    p.add_argument("--workers", type=int, default=1, help="submissions graded at once")
    p.add_argument("--backend", choices=BACKENDS, default="local", help="local threads, or a Ray cluster")
    p.add_argument("--address", help="HOST:PORT of a Ray cluster's head (--backend ray)")
    p.add_argument("--no-sandbox", action="store_true", help="run programs unconfined (trusted code only)")
    p.add_argument("--processes", type=int, default=limits.processes, help="a program's processes and threads")
    p.add_argument("--memory-mb", type=int, default=limits.memory_mb, help="MiB of address space a process")
    p.add_argument("--output-mb", type=int, default=limits.output_mb, help="MiB of output (and of any file)")
    p.add_argument("--disk-mb", type=int, default=limits.disk_mb, help="MiB for its folder and home")
    return p


def options_from(args) -> GradeOptions:
    words = shlex.split(args.launch)
    if len(words) < 2 or any(":=" in w for w in words[:2]):
        raise ValueError(f"--launch must start 'PACKAGE FILE', got {args.launch!r}")
    suite = Suite(seed=args.seed, throws=args.throws, speed=args.speed, time_limit_s=args.time_limit,
                  hang_after_s=args.hang_after, distance_only=args.distance_only, launch=" ".join(words[:2]))
    return GradeOptions(suite=suite, out=args.out, entry=args.entry,
                        entries=read_manifest(args.manifest) if args.manifest else {},
                        launch=tuple(words[:2]), launch_args=tuple(words[2:]), workers=args.workers,
                        backend=args.backend, address=args.address, sandbox=not args.no_sandbox,
                        limits=Limits(args.processes, args.memory_mb, args.output_mb, args.disk_mb),
                        unpacking=Unpacking())


def _progress(total: int, started: float):
    done = []

    def show(result) -> None:
        done.append(result)
        record = result if isinstance(result, GradeRecord) else None
        line = report.progress_line(len(done), total, record, time.monotonic() - started)
        if not isinstance(result, GradeRecord):
            line += f" grader fault: {str(result).splitlines()[0]}"
        print(line, file=sys.stderr, flush=True)
    return show


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        options = options_from(args)
        submissions = discover(args.submissions)
        if options.sandbox:
            sandbox.check()
        clock.prefix(options.suite.speed)      # refuse now, not once per submission
    except (ValueError, OSError, sandbox.SandboxUnavailable, clock.ClockUnavailable) as error:
        print(f"ur10-catch-grade: {error}", file=sys.stderr)
        return BAD_ARGUMENTS
    options.out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    run = run_ray if options.backend == "ray" else run_local
    results = run(submissions, options, _progress(len(submissions), started))
    records = [r for r in results if isinstance(r, GradeRecord)]
    faults = [r for r in results if isinstance(r, GraderFault)]
    command = "ur10-catch-grade " + " ".join(shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv))
    written = report.write_all(options.out, options.suite, records, command, time.monotonic() - started,
                               options.workers)
    print(f"graded {len(records)} of {len(submissions)} submissions in {time.monotonic() - started:.0f} s: "
          f"{written['markdown']}", flush=True)
    for fault in faults:
        print(f"ur10-catch-grade: not graded: {fault}", file=sys.stderr)
    return GRADER_FAULTS if faults else 0
