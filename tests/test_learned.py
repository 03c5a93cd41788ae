"""The learned strategy: its features, its action's scale, its numpy network and data file, the shipped policy."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ur10_catch.config import EPISODE_MOVES
from ur10_catch.exceptions import ConfigError
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.feedback import Feedback
from ur10_catch.game.profiles import COURSEWORK, EXACT
from ur10_catch.game.runner import run_throws
from ur10_catch.robot import kinematics
from ur10_catch.robot.transforms import Pose, quat_to_matrix, rotvec_to_quat
from ur10_catch.strategies import make_strategy
from ur10_catch.strategies.learned import features, policy
from ur10_catch.strategies.learned.steps import ACTION_SIZE, ScaledStep
from ur10_catch.strategies.learned.strategy import START_JOINTS_RAD, LearnedConfig, LearnedStrategy

# The shipped policy's catch rate on the test's suite (20 throws of each profile, seed 5, budget 100), as
# measured (docs/learned.md has the 1,000-throw figures); the assertion leaves a margin below it.
MEASURED = {"coursework": 1.0, "exact": 1.0}
MARGIN = 0.15


def feedback(distance_m: float, angle_deg: float) -> Feedback:
    return Feedback(distance_m, angle_deg, False)


def pose_at(x: float, y: float, z: float, rotvec=(0.0, 0.0, 0.0)) -> Pose:
    return Pose(np.array([x, y, z]), rotvec_to_quat(np.asarray(rotvec, dtype=float)))


def history_of(points, readings, budget: int = 100) -> features.ReadingsHistory:
    history = features.ReadingsHistory(budget)
    first, *rest = [features.pose_reading(pose_at(*p), [0, 0, 1], feedback(*r)) for p, r in zip(points, readings)]
    history.start(first)
    for reading in rest:
        history.add(reading)
    return history


def test_features_are_scale_free_in_the_past_moves():
    near = history_of([(0.5, 0.5, 0.5), (0.51, 0.5, 0.5)], [(0.02, 10.0), (0.01, 10.0)]).features()
    far = history_of([(0.5, 0.5, 0.5), (0.7, 0.5, 0.5)], [(0.4, 10.0), (0.2, 10.0)]).features()
    head = features.HEAD + features.SLOPES
    np.testing.assert_allclose(near[head:head + features.PER_PAST_MOVE], far[head:head + features.PER_PAST_MOVE],
                               atol=1e-6)
    assert near[head] == pytest.approx(-1.0) and near[head + 6] == pytest.approx(1.0)   # back 1 d; read 2x there


def test_the_slope_features_estimate_the_distance_gradient_from_the_past_moves():
    flight_point = np.array([0.9, 0.4, 0.6])       # a straight flight's nearest point: d = |p - it| near it
    points = [(0.5, 0.5, 0.5), (0.55, 0.5, 0.5), (0.55, 0.52, 0.5), (0.55, 0.52, 0.53)]
    readings = [(float(np.linalg.norm(np.array(p) - flight_point)), 10.0) for p in points]
    estimate = history_of(points, readings).features()[features.HEAD:features.HEAD + 3]
    true = (np.array(points[-1]) - flight_point) / readings[-1][0]
    np.testing.assert_allclose(estimate, true, atol=0.05)


def test_features_pad_missing_moves_with_zeros_and_keep_only_the_last_ones():
    start = history_of([(0.5, 0.5, 0.5)], [(0.3, 20.0)])
    assert start.features().shape == (features.SIZE,) and not start.features()[features.HEAD:].any()
    points = [(0.5 + 0.01 * i, 0.5, 0.5) for i in range(features.HISTORY_MOVES + 3)]
    long = history_of(points, [(0.3, 20.0)] * len(points))
    assert len(long.readings) == features.HISTORY_MOVES + 1 and long.moves == len(points) - 1
    assert np.all(np.abs(long.features()) <= features.BOUND)


def test_a_refused_move_is_marked_in_the_features():
    history = history_of([(0.5, 0.5, 0.5)], [(0.3, 20.0)])
    history.add(features.pose_reading(pose_at(0.5, 0.5, 0.5), [0, 0, 1], feedback(0.3, 20.0), refused=True))
    assert history.features()[features.HEAD - 1] == 1.0          # the last move, refused
    history.add(features.pose_reading(pose_at(0.6, 0.5, 0.5), [0, 0, 1], feedback(0.2, 20.0)))
    now = history.features()
    assert now[features.HEAD - 1] == 0.0 and now[features.HEAD + features.SLOPES + 8] == 1.0


def test_a_scaled_step_moves_in_proportion_to_the_reading_within_its_bounds():
    step = ScaledStep(move_gain=1.5, distance_bounds_m=(0.01, 0.3), turn_gain=1.0, angle_bounds_deg=(1.0, 45.0))
    pose = pose_at(0.2, 0.6, 0.5)
    unchanged = step.target(pose, 0.1, 10.0, np.zeros(ACTION_SIZE))
    np.testing.assert_allclose(unchanged.position, pose.position)
    along_x = step.target(pose, 0.1, 10.0, [1, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(along_x.position - pose.position, [0.15, 0, 0], atol=1e-12)
    far = step.target(pose, 3.0, 10.0, [0, -2, 0, 0, 0, 0])          # clipped: action to -1, reading to 0.3 m
    np.testing.assert_allclose(far.position - pose.position, [0, -0.45, 0], atol=1e-12)
    turned = step.target(pose, 0.1, 30.0, [0, 0, 0, 0, 0, 1])        # 30 deg about base z
    angle = np.degrees(np.arccos((np.trace(quat_to_matrix(turned.orientation)) - 1) / 2))
    assert angle == pytest.approx(30.0)


@pytest.mark.parametrize("fields, reason", [({"move_gain": 0}, "move_gain"), ({"turn_gain": float("nan")}, "turn_gain"),
                                            ({"distance_bounds_m": (0.3, 0.01)}, "distance_bounds_m"),
                                            ({"angle_bounds_deg": [1.0]}, "angle_bounds_deg"),
                                            ({"stride": 2}, "stride")])
def test_a_bad_step_is_refused_with_the_reason(fields, reason):
    with pytest.raises(ConfigError, match=reason):
        ScaledStep.from_metadata(fields)


def tiny_policy(**metadata) -> policy.MlpPolicy:
    rng = np.random.default_rng(0)
    weights = (rng.normal(size=(8, features.SIZE)).astype(np.float32), rng.normal(size=(6, 8)).astype(np.float32))
    biases = (np.zeros(8, np.float32), np.full(6, 0.1, np.float32))
    return policy.MlpPolicy(weights, biases, "tanh", {"features": features.VERSION, **metadata})


def test_a_policy_file_round_trips_and_acts_like_its_layers(tmp_path):
    net = tiny_policy(step={"move_gain": 1.0})
    net.save(tmp_path / "p.npz")
    loaded = policy.load(tmp_path / "p.npz")
    x = np.linspace(-1, 1, features.SIZE)
    expected = np.clip(net.weights[1] @ np.tanh(net.weights[0] @ x) + 0.1, -1, 1)
    np.testing.assert_allclose(loaded.act(x), expected, rtol=1e-5)
    assert loaded.metadata["step"] == {"move_gain": 1.0}


def test_files_that_are_not_a_policy_over_these_features_are_refused(tmp_path):
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(ConfigError, match="not a learned policy"):
        policy.load(tmp_path / "junk.npz")
    with pytest.raises(ConfigError, match="not a learned policy"):
        policy.load(tmp_path / "missing.npz")
    old = tiny_policy()
    policy.MlpPolicy(old.weights, old.biases, "tanh", {"features": "history-2/v0"}).save(tmp_path / "old.npz")
    with pytest.raises(ConfigError, match="history-2/v0"):
        policy.load(tmp_path / "old.npz")
    with pytest.raises(ConfigError, match="outputs"):
        policy.MlpPolicy(old.weights[:1], old.biases[:1])
    with pytest.raises(ConfigError, match="activation"):
        policy.MlpPolicy(old.weights, old.biases, "sigmoid")


def test_the_policy_counts_its_moves_against_the_env_s_episode():
    assert LearnedConfig().budget_moves == features.ReadingsHistory().budget_moves == EPISODE_MOVES
    gym = pytest.importorskip("gymnasium", reason="gymnasium is not installed (it needs numpy >= 1.21)")
    from ur10_catch.envs import ENV_ID

    assert gym.spec(ENV_ID).max_episode_steps == EPISODE_MOVES


def test_the_shipped_file_is_small_and_says_what_it_was_trained_on():
    shipped = policy.load()
    assert shipped.inputs == features.SIZE
    meta = shipped.metadata
    assert meta["features"] == features.VERSION and meta["env"]["profile"] == "coursework"
    assert meta["env"]["control"] == "scaled" and meta["env_steps"] > 0
    json.dumps(meta)
    size = sum(w.nbytes + b.nbytes for w, b in zip(shipped.weights, shipped.biases))
    assert size < 100_000


@pytest.mark.parametrize("profile", (COURSEWORK, EXACT), ids=lambda p: p.name)
def test_the_shipped_policy_catches_a_seeded_suite(make_world, profile):
    strategy = make_strategy("learned", log=lambda _line: None, profile=profile)
    records = run_throws(strategy, InProcessArm(make_world(seed=5, profile=profile)), throws=20, max_moves=100,
                         log=lambda _line: None)
    rate = np.mean([r.caught for r in records])
    assert rate >= MEASURED[profile.name] - MARGIN, [(r.caught, r.moves) for r in records]


def test_a_throw_starts_from_the_start_joints_where_the_policy_was_trained(make_world):
    world = make_world(seed=5, profile=COURSEWORK, start_joints_rad=(0.0, -1.2, 1.5, -1.5, -1.5, 0.0))
    strategy = LearnedStrategy(LearnedConfig(profile=COURSEWORK), log=lambda _line: None)
    records = run_throws(strategy, InProcessArm(world), throws=1, max_moves=3, log=lambda _line: None)
    first = records[0]
    assert first.moves == 3
    assert world.moves == 3
    np.testing.assert_allclose(first.trace[0][2:], kinematics.forward(np.asarray(START_JOINTS_RAD))[:3, 3],
                               atol=1e-6)
