"""The latency bounds change no outcome: the catch search, the throws handed out and move_l's plans are the
same as the straightforward searches kept here (the code before the bounds), and the bounds do skip work."""

from __future__ import annotations

import numpy as np
import pytest

from ur10_catch.config import MotionConfig, ReachConfig, ThrowConfig
from ur10_catch.exceptions import MoveRefused
from ur10_catch.game import reach
from ur10_catch.game.profiles import COURSEWORK, EXACT, CourseworkProfile, ExactProfile
from ur10_catch.game.reach import CatchOption, Reach
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.robot import kinematics, motion, workspace
from ur10_catch.robot.transforms import Pose, frame_with_z, rotation_angle, slerp

UR10 = kinematics.UR10
START = np.array([-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.0])
# Launch boxes wider than the defaults: many throws out of reach, some only just within it.
WIDE = ThrowConfig(x_range_m=(-1.2, 1.2), y_range_m=(-0.6, 1.4), z_range_m=(0.3, 2.0))
WIDE_PROFILES = {"exact": ExactProfile(WIDE), "coursework": CourseworkProfile(WIDE)}


def reference_options(search: Reach, throw, q_ref=None, first_only: bool = False) -> list:
    """Reach.options before the bounds: every in-reach flight point, every roll, IK for each."""
    targets = search.profile.flight_targets(throw, search.config.samples_along_flight)
    near = kinematics.in_reach(targets[1], search.model)
    found = []
    for t, point, direction in zip(*(a[near] for a in targets)):
        for pose in search.catch_poses(point, direction):
            for q in search.free_solutions(pose, q_ref):
                if search._catches(throw, q):
                    found.append(CatchOption(float(t), pose, q))
                    if first_only:
                        return found
    return found


def reference_linear_move(q0, start: Pose, target: Pose, config: MotionConfig, model=UR10) -> motion.Plan:
    """plan_linear_move before the bounds (default timing): IK at every sample from the start."""
    if not kinematics.in_reach(target.position, model)[0]:
        raise MoveRefused("beyond the arm's length")
    length = float(np.linalg.norm(target.position - start.position))
    turn = rotation_angle(start.matrix()[:3, :3], target.matrix()[:3, :3])
    n = max(1, int(np.ceil(max(length / config.line_step_m, turn / config.line_step_rad))))
    path = [np.asarray(q0, dtype=float)]
    for s in np.linspace(0.0, 1.0, n + 1)[1:]:
        pose = Pose(start.position + s * (target.position - start.position),
                    slerp(start.orientation, target.orientation, s))
        q = kinematics.nearest_solution(pose.matrix(), path[-1], model)
        if q is None or np.max(np.abs(q - path[-1])) > config.max_line_joint_step_rad:
            raise MoveRefused("leaves the workspace or flips")
        path.append(q)
    path = motion.densified(np.array(path), config.check_step_rad)
    return motion.Plan(path, motion._linear_duration(length, turn, path, config, model, 1.0, motion.MoveTiming()))


def random_poses(rng, n: int, low, high) -> tuple:
    """n positions (m) uniform in the box and n random tool0 +z axes (unit)."""
    z = rng.normal(size=(n, 3))
    return rng.uniform(low, high, size=(n, 3)), z / np.linalg.norm(z, axis=1)[:, None]


def test_workspace_rules_out_only_poses_without_ik(rng):
    # Random poses in a box around the arm, and a shell just inside and outside the wrist's reach.
    shoulder = np.array([0.0, 0.0, UR10.d1])
    points, axes = random_poses(rng, 1200, (-1.6, -1.6, -0.6), (1.6, 1.6, 1.8))
    direction = rng.normal(size=(600, 3))
    shell = shoulder + (workspace.wrist_reach_m(UR10) + rng.uniform(-0.05, 0.15, (600, 1))) * (
        direction / np.linalg.norm(direction, axis=1)[:, None])
    points = np.vstack([points, shell + UR10.d6 * axes[:600]])
    axes = np.vstack([axes, axes[:600]])
    ruled_out = ~workspace.may_have_ik(points, axes, UR10)
    no_ik = []
    for p, z in zip(points, axes):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = frame_with_z(z, rng.uniform(0.0, 2 * np.pi)), p
        no_ik.append(len(kinematics.inverse_all(T, UR10)) == 0)
    no_ik = np.array(no_ik)
    assert not np.any(ruled_out & ~no_ik), "a pose with an IK solution was ruled out"
    assert np.sum(ruled_out) > 0.8 * np.sum(no_ik)         # and most of those without one are


@pytest.mark.parametrize("name", ["exact", "coursework"])
def test_catch_options_are_those_of_the_reference_search(scene, name):
    profile = WIDE_PROFILES[name]
    search = Reach(scene, config=ReachConfig(samples_along_flight=8, rolls=4), profile=profile)
    rng = np.random.default_rng(31)
    counts = []
    for _ in range(16):
        throw = profile.draw(rng)
        new, old = search.options(throw, START), reference_options(search, throw, START)
        counts.append(len(old))
        assert len(new) == len(old)
        for a, b in zip(new, old):
            assert a.t_s == b.t_s and np.array_equal(a.joints, b.joints)
            assert np.array_equal(a.pose.position, b.pose.position)
            assert np.array_equal(a.pose.orientation, b.pose.orientation)
        assert search.is_catchable(throw) == bool(old)
    assert 0 < counts.count(0) < len(counts)                # some throws out of reach, some not


