"""Profiles: a throw model and its errors, as one object each.

``exact`` is this package's analytic model: a launch box, the exact closest point of the continuous flight,
and tool0's +z as the hand vector. ``coursework`` is the course staff's ``ball_traj`` model, quirks
included: a fixed launch point, the flight sampled every 10 ms, the distance to the nearest *sample*, the
flight direction as the chord to the next sample, and the hand vector -R^T z. A profile also carries its
motion rules (``motion``, ur10_catch.robot.motion_rules): ``exact`` this package's strict checks, ``coursework``
URSim's (paths through the floor or the arm's own links and the elbow beyond +-pi executed, warned and
counted). The world takes a profile; nothing else asks which one it is.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import ClassVar

import numpy as np

from ..config import CatchConfig, ThrowConfig
from ..robot.motion_rules import STRICT, URSIM, MotionRules
from ..robot.transforms import Pose, axis_rotation, frame_with_z, frames_with_z, quat_to_matrix
from .error_gradients import errors_with_gradients
from .feedback import Feedback, cubic_extreme_roots, feedback_of, may_pass_within
from .feedback import errors as exact_errors
from .feedback import errors_grid_near as exact_errors_near
from .throws import Throw, fall_time, launch_velocity


@dataclass(frozen=True)
class Profile(ABC):
    """A throw model: how a throw is drawn from ``throw``'s ranges, and the errors a tool pose gets; and the
    motion rules its arm moves under (``motion``)."""

    name: ClassVar[str] = "profile"
    hand_is_tool_z: ClassVar[bool] = True   # the hand is tool0's +z: wrist 3 turns the tool about it, freely
    # Whether the errors vary smoothly with the throw (a Jacobian means something; the model strategy then
    # projects exact readings): a profile opts in; errors_with_gradients gives the derivatives, if it has them.
    errors_are_smooth: ClassVar[bool] = False
    throw: ThrowConfig = field(default_factory=ThrowConfig)
    motion: MotionRules = STRICT

    @abstractmethod
    def launch_velocity(self, speed_mps, down_angle_deg, lateral_angle_deg) -> np.ndarray:
        """Velocity (..., 3, m/s) from the drawn speed, angle below horizontal and lateral angle."""

    @abstractmethod
    def hands(self, rotations: np.ndarray) -> np.ndarray:
        """Hand vectors (N x 3, unit) of tool rotations (N x 3 x 3, tool0 in base)."""

    @abstractmethod
    def errors(self, launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
        """Distance errors (M x N, m) and angular errors (M x N, deg) of M throws at N tool poses."""

    def errors_grid_near(self, launch_points, velocities, gravity_mps2: float, points, hands, radius_m: float) -> tuple:
        """errors(), except that pairs certainly farther apart than ``radius_m`` (m) may read inf for both: for
        scores that count only near pairs, at the cost of those. This default takes every pair."""
        return self.errors(launch_points, velocities, gravity_mps2, points, hands)

    def errors_with_gradients(self, launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
        """errors() and their derivatives by (x0, y0, z0, vx, vy, vz): M x N x 6 each (m and deg per unit);
        only where ``has_gradients``."""
        raise NotImplementedError(f"profile {self.name}: its errors have no derivatives")

    @property
    def has_gradients(self) -> bool:
        """Whether errors_with_gradients is implemented (else a Jacobian is taken by finite differences)."""
        return type(self).errors_with_gradients is not Profile.errors_with_gradients

    @abstractmethod
    def flight_targets(self, throw: Throw, count: int, min_height_m: float = 0.0) -> tuple:
        """About ``count`` flight times (n, s) from the launch down to ``min_height_m`` above the floor, the
        points on the flight there (n x 3, m) and the direction this profile measures there (n x 3): where a
        hand along that direction has both errors zero."""

    def flight_targets_of_many(self, launch_points, velocities, gravity_mps2: float, count: int,
                        min_height_m: float = 0.0) -> tuple:
        """flight_targets of M throws (launch points, velocities M x 3), concatenated: times (n, s), points
        (n x 3, m) and directions (n x 3)."""
        parts = [self.flight_targets(Throw(p, v, gravity_mps2), count, min_height_m)
                 for p, v in zip(np.atleast_2d(launch_points), np.atleast_2d(velocities))]
        return tuple(np.concatenate([part[i] for part in parts]) for i in range(3))

    @abstractmethod
    def catch_rotation(self, direction, roll_rad: float = 0.0) -> np.ndarray:
        """A tool rotation (3 x 3) whose hand vector is ``direction``; ``roll_rad`` turns it about the hand."""

    def catch_rotations(self, direction, rolls) -> np.ndarray:
        """catch_rotation(direction, roll) for each of ``rolls`` (rad): rolls x 3 x 3."""
        return np.array([self.catch_rotation(direction, roll) for roll in rolls]).reshape(-1, 3, 3)

    def catch_rotations_many(self, directions, rolls) -> np.ndarray:
        """catch_rotations of each of n directions: n x rolls x 3 x 3, equal to them at least to rounding (for
        bounds over many poses; a pose a move is sent to takes catch_rotations)."""
        return np.array([self.catch_rotations(d, rolls) for d in directions]).reshape(-1, len(rolls), 3, 3)

    def hand(self, pose: Pose) -> np.ndarray:
        """The hand vector (unit, base) of one tool pose."""
        return self.hands(quat_to_matrix(pose.orientation)[None])[0]

    def draw(self, rng: np.random.Generator) -> Throw:
        """One throw drawn uniformly from the ranges (catchable or not)."""
        c, u = self.throw, rng.uniform
        point = np.array([u(*c.x_range_m), u(*c.y_range_m), u(*c.z_range_m)])
        velocity = self.launch_velocity(u(*c.speed_range_mps), u(*c.down_angle_range_deg),
                                        u(*c.lateral_angle_range_deg))
        return Throw(point, velocity, c.gravity_mps2)

    def measure(self, throw: Throw, pose: Pose, catch: CatchConfig) -> Feedback:
        """The feedback for tool0 at ``pose``: distance error, angular error and caught."""
        d, a = self.errors(throw.launch_point, throw.launch_velocity, throw.gravity_mps2, pose.position,
                           self.hand(pose)[None])
        return feedback_of(float(d[0, 0]), float(a[0, 0]), catch)


@dataclass(frozen=True)
class ExactProfile(Profile):
    """This package's model: exact closest point of the continuous flight; the hand is tool0's +z."""

    name: ClassVar[str] = "exact"
    errors_are_smooth: ClassVar[bool] = True
    throw: ThrowConfig = field(default_factory=ThrowConfig)

    def launch_velocity(self, speed_mps, down_angle_deg, lateral_angle_deg) -> np.ndarray:
        return launch_velocity(speed_mps, down_angle_deg, lateral_angle_deg)

    def hands(self, rotations: np.ndarray) -> np.ndarray:
        return np.asarray(rotations)[:, :, 2]

    def errors(self, launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
        return exact_errors(launch_points, velocities, gravity_mps2, points, hands)

    def errors_grid_near(self, launch_points, velocities, gravity_mps2: float, points, hands, radius_m: float) -> tuple:
        return exact_errors_near(launch_points, velocities, gravity_mps2, points, hands, radius_m)

    def errors_with_gradients(self, launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
        return errors_with_gradients(launch_points, velocities, gravity_mps2, points, hands)

    def flight_targets(self, throw: Throw, count: int, min_height_m: float = 0.0) -> tuple:
        t_end = fall_time(throw.launch_point[2], throw.launch_velocity[2], throw.gravity_mps2, min_height_m)
        times = np.linspace(0.0, float(t_end), count)
        return times, throw.position(times), throw.velocity(times)

    def flight_targets_of_many(self, launch_points, velocities, gravity_mps2: float, count: int,
                        min_height_m: float = 0.0) -> tuple:
        """As the base's, the M flights' times in one batch (the same values as flight_targets')."""
        p0, v = np.atleast_2d(launch_points), np.atleast_2d(velocities)
        t_end = fall_time(p0[:, 2], v[:, 2], gravity_mps2, min_height_m)
        t = np.linspace(0.0, t_end, count, axis=1)[..., None]                       # M x count x 1
        down = np.array([0.0, 0.0, -gravity_mps2])
        points = p0[:, None] + v[:, None] * t + 0.5 * down * t * t
        return t.reshape(-1), points.reshape(-1, 3), (v[:, None] + down * t).reshape(-1, 3)

    def catch_rotation(self, direction, roll_rad: float = 0.0) -> np.ndarray:
        return frame_with_z(direction, roll_rad)


def coursework_throw() -> ThrowConfig:
    """The staff node's draw: launch at (0, 0, 2.0) m, v0 0.5-1.5 m/s, 0-45 deg down, +-15 deg lateral."""
    return ThrowConfig(x_range_m=(0.0, 0.0), y_range_m=(0.0, 0.0), z_range_m=(2.0, 2.0),
                       speed_range_mps=(0.5, 1.5), down_angle_range_deg=(0.0, 45.0),
                       lateral_angle_range_deg=(-15.0, 15.0), gravity_mps2=9.81)


@dataclass(frozen=True)
class CourseworkProfile(Profile):
    """The course staff's ``ball_traj`` model, quirks kept (see the module docstring and the README).

    Samples k = 0, 1, ... every ``sample_dt_s`` while the last one is above the floor (the first at or
    below z = 0 is kept). The direction at the nearest sample i is sample i+1 minus sample i; at the last
    sample (where the staff node crashed) it is the last segment.
    """

    name: ClassVar[str] = "coursework"
    hand_is_tool_z: ClassVar[bool] = False   # -R^T z: turning wrist 3 turns the hand too
    errors_are_smooth: ClassVar[bool] = False  # the nearest of 10 ms samples: the errors jump between samples
    throw: ThrowConfig = field(default_factory=coursework_throw)
    motion: MotionRules = URSIM                # URSim's motion, as the course ran it
    sample_dt_s: float = 0.01

    def launch_velocity(self, speed_mps, down_angle_deg, lateral_angle_deg) -> np.ndarray:
        """v0 (sin phi, cos theta, sin theta) with theta = -down: no cos phi on y, as the staff node had it."""
        theta, phi = -np.radians(down_angle_deg), np.radians(lateral_angle_deg)
        direction = np.stack(np.broadcast_arrays(np.sin(phi), np.cos(theta), np.sin(theta)), axis=-1)
        return np.asarray(speed_mps, dtype=float)[..., None] * direction

    def hands(self, rotations: np.ndarray) -> np.ndarray:
        """-R^T z: minus the third row of R (the staff node's hand vector, not tool0's +z)."""
        return -np.asarray(rotations)[:, 2, :]

    def samples(self, launch_points, velocities, gravity_mps2: float) -> tuple:
        """Sample positions (M x K x 3, m), each throw padded with its last sample, and counts (M,)."""
        p0, v = np.atleast_2d(launch_points), np.atleast_2d(velocities)
        flight = fall_time(p0[:, 2], v[:, 2], gravity_mps2)
        k_max = int(np.ceil(np.max(flight) / self.sample_dt_s)) + 2
        t = np.arange(k_max) * self.sample_dt_s                                       # K
        s = p0[:, None, :] + v[:, None, :] * t[None, :, None]
        s[:, :, 2] -= 0.5 * gravity_mps2 * t * t
        below = s[:, :, 2] <= 0.0
        counts = np.where(below.any(axis=1), np.argmax(below, axis=1) + 1, k_max)    # first at/below the floor kept
        last = s[np.arange(len(s)), counts - 1]
        s = np.where((np.arange(k_max)[None, :] < counts[:, None])[..., None], s, last[:, None, :])
        return s, counts

    def chords(self, samples: np.ndarray, counts: np.ndarray) -> np.ndarray:
        """The flight direction at every sample (M x K x 3): the chord to the next sample, the last segment
        at the last sample (the same as the one before it)."""
        step = np.diff(samples, axis=1)                                               # M x (K-1) x 3
        if step.shape[1] == 0:
            return np.zeros_like(samples)
        index = np.minimum(np.arange(samples.shape[1])[None, :], np.maximum(counts[:, None] - 2, 0))
        return np.take_along_axis(step, np.minimum(index, step.shape[1] - 1)[..., None], axis=1)

    def errors(self, launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
        """The nearest sample's distance (M x N, m) and its chord's angle to the hand (M x N, deg): each pair's
        few candidate samples (see _pair_errors) give the figures a search over every sample would, bit for bit."""
        q = np.atleast_2d(np.asarray(points, dtype=float))                             # N x 3
        h = np.atleast_2d(np.asarray(hands, dtype=float))
        m, n = _throw_count(launch_points, velocities), len(q)
        if m * n <= SEARCH_ALL_PAIRS:
            return self._errors_over_all_samples(launch_points, velocities, gravity_mps2, q, h)
        pair = np.arange(m * n)
        p0, v = _broadcast_launch(launch_points, velocities, m)
        last = self._sample_counts(p0, v, gravity_mps2) - 1
        d, a = self._pair_errors(p0, v, last, gravity_mps2, q, h, pair // n, pair % n)
        return d.reshape(m, n), a.reshape(m, n)

    def _errors_over_all_samples(self, launch_points, velocities, gravity_mps2: float, q, h) -> tuple:
        """errors() by the search over every sample (q, h N x 3): fewer numpy calls, for a few pairs."""
        s, counts = self.samples(launch_points, velocities, gravity_mps2)
        chords = self.chords(s, counts)
        d2 = np.sum((s[:, None, :, :] - q[None, :, None, :]) ** 2, axis=-1)            # M x N x K
        nearest = np.argmin(d2, axis=2)                                                # first nearest sample
        distance = np.sqrt(np.take_along_axis(d2, nearest[..., None], axis=2)[..., 0])
        chord = np.take_along_axis(chords[:, None, :, :], nearest[..., None, None], axis=2)[:, :, 0]
        dot = np.sum(chord * h[None, :, :], axis=-1)
        norms = np.linalg.norm(chord, axis=-1) * np.linalg.norm(h, axis=-1)[None, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            angle = np.degrees(np.arccos(np.clip(dot / norms, -1.0, 1.0)))
        return distance, angle

    def errors_grid_near(self, launch_points, velocities, gravity_mps2: float, points, hands, radius_m: float) -> tuple:
        """errors() where a flight's samples may come within ``radius_m`` (m) of a point, inf elsewhere: the
        samples lie on the continuous flight up to the last one, so where that flight certainly stays farther
        (feedback.may_pass_within up to the last sample's time) the nearest sample does too."""
        q = np.atleast_2d(np.asarray(points, dtype=float))
        h = np.atleast_2d(np.asarray(hands, dtype=float))
        m = _throw_count(launch_points, velocities)
        p0, v = _broadcast_launch(launch_points, velocities, m)
        last = self._sample_counts(p0, v, gravity_mps2) - 1
        until = last * self.sample_dt_s                                                # the last sample's time, s
        at = np.flatnonzero(may_pass_within(p0, v, gravity_mps2, q, radius_m, flight_times_s=until))
        d, a = np.full(m * len(q), np.inf), np.full(m * len(q), np.inf)
        d[at], a[at] = self._pair_errors(p0, v, last, gravity_mps2, q, h, at // len(q), at % len(q))
        return d.reshape(m, len(q)), a.reshape(m, len(q))

    def _pair_errors(self, p0, v, last, gravity_mps2: float, q, h, throw, pose) -> tuple:
        """errors() of P (throw, pose) pairs, by index into the throws (launch points, velocities M x 3; m, m/s;
        their last samples' indices M) and into q, h (N x 3): distances (P, m) and angles (P, deg).

        The nearest sample is the first of least squared distance among a few candidates: the first and
        the last sample, and the samples around each local minimum of the continuous flight's squared
        distance (the closest-approach cubic's least and greatest real roots; the middle one is a maximum;
        see _candidate_samples), so the search over every sample cannot find another. The samples, distances
        and chords are taken with samples()' and chords()' own operations (np.sum over x, y, z adds them in
        that order), so their bits are the same. The pairs' launches and points are gathered as rows (3 x P)
        by np.take (three times faster than indexing with [] here), so every operation runs along contiguous
        memory.
        """
        p0, v, q_at = np.take(p0.T, throw, axis=1), np.take(v.T, throw, axis=1), np.take(q.T, pose, axis=1)
        last = np.take(last, throw)
        candidates = self._candidate_samples(p0, v, gravity_mps2, q_at, last)        # C x P
        d2 = None
        for e, qi in zip(self._sample_points(p0, v, gravity_mps2, candidates), q_at):
            e -= qi
            e *= e
            d2 = e if d2 is None else np.add(d2, e, out=d2)
        best = np.min(d2, axis=0)
        first = np.min(np.where(d2 == best, candidates, np.iinfo(candidates.dtype).max), axis=0)
        j = np.minimum(first, np.maximum(last - 1, 0))        # the chord from sample j: at the end, the last segment
        ends = self._sample_points(p0, v, gravity_mps2, np.stack([j, np.minimum(j + 1, last)]))
        cx, cy, cz = (e[1] - e[0] for e in ends)                                      # P each
        hx, hy, hz = np.take(h, pose, axis=0).T
        dot = cx * hx + cy * hy + cz * hz
        norms = np.sqrt(cx * cx + cy * cy + cz * cz) * np.take(np.linalg.norm(h, axis=-1), pose)
        with np.errstate(invalid="ignore", divide="ignore"):
            angle = np.degrees(np.arccos(np.clip(dot / norms, -1.0, 1.0)))
        return np.sqrt(best), angle

    def _sample_points(self, p0, v, gravity_mps2: float, k) -> tuple:
        """x, y, z (C x P each, m) of samples k (C x P) of P throws (launch points, velocities as rows, 3 x P),
        with samples()' operations: the same bits."""
        t = k * self.sample_dt_s
        z = v[2] * t
        z += p0[2]
        z -= 0.5 * gravity_mps2 * t * t
        x, y = v[0] * t, v[1] * t
        x += p0[0]
        y += p0[1]
        return x, y, z

    def _sample_counts(self, p0, v, gravity_mps2: float) -> np.ndarray:
        """samples()' counts (M,) of M throws (launch points, velocities M x 3): the first sample at or
        below the floor is among the four around the fall time where the launch is above it and the one
        before those is too (the height is a downward parabola); the other throws search every sample."""
        dt = self.sample_dt_s
        flight = fall_time(p0[:, 2], v[:, 2], gravity_mps2)
        k_max = int(np.ceil(np.max(flight) / dt)) + 2
        ks = np.clip(np.ceil(flight / dt).astype(int) - 1, 1, k_max - 1) + np.arange(-1, 3)[:, None]   # 4 x M
        np.clip(ks, 0, k_max - 1, out=ks)
        below = self._sample_points(p0.T, v.T, gravity_mps2, ks)[2] <= 0.0
        counts = ks[1:][np.argmax(below[1:], axis=0), np.arange(len(p0))] + 1
        counts[p0[:, 2] <= 0.0] = 1                               # the first sample is the launch point
        doubt = np.flatnonzero((p0[:, 2] > 0.0) & (below[0] | ~below[1:].any(axis=0)))
        if doubt.size:
            t = np.arange(k_max) * dt
            z = p0[doubt, 2:3] + v[doubt, 2:3] * t
            z -= 0.5 * gravity_mps2 * t * t
            under = z <= 0.0
            counts[doubt] = np.where(under.any(axis=1), np.argmax(under, axis=1) + 1, k_max)
        return counts

    def _candidate_samples(self, p0, v, gravity_mps2: float, q, last) -> np.ndarray:
        """Sample indices (8 x P) that hold each pair's nearest sample: 0, ``last`` (P,) and three around each
        of the continuous squared distance's local minima in time (launch points, velocities, points as rows,
        3 x P).

        A nearest sample other than the first and the last is no farther than both its neighbours, so a
        local minimum k (in samples) lies strictly between them: the sample is floor(k) or floor(k) + 1.
        CANDIDATE_MARGIN each side absorbs the roots' error (cubic_extreme_roots'): floor(k - margin), the
        next one, and floor(k + margin) + 1 (the same one, but at a boundary).
        """
        g, dt = gravity_mps2, self.sample_dt_s
        r, (vx, vy, vz) = p0 - q, v
        b = 2.0 * (vx * vx + vy * vy + vz * vz - g * r[2]) / (g * g)
        c = 2.0 * (r[0] * vx + r[1] * vy + r[2] * vz) / (g * g)
        k = cubic_extreme_roots(-3.0 * vz / g, b, c) / dt                              # the minima, 2 x P (samples)
        k[np.isnan(k)] = 0.0
        np.clip(k, -4.0, last + 4, out=k)
        out = np.empty((8, len(last)), dtype=int)
        out[0], out[1] = 0, last
        out[2:4] = np.floor(k - CANDIDATE_MARGIN)
        out[4:6] = out[2:4] + 1
        out[6:8] = np.floor(k + CANDIDATE_MARGIN) + 1
        return np.clip(out, 0, last, out=out)

    def flight_targets(self, throw: Throw, count: int, min_height_m: float = 0.0) -> tuple:
        return self.flight_targets_of_many(throw.launch_point, throw.launch_velocity, throw.gravity_mps2, count,
                                           min_height_m)

    def flight_targets_of_many(self, launch_points, velocities, gravity_mps2: float, count: int,
                        min_height_m: float = 0.0) -> tuple:
        """As the base's, the M flights sampled in one batch (padding past a flight's last sample is never
        picked, and a chord depends on its own flight's count alone: the same values as one by one)."""
        s, counts = self.samples(launch_points, velocities, gravity_mps2)
        chords = self.chords(s, counts)
        parts = []
        for i, n in enumerate(counts.tolist()):
            last = n - 1 if min_height_m <= 0.0 else max(int(np.sum(s[i, :n, 2] >= min_height_m)) - 1, 0)
            pick = np.unique(np.linspace(0, last, count).round().astype(int))
            parts.append((pick * self.sample_dt_s, s[i, pick], chords[i, pick]))
        return tuple(np.concatenate([part[j] for part in parts]) for j in range(3))

    def catch_rotation(self, direction, roll_rad: float = 0.0) -> np.ndarray:
        """R with -R^T z = direction: the transpose of a frame whose +z is -direction."""
        return (frame_with_z(-np.asarray(direction, dtype=float)) @ axis_rotation(2, roll_rad)).T

    def catch_rotations(self, direction, rolls) -> np.ndarray:
        """As the base's, the frame whose +z is -direction taken once, turned through every roll in one stacked
        matmul (which multiplies each pair as the 2-D one does): the same matrices."""
        frame = frame_with_z(-np.asarray(direction, dtype=float))
        return np.matmul(frame, _about_z(tuple(map(float, rolls)))).transpose(0, 2, 1)

    def catch_rotations_many(self, directions, rolls) -> np.ndarray:
        """As the base's, every direction's frame in one batch (transforms.frames_with_z: to rounding), each
        roll written out: the frame's x and y turned about its z, as rows."""
        frames = frames_with_z(-np.asarray(directions, dtype=float))                # n x 3 x 3 (columns x y z)
        x, y, z = (frames[:, None, :, k] for k in range(3))                         # n x 1 x 3 each
        c, s = np.cos(rolls)[None, :, None], np.sin(rolls)[None, :, None]            # 1 x rolls x 1
        return np.stack([x * c + y * s, y * c - x * s, np.broadcast_to(z, (len(frames), len(c[0]), 3))], axis=2)


@lru_cache(maxsize=64)
def _about_z(rolls_rad: tuple) -> np.ndarray:
    """axis_rotation(2, roll) for each roll (rolls x 3 x 3), kept (read-only): catch poses turn through the
    same few rolls."""
    R = np.array([axis_rotation(2, roll) for roll in rolls_rad]).reshape(-1, 3, 3)
    R.flags.writeable = False
    return R


# _candidate_samples' margin (samples of 10 ms) for the local minima's rounding: fifty times the worst of
# cubic_extreme_roots' against the polished roots on 120,000 closest-approach cubics (2e-4 samples, where two
# roots nearly meet and a root is ill-conditioned; 1e-9 elsewhere). It costs nothing: the third candidate of a
# minimum differs from the second only within the margin of a sample.
CANDIDATE_MARGIN = 0.01

# Up to this many (throw, pose) pairs, CourseworkProfile.errors searches every sample (a move's feedback:
# 0.14 ms for one pair where the candidates' arithmetic takes 0.32); beyond, the candidates (250 x 1: 1.2 ms
# where the search took 2.8).
SEARCH_ALL_PAIRS = 4


def _throw_count(launch_points, velocities) -> int:
    """How many throws these launch points and velocities (3 or M x 3 each) are."""
    return np.broadcast(np.atleast_2d(launch_points), np.atleast_2d(velocities)).shape[0]


def _broadcast_launch(launch_points, velocities, count: int) -> tuple:
    """Launch points and velocities (count x 3 each; m, m/s) of ``count`` throws, one row each."""
    p0 = np.atleast_2d(np.asarray(launch_points, dtype=float))
    v = np.atleast_2d(np.asarray(velocities, dtype=float))
    return np.broadcast_to(p0, (count, 3)), np.broadcast_to(v, (count, 3))


EXACT = ExactProfile()
COURSEWORK = CourseworkProfile()
PROFILES = {p.name: p for p in (EXACT, COURSEWORK)}
DEFAULT_PROFILE = COURSEWORK   # the course's throw model and errors: the default of every way to run


def profile_named(name: str, throw: ThrowConfig | None = None) -> Profile:
    """The profile called ``name`` (exact | coursework), with its throw ranges replaced by ``throw`` if given."""
    if name not in PROFILES:
        raise ValueError(f"unknown profile {name!r}: choose one of {', '.join(PROFILES)}")
    base = PROFILES[name]
    return base if throw is None else replace(base, throw=throw)
