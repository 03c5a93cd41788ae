"""The Gymnasium environment: the API checker, seeding, refusals, the catch, bounds, vector envs, noise."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest

from ur10_catch.exceptions import ConfigError
from ur10_catch.robot.transforms import matrix_to_quat, quat_to_matrix, quat_to_rotvec

# Gymnasium needs numpy >= 1.21: absent from an environment with Noetic's numpy 1.17 (make test-compat).
gym = pytest.importorskip("gymnasium", reason="gymnasium is not installed (it needs numpy >= 1.21)")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from ur10_catch.envs import ENV_ID, ActionScale, CatchEnv  # noqa: E402
from ur10_catch.envs.config import CONTROLS, OBSERVATIONS, REWARD_TYPES  # noqa: E402

COMBINATIONS = list(itertools.product(CONTROLS, REWARD_TYPES, OBSERVATIONS))


@pytest.fixture
def make_env():
    """Build envs through gymnasium.make (closed afterwards): ``make_env(control="joints", ...)``."""
    built = []

    def build(**kwargs):
        env = gym.make(ENV_ID, **kwargs)
        built.append(env)
        return env

    yield build
    for env in built:
        env.close()


def run_episode(env, seed: int, steps: int, action_seed: int = 1) -> tuple:
    """Observations and rewards of ``steps`` seeded random steps after reset(seed)."""
    actions = np.random.default_rng(action_seed).uniform(-1, 1, (steps, 6))
    observations, rewards = [env.reset(seed=seed)[0]], []
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action)
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards)


@pytest.mark.parametrize("control, reward_type, observation", COMBINATIONS)
def test_check_env_passes_without_warnings(make_env, control, reward_type, observation):
    env = make_env(control=control, reward_type=reward_type, observation=observation, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)


@pytest.mark.parametrize("profile, control", list(itertools.product(("exact", "coursework"), CONTROLS)))
def test_same_seed_same_episode_other_seed_other_throw(make_env, profile, control):
    first = run_episode(make_env(profile=profile, control=control, distance_noise=0.01), seed=5, steps=15)
    again = run_episode(make_env(profile=profile, control=control, distance_noise=0.01), seed=5, steps=15)
    other = run_episode(make_env(profile=profile, control=control, distance_noise=0.01), seed=6, steps=15)
    np.testing.assert_array_equal(first[0], again[0])
    np.testing.assert_array_equal(first[1], again[1])
    assert not np.array_equal(first[0][0], other[0][0])


def test_reset_without_seed_continues_the_seeded_sequence(make_env):
    env = make_env()
    env.reset(seed=3)
    second = [env.reset()[0] for _ in range(2)]
    env.reset(seed=3)
    np.testing.assert_array_equal(second, [env.reset()[0] for _ in range(2)])
    assert not np.array_equal(second[0], second[1])


@pytest.mark.parametrize("reward_type", ("sparse", "dense"))
def test_a_refused_move_costs_the_penalty_and_leaves_the_arm(reward_type):
    env = CatchEnv(reward_type=reward_type, action_scale=ActionScale(tool_step_m=2.0))   # 2 m down: the floor
    try:
        obs, _ = env.reset(seed=0)
        joints = env.world.joints.copy()
        after, reward, terminated, truncated, info = env.step([0, 0, -1, 0, 0, 0])
        assert not info["success"] and info["message"].startswith("refused")
        np.testing.assert_array_equal(env.world.joints, joints)
        field = env.observer.field
        np.testing.assert_array_equal(field(after, "joints_rad"), field(obs, "joints_rad"))
        assert field(after, "moves")[0] == 1 and not terminated and not truncated
        moved = -1.0 if reward_type == "sparse" else -(obs[0] / 0.5 + obs[1] / 90.0)
        assert reward == pytest.approx(moved - env.config.reward.refusal_penalty, rel=1e-6)
    finally:
        env.close()


@pytest.mark.parametrize("action, reason", [([0.0] * 5, "6 numbers"), ([np.nan, 0, 0, 0, 0, 0], "NaN")])
def test_a_malformed_action_is_refused_before_anything_moves(make_env, action, reason):
    env = make_env()
    env.reset(seed=0)
    joints = env.unwrapped.world.joints.copy()
    with pytest.raises(ValueError, match=reason):
        env.step(action)
    np.testing.assert_array_equal(env.unwrapped.world.joints, joints)
    assert env.unwrapped.world.moves == 0


@pytest.mark.parametrize("profile", ("exact", "coursework"))
def test_a_move_onto_the_flight_terminates_with_reward_zero(profile):
    env = CatchEnv(profile=profile, action_scale=ActionScale(tool_step_m=2.0, tool_turn_rad=np.pi))
    try:
        env.reset(seed=4)
        world = env.world
        for option in world.reach.options(world.throw, q_ref=world.joints):   # test-only: the hidden throw
            pose = world.pose
            turn = matrix_to_quat(quat_to_matrix(pose.orientation).T @ quat_to_matrix(option.pose.orientation))
            action = np.concatenate([(option.pose.position - pose.position) / 2.0, quat_to_rotvec(turn) / np.pi])
            _, reward, terminated, _, info = env.step(action)
            if info["success"]:
                break
        assert terminated and info["caught"] and reward == 0.0
        assert world.catches == 1
    finally:
        env.close()


def test_a_plain_move_is_not_a_catch_and_costs_one(make_env):
    env = make_env(reward_type="sparse")
    env.reset(seed=4)
    _, reward, terminated, _, info = env.step(np.zeros(6))
    assert info["success"] and not terminated and reward == -1.0


def test_progress_pays_the_potential_s_gain_less_the_move_cost():
    env = CatchEnv(reward_type="progress", control="scaled", observation="history")
    try:
        env.reset(seed=4)
        before = env.world.feedback
        _, reward, terminated, _, info = env.step([0.3, 0.2, -0.1, 0.1, 0.0, 0.0])
        after = env.world.feedback
        assert info["success"] and not terminated
        expected = (np.log(max(before.distance_error_m, 0.05) / 0.05) + np.log(max(before.angular_error_deg, 5) / 5)
                    - np.log(max(after.distance_error_m, 0.05) / 0.05) - np.log(max(after.angular_error_deg, 5) / 5))
        assert reward == pytest.approx(expected - env.config.reward.move_cost)
    finally:
        env.close()


def test_a_scaled_action_moves_tool0_by_the_distance_reading():
    env = CatchEnv(control="scaled", observation="history")
    try:
        env.reset(seed=4)
        start, d = env.world.pose.position.copy(), env.world.feedback.distance_error_m
        _, _, _, _, info = env.step([0.5, 0, 0, 0, 0, 0])
        step = env.config.action.scaled
        expected = 0.5 * step.move_gain * np.clip(d, *step.distance_bounds_m)
        assert info["success"]
        np.testing.assert_allclose(env.world.pose.position - start, [expected, 0, 0], atol=1e-4)
    finally:
        env.close()


def test_truncated_at_the_budget(make_env):
    env = make_env(max_episode_steps=3)
    env.reset(seed=1)
    flags = [env.step(np.zeros(6))[3] for _ in range(3)]
    assert flags == [False, False, True]


@pytest.mark.parametrize("profile, control", list(itertools.product(("exact", "coursework"), CONTROLS)))
def test_observation_fields_lie_in_their_bounds_and_match_the_world(make_env, profile, control):
    env = make_env(profile=profile, control=control, angle_noise=2.0, distance_noise=0.02)
    raw = env.unwrapped
    space = env.observation_space
    actions = np.random.default_rng(9).uniform(-1, 1, (40, 6))
    obs, _ = env.reset(seed=2)
    for action in actions:
        assert space.contains(obs)
        obs, _, terminated, truncated, _ = env.step(action)
        world, field = raw.world, raw.observer.field
        assert field(obs, "distance_error_m")[0] == pytest.approx(max(world.feedback.distance_error_m, 0), abs=1e-6)
        np.testing.assert_allclose(field(obs, "joints_rad"), world.joints, atol=1e-6)
        np.testing.assert_allclose(field(obs, "hand"), world.profile.hand(world.pose), atol=1e-6)
        np.testing.assert_allclose(field(obs, "previous_action"), action, atol=1e-6)
        if terminated or truncated:
            obs, _ = env.reset()
    assert [f.name for f in raw.observer.fields][:2] == ["distance_error_m", "angular_error_deg"]
    assert space.shape == (sum(f.size for f in raw.observer.fields),)


def test_noise_reaches_the_world_and_the_readings(make_env):
    noisy, exact = make_env(distance_noise=0.05, angle_noise=3.0), make_env()
    a, _ = noisy.reset(seed=8)
    b, _ = exact.reset(seed=8)
    assert noisy.unwrapped.world.config.noise.distance_m == 0.05
    assert noisy.unwrapped.world.config.noise.angle_deg == 3.0
    assert a[0] != b[0] and a[1] != b[1]
    np.testing.assert_array_equal(a[4:], b[4:])      # the same throw and arm, only the readings differ


@pytest.mark.parametrize("kwargs, reason", [({"distance_noise": -0.1}, "distance_m"),
                                            ({"angle_noise": float("nan")}, "angle_deg"),
                                            ({"control": "wrist"}, "control"),
                                            ({"reward_type": "shaped"}, "reward_type"),
                                            ({"observation": "image"}, "observation"),
                                            ({"profile": "lab"}, "profile")])
def test_bad_settings_are_refused_with_the_reason(kwargs, reason):
    with pytest.raises(ConfigError, match=reason):
        CatchEnv(**kwargs)


def test_render_gives_an_image_of_the_arm_and_close_disconnects():
    env = CatchEnv(render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    assert image.shape == (env.camera.height, env.camera.width, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 10      # not a blank frame
    env.close()
    assert env._scene._p is None
    env.close()                                                    # twice is harmless


def test_async_vector_env_of_two_steps():
    envs = gym.vector.AsyncVectorEnv([lambda: gym.make(ENV_ID, control="joints") for _ in range(2)])
    try:
        obs, _ = envs.reset(seed=[1, 2])
        assert obs.shape == (2, *envs.single_observation_space.shape)
        assert not np.array_equal(obs[0], obs[1])
        for _ in range(3):
            obs, rewards, terminated, truncated, infos = envs.step(np.zeros((2, 6), dtype=np.float32))
        np.testing.assert_array_equal(rewards, [-1.0, -1.0])
        assert envs.single_observation_space.contains(obs[0]) and obs[0][-1] == 3
    finally:
        envs.close()
