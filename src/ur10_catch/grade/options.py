"""The grader's settings, in one dataclass with its defaults (the command line's come from here)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .plan import Limits
from .record import Suite
from .submissions import Unpacking

COURSE_LAUNCH = ("ur10_catch", "coursework.launch")
BACKENDS = ("local", "ray")


@dataclass(frozen=True)
class GradeOptions:
    """How to grade a class: its suite, where the results go, how many at once, the sandbox's bounds.

    ``entry`` names every submission's entry script (None: each one's only top-level .py), ``entries`` the
    manifest's per-submission ones (which win). ``launch`` is the launch file's words (PACKAGE FILE and its
    arguments); ``start_timeout_wall_s`` bounds each simulation's start (wall s); ``wall_margin_s`` is what a
    run may take past its time limit in wall seconds before the grader ends it from outside.
    """

    suite: Suite
    out: Path
    entry: str | None = None
    entries: dict = field(default_factory=dict)
    launch: tuple = COURSE_LAUNCH
    launch_args: tuple = ()
    workers: int = 1
    backend: str = "local"
    address: str | None = None
    sandbox: bool = True
    limits: Limits = field(default_factory=Limits)
    unpacking: Unpacking = field(default_factory=Unpacking)
    start_timeout_wall_s: float = 120.0
    wall_margin_s: float = 180.0

    def __post_init__(self):
        object.__setattr__(self, "out", Path(self.out).resolve())   # bound into sandboxes, and their cwd
        if self.suite.throws < 1:
            raise ValueError(f"--throws must be at least 1, got {self.suite.throws}")
        if not self.suite.speed >= 1:
            raise ValueError(f"--speed must be at least 1, got {self.suite.speed}")
        if not self.suite.time_limit_s > 0 or not self.suite.hang_after_s > 0:
            raise ValueError("--time-limit and --hang-after must be above 0 s")
        if self.workers < 1:
            raise ValueError(f"--workers must be at least 1, got {self.workers}")
        if self.backend not in BACKENDS:
            raise ValueError(f"--backend must be one of {', '.join(BACKENDS)}, got {self.backend!r}")

    def entry_for(self, name: str) -> str | None:
        return self.entries.get(name, self.entry)

    @property
    def launch_words(self) -> list:
        """The launch as the launcher takes it: the file, the suite's arguments, then the user's."""
        words = list(self.launch)
        if self.launch == COURSE_LAUNCH:
            words += [f"distance_only:={str(self.suite.distance_only).lower()}", "real_time:=true"]
        elif self.suite.distance_only:
            words.append("distance_only:=true")
        return words + list(self.launch_args)

    @property
    def wall_budget_s(self) -> float:
        """Wall seconds one run may take before the grader ends it from outside."""
        return self.start_timeout_wall_s + self.suite.time_limit_s / self.suite.speed + self.wall_margin_s
