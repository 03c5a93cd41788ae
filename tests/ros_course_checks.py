#!/usr/bin/env python3
"""rostest: a controller written the course's way runs unchanged on coursework.launch.

It does only what a student's controller did: publish URScript programs on
/ur_hardware_interface/script_command, read tool0 from tf with a fresh tf2_ros listener per read, poll
until the pose matches the target to 3 decimals, and call ball_traj with that pose. The throw is revealed
(/debug/throw) so that the test knows where a catch is; the errors must shrink on the way there.
"""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Pose, PoseStamped
from robot_control_simulation.srv import ball_traj
from std_msgs.msg import Float64MultiArray, String, UInt32

from ur10_catch.game.profiles import COURSEWORK
from ur10_catch.game.reach import Reach
from ur10_catch.game.throws import Throw
from ur10_catch.robot.bullet import BulletScene
from ur10_catch.robot.transforms import quat_to_rotvec

HOME_3 = [1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]   # the report's home 3 (rad)
TIMEOUT_S = 20.0


def tool_pose() -> Pose:
    """tool0 in base, as students read it: a new buffer and listener every time."""
    buffer = tf2_ros.Buffer()
    tf2_ros.TransformListener(buffer)
    t = buffer.lookup_transform("base", "tool0", rospy.Time(0), rospy.Duration(5.0)).transform
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = t.translation.x, t.translation.y, t.translation.z
    pose.orientation = t.rotation
    return pose


def matches(pose: Pose, xyz) -> bool:
    """The course's completion test: the position equal to the target's to 3 decimals."""
    p = pose.position
    return all(round(a, 3) == round(b, 3) for a, b in zip((p.x, p.y, p.z), xyz))


class CourseController(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("course_controller")
        cls.script = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
        rospy.wait_for_service("ball_traj", timeout=TIMEOUT_S)
        cls.ball_traj = rospy.ServiceProxy("ball_traj", ball_traj)
        deadline = time.monotonic() + TIMEOUT_S
        while cls.script.get_num_connections() == 0 and time.monotonic() < deadline:
            rospy.sleep(0.05)

    def send(self, program: str) -> None:
        self.script.publish(String(program))

    def wait_until_at(self, xyz) -> Pose:
        deadline = time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            pose = tool_pose()
            if matches(pose, xyz):
                return pose
            rospy.sleep(0.05)
        self.fail(f"tool0 never reached {xyz}")

    def test_a_fresh_listener_finds_base_to_tool0_and_it_is_the_ee_pose(self):
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        start = time.monotonic()
        t = buffer.lookup_transform("base", "tool0", rospy.Time(0), rospy.Duration(5.0)).transform
        rospy.loginfo("a fresh tf listener found base -> tool0 in %.3f s", time.monotonic() - start)
        pose = rospy.wait_for_message("ee_pose", PoseStamped, timeout=TIMEOUT_S)
        self.assertEqual(pose.header.frame_id, "base")
        p = pose.pose.position
        np.testing.assert_allclose([t.translation.x, t.translation.y, t.translation.z], [p.x, p.y, p.z], atol=1e-6)

    def test_course_controller_moves_sees_the_errors_shrink_and_catches(self):
        throw_id = rospy.wait_for_message("throw_id", UInt32, timeout=TIMEOUT_S).data
        revealed = rospy.wait_for_message("debug/throw", Float64MultiArray, timeout=TIMEOUT_S).data
        throw = Throw.from_array(revealed)
        joints = ", ".join(map(str, HOME_3))
        self.send(f"def myProg():\n\tmovej([{joints}], a=1.0, v=1.0, t=0, r=0)\nend")
        scene = BulletScene()
        try:
            option = Reach(scene, profile=COURSEWORK).options(throw, q_ref=HOME_3, first_only=True)[0]
        finally:
            scene.close()
        target = option.pose
        home = self.wait_until_at(self._fk_position(HOME_3))
        errors = [self.ball_traj(home).ee_trans_error]
        # Halfway, then onto the flight: each a pose program, as the course wrote them.
        for s in (0.5, 1.0):
            xyz = (1 - s) * np.array([home.position.x, home.position.y, home.position.z]) + s * target.position
            rx, ry, rz = quat_to_rotvec(target.orientation)
            pose6 = ", ".join(f"{float(v):.6f}" for v in (*xyz, rx, ry, rz))
            self.send(f"movej(p[{pose6}], a=1.0, v=1.0, t=0, r=0)")
            pose = self.wait_until_at(np.round(xyz, 6))
            rospy.sleep(1.5 * s)    # longer than catch_pause: with the staff's rule the throw waits for ball_traj
            response = self.ball_traj(pose)
            errors.append(response.ee_trans_error)
        self.assertLess(errors[1], errors[0])
        self.assertLess(errors[2], 0.05)
        self.assertTrue(response.ball_caught, f"not caught at the revealed catch pose: {response}")
        # The staff rule: a catch draws a new throw at once.
        new_id = rospy.wait_for_message("throw_id", UInt32, timeout=TIMEOUT_S).data
        self.assertGreater(new_id, throw_id)

    def test_the_course_tool_rotation_program_turns_the_tool(self):
        before = tool_pose()
        self.send("def rot():\n  global pose_wrt_tool = p[0, 0, 0, 0.1, 0, 0]\n"
                  "  global pose_wrt_base = pose_trans(get_forward_kin(), pose_wrt_tool)\n"
                  "  movel(pose_wrt_base, a=1.0, v=1.0)\nend")
        deadline = time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            after = tool_pose()
            q0 = np.array([before.orientation.x, before.orientation.y, before.orientation.z, before.orientation.w])
            q1 = np.array([after.orientation.x, after.orientation.y, after.orientation.z, after.orientation.w])
            angle = 2 * np.arccos(min(1.0, abs(float(q0 @ q1))))
            if abs(angle - 0.1) < 1e-3:
                return
            rospy.sleep(0.05)
        self.fail(f"the tool did not turn 0.1 rad (last: {angle:.4f} rad)")

    def test_bad_ball_traj_requests_get_nan_and_no_catch(self):
        bad = Pose()
        bad.position.x = float("nan")
        bad.orientation.w = 1.0
        response = self.ball_traj(bad)
        self.assertTrue(np.isnan(response.ee_trans_error) and np.isnan(response.ee_rot_error))
        self.assertFalse(response.ball_caught)
        zero = Pose()   # zero quaternion
        self.assertFalse(self.ball_traj(zero).ball_caught)

    @staticmethod
    def _fk_position(q):
        from ur10_catch.robot import kinematics
        return kinematics.forward(q)[:3, 3]


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "course_controller", CourseController)
