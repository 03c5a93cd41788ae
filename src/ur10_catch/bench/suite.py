"""Seeded throw suites: the throws a simulation seeded with ``seed`` hands out, in order.

The suite is drawn once, in the parent process, so it never depends on the number of workers; it is the
same sequence the ROS node ``throw_sim`` hands out with ``~seed`` set to the same value.
"""

from __future__ import annotations

import numpy as np

from ..bullet import BulletScene
from ..config import SimConfig, replace
from ..throws import Throw
from ..world import World


def make_suite(throws: int, seed: int, sim: SimConfig = SimConfig()) -> list:
    """``throws`` catchable throws (list of Throw): the first ``throws`` a World seeded ``seed`` draws."""
    scene = BulletScene()
    try:
        world = World(replace(sim, seed=seed), scene=scene)
        return [world.throw] + [world.sampler.sample() for _ in range(throws - 1)]
    finally:
        scene.close()


def throw_to_list(throw: Throw) -> list:
    """[x0, y0, z0, vx, vy, vz] as plain floats: launch point (m) and velocity (m/s), base."""
    return [float(v) for v in throw.as_array()]


def throw_from_list(values, gravity_mps2: float) -> Throw:
    """The Throw of a [x0, y0, z0, vx, vy, vz] list."""
    return Throw.from_array(np.asarray(values, dtype=float), gravity_mps2)
