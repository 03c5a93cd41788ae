#!/usr/bin/env python3
"""rostest check: nothing the test launched (rostest's master, the nodes) listens beyond loopback."""

import os
import sys
import unittest
from pathlib import Path

import rospy
import rostest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from listeners import descendants, open_listeners, ss_missing  # noqa: E402


class LoopbackOnly(unittest.TestCase):
    def setUp(self):
        rospy.wait_for_service("/move_j_pose", timeout=30.0)   # the simulation is up: its sockets are open

    def test_nothing_of_ours_listens_on_every_interface(self):
        if ss_missing():
            self.skipTest(ss_missing())
        pids = descendants(os.getppid())          # rostest (and its in-process master) and all it started
        self.assertGreater(len(pids), 2, "expected rostest, the simulation and this test below rostest")
        self.assertEqual(open_listeners(pids), [], "listening on every interface; is ROS_IP=127.0.0.1 set?")


if __name__ == "__main__":
    rospy.init_node("network_checks")
    rostest.rosrun("ur10_catch", "network_checks", LoopbackOnly)
