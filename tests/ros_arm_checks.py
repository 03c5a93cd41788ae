#!/usr/bin/env python3
"""rostest checks of RosArm: the same strategy gives the same moves over ROS as in-process, and a
controller with no simulation to talk to exits non-zero with a clear message."""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import os
import subprocess
import unittest

import numpy as np
import rospy
import rostest

from ur10_catch.exceptions import SimulationUnavailable
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.runner import run_throw
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.robot import kinematics
from ur10_catch.ros import params
from ur10_catch.ros.arm_client import RosArm
from ur10_catch.strategies import make_strategy

SEED = 13  # as in arm.test


class RosArmChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("arm_checks")
        cls.ros_arm = RosArm(timeout_s=30.0)

    def test_1_greedy_moves_match_in_process_move_for_move(self):
        profile = params.profile("/throw_sim/")     # the simulation's, as the controller reads it
        in_process = InProcessArm(World(SimConfig(seed=SEED, profile=profile)))
        over_ros_log, in_process_log = [], []
        over_ros = run_throw(make_strategy("greedy", log=over_ros_log.append, profile=profile), self.ros_arm,
                             max_moves=40)
        local = run_throw(make_strategy("greedy", log=in_process_log.append, profile=profile), in_process,
                          max_moves=40)
        self.assertEqual(over_ros.moves, local.moves)
        np.testing.assert_allclose(np.array(over_ros.trace), np.array(local.trace), atol=1e-9)
        self.assertEqual(over_ros_log, in_process_log)

    def test_2_relative_helpers_and_new_throw(self):
        start = self.ros_arm.tool_pose()
        moved = self.ros_arm.move_relative("z", -0.05)
        self.assertTrue(moved.success, moved.message)
        np.testing.assert_allclose(moved.pose.position, start.position + [0, 0, -0.05], atol=1e-6)
        reached = kinematics.forward(self.ros_arm.joints())[:3, 3]   # /joint_states after the move
        np.testing.assert_allclose(reached, moved.pose.position, atol=1e-9)
        turned = self.ros_arm.rotate_relative("yaw", 0.1)
        self.assertTrue(turned.success, turned.message)
        np.testing.assert_allclose(turned.pose.position, moved.pose.position, atol=1e-6)
        before = self.ros_arm.errors()
        fresh = self.ros_arm.skip_throw()
        self.assertNotAlmostEqual(fresh.distance_error_m, before[0], places=6)
        self.assertEqual(self.ros_arm.errors(), (fresh.distance_error_m, fresh.angular_error_deg))

    def test_3_without_a_simulation_the_arm_and_the_controller_say_so(self):
        with self.assertRaisesRegex(SimulationUnavailable, "/nowhere/move_j_pose did not come up"):
            RosArm(timeout_s=1.0, namespace="/nowhere")
        env = dict(os.environ, ROS_NAMESPACE="/nowhere")
        run = subprocess.run(["rosrun", "ur10_catch", "catch_controller.py", "_wait_timeout:=2.0"],
                             env=env, capture_output=True, text=True, timeout=60)
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("did not come up", run.stdout + run.stderr)


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "ros_arm", RosArmChecks)
