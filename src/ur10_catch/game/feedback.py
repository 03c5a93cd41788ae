"""What the controller is told: the two errors and whether the throw is caught, and each move's result."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..backports import cbrt
from ..config import CatchConfig
from ..robot.transforms import Pose
from .throws import fall_time

# Throws x poses per block of errors_grid, so that a block's M x N temporaries (8 bytes an element) stay in
# the cache. Measured (best of 5, tools/speed.py errors' inputs): 250 x 160 took 7.5 ms in blocks of 10240,
# 8.0 of 8192, 8.8 of 12288, 10.3 of 16384; 60000 x 1 11.4 ms in blocks of 10240, 12.2 of 8192, 10.7 of 16384.
BLOCK_ELEMENTS = 10240


@dataclass(frozen=True)
class Feedback:
    """Distance error (m), angular error (deg) and caught, for one tool pose and one throw."""

    distance_error_m: float
    angular_error_deg: float
    caught: bool


REFUSED_PREFIX = "refused: "   # a refused move's message: this, then its reason


@dataclass(frozen=True)
class MoveResult:
    """The outcome of one move: success (False: refused, the arm unmoved, or protective-stopped, the arm where
    it stopped), the feedback, pose and joints after it, its time (s); for a move that failed its ``reason``,
    for a move executed under URSim's motion rules what a real UR10 would have hit (``warning``, else "");
    ``protective_stop``: a real UR10's rules stopped it at a contact, and the robot stays stopped."""

    success: bool
    feedback: Feedback
    pose: Pose
    joints: np.ndarray
    duration_s: float
    reason: str = ""
    warning: str = ""
    protective_stop: bool = False

    @property
    def caught(self) -> bool:
        return self.feedback.caught

    @property
    def message(self) -> str:
        """The one-line outcome the services answer with: "refused: <reason>", "caught" or "moved"."""
        if not self.success:
            return f"{REFUSED_PREFIX}{self.reason}"
        return "caught" if self.caught else "moved"


def caught(distance_m, angle_deg, catch: CatchConfig):
    """The catch rule, the one place it is written: both errors (m, deg) strictly under ``catch``'s thresholds
    at once, or the distance alone in the course's distance-only mode. NaN errors are never a catch. Floats
    give a bool; arrays (broadcast) give a bool array, element by element (``&`` and ``|``, not ``and``/``or``,
    so that both work)."""
    return (distance_m < catch.distance_threshold_m) & (catch.distance_only | (angle_deg < catch.angle_threshold_deg))


def feedback_of(distance_m: float, angle_deg: float, catch: CatchConfig) -> Feedback:
    """Feedback of one pose's errors (m, deg) with the catch rule (``caught``) applied."""
    return Feedback(distance_m, angle_deg, bool(caught(distance_m, angle_deg, catch)))


def _cubic_roots(a, b, c) -> tuple:
    """The real roots of t^3 + a t^2 + b t + c (closed form, Newton-polished) for a (M x 1) and b, c (M x N),
    sparse: the first root (M x N), the flat indices (K) of the cubics with three real roots, and their other
    two roots (2 x K).

    Each branch's transcendental functions (most of the cost) are taken only where it applies and the
    other two roots polished only where they exist; flat indices gather and scatter much faster than
    boolean masks. Every root's operations are the dense formula's, so its bits are too.
    """
    p, q, disc = _depressed(a, b, c)
    negative = disc < 0.0                              # implies p < 0: three real roots (trigonometric)
    three, one = np.flatnonzero(negative), np.flatnonzero(~negative)
    s, others = np.empty(disc.size), _trigonometric_roots(p[three], q[three])
    s[three], s[one] = others[0], _cardano_root(q[one], disc[one])
    first = _polished(s.reshape(b.shape), a, b, c)
    throw = three // b.shape[1]
    return first, three, _polished(others[1:], a.reshape(-1)[throw], b.reshape(-1)[three], c.reshape(-1)[three])


