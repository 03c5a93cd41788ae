"""The World's moves: refusals leave everything as it was; successful moves advance the clock and feedback."""

from __future__ import annotations

import re

import numpy as np
import pytest
from oracles import pose_list, urdf_link_pose
from scipy.spatial.transform import Rotation

from ur10_catch.config import CatchConfig
from ur10_catch.exceptions import MoveRefused
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.robot import kinematics
from ur10_catch.robot.motion import MoveTiming, trapezoid_time
from ur10_catch.robot.transforms import Pose

LINKS = ("base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link",
         "wrist_3_link", "tool0")
ADJACENT = {frozenset(pair) for pair in zip(LINKS, LINKS[1:])}
FOLDED = np.array([0.0, -1.57, 3.0, 0.0, 0.0, 0.0])        # forearm folded back onto the upper arm
HAND_DOWN = np.array([1.0, 0.0, 0.0, 0.0])                   # tool0 +z along base -z
SOMEWHERE = np.array([-1.2, -1.4, 1.5, -1.7, -1.5708, 0.4])  # where the world is moved before each refusal


def snapshot(world) -> dict:
    """Everything a refusal must leave alone (the move counters apart)."""
    return {
        "joints": world.joints.copy(), "pose": pose_list(world.pose), "feedback": world.feedback,
        "sim_time_s": world.sim_time_s, "throw": world.throw.as_array(), "catches": world.catches,
        "throws": world.throws, "shown": pose_list(urdf_link_pose(world.scene, "tool0")),
    }


def assert_unchanged(before: dict, after: dict) -> None:
    before, after = dict(before), dict(after)
    np.testing.assert_array_equal(after.pop("joints"), before.pop("joints"))
    np.testing.assert_array_equal(after.pop("throw"), before.pop("throw"))
    assert after == before


def straight_path(qa, qb, n: int = 201) -> np.ndarray:
    return np.linspace(np.asarray(qa, dtype=float), np.asarray(qb, dtype=float), n)


def contacts_at(scene, q) -> list:
    scene.set_joints(q)
    return scene.contacts()


@pytest.fixture
def moved(world):
    """The world after one successful joint move away from its start."""
    assert world.move_joints(SOMEWHERE).success
    return world


def far_pose(world) -> Pose:
    return Pose(np.array([3.0, 0.0, 0.5]), world.pose.orientation)


REFUSALS = {
    "nan position": (lambda w: w.move_j_pose(Pose(np.array([np.nan, 0.5, 0.5]), HAND_DOWN)), "NaN"),
    "inf position": (lambda w: w.move_j_pose(Pose(np.array([0.1, np.inf, 0.5]), HAND_DOWN)), "infinite"),
    "nan quaternion": (lambda w: w.move_j_pose(Pose(w.pose.position, np.array([0, np.nan, 0, 1.0]))), "NaN"),
    "zero quaternion": (lambda w: w.move_j_pose(Pose(w.pose.position, np.zeros(4))), "quaternion is zero"),
    "zero quaternion move_l": (lambda w: w.move_l(Pose(w.pose.position, np.zeros(4))), "quaternion is zero"),
    "nan move_l": (lambda w: w.move_l(Pose(np.array([0.1, 0.5, -np.inf]), HAND_DOWN)), "infinite"),
    "short position": (lambda w: w.move_j_pose(Pose(np.array([0.1, 0.5]), HAND_DOWN)), "3 position values"),
    "5 joints": (lambda w: w.move_joints(SOMEWHERE[:5]), "expected 6 joint positions, got 5"),
    "7 joints": (lambda w: w.move_joints(np.append(SOMEWHERE, 0.0)), "expected 6 joint positions, got 7"),
    "nan joints": (lambda w: w.move_joints(SOMEWHERE + [0, 0, np.nan, 0, 0, 0]), "NaN"),
    "elbow past pi": (lambda w: w.move_joints(SOMEWHERE + [0, 0, 3.5 - SOMEWHERE[2], 0, 0, 0]), "joint limits"),
    "pan past 2 pi": (lambda w: w.move_joints([6.4, *SOMEWHERE[1:]]), "joint limits"),
    "unreachable pose": (lambda w: w.move_j_pose(far_pose(w)), "unreachable"),
    "unreachable line": (lambda w: w.move_l(far_pose(w)), "unreachable"),
    "self-collision": (lambda w: w.move_joints(FOLDED), "collision"),
    "floor": (lambda w: w.move_j_pose(Pose(np.array([0.0, 0.7, -0.05]), HAND_DOWN)), "with floor"),
    "nan speed_scale": (lambda w: w.move_joints(SOMEWHERE + 0.1, speed_scale=np.nan), "speed_scale"),
    "negative speed_scale": (lambda w: w.move_j_pose(w.pose, speed_scale=-1.0), "speed_scale"),
    "inf speed_scale move_l": (lambda w: w.move_l(w.pose, speed_scale=np.inf), "speed_scale"),
    "huge speed_scale": (lambda w: w.move_joints(SOMEWHERE + 0.1, speed_scale=1e300), "speed_scale"),
    "subnormal accel": (lambda w: w.move_joints(SOMEWHERE + 0.1, timing=MoveTiming(accel=1e-310)), "over the limit"),
    "tiny speed move_l": (lambda w: w.move_l(nearby(w), timing=MoveTiming(speed=1e-300)), "over the limit"),
    "huge duration": (lambda w: w.move_j_pose(nearby(w), timing=MoveTiming(duration_s=1e300)), "over the limit"),
    "zero accel": (lambda w: w.move_joints(SOMEWHERE + 0.1, timing=MoveTiming(accel=0.0)), "finite and positive"),
    "huge position": (lambda w: w.move_j_pose(Pose(np.array([1e300, 0.0, 0.5]), HAND_DOWN)), "unreachable"),
    "huge position move_l": (lambda w: w.move_l(Pose(np.array([0.0, -1e300, 0.5]), HAND_DOWN)), "unreachable"),
}


