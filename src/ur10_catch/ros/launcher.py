"""roslaunch with an exit status: ``python -m ur10_catch.ros.launcher --until NODE PACKAGE FILE [arg:=value ...]``.

roslaunch itself exits 0 whatever its nodes did, so a crash under ``make demo`` would pass. This runs the
same launch through roslaunch's API and ends it when NODE ends, with NODE's exit status; a node that ends
with an error first (e.g. a required simulation that crashed) ends it with status 1. Ctrl-C: status 130.
Give NODE with ``required:=false`` (catch.launch's arg): its end is then no "REQUIRED process has died"
error, the launch is ended here.

With no ROS master running at ROS_MASTER_URI, the master runs in this process (as rostest runs it) and no
rosout is started: roscpp's rosout listens on every interface whatever ROS_IP says, and everything else
here listens on loopback when ROS_IP is 127.0.0.1. Nodes still log to the screen and to ROS_HOME/log.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from urllib.parse import urlparse

import rosgraph
import roslaunch
import roslaunch.parent
import roslaunch.rlutil
from roslaunch.pmon import ProcessListener
from rosmaster.master import Master

INTERRUPTED = 130        # exit status after Ctrl-C (SIGINT), the shell's convention
FAILED = 1
MASTER_START_S = 10.0    # s to wait for the in-process master to answer
POLL_S = 0.1


class Outcome(ProcessListener):
    """The exit status of a launch: ``until``'s own, or FAILED when another node ended with an error first."""

    def __init__(self, until: str | None):
        self.until = until
        self.status: int | None = None     # set once the launch should end
        self.why = ""

    def process_died(self, process_name: str, exit_code: int | None) -> None:
        node = process_name.rsplit("-", 1)[0]   # roslaunch names processes NODE-N
        if self.status is not None:
            return
        if node == self.until:
            self.status = FAILED if exit_code is None else min(abs(exit_code), 255)
            self.why = f"{node} ended with status {exit_code}"
        elif exit_code:
            self.status = exit_code if exit_code > 0 else FAILED
            self.why = f"{node} ended with status {exit_code} before {self.until or 'the launch'} was done"

    def ended_without(self) -> None:
        """The launch ended by itself (a required node died) before ``until`` did."""
        if self.status is None and self.until:
            self.status, self.why = FAILED, f"the launch ended before {self.until} did"


def own_master() -> Master | None:
    """A master in this process on ROS_MASTER_URI's port, unless one already answers there."""
    uri = rosgraph.get_master_uri()
    if rosgraph.Master("/ur10_catch_launcher", master_uri=uri).is_online():
        return None
    master = Master(port=urlparse(uri).port or 11311)
    master.start()
    deadline = time.monotonic() + MASTER_START_S
    while not rosgraph.Master("/ur10_catch_launcher", master_uri=uri).is_online():
        if time.monotonic() > deadline:
            raise roslaunch.RLException(f"the ROS master at {uri} did not come up within {MASTER_START_S:.0f} s")
        time.sleep(POLL_S)
    return master


def launch_file(words: list) -> tuple:
    """(launch file path, [arg:=value ...]) from ``PACKAGE FILE args`` or ``PATH args``."""
    args = [w for w in words if ":=" in w]
    return roslaunch.rlutil.resolve_launch_arguments(words)[0], args


def run(words: list, until: str | None) -> int:
    """Run the launch until ``until`` ends (or until it ends by itself); its exit status."""
    interrupted = []
    master = own_master()
    outcome = Outcome(until)
    uuid = roslaunch.rlutil.get_or_generate_uuid(None, False)
    roslaunch.configure_logging(uuid)
    parent = roslaunch.parent.ROSLaunchParent(uuid, [launch_file(words)], process_listeners=[outcome])
    try:
        parent.start()
        roslaunchs = signal.getsignal(signal.SIGINT)     # roslaunch's own, which ends the launch

        def on_interrupt(sig, frame):
            interrupted.append(sig)
            roslaunchs(sig, frame)
        signal.signal(signal.SIGINT, on_interrupt)
        while outcome.status is None and not parent.pm.is_shutdown:
            parent.spin_once()
            time.sleep(POLL_S)
    finally:
        parent.shutdown()
        if master is not None:
            master.stop()
    if interrupted:
        return INTERRUPTED
    outcome.ended_without()
    if outcome.status:
        print(f"launch: {outcome.why}", file=sys.stderr, flush=True)
    return outcome.status or 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--until", metavar="NODE", help="end the launch when NODE ends, with its exit status")
    parser.add_argument("launch", nargs="+", help="PACKAGE FILE.launch [arg:=value ...], or PATH [arg:=value ...]")
    options = parser.parse_args(argv)
    try:
        return run(options.launch, options.until)
    except roslaunch.RLException as error:
        print(f"launch: {error}", file=sys.stderr, flush=True)
        return FAILED


if __name__ == "__main__":
    sys.exit(main())
