"""The model strategy's forward model: what feedback a candidate throw would give, exactly and vectorised.

A reading is a tool pose with the feedback measured there. ``ThrowSpace.predict`` gives what the
simulation reports, for many candidate throws and poses at once (it is the profile's own vectorised
``errors``), so that a fit costs milliseconds rather than seconds.
A throw is parametrised by launch point (m), speed (m/s), down angle and lateral angle (deg): the
simulation draws each uniformly from a range, so the ranges are a box, the fit's bounds and its prior.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from ...game.feedback import Feedback
from ...game.profiles import DEFAULT_PROFILE, Profile
from ...game.throws import Throw
from ...robot.transforms import Pose


@dataclass(frozen=True)
class Reading:
    """One move's evidence: tool0 position (m) and hand vector (unit, as the profile defines it), both in
    base, and its feedback."""

    position: np.ndarray
    hand: np.ndarray
    distance_m: float
    angle_deg: float

    @staticmethod
    def of(pose: Pose, feedback: Feedback, profile: Profile = DEFAULT_PROFILE) -> Reading:
        return Reading(np.array(pose.position, dtype=float), np.array(profile.hand(pose), dtype=float),
                       float(feedback.distance_error_m), float(feedback.angular_error_deg))


# Limits a widened box never crosses: launch above the floor, a positive speed, a heading short of vertical.
PHYSICAL_LOWER = np.array([-np.inf, -np.inf, 0.01, 0.01, -89.0, -180.0])
PHYSICAL_UPPER = np.array([np.inf, np.inf, np.inf, np.inf, 89.0, 180.0])


class ThrowSpace:
    """The box of throw parameters (x0, y0, z0 m, speed m/s, down deg, lateral deg) and maps from [0, 1]^6,
    for a profile's throw model (its ranges, velocity convention and errors)."""

    def __init__(self, profile: Profile = DEFAULT_PROFILE):
        self.profile = profile
        config = profile.throw
        self.gravity_mps2 = config.gravity_mps2
        ranges = (config.x_range_m, config.y_range_m, config.z_range_m, config.speed_range_mps,
                  config.down_angle_range_deg, config.lateral_angle_range_deg)
        self.lower = np.array([r[0] for r in ranges], dtype=float)
        self.upper = np.array([r[1] for r in ranges], dtype=float)
        self.free = self.upper > self.lower   # a range of one value is a known parameter, not fitted

    def widened(self, fraction: float) -> ThrowSpace:
        """This box grown by ``fraction`` of each range's width on both sides, within physical limits."""
        space = copy.copy(self)
        width = self.upper - self.lower
        space.lower = np.maximum(self.lower - fraction * width, PHYSICAL_LOWER)
        space.upper = np.minimum(self.upper + fraction * width, PHYSICAL_UPPER)
        return space

    def params(self, u) -> np.ndarray:
        """Parameters (..., 6) from free coordinates u (..., n_free) in [0, 1]."""
        u = np.asarray(u, dtype=float)
        theta = np.broadcast_to(self.lower, u.shape[:-1] + (6,)).copy()
        theta[..., self.free] += u * (self.upper - self.lower)[self.free]
        return theta

    def unit(self, theta) -> np.ndarray:
        """Free coordinates in [0, 1] of parameters theta (..., 6): the inverse of ``params``."""
        theta = np.asarray(theta, dtype=float)
        return ((theta - self.lower) / np.where(self.free, self.upper - self.lower, 1.0))[..., self.free]

    def throw(self, theta) -> Throw:
        """The Throw of one parameter vector."""
        p0, v0 = self.launch_state(np.asarray(theta, dtype=float)[None, :])
        return Throw(p0[0], v0[0], self.gravity_mps2)

    def launch_state(self, theta: np.ndarray) -> tuple:
        """Launch points (M x 3, m) and velocities (M x 3, m/s) of parameter rows theta (M x 6), in the
        profile's convention."""
        return theta[:, :3], self.profile.launch_velocity(theta[:, 3], theta[:, 4], theta[:, 5])

    def predict(self, theta, positions, hands) -> tuple:
        """Distance (M x N, m) and angle (M x N, deg) that throws theta (M x 6) give at N tool poses.

        Tool positions (N x 3, m) and hand vectors (N x 3, unit), base: the simulation's own feedback (the
        profile's errors), for many candidate throws at once.
        """
        p0, v0 = self.launch_state(np.atleast_2d(theta))
        return self.profile.errors(p0, v0, self.gravity_mps2, positions, hands)

    def predict_near(self, theta, positions, hands, radius_m: float) -> tuple:
        """``predict``, except that pairs certainly farther apart than ``radius_m`` (m) may read inf for both
        errors (Profile.errors_grid_near): for scores that count only the pairs near a catch."""
        p0, v0 = self.launch_state(np.atleast_2d(theta))
        return self.profile.errors_grid_near(p0, v0, self.gravity_mps2, positions, hands, radius_m)

    def predict_with_gradients(self, u, positions, hands) -> tuple:
        """(distance M x N m, angle M x N deg, their derivatives M x N x n by the free unit coordinates u (M x n))
        of throws at N tool poses; for profiles whose errors are smooth (Profile.errors_with_gradients)."""
        theta = self.params(u)
        p0, v0 = self.launch_state(theta)
        d, a, dd, da = self.profile.errors_with_gradients(p0, v0, self.gravity_mps2, positions, hands)
        chain = self._state_by_params(theta)[:, None] * (self.upper - self.lower)            # M x 1 x 6 x 6
        chain = chain[..., self.free]
        return d, a, np.einsum("mnk,mnkj->mnj", dd, chain), np.einsum("mnk,mnkj->mnj", da, chain)

    def _state_by_params(self, theta: np.ndarray) -> np.ndarray:
        """d(launch point, velocity) / d(parameters) (M x 6 x 6): identity for the point; the velocity's by
        speed, down and lateral angle by central differences of the profile's launch_velocity."""
        m = len(theta)
        out = np.zeros((m, 6, 6))
        out[:, [0, 1, 2], [0, 1, 2]] = 1.0
        steps = np.array([1e-6, 1e-5, 1e-5])                   # speed m/s, down and lateral deg
        shifted = np.repeat(theta[None], 6, axis=0)            # +step and -step for each of the three
        for j in range(3):
            shifted[j, :, 3 + j] += steps[j]
            shifted[3 + j, :, 3 + j] -= steps[j]
        v = self.profile.launch_velocity(shifted[..., 3], shifted[..., 4], shifted[..., 5])   # 6 x M x 3
        out[:, 3:, 3:] = ((v[:3] - v[3:]) / (2 * steps[:, None, None])).transpose(1, 2, 0)
        return out

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """n free-coordinate vectors drawn uniformly, as the simulation draws its throws."""
        return rng.uniform(0.0, 1.0, size=(n, int(self.free.sum())))