def nearby(world) -> Pose:
    return Pose(world.pose.position + [0.02, 0.0, 0.0], world.pose.orientation)


@pytest.mark.parametrize("case", list(REFUSALS))
def test_refused_move_leaves_the_world_as_it_was(moved, case):
    move, reason = REFUSALS[case]
    before, moves, refused = snapshot(moved), moved.moves, moved.refused
    result = move(moved)
    assert not result.success
    assert result.message.startswith("refused: ") and reason in result.message, result.message
    assert result.duration_s == 0.0
    assert moved.moves == moves + 1 and moved.refused == refused + 1
    assert_unchanged(before, snapshot(moved))
    np.testing.assert_array_equal(result.joints, before["joints"])
    assert pose_list(result.pose) == before["pose"] and result.feedback == before["feedback"]


@pytest.mark.parametrize("stage", ["plan", "path check", "motion rules"])
def test_a_bug_in_our_own_rules_raises_and_is_never_a_refusal(moved, monkeypatch, stage):
    """What the request caused is refused with its reason (above); an error of our own planning, path
    check or motion rules is a bug: it comes out as it is, never counted as the caller's refusal."""
    def broken(*args, **kwargs):
        raise ValueError("a bug of ours")
    if stage == "plan":
        monkeypatch.setattr("ur10_catch.game.world.plan_joint_move", broken)
    elif stage == "path check":
        monkeypatch.setattr(moved.scene, "first_collision", broken)
    else:
        monkeypatch.setattr(type(moved.motion), "judge", broken)
    refused = moved.refused
    with pytest.raises(ValueError, match="a bug of ours"):
        moved.move_joints(SOMEWHERE + 0.1)
    assert moved.refused == refused


