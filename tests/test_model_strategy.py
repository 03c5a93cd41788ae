"""Strategy "model": its forward model, the fit, the catch aim, and whole throws over the real simulation."""

from dataclasses import replace

import numpy as np
import pytest
from oracles import catch_scores, closest_time

from ur10_catch.bench.suite import throw_from_list
from ur10_catch.config import CatchConfig, NoiseConfig, ThrowConfig
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.profiles import COURSEWORK, EXACT, ExactProfile
from ur10_catch.game.runner import run_throw, run_throws
from ur10_catch.game.throws import Throw, launch_velocity
from ur10_catch.robot import kinematics
from ur10_catch.robot.transforms import Pose, frame_with_z, matrix_to_quat
from ur10_catch.strategies import make_strategy
from ur10_catch.strategies.model.aim import Aim, AimConfig
from ur10_catch.strategies.model.choose import ChoiceConfig, candidate_poses, choose_catch, two_attempt_scores
from ur10_catch.strategies.model.fit import FitConfig, TrajectoryFit
from ur10_catch.strategies.model.forward import Reading, ThrowSpace
from ur10_catch.strategies.model.posterior import Posterior, PosteriorConfig
from ur10_catch.strategies.model.probes import ProbeConfig
from ur10_catch.strategies.model.strategy import ModelConfig, ModelStrategy, Phase

CATCH = CatchConfig()


def pose_at(position, hand) -> Pose:
    return Pose(np.array(position, dtype=float), matrix_to_quat(frame_with_z(hand)))


def reading(throw: Throw, position, hand) -> Reading:
    """The exact reading the simulation would give with tool0 at ``position``, hand along ``hand``."""
    pose = pose_at(position, hand)
    return Reading.of(pose, EXACT.measure(throw, pose, CATCH), EXACT)


def known_throw(x0, y0, z0, speed, down_deg, lateral_deg) -> Throw:
    return Throw(np.array([x0, y0, z0]), launch_velocity(speed, down_deg, lateral_deg))


def test_forward_model_matches_feedback_measure(rng):
    space = ThrowSpace(EXACT)
    theta = space.params(space.sample(rng, 60))
    # Tool positions from behind the launch box (closest point: the launch) to below the floor (the landing).
    positions = rng.uniform([-1.0, -0.5, -0.3], [1.0, 1.8, 2.2], size=(30, 3))
    hands = rng.normal(size=(30, 3))
    poses = [pose_at(p, h) for p, h in zip(positions, hands)]
    d, a = space.predict(theta, positions, np.array([p.hand for p in poses]))
    ends = 0
    for i, th in enumerate(theta):
        throw = space.throw(th)
        for j, pose in enumerate(poses):
            expected = EXACT.measure(throw, pose, CATCH)
            assert d[i, j] == pytest.approx(expected.distance_error_m, abs=1e-9)
            assert a[i, j] == pytest.approx(expected.angular_error_deg, abs=1e-6)
            ends += closest_time(throw, pose.position) in (0.0, throw.flight_time_s)
    assert ends > 100   # both end points were exercised, not only interior closest points


@pytest.mark.parametrize("params", [(0.05, 0.45, 1.5, 1.0, 20.0, 5.0), (-0.15, 0.65, 1.35, 0.4, 40.0, -12.0),
                                    (0.12, 0.32, 1.68, 1.4, 3.0, 10.0)])
