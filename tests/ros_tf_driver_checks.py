#!/usr/bin/env python3
"""rostest: /tf and /joint_states as the UR driver publishes them, on coursework.launch.

The driver publishes base -> tool0_controller (the controller's TCP) as its own one-transform
tf2_msgs/TFMessage at 125 Hz; course code reads /tf with ``rospy.wait_for_message`` and takes
``transforms[-1]``. robot_state_publisher's messages (one per /joint_states) end with wrist_3_link, so about
half of all /tf messages are the driver's: such a reader gets tool0_controller in at least
MIN_RAW_SHARE of its reads (and loops until it does, as the course's did), equal to tf's base -> tool0.
"""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from ur10_catch.robot.transforms import quat_to_matrix

MIN_RAW_SHARE = 0.3     # of raw wait_for_message('/tf') reads whose transforms[-1] is tool0_controller
RAW_READS = 60
TOLERANCE_M = 1e-6
NEAR_Q = [-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.2]
URDF_ORDER = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
              "wrist_3_joint"]
DRIVER_ORDER = ["elbow_joint", "shoulder_lift_joint", "shoulder_pan_joint", "wrist_1_joint", "wrist_2_joint",
                "wrist_3_joint"]   # the UR driver's /joint_states (coursework.launch: joint_order driver)
# ur_description: wrist_3_link -> flange rpy (0, -pi/2, -pi/2); tool0 has wrist_3_link's orientation
FLANGE_IN_TOOL0 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])


def xyz(t):
    return np.array([t.translation.x, t.translation.y, t.translation.z])


def rotation(t):
    r = t.rotation
    return quat_to_matrix([r.x, r.y, r.z, r.w])


class DriverTf(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("tf_driver_checks")
        cls.buffer = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        script = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
        while script.get_num_connections() == 0 and not rospy.is_shutdown():
            rospy.sleep(0.05)
        script.publish(String(f"movej({NEAR_Q}, a=1.0, v=1.0)"))   # away from the start, then at rest
        rospy.sleep(1.0)

    def tool0(self):
        return self.buffer.lookup_transform("base", "tool0", rospy.Time(0), rospy.Duration(5.0)).transform

    def test_raw_readers_taking_the_last_transform_get_tool0_controller(self):
        tool0, hits = xyz(self.tool0()), 0
        for _ in range(RAW_READS):
            last = rospy.wait_for_message("/tf", TFMessage, timeout=5.0).transforms[-1]
            if last.child_frame_id == "tool0_controller":
                hits += 1
                self.assertEqual(last.header.frame_id, "base")
                np.testing.assert_allclose(xyz(last.transform), tool0, atol=TOLERANCE_M)
        rospy.loginfo("raw /tf reads: %d of %d ended with tool0_controller", hits, RAW_READS)
        self.assertGreaterEqual(hits / RAW_READS, MIN_RAW_SHARE)

    def test_tool0_controller_is_its_own_message_at_125_hz(self):
        seen = []
        subscriber = rospy.Subscriber("/tf", TFMessage, seen.append, queue_size=1000)
        start = time.monotonic()
        rospy.sleep(2.0)
        subscriber.unregister()
        elapsed = time.monotonic() - start
        ours = [m for m in seen if any(t.child_frame_id == "tool0_controller" for t in m.transforms)]
        self.assertTrue(all(len(m.transforms) == 1 for m in ours))
        rate = len(ours) / elapsed
        share = sum(m.transforms[-1].child_frame_id == "tool0_controller" for m in seen) / len(seen)
        rospy.loginfo("tool0_controller at %.1f Hz, %.0f%% of /tf messages", rate, 100 * share)
        self.assertGreater(rate, 100.0)
        self.assertLess(rate, 150.0)
        tool0 = self.tool0()
        np.testing.assert_allclose(xyz(ours[-1].transforms[0].transform), xyz(tool0), atol=TOLERANCE_M)
        np.testing.assert_allclose(rotation(ours[-1].transforms[0].transform), rotation(tool0), atol=1e-6)

    def test_joint_states_are_in_the_drivers_order(self):
        msg = rospy.wait_for_message("joint_states", JointState, timeout=5.0)
        self.assertEqual(list(msg.name), DRIVER_ORDER)
        by_name = dict(zip(msg.name, msg.position))
        np.testing.assert_allclose([by_name[n] for n in URDF_ORDER], NEAR_Q, atol=1e-12)

    def test_tf_has_tool0_controller_and_flange_as_ur_description(self):
        tool0 = self.tool0()
        controller = self.buffer.lookup_transform("base", "tool0_controller", rospy.Time(0), rospy.Duration(5.0))
        np.testing.assert_allclose(xyz(controller.transform), xyz(tool0), atol=TOLERANCE_M)
        flange = self.buffer.lookup_transform("base", "flange", rospy.Time(0), rospy.Duration(5.0)).transform
        np.testing.assert_allclose(xyz(flange), xyz(tool0), atol=TOLERANCE_M)
        np.testing.assert_allclose(rotation(flange), rotation(tool0) @ FLANGE_IN_TOOL0, atol=1e-9)


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "tf_driver", DriverTf)
