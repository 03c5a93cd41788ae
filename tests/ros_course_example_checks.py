#!/usr/bin/env python3
"""rostest: examples/course_controller.py, run unchanged with /usr/bin/python3, catches two throws.

The example is what a former student would type (URScript, tf, ball_traj; no ur10_catch), so it is run
as it is, a separate process, and judged from outside: its exit status, its log (two
THE BALL HAS BEEN CAUGHT lines and the summary) and the simulation's /throw_id (a ball_traj catch draws
the next throw at once, so two catches raise it by two).
"""

import os
import re
import subprocess
import unittest

import rospy
import rostest
from std_msgs.msg import UInt32

EXAMPLE = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "examples", "course_controller.py")
RUN_TIMEOUT_S = 70.0
SUMMARY = re.compile(r"^caught (\d+) throws \((\d+) after a restart from another home\); "
                     r"moves per throw median (\d+), max (\d+); wall time per throw median [\d.]+ s$", re.M)


class CourseExample(unittest.TestCase):
    def test_the_example_catches_two_throws_and_exits_0(self):
        rospy.init_node("course_example_checks")
        first = rospy.wait_for_message("/throw_id", UInt32, timeout=30).data
        run = subprocess.run(["/usr/bin/python3", EXAMPLE, "--throws", "2"], capture_output=True, text=True,
                             timeout=RUN_TIMEOUT_S)
        tail = (run.stdout + run.stderr)[-3000:]
        self.assertEqual(run.returncode, 0, tail)
        self.assertEqual(run.stdout.count("THE BALL HAS BEEN CAUGHT"), 2, tail)
        match = SUMMARY.search(run.stdout)
        self.assertIsNotNone(match, tail)
        caught, _, median, most = (int(g) for g in match.groups())
        self.assertEqual(caught, 2, tail)
        self.assertGreater(median, 0)
        self.assertGreaterEqual(most, median)
        last = rospy.wait_for_message("/throw_id", UInt32, timeout=10).data
        self.assertEqual(last - first, 2, f"the simulation drew {last - first} new throws, not 2")


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "course_example", CourseExample)
