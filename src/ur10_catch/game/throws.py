"""The hidden throw: a drag-free parabola under gravity from a launch point until it meets the floor."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..exceptions import Ur10CatchError


@dataclass(frozen=True)
class Throw:
    """Launch point (m) and velocity (m/s) in base; the flight ends at z = 0."""

    launch_point: np.ndarray
    launch_velocity: np.ndarray
    gravity_mps2: float = 9.81

    @property
    def gravity(self) -> np.ndarray:
        """Acceleration vector (m/s^2)."""
        return np.array([0.0, 0.0, -self.gravity_mps2])

    @property
    def flight_time_s(self) -> float:
        """Time (s) at which the object reaches the floor."""
        return float(fall_time(self.launch_point[2], self.launch_velocity[2], self.gravity_mps2))

    def position(self, t):
        """Position (m) at time(s) t (s); t may be an array, giving n x 3."""
        t = np.asarray(t, dtype=float)[..., None]
        return self.launch_point + self.launch_velocity * t + 0.5 * self.gravity * t * t

    def velocity(self, t):
        """Velocity (m/s) at time(s) t (s)."""
        t = np.asarray(t, dtype=float)[..., None]
        return self.launch_velocity + self.gravity * t

    def as_array(self) -> np.ndarray:
        """[x0, y0, z0, vx, vy, vz]: the /debug/throw layout."""
        return np.concatenate([self.launch_point, self.launch_velocity])

    @staticmethod
    def from_array(values, gravity_mps2: float = 9.81) -> Throw:
        """The inverse of as_array."""
        v = np.asarray(values, dtype=float)
        return Throw(v[:3].copy(), v[3:6].copy(), gravity_mps2)


def fall_time(z0_m, vz_mps, gravity_mps2: float, to_height_m: float = 0.0):
    """Time (s) for an object launched at height z0 (m) with vertical speed vz (m/s, up positive) to come
    down to ``to_height_m``; 0 if it starts below. Arrays broadcast."""
    drop = np.maximum(np.asarray(z0_m, dtype=float) - to_height_m, 0.0)
    return (vz_mps + np.sqrt(np.maximum(vz_mps * vz_mps + 2.0 * gravity_mps2 * drop, 0.0))) / gravity_mps2


def launch_velocity(speed_mps, down_angle_deg, lateral_angle_deg) -> np.ndarray:
    """Velocity (m/s) from speed, angle below horizontal and heading turned about +z from +y.

    Arrays of equal shape broadcast: the result has one more axis, of length 3 (vx, vy, vz).
    """
    down, lateral = np.radians(down_angle_deg), np.radians(lateral_angle_deg)
    direction = np.stack([-np.sin(lateral) * np.cos(down), np.cos(lateral) * np.cos(down), -np.sin(down)],
                         axis=-1)
    return np.asarray(speed_mps, dtype=float)[..., None] * direction


class ThrowSampler:
    """Draws throws from a profile's ranges (uniformly), keeping only those ``is_acceptable`` accepts."""

    def __init__(self, profile, rng: np.random.Generator,
                 is_acceptable: Callable[[Throw], bool] = lambda throw: True, max_draws: int = 1000):
        """``profile``: a ``profiles.Profile`` (its ``draw`` and ranges)."""
        self.profile = profile
        self.rng = rng
        self.is_acceptable = is_acceptable
        self.max_draws = max_draws

    def draw_any(self) -> Throw:
        """One throw from the ranges, catchable or not."""
        return self.profile.draw(self.rng)

    def sample(self) -> Throw:
        """An acceptable throw; raises if none is found in ``max_draws`` draws (ranges out of reach)."""
        for _ in range(self.max_draws):
            throw = self.draw_any()
            if self.is_acceptable(throw):
                return throw
        raise Ur10CatchError(f"no catchable throw in {self.max_draws} draws: are the throw ranges reachable?")
