"""The --ros benchmark's client: runs a strategy through RosArm against a running throw_sim, throw by throw.

Started by ``ur10_catch.bench.ros_bench`` as ``python -m ur10_catch.ros.bench_client ...`` in the ROS
environment. Each throw starts from the start joints (a ``/move_joints`` that is not counted), like the
in-process bench, so both see the same throws from the same pose; the records (RosThrowRecords as the
bench's JSON, without the throw, which the client never sees) go to ``--out``. Exit status 3: the simulation never
came up, or was lost or restarted mid-run (the message says which service or topic, or what happened).
"""

from __future__ import annotations

import argparse
import json
import sys

import rospy
from sensor_msgs.msg import JointState

from ..bench.results import RosThrowRecord, record_dict
from ..exceptions import SimulationUnavailable, ThrowInterrupted
from ..game.runner import move_on, run_throw
from ..game.sim_config import SimConfig
from ..strategies import make_strategy
from . import conversions, params
from .arm_client import RosArm

UNAVAILABLE = 3


def back_to_start(arm: RosArm, start) -> bool:
    """Move to the start joints; if the direct joint move is refused, one joint at a time (wrists first)."""
    if arm.move_joints(start).success:
        return True
    for order in ((5, 4, 3, 2, 1, 0), (0, 1, 2, 3, 4, 5)):
        here = list(_joints_now(arm))
        for j in order:
            here[j] = start[j]
            if not arm.move_joints(here).success:
                break
        else:
            return True
    return False


def _joints_now(arm: RosArm) -> tuple:
    """The arm's joints (rad) from the latched /joint_states."""
    return tuple(conversions.joints_of(rospy.wait_for_message("joint_states", JointState, timeout=arm.timeout_s)))


def run(strategy: str, throws: int, max_moves: int, timeout_s: float, options: dict | None = None) -> list:
    """Run ``strategy`` (with ``options``) on the simulation's next ``throws`` throws, one instance for all
    of them as the bench's workers do; a miss asks for a new throw."""
    arm = RosArm(timeout_s=timeout_s)
    made = make_strategy(strategy, log=lambda _line: None, profile=params.profile("/throw_sim/"), options=options,
                         noise=params.noise_config("/throw_sim/"))
    start = list(SimConfig().start_joints_rad)
    records = []
    with made:
        for i in range(throws):
            at_start = back_to_start(arm, start)
            record = run_throw(made, arm, max_moves, i)
            records.append(RosThrowRecord(**record.as_dict(), from_start=at_start))
            if i + 1 == throws:
                break
            move_on(arm, record)
    return records


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--strategy", required=True)
    parser.add_argument("--throws", type=int, required=True)
    parser.add_argument("--max-moves", type=int, required=True)
    parser.add_argument("--timeout", type=float, required=True, help="s to wait for the simulation")
    parser.add_argument("--out", required=True, help="JSON file for the records")
    parser.add_argument("--options", default="{}", help="the strategy's options, JSON")
    args = parser.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    rospy.init_node("ur10_catch_bench", disable_signals=True)
    try:
        records = run(args.strategy, args.throws, args.max_moves, args.timeout, json.loads(args.options))
    except (SimulationUnavailable, ThrowInterrupted) as error:   # a restart would change the throws: no figures
        print(f"bench_client: {error}", file=sys.stderr, flush=True)
        return UNAVAILABLE
    with open(args.out, "w") as out:
        json.dump([record_dict(r) for r in records], out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
