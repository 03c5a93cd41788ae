"""URScript-style timing (a, v, t) of one move: its durations, its limits, and refusals of bad values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ur10_catch.config import MotionConfig
from ur10_catch.exceptions import MoveRefused
from ur10_catch.robot import kinematics
from ur10_catch.robot.motion import MoveTiming, joint_limit_time, plan_joint_move, plan_linear_move, trapezoid_time
from ur10_catch.robot.transforms import Pose

UR10 = kinematics.UR10
START = np.array([-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.0])
GOAL = START + np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.3])    # wrist 2 leads by 1 rad


def test_no_timing_is_the_default_plan():
    default = plan_joint_move(START, GOAL, MotionConfig(), UR10, 0.5)
    empty = plan_joint_move(START, GOAL, MotionConfig(), UR10, 0.5, MoveTiming())
    assert default.duration_s == empty.duration_s
    np.testing.assert_array_equal(default.path, empty.path)


def test_joint_speed_and_accel_replace_the_scaled_defaults():
    plan = plan_joint_move(START, GOAL, MotionConfig(), UR10, 2.0, MoveTiming(speed=0.4, accel=0.8))
    assert plan.duration_s == pytest.approx(trapezoid_time(1.0, 0.4, 0.8), rel=1e-12)
    only_speed = plan_joint_move(START, GOAL, MotionConfig(), UR10, 0.0, MoveTiming(speed=0.4))
    assert only_speed.duration_s == pytest.approx(trapezoid_time(1.0, 0.4, 1.4), rel=1e-12)


def test_joint_speed_is_capped_at_the_velocity_limits():
    plan = plan_joint_move(START, GOAL, MotionConfig(), UR10, 0.0, MoveTiming(speed=100.0, accel=1e6))
    assert plan.duration_s == pytest.approx(trapezoid_time(1.0, UR10.max_velocity[4], 1e6), rel=1e-12)


@pytest.mark.parametrize("duration_s", [0.5, 3.0, 12.0])
def test_duration_sets_the_time_of_a_feasible_move(duration_s):
    plan = plan_joint_move(START, GOAL, MotionConfig(), UR10, 0.0, MoveTiming(speed=0.1, duration_s=duration_s))
    assert plan.duration_s == duration_s


def test_duration_is_never_shorter_than_the_joint_limits_allow():
    plan = plan_joint_move(START, GOAL, MotionConfig(), UR10, 0.0, MoveTiming(duration_s=1e-3))
    assert plan.duration_s == pytest.approx(1.0 / UR10.max_velocity[4], rel=1e-12)


def test_linear_speed_and_duration():
    start = Pose.from_matrix(kinematics.forward(START, UR10))
    target = Pose(start.position + np.array([0.0, 0.0, -0.2]), start.orientation)
    slow = plan_linear_move(START, start, target, MotionConfig(), UR10, 0.0, MoveTiming(speed=0.05, accel=0.5))
    assert slow.duration_s == pytest.approx(trapezoid_time(0.2, 0.05, 0.5), rel=1e-9)
    timed = plan_linear_move(START, start, target, MotionConfig(), UR10, 0.0, MoveTiming(duration_s=7.0))
    assert timed.duration_s == 7.0
    rushed = plan_linear_move(START, start, target, MotionConfig(), UR10, 0.0, MoveTiming(duration_s=1e-6))
    fastest = joint_limit_time(rushed.path, UR10)
    assert fastest > 1e-3
    assert rushed.duration_s == pytest.approx(fastest, rel=1e-12)


@pytest.mark.parametrize("timing", [
    MoveTiming(speed=0.0), MoveTiming(speed=-1.0), MoveTiming(accel=math.nan), MoveTiming(accel=0.0),
    MoveTiming(duration_s=-2.0), MoveTiming(duration_s=math.inf), MoveTiming(speed=math.inf),
])
def test_bad_timing_is_refused(timing):
    with pytest.raises(MoveRefused, match="finite and positive"):
        plan_joint_move(START, GOAL, MotionConfig(), UR10, 0.0, timing)


@pytest.mark.parametrize("move", ["move_joints", "move_j_pose", "move_l"])
def test_a_world_refuses_bad_timing_and_stays_as_it_was(world, move):
    joints, clock = world.joints.copy(), world.sim_time_s
    goal = world.pose if move != "move_joints" else world.joints + 0.1
    if move != "move_joints":
        goal = Pose(goal.position + np.array([0.0, 0.0, -0.05]), goal.orientation)
    result = getattr(world, move)(goal, timing=MoveTiming(speed=-1.0))
    assert not result.success and "speed must be finite and positive" in result.message
    np.testing.assert_array_equal(world.joints, joints)
    assert world.sim_time_s == clock and world.refused == 1


@pytest.mark.parametrize("move", ["move_joints", "move_j_pose", "move_l"])
def test_a_world_move_takes_the_timings_duration(world, move):
    goal = world.joints + 0.1 if move == "move_joints" else Pose(
        world.pose.position + np.array([0.0, 0.0, -0.05]), world.pose.orientation)
    result = getattr(world, move)(goal, timing=MoveTiming(duration_s=2.5))
    assert result.success and result.duration_s == 2.5 and world.sim_time_s == 2.5
