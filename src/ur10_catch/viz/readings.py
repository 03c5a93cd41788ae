"""The readings of the throw being worked on: what the feedback has said so far, for drawing it (RViz
markers in ``ros.markers``, PyBullet debug items in ``gui_drawing``)."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from ..game.feedback import Feedback
from ..game.profiles import Profile
from ..game.throws import Throw
from ..robot.transforms import Pose


@dataclass(frozen=True)
class ThrowReading:
    """One change of the simulation: throw id, the tool pose (base) and the feedback there."""

    throw_id: int
    pose: Pose
    feedback: Feedback


class ThrowReadings:
    """The last ``max_readings`` readings of the current throw (a bound, so a long throw does not flood a
    viewer) and its catch point; a reading of a new throw id starts afresh."""

    def __init__(self, max_readings: int = 200):
        self.throw_id = None
        self.readings: deque = deque(maxlen=max_readings)
        self.catch_point = None

    def add(self, reading: ThrowReading) -> bool:
        """Keep ``reading``; the first caught one of a throw is its catch point (m, base). True when it
        started a new throw."""
        new = reading.throw_id != self.throw_id
        if new:
            self.throw_id, self.catch_point = reading.throw_id, None
            self.readings.clear()
        self.readings.append(reading)
        if reading.feedback.caught and self.catch_point is None:
            self.catch_point = np.array(reading.pose.position, dtype=float)
        return new

    @property
    def latest(self) -> ThrowReading | None:
        return self.readings[-1] if self.readings else None


def angle_colour(angle_deg: float, worst_angle_deg: float = 90.0) -> tuple:
    """(r, g, b) in 0-1: green at 0 deg, yellow half way, red at ``worst_angle_deg`` and beyond; grey for NaN."""
    if not np.isfinite(angle_deg):
        return 0.5, 0.5, 0.5
    t = float(np.clip(angle_deg / worst_angle_deg, 0.0, 1.0))
    return min(1.0, 2.0 * t), min(1.0, 2.0 * (1.0 - t)), 0.0


def closest_on_flight(profile: Profile, throw: Throw, point, samples: int = 4000) -> tuple:
    """The flight's point (m) nearest ``point`` among about ``samples`` of the profile's flight targets,
    and the profile's direction of flight there (unit): all of the coursework profile's samples, the exact
    profile's curve to about a millimetre."""
    _, points, directions = profile.flight_targets(throw, samples)
    i = int(np.argmin(np.sum((points - np.asarray(point, dtype=float)) ** 2, axis=1)))
    direction = directions[i] / max(float(np.linalg.norm(directions[i])), 1e-12)
    return points[i], direction
