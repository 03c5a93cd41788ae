"""What the controller is told: the two errors and whether the throw is caught, and each move's result."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import CatchConfig
from .throws import Throw
from .transforms import Pose


@dataclass(frozen=True)
class Feedback:
    """Distance error (m), angular error (deg) and caught, for one tool pose and one throw."""

    distance_error_m: float
    angular_error_deg: float
    caught: bool


@dataclass(frozen=True)
class MoveResult:
    """The outcome of one move: success (False = refused, arm unmoved), why, feedback, pose, time (s)."""

    success: bool
    message: str
    feedback: Feedback
    pose: Pose
    joints: np.ndarray
    duration_s: float

    @property
    def caught(self) -> bool:
        return self.feedback.caught


def closest_time(throw: Throw, point) -> float:
    """The time (s) in [0, flight time] at which the object is nearest ``point`` (m), exactly.

    d/dt |p(t) - q|^2 = 0 is a cubic in t; its real roots in range and both end points are the candidates.
    """
    r = throw.launch_point - np.asarray(point, dtype=float)
    v, g = throw.launch_velocity, throw.gravity
    coeffs = [0.5 * g @ g, 1.5 * v @ g, v @ v + r @ g, r @ v]
    T = throw.flight_time_s
    roots = np.roots(coeffs)
    candidates = [0.0, T] + [z.real for z in roots if abs(z.imag) < 1e-9 and 0.0 < z.real < T]
    candidates = np.array(candidates)
    d2 = np.sum((throw.position(candidates) - point) ** 2, axis=1)
    return float(candidates[np.argmin(d2)])


def angle_deg(a, b) -> float:
    """Angle (deg) between two vectors."""
    c = np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def measure(throw: Throw, pose: Pose, config: CatchConfig) -> Feedback:
    """The feedback for tool0 at ``pose``: distance to the flight, hand-to-flight angle, caught."""
    t = closest_time(throw, pose.position)
    distance = float(np.linalg.norm(throw.position(t) - pose.position))
    angle = angle_deg(pose.hand, throw.velocity(t))
    caught = distance < config.distance_threshold_m and angle < config.angle_threshold_deg
    return Feedback(distance, angle, caught)
