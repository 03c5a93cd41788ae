"""Running strategies in-process over a suite, one throw per task, in parallel worker processes.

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
import multiprocessing.util
import time
from dataclasses import dataclass

from tqdm import tqdm

from ..arm import InProcessArm
from ..bullet import BulletScene
from ..config import SimConfig, replace
from ..profiles import EXACT, Profile
from ..runner import ThrowRecord, run_throw
from ..strategies import Strategy, make_strategy
from ..world import World
from .options import BenchOptions
from .suite import make_suite, throw_from_list, throw_to_list

_SCENE: BulletScene | None = None  # one PyBullet client per process, reused by every task
_STRATEGIES: dict = {}              # this process's strategy instances by (name, profile), reused by every task


def quiet(_line: str) -> None:
    """A strategy log that prints nothing (the bench reports records, not the Figure 8/9 lines)."""


@dataclass(frozen=True)
class Task:
    """One run: ``strategy`` on throw number ``index`` ([x0, y0, z0, vx, vy, vz]) within ``max_moves``."""

    strategy: str
    index: int
    throw: list
    max_moves: int
    sim: SimConfig


def _scene() -> BulletScene:
    global _SCENE
    if _SCENE is None:
        _SCENE = BulletScene()
    return _SCENE


def worker_strategy(name: str, profile: Profile = EXACT) -> Strategy:
    """This process's instance of strategy ``name`` for ``profile``, made on its first task."""
    key = (name, profile)
    if key not in _STRATEGIES:
        _STRATEGIES[key] = make_strategy(name, log=quiet, profile=profile)
    return _STRATEGIES[key]


def close_strategies() -> None:
    """Close this process's strategy instances (a model strategy holds a physics client)."""
    while _STRATEGIES:
        _STRATEGIES.popitem()[1].close()


def _start_worker() -> None:
    """Pool initializer: close the worker's strategies as it exits (after the pool is closed and joined)."""
    multiprocessing.util.Finalize(None, close_strategies, exitpriority=10)


def fresh_world(sim: SimConfig, throw, scene: BulletScene | None = None, **world_options) -> World:
    """A World at the start joints holding ``throw`` (a Throw)."""
    return World(replace(sim, seed=0), scene=scene or _scene(), first_throw=throw, **world_options)


def run_task(task: Task) -> ThrowRecord:
    """Run one task and return its record, with the throw's parameters filled in after the fact."""
    world = fresh_world(task.sim, throw_from_list(task.throw, task.sim.throw.gravity_mps2))
    record = run_throw(worker_strategy(task.strategy, task.sim.profile), InProcessArm(world), task.max_moves,
                       task.index)
    record.throw = list(task.throw)
    return record


def tasks_for(options: BenchOptions, suite: list) -> list:
    """One task per (throw, strategy), throw-major so that progress advances evenly over the strategies."""
    return [Task(name, i, throw_to_list(throw), options.max_moves, options.sim)
            for i, throw in enumerate(suite) for name in options.strategies]


def check_strategies(names) -> None:
    """Make each strategy once, so that an unknown name fails (ValueError) before any process starts."""
    for name in names:
        with make_strategy(name, log=quiet):
            pass


def run_suite(options: BenchOptions, suite: list) -> list:
    """Every strategy over every throw of ``suite``; records sorted by strategy (as listed), then throw."""
    check_strategies(options.strategies)
    tasks = tasks_for(options, suite)
    with _maps(min(options.worker_count, len(tasks))) as (_, unordered):
        return _run_tasks(options, tasks, unordered)


def run_seeded(options: BenchOptions, timing: dict | None = None) -> tuple:
    """(suite, records): the suite of ``options`` (seed, throws, profile) built in the workers, then every
    strategy over it (as ``run_suite``), in one pool: the workers start once and check throws, then run them.
    ``timing`` (a dict) gets suite_s (the pool's start included) and runs_s: wall times (s)."""
    check_strategies(options.strategies)
    timing = {} if timing is None else timing
    start = time.perf_counter()
    with _maps(options.worker_count) as (ordered, unordered):
        suite = make_suite(options.throws, options.seed, options.sim, chunk_map=ordered)
        timing["suite_s"] = time.perf_counter() - start
        records = _run_tasks(options, tasks_for(options, suite), unordered)
    timing["runs_s"] = time.perf_counter() - start - timing["suite_s"]
    return suite, records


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
    with multiprocessing.get_context("spawn").Pool(workers, initializer=_start_worker) as pool:
        yield pool.imap, pool.imap_unordered
        pool.close()   # let the workers exit (and close their strategies) rather than be terminated
        pool.join()


def _run_tasks(options: BenchOptions, tasks: list, unordered) -> list:
    bar = dict(total=len(tasks), disable=not options.progress, desc="bench", unit="throw", smoothing=0.1)
    records = list(tqdm(unordered(run_task, tasks), **bar))
    order = {name: k for k, name in enumerate(options.strategies)}
    return sorted(records, key=lambda r: (order[r.strategy], r.index))
