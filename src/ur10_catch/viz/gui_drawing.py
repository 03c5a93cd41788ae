"""The readings drawn in PyBullet's GUI with debug items, as the RViz markers draw them (ros.markers).

Each reading is a sphere of radius the distance error around the tool (three great circles of dots,
coloured from green to red by the angular error), joined to the last by the tool path; the hand vector is
a line from the tool, the latest errors a caption. With the throw revealed: the flight, its closest point
to the tool and the direction of flight there. A new throw clears the drawing. Headless, every call is a
no-op of PyBullet's, so the same code runs either way.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from ..game.profiles import Profile
from ..game.throws import Throw
from ..robot.bullet import BulletScene
from .readings import ThrowReading, ThrowReadings, angle_colour, closest_on_flight

PATH_RGB, HAND_RGB, FLIGHT_RGB, CLOSEST_RGB, CATCH_RGB = (0.1, 0.3, 1.0), (0.1, 0.6, 1.0), (0.0, 0.0, 0.0), \
    (1.0, 0.0, 1.0), (1.0, 0.75, 0.0)


@dataclass(frozen=True)
class DrawingOptions:
    """Readings kept per throw, dots per great circle, sizes (px), the hand's length (m), the angle (deg)
    drawn fully red, the flight's segments."""

    max_readings: int = 200
    circle_dots: int = 60
    dot_px: float = 3.0
    line_px: float = 3.0
    hand_length_m: float = 0.3
    worst_angle_deg: float = 90.0
    flight_segments: int = 60


def sphere_dots(centre, radius_m: float, count: int) -> np.ndarray:
    """Dots (3 count x 3, m) on the three great circles of a sphere, about the x, y and z axes."""
    a = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
    c, s, z = np.cos(a), np.sin(a), np.zeros(count)
    rings = np.vstack([np.stack([c, s, z], 1), np.stack([c, z, s], 1), np.stack([z, c, s], 1)])
    return np.asarray(centre, dtype=float) + radius_m * rings


class GuiDrawing:
    """Draws each reading as it comes, keeping at most ``max_readings`` readings' items per throw."""

    def __init__(self, scene: BulletScene, profile: Profile, options: DrawingOptions = DrawingOptions()):
        self.scene, self.profile, self.options = scene, profile, options
        self.readings = ThrowReadings(options.max_readings)
        self._items: deque = deque()     # per reading kept: its items' ids
        self._live = {}                  # name -> id of the items moved with every reading

    def show(self, reading: ThrowReading, throw: Throw | None = None) -> None:
        """Draw ``reading``; ``throw``: the hidden throw, drawn only when revealed (~reveal_throw)."""
        previous = self.readings.latest
        if self.readings.add(reading):
            self.scene.clear_debug()
            self._items.clear()
            self._live = {}
            previous = None
            if throw is not None:
                self._flight(throw)
        elif len(self._items) == self.options.max_readings:
            for item in self._items.popleft():
                self.scene.remove_debug(item)
        self._items.append(self._reading(reading, previous))
        self._latest(reading, throw)

    def _reading(self, reading: ThrowReading, previous: ThrowReading | None) -> list:
        o, f, at = self.options, reading.feedback, reading.pose.position
        radius = f.distance_error_m if np.isfinite(f.distance_error_m) else 0.0
        items = [self.scene.debug_points(sphere_dots(at, radius, o.circle_dots),
                                         angle_colour(f.angular_error_deg, o.worst_angle_deg), o.dot_px)]
        if previous is not None:
            items.append(self.scene.debug_line(previous.pose.position, at, PATH_RGB, o.line_px))
        return items

    def _latest(self, reading: ThrowReading, throw: Throw | None) -> None:
        """Move the hand line, the caption, and with the throw revealed the closest point and direction."""
        o, f, at = self.options, reading.feedback, np.asarray(reading.pose.position, dtype=float)
        tip = at + o.hand_length_m * self.profile.hand(reading.pose)
        self._replace("hand", lambda r: self.scene.debug_line(at, tip, HAND_RGB, o.line_px + 1, replace=r))
        caption = f"throw {reading.throw_id}: {f.distance_error_m:.3f} m, {f.angular_error_deg:.1f} deg"
        caption += "  CAUGHT" if f.caught else ""
        self._replace("text", lambda r: self.scene.debug_text(caption, at + (0.0, 0.0, 0.12), (0, 0, 0), replace=r))
        if throw is not None:
            point, direction = closest_on_flight(self.profile, throw, at)
            end = point + o.hand_length_m * direction
            self._replace("closest", lambda r: self.scene.debug_line(at, point, CLOSEST_RGB, 1.0, replace=r))
            self._replace("direction", lambda r: self.scene.debug_line(point, end, CLOSEST_RGB, o.line_px + 1,
                                                                       replace=r))
        if self.readings.catch_point is not None and "catch" not in self._live:
            self._live["catch"] = self.scene.debug_points(sphere_dots(self.readings.catch_point, 0.06, 24),
                                                          CATCH_RGB, o.dot_px + 3)

    def _replace(self, name: str, draw) -> None:
        self._live[name] = draw(self._live.get(name, -1))

    def _flight(self, throw: Throw) -> None:
        points = throw.position(np.linspace(0.0, throw.flight_time_s, self.options.flight_segments + 1))
        for a, b in zip(points[:-1], points[1:]):
            self.scene.debug_line(a, b, FLIGHT_RGB, self.options.line_px)
