"""Move timing (URScript's trapezoids, speed_scale, joint velocity limits) and move_l's straight line."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ur10_catch.config import MotionConfig
from ur10_catch.exceptions import MoveRefused
from ur10_catch.robot import kinematics
from ur10_catch.robot.motion import (
    check_speed_scale,
    joint_limit_time,
    plan_joint_move,
    plan_linear_move,
    trapezoid_time,
)
from ur10_catch.robot.transforms import Pose

UR10 = kinematics.UR10
# URScript's movej defaults (rad/s, rad/s^2).
MOVEJ_SPEED, MOVEJ_ACCEL = 1.05, 1.4
START = np.array([-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.0])


def profile_peak(distance: float, duration: float, accel: float) -> float:
    """The peak speed of the rest-to-rest trapezoid (accel ``accel``) that covers ``distance`` in ``duration``."""
    disc = accel * accel * duration * duration - 4.0 * accel * distance
    assert disc >= -1e-9, "the duration is too short for this acceleration"
    return (accel * duration - math.sqrt(max(disc, 0.0))) / 2.0


@pytest.mark.parametrize("distance, speed, accel, expected", [
    (2.0, 1.05, 1.4, 2.0 / 1.05 + 1.05 / 1.4),    # long: accelerate, cruise, brake
    (0.1, 1.05, 1.4, 2.0 * math.sqrt(0.1 / 1.4)),  # short: a triangle that never reaches the speed
    (0.7875, 1.05, 1.4, 1.5),                      # exactly v^2 / a: the two cases meet at 2 v / a
    (0.3, 0.25, 1.2, 0.3 / 0.25 + 0.25 / 1.2),    # movel defaults
    (0.0, 1.05, 1.4, 0.0),
])
def test_trapezoid_time(distance, speed, accel, expected):
    assert trapezoid_time(distance, speed, accel) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("distance", [1e-4, 0.01, 0.3, 0.78, 0.8, 2.0, 7.0])
def test_trapezoid_time_is_the_fastest_profile_within_speed_and_accel(distance):
    # The profile with that duration at full accel covers the distance without passing the speed, and
    # either reaches the speed (long moves) or is a triangle (short ones): no faster profile exists.
    speed, accel = 1.05, 1.4
    T = trapezoid_time(distance, speed, accel)
    peak = profile_peak(distance, T, accel)
    assert peak <= speed + 1e-9
    # (the triangle's peak comes through a square root of a near-zero discriminant: a looser tolerance)
    assert peak == pytest.approx(speed, rel=1e-9) or peak == pytest.approx(accel * T / 2.0, rel=1e-6)


def test_joint_move_uses_movej_defaults():
    q1 = START + np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.3])   # wrist 2 leads by 1 rad
    plan = plan_joint_move(START, q1, MotionConfig(), UR10)
    assert plan.duration_s == pytest.approx(1.0 / MOVEJ_SPEED + MOVEJ_SPEED / MOVEJ_ACCEL, rel=1e-9)
    short = plan_joint_move(START, START + np.array([0, 0, 0.1, 0, 0, 0]), MotionConfig(), UR10)
    assert short.duration_s == pytest.approx(2.0 * math.sqrt(0.1 / MOVEJ_ACCEL), rel=1e-9)


@pytest.mark.parametrize("scale", [0.25, 0.5, 2.0])
def test_joint_move_speed_scale_scales_speed_and_acceleration(scale):
    q1 = START + np.array([0.0, 0.0, 0.0, 0.9, 0.0, 0.0])
    plan = plan_joint_move(START, q1, MotionConfig(), UR10, speed_scale=scale)
    assert plan.duration_s == pytest.approx(trapezoid_time(0.9, MOVEJ_SPEED * scale, MOVEJ_ACCEL * scale))


def test_speed_scale_zero_means_the_default():
    q1 = START + np.array([0.4, -0.2, 0.3, 0.0, 0.0, 0.0])
    default = plan_joint_move(START, q1, MotionConfig(), UR10, speed_scale=0.0)
    one = plan_joint_move(START, q1, MotionConfig(), UR10, speed_scale=1.0)
    assert default.duration_s == one.duration_s > 0.0
    assert check_speed_scale(0.0, MotionConfig()) == 1.0


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -0.5, -1e-12, 1e-300, 0.009, 10.5, 1e6])
def test_bad_speed_scale_is_refused(bad):
    with pytest.raises(MoveRefused, match="speed_scale"):
        plan_joint_move(START, START + 0.1, MotionConfig(), UR10, speed_scale=bad)
    with pytest.raises(MoveRefused, match="speed_scale"):
        pose = Pose.from_matrix(kinematics.forward(START))
        plan_linear_move(START, pose, pose, MotionConfig(), UR10, speed_scale=bad)


@pytest.mark.parametrize("scale", [1.0, 2.0, 3.0, 10.0])
def test_base_dominated_move_never_exceeds_the_joint_velocity_limits(scale):
    # Shoulder pan leads (limit 120 deg/s); above speed_scale 2 URScript's scaled speed would pass it.
    delta = np.array([3.0, 0.5, 0.2, 0.1, 0.0, 0.4])
    plan = plan_joint_move(START, START + delta, MotionConfig(), UR10, speed_scale=scale)
    lead_peak = profile_peak(3.0, plan.duration_s, MOVEJ_ACCEL * scale)
    joint_peaks = lead_peak * np.abs(delta) / 3.0   # joint moves are synchronous: every joint scales with the lead
    assert np.all(joint_peaks <= np.array(UR10.max_velocity) + 1e-6), joint_peaks
    assert plan.duration_s >= trapezoid_time(3.0, MOVEJ_SPEED * scale, MOVEJ_ACCEL * scale) - 1e-12


def test_joint_limit_time_adds_up_each_segments_slowest_joint():
    # An L-shaped path: shoulder pan 1 rad, then wrist 1 by 2 rad; one joint at a time, the times add.
    path = np.array([START, START + [1.0, 0, 0, 0, 0, 0], START + [1.0, 0, 0, 2.0, 0, 0]])
    assert joint_limit_time(path, UR10) == pytest.approx(1.0 / np.radians(120.0) + 2.0 / np.radians(180.0),
                                                         rel=1e-4)
    assert joint_limit_time(path[:1], UR10) == 0.0


def test_move_l_duration_respects_the_joint_velocity_limits_per_segment():
    start = Pose.from_matrix(kinematics.forward(START))
    target = Pose(start.position + np.array([0.5, -0.3, 0.2]), start.orientation)
    for scale in (1.0, 4.0, 10.0):   # at the top of speed_scale_range the joints may set the pace
        plan = plan_linear_move(START, start, target, MotionConfig(), UR10, speed_scale=scale)
        steps = np.abs(np.diff(plan.path, axis=0)) / np.array(UR10.max_velocity)
        assert plan.duration_s >= np.sum(np.max(steps, axis=1)) - 1e-12


def test_joint_path_is_sampled_finely_for_the_collision_check():
    q1 = START + np.array([1.0, -0.4, 0.0, 0.0, 0.0, 0.0])
    path = plan_joint_move(START, q1, MotionConfig(), UR10).path
    np.testing.assert_array_equal(path[0], START)
    np.testing.assert_allclose(path[-1], q1)
    assert np.max(np.abs(np.diff(path, axis=0))) <= MotionConfig().check_step_rad + 1e-12


def distance_to_segment(p, a, b) -> float:
    s = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + s * (b - a))))


@pytest.mark.parametrize("offset", [(0.2, 0.1, -0.1), (-0.3, 0.0, 0.2), (0.0, -0.25, 0.05)])
def test_move_l_follows_a_straight_line(offset):
    start = Pose.from_matrix(kinematics.forward(START))
    target = Pose(start.position + np.array(offset), start.orientation)
    plan = plan_linear_move(START, start, target, MotionConfig(), UR10)
    assert len(plan.path) > 10
    for q in plan.path:
        p = kinematics.forward(q)[:3, 3]
        assert distance_to_segment(p, start.position, target.position) < 1e-3
    np.testing.assert_allclose(kinematics.forward(plan.path[-1]), target.matrix(), atol=1e-9)
    length = np.linalg.norm(offset)
    assert plan.duration_s == pytest.approx(trapezoid_time(length, 0.25, 1.2), rel=1e-9)


def test_move_l_through_a_wrist_flip_is_refused():
    # Wrist 2 from +0.3 to -0.3 rad with the rest fixed: halfway the wrist is singular (wrist 1 and 3 align).
    qa, qb = START.copy(), START.copy()
    qa[4], qb[4] = 0.3, -0.3
    start, target = Pose.from_matrix(kinematics.forward(qa)), Pose.from_matrix(kinematics.forward(qb))
    with pytest.raises(MoveRefused, match="wrist flip"):
        plan_linear_move(qa, start, target, MotionConfig(), UR10)
    # The joint move between the same two configurations is fine.
    assert plan_joint_move(qa, qb, MotionConfig(), UR10).duration_s > 0.0


@pytest.mark.parametrize("target_position, reason", [
    ((3.0, 0.5, 0.5), "beyond the arm's length"), ((0.0, 0.5, 2.5), "beyond the arm's length"),
    ((1e12, 0.0, 0.5), "beyond the arm's length"),      # refused at once, not after 1e14 IK samples
    ((0.0, 0.6, 1.45), "leaves the workspace"),         # within the links' length, past the real reach
])
def test_move_l_out_of_the_workspace_is_refused(target_position, reason):
    start = Pose.from_matrix(kinematics.forward(START))
    with pytest.raises(MoveRefused, match=reason):
        plan_linear_move(START, start, Pose(np.array(target_position), start.orientation), MotionConfig(), UR10)


def test_joint_target_outside_the_limits_is_refused():
    with pytest.raises(MoveRefused, match="joint limits"):
        plan_joint_move(START, START + np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0]), MotionConfig(), UR10)


def test_move_l_path_is_checked_at_the_joint_step_of_joint_moves():
    """Between its 1 cm IK samples a line's joints may change a lot near singular poses; the checked
    path is densified so no joint changes more than MotionConfig.check_step_rad between checks."""
    config = MotionConfig()
    q0 = np.array([-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0])
    start = Pose.from_matrix(kinematics.forward(q0))
    target = Pose(np.array([0.1, 0.2, 0.6]), start.orientation)  # passes near the base axis: fast pan
    plan = plan_linear_move(q0, start, target, config, kinematics.UR10)
    assert np.max(np.abs(np.diff(plan.path, axis=0))) <= config.check_step_rad + 1e-12
