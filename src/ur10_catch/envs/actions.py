"""The action: six numbers in [-1, 1] (values beyond are clipped), scaled by ``ActionScale`` into one move.

``tool``: tool0 moves by a[0:3] * tool_step_m (m) along base x, y, z and turns by the rotation vector
a[3:6] * tool_turn_rad (rad) about its own axes (roll, pitch, yaw), like the coursework's relative
helpers combined into one joint move to the pose (IK nearest the current joints). ``joints``: the joints
(shoulder_pan ... wrist_3) turn by a * joint_step_rad (rad). ``scaled``: tool0 moves and turns about base
axes in proportion to the readings (ur10_catch.strategies.learned.steps, the learned strategy's action). A
move the world refuses leaves the arm as it was.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from ..game.feedback import MoveResult
from ..game.world import World
from ..robot.transforms import Pose, quat_product, rotvec_to_quat
from .config import ActionScale

ACTION_SIZE = 6


def action_space() -> spaces.Box:
    """The normalised action Box, [-1, 1]^6 (float32)."""
    return spaces.Box(-1.0, 1.0, shape=(ACTION_SIZE,), dtype=np.float32)


def checked_action(action) -> np.ndarray:
    """The action as six floats clipped to [-1, 1]; ValueError (before anything moves) for another shape or
    NaN / infinite numbers: no move could mean them."""
    a = np.asarray(action, dtype=float).reshape(-1)
    if a.shape != (ACTION_SIZE,):
        raise ValueError(f"an action has {ACTION_SIZE} numbers, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"the action contains NaN or infinite numbers: {a.tolist()}")
    return np.clip(a, -1.0, 1.0)


def tool_target(pose: Pose, action: np.ndarray, scale: ActionScale) -> Pose:
    """tool0's target: ``pose`` shifted by a[0:3] * tool_step_m in base and turned by a[3:6] * tool_turn_rad
    about its own axes (the turn's quaternion multiplied on the right)."""
    turn = rotvec_to_quat(action[3:] * scale.tool_turn_rad)
    return Pose(pose.position + action[:3] * scale.tool_step_m,
                np.array(quat_product(pose.orientation.tolist(), turn.tolist())))


def apply(world: World, control: str, action: np.ndarray, scale: ActionScale) -> MoveResult:
    """Make the move that ``action`` (checked) asks for under ``control`` (tool | joints | scaled)."""
    if control == "tool":
        return world.move_j_pose(tool_target(world.pose, action, scale))
    if control == "scaled":
        f = world.feedback
        return world.move_j_pose(scale.scaled.target(world.pose, f.distance_error_m, f.angular_error_deg, action))
    return world.move_joints(world.joints + action * scale.joint_step_rad)
