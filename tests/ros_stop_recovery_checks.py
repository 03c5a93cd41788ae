#!/usr/bin/env python3
"""rostest: examples/protective_stop_recovery.py, a course-style program, meets a protective stop under
robot:=real and recovers through the dashboard: refused unlocks in the stop's first 5 s, then an accepted
one, play, and a move that runs. Run unchanged with /usr/bin/python3 and judged from its exit status and
output."""

import os
import subprocess
import unittest

import rospy
import rostest
from ur_dashboard_msgs.msg import SafetyMode

EXAMPLE = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "examples", "protective_stop_recovery.py")


class StopRecovery(unittest.TestCase):
    def test_the_example_recovers_from_its_protective_stop(self):
        rospy.init_node("stop_recovery_checks")
        run = subprocess.run(["/usr/bin/python3", EXAMPLE], capture_output=True, text=True, timeout=100)
        out = run.stdout + run.stderr
        self.assertEqual(run.returncode, 0, out[-3000:])
        self.assertIn("PROTECTIVE STOP: Safetymode: PROTECTIVE_STOP", out)
        self.assertIn("unlock_protective_stop: Cannot unlock protective stop until 5s after occurrence", out)
        self.assertIn("unlock_protective_stop: Protective stop releasing", out)
        self.assertIn("play: Starting program", out)
        self.assertIn("moved again after the stop", out)
        mode = rospy.wait_for_message("/ur_hardware_interface/safety_mode", SafetyMode, timeout=10).mode
        self.assertEqual(mode, SafetyMode.NORMAL)


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "ros_stop_recovery_checks", StopRecovery)
