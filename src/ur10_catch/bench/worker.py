"""Running strategies in-process over a suite, one throw per task, in parallel worker processes or on Ray.

Every run starts from a fresh World at the configured start joints with the suite's throw (a World costs
about 0.4 ms to make, against ~100 ms for a throw: not worth a reset). ``run_seeded`` also builds the suite
in the same workers (``suite.make_suite`` with the pool's ordered map). Each worker
process makes one instance per strategy and reuses it for every throw it runs (a strategy starts each throw
afresh: its own physics client is made once, not per throw), closing them when the worker ends; so a record
depends only on (strategy, throw), never on which worker ran it or in what order.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import time

from tqdm import tqdm

from ..game.profiles import DEFAULT_PROFILE, Profile
from ..strategies import make_strategy
from . import ray_backend
from .options import BenchOptions
from .suite import make_suite, throw_to_list
from .tasks import Task, close_strategies, quiet, run_task, start_worker


def tasks_for(options: BenchOptions, suite: list) -> list:
    """One task per (throw, strategy), throw-major so that progress advances evenly over the strategies."""
    return [Task(name, i, throw_to_list(throw), options.max_moves, options.sim, options.options_of(name),
                 options.seed)
            for i, throw in enumerate(suite) for name in options.strategies]


def check_strategies(names, options: dict | None = None, profile: Profile = DEFAULT_PROFILE) -> None:
    """Make each strategy once (with its ``options``: name -> mapping), so that an unknown name, import path
    or option fails (ValueError) before any process starts."""
    for name in names:
        with make_strategy(name, log=quiet, profile=profile, options=(options or {}).get(name)):
            pass


def _run_numbered(item: tuple) -> tuple:
    """(k, record) of the k-th task: the pool hands records back in completion order."""
    k, task = item
    return k, run_task(task)


@contextlib.contextmanager
def _maps(workers: int):
    """(ordered map, unordered map) over ``workers`` processes; for one, builtin map in this process."""
    if workers == 1:
        try:
            yield map, map
        finally:
            close_strategies()
        return
    # spawn, not fork: each worker gets a clean PyBullet client rather than a copy of the parent's state.
    with multiprocessing.get_context("spawn").Pool(workers, initializer=start_worker) as pool:
        yield pool.imap, pool.imap_unordered
        pool.close()   # let the workers exit (and close their strategies) rather than be terminated
        pool.join()


def _bar(options: BenchOptions, total: int) -> dict:
    return dict(total=total, disable=not options.progress, desc="bench", unit="throw", smoothing=0.1)


def _run_local(tasks: list, options: BenchOptions, unordered) -> list:
    """The records of ``tasks`` in their order, through ``unordered`` (a pool's imap_unordered, or map)."""
    done = dict(tqdm(unordered(_run_numbered, enumerate(tasks)), **_bar(options, len(tasks))))
    return [done[k] for k in range(len(tasks))]


def run_tasks(tasks: list, options: BenchOptions, unordered=None) -> list:
    """The records of ``tasks`` in their order, on ``options.backend``, with a progress bar; locally through
    ``unordered`` when given (a running pool's), else in a pool of its own.

    The hook for runs of several suites (a sweep's cells): their tasks may go in one call, each Task
    carrying its own settings; the backend's settings come from ``options``.
    """
    if options.backend == "ray":
        with tqdm(**_bar(options, len(tasks))) as progress:
            return ray_backend.run_tasks(tasks, options, progress)
    if unordered is not None:
        return _run_local(tasks, options, unordered)
    with _maps(min(options.worker_count, len(tasks))) as (_, own):
        return _run_local(tasks, options, own)


def _sorted(options: BenchOptions, records: list) -> list:
    order = {name: k for k, name in enumerate(options.strategies)}
    return sorted(records, key=lambda r: (order[r.strategy], r.index))


def run_suite(options: BenchOptions, suite: list) -> list:
    """Every strategy over every throw of ``suite``; records sorted by strategy (as listed), then throw."""
    check_strategies(options.strategies, options.strategy_options, options.sim.profile)
    return _sorted(options, run_tasks(tasks_for(options, suite), options))


def run_seeded(options: BenchOptions, timing: dict | None = None) -> tuple:
    """(suite, records): the suite of ``options`` (seed, throws, profile) built in the workers, then every
    strategy over it (as ``run_suite``), in one pool: the workers start once and check throws, then run them
    (on the ray backend the suite is built here and the runs go to Ray).
    ``timing`` (a dict) gets suite_s (the pool's start included) and runs_s: wall times (s)."""
    check_strategies(options.strategies, options.strategy_options, options.sim.profile)
    timing = {} if timing is None else timing
    start = time.perf_counter()
    workers = 1 if options.backend == "ray" else options.worker_count
    with _maps(workers) as (ordered, unordered):
        suite = make_suite(options.throws, options.seed, options.sim, chunk_map=ordered)
        timing["suite_s"] = time.perf_counter() - start
        records = run_tasks(tasks_for(options, suite), options, unordered)
    timing["runs_s"] = time.perf_counter() - start - timing["suite_s"]
    return suite, _sorted(options, records)
