"""What grading one submission gives: a GradeRecord, and the suite every submission of a class ran.

Times are in the program's own seconds (the dilated clock the whole graph ran on, ``--speed``) unless the
name says wall (``wall_s``: seconds of real time on the grading machine).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields

# How a submission's run ended. One of these per record; ``detail`` says more in one line.
OK = "ok"                        # its throws were done, or it exited with status 0 by itself
CRASHED = "crashed"              # it exited with another status, or was killed by a signal
TIMED_OUT = "timed_out"          # still running (and commanding) at --time-limit
HUNG = "hung"                    # no command for --hang-after s while a throw was open
NO_ENTRY = "no_entry"            # no entry script, or several and none chosen
BAD_ARCHIVE = "bad_archive"      # a zip that is not one, or one that would write outside its folder
SANDBOX_VIOLATION = "sandbox_violation"   # it ran into a limit of the sandbox (files, processes, memory, output)
STATUSES = (OK, CRASHED, TIMED_OUT, HUNG, NO_ENTRY, BAD_ARCHIVE, SANDBOX_VIOLATION)


@dataclass(frozen=True)
class Suite:
    """The hidden throws and the rules every submission of a class is graded under."""

    seed: int
    throws: int
    profile: str = "coursework"
    speed: float = 1.0             # the clock's rate: program seconds per wall second
    time_limit_s: float = 600.0    # program seconds
    hang_after_s: float = 120.0    # program seconds without a command while a throw is open
    distance_only: bool = False
    launch: str = "ur10_catch coursework.launch"

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass
class GradeRecord:
    """One submission's run: how it ended and what it did.

    ``caught`` counts the catches within the time limit; ``catch_times_s`` is when each came (program s
    from the program's start). ``moves`` is ``scripts`` (URScript programs received) plus ``service_moves``
    (move service calls); ``refused`` and ``would_have_hit`` are the simulation's counts; ``sim_s`` the
    simulated seconds of motion and sleeps. ``last_command_s`` is when it last commanded the arm (program s,
    None: never).
    """

    submission: str
    status: str
    detail: str = ""
    entry: str = ""
    throws: int = 0
    caught: int = 0
    catch_times_s: list = field(default_factory=list)
    moves: int = 0
    scripts: int = 0
    service_moves: int = 0
    refused: int = 0
    would_have_hit: int = 0
    sim_s: float = 0.0
    program_s: float = 0.0
    wall_s: float = 0.0
    exit_status: int | None = None
    last_command_s: float | None = None
    window_open: bool = False
    traceback: str = ""
    output_tail: str = ""
    log: str = ""                  # the run's log, relative to the results folder
    replay: str = ""               # the commands that replay it locally, with a GUI and the same throws

    @property
    def sim_s_per_catch(self) -> float | None:
        return self.sim_s / self.caught if self.caught else None

    @property
    def moves_per_catch(self) -> float | None:
        return self.moves / self.caught if self.caught else None

    def as_dict(self) -> dict:
        return {**asdict(self), "sim_s_per_catch": self.sim_s_per_catch, "moves_per_catch": self.moves_per_catch}

    @classmethod
    def from_dict(cls, data: dict) -> GradeRecord:
        """The record ``as_dict`` wrote (its derived figures are recomputed, not read)."""
        return cls(**{f.name: data[f.name] for f in fields(cls) if f.name in data})