def cubic_extreme_roots(a, b, c) -> np.ndarray:
    """The least and the greatest real root (2 x ..., equal where only one is real) of t^3 + a t^2 + b t + c,
    in closed form, not polished: within about 1e-9 s of _cubic_roots' on the closest-approach cubics,
    2e-6 s where two roots nearly meet (and either is ill-conditioned), for callers whose margin is far
    wider (CourseworkProfile's candidate samples). A cos and the Newton steps fewer than _cubic_roots,
    whose middle root such callers do not need."""
    shape = np.broadcast(a, b, c).shape
    a, b, c = (np.reshape(x, -1) for x in np.broadcast_arrays(a, b, c))
    p, q, disc = _depressed(a, b, c)
    roots = np.empty((2, disc.size))
    three, one = np.flatnonzero(disc < 0.0), np.flatnonzero(disc >= 0.0)
    m = 2.0 * np.sqrt(np.maximum(-p[three] / 3.0, 0.0))
    phase = np.arccos(np.clip(3.0 * q[three] / (p[three] * m), -1.0, 1.0)) / 3.0
    roots[0, three], roots[1, three] = m * np.cos(phase - 4.0 * np.pi / 3.0), m * np.cos(phase)
    roots[:, one] = _cardano_root(q[one], disc[one])
    roots -= a / 3.0
    return roots.reshape((2,) + shape)


def _depressed(a, b, c) -> tuple:
    """p, q of the depressed cubic s^3 + p s + q of t^3 + a t^2 + b t + c (t = s - a / 3) and its
    discriminant q^2 / 4 + p^3 / 27 (negative: three real roots), each flat."""
    p = b - a * a / 3.0
    q = np.subtract(2.0 * a * a / 27.0, b / 3.0)   # (2 a^2 / 27 - b / 3) a + c, in place from here
    q *= a
    q += c
    disc, cube = q * q, p * p
    disc /= 4.0
    cube *= p
    cube /= 27.0
    disc += cube                                   # q^2 / 4 + p^3 / 27
    return p.reshape(-1), q.reshape(-1), disc.reshape(-1)


def _trigonometric_roots(p, q) -> np.ndarray:
    """The three real roots (3 x K) of s^3 + p s + q where its discriminant is negative (so p < 0)."""
    m = 2.0 * np.sqrt(np.maximum(-p / 3.0, 0.0))
    phase = np.arccos(np.clip(3.0 * q / (p * m), -1.0, 1.0)) / 3.0
    return np.array([m * np.cos(phase), m * np.cos(phase - 2.0 * np.pi / 3.0),
                     m * np.cos(phase - 4.0 * np.pi / 3.0)])


def _cardano_root(q, disc):
    """The one real root of s^3 + p s + q where its discriminant ``disc`` is >= 0 (Cardano's formula)."""
    sq = np.sqrt(np.abs(disc))
    half = -q / 2.0
    return np.cbrt(half + sq) + np.cbrt(half - sq)


def _polished(s, a, b, c):
    """The root s - a / 3 of t^3 + a t^2 + b t + c after one Newton step (none where the slope is ~0).

    In place (the same operations as ((t + a) t + b) t + c and (3 t + 2 a) t + b, in fewer temporaries).
    """
    t = s - a / 3.0
    f = t + a
    f *= t
    f += b
    f *= t
    f += c
    df = 3.0 * t
    df += 2.0 * a
    df *= t
    df += b
    f /= np.where(np.abs(df) > 1e-12, df, np.inf)
    t -= f
    return t


def closest_approach(launch_points, velocities, gravity_mps2: float, points) -> tuple:
    """For M throws and N points: the closest times (M x N, s) and distances (M x N, m), exactly.

    Launch points (M x 3, m) and velocities (M x 3, m/s) in base, points N x 3 (m). d/dt |p(t) - q|^2 = 0
    is a cubic in t; its real roots in (0, flight time) and both end points are the candidates, in the order
    0, flight time, roots, the first least kept (as argmin over them all would).
    """
    return _closest(*_offsets(launch_points, velocities, gravity_mps2, points), gravity_mps2)


