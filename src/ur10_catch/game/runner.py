"""Running strategies throw after throw: per-throw records and the one-line summary."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, fields

import numpy as np

from ..exceptions import ShuttingDown, ThrowInterrupted
from .arm import Arm
from .feedback import Feedback
from .strategy_contract import Log, Strategy, ThrowOver, TrackedArm


@dataclass
class ThrowRecord:
    """One throw's outcome; ``trace`` holds (distance m, angle deg, x, y, z m) after each move."""

    index: int
    strategy: str
    caught: bool
    moves: int
    refused: int
    sim_time_s: float
    wall_time_s: float
    move_wall_time_s: float   # of wall_time_s, inside the arm's move calls: the rest is the strategy's thinking
    distance_error_m: float
    angular_error_deg: float
    trace: list = field(default_factory=list)
    throw: list | None = None   # [x0, y0, z0, vx, vy, vz], filled in after the fact by the bench
    protective_stops: int = 0   # motion rules real: 1 when a protective stop ended the throw

    def as_dict(self) -> dict:
        """Its fields by name (the bench's JSON record; ``from_dict`` reads one back)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, fields_by_name: dict) -> ThrowRecord:
        """The record of an ``as_dict`` mapping (e.g. one read back from the bench's JSON): every field, no other
        key, so that a record is always a ThrowRecord, never a dict with accessors of its own."""
        names = {f.name for f in fields(cls)}
        if set(fields_by_name) != names:
            raise ValueError(f"a throw record has the fields {sorted(names)}, got {sorted(fields_by_name)}")
        return cls(**fields_by_name)


def trace_row(distance_m: float, angle_deg: float, position) -> list:
    """One row of a record's ``trace``: the reading after a move and where tool0 was (x, y, z m), floats."""
    return [float(distance_m), float(angle_deg), *map(float, position)]


def run_throw(strategy: Strategy, arm: Arm, max_moves: int, index: int = 0) -> ThrowRecord:
    """Let ``strategy`` work on the current throw until it is caught or ``max_moves`` moves are spent."""
    tracked = TrackedArm(arm, max_moves)
    start = time.perf_counter()
    try:
        strategy.catch(tracked)
    except ThrowOver:
        pass
    wall = time.perf_counter() - start
    last = tracked.feedback()
    trace = [trace_row(r.feedback.distance_error_m, r.feedback.angular_error_deg, r.pose.position)
             for r in tracked.log.results]
    return ThrowRecord(index, strategy.name, tracked.caught_throw, tracked.log.moves, tracked.log.refused,
                       tracked.log.sim_time_s, wall, tracked.log.move_wall_s, last.distance_error_m,
                       last.angular_error_deg, trace, protective_stops=tracked.log.protective_stops)


def run_throws(strategy: Strategy, arm: Arm, throws: int, max_moves: int, log: Log = print,
               keep_going: Callable[[], bool] = lambda: True) -> list:
    """Catch ``throws`` throws in a row (0 = until ``keep_going`` says stop); a miss asks for a new throw.

    A throw the arm lost (ThrowInterrupted: the simulation started anew) is left unrecorded and the
    simulation's current throw is worked on next; ShuttingDown ends the run with the throws done so far.
    """
    records = []
    try:
        while (throws == 0 or len(records) < throws) and keep_going():
            try:
                _one_throw(strategy, arm, max_moves, records, log)
            except ThrowInterrupted as lost:
                log(f"INTERRUPTED: {lost}; going on with the simulation's current throw")
    except ShuttingDown:
        pass
    return records


def _one_throw(strategy: Strategy, arm: Arm, max_moves: int, records: list, log: Log) -> None:
    """Work on the current throw, record it, and move on to the next."""
    record = run_throw(strategy, arm, max_moves, index=len(records))
    records.append(record)
    if not record.caught:
        stopped = ", a protective stop ended it" if record.protective_stops else ""
        log(f"MISSED: throw {record.index + 1} not caught in {record.moves} moves{stopped}; asking for a new throw")
    move_on(arm, record)


def move_on(arm: Arm, record: ThrowRecord) -> Feedback:
    """After ``record``'s throw, the next throw: the one that follows a catch, or a new one in place of a miss
    (after a protective stop, once the robot is unlocked)."""
    if record.protective_stops:
        arm.recover()
    return arm.wait_for_next_throw() if record.caught else arm.skip_throw()


def summary_line(records: list) -> str:
    """E.g. ``caught 5/5 throws; moves per throw median 61, max 88; simulated time median 95 s``."""
    if not records:
        return "caught 0/0 throws"
    moves = [r.moves for r in records]
    sim = [r.sim_time_s for r in records]
    caught = sum(r.caught for r in records)
    return (f"caught {caught}/{len(records)} throws; moves per throw median {np.median(moves):.0f}, "
            f"max {max(moves)}; simulated time median {np.median(sim):.0f} s")
