"""What one submission's run is to do, handed from the grader to the supervisor inside the sandbox as JSON,
and what the supervisor saw, handed back. Paths are as the supervisor sees them."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path


@dataclass(frozen=True)
class Limits:
    """The sandbox's bounds on the program graded (not on the simulation beside it).

    ``processes``: its uid's processes and threads (RLIMIT_NPROC); ``memory_mb``: each process's address space
    (RLIMIT_AS); ``output_mb``: any file it writes, its output log included (RLIMIT_FSIZE; a longer write ends
    it with SIGXFSZ); ``disk_mb``: its folder and home, one tmpfs; ``cpu_s``: CPU seconds per process
    (RLIMIT_CPU; 0: its wall-time budget and a minute).
    """

    processes: int = 256
    memory_mb: int = 4096
    output_mb: int = 16
    disk_mb: int = 256
    cpu_s: float = 0.0


@dataclass(frozen=True)
class RunPlan:
    """One run: the program, its suite's bounds, where everything goes.

    ``folder`` holds the submission's private copy (read-only to the run), copied into the program's home
    ``home`` before it starts; ``work`` is the run's own folder (the ledger, the seed, the logs), which the
    program cannot read. ``speed`` is the clock's rate; ``time_limit_s`` and ``hang_after_s`` are program
    seconds; ``start_timeout_wall_s`` bounds the simulation's start in wall seconds.
    """

    name: str
    entry: str
    folder: str
    work: str
    home: str
    launch: list
    python: str                    # the interpreter that runs the simulation's launcher
    throws: int
    time_limit_s: float
    hang_after_s: float
    speed: float
    master_port: int = 11311
    uid: int | None = None         # the program's uid and gid (None: the grader's own, without a sandbox)
    sandboxed: bool = True
    limits: Limits = field(default_factory=Limits)
    start_timeout_wall_s: float = 120.0

    @property
    def ledger(self) -> Path:
        return Path(self.work) / "ledger.jsonl"

    @property
    def seed_file(self) -> Path:
        return Path(self.work) / "seed"

    @property
    def program_log(self) -> Path:
        return Path(self.work) / "program.log"

    @property
    def graph_log(self) -> Path:
        return Path(self.work) / "graph.log"

    @property
    def outcome_file(self) -> Path:
        return Path(self.work) / "outcome.json"

    def dump(self, path) -> None:
        Path(path).write_text(json.dumps(asdict(self), indent=1))

    @classmethod
    def load(cls, path) -> RunPlan:
        data = json.loads(Path(path).read_text())
        data["limits"] = Limits(**data["limits"])
        return cls(**data)


# Why the supervisor ended the program.
DONE = "done"                # the suite's throws were done
EXITED = "exited"            # it ended by itself
TIME_LIMIT = "time_limit"    # the time limit came
STALLED = "stalled"          # no command for hang_after_s while a throw was open
NOT_STARTED = "not_started"  # the simulation never came up (the grader's fault, not the program's)


@dataclass
class RunOutcome:
    """What the supervisor saw: why it ended the run, the program's exit status (negative: the signal that
    ended it), its time in program seconds, the catches' times (program s from its start), and the ledger's
    last counts."""

    reason: str
    exit_status: int | None = None
    program_s: float = 0.0
    catch_times_s: list = field(default_factory=list)
    tally: dict = field(default_factory=dict)
    last_command_s: float | None = None    # program s from its start; None: it never commanded
    window_open: bool = False
    output_capped: bool = False
    note: str = ""

    def dump(self, path) -> None:
        Path(path).write_text(json.dumps(asdict(self), indent=1))

    @classmethod
    def load(cls, path) -> RunOutcome:
        data = json.loads(Path(path).read_text())
        return cls(**{f.name: data[f.name] for f in fields(cls) if f.name in data})
