#!/usr/bin/env python3
"""The ur10_catch simulation node: a PyBullet UR10, a hidden throw, services to move (see README)."""

from ur10_catch.ros import startup
from ur10_catch.ros.sim_node import ThrowSimNode

if __name__ == "__main__":
    startup.init_node("throw_sim")
    with startup.refused_at_start():      # a bad parameter: one line, exit status 2
        node = ThrowSimNode()
    node.spin()
