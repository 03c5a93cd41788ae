"""The throw's posterior as weighted particles: prior draws, reweighted by every reading, kept alive by moves.

Particles are unit coordinates of the throw ranges' box (strategies.model.forward.ThrowSpace), uniform prior.
A reading's likelihood is Gaussian in its residuals over sigmas that combine the sensor noise with a
kernel (the tolerance that keeps exact readings from making the posterior a set of measure zero), with a
soft-l1 tail so one odd reading cannot wipe out every particle. A new reading is assimilated in tempered
steps (each keeping the effective sample size up), each followed by a resampling and Metropolis moves
(a Gaussian random walk shaped by the particles' own spread), the resample-move scheme of SMC samplers.
With exact readings on a profile whose errors are smooth, every reading after the first (the first too, with
projected_first) is taken instead by projection (strategies.model.projection): the prior draws that explain all the
readings best, moved onto the throws that explain them exactly. Weighted particles degenerate on that set
of measure zero (their catch scores were confident beyond what they caught); the projected ones stay spread
along it.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from ...config import CatchConfig, NoiseConfig
from .forward import Reading, ThrowSpace
from .projection import ProjectionConfig, project


@dataclass(frozen=True)
class PosteriorConfig:
    """Particle counts, likelihood widths and the moves that keep the particles diverse.

    The sigmas are sqrt(noise^2 + kernel^2) (m, deg). ``prior_particles`` draws score the first reading
    (cached per tool pose: the start pose repeats); ``particles`` are kept after that. A reading is taken in
    tempered steps keeping the effective sample size at ``ess_fraction`` of the particles, at most
    ``max_stages`` of them, each followed by ``moves`` Metropolis steps of scale ``move_scale`` times the
    particles' spread. ``tail`` (sigmas) is where the soft-l1 loss turns from quadratic to linear.
    With ``project_exact`` (and exact readings, smooth errors), readings are taken by projection: the ``pool``
    prior draws nearest the first reading are kept, the ``projected`` of them nearest every reading so far
    (summed squares in ``projection``'s metric; ``projected_first`` for the first reading alone, 0: weigh the
    prior draws instead) are projected, and those that reach its tolerance (at least the ``min_projected``
    nearest) are the particles, equally weighted.
    """

    prior_particles: int = 60000
    particles: int = 100            # per unknown (6 for exact, 3 for coursework)
    kernel_distance_m: float = 0.002
    kernel_angle_deg: float = 0.2
    tail: float = 3.0
    ess_fraction: float = 0.3
    max_stages: int = 6
    moves: int = 2                  # 3: the same mean moves on 7000 throws of both exact cells, 4.5 ms more if noisy
    move_scale: float = 0.6
    seed: int = 0
    project_exact: bool = True
    pool: int = 2500                # 5000 cost 1 ms a throw more for the same moves (4000 tuning throws)
    projected: int = 150            # 300 cost a quarter more time for the same moves (1000 tuning throws)
    projected_first: int = 0
    min_projected: int = 10
    projection: ProjectionConfig = field(default_factory=ProjectionConfig)

    def sigmas(self, noise: NoiseConfig) -> tuple:
        """(distance m, angle deg) sigmas of a reading's residuals: the noise and the kernel combined."""
        return (float(np.hypot(noise.distance_m, self.kernel_distance_m)),
                float(np.hypot(noise.angle_deg, self.kernel_angle_deg)))


@dataclass
class _Cloud:
    """Particles (N x n unit coordinates), their log-likelihood of every reading so far and log-weights."""

    u: np.ndarray
    loglik: np.ndarray
    logw: np.ndarray = field(default=None)

    def __post_init__(self):
        if self.logw is None:
            self.logw = np.zeros(len(self.u))


def ess(logw: np.ndarray) -> float:
    """Effective sample size of log-weights: (sum w)^2 / sum w^2."""
    w = np.exp(logw - np.max(logw))
    return float(w.sum() ** 2 / np.sum(w * w))


def normalised(logw: np.ndarray) -> np.ndarray:
    """Weights summing to one."""
    w = np.exp(logw - np.max(logw))
    return w / w.sum()


