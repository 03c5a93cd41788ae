"""control_lib (the course's helper library, ours): the programs it builds compile under our URScript checker
and do what the course used them for; convert_to_euler is the UR rotation vector. The ROS parts (get_pose,
check_errors, tar_check) are checked against a running sim in tests/control_lib.test."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("geometry_msgs", reason="control_lib speaks ROS messages (make test-compat runs without ROS)")
from geometry_msgs.msg import Pose as PoseMsg

from ur10_catch.course.script_runner import WorldScriptTarget
from ur10_catch.course.urscript import compile_program, run
from ur10_catch.robot.transforms import Pose, quat_to_rotvec, rotvec_to_quat

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "compat" / "robot_control_simulation" / "src"))
from control_lib import UR_Controller  # noqa: E402

COURSE_Q = [1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]
NEAR_Q = [-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.2]


def pose_msg(position, rotvec) -> PoseMsg:
    msg = PoseMsg()
    msg.position.x, msg.position.y, msg.position.z = position
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = rotvec_to_quat(rotvec)
    return msg


@pytest.fixture
def ur():
    return UR_Controller()


def test_defaults_are_the_courses(ur):
    assert (ur.max_acc, ur.max_vel) == (1.0, 1.0)


@pytest.mark.parametrize("rotvec", [[0, 0, 0], [3.14159, 0, 0], [0.3, -1.2, 0.5], [0, 0, -2.5], [1e-13, 0, 0]])
def test_convert_to_euler_is_the_rotation_vector(ur, rotvec):
    q = rotvec_to_quat(rotvec)
    np.testing.assert_allclose(ur.convert_to_euler(pose_msg([0, 0, 0], rotvec).orientation), quat_to_rotvec(q),
                               atol=1e-9)
    np.testing.assert_allclose(ur.convert_to_euler(-q), quat_to_rotvec(q), atol=1e-9)   # -q: the same rotation


def test_convert_to_euler_refuses_a_zero_quaternion(ur):
    with pytest.raises(ValueError, match="not a rotation"):
        ur.convert_to_euler([0, 0, 0, 0])


def test_move_l_is_the_courses_text_and_reaches_the_pose(world, ur):
    target = pose_msg([-0.1, 0.6, 0.5], [3.14159, 0, 0])
    text = ur.generate_move_l(target)
    assert text.startswith("def myProg():\n\tmovel(p[-0.1,0.6,0.5,")
    assert text.endswith(", a=1.0, v=1.0, t=0, r=0)\nend")
    assert run(compile_program(text), WorldScriptTarget(world)).status == "finished"
    np.testing.assert_allclose(world.pose.position, [-0.1, 0.6, 0.5], atol=1e-6)


def test_move_j_joints_sequence_and_pose(world, ur):
    one = ur.generate_move_j(COURSE_Q)
    assert one == ("def myProg():\n\tmovej([1.5708,-1.5708,-2.61799,-0.802851,4.71239,-0.031], "
                   "a=1.0, v=1.0, t=0, r=0)\nend")
    both = ur.generate_move_j([NEAR_Q, COURSE_Q], sequence=True)
    assert both.count("movej(") == 2
    assert run(both, WorldScriptTarget(world)).moves == 2
    np.testing.assert_allclose(world.joints, COURSE_Q, atol=1e-12)
    goal = pose_msg([-0.1, 0.6, 0.5], [3.14159, 0, 0])
    by_pose = ur.generate_move_j(goal, pose_msg=True)
    assert "movej(p[" in by_pose
    assert run(by_pose, WorldScriptTarget(world)).status == "finished"
    np.testing.assert_allclose(world.pose.position, [-0.1, 0.6, 0.5], atol=1e-6)


def test_rotate_tool_turns_about_tool0s_own_axes(world, ur):
    run(ur.generate_move_j(NEAR_Q), WorldScriptTarget(world))
    before = world.pose
    text = ur.rotate_tool(0.0, 0.0, 0.4)
    assert "global pose_wrt_tool = p[0,0,0,0.0,0.0,0.4]" in text
    assert "pose_trans(get_forward_kin(), pose_wrt_tool)" in text
    assert run(text, WorldScriptTarget(world)).status == "finished"
    after = world.pose
    np.testing.assert_allclose(after.position, before.position, atol=1e-6)
    turn = before.matrix()[:3, :3].T @ after.matrix()[:3, :3]    # the turn in tool0's own frame
    np.testing.assert_allclose(turn, Pose(np.zeros(3), rotvec_to_quat([0, 0, 0.4])).matrix()[:3, :3], atol=1e-6)


def test_limits_follow_max_acc_and_max_vel(ur):
    ur.max_acc, ur.max_vel = 0.5, 0.25
    text = (ur.generate_move_j(COURSE_Q) + ur.rotate_tool(0.1, 0, 0)
            + ur.generate_move_l(pose_msg([0, 0.6, 0.5], [0, 0, 0])))
    assert text.count("a=0.5, v=0.25") == 3
