"""rospy's own floor for one move: a persistent MovePose service with a canned reply (and, optionally, the six
state topics published per call, in the handler or by a publisher thread as the simulation does them), called
as RosArm calls /move_j_pose, by a client subscribed to those topics.

``python tools/speed.py ros-floor [--calls N] [--rounds R]``: its own master on a loopback port (the
``bench --ros`` machinery), a server with and without the publishes, rounds interleaved; prints the mean
ms per call of each (median over the rounds) and writes them as JSON with ``--json FILE``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

SERVICE = "move_j_pose"
PROG = "python tools/speed.py ros-floor"
# The server and the client are this measurement again, in child processes: the one speed command's.
COMMAND = (sys.executable, str(Path(__file__).resolve().parents[1] / "speed.py"), "ros-floor")
PUBLISH = {"canned": "none", "canned_and_publishes": "inline", "canned_and_thread_publishes": "thread"}


def serve(publish: str) -> None:
    """The canned /move_j_pose server; ``publish``: "inline", each call also publishes the six latched topics
    before replying, "thread": a publisher thread does, after each call (as the simulation node does)."""
    import threading

    import rospy
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Bool, Float64, UInt32
    from ur10_catch.srv import MovePose, MovePoseResponse

    from ur10_catch.robot.kinematics import JOINT_NAMES

    rospy.init_node("floor_server", disable_signals=False)
    topics = {"distance_error": Float64, "angular_error": Float64, "caught": Bool, "throw_id": UInt32,
              "ee_pose": PoseStamped, "joint_states": JointState}
    pubs = {name: rospy.Publisher(name, kind, queue_size=1, latch=True) for name, kind in topics.items()}
    state = {"distance_error": Float64(0.3), "angular_error": Float64(12.0), "caught": Bool(False),
             "throw_id": UInt32(1), "ee_pose": PoseStamped(),
             "joint_states": JointState(name=list(JOINT_NAMES), position=[0.1] * 6)}   # read by name
    reply = MovePoseResponse(success=True, message="moved", distance_error=0.3, angular_error=12.0,
                             caught=False, duration=0.2)
    reply.pose.orientation.w = 1.0

    changed = threading.Event()

    def send() -> None:
        for name, pub in pubs.items():
            pub.publish(state[name])

    def publisher() -> None:
        while not rospy.is_shutdown():
            if changed.wait(0.5):
                changed.clear()
                send()

    def handle(request):
        if publish == "inline":
            send()
        elif publish == "thread":
            changed.set()
        return reply

    threading.Thread(target=publisher, daemon=True).start()

    rospy.Service(SERVICE, MovePose, handle)
    rospy.spin()


def call(calls: int) -> float:
    """Mean ms per call of ``calls`` persistent calls (after 50 warm-up calls), subscribed to the six state
    topics as RosArm is (so the server's publishes are sent to someone)."""
    import rospy
    from geometry_msgs.msg import Pose
    from ur10_catch.srv import MovePose

    from ur10_catch.ros.arm_client import TOPICS

    rospy.init_node("floor_client", anonymous=True)
    latest = {}
    for name, kind in TOPICS.items():
        rospy.Subscriber(name, kind, lambda msg, name=name: latest.__setitem__(name, msg), queue_size=1)
    rospy.wait_for_service(SERVICE, timeout=30.0)
    proxy = rospy.ServiceProxy(SERVICE, MovePose, persistent=True)
    target = Pose()
    target.orientation.w = 1.0
    for _ in range(50):
        proxy(target, 0.0)
    start = time.perf_counter()
    for _ in range(calls):
        proxy(target, 0.0)
    return 1000.0 * (time.perf_counter() - start) / calls


def measure(calls: int, rounds: int, setup_bash: Path | None = None) -> dict:
    """{variant (PUBLISH): ms per call}: medians over ``rounds`` interleaved rounds, in the ROS environment of
    ``setup_bash`` (None: this one, already sourced)."""
    from ur10_catch.bench.ros_bench import Processes, free_port, ros_environment, wait_for_master

    found = {"canned": [], "canned_and_publishes": [], "canned_and_thread_publishes": []}
    with tempfile.TemporaryDirectory(prefix="ur10_catch_floor_") as tmp:
        port = free_port()
        procs = Processes(ros_environment(setup_bash, port, Path(tmp)), Path(tmp), 5.0)
        try:
            core = procs.start("rosmaster", ["rosmaster", "--core", "-p", str(port)])
            wait_for_master(f"http://127.0.0.1:{port}", core, 30.0)
            for r in range(rounds):
                for kind in found:
                    server = procs.start(f"server_{kind}_{r}", [*COMMAND, "--serve", "--publish",
                                                                PUBLISH[kind]])
                    client = procs.start(f"client_{kind}_{r}", [*COMMAND, "--call", "--calls",
                                                                str(calls)])
                    client.wait(120)
                    log = (Path(tmp) / f"client_{kind}_{r}.log").read_text()
                    if client.returncode != 0:
                        raise RuntimeError(f"the floor client failed:\n{log[-2000:]}")
                    found[kind].append(_ms_per_call(log))
                    procs.stop(server)
        finally:
            procs.stop_all()
    return {kind: statistics.median(ms) for kind, ms in found.items()}


# The client's figure line: rospy 1.15 (Debian 11) on Python 3.9 prints an error after it at shutdown
# ("'Thread' object has no attribute 'isAlive'"), so the figure is found by its name, not as the last word.
FIGURE = "ms_per_call"


def _ms_per_call(log: str) -> float:
    """The ms per call a client printed in its log (the last FIGURE line)."""
    for line in reversed(log.splitlines()):
        if line.startswith(FIGURE + " "):
            return float(line.split()[1])
    raise RuntimeError(f"the floor client printed no figure:\n{log[-2000:]}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("--serve", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--publish", default="none", help=argparse.SUPPRESS)
    p.add_argument("--call", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--calls", type=int, default=2000, help="calls per round (default 2000)")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default 3)")
    p.add_argument("--json", metavar="FILE", help="also write the medians as JSON")
    args = p.parse_args(argv)
    if args.serve:
        serve(args.publish)
    elif args.call:
        print(f"{FIGURE} {call(args.calls):.4f}", flush=True)
    else:
        medians = measure(args.calls, args.rounds)
        print("rospy floor per move (persistent MovePose call, canned reply; median of rounds):\n  "
              + "\n  ".join(f"{k}: {v:.3f} ms" for k, v in medians.items()))
        if args.json:
            Path(args.json).write_text(json.dumps(medians, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
