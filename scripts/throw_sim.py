#!/usr/bin/env python3
"""The ur10_catch simulation node: a PyBullet UR10, a hidden throw, services to move (see README)."""

import rospy

from ur10_catch.ros.sim_node import ThrowSimNode

if __name__ == "__main__":
    rospy.init_node("throw_sim")
    ThrowSimNode().spin()
