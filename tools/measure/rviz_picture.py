"""The docs' RViz picture: a throw being worked on, seen in RViz (rviz/catch.rviz) on a private X server.

``python tools/rviz_picture.py OUT.png`` (in a sourced workspace) starts Xvfb, a ROS master on a
free loopback port (no rosout, as the bench does), ``sim.launch rviz:=true reveal_throw:=true`` on it, then
makes a few moves of the greedy strategy from this process and writes a screenshot. Everything it starts is
stopped in a ``finally``.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import rospy

from ur10_catch.bench.ros_bench import Processes, RosOptions, free_port, ros_environment, wait_for_master
from ur10_catch.game.profiles import COURSEWORK
from ur10_catch.game.runner import run_throw
from ur10_catch.ros.arm_client import RosArm
from ur10_catch.strategies import make_strategy
from ur10_catch.viz.screen import screenshot, xvfb

from .pictures import PictureOptions, picture_main


def rviz_picture(path: Path, options: PictureOptions | None = None, ros: RosOptions | None = None) -> Path:
    """RViz after ``options.moves`` greedy moves of one coursework throw (seed ``options.seed``), as a PNG."""
    options, ros = options or PictureOptions(), ros or RosOptions()
    with xvfb(options.width, options.height, options.timeout_s) as display, tempfile.TemporaryDirectory() as tmp:
        port = free_port()
        env = ros_environment(ros.setup_bash, port, Path(tmp))
        # UR10_CATCH_LOOPBACK_PRELOAD, where the shell has it, goes on (docs/network.md, "Loopback by default")
        env["DISPLAY"] = display
        procs = Processes(env, Path(tmp), ros.stop_timeout_s)
        try:
            core = procs.start("rosmaster", ["rosmaster", "--core", "-p", str(port)])
            wait_for_master(env["ROS_MASTER_URI"], core, ros.timeout_s)
            procs.start("sim", ["roslaunch", "ur10_catch", "sim.launch", "rviz:=true", "reveal_throw:=true",
                                f"seed:={options.seed}", "profile:=coursework"])
            _work_on_a_throw(env, options)
            time.sleep(options.settle_s)
            return screenshot(display, path)
        finally:
            procs.stop_all()


def _work_on_a_throw(env: dict, options: PictureOptions) -> None:
    """Greedy moves on the simulation's throw, from this process (rospy reads the master from the environment)."""
    for key in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOSTNAME"):
        os.environ[key] = env[key]
    rospy.init_node("rviz_picture", disable_signals=True)
    arm = RosArm(timeout_s=options.timeout_s * 3)
    time.sleep(options.settle_s)      # RViz comes up meanwhile: it then sees every reading drawn
    strategy = make_strategy(options.strategy, log=lambda line: None, profile=COURSEWORK)
    run_throw(strategy, arm, max_moves=options.moves)
    rospy.signal_shutdown("picture taken")


def main(argv=None) -> int:
    return picture_main(argv, rviz_picture, "python tools/rviz_picture.py", __doc__.splitlines()[0],
                        "docs/img/rviz.png")


if __name__ == "__main__":
    raise SystemExit(main())
