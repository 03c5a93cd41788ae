"""Throws that give every reading exactly: prior draws moved onto that set, many at once.

With exact readings the posterior lives on the set of throws that reproduce every reading, a manifold of
measure zero that weighted particles only approximate (and degenerate on). Here each of K starting
points (unit coordinates of the throw ranges' box, strategies.model.forward.ThrowSpace) takes damped
Gauss-Newton steps, all K in one batch, towards its nearest point of that set: the least change that
explains the readings, so points spread along the set stay spread. Started from the prior draws that
explain the readings best (a thin tube around the set, uniform in the prior), the projected points sample
the posterior's support as the tube's width goes to zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .forward import ThrowSpace


@dataclass(frozen=True)
class ProjectionConfig:
    """The metric of residuals (m and deg that weigh the same), the steps and when a point counts as on the set.

    ``iterations`` damped Gauss-Newton steps (``damping`` on J^T J, each step at most ``max_step`` in unit
    coordinates, finite differences of ``fd_step``); a point whose residual RMS (in the metric's units) is
    below ``tolerance`` explains the readings; one below a tenth of it, or (after ``patience`` steps) no longer
    falling to ``progress`` times its last, stops moving.
    """

    sigma_distance_m: float = 0.01
    sigma_angle_deg: float = 1.0
    iterations: int = 3        # a fourth step: mean moves 1.934 against 1.935 on 4000 tuning throws, 1 ms more
    damping: float = 1e-6
    max_step: float = 0.2
    fd_step: float = 1e-6
    tolerance: float = 0.05
    patience: int = 3          # steps after which a point whose RMS fell less than to ``progress`` times stops
    progress: float = 0.8


def residuals(space: ThrowSpace, readings: list, u: np.ndarray, config: ProjectionConfig) -> np.ndarray:
    """Residuals (K x 2R, metric units) of points u (K x n) against R readings: predicted minus read,
    distances then angles."""
    q = np.array([r.position for r in readings])
    h = np.array([r.hand for r in readings])
    d, a = space.predict(space.params(u), q, h)
    return np.concatenate([(d - np.array([r.distance_m for r in readings])) / config.sigma_distance_m,
                           (a - np.array([r.angle_deg for r in readings])) / config.sigma_angle_deg], axis=1)


def residuals_and_jacobian(space: ThrowSpace, readings: list, u: np.ndarray, config: ProjectionConfig) -> tuple:
    """(residuals K x 2R, their Jacobian K x 2R x n by u) in the metric's units: exact derivatives where the
    profile's errors have them, else forward differences (one batch of errors per unknown)."""
    k, n = u.shape
    if space.profile.has_gradients:
        q = np.array([r.position for r in readings])
        h = np.array([r.hand for r in readings])
        d, a, dd, da = space.predict_with_gradients(u, q, h)
        r = np.concatenate([(d - np.array([x.distance_m for x in readings])) / config.sigma_distance_m,
                            (a - np.array([x.angle_deg for x in readings])) / config.sigma_angle_deg], axis=1)
        return r, np.concatenate([dd / config.sigma_distance_m, da / config.sigma_angle_deg], axis=1)
    step = np.where(u + config.fd_step <= 1.0, config.fd_step, -config.fd_step)            # K x n
    batch = np.concatenate([u] + [u + step[:, j, None] * np.eye(n)[j] for j in range(n)])  # (n+1)K x n
    r = residuals(space, readings, batch, config)
    return r[:k], ((r[k:].reshape(n, k, -1) - r[:k]) / step.T[:, :, None]).transpose(1, 2, 0)


def project(space: ThrowSpace, readings: list, u: np.ndarray, config: ProjectionConfig = ProjectionConfig()) -> tuple:
    """(points K x n moved towards throws giving every reading, their residual RMS K): damped Gauss-Newton in
    one batch, inside the box [0, 1]^n; points already within a tenth of the tolerance stop moving."""
    u = np.array(u, dtype=float)
    k, n = u.shape
    rms = np.full(k, np.inf)
    moving = np.arange(k)
    eye = np.eye(n)
    for i in range(config.iterations + 1):
        if n == 0 or len(moving) == 0:
            break
        r, jac = residuals_and_jacobian(space, readings, u[moving], config)
        before, rms[moving] = rms[moving], np.sqrt(np.mean(r * r, axis=1))
        keep = rms[moving] > 0.1 * config.tolerance
        if i >= config.patience:    # a point no longer closing in has found its own (wrong) minimum
            keep &= rms[moving] < config.progress * before
        if i == config.iterations or not keep.any():
            break
        moving, r, jac = moving[keep], np.nan_to_num(r[keep]), np.nan_to_num(jac[keep])
        jt = jac.transpose(0, 2, 1)
        du = -np.linalg.solve(jt @ jac + config.damping * eye, jt @ r[:, :, None])[:, :, 0]
        du *= np.minimum(1.0, config.max_step / np.maximum(np.max(np.abs(du), axis=1, keepdims=True), 1e-300))
        u[moving] = np.clip(u[moving] + du, 0.0, 1.0)
    if n == 0:
        r = residuals(space, readings, u, config)
        rms = np.sqrt(np.mean(r * r, axis=1))
    return u, rms
