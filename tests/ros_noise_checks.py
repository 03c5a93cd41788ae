#!/usr/bin/env python3
"""rostest checks of throw_sim with ~distance_noise and ~angle_noise set: every reading told (move responses,
the topics, /feedback, ball_traj) is the true error plus noise, and a catch pose still catches."""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Pose as PoseMsg
from robot_control_simulation.srv import ball_traj
from ros_sim_checks import TIMEOUT_S, Topics
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Float64MultiArray, UInt32
from ur10_catch.msg import Feedback
from ur10_catch.srv import MoveJoints, MovePose

from ur10_catch.game.reach import Reach
from ur10_catch.game.throws import Throw
from ur10_catch.robot.bullet import BulletScene
from ur10_catch.ros import conversions, params

SIM = "/throw_sim/"


def target(x: float, y: float, z: float) -> PoseMsg:
    """tool0 at (x, y, z) m in base, the hand pointing down."""
    pose = PoseMsg()
    pose.position.x, pose.position.y, pose.position.z = x, y, z
    pose.orientation.x, pose.orientation.w = 1.0, 0.0
    return pose


class SimNoise(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("noise_checks")
        for name in ("move_j_pose", "move_joints", "ball_traj"):
            rospy.wait_for_service(name, timeout=TIMEOUT_S)
        cls.move_j_pose = rospy.ServiceProxy("move_j_pose", MovePose)
        cls.move_joints = rospy.ServiceProxy("move_joints", MoveJoints)
        cls.ball_traj = rospy.ServiceProxy("ball_traj", ball_traj)
        cls.topics = Topics({"distance_error": Float64, "angular_error": Float64, "feedback": Feedback,
                             "joint_states": JointState, "throw_id": UInt32, "debug/throw": Float64MultiArray})
        cls.profile, cls.catch = params.profile(SIM), params.catch_config(SIM)

    def exact(self, pose_msg):
        """The true (distance m, angle deg) of the current throw at ``pose_msg``, from the revealed throw."""
        throw = Throw.from_array(self.topics.latest("debug/throw").data)
        f = self.profile.measure(throw, conversions.pose_from_msg(pose_msg), self.catch)
        return np.array([f.distance_error_m, f.angular_error_deg])

    def test_the_noise_params_are_read_back_as_set(self):
        noise = params.noise_config(SIM)
        self.assertEqual((noise.distance_m, noise.angle_deg), (0.01, 1.0))

    def test_readings_told_are_noisy_and_the_topics_carry_the_same_reading(self):
        mark = self.topics.mark()
        response = self.move_j_pose(target(0.1, 0.6, 0.9), 0.0)
        self.assertTrue(response.success, response.message)
        told = np.array([response.distance_error, response.angular_error])
        truth = self.exact(response.pose)
        self.assertTrue(np.all(told != truth), f"told {told}, true {truth}")
        self.assertLess(abs(told[0] - truth[0]), 0.06)           # 6 standard deviations
        self.assertLess(abs(told[1] - truth[1]), 6.0)
        # The move's /feedback (its tool pose): a new throw's may land after the mark too, in another message.
        at = response.pose.position
        feedback = self.topics.next("feedback", lambda m: np.allclose(
            [m.tool_pose.position.x, m.tool_pose.position.y, m.tool_pose.position.z], [at.x, at.y, at.z],
            atol=1e-9), since=mark)
        self.assertEqual((feedback.distance_error, feedback.angular_error), tuple(told))
        self.topics.next("distance_error", lambda m: m.data == told[0], since=mark)
        asked = self.ball_traj(response.pose)                     # another reading of the same pose: other noise
        self.assertNotEqual(asked.ee_trans_error, np.float32(told[0]))

    def test_a_catch_pose_catches_whatever_the_readings_say(self):
        throw_id = self.topics.latest("throw_id").data
        throw = Throw.from_array(self.topics.latest("debug/throw").data)
        scene = BulletScene()
        options = Reach(scene, profile=self.profile).options(throw, q_ref=self.topics.next("joint_states").position)
        scene.close()
        self.assertTrue(options, "the simulation handed out a throw with no catch configuration")
        mark = self.topics.mark()
        response = next((r for r in (self.move_joints(list(o.joints), 0.0) for o in options) if r.success), None)
        self.assertIsNotNone(response, "no catch configuration could be reached")
        self.assertTrue(response.caught, f"told {response.distance_error} m, {response.angular_error} deg")
        self.assertEqual(self.topics.next("throw_id", lambda m: m.data > throw_id, since=mark).data, throw_id + 1)
        self.topics.next("debug/throw", lambda m: not np.allclose(m.data, throw.as_array()), since=mark)  # for the next


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "sim_noise", SimNoise)
