"""The throw generator: its ranges, the flight's end at the floor, catchability, and seeded reproducibility."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import LOWER, UPPER
from oracles import urdf_link_pose
from scipy.spatial.transform import Rotation

from ur10_catch.config import CatchConfig, ReachConfig, ThrowConfig
from ur10_catch.exceptions import ConfigError, Ur10CatchError
from ur10_catch.game.profiles import EXACT, ExactProfile
from ur10_catch.game.reach import Reach
from ur10_catch.game.throws import Throw, ThrowSampler

CONFIGS = [
    ThrowConfig(),
    ThrowConfig(x_range_m=(0.1, 0.15), y_range_m=(0.5, 0.52), z_range_m=(1.0, 1.1), speed_range_mps=(0.5, 0.6),
                down_angle_range_deg=(10.0, 20.0), lateral_angle_range_deg=(5.0, 12.0), gravity_mps2=3.0),
]


def throw_parameters(throw: Throw) -> dict:
    """The sampled quantities recovered from a throw's launch point and velocity."""
    v = throw.launch_velocity
    speed = np.linalg.norm(v)
    return {
        "x_range_m": throw.launch_point[0], "y_range_m": throw.launch_point[1], "z_range_m": throw.launch_point[2],
        "speed_range_mps": speed,
        "down_angle_range_deg": np.degrees(np.arcsin(-v[2] / speed)),
        "lateral_angle_range_deg": np.degrees(np.arctan2(-v[0], v[1])),   # turned about +z from +y
    }


@pytest.mark.parametrize("config", CONFIGS, ids=["defaults", "custom"])
def test_draws_respect_every_range_and_fill_it(config):
    sampler = ThrowSampler(ExactProfile(config), np.random.default_rng(4))
    draws = [throw_parameters(sampler.draw_any()) for _ in range(3000)]
    for name in draws[0]:
        values = np.array([d[name] for d in draws])
        low, high = getattr(config, name)
        assert np.all(values >= low - 1e-9) and np.all(values <= high + 1e-9), name
        span = high - low
        assert values.min() < low + 0.02 * span and values.max() > high - 0.02 * span, name


@pytest.mark.parametrize("config", CONFIGS, ids=["defaults", "custom"])
def test_flight_ends_on_the_floor_at_flight_time(config):
    sampler = ThrowSampler(ExactProfile(config), np.random.default_rng(5))
    for _ in range(200):
        throw = sampler.draw_any()
        assert throw.gravity_mps2 == config.gravity_mps2
        T = throw.flight_time_s
        assert T > 0.0
        assert throw.position(T)[2] == pytest.approx(0.0, abs=1e-9)
        assert np.all(throw.position(np.linspace(0.0, T, 500)[:-1])[:, 2] > 0.0)
        # The parabola itself: p(t) = p0 + v0 t + g t^2 / 2, velocity its derivative.
        t = 0.37 * T
        expected = throw.launch_point + throw.launch_velocity * t + 0.5 * np.array([0, 0, -config.gravity_mps2]) * t**2
        np.testing.assert_allclose(throw.position(t), expected, atol=1e-12)
        h = 1e-6
        np.testing.assert_allclose(throw.velocity(t), (throw.position(t + h) - throw.position(t - h)) / (2 * h),
                                   atol=1e-6)


def test_bad_ranges_are_a_config_error():
    with pytest.raises(ConfigError, match="speed_range_mps"):
        ThrowConfig(speed_range_mps=(1.0, 0.5))
    with pytest.raises(ConfigError, match="gravity"):
        ThrowConfig(gravity_mps2=0.0)


