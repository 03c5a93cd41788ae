#!/usr/bin/env python3
"""rostest: a path through the floor, sent as the course sends moves (URScript) and through /move_joints.

~executed true (coursework.launch, URSim's motion rules): the arm goes there (/joint_states), a warning on
rosout says what a real UR10 would have hit, /throw_sim/would_have_hit counts it, and the program goes on.
~executed false (profile:=exact): refused, the program stopped at that move, the arm where it was, and
nothing counted. Either way, what URSim refuses too (a joint beyond +-2 pi) is refused.
"""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import time
import unittest

import numpy as np
import rospy
import rostest
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState
from std_msgs.msg import String, UInt32
from ur10_catch.srv import MoveJoints

from ur10_catch.ros import conversions

NEAR_Q = [-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.2]
FLOOR = [0.0, 0.6, 0.0, 0.0, 0.0, 0.0]           # upper arm lowered: the wrist in the floor
BACK = [0.0, 0.3, 0.0, 0.0, 0.0, 0.0]            # still in the floor: the service's own move
PAST_URSIM = [7.0, -1.5708, 1.6, -1.9, -1.5708, 0.2]
TIMEOUT_S = 10.0


class UrsimMotion(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("ursim_motion_checks")
        cls.executed = rospy.get_param("~executed")
        cls.logs = []
        rospy.Subscriber("/rosout", Log, cls.logs.append, queue_size=100)
        cls.script = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
        rospy.wait_for_service("move_joints", timeout=30)
        cls.move_joints = rospy.ServiceProxy("move_joints", MoveJoints)
        deadline = time.monotonic() + 30
        while cls.script.get_num_connections() == 0 and time.monotonic() < deadline:
            rospy.sleep(0.05)
        cls.move_joints(NEAR_Q, 0.0)

    def joints(self) -> np.ndarray:
        return conversions.joints_of(rospy.wait_for_message("joint_states", JointState, timeout=TIMEOUT_S))

    def wait_for_log(self, text: str) -> Log:
        deadline = time.monotonic() + TIMEOUT_S
        while time.monotonic() < deadline:
            found = [m for m in list(self.logs) if text in m.msg]
            if found:
                return found[-1]
            rospy.sleep(0.05)
        self.fail(f"no rosout line with {text!r}; got {[m.msg for m in self.logs][-10:]}")

    def counted(self) -> int:
        return rospy.wait_for_message("/throw_sim/would_have_hit", UInt32, timeout=TIMEOUT_S).data

    def test_a_urscript_path_through_the_floor(self):
        self.script.publish(String(f"def through_floor():\n\tmovej({FLOOR}, a=1.0, v=1.0)\n\t"
                                   f"textmsg(\"after the floor\")\nend"))
        if self.executed:
            warning = self.wait_for_log("executed as URSim does")
            self.assertEqual(warning.level, Log.WARN)
            self.assertIn("a real UR10 would have stopped: collision", warning.msg)
            self.assertIn("with floor", warning.msg)
            self.wait_for_log("after the floor")           # the program went on
            np.testing.assert_allclose(self.joints(), FLOOR, atol=1e-9)
            self.assertEqual(self.counted(), 1)
        else:
            stop = self.wait_for_log("through_floor' stopped at line 2")
            self.assertIn("movej refused: collision", stop.msg)
            np.testing.assert_allclose(self.joints(), NEAR_Q, atol=1e-9)
            self.assertEqual(self.counted(), 0)

    def test_b_the_service_path_through_the_floor(self):
        response = self.move_joints(BACK, 0.0)
        self.assertEqual(response.success, self.executed, response.message)
        if self.executed:
            self.assertTrue(response.message.startswith("moved; a real UR10 would have stopped: collision"))
            self.assertEqual(self.counted(), 2)
        else:
            self.assertIn("refused: collision", response.message)

    def test_c_what_ursim_refuses_stays_refused(self):
        response = self.move_joints(PAST_URSIM, 0.0)
        self.assertFalse(response.success)
        self.assertIn("outside the joint limits", response.message)


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "ursim_motion", UrsimMotion)
