#!/usr/bin/env python3
"""The ur10_catch controller node: catches throw after throw with ~strategy (see README)."""

import sys

import rospy

from ur10_catch.ros.controller_node import CatchControllerNode

if __name__ == "__main__":
    rospy.init_node("catch_controller")
    sys.exit(CatchControllerNode().run())