class Posterior:
    """Weighted particles over one throw's parameters; ``reset`` for a new throw, ``add`` each reading."""

    def __init__(self, space: ThrowSpace, config: PosteriorConfig = PosteriorConfig(),
                 noise: NoiseConfig = NoiseConfig()):  # noqa: B008 (frozen: a safe default)
        self.space = space
        self.config = config
        self.sigma_distance_m, self.sigma_angle_deg = config.sigmas(noise)
        self.rng = np.random.default_rng(config.seed)
        self.prior = space.sample(np.random.default_rng(config.seed), config.prior_particles)
        self._prior_cache: dict = {}
        self.projecting = config.project_exact and not noise.enabled and space.profile.errors_are_smooth
        self.reset()

    def reset(self) -> None:
        """A new throw: the prior draws, no readings; the moves' random stream starts over (reproducible)."""
        self.rng = np.random.default_rng(self.config.seed + 1)
        self.readings: list = []
        self.cloud = _Cloud(self.prior, np.zeros(len(self.prior)))
        self._pool = self._pool_cost = None   # with projection: prior draws near the readings, their summed squares

    def given(self, readings: list) -> Posterior:
        """A posterior with this one's prior, settings and caches after ``readings`` alone (this one is left
        as it is): what it would believe after readings not taken, for looking ahead."""
        other = copy.copy(self)
        other.reset()
        for reading in readings:
            other.add(reading)
        return other

    def loglik(self, u: np.ndarray, readings: list) -> np.ndarray:
        """Log-likelihood (N x R) of each of R ``readings`` for particles u (N x n): soft-l1 on the
        sigma-scaled residuals."""
        if not readings:
            return np.zeros((len(u), 0))
        q = np.array([r.position for r in readings])
        h = np.array([r.hand for r in readings])
        d, a = self.space.predict(self.space.params(u), q, h)
        return self._rho(d - np.array([r.distance_m for r in readings]),
                         a - np.array([r.angle_deg for r in readings]))

    def _rho(self, distance_residual_m, angle_residual_deg) -> np.ndarray:
        """-(soft-l1 loss) of the residuals over the sigmas, distance and angle summed."""
        c2 = self.config.tail ** 2
        zd2 = (distance_residual_m / self.sigma_distance_m) ** 2
        za2 = (angle_residual_deg / self.sigma_angle_deg) ** 2
        return -c2 * (np.sqrt(1.0 + zd2 / c2) + np.sqrt(1.0 + za2 / c2) - 2.0)

    def _prior_predictions(self, reading: Reading) -> tuple:
        """The prior draws' predicted distance (m) and angle (deg) at a reading's pose, cached by tool pose
        (every throw starts at the same one)."""
        key = (reading.position.tobytes(), reading.hand.tobytes())
        if key not in self._prior_cache:
            q, h = reading.position[None], reading.hand[None]
            self._prior_cache[key] = [x[:, 0] for x in self.space.predict(self.space.params(self.prior), q, h)]
        return self._prior_cache[key]

    def _prior_loglik(self, reading: Reading) -> np.ndarray:
        """The prior draws' log-likelihood of a reading."""
        d, a = self._prior_predictions(reading)
        return self._rho(d - reading.distance_m, a - reading.angle_deg)

    def _squares(self, d, a, reading: Reading) -> np.ndarray:
        """Squared residuals in the projection's metric of predictions d (m), a (deg) against a reading."""
        p = self.config.projection
        return ((d - reading.distance_m) / p.sigma_distance_m) ** 2 + ((a - reading.angle_deg) / p.sigma_angle_deg) ** 2

    def _add_projected(self, reading: Reading) -> None:
        """An exact reading: the pool's nearest draws, projected onto the throws that explain every reading."""
        c = self.config
        if self._pool is None:     # the pool: the prior draws nearest the first reading
            cost = self._squares(*self._prior_predictions(self.readings[0]), self.readings[0])
            keep = np.argpartition(cost, min(c.pool, len(cost)) - 1)[:c.pool]
            self._pool, self._pool_cost = self.prior[keep], cost[keep]
        if len(self.readings) > 1:
            q, h = reading.position[None], reading.hand[None]
            d, a = self.space.predict(self.space.params(self._pool), q, h)
            self._pool_cost = self._pool_cost + self._squares(d[:, 0], a[:, 0], reading)
        count = c.projected if len(self.readings) > 1 else c.projected_first
        nearest = np.argsort(self._pool_cost, kind="stable")[:count]
        u, rms = project(self.space, self.readings, self._pool[nearest], c.projection)
        on = rms < c.projection.tolerance
        if on.sum() < c.min_projected:
            on = np.argsort(rms, kind="stable")[:c.min_projected]
        u = u[on]
        self.cloud = _Cloud(u, self.loglik(u, self.readings).sum(axis=1))

    def add(self, reading: Reading) -> None:
        """Assimilate a reading: tempered reweighting, each step resampled and moved.

        The first reading of a throw weighs the many prior draws at once (their number is its tempering).
        """
        self.readings.append(reading)
        first = self.cloud.u is self.prior
        if self.projecting and (not first or self.config.projected_first):
            self._add_projected(reading)
            return
        new = self._prior_loglik(reading) if first else self.loglik(self.cloud.u, [reading])[:, 0]
        beta = 0.0
        for stage in range(self.config.max_stages):
            last = first or stage == self.config.max_stages - 1
            step = 1.0 - beta if last else self._next_step(self.cloud.logw, new, beta)
            self.cloud.logw = self.cloud.logw + step * new
            beta = 1.0 if last else beta + step
            new = self._resample_move(beta, new)
            if beta >= 1.0:
                break
        self.cloud.loglik = self.cloud.loglik + new

    def _next_step(self, logw: np.ndarray, new: np.ndarray, beta: float) -> float:
        """The largest tempering step (to at most 1 - beta) keeping the ESS at the configured fraction."""
        target = self.config.ess_fraction * len(logw)
        if 1.0 - beta < 1e-9 or ess(logw + (1.0 - beta) * new) >= target:
            return 1.0 - beta
        low, high = 0.0, 1.0 - beta
        for _ in range(10):
            mid = 0.5 * (low + high)
            low, high = (mid, high) if ess(logw + mid * new) >= target else (low, mid)
        return max(low, 1e-3 * (1.0 - beta))

    def _resample_move(self, beta: float, new: np.ndarray) -> np.ndarray:
        """Resample ``particles`` by weight, then Metropolis moves targeting prior x earlier readings x
        latest^beta; the cloud keeps the earlier readings' log-likelihood, the latest's is returned."""
        c, cloud = self.config, self.cloud
        w = normalised(cloud.logw)
        pick = systematic(w, c.particles * max(cloud.u.shape[1], 1), self.rng)
        u, old, nl = cloud.u[pick], cloud.loglik[pick], new[pick]
        spread = _spread(u) * c.move_scale
        for _ in range(c.moves if len(spread) else 0):
            proposal = u + self.rng.normal(size=u.shape) @ spread.T
            inside = np.all((proposal >= 0.0) & (proposal <= 1.0), axis=1)
            p_old, p_new = np.full(len(u), -np.inf), np.zeros(len(u))
            if inside.any():
                ll = self.loglik(proposal[inside], self.readings)
                p_old[inside], p_new[inside] = ll[:, :-1].sum(axis=1), ll[:, -1]
            accept = np.log(self.rng.uniform(size=len(u))) < (p_old + beta * p_new) - (old + beta * nl)
            u = np.where(accept[:, None], proposal, u)
            old, nl = np.where(accept, p_old, old), np.where(accept, p_new, nl)
        self.cloud = _Cloud(u, old)
        return nl

    @property
    def weights(self) -> np.ndarray:
        return normalised(self.cloud.logw)

    def thetas(self) -> np.ndarray:
        """The particles' throw parameters (N x 6)."""
        return self.space.params(self.cloud.u)

    def best_rms(self) -> float:
        """Residual RMS (sigmas, approximately) of the particle that explains the readings best."""
        if not self.readings:
            return 0.0
        return float(np.sqrt(-2.0 * np.max(self.cloud.loglik) / (2 * len(self.readings))))

    def scoring_particles(self, sample: int) -> tuple:
        """(weights, thetas) of up to ``sample`` particles drawn by weight (reproducibly), each distinct one
        once with its draws' weight: what scores use (a resampled cloud repeats particles)."""
        w, theta = self.weights, self.thetas()
        if len(w) > sample:
            keep = systematic(w, sample, np.random.default_rng(self.config.seed + 2))
            theta, w = theta[keep], np.full(sample, 1.0 / sample)
        first, inverse = distinct_rows(theta)
        return np.bincount(inverse, weights=w, minlength=len(first)), theta[first]

    def catch_matrix(self, positions, hands, catch: CatchConfig, soft: float, sample: int) -> tuple:
        """(weights S, thetas S x 6, soft catch S x N in [0, 1]) of the scoring particles at N tool poses."""
        w, theta = self.scoring_particles(sample)
        d, a = self.space.predict_near(theta, positions, hands, catch.distance_threshold_m)   # far: inf, no catch
        margin = np.minimum(1.0 - d / catch.distance_threshold_m, 1.0 - a / catch.angle_threshold_deg)
        return w, theta, np.clip(margin / soft, 0.0, 1.0)


