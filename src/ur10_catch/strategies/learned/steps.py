"""What the learned policy's action means: six numbers in [-1, 1] scaled by the readings into one tool move.

a[0:3] moves tool0 along base x, y, z by a * gain * the distance reading, a[3:6] turns it about base axes by
the rotation vector a * gain * the angle reading (rad), each reading held within its bounds: a policy that
has found the direction to the flight reaches it in one move from afar and does not overshoot near it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...exceptions import ConfigError
from ...robot.transforms import Pose, quat_product, rotvec_to_quat

ACTION_SIZE = 6


@dataclass(frozen=True)
class ScaledStep:
    """The action's scale: a move of at most ``move_gain`` x the distance reading held in ``distance_bounds_m``
    (m), a turn of at most ``turn_gain`` x the angle reading held in ``angle_bounds_deg`` (deg)."""

    move_gain: float = 1.5
    distance_bounds_m: tuple = (0.01, 0.3)
    turn_gain: float = 1.5
    angle_bounds_deg: tuple = (1.0, 45.0)

    def __post_init__(self):
        for name in ("move_gain", "turn_gain"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ConfigError(f"{name} must be a finite number above 0, got {value!r}")
        for name in ("distance_bounds_m", "angle_bounds_deg"):
            bounds = tuple(getattr(self, name))
            if not (len(bounds) == 2 and all(math.isfinite(b) for b in bounds) and 0 < bounds[0] <= bounds[1]):
                raise ConfigError(f"{name} must be (low, high) with 0 < low <= high, got {getattr(self, name)!r}")
            object.__setattr__(self, name, tuple(float(b) for b in bounds))   # a JSON list becomes a tuple

    @staticmethod
    def from_metadata(fields: dict) -> ScaledStep:
        """The step a policy file's metadata names (its ``step`` object); ConfigError for an unknown field."""
        try:
            return ScaledStep(**fields)
        except TypeError as error:
            raise ConfigError(f"a policy file's step has fields this package does not know: {error}") from error

    def target(self, pose: Pose, distance_m: float, angle_deg: float, action) -> Pose:
        """tool0's target pose for ``action`` (clipped to [-1, 1]) from ``pose`` with these readings."""
        a = np.clip(np.asarray(action, dtype=float).reshape(ACTION_SIZE), -1.0, 1.0)
        reach_m = self.move_gain * float(np.clip(distance_m, *self.distance_bounds_m))
        turn_rad = self.turn_gain * np.radians(float(np.clip(angle_deg, *self.angle_bounds_deg)))
        turn = rotvec_to_quat(a[3:] * turn_rad)
        return Pose(np.asarray(pose.position, dtype=float) + a[:3] * reach_m,
                    np.array(quat_product(turn.tolist(), np.asarray(pose.orientation, dtype=float).tolist())))
