"""Configuration records with their defaults (units in the names); ROS params fill these in the node.
The simulation's whole configuration, which also holds a throw model (a game object), is game.sim_config's
SimConfig: this module imports no layer folder.

Sources: the throw ranges, g and the catch thresholds are the coursework's; the motion defaults are
URScript's movej / movel defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from .exceptions import ConfigError

# A throw's move budget: when it is spent, the throw is a miss (the controller's, the bench's, the model's cap).
MOVE_BUDGET = 300
# The report's restart point (moves): the Gymnasium env's episode length, the horizon the learned policy was
# trained on (its features count the moves against it).
EPISODE_MOVES = 100


def _check_range(name: str, bounds: tuple) -> None:
    low, high = bounds
    if not low <= high:
        raise ConfigError(f"{name}: lower bound {low} is above upper bound {high}")


@dataclass(frozen=True)
class ThrowConfig:
    """Ranges the hidden throw is drawn from (uniformly), base frame."""

    x_range_m: tuple = (-0.2, 0.2)
    y_range_m: tuple = (0.3, 0.7)
    z_range_m: tuple = (1.3, 1.7)
    speed_range_mps: tuple = (0.1, 1.5)
    down_angle_range_deg: tuple = (0.0, 45.0)        # below horizontal
    lateral_angle_range_deg: tuple = (-15.0, 15.0)   # about +z, from the forward +y heading
    gravity_mps2: float = 9.81

    def __post_init__(self):
        for f in fields(self):
            if "range" in f.name:
                _check_range(f.name, getattr(self, f.name))
        if self.gravity_mps2 <= 0:
            raise ConfigError("gravity_mps2 must be positive")


@dataclass(frozen=True)
class CatchConfig:
    """A throw is caught when both errors are below these at once."""

    distance_threshold_m: float = 0.05
    angle_threshold_deg: float = 5.0
    distance_only: bool = False     # the course's distance-only mode: the angle is reported, not required
    on_move: bool = True            # a move that ends caught counts the catch; False: only ball_traj does (the
                                    # staff node's rule: a throw is caught when the controller asks about it)

    def __post_init__(self):
        for name in ("distance_threshold_m", "angle_threshold_deg"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"{name} must be above 0, got {getattr(self, name)}")


def standard_deviation(value, name: str) -> float:
    """``value`` as a noise level: a finite number >= 0; ConfigError naming ``name`` otherwise. The one check of
    a noise level, for NoiseConfig, the ROS params and the bench's sweep alike."""
    if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise ConfigError(f"{name} must be a finite standard deviation >= 0, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class NoiseConfig:
    """Sensor noise: zero-mean Gaussian added to every reading the controller is told (a reading may thus be
    slightly negative); the catch is decided on the true errors. Standard deviations; 0 = exact readings."""

    distance_m: float = 0.0     # of the distance error (m)
    angle_deg: float = 0.0      # of the angular error (deg)

    def __post_init__(self):
        for name in ("distance_m", "angle_deg"):
            standard_deviation(getattr(self, name), f"noise {name}")

    @property
    def enabled(self) -> bool:
        return self.distance_m > 0 or self.angle_deg > 0


@dataclass(frozen=True)
class MotionConfig:
    """Move timing (URScript defaults, scaled by speed_scale) and path-check resolution."""

    joint_speed_radps: float = 1.05
    joint_accel_radps2: float = 1.4
    linear_speed_mps: float = 0.25
    linear_accel_mps2: float = 1.2
    linear_rot_speed_radps: float = 1.05     # tool rotation speed bound for move_l
    linear_rot_accel_radps2: float = 1.4
    check_step_rad: float = 0.05             # largest joint change between collision checks of a path
    line_step_m: float = 0.01                # move_l interpolation: translation per IK sample
    line_step_rad: float = 0.035             # move_l interpolation: rotation per IK sample
    max_line_joint_step_rad: float = 0.25    # a larger jump between move_l samples is a wrist flip
    speed_scale_range: tuple = (0.01, 10.0)  # accepted speed_scale values (0 also: the default); speeds
                                             # above the joint velocity limits are capped at them anyway
    # The simulated clock stays finite: a move planned to take longer than this (s; a huge t, or a and v so
    # small that it would never end) is refused, and so is a URScript sleep longer than max_sleep_s (s).
    max_move_s: float = 3600.0
    max_sleep_s: float = 3600.0


@dataclass(frozen=True)
class ReachConfig:
    """How catch configurations are searched: points along the flight and hand rolls per point."""

    samples_along_flight: int = 24
    rolls: int = 8


__all__ = ["MOVE_BUDGET", "ThrowConfig", "CatchConfig", "NoiseConfig", "MotionConfig", "ReachConfig",
           "standard_deviation"]
