"""The learned strategy: the shipped policy (or another file's) played through the Arm, one move a reading.

Each throw starts where the policy was trained to start, the simulation's start joints (one joint move, unless
the arm is there already); then every move is the policy's action on the features of the readings so far,
scaled into a tool move (``steps.ScaledStep``, the scale the file was trained with), until the catch or the
move budget.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...config import EPISODE_MOVES, MOVE_BUDGET
from ...game.arm import Arm
from ...game.profiles import DEFAULT_PROFILE, Profile
from ...game.sim_config import SimConfig
from ..base import Log, Strategy, ThrowCaught
from . import features, policy
from .steps import ScaledStep

START_JOINTS_RAD = SimConfig().start_joints_rad   # the env's episodes start here
AT_START_RAD = 1e-3                                # joints within this of the start need no move (rad)


@dataclass(frozen=True)
class LearnedConfig:
    """``policy_file``: an .npz policy (policy.load), empty for the shipped one; ``budget_moves``: the moves the
    features count against (the env's episode length); ``max_moves``: the policy's moves a throw at most (the
    runner's budget ends it sooner); ``go_to_start``: begin each throw at ``start_joints_rad``."""

    profile: Profile = DEFAULT_PROFILE
    policy_file: str = ""
    budget_moves: int = EPISODE_MOVES
    max_moves: int = MOVE_BUDGET
    go_to_start: bool = True
    start_joints_rad: tuple = START_JOINTS_RAD


class LearnedStrategy(Strategy):
    """Moves tool0 by a numpy MLP's action on the readings' history (docs/learned.md)."""

    name = "learned"

    def __init__(self, config: LearnedConfig = LearnedConfig(), log: Log = print):
        super().__init__(log)
        self.config = config
        self.policy = policy.load(config.policy_file or None)
        self.step = ScaledStep.from_metadata(self.policy.metadata.get("step", {}))

    def catch(self, arm: Arm) -> None:
        try:
            self._go_to_start(arm)
            history = features.ReadingsHistory(self.config.budget_moves)
            history.start(self._reading(arm))
            for _ in range(self.config.max_moves):
                now = history.now
                action = self.policy.act(history.features())
                result = arm.move_j_pose(self.step.target(now.pose, now.distance_m, now.angle_deg, action))
                history.add(self._reading(arm, refused=not result.success))
                if result.caught:
                    self.log(f"CAUGHT after {history.moves} policy moves")
                    return
            self.log(f"GIVING UP after {history.moves} policy moves")
        except ThrowCaught:
            pass

    def _go_to_start(self, arm: Arm) -> None:
        start = np.asarray(self.config.start_joints_rad, dtype=float)
        offsets = np.abs(np.asarray(arm.joints(), dtype=float) - start)
        if self.config.go_to_start and not np.all(offsets <= AT_START_RAD):   # unknown joints (NaN): move
            arm.move_joints(start)

    def _reading(self, arm: Arm, refused: bool = False) -> features.PoseReading:
        pose = arm.tool_pose()
        return features.pose_reading(pose, self.config.profile.hand(pose), arm.feedback(), refused)