@pytest.mark.parametrize("profile", [EXACT, COURSEWORK], ids=["exact", "coursework"])
def test_the_world_hands_out_the_reference_throws(profile):
    world = World(SimConfig(seed=5, profile=profile))
    try:
        search = world.reach
        rng = np.random.default_rng(5)
        expected = []
        for _ in range(15):
            throw = profile.draw(rng)
            while profile.measure(throw, world.pose, world.config.catch).caught or not reference_options(
                    search, throw, first_only=True):
                throw = profile.draw(rng)
            expected.append(throw.as_array())
        handed = [world.throw.as_array()] + [world.new_throw() and world.throw.as_array() for _ in range(14)]
        np.testing.assert_array_equal(np.array(handed), np.array(expected))
    finally:
        world.scene.close()


def line_targets(rng, n: int) -> list:
    """Targets from START's pose: near ones (mostly fine), across the base axis, out of reach, random."""
    start = Pose.from_matrix(kinematics.forward(START))
    targets = []
    for i in range(n):
        q = rng.normal(size=4)
        orientation = [start.orientation, q / np.linalg.norm(q)][i % 2]
        kind = i % 4
        if kind == 0:
            position = start.position + rng.uniform(-0.25, 0.25, 3)
        elif kind == 1:
            position = np.array([*rng.uniform(-0.1, 0.1, 2), rng.uniform(0.3, 1.0)])
        elif kind == 2:
            position = start.position + rng.uniform(-1.5, 1.5, 3)
        else:
            position = np.array([rng.uniform(-1.0, 1.0), -rng.uniform(0.3, 1.0), rng.uniform(0.2, 0.8)])
        targets.append(Pose(position, orientation))
    return targets


def test_move_l_plans_are_those_of_the_reference_planner():
    config, start = MotionConfig(), Pose.from_matrix(kinematics.forward(START))
    outcomes = []
    for target in line_targets(np.random.default_rng(17), 24):
        try:
            old = reference_linear_move(START, start, target, config)
        except MoveRefused:
            old = None
        try:
            new = motion.plan_linear_move(START, start, target, config, UR10)
        except MoveRefused:
            new = None
        outcomes.append(old is not None)
        assert (new is None) == (old is None), target
        if old is not None:
            assert np.array_equal(new.path, old.path) and new.duration_s == old.duration_s
    assert 0 < sum(outcomes) < len(outcomes)


def counting(monkeypatch, module, name: str) -> list:
    """Counts the calls of ``module.name`` (a list with one entry per call)."""
    calls, original = [], getattr(module, name)

    def counted(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(module, name, counted)
    return calls


@pytest.mark.parametrize("position, reason", [
    ((0.02, -0.03, 0.8), "at its end: the pose is unreachable"),    # on the base axis: no IK at the target
    ((0.0, 0.6, 1.45), "at its end: the pose is unreachable"),      # within the links' length, past the reach
])
def test_move_l_to_an_unsolvable_target_is_refused_without_following_the_line(monkeypatch, position, reason):
    solves = counting(monkeypatch, kinematics, "nearest_solution")
    start = Pose.from_matrix(kinematics.forward(START))
    with pytest.raises(MoveRefused, match=reason):
        motion.plan_linear_move(START, start, Pose(np.array(position), start.orientation), MotionConfig(), UR10)
    assert not solves


def test_move_l_through_the_base_axis_is_refused_before_the_per_sample_ik(monkeypatch):
    # From in front of the base to behind it: the line crosses the base axis, where no sample has IK.
    qa, qb = START.copy(), START.copy()
    qb[0] += np.pi
    start, target = Pose.from_matrix(kinematics.forward(qa)), Pose.from_matrix(kinematics.forward(qb))
    solves = counting(monkeypatch, kinematics, "nearest_solution")
    with pytest.raises(MoveRefused, match="leaves the workspace by"):
        motion.plan_linear_move(qa, start, target, MotionConfig(), UR10)
    assert not solves


def test_catch_search_skips_the_ik_of_flight_points_out_of_reach(monkeypatch, scene):
    solves = counting(monkeypatch, reach.kinematics, "inverse_all")
    far = ExactProfile(ThrowConfig(x_range_m=(1.4, 1.5), z_range_m=(1.6, 1.7)))
    throw = far.draw(np.random.default_rng(2))
    search = Reach(scene, profile=far)
    assert not search.is_catchable(throw) and not reference_options(search, throw)
    reference_solves = len(solves)
    solves.clear()
    search.is_catchable(throw)
    assert len(solves) < reference_solves / 4
