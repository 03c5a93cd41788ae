"""The suite drawn from a candidate stream checked in chunks is the one a seeded World's sampler hands out."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from ur10_catch.bench.suite import CHECK_CHUNK, check_chunk, make_suite, throw_to_list
from ur10_catch.exceptions import Ur10CatchError
from ur10_catch.game.profiles import profile_named
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.throws import ThrowSampler
from ur10_catch.game.world import World
from ur10_catch.robot.bullet import BulletScene


def world_suite(throws: int, seed: int, sim: SimConfig) -> list:
    """The straightforward suite: a World seeded ``seed`` drawing its throws one after another."""
    scene = BulletScene()
    try:
        world = World(replace(sim, seed=seed), scene=scene)
        return [throw_to_list(world.throw)] + [throw_to_list(world.sampler.sample()) for _ in range(throws - 1)]
    finally:
        scene.close()


@pytest.mark.parametrize("profile", ["exact", "coursework"])
@pytest.mark.parametrize("seed, throws", [(3, 1), (2026, 9), (7, CHECK_CHUNK + 3)])
def test_suite_is_the_worlds_own(profile, seed, throws):
    sim = SimConfig(profile=profile_named(profile))
    assert [throw_to_list(t) for t in make_suite(throws, seed, sim)] == world_suite(throws, seed, sim)


def test_a_chunk_says_what_the_world_would_accept():
    sim = SimConfig()
    world = World(replace(sim, seed=0), scene=BulletScene())
    sampler = ThrowSampler(sim.profile, np.random.default_rng(5))
    candidates = [sampler.draw_any() for _ in range(6)]
    want = [bool(world.sampler.is_acceptable(t)) for t in candidates]
    world.scene.close()
    assert check_chunk((sim, [throw_to_list(t) for t in candidates])) == want


def rejecting_every_third(_function, chunks):
    """A chunk map that ignores the reach checks: the 1st, 4th, 7th ... candidate of each batch is rejected."""
    flags = [i % 3 != 0 for i in range(sum(len(c[1]) for c in chunks))]
    for c in chunks:
        yield flags[:len(c[1])]
        flags = flags[len(c[1]):]


def test_rejected_candidates_are_skipped_and_the_order_kept():
    sim = SimConfig()
    got = make_suite(5, 11, sim, chunk_map=rejecting_every_third)
    sampler = ThrowSampler(sim.profile, np.random.default_rng(11))
    stream = [sampler.draw_any() for _ in range(8)]
    want = [t for i, t in enumerate(stream) if i % 3 != 0][:5]   # the first batch holds all of them
    assert [throw_to_list(t) for t in got] == [throw_to_list(t) for t in want]


def test_no_acceptable_throw_is_refused_like_the_sampler_does():
    def none_accepted(_function, chunks):
        return ([False] * len(c[1]) for c in chunks)

    with pytest.raises(Ur10CatchError, match="no catchable throw in 1000 draws"):
        make_suite(3, 1, SimConfig(), chunk_map=none_accepted)
