"""The strategy contract (what the runner plays), and the tracked arm that counts a throw's moves and enforces
its move budget. Strategies import it as ur10_catch.strategies.base."""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Callable  # collections.abc.Callable is subscriptable only from Python 3.9

import numpy as np

from ..exceptions import Ur10CatchError
from ..robot.transforms import Pose
from .arm import Arm
from .feedback import Feedback, MoveResult

Log = Callable[[str], None]


class ThrowOver(Ur10CatchError):
    """Raised by a TrackedArm on a move asked for after the throw was caught or the budget ran out."""


class BudgetExhausted(ThrowOver):
    """The throw's move budget is spent."""


class ThrowCaught(ThrowOver):
    """The throw is already caught; no further move is made for it."""


class ProtectiveStopped(ThrowOver):
    """A protective stop ended the throw (motion rules ``real``): no move runs until the robot is unlocked."""


@dataclass
class MoveLog:
    """What one throw's moves did, in order: results, and the counts."""

    results: list = field(default_factory=list)
    refused: int = 0
    protective_stops: int = 0
    sim_time_s: float = 0.0
    move_wall_s: float = 0.0   # wall time inside the arm's move calls (the simulation's work, and ROS's)

    @property
    def moves(self) -> int:
        return len(self.results)


class TrackedArm(Arm):
    """Wraps an Arm for one throw: records every move and ends the throw at a catch, at the budget or at a
    protective stop."""

    def __init__(self, arm: Arm, max_moves: int):
        self.arm = arm
        self.max_moves = max_moves
        self.relative_motion = arm.relative_motion
        self.log = MoveLog()
        self.start = arm.feedback()

    @property
    def caught_throw(self) -> bool:
        return bool(self.log.results) and self.log.results[-1].caught

    def _tracked(self, move: Callable[[], MoveResult]) -> MoveResult:
        if self.caught_throw:
            raise ThrowCaught("the throw is caught")
        if self.log.moves >= self.max_moves:
            raise BudgetExhausted(f"move budget of {self.max_moves} spent")
        if self.log.protective_stops:
            raise ProtectiveStopped("a protective stop ended the throw")
        start = time.perf_counter()
        result = move()
        self.log.move_wall_s += time.perf_counter() - start
        self.log.results.append(result)
        self.log.refused += not result.success
        self.log.protective_stops += result.protective_stop
        self.log.sim_time_s += result.duration_s
        return result

    def move_j_pose(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self._tracked(lambda: self.arm.move_j_pose(pose, speed_scale))

    def move_l(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self._tracked(lambda: self.arm.move_l(pose, speed_scale))

    def move_joints(self, positions, speed_scale: float = 0.0) -> MoveResult:
        return self._tracked(lambda: self.arm.move_joints(positions, speed_scale))

    def feedback(self) -> Feedback:
        return self.log.results[-1].feedback if self.log.results else self.arm.feedback()

    def tool_pose(self) -> Pose:
        return self.log.results[-1].pose if self.log.results else self.arm.tool_pose()

    def joints(self) -> np.ndarray:
        return self.arm.joints()

    def skip_throw(self) -> Feedback:
        raise Ur10CatchError("a strategy does not choose the throw; the runner does")

    wait_for_next_throw = skip_throw

    def recover(self) -> None:
        raise Ur10CatchError("a strategy does not unlock the robot; the runner does, after the throw")


class Strategy(ABC):
    """A way to catch one throw through the Arm interface; ``catch`` returns or raises ThrowOver."""

    name: str = "strategy"

    def __init__(self, log: Log = print):
        self.log = log

    @abstractmethod
    def catch(self, arm: Arm) -> None:
        """Move the arm until the throw is caught (the arm's moves raise ThrowOver when it is over)."""

    def close(self) -> None:  # noqa: B027 (a hook with a default: most strategies hold nothing)
        """Release what the strategy holds (e.g. its own physics client); nothing here. One instance serves
        many throws, so close it once, when done with it."""

    def __enter__(self) -> Strategy:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()
