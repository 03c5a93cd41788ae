"""Inferring the hidden throw: bounded, robust, multi-start least squares over every reading so far.

Residuals are predicted minus read distance and angle (strategies.model.forward), each over its sigma. The
unknowns are the unit coordinates of the throw ranges' box, so the bounds are [0, 1]; the starts are the
last fit and the prior particles (draws from the box) that score best on the readings.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...backports import least_squares_until
from ...game.throws import Throw
from .forward import Reading, ThrowSpace


@dataclass(frozen=True)
class FitConfig:
    """How readings are weighed and the fit is searched; residuals are in units of the sigmas.

    sigma_distance_m and sigma_angle_deg set the exchange rate (1 cm of distance error weighs as much as
    1 deg of angle); soft_l1 with loss_scale keeps one odd reading from dragging the fit. ``particles``
    prior draws are scored on every reading and the best distinct ones start the local fits: ``starts``
    of them, or ``starts_when_poor`` while no start fits better than ``poor_rms``. A fit still poor is
    tried once more in the ranges widened by ``widen_when_poor`` of their widths (readings that no throw
    in the ranges explains: ranges set differently from the simulation's).
    """

    sigma_distance_m: float = 0.01
    sigma_angle_deg: float = 1.0
    loss: str = "soft_l1"
    loss_scale: float = 1.0
    particles: int = 1000
    starts: int = 3
    starts_when_poor: int = 8
    poor_rms: float = 0.5           # residual RMS (sigmas) above which a fit is poor: the model does not explain
    widen_when_poor: float = 0.5
    stop_rms: float = 1e-3          # a local fit this good stops, and ends the search (readings are exact)
    distinct_unit: float = 0.15     # starting points nearer than this (max-norm in [0, 1]^6) count as one
    fd_step: float = 1e-6           # finite-difference step in unit coordinates
    max_nfev: int = 40              # per start
    prior_precision: float = 12.0   # 1 / variance of a uniform draw on [0, 1]: the ranges as a prior
    seed: int = 0                   # of the prior particles

    def for_noise(self, noise) -> FitConfig:
        """These settings for readings with sensor noise (a NoiseConfig): sigmas no smaller than the noise's,
        and no exact stop (a noisy fit never reaches an RMS of 1e-3)."""
        if not noise.enabled:
            return self
        return replace(self, sigma_distance_m=max(self.sigma_distance_m, noise.distance_m),
                       sigma_angle_deg=max(self.sigma_angle_deg, noise.angle_deg), stop_rms=0.0)

    def __post_init__(self):
        if self.loss not in LOSSES:
            raise ValueError(f"loss must be one of {LOSSES}, got {self.loss!r}")


LOSSES = ("linear", "soft_l1")      # scipy's names; the particles are scored with the same one


@dataclass(frozen=True)
class Solution:
    """One fitted throw: parameters (x0, y0, z0, speed, down, lateral), its Throw, residual RMS (sigmas)."""

    theta: np.ndarray
    throw: Throw
    rms: float


class TrajectoryFit:
    """Accumulates one throw's readings and fits the throw to them; ``reset`` starts the next throw."""

    def __init__(self, space: ThrowSpace, config: FitConfig = FitConfig()):
        self.space = space
        self.config = config
        rng = np.random.default_rng(config.seed)
        self.particles = space.sample(rng, config.particles)
        self._particle_theta = space.params(self.particles)
        self.reset()

    def reset(self) -> None:
        """Forget the readings (a new throw)."""
        self.readings: list = []
        self._particle_cost = np.zeros(len(self.particles))
        self._scored = 0       # readings in _particle_cost: scored when starts are wanted (most throws never fit)
        self.best: Solution | None = None

    def add(self, reading: Reading) -> None:
        """Add a reading (the prior particles are scored on it when starting points are next wanted)."""
        self.readings.append(reading)

    def _score_particles(self) -> None:
        """Score every prior particle on the readings not yet scored."""
        for reading in self.readings[self._scored:]:     # one at a time: the same sums as when added
            r = self.residuals(self._particle_theta, [reading])
            self._particle_cost += np.sum(self._rho(r * r), axis=1)
        self._scored = len(self.readings)

    def residuals(self, theta, readings=None) -> np.ndarray:
        """Weighted residuals (M x 2N): predicted minus read distance and angle, over the sigmas."""
        readings = self.readings if readings is None else readings
        q = np.array([r.position for r in readings])
        h = np.array([r.hand for r in readings])
        d, a = self.space.predict(theta, q, h)
        c = self.config
        rd = (d - np.array([r.distance_m for r in readings])) / c.sigma_distance_m
        ra = (a - np.array([r.angle_deg for r in readings])) / c.sigma_angle_deg
        return np.concatenate([rd, ra], axis=1)

    def _rho(self, z: np.ndarray) -> np.ndarray:
        s2 = self.config.loss_scale ** 2
        return 2.0 * s2 * (np.sqrt(1.0 + z / s2) - 1.0) if self.config.loss == "soft_l1" else z

    def starting_points(self, count: int, extra=()) -> list:
        """``count`` unit-coordinate starts: ``extra`` (e.g. the last fit), then the best distinct particles."""
        if self.particles.shape[1] == 0:
            return [self.particles[0]]    # every range is a single value: nothing to fit
        chosen = [np.clip(np.asarray(u, dtype=float), 0.0, 1.0) for u in extra][:count]
        self._score_particles()
        for i in np.argsort(self._particle_cost):
            if len(chosen) >= count:
                break
            u = self.particles[i]
            if all(np.max(np.abs(u - v)) > self.config.distinct_unit for v in chosen):
                chosen.append(u)
        return chosen

    def fit(self) -> Solution:
        """The best local fit over the readings, from the last best fit and the best-scoring particles.

        Stops at the first start that fits to ``stop_rms``; tries up to ``starts_when_poor`` while poor.
        """
        c = self.config
        extra = [self.space.unit(self.best.theta)] if self.best else []
        best = None
        for i, u in enumerate(self.starting_points(max(c.starts, c.starts_when_poor), extra)):
            if i >= c.starts and best.rms <= c.poor_rms:
                break
            solution = self._local_fit(u)
            if best is None or solution.rms < best.rms:
                best = solution
            if best.rms < c.stop_rms:
                break
        if best.rms > c.poor_rms and c.widen_when_poor > 0:
            wide = self.space.widened(c.widen_when_poor)
            for theta in [best.theta] + ([self.best.theta] if self.best else []):
                solution = self._local_fit(np.clip(wide.unit(theta), 0.0, 1.0), wide)
                best = solution if solution.rms < best.rms else best
        self.best = best
        return best

    def _local_fit(self, u0, space: ThrowSpace | None = None) -> Solution:
        """Bounded least squares from unit coordinates u0 of ``space`` (default: the ranges)."""
        c, space = self.config, space or self.space
        if len(u0) == 0:
            return self._solution(np.zeros(0), space)
        stop_cost = 0.5 * 2 * len(self.readings) * c.stop_rms ** 2

        def fun(u):
            return self.residuals(space.params(u)[None, :])[0]

        x = least_squares_until(fun, np.clip(u0, 1e-9, 1 - 1e-9), stop_cost,
                                jac=lambda u: self.jacobian(u, space=space), bounds=(0.0, 1.0), method="trf",
                                loss=c.loss, f_scale=c.loss_scale, max_nfev=c.max_nfev)
        return self._solution(x, space)

    def _solution(self, u, space: ThrowSpace) -> Solution:
        theta = space.params(u)
        r = self.residuals(theta[None, :])[0]
        return Solution(theta, space.throw(theta), float(np.sqrt(np.mean(r * r))))

    def jacobian(self, u, positions=None, hands=None, space: ThrowSpace | None = None) -> np.ndarray:
        """d(residual)/du (2N x n) at unit coordinates u of ``space``, by forward differences (one batch).

        With ``positions`` and ``hands`` (N x 3) given: of the predictions at those poses instead.
        """
        c, space = self.config, space or self.space
        u = np.asarray(u, dtype=float)
        step = np.where(u + c.fd_step <= 1.0, c.fd_step, -c.fd_step)
        batch = space.params(np.vstack([u, u + np.diag(step)]))
        if positions is None:
            r = self.residuals(batch)
        else:
            d, a = self.space.predict(batch, positions, hands)
            r = np.concatenate([d / c.sigma_distance_m, a / c.sigma_angle_deg], axis=1)
        return ((r[1:] - r[0]) / step[:, None]).T

    def information_gain(self, positions, hands) -> np.ndarray:
        """Per pose (N x 3 positions m, hands unit): how much a reading there would shrink the fit's uncertainty.

        log det of the information (prior + readings, linearised at the best fit) with the reading over
        without it: the D-optimal design criterion. Needs a fit first.
        """
        u = np.clip(self.space.unit(self.best.theta), 0.0, 1.0)
        J = self.jacobian(u)
        info = J.T @ J + self.config.prior_precision * np.eye(len(u))
        n = len(positions)
        Jc = self.jacobian(u, positions, hands).reshape(2, n, len(u)).transpose(1, 0, 2)   # N x 2 x n
        S = np.eye(2) + Jc @ np.linalg.solve(info, Jc.transpose(0, 2, 1))
        return np.linalg.slogdet(S)[1]