def _offsets(launch_points, velocities, gravity_mps2: float, points) -> tuple:
    """(rx, ry, rz, vx, vy, vz, T): M throws' offsets from N points at launch (M x N, m), their velocities
    (M x 1 each, m/s) and flight times (M x 1, s), what _closest and _may_pass work from."""
    p0, v = np.atleast_2d(launch_points), np.atleast_2d(velocities)
    q = np.atleast_2d(np.asarray(points, dtype=float))
    vz = v[:, 2:3]
    return (p0[:, 0:1] - q[:, 0], p0[:, 1:2] - q[:, 1], p0[:, 2:3] - q[:, 2], v[:, 0:1], v[:, 1:2], vz,
            fall_time(p0[:, 2:3], vz, gravity_mps2))


def _closest(rx, ry, rz, vx, vy, vz, T, g: float) -> tuple:
    """closest_approach from the offsets at launch r (M x N, m), velocities v and flight times T (M x 1; m/s, s)."""
    offset = _Offset(rx, ry, rz, vx, vy, vz, g)
    d2_0 = rx * rx + ry * ry + rz * rz   # offset.squared(0.0), in fewer operations
    d2_T = offset.squared(T)
    best_t, best_d2 = np.where(d2_T < d2_0, T, 0.0), np.minimum(d2_0, d2_T)
    # The cubic divided by its leading coefficient g^2 / 2 (gravity (0, 0, -g)).
    first, three, others = _cubic_roots(-3.0 * vz / g, *_cubic_b_c(rx, ry, rz, vx, vy, vz, g))
    # A root outside (0, T) is time 0 again: never strictly nearer than time 0 itself.
    d2 = offset.squared(first)
    nearer = (first > 0.0) & (first < T) & (d2 < best_d2)
    best_t, best_d2 = np.where(nearer, first, best_t), np.where(nearer, d2, best_d2)
    inside = (others > 0.0) & (others < T.reshape(-1)[three // rx.shape[1]])
    for root, mask in zip(others, inside):
        j = np.flatnonzero(mask)
        if j.size:
            offset.keep_nearer(best_t.reshape(-1), best_d2.reshape(-1), three[j], root[j])
    return best_t, np.sqrt(best_d2)


def may_pass_within(launch_points, velocities, gravity_mps2: float, points, radius_m: float,
                    flight_times_s=None) -> np.ndarray:
    """Whether each of M flights may come within ``radius_m`` of each of N points (M x N): False only where
    it certainly does not, so that exact errors need be taken only where True (see _may_pass). The flights
    end at the floor, or at ``flight_times_s`` (M, s) when given."""
    offsets = _offsets(launch_points, velocities, gravity_mps2, points)
    if flight_times_s is not None:
        offsets = offsets[:6] + (np.reshape(np.asarray(flight_times_s, dtype=float), (-1, 1)),)
    return _may_pass(*offsets, gravity_mps2, radius_m)


def _may_pass(rx, ry, rz, vx, vy, vz, T, g: float, radius_m: float) -> np.ndarray:
    """may_pass_within from the offsets at launch r (M x N, m), velocities v and flight times T (M x 1).

    The horizontal motion is a line: the horizontal distance is under the radius only in a window of time
    around the horizontally nearest one, and there the height must come within the radius too (its range
    over the window, a parabola's, is exact). A little slack keeps rounding on the safe side; a flight with
    (almost) no horizontal motion may pass anywhere.
    """
    reach = radius_m * (1.0 + 1e-9) + 1e-12
    level2 = vx * vx + vy * vy                                           # horizontal speed^2, M x 1
    upright = level2 <= 1e-12
    inv = 1.0 / np.where(upright, 1.0, level2)
    side2 = rx * vy - ry * vx                                            # the nearest horizontal distance^2
    side2 *= side2
    side2 *= inv
    mid = rx * vx + ry * vy                                              # minus its time
    mid *= inv
    half = np.maximum(reach * reach - side2, 0.0)
    half *= inv
    np.sqrt(half, out=half)
    lo = np.maximum(-mid - half, 0.0)
    hi = np.minimum(half - mid, T)
    apex = np.clip(vz / g, lo, hi)               # the height's range over [lo, hi] includes its apex's
    low = high = None
    for t in (lo, hi, apex):
        z = vz - 0.5 * g * t
        z *= t
        z += rz                                                          # the height above the point, m
        low, high = (z, z.copy()) if low is None else (np.minimum(low, z, out=low), np.maximum(high, z, out=high))
    near = side2 < reach * reach
    near &= lo <= hi
    near &= low < reach
    near &= high > -reach
    return near | upright


def _cubic_b_c(rx, ry, rz, vx, vy, vz, g: float) -> tuple:
    """The closest-approach cubic's b = 2 (|v|^2 - g rz) / g^2 and c = 2 (r . v) / g^2 (M x N), in place."""
    b = g * rz
    np.subtract(vx * vx + vy * vy + vz * vz, b, out=b)
    b *= 2.0
    b /= g * g
    c = rx * vx
    c += ry * vy
    c += rz * vz
    c *= 2.0
    c /= g * g
    return b, c


@dataclass(frozen=True)
class _Offset:
    """The object's offset from the points at launch (M x N, m), its velocity (M x 1, m/s), gravity (m/s^2)."""

    rx: np.ndarray
    ry: np.ndarray
    rz: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    vz: np.ndarray
    g: float

    def squared(self, t) -> np.ndarray:
        """|p(t) - q|^2 (m^2), M x N, at times t (s, broadcasting to M x N)."""
        return _squared(self.rx, self.ry, self.rz, self.vx, self.vy, self.vz, self.g, t)

    def keep_nearer(self, best_t, best_d2, at, t) -> None:
        """Where time t (s) at the flat indices ``at`` is strictly nearer than best_d2 (m^2), take it:
        best_t and best_d2 are flat views of M x N arrays, changed in place."""
        throw = at // self.rx.shape[1]
        d2 = _squared(*(x.ravel()[at] for x in (self.rx, self.ry, self.rz)),
                      *(x.ravel()[throw] for x in (self.vx, self.vy, self.vz)), self.g, t)
        nearer = d2 < best_d2[at]
        best_t[at[nearer]], best_d2[at[nearer]] = t[nearer], d2[nearer]


def _squared(rx, ry, rz, vx, vy, vz, g: float, t):
    """|p(t) - q|^2 (m^2) from the offset r (m) at launch, the velocity v (m/s), gravity g (m/s^2), t (s)."""
    ox, oy = rx + vx * t, ry + vy * t
    oz = rz + (vz - 0.5 * g * t) * t
    ox *= ox                                       # ox^2 + oy^2 + oz^2, in place
    oy *= oy
    oz *= oz
    ox += oy
    ox += oz
    return ox


def errors(launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """Distance errors (M x N, m) and angular errors (M x N, deg) of M throws at N tool poses.

    Tool positions and hand vectors (unit) are N x 3, base; the angle is the hand's to the flight
    direction at the closest point. One throw at one pose (every move's feedback) goes through
    ``errors_scalar``, in scalar math.
    """
    if np.size(launch_points) == 3 and np.size(points) == 3 and np.size(hands) == 3 and np.size(velocities) == 3:
        d, a = errors_scalar(*(np.asarray(x, dtype=float).reshape(3).tolist()
                            for x in (launch_points, velocities, points, hands)), float(gravity_mps2))
        return np.array([[d]]), np.array([[a]])
    return errors_grid(launch_points, velocities, gravity_mps2, points, hands)


def errors_scalar(p0: list, v: list, q: list, h: list, g: float) -> tuple:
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
    """_cubic_roots' three roots of one cubic, as floats (NaN where absent)."""
    p = b - a * a / 3.0
    q = (2.0 * a * a / 27.0 - b / 3.0) * a + c
    disc = q * q / 4.0 + p * p * p / 27.0
    if disc < 0.0:
        m = 2.0 * math.sqrt(max(-p / 3.0, 0.0))
        phase = math.acos(min(max(3.0 * q / (p * m), -1.0), 1.0)) / 3.0
        s = (m * math.cos(phase), m * math.cos(phase - 2.0 * np.pi / 3.0), m * math.cos(phase - 4.0 * np.pi / 3.0))
    else:
        sq = math.sqrt(abs(disc))
        s = (cbrt(-q / 2.0 + sq) + cbrt(-q / 2.0 - sq), math.nan, math.nan)
    out = []
    for root in s:
        t = root - a / 3.0
        f = ((t + a) * t + b) * t + c
        df = (3.0 * t + 2.0 * a) * t + b
        out.append(t - f / (df if abs(df) > 1e-12 else math.inf))
    return tuple(out)


def errors_grid(launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """errors() for arrays of throws and poses, in blocks of throws whose temporaries stay in the cache."""
    p0, v = np.atleast_2d(launch_points), np.atleast_2d(velocities)
    q, h = np.atleast_2d(np.asarray(points, dtype=float)), np.atleast_2d(np.asarray(hands, dtype=float))
    rows = max(1, BLOCK_ELEMENTS // len(q))
    if len(p0) <= rows:
        return _errors_block(p0, v, gravity_mps2, q, h)
    distance, angle = np.empty((len(p0), len(q))), np.empty((len(p0), len(q)))
    for i in range(0, len(p0), rows):
        distance[i:i + rows], angle[i:i + rows] = _errors_block(p0[i:i + rows], v[i:i + rows], gravity_mps2, q, h)
    return distance, angle


def _errors_block(p0, v, gravity_mps2: float, q, h) -> tuple:
    """errors() for throws p0, v (M x 3; m, m/s) at tool positions q (N x 3, m) with hands h (N x 3)."""
    t, distance = closest_approach(p0, v, gravity_mps2, q)
    return distance, _angle(v[:, 0:1], v[:, 1:2], v[:, 2:3] - gravity_mps2 * t, h[:, 0], h[:, 1], h[:, 2])


def errors_grid_near(launch_points, velocities, gravity_mps2: float, points, hands, radius_m: float) -> tuple:
    """errors_grid's (M x N) where a flight may pass within ``radius_m`` of a point (may_pass_within), and
    inf for both errors elsewhere: the same figures where they are near, for the work of the near pairs."""
    h = np.atleast_2d(np.asarray(hands, dtype=float))
    offsets = _offsets(launch_points, velocities, gravity_mps2, points)
    rx = offsets[0]                                                                  # M x N, m
    at = np.flatnonzero(_may_pass(*offsets, gravity_mps2, radius_m))
    i, j = at // rx.shape[1], at % rx.shape[1]                                       # throw, pose
    pair = [x.ravel()[at, None] for x in offsets[:3]] + [x[i] for x in offsets[3:]]
    t, distance = _closest(*pair, gravity_mps2)
    angle = _angle(pair[3], pair[4], pair[5] - gravity_mps2 * t, h[j, 0:1], h[j, 1:2], h[j, 2:3])
    d, a = np.full(rx.size, np.inf), np.full(rx.size, np.inf)
    d[at], a[at] = distance[:, 0], angle[:, 0]
    return d.reshape(rx.shape), a.reshape(rx.shape)


def _angle(vx, vy, wz, hx, hy, hz) -> np.ndarray:
    """The angle (deg) between the velocity (vx, vy, wz) at the closest time and the hand (hx, hy, hz)."""
    cos = vx * hx              # (v . h) / |v| at the closest time, in place
    cos += vy * hy
    speed = wz * hz
    cos += speed
    np.multiply(wz, wz, out=speed)
    speed += vx * vx + vy * vy
    cos /= np.sqrt(speed, out=speed)
    np.clip(cos, -1.0, 1.0, out=cos)
    return np.degrees(np.arccos(cos, out=cos), out=cos)

