"""The exact errors' derivatives (ur10_catch.game.error_gradients) against central differences, and the
projection of candidate throws onto the readings (strategies.model.projection) as the posterior uses it."""

from __future__ import annotations

import numpy as np
import pytest
from oracles import catch_scores

from ur10_catch.config import CatchConfig, NoiseConfig
from ur10_catch.game.error_gradients import errors_with_gradients
from ur10_catch.game.feedback import errors_grid
from ur10_catch.game.profiles import COURSEWORK, EXACT, Profile
from ur10_catch.game.throws import Throw
from ur10_catch.strategies.model.forward import Reading, ThrowSpace
from ur10_catch.strategies.model.posterior import Posterior, PosteriorConfig
from ur10_catch.strategies.model.projection import ProjectionConfig, project, residuals_and_jacobian

EPS = 1e-7


def unit_vectors(rng, n: int) -> np.ndarray:
    h = rng.normal(size=(n, 3))
    return h / np.linalg.norm(h, axis=1, keepdims=True)


def central_differences(p0, v0, points, hands) -> tuple:
    """d(distance), d(angle) by (p0, v) (M x N x 6), by central differences of errors_grid."""
    dd, da = np.zeros(p0.shape[:1] + (len(points), 6)), np.zeros(p0.shape[:1] + (len(points), 6))
    for j in range(6):
        step = np.zeros(6)
        step[j] = EPS
        up = errors_grid(p0 + step[:3], v0 + step[3:], 9.81, points, hands)
        down = errors_grid(p0 - step[:3], v0 - step[3:], 9.81, points, hands)
        dd[..., j], da[..., j] = (up[0] - down[0]) / (2 * EPS), (up[1] - down[1]) / (2 * EPS)
    return dd, da


def test_gradients_match_central_differences_and_errors_are_errors_arrays():
    rng = np.random.default_rng(7)
    space = ThrowSpace(EXACT)
    p0, v0 = space.launch_state(space.params(space.sample(rng, 300)))
    points = rng.uniform([-0.8, 0.0, -0.2], [0.8, 1.5, 2.0], (40, 3))   # near and far, above and below
    hands = unit_vectors(rng, 40)
    d, a, dd, da = errors_with_gradients(p0, v0, 9.81, points, hands)
    want = errors_grid(p0, v0, 9.81, points, hands)
    assert np.array_equal(d, want[0]) and np.array_equal(a, want[1])
    num_d, num_a = central_differences(p0, v0, points, hands)
    assert np.max(np.abs(dd - num_d)) < 1e-6
    assert np.max(np.abs(da - num_a)) < 1e-3          # deg per unit; the angle's scale is ~100 deg per unit


@pytest.mark.parametrize("where", ["launch", "floor"])
def test_gradients_at_the_flights_ends(where):
    """Behind the launch point the closest time stays 0; below the landing point it is the flight time, which
    moves with the throw: both against central differences."""
    rng = np.random.default_rng(11)
    p0 = np.array([[0.0, 0.5, 1.5]]) + rng.uniform(-0.05, 0.05, (20, 3))
    v0 = np.array([[0.0, 1.0, -0.2]]) + rng.uniform(-0.1, 0.1, (20, 3))
    point = np.array([[0.0, -0.5, 1.6]]) if where == "launch" else np.array([[0.0, 1.4, -0.5]])
    hands = unit_vectors(rng, 1)
    t = errors_with_gradients(p0, v0, 9.81, point, hands)
    num_d, num_a = central_differences(p0, v0, point, hands)
    assert np.max(np.abs(t[2] - num_d)) < 1e-6 and np.max(np.abs(t[3] - num_a)) < 1e-3


def test_unit_coordinate_gradients_chain_through_the_launch_velocity():
    rng = np.random.default_rng(3)
    space = ThrowSpace(EXACT)
    u = space.sample(rng, 100)
    points, hands = rng.uniform([-0.5, 0.3, 0.5], [0.5, 1.0, 1.5], (10, 3)), unit_vectors(rng, 10)
    _, _, dd, da = space.predict_with_gradients(u, points, hands)
    for j in range(6):
        step = np.zeros(6)
        step[j] = EPS
        up = space.predict(space.params(u + step), points, hands)
        down = space.predict(space.params(u - step), points, hands)
        assert np.max(np.abs((up[0] - down[0]) / (2 * EPS) - dd[..., j])) < 1e-6
        assert np.max(np.abs((up[1] - down[1]) / (2 * EPS) - da[..., j])) < 1e-3


def test_coursework_errors_have_no_gradients():
    with pytest.raises(NotImplementedError, match="coursework"):
        COURSEWORK.errors_with_gradients(np.zeros((1, 3)), np.ones((1, 3)), 9.81, np.ones((1, 3)), np.ones((1, 3)))


