"""Sensor noise: seeded per (seed, throw index), zero-mean with the configured spread, and never the judge
of a catch."""

from __future__ import annotations

import numpy as np
import pytest

from ur10_catch.config import NoiseConfig
from ur10_catch.exceptions import ConfigError
from ur10_catch.game.profiles import COURSEWORK
from ur10_catch.game.world import World
from ur10_catch.robot.transforms import Pose

NOISE = NoiseConfig(distance_m=0.01, angle_deg=1.0)


def readings(world, poses) -> list:
    return [(f.distance_error_m, f.angular_error_deg) for f in map(world.measure, poses)]


def some_poses(world, n: int = 5) -> list:
    return [Pose(world.pose.position + [0.0, 0.01 * k, 0.0], world.pose.orientation) for k in range(n)]


def test_the_same_seed_reads_the_same_noise_and_another_seed_other_noise(make_world):
    a, b, c = make_world(seed=4, noise=NOISE), make_world(seed=4, noise=NOISE), make_world(seed=5, noise=NOISE)
    assert a.feedback == b.feedback
    assert readings(a, some_poses(a)) == readings(b, some_poses(b))
    assert a.feedback.distance_error_m != c.feedback.distance_error_m


def test_noise_is_added_to_the_true_errors_with_the_configured_spread(make_world):
    noisy, exact = make_world(seed=8, noise=NOISE), make_world(seed=8)
    pose = noisy.pose
    got = np.array([(f.distance_error_m, f.angular_error_deg) for f in (noisy.measure(pose) for _ in range(4000))])
    truth = np.array([exact.measure(pose).distance_error_m, exact.measure(pose).angular_error_deg])
    error = got - truth
    assert abs(error[:, 0].mean()) < 0.001 and abs(error[:, 1].mean()) < 0.1            # 6 standard errors
    np.testing.assert_allclose(error.std(axis=0), [NOISE.distance_m, NOISE.angle_deg], rtol=0.05)


def test_caught_is_decided_on_the_true_errors(make_world):
    # Noise far larger than the thresholds: every reading says "far", yet the catch pose catches.
    world = make_world(seed=5, noise=NoiseConfig(distance_m=1.0, angle_deg=90.0), profile=COURSEWORK)
    option = world.reach.options(world.throw, world.joints, first_only=True)[0]
    result = world.move_joints(option.joints)
    assert result.success and result.caught and world.catches == 1
    assert abs(result.feedback.distance_error_m) > 0.05 or abs(result.feedback.angular_error_deg) > 5.0
    far = world.measure(Pose(np.array([0.0, 0.0, 3.0]), np.array([0.0, 0.0, 0.0, 1.0])))
    assert not far.caught


def test_throw_k_reads_its_own_noise_wherever_it_is_replayed(make_world):
    """The bench replays suite throw k in a fresh World with first_index=k: it reads what the k-th throw of
    a World with the same seed read."""
    drawn = make_world(seed=6, noise=NOISE)
    drawn.new_throw()
    drawn.new_throw()          # now on throw index 2
    replay = World(drawn.config, scene=drawn.scene, first_throw=drawn.throw, first_index=2)
    assert replay.feedback == drawn.feedback


def test_exact_readings_draw_no_noise(make_world):
    world = make_world(seed=9)
    assert world._noise_rng is None
    pose = world.pose
    assert world.measure(pose) == world.profile.measure(world.throw, pose, world.config.catch)


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf"), "0.1"])
def test_a_bad_noise_level_is_refused_with_the_reason(bad):
    with pytest.raises(ConfigError, match="standard deviation"):
        NoiseConfig(distance_m=bad)
    with pytest.raises(ConfigError, match="angle_deg"):
        NoiseConfig(angle_deg=bad)