def test_refused_world_still_moves_afterwards(moved):
    assert not moved.move_joints(FOLDED).success
    result = moved.move_joints(SOMEWHERE + [0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert result.success and result.message == "moved"


def test_folded_pose_is_a_self_collision_named_in_the_refusal(world, scene):
    found = contacts_at(scene, FOLDED)
    assert found, "the folded pose must be in self-collision"
    assert all(c.link_b != "floor" and frozenset((c.link_a, c.link_b)) not in ADJACENT for c in found)
    result = world.move_joints(FOLDED)
    assert not result.success
    named = re.search(r"collision (?:at the goal|at \d+% of the path): (\w+) with (\w+)", result.message)
    assert named, result.message
    pair = {named.group(1), named.group(2)}
    assert pair <= set(LINKS)
    # The pair named is one that collides somewhere along the straight joint path to the folded pose.
    along = {frozenset((c.link_a, c.link_b)) for q in straight_path(world.joints, FOLDED, 101)
             for c in contacts_at(scene, q)}
    assert frozenset(pair) in along


def test_adjacent_links_are_never_reported(scene, rng):
    # Parent and child overlap at every joint; they must be filtered, as must the base on the floor.
    assert contacts_at(scene, SimConfig().start_joints_rad) == []
    reported = set()
    for q in rng.uniform(-np.pi, np.pi, size=(300, 6)):
        reported |= {frozenset((c.link_a, c.link_b)) for c in contacts_at(scene, q)}
    assert reported, "random configurations should collide now and then"
    assert not reported & ADJACENT
    assert frozenset(("base_link", "floor")) not in reported


def find_colliding_path(scene, seed: int = 3):
    """Two collision-free joint vectors whose straight joint path collides for at least a tenth of the way."""
    rng = np.random.default_rng(seed)
    bound = np.array([np.pi, np.pi, 2.6, np.pi, np.pi, np.pi])
    for _ in range(500):
        qa, qb = rng.uniform(-bound, bound), rng.uniform(-bound, bound)
        if contacts_at(scene, qa) or contacts_at(scene, qb):
            continue
        hit = np.array([bool(contacts_at(scene, q)) for q in straight_path(qa, qb)])
        if hit.mean() >= 0.1:
            return qa, qb
    raise AssertionError("no colliding path found")


def test_path_through_a_collision_is_refused_though_both_ends_are_free(make_world, scene):
    qa, qb = find_colliding_path(scene)
    world = make_world(start_joints_rad=tuple(qa))
    assert world.scene.is_free(qb) and world.scene.is_free(qa)
    before = snapshot(world)
    result = world.move_joints(qb)
    assert not result.success
    assert re.search(r"collision at \d+% of the path", result.message), result.message
    assert_unchanged(before, snapshot(world))
    assert world.refused == 1


def test_floor_collision_is_caught_for_joint_moves_too(world, scene):
    # The arm swung down through the floor from the start: shoulder lift well below horizontal.
    target = np.array([-1.5708, 0.6, 0.0, -1.5708, -1.5708, 0.0])
    assert any(c.link_b == "floor" for c in contacts_at(scene, target))
    result = world.move_joints(target)
    assert not result.success and "floor" in result.message


def test_successful_joint_move_reports_its_duration_and_advances_the_clock(world):
    before_time, moves, refused = world.sim_time_s, world.moves, world.refused
    target = world.joints + np.array([0.8, 0.3, -0.2, 0.1, 0.0, 0.5])
    result = world.move_joints(target)
    assert result.success and result.message in ("moved", "caught")
    assert result.duration_s == pytest.approx(trapezoid_time(0.8, 1.05, 1.4))
    assert world.sim_time_s == pytest.approx(before_time + result.duration_s)
    assert (world.moves, world.refused) == (moves + 1, refused)
    np.testing.assert_allclose(world.joints, target)
    np.testing.assert_allclose(result.pose.matrix(), kinematics.forward(target), atol=1e-12)
    np.testing.assert_allclose(urdf_link_pose(world.scene, "tool0").position, result.pose.position, atol=1e-6)
    assert result.feedback == world.feedback == world.measure(world.pose)


def test_successful_pose_moves_advance_the_clock(world):
    start = world.pose
    total = 0.0
    for move, offset in ((world.move_j_pose, (0.05, 0.0, 0.0)), (world.move_l, (0.0, -0.1, 0.05))):
        target = Pose(world.pose.position + np.array(offset), start.orientation)
        result = move(target)
        assert result.success, result.message
        assert result.duration_s > 0.0
        total += result.duration_s
        np.testing.assert_allclose(world.pose.position, target.position, atol=1e-9)
    assert world.sim_time_s == pytest.approx(total)
    assert world.refused == 0 and world.moves == 2


def test_non_unit_quaternion_is_normalised_and_accepted(world):
    turn = Rotation.from_quat(world.pose.orientation) * Rotation.from_euler("x", 0.2)
    target = Pose(world.pose.position + np.array([0.0, 0.05, 0.0]), 3.7 * turn.as_quat())
    result = world.move_j_pose(target)
    assert result.success, result.message
    got = Rotation.from_quat(world.pose.orientation)
    assert (got.inv() * turn).magnitude() < 1e-9
    np.testing.assert_allclose(world.pose.position, target.position, atol=1e-9)


def test_moving_onto_the_trajectory_is_caught(world):
    options = world.reach.options(world.throw, world.joints)
    assert options
    option = options[0]
    result = world.move_j_pose(option.pose)
    if not result.success:   # the straight joint path from the start may collide: go through a free pose
        result = world.move_joints(option.joints)
    assert result.success, result.message
    assert result.caught and result.message == "caught" and world.catches == 1
    assert result.feedback.distance_error_m < 1e-6 and result.feedback.angular_error_deg < 1e-4
    # Touching the same throw again is not a second catch.
    again = world.move_j_pose(Pose(option.pose.position + [0.0, 0.0, 0.001], option.pose.orientation))
    assert again.success and again.caught and world.catches == 1


def test_evaluate_pose_is_the_staff_rule_counting_each_throw_once(make_world):
    world = make_world(seed=5)
    option = world.reach.options(world.throw, world.joints, first_only=True)[0]
    first, joints, moves = world.throws, world.joints.copy(), world.moves
    far = world.evaluate_pose([0.0, 0.0, 3.0], [0.0, 0.0, 0.0, 1.0])
    assert not far.caught and world.throws == first and world.moves == moves
    np.testing.assert_array_equal(world.joints, joints)          # the pose asked about, not the arm's
    assert world.move_joints(option.joints).caught and world.catches == 1
    again = world.evaluate_pose(option.pose.position, option.pose.orientation)
    assert again.caught and world.catches == 1 and world.throws == first + 1   # re-thrown at once, not recounted
    with pytest.raises(MoveRefused):
        world.evaluate_pose([np.nan, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])


def test_with_catches_on_move_off_only_evaluate_pose_catches(make_world):
    world = make_world(seed=5, catch=CatchConfig(on_move=False))
    option = world.reach.options(world.throw, world.joints, first_only=True)[0]
    first = world.throws
    result = world.move_joints(option.joints)
    assert result.caught and world.catches == 0 and world.throws == first   # reported, not counted
    assert world.evaluate_pose(result.pose.position, result.pose.orientation).caught
    assert world.catches == 1 and world.throws == first + 1


# Quaternions far from unit length are normalised without overflow or underflow, or
# refused; limits hold exactly.
def _expected_turn(quaternion) -> Rotation:
    """The rotation asked for, normalised by hand (exact for these: equal components or one)."""
    q = np.asarray(quaternion, dtype=float)
    return Rotation.from_quat(np.sign(q) * (np.abs(q) == np.max(np.abs(q))))


@pytest.mark.parametrize("quaternion", [(1e200, 1e200, 0.0, 0.0), (1e154, 0.0, 1e154, 0.0),
                                        (1e-300, 1e-300, 0.0, 0.0), (0.0, 1e-300, 0.0, 0.0)])
def test_huge_and_tiny_quaternions_move_to_the_orientation_asked_for(world, quaternion):
    target = Pose(np.array([0.0, 0.6, 0.7]), np.array(quaternion))
    result = world.move_j_pose(target)
    assert result.success, result.message
    got = Rotation.from_quat(world.pose.orientation)
    assert (got.inv() * _expected_turn(quaternion)).magnitude() < 1e-9
    np.testing.assert_allclose(world.pose.position, target.position, atol=1e-9)


@pytest.mark.parametrize("quaternion", [(0.0, 0.0, 0.0, 0.0), (1e-310, 0.0, 0.0, 0.0), (0.0, -5e-324, 0.0, 0.0)])
def test_zero_and_subnormal_quaternions_are_refused_with_a_reason(world, quaternion):
    before = world.joints.copy()
    result = world.move_j_pose(Pose(np.array([0.0, 0.6, 0.7]), np.array(quaternion)))
    assert not result.success
    assert "quaternion" in result.message
    np.testing.assert_array_equal(world.joints, before)


def test_joint_targets_exactly_at_a_limit_are_accepted_and_one_ulp_past_refused(world):
    at_limit = world.joints.copy()
    at_limit[0] = 2 * np.pi
    assert world.move_joints(at_limit).success
    past = at_limit.copy()
    past[0] = np.nextafter(2 * np.pi, np.inf)
    result = world.move_joints(past)
    assert not result.success and "limits" in result.message
    np.testing.assert_array_equal(world.joints, at_limit)
    rounded_up = at_limit.copy()
    rounded_up[0] = 6.283185308179586          # 2 pi rounded up in decimal, 1e-9 past it
    assert not world.move_joints(rounded_up).success


def test_a_joint_move_ends_exactly_at_its_target_even_at_a_limit(world):
    # Found by tests/ros_fuzz_checks.py: /joint_states reported 2 pi + 8.9e-16 after a move to 2 pi.
    start = world.joints.copy()
    start[5] = -5.801668373657651   # from here, q0 + (2 pi - q0) rounds to 2 pi + 8.9e-16
    assert world.move_joints(start).success
    goal = start.copy()
    goal[5] = 2 * np.pi
    assert world.move_joints(goal).success
    np.testing.assert_array_equal(world.joints, goal)
    assert world.model.within_limits(world.joints)


def test_the_catchability_filter_judges_with_the_world_s_own_catch_rule(make_world, monkeypatch):
    """reach.is_catchable (the next throw's filter) measures options with the World's catch config, its
    thresholds and the distance-only mode set at run time, not CatchConfig's defaults."""
    world = make_world(catch=CatchConfig(distance_threshold_m=0.08, angle_threshold_deg=7.0))
    judged = []
    measure = type(world.profile).measure

    def spy(profile, throw, pose, catch):
        judged.append(catch)
        return measure(profile, throw, pose, catch)

    monkeypatch.setattr(type(world.profile), "measure", spy)     # profiles are frozen: spied on by class
    assert world.reach.is_catchable(world.throw)
    assert judged and all(c == world.config.catch for c in judged)
    world.judge_distance_only(True)
    judged.clear()
    assert world.reach.is_catchable(world.throw)
    assert judged and all(c.distance_only and c.distance_threshold_m == 0.08 for c in judged)
