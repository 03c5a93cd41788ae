"""Probe poses for the model strategy: the reading that would shrink the fit's uncertainty most.

Candidates are a grid of tool positions, each with a few hand directions, in the region every throw
falls through (in front of and below the launch box, where the UR10 reaches). A candidate is scored by
the D-optimal criterion of the fit linearised at its current best estimate (TrajectoryFit.information_gain);
the best-scoring one the arm reaches without collision is taken.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .aim import Aim, Target
from .fit import TrajectoryFit


@dataclass(frozen=True)
class ProbeConfig:
    """Probe candidates: each position of the grid xs x ys x zs (m, base) with each hand direction.

    ``initial`` probes are taken before the first catch attempt (0: the start reading is enough to aim
    at, and each failed catch attempt is itself a reading near the flight); later ones are taken when a
    fit is poor or its flight is out of reach. At most ``per_throw`` per throw. A candidate scores its
    information gain (nats) less ``travel_cost`` per rad of its largest joint change: cheap to reach.
    """

    xs_m: tuple = (-0.3, 0.0, 0.3)
    ys_m: tuple = (0.5, 0.8, 1.1)
    zs_m: tuple = (0.5, 0.9)
    hands: tuple = ((0.0, 0.0, -1.0), (0.0, 1.0, -1.0), (1.0, 0.0, -1.0))
    initial: int = 0
    per_throw: int = 6
    travel_cost: float = 0.5


class Probes:
    """Chooses the next probe among the candidates not yet visited this throw."""

    def __init__(self, config: ProbeConfig = ProbeConfig()):
        self.config = config
        c = config
        hands = [np.asarray(h, dtype=float) / np.linalg.norm(h) for h in c.hands]
        pairs = [(np.array(p, dtype=float), h) for p, h in itertools.product(
            itertools.product(c.xs_m, c.ys_m, c.zs_m), hands)]
        self.positions = np.array([p for p, _ in pairs])
        self.hands = np.array([h for _, h in pairs])
        self.reset()

    def reset(self) -> None:
        """A new throw: every candidate is available again."""
        self.used = np.zeros(len(self.positions), dtype=bool)   # visited, or found out of reach
        self.taken = 0

    @property
    def left(self) -> int:
        """Probes still allowed this throw."""
        return min(self.config.per_throw - self.taken, int((~self.used).sum()))

    def choose(self, fit: TrajectoryFit, aim: Aim, q_now) -> Target | None:
        """The unvisited candidate of best score that the arm reaches without collision, or None."""
        if self.left <= 0:
            return None
        q_now = np.asarray(q_now, dtype=float)
        gain = fit.information_gain(self.positions, self.hands)
        scored = []
        for i in np.flatnonzero(~self.used):
            solutions = aim.solutions(self.positions[i], self.hands[i], q_now)
            if not solutions:
                self.used[i] = True        # no IK solution within the joint limits: out of reach
                continue
            travel = float(np.max(np.abs(solutions[0] - q_now)))
            scored.append((gain[i] - self.config.travel_cost * travel, i))
        for _, i in sorted(scored, reverse=True):
            self.used[i] = True
            target = aim.reach(self.positions[i], self.hands[i], q_now)
            if target is not None:
                self.taken += 1
                return target
        return None
