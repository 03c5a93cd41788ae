"""The floor under ``--ros``'s overhead that is not ROS's: the same throws with the World in a child process.

A strategy here, the World (the same BulletScene and throws as the in-process bench) in a forked child,
every Arm call one round trip over a ``multiprocessing`` pipe (pickled arguments and results), no rospy.
What a move costs over this minus in-process is what any out-of-process simulation costs on this machine
(two wake-ups, a World woken cold in another process); rounds interleave pipe and in-process runs.

``python tools/speed.py ipc [--throws N] [--rounds R] [--strategy NAME]`` prints ms per move.
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
import sys
from dataclasses import dataclass

from ur10_catch.bench.suite import make_suite
from ur10_catch.bench.tasks import fresh_world, worker_strategy
from ur10_catch.game.arm import Arm, InProcessArm
from ur10_catch.game.profiles import EXACT
from ur10_catch.game.runner import run_throw
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.robot.bullet import BulletScene

ARM_CALLS = ("move_j_pose", "move_l", "move_joints", "feedback", "tool_pose", "joints", "new_throw", "next_throw")


@dataclass(frozen=True)
class IpcOptions:
    """Throws per round, interleaved rounds, the strategy (and its options), the suite's seed and move budget."""

    throws: int = 10
    rounds: int = 3
    strategy: str = "greedy"
    seed: int = 2026
    max_moves: int = 300
    strategy_options: dict | None = None


def _serve(conn, sim: SimConfig, suite: list, seed: int) -> None:
    """The child: ("throw", i) makes a fresh World on throw i (its own PyBullet client); (name, args, kwargs)
    calls that Arm method."""
    arm, scene = None, BulletScene()
    while True:
        name, args, kwargs = conn.recv()
        if name == "end":
            return
        if name == "throw":
            arm = InProcessArm(fresh_world(sim, suite[args[0]], scene, seed=seed, index=args[0]))
            conn.send(None)
        else:
            conn.send(getattr(arm, name)(*args, **kwargs))


class PipeArm(Arm):
    """Every Arm call one round trip to the child's InProcessArm."""

    def __init__(self, conn):
        self.conn = conn
        self.relative_motion = "move_j"

    def _ask(self, name: str, *args, **kwargs):
        self.conn.send((name, args, kwargs))
        return self.conn.recv()


for _name in ARM_CALLS:
    setattr(PipeArm, _name, lambda self, *args, _n=_name, **kwargs: self._ask(_n, *args, **kwargs))
PipeArm.__abstractmethods__ = frozenset()


def run_records(options: IpcOptions, sim: SimConfig, suite: list, conn=None) -> list:
    """The strategy's records on ``suite``, in-process or (``conn``) with the World in the child."""
    strategy = worker_strategy(options.strategy, sim.profile, options.strategy_options, sim.noise)
    records = []
    for i in range(len(suite)):
        if conn is None:
            arm = InProcessArm(fresh_world(sim, suite[i], seed=options.seed, index=i))
        else:
            conn.send(("throw", (i,), {}))
            conn.recv()
            arm = PipeArm(conn)
        records.append(run_throw(strategy, arm, options.max_moves, i))
    return records


def ms_per_move(records: list) -> float:
    """ms per move inside the arm's move calls: the strategy's thinking left out."""
    return 1000.0 * sum(r.move_wall_time_s for r in records) / max(sum(r.moves for r in records), 1)


class Child:
    """The forked child serving the World on ``suite``; a context manager that ends it."""

    def __init__(self, sim: SimConfig, suite: list, seed: int):
        context = multiprocessing.get_context("fork")
        self.conn, theirs = context.Pipe()
        self.process = context.Process(target=_serve, args=(theirs, sim, suite, seed), daemon=True)

    def __enter__(self):
        self.process.start()
        return self.conn

    def __exit__(self, *exc) -> None:
        self.conn.send(("end", (), {}))
        self.process.join(5.0)


def measure(options: IpcOptions = IpcOptions(), sim: SimConfig | None = None, suite: list | None = None) -> dict:
    """{"in_process", "pipe", "overhead"}: ms per move, medians over interleaved rounds; on ``suite`` (Throws)
    under ``sim`` if given (the bench's own), else ``options.throws`` drawn with ``options.seed``."""
    sim = sim or SimConfig(profile=EXACT)   # the floor as measured before coursework became the default
    suite = suite if suite is not None else make_suite(options.throws, options.seed, sim)
    local, piped = [], []
    with Child(sim, suite, options.seed) as conn:
        run_records(options, sim, suite[:1])          # warm-up, both ways: a first run pays first-use costs
        run_records(options, sim, suite[:1], conn)
        for _ in range(options.rounds):
            local.append(ms_per_move(run_records(options, sim, suite)))
            piped.append(ms_per_move(run_records(options, sim, suite, conn)))
    found = {"in_process": statistics.median(local), "pipe": statistics.median(piped)}
    return {**found, "overhead": statistics.median(p - q for p, q in zip(piped, local))}


PROG = "python tools/speed.py ipc"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    d = IpcOptions()
    p.add_argument("--throws", type=int, default=d.throws, help=f"throws per round (default {d.throws})")
    p.add_argument("--rounds", type=int, default=d.rounds, help=f"interleaved rounds (default {d.rounds})")
    p.add_argument("--strategy", default=d.strategy, help=f"(default {d.strategy})")
    args = p.parse_args(argv)
    found = measure(IpcOptions(args.throws, args.rounds, args.strategy))
    print("ms per move (move calls only; median of interleaved rounds): "
          + ", ".join(f"{k} {v:.3f}" for k, v in found.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
