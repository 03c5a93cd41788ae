"""How the exact errors change with the throw: their derivatives by launch point and launch velocity.

For a point q and the flight p(t) = p0 + v t + g t^2 / 2, the distance error is |p(t*) - q| at the closest
time t* in [0, T] and the angle is the hand's to the velocity w = v + g t* there. Where t* is interior,
(p - q) . w = 0 defines it, and the implicit function theorem gives dt*/d(p0, v); at the launch t* = 0
stays put; at the floor t* = T moves with the throw. Differentiating through t* exactly (rather than by
finite differences, one batch of errors per unknown) is what lets a projection move hundreds of candidate
throws at once for the price of one.
"""

from __future__ import annotations

import numpy as np

from .feedback import closest_approach
from .throws import fall_time


def errors_with_gradients(launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """(distance M x N m, angle M x N deg, d distance M x N x 6, d angle M x N x 6) of M throws at N tool
    poses; the derivatives are by (x0, y0, z0 m, vx, vy, vz m/s), in m per unit and deg per unit.

    The errors are errors_grid's. Where the object passes through the tool point (distance 0) or flies
    along or against the hand (angle 0 or 180 deg) an error is not differentiable; its gradient is then
    finite (the distance's and angle's zero-safe forms), not NaN.
    """
    g = gravity_mps2
    p0, v = np.atleast_2d(launch_points)[:, None, :], np.atleast_2d(velocities)[:, None, :]   # M x 1 x 3
    q = np.atleast_2d(np.asarray(points, dtype=float))[None]                                 # 1 x N x 3
    h = np.atleast_2d(np.asarray(hands, dtype=float))[None]
    t, distance = closest_approach(launch_points, velocities, g, points)                     # M x N
    flight = fall_time(p0[:, :, 2], v[:, :, 2], g)                                           # M x 1
    down = np.array([0.0, 0.0, -g])
    ts = t[..., None]
    r = p0 + v * ts + 0.5 * down * ts * ts - q                                               # M x N x 3
    w = v + down * ts                                                                        # velocity at t*
    dt = _closest_time_gradient(r, w, ts, down, t == 0.0, t == flight)                        # M x N x 6
    # d r / d(p0, v) at fixed t is [I, t I]; the closest time's motion adds w dt.
    rw = np.sum(r * w, axis=-1)[..., None]
    dd = np.concatenate([r, r * ts], axis=-1) + rw * dt
    dd /= np.maximum(distance, 1e-12)[..., None]
    speed = np.linalg.norm(w, axis=-1)[..., None]
    cos = np.clip(np.sum(w * h, axis=-1)[..., None] / speed, -1.0, 1.0)
    dcos_dw = (h - cos * w / speed) / speed                                                  # M x N x 3
    # d w / d(p0, v) = [0, I] + down dt^T
    dcos = np.concatenate([np.zeros_like(dcos_dw), dcos_dw], axis=-1) + np.sum(dcos_dw * down, axis=-1)[..., None] * dt
    sin = np.sqrt(np.maximum(1.0 - cos * cos, 1e-24))
    angle = np.degrees(np.arccos(cos[..., 0]))
    return distance, angle, dd, -np.degrees(dcos / sin)


def _closest_time_gradient(r, w, ts, down, at_launch, at_floor) -> np.ndarray:
    """d t* / d(p0, v) (M x N x 6): from (p - q) . w = 0 where interior, 0 at the launch, dT at the floor."""
    ft = np.sum(w * w, axis=-1) + np.sum(r * down, axis=-1)                                  # d/dt (r . w)
    interior = -np.concatenate([w, ts * w + r], axis=-1) / np.where(np.abs(ft) > 1e-12, ft, np.inf)[..., None]
    # z(T) = 0: dT/dz0 = -1 / w_z, dT/dvz = -T / w_z (w_z < 0 at the floor)
    wz = np.where(np.abs(w[..., 2]) > 1e-12, w[..., 2], -1e-12)[..., None]
    floor = np.zeros_like(interior)
    floor[..., 2:3] = -1.0 / wz
    floor[..., 5:6] = -ts / wz
    return np.where(at_launch[..., None], 0.0, np.where(at_floor[..., None], floor, interior))