def assert_catch_option_is_real(scene, throw: Throw, option) -> None:
    """The option's joints, placed in PyBullet, put tool0 on the flight with the hand along it, in limits,
    free of contacts; and the feedback there says caught."""
    q = np.asarray(option.joints)
    assert np.all(q >= LOWER - 1e-9) and np.all(q <= UPPER + 1e-9)
    scene.set_joints(q)
    assert scene.contacts() == []
    tool = urdf_link_pose(scene, "tool0")
    point, velocity = throw.position(option.t_s), throw.velocity(option.t_s)
    assert 0.0 <= option.t_s <= throw.flight_time_s
    assert np.linalg.norm(tool.position - point) < 1e-4
    hand = Rotation.from_quat(tool.orientation).as_matrix()[:, 2]
    cos = hand @ velocity / np.linalg.norm(velocity)
    assert np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))) < 0.01
    assert EXACT.measure(throw, tool, CatchConfig()).caught


def test_every_throw_the_world_hands_out_is_catchable(make_world, scene):
    world = make_world(seed=21)
    checker = Reach(scene, profile=EXACT)   # make_world's profile
    for _ in range(15):
        throw = world.throw
        options = checker.options(throw, first_only=True)
        assert options, throw
        assert_catch_option_is_real(scene, throw, options[0])
        world.new_throw()


def test_all_catch_options_of_a_throw_are_real(make_world, scene):
    world = make_world(seed=22)
    checker = Reach(scene, config=ReachConfig(samples_along_flight=8, rolls=4), profile=EXACT)
    options = checker.options(world.throw)
    assert len(options) > 5
    for option in options:
        assert_catch_option_is_real(scene, world.throw, option)


def test_sampler_draws_again_until_catchable(scene):
    # With launch points out to 3 m, many draws are out of reach: the sampler must skip them all.
    reach = Reach(scene, config=ReachConfig(samples_along_flight=12, rolls=4), profile=EXACT)
    asked = []

    def is_catchable(throw):
        asked.append(reach.is_catchable(throw))
        return asked[-1]

    sampler = ThrowSampler(ExactProfile(ThrowConfig(x_range_m=(-0.2, 3.0))), np.random.default_rng(8), is_catchable)
    throws = [sampler.sample() for _ in range(8)]
    assert asked.count(False) > 0 and asked.count(True) == len(throws)
    for throw in throws:
        options = reach.options(throw, first_only=True)
        assert_catch_option_is_real(scene, throw, options[0])


def test_impossible_throw_range_raises_a_clear_error(make_world):
    # Launch 5 m away, far out of the UR10's 1.3 m reach: with the default reach search this must still
    # end quickly (points beyond the arm's length are skipped without IK).
    far = ThrowConfig(x_range_m=(5.0, 5.5))
    with pytest.raises(Ur10CatchError, match="no catchable throw in 1000 draws"):
        make_world(seed=1, profile=ExactProfile(throw=far))


def test_sampler_gives_up_after_max_draws():
    calls = []
    sampler = ThrowSampler(EXACT, np.random.default_rng(0), lambda t: calls.append(t) and False,
                           max_draws=37)
    with pytest.raises(Ur10CatchError, match="37 draws"):
        sampler.sample()
    assert len(calls) == 37


def test_same_seed_gives_the_same_throws(make_world):
    a, b, c = make_world(seed=5), make_world(seed=5), make_world(seed=6)
    seq_a, seq_b, seq_c = [], [], []
    for _ in range(4):
        seq_a.append(a.throw.as_array())
        seq_b.append(b.throw.as_array())
        seq_c.append(c.throw.as_array())
        for w in (a, b, c):
            w.new_throw()
    np.testing.assert_array_equal(seq_a, seq_b)
    assert a.feedback == b.feedback
    for x, z in zip(seq_a, seq_c):
        assert not np.allclose(x, z)


def test_as_array_round_trips():
    throw = Throw(np.array([0.1, 0.5, 1.4]), np.array([0.2, 1.0, -0.3]), 9.81)
    again = Throw.from_array(throw.as_array())
    np.testing.assert_array_equal(again.launch_point, throw.launch_point)
    np.testing.assert_array_equal(again.launch_velocity, throw.launch_velocity)
