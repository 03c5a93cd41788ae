#!/usr/bin/env python3
"""The ur10_catch controller node: catches throw after throw with ~strategy (see README)."""

import sys

from ur10_catch.ros import startup
from ur10_catch.ros.controller_node import CatchControllerNode

if __name__ == "__main__":
    startup.init_node("catch_controller")
    with startup.refused_at_start():      # a bad parameter: one line, exit status 2
        node = CatchControllerNode()
    sys.exit(node.run())
