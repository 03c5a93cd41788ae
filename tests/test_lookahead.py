"""tools/lookahead.py: the posterior after readings not taken, and the held-out two-move shares."""

from __future__ import annotations

import numpy as np
from measure.lookahead import caught, look_ahead, mean_moves

from ur10_catch.bench.suite import make_suite
from ur10_catch.bench.tasks import fresh_world
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.profiles import EXACT
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.strategies.model.forward import Reading, ThrowSpace
from ur10_catch.strategies.model.posterior import Posterior

SIM = SimConfig(profile=EXACT)


def start_posterior(index: int = 0) -> tuple:
    """(posterior after a suite throw's start reading, that throw)."""
    throw = make_suite(index + 1, 5, SIM)[index]
    arm = InProcessArm(fresh_world(SIM, throw, seed=5, index=index))
    posterior = Posterior(ThrowSpace(EXACT))
    posterior.add(Reading.of(arm.tool_pose(), arm.feedback(), EXACT))
    return posterior, throw


def test_given_is_a_fresh_posterior_after_those_readings_and_leaves_this_one_alone():
    posterior, throw = start_posterior()
    start, u = list(posterior.readings), posterior.cloud.u.copy()
    pose = np.array([0.1, 0.6, 0.9])
    d, a = EXACT.errors(throw.launch_point, throw.launch_velocity, throw.gravity_mps2, pose, [[0.0, 0.0, 1.0]])
    second = Reading(pose, np.array([0.0, 0.0, 1.0]), float(d[0, 0]), float(a[0, 0]))
    after = posterior.given(start + [second])
    fresh = Posterior(ThrowSpace(EXACT))
    for reading in start + [second]:
        fresh.add(reading)
    assert np.array_equal(after.cloud.u, fresh.cloud.u) and len(after.readings) == 2
    assert posterior.readings == start and np.array_equal(posterior.cloud.u, u)


def test_lookahead_shares_are_probabilities_and_two_moves_catch_at_least_what_one_does():
    posterior, _ = start_posterior()
    result = look_ahead(posterior, candidates=2, samples=3, rng=np.random.default_rng(0))
    for on_first, within in (result.best_scoring, result.looked_ahead):
        assert 0.0 <= on_first <= within <= 1.0
    assert mean_moves(1.0, 1.0) == 1.0 and mean_moves(0.25, 0.75) == 2.0


def test_caught_needs_both_errors_under_their_thresholds():
    space = ThrowSpace(EXACT)
    theta = space.params(np.full((1, 6), 0.5))
    p0, v = space.launch_state(theta)
    t = 0.3
    on = p0[0] + v[0] * t + 0.5 * np.array([0.0, 0.0, -space.gravity_mps2]) * t * t
    along = v[0] + np.array([0.0, 0.0, -space.gravity_mps2]) * t
    along /= np.linalg.norm(along)
    across = np.cross(along, [1.0, 0.0, 0.0])
    across /= np.linalg.norm(across)
    points = np.array([on, on, on + 0.1 * across])
    hands = np.array([along, across, along])
    assert caught(space, theta, points, hands, SIM.catch).tolist() == [[True, False, False]]