def distinct_rows(x: np.ndarray) -> tuple:
    """(index of each distinct row's first occurrence, in the order they first occur; each row's distinct
    row number): np.unique(axis=0)'s grouping by a lexicographic sort, without its structured copy."""
    if len(x) == 0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    order = np.lexsort(x.T[::-1])                      # stable: a group's first member is its first occurrence
    ordered = x[order]
    starts = np.concatenate([[True], np.any(ordered[1:] != ordered[:-1], axis=1)])
    first = order[starts]
    rank = np.empty(len(first), dtype=int)
    rank[np.argsort(first, kind="stable")] = np.arange(len(first))   # groups numbered by first occurrence
    inverse = np.empty(len(x), dtype=int)
    inverse[order] = rank[np.cumsum(starts) - 1]
    return np.sort(first), inverse


def _spread(u: np.ndarray) -> np.ndarray:
    """A matrix L with L L^T the particles' covariance, with a small floor (unit coordinates)."""
    if u.shape[1] == 0:
        return np.zeros((0, 0))
    cov = np.atleast_2d(np.cov(u, rowvar=False))
    values, vectors = np.linalg.eigh(cov)
    return vectors * np.sqrt(np.maximum(values, 1e-8))


def systematic(w: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """n indices drawn by systematic resampling of weights w (summing to one)."""
    positions = (rng.uniform() + np.arange(n)) / n
    return np.minimum(np.searchsorted(np.cumsum(w), positions), len(w) - 1)
