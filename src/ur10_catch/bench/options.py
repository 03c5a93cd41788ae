"""The benchmark's settings with their documented defaults (the default suite: 200 throws, seed 2026)."""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from ..config import MOVE_BUDGET
from ..game.sim_config import SimConfig
from ..strategies import STRATEGIES

BACKENDS = ("local", "ray")   # where the suite's tasks run: this machine's process pool, or a Ray cluster


def _all_strategies() -> tuple:
    """Every built-in strategy, by name: the default run."""
    return tuple(STRATEGIES)


@dataclass(frozen=True)
class BenchOptions:
    """What to run: strategies over a seeded suite of throws, in ``workers`` processes (None = all cores).

    ``sim`` holds the throw ranges and catch thresholds; its own seed is not used (the suite has ``seed``).
    ``strategies`` are names or import paths (module:Class); ``strategy_options`` maps some of them to their
    options (``make_strategy``'s).
    ``backend`` "ray" sends the tasks to Ray: the cluster at ``address`` (host:port of its head), or without
    one a local Ray of ``workers`` CPUs; the records are the same as "local"'s (bench.ray_backend).
    """

    strategies: tuple = field(default_factory=_all_strategies)
    throws: int = 200
    seed: int = 2026
    max_moves: int = MOVE_BUDGET
    workers: int | None = None
    progress: bool = True
    sim: SimConfig = field(default_factory=SimConfig)
    strategy_options: dict = field(default_factory=dict)
    backend: str = "local"
    address: str | None = None

    def __post_init__(self):
        if self.throws < 1:
            raise ValueError(f"throws must be at least 1, got {self.throws}")
        if self.max_moves < 1:
            raise ValueError(f"max_moves must be at least 1, got {self.max_moves}")
        if not self.strategies:
            raise ValueError("no strategy to run")
        for name in self.strategy_options:
            if name not in self.strategies:
                raise ValueError(f"options for {name!r}, which is not among the strategies "
                                 f"({', '.join(self.strategies)})")
        if self.backend not in BACKENDS:
            raise ValueError(f"backend must be one of {', '.join(BACKENDS)}, got {self.backend!r}")
        if self.address is not None and self.backend != "ray":
            raise ValueError("an address is for the ray backend (--backend ray)")

    def options_of(self, strategy: str) -> dict:
        """The options given for ``strategy`` (none: {})."""
        return dict(self.strategy_options.get(strategy) or {})

    @property
    def worker_count(self) -> int:
        """Processes to use: ``workers``, or every core; never more than there are runs."""
        wanted = self.workers or os.cpu_count() or 1
        return max(1, min(wanted, self.throws * len(self.strategies)))
