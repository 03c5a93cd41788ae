"""The arm interface a strategy is written against, and its in-process implementation.

A strategy sees only what a student's controller sees: its own moves and the feedback. The same
strategy runs over ROS (``ur10_catch.ros.arm_client.RosArm``) and in-process (``InProcessArm``).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from ..exceptions import Ur10CatchError
from ..robot.transforms import Pose, axis_rotation, matrix_to_quat, quat_to_matrix
from .feedback import Feedback, MoveResult
from .world import World

AXES = {"x": 0, "y": 1, "z": 2}
DIMENSIONS = {"roll": 0, "pitch": 1, "yaw": 2}
MOTIONS = ("move_j", "move_l")


class Arm(ABC):
    """Moves tool0 and reads the feedback. ``relative_motion`` picks what the relative helpers use."""

    relative_motion: str = "move_j"

    @abstractmethod
    def move_j_pose(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        """IK to the tool0 pose (base), then a joint move."""

    @abstractmethod
    def move_l(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        """tool0 along a straight line to the pose (base)."""

    @abstractmethod
    def move_joints(self, positions, speed_scale: float = 0.0) -> MoveResult:
        """Joint move to ``positions`` (rad, shoulder_pan ... wrist_3)."""

    @abstractmethod
    def feedback(self) -> Feedback:
        """The latest distance error (m), angular error (deg) and caught."""

    @abstractmethod
    def tool_pose(self) -> Pose:
        """tool0 in base now."""

    @abstractmethod
    def joints(self) -> np.ndarray:
        """Joint positions now (rad, shoulder_pan ... wrist_3)."""

    @abstractmethod
    def skip_throw(self) -> Feedback:
        """Give up on the current throw and have the simulation draw another."""

    @abstractmethod
    def wait_for_next_throw(self) -> Feedback:
        """After a catch: wait for the simulation's next throw and return its feedback."""

    def recover(self) -> None:
        """After a protective stop (motion rules ``real``): unlock the robot and play its program again, as the
        operator does. Arms that never meet one need not implement it."""
        raise Ur10CatchError(f"{type(self).__name__} cannot recover from a protective stop")

    def errors(self) -> tuple:
        """(distance error m, angular error deg)."""
        f = self.feedback()
        return f.distance_error_m, f.angular_error_deg

    def caught(self) -> bool:
        """Whether the current throw is caught."""
        return self.feedback().caught

    def move_relative(self, axis: str, distance_m: float) -> MoveResult:
        """Translate tool0 along base axis x, y or z by ``distance_m``, orientation kept."""
        pose = self.tool_pose()
        offset = np.zeros(3)
        offset[_lookup(AXES, axis)] = distance_m
        return self._move_to(Pose(pose.position + offset, pose.orientation))

    def rotate_relative(self, dimension: str, angle_rad: float) -> MoveResult:
        """Rotate tool0 about its own roll (x), pitch (y) or yaw (z) axis by ``angle_rad``, position kept."""
        pose = self.tool_pose()
        R = quat_to_matrix(pose.orientation) @ axis_rotation(_lookup(DIMENSIONS, dimension), angle_rad)
        return self._move_to(Pose(pose.position, matrix_to_quat(R)))

    def _move_to(self, pose: Pose) -> MoveResult:
        if self.relative_motion == "move_l":
            return self.move_l(pose)
        return self.move_j_pose(pose)


def checked_motion(motion: str) -> str:
    """``motion`` if it names a way to make relative moves (MOTIONS), else ValueError."""
    if motion not in MOTIONS:
        raise ValueError(f"relative_motion must be one of {MOTIONS}, got {motion!r}")
    return motion


def _lookup(table: dict, key: str) -> int:
    if key not in table:
        raise ValueError(f"unknown axis {key!r}: expected one of {', '.join(table)}")
    return table[key]


class InProcessArm(Arm):
    """The arm interface straight over a core World (no ROS): for tests, benchmarks and notebooks."""

    def __init__(self, world: World, relative_motion: str = "move_j"):
        self.world = world
        self.relative_motion = checked_motion(relative_motion)

    def move_j_pose(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self.world.move_j_pose(pose, speed_scale)

    def move_l(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self.world.move_l(pose, speed_scale)

    def move_joints(self, positions, speed_scale: float = 0.0) -> MoveResult:
        return self.world.move_joints(positions, speed_scale)

    def feedback(self) -> Feedback:
        return self.world.feedback

    def tool_pose(self) -> Pose:
        return self.world.pose

    def joints(self) -> np.ndarray:
        return self.world.joints.copy()

    def skip_throw(self) -> Feedback:
        return self.world.new_throw()

    def wait_for_next_throw(self) -> Feedback:
        self.world.sim_time_s += self.world.config.catch_pause_s
        return self.world.new_throw()

    def recover(self) -> None:
        """The operator's unlock and play, at once: in-process no wall time passes between throws."""
        self.world.robot.recover()
