"""One bench task, run in this process: a fresh World, this process's strategy instance, one throw's record.

Its own module so that both ways to run tasks import it at module level: worker (the local process pool)
and ray_backend (Ray's workers), which worker imports in turn; neither imports the other from inside a
function. Each process makes one instance per strategy and keeps one PyBullet scene, reused by every task.
"""

from __future__ import annotations

import json
import multiprocessing.util
from dataclasses import dataclass, field, replace

from ..config import NoiseConfig
from ..game.arm import InProcessArm
from ..game.profiles import DEFAULT_PROFILE, Profile
from ..game.runner import ThrowRecord, run_throw
from ..game.sim_config import SimConfig
from ..game.world import World
from ..robot.bullet import BulletScene
from ..strategies import Strategy, make_strategy
from .suite import throw_from_list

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


def worker_strategy(name: str, profile: Profile = DEFAULT_PROFILE, options: dict | None = None,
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


def start_worker() -> None:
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