def readings_of(throw: Throw, poses) -> list:
    """Exact readings of ``throw`` at (position, hand) poses."""
    out = []
    for position, hand in poses:
        d, a = EXACT.errors(throw.launch_point[None], throw.launch_velocity[None], 9.81, position[None], hand[None])
        out.append(Reading(np.asarray(position, float), np.asarray(hand, float), float(d[0, 0]), float(a[0, 0])))
    return out


THROW = ThrowSpace(EXACT).throw(np.array([0.05, 0.5, 1.5, 1.0, 20.0, 5.0]))
POSES = [(np.array([0.1, 0.9, 0.6]), np.array([0.0, 0.0, -1.0])),       # a start pose, far from the flight
         (np.array([0.02, 0.95, 1.25]), np.array([0.0, 0.8, -0.6]))]    # a near miss


def test_projection_puts_points_on_the_readings_and_keeps_them_spread():
    """Points started near the readings end on throws that give both readings (to the tolerance), as
    different throws: a two-dimensional set of them, not one point."""
    space, rng = ThrowSpace(EXACT), np.random.default_rng(5)
    readings = readings_of(THROW, POSES)
    truth = space.unit(np.array([0.05, 0.5, 1.5, 1.0, 20.0, 5.0]))
    start = np.clip(truth + rng.normal(0.0, 0.03, (200, 6)), 0.0, 1.0)
    config = ProjectionConfig()
    u, rms = project(space, readings, start, config)
    on = rms < config.tolerance
    assert on.mean() > 0.9
    r, _ = residuals_and_jacobian(space, readings, u[on], config)
    assert np.max(np.abs(r)) < 5 * config.tolerance
    assert np.linalg.matrix_rank(np.cov(u[on], rowvar=False), tol=1e-6) >= 2     # spread along the set
    assert np.median(np.max(np.abs(u[on] - start[on]), axis=1)) < 0.05            # moved only as far as needed


def test_finite_differences_serve_profiles_without_gradients():
    """The same projection through forward differences (a profile with no derivatives) agrees."""
    space, rng = ThrowSpace(EXACT), np.random.default_rng(2)
    readings = readings_of(THROW, POSES)
    start = np.clip(space.unit(np.array([0.05, 0.5, 1.5, 1.0, 20.0, 5.0])) + rng.normal(0, 0.02, (30, 6)), 0, 1)
    config = ProjectionConfig()
    r, jac = residuals_and_jacobian(space, readings, start, config)

    class NoGradients(type(EXACT)):
        errors_with_gradients = Profile.errors_with_gradients

    rough = ThrowSpace(NoGradients())
    assert EXACT.has_gradients and not rough.profile.has_gradients
    r2, jac2 = residuals_and_jacobian(rough, readings, start, config)
    assert np.allclose(r, r2) and np.allclose(jac, jac2, atol=1e-3 * np.max(np.abs(jac)))


def test_posterior_projects_exact_readings_only():
    """Exact readings of a smooth profile are projected; noisy ones, or the coursework's, stay weighted."""
    small = PosteriorConfig(prior_particles=20000)
    exact = Posterior(ThrowSpace(EXACT), small)
    assert exact.projecting
    assert not Posterior(ThrowSpace(EXACT), small, NoiseConfig(distance_m=0.005)).projecting
    assert not Posterior(ThrowSpace(COURSEWORK), small).projecting
    for reading in readings_of(THROW, POSES):
        exact.add(reading)
    assert exact.best_rms() < 0.5
    # every particle explains both readings, and the true throw's catch pose is among what they would catch
    d, a = exact.space.predict(exact.thetas(), np.array([p for p, _ in POSES]), np.array([h for _, h in POSES]))
    assert np.max(np.abs(d - [r.distance_m for r in exact.readings])) < 1e-3
    t = 0.3
    position, velocity = THROW.position(t), THROW.velocity(t)
    score = catch_scores(exact, position[None], (velocity / np.linalg.norm(velocity))[None], CatchConfig(), 0.3, 250)
    assert score[0] > 0.0


def test_projected_first_puts_the_first_readings_particles_on_it():
    """With projected_first, the start reading's particles reproduce it to the projection's tolerance; the
    weighted particles (the default) only to the likelihood's kernel (2 mm)."""
    reading = readings_of(THROW, POSES[:1])[0]
    spread = {}
    for first in (0, 200):
        posterior = Posterior(ThrowSpace(EXACT), PosteriorConfig(prior_particles=20000, projected_first=first))
        posterior.add(reading)
        d, _ = posterior.space.predict(posterior.thetas(), reading.position[None], reading.hand[None])
        spread[first] = float(np.max(np.abs(d[:, 0] - reading.distance_m)))
    assert spread[200] < 0.01 * ProjectionConfig().tolerance * 2 < spread[0]
