"""Seeded throw suites: the throws a simulation seeded with ``seed`` hands out, in order.

The suite never depends on the number of workers; it is the same sequence the ROS node ``throw_sim`` hands
out with ``~seed`` set to the same value. A World's sampler draws candidates (six uniform draws each, so the
candidate stream depends on the seed alone) and keeps the acceptable ones; here the parent draws the
candidates and the acceptability checks (reach checks: nearly all of the cost) may run in worker processes,
in chunks, the parent keeping the first ``throws`` accepted in the stream's order.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import replace
from typing import Callable  # collections.abc.Callable is subscriptable only from Python 3.9

import numpy as np

from ..exceptions import Ur10CatchError
from ..game.sim_config import SimConfig
from ..game.throws import Throw, ThrowSampler
from ..game.world import World
from ..robot.bullet import BulletScene

CHECK_CHUNK = 8     # candidates per checking task: a few tens of ms of reach checks, against ~1 ms of messaging

_CHECKER: dict = {}    # this process's checking World (of the last SimConfig asked for), reused by every chunk

# map(function, chunks) -> the results in order: builtin map, or a process pool's imap
ChunkMap = Callable[[Callable, Iterable], Iterator]


def make_suite(throws: int, seed: int, sim: SimConfig = SimConfig(), chunk_map: ChunkMap = map) -> list:
    """``throws`` catchable throws (list of Throw): the first ``throws`` a World seeded ``seed`` draws.

    ``chunk_map`` runs ``check_chunk`` over chunks of candidates (a pool's ``imap`` checks them in its
    workers); raises Ur10CatchError, as the World's sampler does, after ``max_draws`` rejections in a row.
    """
    sampler = ThrowSampler(sim.profile, np.random.default_rng(seed))
    suite, rejected_in_a_row = [], 0
    while len(suite) < throws:
        need = throws - len(suite)
        batch = [sampler.draw_any() for _ in range(need + need // 16 + CHECK_CHUNK)]   # ~98% are accepted
        chunks = [(sim, [throw_to_list(t) for t in batch[i:i + CHECK_CHUNK]])
                  for i in range(0, len(batch), CHECK_CHUNK)]
        flags = [ok for found in chunk_map(check_chunk, chunks) for ok in found]
        for throw, ok in zip(batch, flags):
            rejected_in_a_row = 0 if ok else rejected_in_a_row + 1
            if rejected_in_a_row >= sampler.max_draws:
                raise Ur10CatchError(f"no catchable throw in {sampler.max_draws} draws: are the throw ranges "
                                     "reachable?")
            if ok:
                suite.append(throw)
                if len(suite) == throws:
                    break
    return suite


def check_chunk(chunk: tuple) -> list:
    """(sim, [throw lists]) -> whether a World of ``sim`` at the start joints would hand out each throw."""
    sim, throws = chunk
    world = _checker(sim)
    return [bool(world.sampler.is_acceptable(throw_from_list(t, sim.throw.gravity_mps2))) for t in throws]


def _checker(sim: SimConfig) -> World:
    """This process's World for checking throws of ``sim`` (it never moves: its pose is the start pose); one
    at a time, so a process going through many configurations holds one physics client for them."""
    if sim not in _CHECKER:
        while _CHECKER:
            _CHECKER.popitem()[1].scene.close()
        _CHECKER[sim] = World(replace(sim, seed=0), scene=BulletScene())
    return _CHECKER[sim]


def throw_to_list(throw: Throw) -> list:
    """[x0, y0, z0, vx, vy, vz] as plain floats: launch point (m) and velocity (m/s), base."""
    return [float(v) for v in throw.as_array()]


def throw_from_list(values, gravity_mps2: float) -> Throw:
    """The Throw of a [x0, y0, z0, vx, vy, vz] list."""
    return Throw.from_array(np.asarray(values, dtype=float), gravity_mps2)
