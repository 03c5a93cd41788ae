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
import json
import multiprocessing
import multiprocessing.util
import time
from dataclasses import dataclass, field

from tqdm import tqdm

from ..config import NoiseConfig, SimConfig, replace
from ..game.arm import InProcessArm
from ..game.profiles import EXACT, Profile
from ..game.runner import ThrowRecord, run_throw
from ..game.world import World
from ..robot.bullet import BulletScene
from ..strategies import Strategy, make_strategy
from .options import BenchOptions
from .suite import make_suite, throw_from_list, throw_to_list

_SCENE: BulletScene | None = None  # one PyBullet client per process, reused by every task
EXACT_READINGS = NoiseConfig()
_STRATEGIES: dict = {}              # this process's strategies by (name, profile, noise, options), reused by every task


def quiet(_line: str) -> None:
    """A strategy log that prints nothing (the bench reports records, not the Figure 8/9 lines)."""


@dataclass(frozen=True)
class Task:
    """One run: ``strategy`` (a name or module:Class, with ``options``) on throw number ``index``
    ([x0, y0, z0, vx, vy, vz]) of the suite seeded ``seed`` (which, with the index, seeds the throw's sensor
    noise) within ``max_moves``."""

    strategy: str
    index: int
    throw: list
    max_moves: int
    sim: SimConfig
    options: dict = field(default_factory=dict)
    seed: int = 0


def _scene() -> BulletScene:
    global _SCENE
    if _SCENE is None:
        _SCENE = BulletScene()
    return _SCENE


def worker_strategy(name: str, profile: Profile = EXACT, options: dict | None = None,
                    noise: NoiseConfig = EXACT_READINGS) -> Strategy:
    """This process's instance of strategy ``name`` for ``profile``, sensor ``noise`` and ``options``, made on
    its first task (a spawned worker imports a module:Class strategy here, from the parent's sys.path)."""
    key = (name, profile, noise, json.dumps(options or {}, sort_keys=True, default=repr))
    if key not in _STRATEGIES:
        _STRATEGIES[key] = make_strategy(name, log=quiet, profile=profile, options=options, noise=noise)
    return _STRATEGIES[key]


def close_strategies() -> None:
    """Close this process's strategy instances (a model strategy holds a physics client)."""
    while _STRATEGIES:
        _STRATEGIES.popitem()[1].close()


def _start_worker() -> None:
    """Pool initializer: close the worker's strategies as it exits (after the pool is closed and joined)."""
    multiprocessing.util.Finalize(None, close_strategies, exitpriority=10)


def fresh_world(sim: SimConfig, throw, scene: BulletScene | None = None, seed: int = 0, index: int = 0,
                **world_options) -> World:
    """A World at the start joints holding ``throw`` (a Throw), as throw ``index`` of a simulation seeded
    ``seed`` (its sensor noise is that throw's)."""
    return World(replace(sim, seed=seed), scene=scene or _scene(), first_throw=throw, first_index=index,
                 **world_options)


def run_task(task: Task) -> ThrowRecord:
    """Run one task and return its record, named as the strategy was given, with the throw's parameters
    filled in after the fact."""
    world = fresh_world(task.sim, throw_from_list(task.throw, task.sim.throw.gravity_mps2), seed=task.seed,
                        index=task.index)
    strategy = worker_strategy(task.strategy, task.sim.profile, task.options, task.sim.noise)
    record = run_throw(strategy, InProcessArm(world), task.max_moves, task.index)
    record.strategy, record.throw = task.strategy, list(task.throw)
    return record


def tasks_for(options: BenchOptions, suite: list) -> list:
    """One task per (throw, strategy), throw-major so that progress advances evenly over the strategies."""
    return [Task(name, i, throw_to_list(throw), options.max_moves, options.sim, options.options_of(name),
                 options.seed)
            for i, throw in enumerate(suite) for name in options.strategies]


def check_strategies(names, options: dict | None = None, profile: Profile = EXACT) -> None:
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
    with multiprocessing.get_context("spawn").Pool(workers, initializer=_start_worker) as pool:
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
        from . import ray_backend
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
