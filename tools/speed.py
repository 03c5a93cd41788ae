"""The speed measurements, one command: ``python tools/speed.py SUBCOMMAND [...]``.

``python tools/speed.py --help`` lists the subcommands, ``python tools/speed.py SUBCOMMAND --help`` gives
one's options. Each is a module of tools/measure/ (its ``main``); ros-floor and tf need a sourced ROS
workspace (tf also a running simulation).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # tools/measure, however this file is run

# subcommand: (its module in tools/measure/, what it measures)
SUBCOMMANDS = {
    "moves": ("moves", "moves, IK solves, collision checks, feedback and error pairs per second, one process "
                       "(--compare TREE ...: checkouts side by side)"),
    "latency": ("latency", "latency tails (p50/p95/p99/max) of new_throw, move_l and move_j_pose, in process"),
    "profile": ("move_profile", "where a move's time goes: IK, path checks, feedback, forward kinematics, the rest"),
    "ipc": ("ipc_floor", "what a move costs with the World in a forked child over a pipe, no ROS"),
    "ros-floor": ("ros_floor", "rospy's own floor per MovePose call, its own master (a sourced workspace)"),
    "tf": ("tf_latency", "a fresh tf listener's time to base -> tool0 (a running simulation)"),
    "env": ("env_steps", "the Gymnasium env's steps per second, per profile and control"),
    "errors": ("errors", "feedback.errors_grid against the tests' reference implementation, side by side"),
}


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python tools/speed.py", description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="subcommands:\n" + "\n".join(f"  {name:10s} {what}" for name, (_, what)
                                                                     in SUBCOMMANDS.items()))
    p.add_argument("subcommand", choices=SUBCOMMANDS, metavar="SUBCOMMAND", help="one of: " + ", ".join(SUBCOMMANDS))
    p.add_argument("args", nargs=argparse.REMAINDER, help="its own options (SUBCOMMAND --help)")
    return p


def main(argv=None) -> int:
    args = parser().parse_args(sys.argv[1:] if argv is None else argv)
    module = importlib.import_module(f"measure.{SUBCOMMANDS[args.subcommand][0]}")
    return module.main(args.args) or 0


if __name__ == "__main__":
    sys.exit(main())