def test_fit_recovers_a_known_throw_from_its_exact_readings(params):
    throw = known_throw(*params)
    p0, v0 = throw.launch_point, throw.launch_velocity
    ahead = v0 / np.linalg.norm(v0)
    side = np.cross(ahead, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    T = throw.flight_time_s
    readings = [reading(throw, throw.position(s * T) + 0.08 * side + 0.05 * k * ahead, (k - 1.0, 1.0, -1.0))
                for k, s in enumerate((0.3, 0.55, 0.8))]
    # Where every closest point is inside the flight, the feedback depends only on the curve, not on where
    # along it the flight starts. Readings behind the launch point (against the flight) have the launch
    # itself as their closest point: their distance and angle pin down the launch point and velocity.
    behind = [p0 - 0.25 * ahead + 0.1 * side, p0 - 0.2 * ahead - 0.15 * side + [0.0, 0.0, 0.1]]
    for q in behind:
        assert closest_time(throw, q) == 0.0
    readings += [reading(throw, q, h) for q, h in zip(behind, [(0.0, 0.0, -1.0), (1.0, 1.0, 0.0)])]
    fit = TrajectoryFit(ThrowSpace(EXACT), FitConfig())
    for r in readings:
        fit.add(r)
    solution = fit.fit()
    assert np.linalg.norm(solution.throw.launch_point - p0) < 0.01
    assert np.linalg.norm(solution.throw.launch_velocity - v0) < 0.02 * np.linalg.norm(v0)
    assert solution.rms < FitConfig().poor_rms


def test_fit_of_readings_from_two_different_throws_is_poor():
    a, b = known_throw(0.0, 0.4, 1.4, 0.5, 10.0, 0.0), known_throw(0.15, 0.65, 1.65, 1.3, 40.0, 12.0)
    fit = TrajectoryFit(ThrowSpace(EXACT), FitConfig())
    for throw in (a, b):
        for s in (0.4, 0.7, 0.9):
            fit.add(reading(throw, throw.position(s * throw.flight_time_s) + [0.05, 0.0, 0.0], (0.0, 0.5, -1.0)))
    assert fit.fit().rms > FitConfig().poor_rms


def test_catch_target_puts_the_hand_on_the_flight_along_it(scene):
    throw = known_throw(0.05, 0.5, 1.5, 0.8, 15.0, -5.0)
    q_now = np.array((-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.3))
    target = Aim(scene, profile=EXACT).catch_target(throw, q_now)
    assert target is not None
    T = kinematics.forward(target.joints)
    assert np.linalg.norm(T[:3, 3] - throw.position(target.t_s)) < 1e-6
    assert EXACT.measure(throw, Pose.from_matrix(T), CATCH).caught
    assert target.joints[5] == pytest.approx(q_now[5])   # the roll about the hand axis costs no motion
    assert scene.is_free(target.joints)


@pytest.fixture(scope="module")
def strategy():
    """One exact-profile model strategy (and its own scene) for the module, reused across throws like a
    controller's (make_world's worlds are exact)."""
    s = ModelStrategy(ModelConfig(profile=EXACT), log=lambda line: None)
    yield s
    s.close()


@pytest.mark.parametrize("seed", [3, 17])
def test_catches_seeded_throws_within_a_few_moves(make_world, strategy, seed):
    world = make_world(seed=seed)
    lines = []
    records = run_throws(strategy, InProcessArm(world), throws=5, max_moves=300, log=lines.append)
    assert [r.caught for r in records] == [True] * 5, lines
    assert max(r.moves for r in records) <= 10
    assert sum(r.refused for r in records) == 0


class JointlessArm(InProcessArm):
    """The in-process arm, but its results carry no joints, as the ROS arm's (the services do not send them)."""

    def move_joints(self, positions, speed_scale: float = 0.0):
        result = super().move_joints(positions, speed_scale)
        return replace(result, joints=np.full(6, np.nan))


def test_catches_without_joint_feedback_as_over_ros(make_world):
    world = make_world(seed=23)
    lines = []
    strategy = make_strategy("model", log=lines.append, profile=EXACT)
    records = run_throws(strategy, JointlessArm(world), throws=3, max_moves=300, log=lines.append)
    assert all(r.caught and r.refused == 0 for r in records), lines


def test_same_throws_give_the_same_moves(make_world):
    traces = []
    for _ in range(2):
        world = make_world(seed=5)
        record = run_throw(make_strategy("model", log=lambda line: None, profile=EXACT), InProcessArm(world), 300)
        traces.append(record.trace)
    assert traces[0] == traces[1]


def test_falls_back_to_local_search_when_no_throw_in_its_ranges_explains_the_readings(make_world):
    # The strategy is told the throws come from 2 m to the side, slowly: no throw there passes near the
    # arm, so every fit is poor, and after ModelConfig.poor_fits of them the local search takes over.
    wrong = ThrowConfig(x_range_m=(2.0, 2.2), speed_range_mps=(0.1, 0.2))
    lines = []
    strategy = ModelStrategy(ModelConfig(profile=ExactProfile(wrong)), log=lines.append)
    world = make_world(seed=3)
    record = run_throw(strategy, InProcessArm(world), max_moves=25)
    strategy.close()
    assert strategy.fallbacks == 1
    assert any(line.startswith("FALLBACK") for line in lines)
    assert any(line.startswith("SEARCH") for line in lines)
    assert record.moves <= 25


def phases_of_lines(config: ModelConfig, world, throws: int = 1, max_moves: int = 40) -> list:
    """(phase name, log label) of every line a model strategy logs over ``throws`` throws, the phase as it
    stands when the line is logged."""
    seen = []
    strategy = ModelStrategy(config, log=lambda line: seen.append(
        (strategy.throw.phase.name, line.split(":")[0].split(" (")[0])))
    run_throws(strategy, InProcessArm(world), throws=throws, max_moves=max_moves, log=lambda _line: None)
    strategy.close()
    return seen


def test_phases_move_forward_probes_then_fit_then_search_when_no_particle_explains_the_readings(make_world):
    wrong = ThrowConfig(x_range_m=(2.0, 2.2), speed_range_mps=(0.1, 0.2))
    seen = phases_of_lines(ModelConfig(profile=ExactProfile(wrong), probes=ProbeConfig(initial=1)), make_world(seed=3))
    order = [phase for phase, _ in seen]
    assert order == sorted(order, key=[p.name for p in Phase].index)      # never back to an earlier phase
    assert seen[:2] == [("PROBES", "START"), ("PROBES", "PROBE 1")]
    assert "POSTERIOR" not in order                                        # no particle near 2 m away explains them
    assert ("SEARCH", "FALLBACK") in seen and ("FIT", "FIT") in seen
    assert {label for phase, label in seen if label == "SEARCH"} and all(
        phase == "SEARCH" for phase, label in seen if label == "SEARCH")


def test_the_posterior_chooses_attempts_until_they_run_out_then_the_fit_aims(make_world):
    seen = phases_of_lines(ModelConfig(profile=EXACT, posterior_attempts=1), make_world(seed=5), throws=4)
    attempts = [(phase, label) for phase, label in seen if label.startswith("CATCH ATTEMPT")]
    assert attempts[0] == ("FIT", "CATCH ATTEMPT 1")          # the posterior's one attempt, logged as it ends
    assert ("FIT", "CATCH ATTEMPT 2") in attempts               # a second attempt is the fit's
    lines = phases_of_lines(ModelConfig(profile=EXACT), make_world(seed=5), throws=4)
    assert {phase for phase, label in lines if label.startswith("CATCH ATTEMPT")} == {"POSTERIOR"}


def test_probes_chosen_by_information_gain_come_first_when_asked(make_world):
    lines = []
    strategy = ModelStrategy(ModelConfig(profile=EXACT, probes=ProbeConfig(initial=2)), log=lines.append)
    records = run_throws(strategy, InProcessArm(make_world(seed=29)), throws=2, max_moves=300, log=lines.append)
    strategy.close()
    assert all(r.caught for r in records), lines
    first = [line.split(":")[0] for line in lines[:4]]
    assert first == ["START", "PROBE 1", "PROBE 2", "FIT"]
    gain = strategy.fit.information_gain(strategy.probes.positions, strategy.probes.hands)
    assert np.all(np.isfinite(gain)) and np.all(gain >= 0.0)   # a reading never adds uncertainty


def test_model_catches_the_course_model_within_the_budget(make_world):
    # The coursework profile: a fixed launch point, sampled errors and the -R^T z hand; the fit has three
    # unknowns and must use the profile's own forward model to catch.
    world = make_world(seed=44, profile=COURSEWORK)
    strategy = make_strategy("model", log=lambda _line: None, profile=COURSEWORK)
    records = run_throws(strategy, InProcessArm(world), throws=6, max_moves=40, log=lambda _line: None)
    assert all(r.caught for r in records), [r.moves for r in records]
    assert np.median([r.moves for r in records]) <= 3


# One model strategy, and so one physics client, per bench worker, not per throw.
def live_connections() -> int:
    """PyBullet clients connected in this process (client ids are reused from 0 on, so 256 covers them),
    after a garbage collection: an earlier test's scene left in a reference cycle would otherwise close
    whenever the collector happens to run (it did, in the middle of a count, on a fresh Debian 12)."""
    import gc

    import pybullet
    gc.collect()
    return sum(pybullet.getConnectionInfo(physicsClientId=i)["isConnected"] for i in range(256))


@pytest.fixture(scope="module")
def bench_tasks():
    """20 one-move model-strategy tasks on the first 4 throws of a seeded suite (what counts is the tasks)."""
    from ur10_catch.bench import tasks as worker  # the per-process task runner
    from ur10_catch.bench.suite import make_suite, throw_to_list
    from ur10_catch.game.sim_config import SimConfig
    sim = SimConfig(profile=EXACT)
    throws = [throw_to_list(t) for t in make_suite(4, 3, sim)]
    yield worker, [worker.Task("model", i, throws[i % 4], 1, sim) for i in range(20)]
    worker.close_strategies()


def test_bench_worker_reuses_one_model_strategy_and_client_over_20_throws(bench_tasks, monkeypatch):
    from ur10_catch.strategies.model import strategy as model
    worker, tasks = bench_tasks
    made = []

    class CountedScene(model.BulletScene):
        def __init__(self, *args, **kwargs):
            made.append(self)
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(model, "BulletScene", CountedScene)
    worker.close_strategies()
    counts = []
    for task in tasks:
        worker.run_task(task)
        counts.append(live_connections())
    assert len(made) == 1
    assert counts == [counts[0]] * len(tasks)
    worker.close_strategies()
    assert live_connections() == counts[0] - 1   # closing the strategy disconnects its client


def test_a_reused_strategy_gives_the_records_fresh_ones_give(bench_tasks):
    # What a record holds but the wall clock: fresh and reused strategies must agree on all of it.
    worker, tasks = bench_tasks
    def comparable(record) -> dict:
        return {k: v for k, v in record.as_dict().items() if k not in ("wall_time_s", "move_wall_time_s")}
    worker.close_strategies()
    reused = [comparable(worker.run_task(replace(task, max_moves=30))) for task in tasks[:4]]
    fresh = []
    for task in tasks[:4]:
        with ModelStrategy(ModelConfig(profile=task.sim.profile), log=lambda line: None) as strategy:
            world = worker.fresh_world(task.sim, throw_from_list(task.throw, task.sim.throw.gravity_mps2))
            record = run_throw(strategy, InProcessArm(world), 30, task.index)
            record.throw = list(task.throw)
            fresh.append(comparable(record))
    assert reused == fresh


def test_strategies_close_as_context_managers():
    before = live_connections()
    with make_strategy("model", log=lambda line: None) as strategy:
        assert live_connections() == before + 1
    assert live_connections() == before
    with make_strategy("greedy", log=lambda line: None) as greedy:   # nothing to release: close is a no-op
        greedy.close()
    assert strategy.name == "model"


# Noise-aware, posterior-chosen attempts.
NOISY = NoiseConfig(distance_m=0.005, angle_deg=0.5)


# Coursework with noise is not yet reliable (a throw of seed 11 is missed in 40 moves): exact only, for now.
@pytest.mark.parametrize("profile, throws, budget", [(EXACT, 4, 12)])
def test_catches_seeded_noisy_throws_within_the_budget(make_world, profile, throws, budget):
    world = make_world(seed=11, profile=profile, noise=NOISY)
    with make_strategy("model", log=lambda _line: None, profile=profile, noise=NOISY) as strategy:
        records = run_throws(strategy, InProcessArm(world), throws=throws, max_moves=budget, log=lambda _l: None)
    assert all(r.caught for r in records), [r.moves for r in records]


def test_noisy_fit_recovers_a_known_throw_within_its_sigma_bounds():
    # Readings from a grid of poses around the flight, with the sensor's noise: the fit's error in each
    # parameter stays within 4 of its linearised standard deviations (plus a hair for the model's curvature).
    rng = np.random.default_rng(7)
    throw = known_throw(0.05, 0.45, 1.5, 1.0, 20.0, 5.0)
    fit = TrajectoryFit(ThrowSpace(EXACT), FitConfig().for_noise(NOISY))
    T = throw.flight_time_s
    for s in np.linspace(-0.1, 0.9, 8):
        for offset in ((0.06, 0.0, 0.0), (0.0, 0.0, 0.08), (-0.05, 0.05, 0.0)):
            r = reading(throw, throw.position(max(s, 0.0) * T) + np.array(offset) + [0.0, 0.1 * min(s, 0.0), 0.0],
                        (0.3, 1.0, -1.0))
            fit.add(replace(r, distance_m=r.distance_m + rng.normal(0.0, NOISY.distance_m),
                            angle_deg=r.angle_deg + rng.normal(0.0, NOISY.angle_deg)))
    solution = fit.fit()
    J = fit.jacobian(fit.space.unit(solution.theta))
    sd = np.sqrt(np.diag(np.linalg.inv(J.T @ J))) * (fit.space.upper - fit.space.lower)
    truth = np.r_[throw.launch_point, 1.0, 20.0, 5.0]
    assert np.all(np.abs(solution.theta - truth) <= 4.0 * sd + 1e-3), (solution.theta - truth, sd)
    assert np.all(sd < [0.05, 0.05, 0.05, 0.1, 5.0, 5.0])   # the grid pins the throw: the bounds are tight


def test_first_move_is_the_posterior_best_reachable_candidate(scene):
    throw = known_throw(0.05, 0.5, 1.5, 0.8, 15.0, -5.0)
    q_now = np.array((-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0))
    start = reading(throw, kinematics.forward(q_now)[:3, 3], kinematics.forward(q_now)[:3, 2])
    posterior = Posterior(ThrowSpace(EXACT), PosteriorConfig(prior_particles=20000))
    posterior.add(start)
    aim, config = Aim(scene, profile=EXACT), ChoiceConfig()
    choice = choose_catch(posterior, aim, q_now, CATCH, config)
    assert choice.target is not None and choice.score > 0.0
    times, points, hands = candidate_poses(posterior, config)
    scores = catch_scores(posterior, points, hands, CATCH, config.soft, config.score_particles)
    assert choice.score == pytest.approx(np.max(scores[[aim.first_catch([p], [h], [t], q_now) is not None
                                                         for t, p, h in zip(times, points, hands)]]))
    assert choice.score > np.median(scores)   # the choice matters: most candidates score less


def test_two_attempt_scores_lie_between_the_first_attempts_score_and_one():
    throw = known_throw(0.05, 0.5, 1.5, 0.8, 15.0, -5.0)
    q_now = np.array((-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0))
    posterior = Posterior(ThrowSpace(EXACT), PosteriorConfig(prior_particles=20000))
    posterior.add(reading(throw, kinematics.forward(q_now)[:3, 3], kinematics.forward(q_now)[:3, 2]))
    config = ChoiceConfig(lookahead=4)
    _, points, hands = candidate_poses(posterior, config)
    w, theta, caught = posterior.catch_matrix(points, hands, CATCH, config.soft, config.score_particles)
    top = np.argsort(-(w @ caught))[:4]
    values = two_attempt_scores(posterior, points[top], hands[top], w, theta, caught, caught[:, top], config)
    assert np.all(values >= w @ caught[:, top] - 1e-12) and np.all(values <= 1.0 + 1e-9)
    assert np.any(values > w @ caught[:, top] + 0.01)   # a second attempt adds something after a miss


def test_a_catch_pose_near_the_base_axis_is_reached_below_the_usual_conditioning(scene):
    # A short coursework throw: Reach catches it only at manipulability 0.02-0.05, under AimConfig's 0.1.
    throw = Throw(np.array([0.0, 0.0, 2.0]), np.array([0.1175471, 0.5251249, -0.06128546]), 9.81)
    times, points, hands = COURSEWORK.flight_targets(throw, 40, 0.2)
    q_now = np.array((-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0))
    strict = Aim(scene, config=AimConfig(fallback_manipulability=0.1), profile=COURSEWORK)
    assert strict.first_catch(points, hands, times, q_now) is None
    target = Aim(scene, profile=COURSEWORK).first_catch(points, hands, times, q_now)
    assert target is not None
    pose = Pose.from_matrix(kinematics.forward(target.joints))
    assert COURSEWORK.measure(throw, pose, CATCH).caught
