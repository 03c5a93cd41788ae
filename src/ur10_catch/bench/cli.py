"""The command line of ``python -m ur10_catch.bench`` (see the package docstring for what it does)."""

from __future__ import annotations

import argparse
import dataclasses
import shlex
import sys
import time
from pathlib import Path

from ..config import NoiseConfig
from ..exceptions import ConfigError, Ur10CatchError
from ..game.profiles import PROFILES, profile_named
from ..game.sim_config import SimConfig
from ..robot.motion_rules import MOTION_RULES, PROFILE_RULES, rules_named
from ..strategies import options_by_strategy, parse_options
from . import results, sweep
from .options import BACKENDS, BenchOptions
from .report import write_report
from .ros_bench import RosOptions, compare, failures, ros_cells
from .suite import throw_from_list
from .table import markdown_table, summarise, text_table
from .worker import check_strategies, run_seeded


def parser() -> argparse.ArgumentParser:
    d = BenchOptions()
    p = argparse.ArgumentParser(prog="python -m ur10_catch.bench",
                                description="Benchmark catch strategies over a seeded suite of throws.")
    p.add_argument("--strategies", default=",".join(d.strategies),
                   help=f"comma-separated strategy names or import paths module:Class, e.g. "
                        f"greedy,my_search:RandomSearch (default: all built-in, {','.join(d.strategies)})")
    p.add_argument("--strategy-options", default="", metavar="YAML",
                   help="the strategies' options as one YAML or JSON mapping (@FILE: read it from FILE): "
                        "strategy -> options, e.g. '{model: {max_attempts: 8}, greedy: {home_selection: fixed}}', "
                        "or, with one strategy, its options alone, e.g. '{fit: {loss: linear}}'"),
    p.add_argument("--throws", type=int, default=d.throws, help=f"throws in the suite (default {d.throws})")
    p.add_argument("--seed", type=int, default=d.seed, help=f"seed of the suite (default {d.seed})")
    p.add_argument("--also-seed", type=int, action="append", default=[], metavar="SEED",
                   help="also run every strategy on a suite of the same size with this seed (repeatable); "
                        "reported as a table of its own")
    p.add_argument("--profile", default=d.sim.profile.name, choices=sorted(PROFILES),
                   help=f"throw and error model (default {d.sim.profile.name}; coursework: the course staff's)")
    p.add_argument("--also-profile", action="append", default=[], metavar="PROFILE", choices=sorted(PROFILES),
                   help="also run every strategy on a suite of the same size and seed drawn under this profile "
                        "(repeatable); reported as a table of its own")
    p.add_argument("--robot", default=PROFILE_RULES, choices=[PROFILE_RULES, *MOTION_RULES],
                   help="motion rules (default: the profile's); real: a real UR10's, where a contact on a move's "
                        "path is a protective stop that ends the throw")
    p.add_argument("--max-moves", type=int, default=d.max_moves,
                   help=f"move budget per throw (default {d.max_moves})")
    p.add_argument("--distance-noise", type=float, default=d.sim.noise.distance_m, metavar="M",
                   help="sensor noise: standard deviation (m) of the Gaussian on every distance error the "
                        "strategies read (default 0: exact); caught is decided on the true errors")
    p.add_argument("--angle-noise", type=float, default=d.sim.noise.angle_deg, metavar="DEG",
                   help="sensor noise: standard deviation (deg) of the Gaussian on every angular error (default 0)")
    p.add_argument("--sweep", nargs="+", default=[], metavar="AXIS=V1,V2",
                   help="run every strategy in each cell of a grid, the cartesian product of the words: "
                        "AXIS=V1,V2,... with AXIS one of profile, distance_noise (m), angle_noise (deg), max_moves; "
                        "AXIS1:AXIS2=A1:B1,A2:B2 for levels that go together, noise=D:A,... short for "
                        "distance_noise:angle_noise (e.g. --sweep profile=exact,coursework noise=0:0,0.005:0.5). "
                        "The same suite (--seed, drawn per profile) in every cell; a table per cell, a summary "
                        "matrix, a plot with --plots/--report, each cell in --json; the first cell stands for the "
                        "run (its table, plots, --record, --ros). A swept axis overrides its flag")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: every core)")
    p.add_argument("--backend", default=d.backend, choices=BACKENDS,
                   help="where the throws run: local worker processes, or Ray tasks (default local)")
    p.add_argument("--address", metavar="HOST:PORT", help="with --backend ray: join the Ray cluster whose head is "
                                                          "there (default: start a local Ray of --workers CPUs)")
    p.add_argument("--json", metavar="FILE", help="write every per-throw record and the summary as JSON")
    p.add_argument("--plots", metavar="DIR", help="write the plots (PNG) into DIR")
    p.add_argument("--report", metavar="DIR", help="write DIR/benchmarks.md with the plots in DIR/img/")
    p.add_argument("--record", metavar="FILE.gif", help="render one throw of the first strategy as a GIF")
    p.add_argument("--record-throw", type=int, default=None, metavar="INDEX",
                   help="the suite index to record (default: the first throw every strategy caught)")
    p.add_argument("--ros", action="store_true", help="also run the first --ros-throws throws through the real "
                                                      "nodes and report the ROS cost per move")
    p.add_argument("--ros-throws", type=int, default=10, help="throws per strategy over ROS (default 10)")
    p.add_argument("--ros-rounds", type=int, default=RosOptions.rounds, metavar="N",
                   help=f"with --ros, paired ROS and in-process rounds, figures their medians (default "
                        f"{RosOptions.rounds})")
    p.add_argument("--ros-setup", type=Path, default=None, metavar="SETUP_BASH",
                   help="with --ros, the workspace to source (e.g. build/ws/devel/setup.bash); default: this "
                        "shell's, already sourced")
    p.add_argument("--ros-timeout", type=float, default=30.0,
                   help="s to wait for roscore and the simulation to come up (default 30)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


class UsageError(ValueError):
    """A bad command line: printed as one line, exit status 2."""


def options_from(args) -> BenchOptions:
    """BenchOptions from the parsed arguments; UsageError for a bad value or an unknown strategy."""
    names = tuple(n.strip() for n in args.strategies.split(",") if n.strip())
    try:
        given = options_by_strategy(parse_options(args.strategy_options), names) if names else {}
        noise = NoiseConfig(distance_m=args.distance_noise, angle_deg=args.angle_noise)
        options = BenchOptions(strategies=names, throws=args.throws, seed=args.seed, max_moves=args.max_moves,
                               workers=args.workers, progress=not args.no_progress,
                               backend=args.backend, address=args.address,
                               sim=SimConfig(profile=profile_named(args.profile), noise=noise,
                                             motion_rules=rules_named(args.robot)),
                               strategy_options={name: own for name, own in given.items() if own})
        check_strategies(names, options.strategy_options, options.sim.profile)
    except (ValueError, ConfigError) as error:
        raise UsageError(str(error)) from None
    if args.record_throw is not None and not 0 <= args.record_throw < options.throws:
        raise UsageError(f"--record-throw {args.record_throw} is not in the suite (0 to {options.throws - 1})")
    if args.ros_rounds < 1:
        raise UsageError(f"--ros-rounds {args.ros_rounds}: at least one round is needed")
    return options


def _say(line: str = "") -> None:
    print(line, flush=True)


def _pictures(args, options, doc, records):
    images, recording = {}, None
    folder = Path(args.report) / "img" if args.report else (Path(args.plots) if args.plots else None)
    if folder is not None:
        from .plots import write_all
        images = write_all(records, options.strategies, options.max_moves, folder, options.sim)
        if doc.get("sweep"):
            from .plots import sweep_plot
            images["sweep"] = sweep_plot(doc["sweep"]["cells"], options.strategies, folder / "sweep.png")
    if args.record:
        from .recording import record_throw
        index = args.record_throw if args.record_throw is not None else results.pick_throw(records)
        throw = throw_from_list(results.throw_of(records, index), options.sim.throw.gravity_mps2)
        recording = record_throw(options.strategies[0], throw, args.record, options.sim, options.max_moves, index,
                                 seed=options.seed, strategy_options=options.options_of(options.strategies[0]))
        _say(f"recording: {recording.path} ({recording.frames} frames, {options.strategies[0]} on throw {index})")
    return images, recording


def _in_process(options: BenchOptions) -> tuple:
    """(suite, records, wall s) of the in-process run, with its table printed."""
    start = time.perf_counter()
    suite, records = run_seeded(options)   # the suite built in the workers, then run there
    wall = time.perf_counter() - start
    noise = options.sim.noise
    noisy = f", sensor noise {noise.distance_m:g} m / {noise.angle_deg:g} deg" if noise.enabled else ""
    _say(f"suite: {options.throws} throws, seed {options.seed}, move budget {options.max_moves}{noisy}; "
         f"{options.worker_count} workers, {wall:.1f} s")
    _say(text_table(summarise(records, options.strategies)))
    return suite, records, wall


def _sweep(args, options: BenchOptions) -> tuple:
    """(cells, the JSON sweep section) of --sweep (tables and the summary matrix printed); ((), None) without."""
    if not args.sweep:
        return (), None
    try:
        axes = sweep.parse_sweep(args.sweep)
    except sweep.SweepError as error:
        raise UsageError(str(error)) from None
    cells = sweep.run_sweep(options, axes, say=_say)
    section = sweep.section(args.sweep, axes, cells)
    _say(f"\nsweep: {len(cells)} cells ({' '.join(args.sweep)}), catch rate and moves median / p95:")
    _say(text_table([], sweep.matrix(section["cells"], options.strategies)))
    return cells, section


def _other_suites(args, options: BenchOptions) -> list:
    """The --also-seed and --also-profile suites: per suite, its JSON section (tables printed)."""
    suites = []
    variants = [dataclasses.replace(options, seed=seed) for seed in args.also_seed]
    variants += [dataclasses.replace(options, sim=dataclasses.replace(options.sim, profile=profile_named(name)))
                 for name in args.also_profile]
    for other in variants:
        _say("")
        _, records, wall = _in_process(other)
        summaries = summarise(records, other.strategies)
        suites.append(results.other_suite(other, wall, records, summaries))
    return suites


def _over_ros(args, options: BenchOptions, suite: list) -> tuple:
    """(the JSON ros section, its table cells, failed rows) of the --ros comparison, printed."""
    section = compare(options, RosOptions(throws=args.ros_throws, timeout_s=args.ros_timeout,
                                          rounds=args.ros_rounds, setup_bash=args.ros_setup), suite)
    cells = ros_cells(section)
    _say("\nover ROS (same throws, own roscore and throw_sim):")
    _say(text_table([], cells))
    for row in failures(section):
        print(f"ur10_catch.bench: over ROS, {row['error']}", file=sys.stderr)
    return section, cells, failures(section)


def run(args, command: str) -> int:
    """The whole run: 0, or 1 when a strategy failed over ROS (everything else is written all the same)."""
    options = options_from(args)
    cells, sweep_section = _sweep(args, options)
    if cells:   # the first cell stands for the run
        options, suite, records, wall = cells[0].options, cells[0].suite, cells[0].records, cells[0].wall_time_s
    else:
        suite, records, wall = _in_process(options)
    summaries = summarise(records, options.strategies)
    others = _other_suites(args, options)
    ros_section, ros_text, failed = _over_ros(args, options, suite) if args.ros else (None, None, [])
    doc = results.document(command, options, options.worker_count, wall, records, summaries, ros_section, others,
                           sweep_section)
    if args.json:
        _say(f"records: {results.write(args.json, doc)}")
    images, recording = _pictures(args, options, doc, records)
    if args.report:
        table = markdown_table([], ros_text) if ros_text else None
        _say(f"report: {write_report(args.report, doc, summaries, images, table, recording)}")
    return 1 if failed else 0


def recorded_command(argv: list, here: Path | None = None) -> str:
    """The command line as the results and the report record it: each path below ``here`` (the working
    folder) written relative to it, so a generated page holds no path of the machine that made it."""
    here = (here or Path.cwd()).resolve()

    def portable(word: str) -> str:
        name, equals, value = word.rpartition("=") if word.startswith("-") and "=" in word else ("", "", word)
        path = Path(value)
        if path.is_absolute() and here in path.resolve().parents:
            value = str(path.resolve().relative_to(here))
        return shlex.quote(f"{name}{equals}{value}")

    return " ".join(["python -m ur10_catch.bench", *map(portable, argv)])


def main(argv=None) -> int:
    """Parse ``argv`` (default sys.argv[1:]), run, print; 0 on success, 1 on a bench error, 2 on bad usage.

    A strategy that raises is a bug, not a bench error: its traceback is shown as it is.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser().parse_args(argv)
    command = recorded_command(argv)
    try:
        return run(args, command)
    except UsageError as error:
        print(f"ur10_catch.bench: {error}", file=sys.stderr)
        return 2
    except Ur10CatchError as error:
        print(f"ur10_catch.bench: {error}", file=sys.stderr)
        return 1
