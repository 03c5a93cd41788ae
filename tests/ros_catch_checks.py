#!/usr/bin/env python3
"""rostest check of catch.launch: the controller catches both throws and prints the right summary."""

import re
import unittest

import rospy
import rostest
from std_msgs.msg import String

SUMMARY = re.compile(r"^caught (\d+)/(\d+) throws; moves per throw median (\d+), max (\d+); "
                     r"simulated time median (\d+) s$")


class CatchTwoThrows(unittest.TestCase):
    def test_both_throws_caught_and_summary_well_formed(self):
        rospy.init_node("catch_checks")
        summary = rospy.wait_for_message("/catch_controller/summary", String, timeout=200).data
        match = SUMMARY.match(summary)
        self.assertIsNotNone(match, summary)
        caught, throws, median, most, _ = (int(g) for g in match.groups())
        self.assertEqual((caught, throws), (2, 2), summary)
        self.assertGreater(median, 0)
        self.assertGreaterEqual(most, median)


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "catch_two_throws", CatchTwoThrows)
