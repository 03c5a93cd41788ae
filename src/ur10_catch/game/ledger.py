"""The ledger: the world's counters as JSON lines, so that a grader outside the ROS graph can follow a run.

The simulation node writes one when the environment names a file (``LEDGER_ENV``; the grader sets it to a
file the program under test cannot read); nothing is written otherwise. Each line is a whole ``Tally``, so
the last line read says everything so far. Times are ``time.time()`` seconds of the writing process (under
the grader, the graph's one dilated clock).
"""

from __future__ import annotations

import json
import os
import threading
import time
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Callable

LEDGER_ENV = "UR10_CATCH_LEDGER"          # the file to append the tallies to
SEED_FILE_ENV = "UR10_CATCH_SEED_FILE"    # a file holding the seed, read once and removed (the hidden suite)
QUIET_PERIOD_S = 0.02    # s: lines of plain commands at most this often; a catch or a new throw always at once


@dataclass(frozen=True)
class Tally:
    """What the program under test has done so far, at ``t_s`` (s, time.time()).

    ``throws`` counts the throws drawn (the current one included), ``catches`` those caught; ``service_moves``
    the move service calls, ``scripts`` the URScript programs received, ``queries`` the ``ball_traj`` calls;
    ``refused`` and ``would_have_hit`` the world's counts; ``sim_s`` its simulated seconds. ``last_command_s``
    is when the last request of any kind came (s, time.time(); None: none yet). ``event`` names the line:
    ready, command, catch, throw or end.
    """

    t_s: float
    event: str
    throws: int = 0
    catches: int = 0
    service_moves: int = 0
    scripts: int = 0
    queries: int = 0
    refused: int = 0
    would_have_hit: int = 0
    sim_s: float = 0.0
    last_command_s: float | None = None

    def line(self) -> str:
        return json.dumps(asdict(self), separators=(",", ":")) + "\n"

    @classmethod
    def parse(cls, line: str) -> Tally:
        data = json.loads(line)
        return cls(**{f.name: data[f.name] for f in fields(cls) if f.name in data})


class LedgerWriter:
    """Appends tallies to ``path``: at every catch and new throw, otherwise at most every QUIET_PERIOD_S."""

    def __init__(self, path: str, clock: Callable[[], float] = time.time):
        self._fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o600)
        self._clock = clock
        self._last_write_s = -float("inf")
        self._kept = None          # (throws, catches) of the last line written
        self.counts = dict(service_moves=0, scripts=0, queries=0)
        self.last_command_s = None
        self._lock = threading.Lock()    # requests come on rospy's threads

    def command(self, kind: str, world) -> None:
        """Count one request of ``kind`` (service_moves, scripts or queries), now, and note ``world``."""
        with self._lock:
            self.counts[kind] += 1
            self.last_command_s = self._clock()
        self.note(world)

    def note(self, world, event: str = "command", force: bool = False) -> None:
        """A line for ``world``'s counters: always for a catch, a new throw or ``force``; else if due."""
        with self._lock:
            self._note(world, event, force)

    def _note(self, world, event: str, force: bool) -> None:
        now = self._clock()
        key = (world.throws, world.catches)
        if not force and key == self._kept and now - self._last_write_s < QUIET_PERIOD_S:
            return
        if self._kept is not None and key != self._kept and event == "command":
            event = "catch" if world.catches != self._kept[1] else "throw"
        tally = Tally(now, event, world.throws, world.catches, refused=world.refused,
                      would_have_hit=sum(world.would_have_hit.values()), sim_s=world.sim_time_s,
                      last_command_s=self.last_command_s, **self.counts)
        os.write(self._fd, tally.line().encode())
        self._kept, self._last_write_s = key, now

    def close(self) -> None:
        os.close(self._fd)


def writer_from_env(environ=os.environ) -> LedgerWriter | None:
    """The ledger the environment asks for, or None."""
    path = environ.get(LEDGER_ENV)
    return LedgerWriter(path) if path else None


def last(path, tail_bytes: int = 4096) -> Tally | None:
    """The last whole tally in the ledger at ``path`` (read from its end), or None."""
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            f.seek(max(0, f.tell() - tail_bytes))
            lines = f.read().decode(errors="replace").splitlines()
    except FileNotFoundError:
        return None
    for line in reversed(lines):
        try:
            return Tally.parse(line)
        except (ValueError, TypeError):
            continue
    return None


def read(path) -> list:
    """Every tally in the ledger at ``path`` (a line cut short by a crash is left out); [] if there is none."""
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        return []
    tallies = []
    for line in text.splitlines():
        try:
            tallies.append(Tally.parse(line))
        except (ValueError, TypeError):
            continue
    return tallies


def take_seed(path: str) -> int:
    """The seed in the file at ``path``, which is removed once read (so nothing in the graph holds it)."""
    seed = int(Path(path).read_text().strip())
    os.unlink(path)
    return seed
