"""What the controller is told: the two errors and whether the throw is caught, and each move's result."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .throws import Throw, fall_time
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


def cubic_real_roots(a, b, c) -> np.ndarray:
    """Real roots (3 x ...; NaN where absent) of t^3 + a t^2 + b t + c, in closed form, Newton-polished."""
    p = b - a * a / 3.0
    q = (2.0 * a * a / 27.0 - b / 3.0) * a + c
    disc = q * q / 4.0 + p * p * p / 27.0
    three = disc < 0.0                                   # implies p < 0: three real roots (trigonometric)
    sq = np.sqrt(np.abs(disc))
    one = np.cbrt(-q / 2.0 + sq) + np.cbrt(-q / 2.0 - sq)
    m = 2.0 * np.sqrt(np.maximum(-p / 3.0, 0.0))
    phase = np.arccos(np.clip(3.0 * q / np.where(three, p * m, 1.0), -1.0, 1.0)) / 3.0
    s = np.empty((3,) + np.shape(b))
    s[0] = np.where(three, m * np.cos(phase), one)
    s[1] = np.where(three, m * np.cos(phase - 2.0 * np.pi / 3.0), np.nan)
    s[2] = np.where(three, m * np.cos(phase - 4.0 * np.pi / 3.0), np.nan)
    t = s - a / 3.0
    f = ((t + a) * t + b) * t + c
    df = (3.0 * t + 2.0 * a) * t + b
    return t - f / np.where(np.abs(df) > 1e-12, df, np.inf)


def closest_approach(launch_points, velocities, gravity_mps2: float, points) -> tuple:
    """For M throws and N points: the closest times (M x N, s) and distances (M x N, m), exactly.

    Launch points (M x 3, m) and velocities (M x 3, m/s) in base, points N x 3 (m). d/dt |p(t) - q|^2 = 0
    is a cubic in t; its real roots in (0, flight time) and both end points are the candidates.
    """
    g = gravity_mps2
    p0, v = np.atleast_2d(launch_points), np.atleast_2d(velocities)
    vx, vy, vz = v[:, 0:1], v[:, 1:2], v[:, 2:3]                                     # M x 1, m/s
    q = np.atleast_2d(np.asarray(points, dtype=float))
    rx, ry, rz = p0[:, 0:1] - q[:, 0], p0[:, 1:2] - q[:, 1], p0[:, 2:3] - q[:, 2]   # M x N, m
    T = fall_time(p0[:, 2:3], vz, g)                                                 # flight time, M x 1
    times = np.zeros((5,) + rx.shape)
    times[1] = T
    # The cubic divided by its leading coefficient g^2 / 2 (gravity (0, 0, -g)).
    roots = cubic_real_roots(-3.0 * vz / g, 2.0 * (vx * vx + vy * vy + vz * vz - g * rz) / (g * g),
                             2.0 * (rx * vx + ry * vy + rz * vz) / (g * g))
    times[2:] = np.where((roots > 0.0) & (roots < T), roots, 0.0)
    ox, oy = rx + vx * times, ry + vy * times
    oz = rz + (vz - 0.5 * g * times) * times
    d2 = ox * ox + oy * oy + oz * oz                                                  # 5 x M x N
    best = np.argmin(d2, axis=0)
    return np.choose(best, times), np.sqrt(np.min(d2, axis=0))


def errors(launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """Distance errors (M x N, m) and angular errors (M x N, deg) of M throws at N tool poses.

    Tool positions and hand vectors (unit) are N x 3, base; the angle is the hand's to the flight
    direction at the closest point. One throw at one pose (every move's feedback) goes through
    ``errors_one``, in scalar math.
    """
    if np.size(launch_points) == 3 and np.size(points) == 3 and np.size(hands) == 3 and np.size(velocities) == 3:
        d, a = errors_one(*(np.asarray(x, dtype=float).reshape(3).tolist()
                            for x in (launch_points, velocities, points, hands)), float(gravity_mps2))
        return np.array([[d]]), np.array([[a]])
    return errors_array(launch_points, velocities, gravity_mps2, points, hands)


def errors_one(p0: list, v: list, q: list, h: list, g: float) -> tuple:
    """errors() for one throw (launch point p0 m, velocity v m/s) at one tool position q (m) with hand h,
    as floats (m, deg): the same IEEE operations in the same order as the arrays', so bit for bit equal."""
    vx, vy, vz = v
    rx, ry, rz = p0[0] - q[0], p0[1] - q[1], p0[2] - q[2]
    T = float(fall_time(p0[2], vz, g))
    roots = _cubic_roots_one(-3.0 * vz / g, 2.0 * (vx * vx + vy * vy + vz * vz - g * rz) / (g * g),
                             2.0 * (rx * vx + ry * vy + rz * vz) / (g * g))
    best_t, best_d2 = 0.0, math.inf
    for t in (0.0, T, *(r if 0.0 < r < T else 0.0 for r in roots)):
        ox, oy = rx + vx * t, ry + vy * t
        oz = rz + (vz - 0.5 * g * t) * t
        d2 = ox * ox + oy * oy + oz * oz
        if d2 < best_d2:   # the first least, as argmin
            best_t, best_d2 = t, d2
    wz = vz - g * best_t
    speed = math.sqrt(vx * vx + vy * vy + wz * wz)
    if speed == 0.0:   # no flight direction: NaN (or +-inf), as numpy's division gives it
        with np.errstate(divide="ignore", invalid="ignore"):
            cos = float(np.float64(vx * h[0] + vy * h[1] + wz * h[2]) / speed)
    else:
        cos = (vx * h[0] + vy * h[1] + wz * h[2]) / speed
    return math.sqrt(best_d2), float(np.degrees(math.acos(min(max(cos, -1.0), 1.0))))


def _cubic_roots_one(a: float, b: float, c: float) -> tuple:
    """cubic_real_roots for one cubic, as floats (NaN where absent)."""
    p = b - a * a / 3.0
    q = (2.0 * a * a / 27.0 - b / 3.0) * a + c
    disc = q * q / 4.0 + p * p * p / 27.0
    if disc < 0.0:
        m = 2.0 * math.sqrt(max(-p / 3.0, 0.0))
        phase = math.acos(min(max(3.0 * q / (p * m), -1.0), 1.0)) / 3.0
        s = (m * math.cos(phase), m * math.cos(phase - 2.0 * np.pi / 3.0), m * math.cos(phase - 4.0 * np.pi / 3.0))
    else:
        sq = math.sqrt(abs(disc))
        s = (math.cbrt(-q / 2.0 + sq) + math.cbrt(-q / 2.0 - sq), math.nan, math.nan)
    out = []
    for root in s:
        t = root - a / 3.0
        f = ((t + a) * t + b) * t + c
        df = (3.0 * t + 2.0 * a) * t + b
        out.append(t - f / (df if abs(df) > 1e-12 else math.inf))
    return tuple(out)


def errors_array(launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """errors() for arrays of throws and poses."""
    t, distance = closest_approach(launch_points, velocities, gravity_mps2, points)
    v = np.atleast_2d(velocities)
    vx, vy, wz = v[:, 0:1], v[:, 1:2], v[:, 2:3] - gravity_mps2 * t
    h = np.atleast_2d(np.asarray(hands, dtype=float))
    cos = (vx * h[:, 0] + vy * h[:, 1] + wz * h[:, 2]) / np.sqrt(vx * vx + vy * vy + wz * wz)
    return distance, np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def closest_time(throw: Throw, point) -> float:
    """The time (s) in [0, flight time] at which the object is nearest ``point`` (m), exactly."""
    t, _ = closest_approach(throw.launch_point, throw.launch_velocity, throw.gravity_mps2, point)
    return float(t[0, 0])
