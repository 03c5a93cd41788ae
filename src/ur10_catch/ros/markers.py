"""RViz markers of a throw being worked on: what the feedback says, drawn in ``base``.

Each reading (tool position, distance error, angular error) is a translucent sphere of radius the distance
error centred on the tool, so the hidden flight touches every sphere; its colour runs from green (hand
along the flight) to red (``worst_angle_deg`` off or more); the latest is drawn more opaque. Beside them:
the tool's path, the hand vector as an arrow, a catch marker, and with ``reveal_throw`` the flight, its
closest point to the tool and the profile's direction of flight there. Pure message building from core
values: no master is needed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import Point, Quaternion, Vector3
from geometry_msgs.msg import Pose as PoseMsg
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from ..game.profiles import Profile
from ..game.throws import Throw
from ..robot.kinematics import BASE_FRAME as FRAME
from ..viz.readings import ThrowReading, ThrowReadings, angle_colour, closest_on_flight


@dataclass(frozen=True)
class MarkerOptions:
    """Sizes (m), alphas (0-1), the angle (deg) drawn fully red, and the samples of the flight and of the
    closest-point search."""

    path_width_m: float = 0.008
    tool_dot_m: float = 0.02
    sphere_alpha: float = 0.08
    latest_alpha: float = 0.35
    hand_length_m: float = 0.3
    arrow_shaft_m: float = 0.015
    catch_size_m: float = 0.1
    worst_angle_deg: float = 90.0
    flight_samples: int = 120
    closest_samples: int = 4000


def catch_markers(state: ThrowReadings, profile: Profile, stamp, throw: Throw | None = None,
                  o: MarkerOptions = MarkerOptions()) -> MarkerArray:
    """The whole picture of the current throw: a DELETEALL first (the last throw's markers go), then the
    reading spheres, tool dots, path, hand arrow, catch marker and, with ``throw`` (reveal_throw), the flight,
    its closest point and the direction there. Ids are stable per namespace within a throw."""
    header = Header(stamp=stamp, frame_id=FRAME)
    markers = [Marker(header=header, action=Marker.DELETEALL)]
    readings = list(state.readings)
    for i, r in enumerate(readings):
        markers.append(_reading_sphere(header, i, r, o, latest=i == len(readings) - 1))
    if readings:
        latest = readings[-1].pose
        markers.append(_points(header, "tool", Marker.SPHERE_LIST, [r.pose.position for r in readings],
                               o.tool_dot_m, (0.1, 0.3, 1.0, 1.0)))
        if len(readings) > 1:
            markers.append(_points(header, "path", Marker.LINE_STRIP, [r.pose.position for r in readings],
                                   o.path_width_m, (0.1, 0.3, 1.0, 0.9)))
        markers.append(_arrow(header, "hand", latest.position, profile.hand(latest), o, (0.2, 0.6, 1.0, 1.0)))
        if throw is not None:
            markers.extend(_revealed(header, profile, throw, latest.position, o))
    if state.catch_point is not None:
        markers.append(_sphere(header, "catch", 0, state.catch_point, o.catch_size_m / 2, (1.0, 0.85, 0.0, 0.9)))
    return MarkerArray(markers=markers)


def _revealed(header, profile: Profile, throw: Throw, tool_position, o: MarkerOptions) -> list:
    flight = throw.position(np.linspace(0.0, throw.flight_time_s, o.flight_samples))
    point, direction = closest_on_flight(profile, throw, tool_position, o.closest_samples)
    return [_points(header, "flight", Marker.LINE_STRIP, flight, o.path_width_m, (0.0, 0.0, 0.0, 0.9)),
            _sphere(header, "closest", 0, point, o.tool_dot_m, (1.0, 0.0, 1.0, 1.0)),
            _arrow(header, "direction", point, direction, o, (1.0, 0.0, 1.0, 1.0))]


def _reading_sphere(header, index: int, reading: ThrowReading, o: MarkerOptions, latest: bool) -> Marker:
    """A sphere of radius the distance error (m) at the tool, coloured by the angular error."""
    f = reading.feedback
    radius = float(f.distance_error_m) if np.isfinite(f.distance_error_m) else 0.0
    rgba = angle_colour(f.angular_error_deg, o.worst_angle_deg) + (o.latest_alpha if latest else o.sphere_alpha,)
    return _sphere(header, "latest" if latest else "readings", index, reading.pose.position, radius, rgba)


def _sphere(header, ns: str, index: int, centre, radius_m: float, rgba) -> Marker:
    marker = _marker(header, ns, index, Marker.SPHERE, rgba)
    marker.pose = _at(centre)
    marker.scale = Vector3(2.0 * radius_m, 2.0 * radius_m, 2.0 * radius_m)
    return marker


def _points(header, ns: str, kind: int, points, width_m: float, rgba) -> Marker:
    marker = _marker(header, ns, 0, kind, rgba)
    marker.pose = _at((0.0, 0.0, 0.0))
    marker.points = [Point(*(float(v) for v in p)) for p in points]
    marker.scale = Vector3(width_m, width_m, width_m)
    return marker


def _arrow(header, ns: str, start, direction, o: MarkerOptions, rgba) -> Marker:
    """An arrow from ``start`` (m) along ``direction`` (unit), ``hand_length_m`` long."""
    marker = _marker(header, ns, 0, Marker.ARROW, rgba)
    marker.pose = _at((0.0, 0.0, 0.0))
    tip = np.asarray(start, dtype=float) + o.hand_length_m * np.asarray(direction, dtype=float)
    marker.points = [Point(*(float(v) for v in start)), Point(*(float(v) for v in tip))]
    marker.scale = Vector3(o.arrow_shaft_m, 2.0 * o.arrow_shaft_m, 3.0 * o.arrow_shaft_m)
    return marker


def _marker(header, ns: str, index: int, kind: int, rgba) -> Marker:
    return Marker(header=header, ns=ns, id=index, type=kind, action=Marker.ADD,
                  color=ColorRGBA(*(float(c) for c in rgba)), frame_locked=False)


def _at(position) -> PoseMsg:
    return PoseMsg(position=Point(*(float(v) for v in position)), orientation=Quaternion(0.0, 0.0, 0.0, 1.0))
