"""The model strategy's fallback: a compass search on the readings, for when the fit does not explain them.

It polls the neighbours of the best reading so far (tool0 one step along base x, y, z, and the hand tilted
one step about two axes across it), moves to the first that is reachable, and keeps whichever reading is
best by d / distance_scale + angle / angle_scale. A poll with no improvement halves the steps; below
the smallest steps the search restarts at the first ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .aim import Aim, Target
from .forward import Reading


@dataclass(frozen=True)
class SearchConfig:
    """Steps (m, rad) of the compass search and the weights of its objective (m, deg)."""

    step_m: float = 0.04
    step_rad: float = 0.08
    min_step_m: float = 0.005
    distance_scale_m: float = 0.05
    angle_scale_deg: float = 5.0
    max_tries: int = 100      # poll points tried for reachability per move before the search gives up


class LocalSearch:
    """A compass search over tool poses; ``observe`` each reading, ask ``next_target`` for the next move."""

    def __init__(self, config: SearchConfig = SearchConfig()):
        self.config = config
        self.best: Reading | None = None
        self.moves = 0

    def objective(self, reading: Reading) -> float:
        """d / distance_scale + angle / angle_scale: lower is nearer a catch."""
        c = self.config
        return reading.distance_m / c.distance_scale_m + reading.angle_deg / c.angle_scale_deg

    def start(self, readings: list) -> None:
        """Start around the best of ``readings``, at the first steps."""
        self.best = min(readings, key=self.objective)
        self.moves = 0
        self.step_m, self.step_rad = self.config.step_m, self.config.step_rad
        self._poll = self._neighbours()

    def observe(self, reading: Reading) -> None:
        """A reading after a search move: a better one becomes the centre of a new poll."""
        if self.objective(reading) < self.objective(self.best):
            self.best = reading
            self._poll = self._neighbours()

    def next_target(self, aim: Aim, q_now) -> Target | None:
        """The next reachable poll point (shrinking the steps as polls fail); None if nothing is reachable."""
        for _ in range(self.config.max_tries):
            if not self._poll:
                self._shrink()
            position, hand = self._poll.pop(0)
            target = aim.reach(position, hand, q_now)
            if target is not None:
                self.moves += 1
                return target
        return None

    def _shrink(self) -> None:
        c = self.config
        self.step_m, self.step_rad = self.step_m / 2, self.step_rad / 2
        if self.step_m < c.min_step_m:
            self.step_m, self.step_rad = c.step_m, c.step_rad
        self._poll = self._neighbours()

    def _neighbours(self) -> list:
        """(position, hand) one step from the best reading: +-x, +-y, +-z, and hand tilts across it.

        The steps for whichever error is the larger part of the objective come first.
        """
        c, best = self.config, self.best
        p, h = best.position, best.hand
        shifts = [(p + s * e, h) for e in np.eye(3) for s in (self.step_m, -self.step_m)]
        u = np.cross(h, [1.0, 0.0, 0.0] if abs(h[0]) < 0.9 else [0.0, 1.0, 0.0])
        u /= np.linalg.norm(u)
        tilts = [(p, np.cos(s) * h + np.sin(s) * axis) for axis in (u, np.cross(h, u))
                 for s in (self.step_rad, -self.step_rad)]
        angle_first = best.angle_deg / c.angle_scale_deg > best.distance_m / c.distance_scale_m
        return tilts + shifts if angle_first else shifts + tilts
