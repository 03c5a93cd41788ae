"""How long a fresh tf listener takes to find base -> tool0, the way course controllers read the pose.

With a simulation running (``roslaunch ur10_catch sim.launch``), in a sourced shell:
``python tools/speed.py tf --listeners 20`` prints the median and the worst time (s) from
creating a ``tf2_ros.TransformListener`` to its first ``lookup_transform('base', 'tool0', Time(0))``.
A measurement, not a test: the figure depends on the machine's load.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
import rospy
import tf2_ros

from ur10_catch.robot.kinematics import BASE_FRAME, TOOL_FRAME


def first_lookup_s(timeout_s: float) -> float:
    """Seconds from a new buffer and listener to their first base -> tool0 transform."""
    start = time.monotonic()
    buffer = tf2_ros.Buffer()
    listener = tf2_ros.TransformListener(buffer)
    buffer.lookup_transform(BASE_FRAME, TOOL_FRAME, rospy.Time(0), rospy.Duration(timeout_s))
    elapsed = time.monotonic() - start
    listener.unregister()
    return elapsed


PROG = "python tools/speed.py tf"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--listeners", type=int, default=20, help="fresh listeners to time (default 20)")
    parser.add_argument("--timeout", type=float, default=5.0, help="s to wait for each lookup (default 5)")
    args = parser.parse_args(rospy.myargv([PROG, *(sys.argv[1:] if argv is None else argv)])[1:])
    rospy.init_node("tf_latency", anonymous=True)
    try:
        times = [first_lookup_s(args.timeout) for _ in range(args.listeners)]
    except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException) as error:
        print(f"tf_latency: no base -> tool0 within {args.timeout} s: {error}", file=sys.stderr)
        return 1
    print(f"fresh tf listener to base -> tool0: median {np.median(times):.3f} s, max {max(times):.3f} s "
          f"over {len(times)} listeners")
    return 0


if __name__ == "__main__":
    sys.exit(main())
