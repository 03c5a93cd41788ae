"""The observation: ``state`` (``Observer``), one float32 Box whose fields (name, size, unit, bounds) are listed
in ``fields`` order; or ``history`` (``HistoryObserver``), the learned strategy's scale-free features of the
last moves' readings (ur10_catch.strategies.learned.features).

Every field is clipped into its bounds (noisy readings can stray below 0: they read 0). The hand vector is
the one the profile measures (``exact``: tool0's +z; ``coursework``: the staff node's -R^T z), in base.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from ..game.feedback import MoveResult
from ..game.world import World
from ..robot.kinematics import Ur10Model
from ..strategies.learned import features
from .config import EnvConfig


@dataclass(frozen=True)
class Field:
    """One observation field: its name, length, unit and bounds (low, high; per element)."""

    name: str
    size: int
    unit: str
    low: tuple
    high: tuple


def fields(config: EnvConfig, model: Ur10Model) -> tuple:
    """The observation's fields in order; positions are bounded by the arm's reach about the shoulder."""
    r, d = model.max_reach_m, config.max_distance_m
    return (
        Field("distance_error_m", 1, "m", (0.0,), (d,)),
        Field("angular_error_deg", 1, "deg", (0.0,), (180.0,)),
        Field("distance_change_m", 1, "m, by the previous move", (-d,), (d,)),
        Field("angle_change_deg", 1, "deg, by the previous move", (-180.0,), (180.0,)),
        Field("tool_position_m", 3, "m, tool0 in base", (-r, -r, model.d1 - r), (r, r, model.d1 + r)),
        Field("hand", 3, "unit vector, base", (-1.0,) * 3, (1.0,) * 3),
        Field("joints_rad", 6, "rad, shoulder_pan ... wrist_3", model.lower, model.upper),
        Field("previous_action", 6, "the last action, [-1, 1]", (-1.0,) * 6, (1.0,) * 6),
        Field("moves", 1, "moves so far this episode", (0.0,), (float(config.moves_observed_max),)),
    )


class Observer:
    """Builds the observation vector of a world after a move, and the Box it lies in."""

    def __init__(self, config: EnvConfig, model: Ur10Model):
        self.fields = fields(config, model)
        low = np.concatenate([f.low for f in self.fields])
        high = np.concatenate([f.high for f in self.fields])
        self.space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self.slices = {}
        start = 0
        for f in self.fields:
            self.slices[f.name] = slice(start, start + f.size)
            start += f.size

    def start(self, world: World) -> None:
        """A new episode in ``world`` (the state needs nothing kept)."""

    def moved(self, world: World, result: MoveResult) -> None:
        """One move made (the state needs nothing kept)."""

    def observe(self, world: World, change: tuple, previous_action: np.ndarray, moves: int) -> np.ndarray:
        """The observation now: the readings, their ``change`` (m, deg) by the previous move, the pose, the
        joints, ``previous_action`` and ``moves``, clipped into the Box."""
        feedback, pose = world.feedback, world.pose
        values = np.concatenate(([feedback.distance_error_m, feedback.angular_error_deg, *change], pose.position,
                                 world.profile.hand(pose), world.joints, previous_action, [moves]))
        return np.clip(values.astype(np.float32), self.space.low, self.space.high)

    def field(self, observation: np.ndarray, name: str) -> np.ndarray:
        """The named field of an observation vector."""
        return observation[self.slices[name]]


class HistoryObserver:
    """The learned strategy's features (``features.ReadingsHistory``) of the episode's readings so far, in a
    Box of ``features.SIZE`` float32 within +-``features.BOUND`` (they are clipped there where they are made)."""

    def __init__(self, budget_moves: int):
        self.history = features.ReadingsHistory(budget_moves)
        self.space = spaces.Box(-features.BOUND, features.BOUND, shape=(features.SIZE,), dtype=np.float32)

    def _reading(self, world: World, refused: bool = False) -> features.PoseReading:
        pose = world.pose
        return features.pose_reading(pose, world.profile.hand(pose), world.feedback, refused)

    def start(self, world: World) -> None:
        """A new episode: the arm's first reading."""
        self.history.start(self._reading(world))

    def moved(self, world: World, result: MoveResult) -> None:
        """The reading after one more move (and whether the world refused it)."""
        self.history.add(self._reading(world, refused=not result.success))

    def observe(self, world: World, change: tuple, previous_action: np.ndarray, moves: int) -> np.ndarray:
        """The features now (the arguments are the state's: the history holds what they say)."""
        return self.history.features()


def observer_for(config: EnvConfig, model: Ur10Model, budget_moves: int):
    """The observer ``config.observation`` names (state | history)."""
    if config.observation == "history":
        return HistoryObserver(budget_moves)
    return Observer(config, model)
