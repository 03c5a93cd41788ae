"""The straightforward implementations that the fast paths replaced, kept as references for their tests:
kinematics (numpy, main 57ee01d), the exact errors (feedback, main 041e5bc), and what else the tests compare
against."""

from __future__ import annotations

import numpy as np

from ur10_catch.game.throws import fall_time
from ur10_catch.robot import kinematics
from ur10_catch.robot.kinematics import Ur10Model, WristSingularity


def _dh_matrix(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def forward(q, model: Ur10Model = kinematics.UR10) -> np.ndarray:
    """4x4 transform base_link -> tool0 for joint angles q (rad)."""
    T = np.eye(4)
    for theta, (d, a, alpha) in zip(q, model.dh):
        T = T @ _dh_matrix(theta, d, a, alpha)
    return T


def inverse_all(T: np.ndarray, model: Ur10Model = kinematics.UR10, q_ref=None,
                wrist: WristSingularity = kinematics.WRIST_SINGULARITY) -> np.ndarray:
    """Every analytic IK solution (n x 6, rad, each in (-pi, pi]) for the tool0 transform T; may be empty.

    At the wrist singularity (wrist 2 at 0 or pi) a branch's solutions are a one-parameter family; the
    member within the limits nearest ``q_ref`` (rad, default zeros) stands for it (see WristSingularity).
    """
    R, p = T[:3, :3], T[:3, 3]
    q_ref = np.zeros(6) if q_ref is None else np.asarray(q_ref, dtype=float)
    solutions = []
    for t1 in _shoulder_pans(p - model.d6 * R[:, 2], model):
        T1 = _dh_inverse(t1, model.d1, 0.0, np.pi / 2) @ T    # tool0 in frame 1
        # Along frame 1's z (the shoulder-lift axis) tool0's axes read z: cos(wrist 2), and (x, y):
        # sin(wrist 2) times (cos, -sin)(wrist 3).
        xn, yn, zn = T1[2, 0], T1[2, 1], T1[2, 2]
        s5_abs = np.hypot(xn, yn)   # |sin(wrist 2)|: well conditioned near 0 and pi, where arccos is not
        signs = np.array([1.0, -1.0])   # wrist 2 on either side, wrist 3 turned to match
        t5, t6 = np.arctan2(signs * s5_abs, zn), np.arctan2(-signs * yn, signs * xn)
        if s5_abs >= wrist.near_sin:
            rows = _arm_rows(T1, t1, t5, t6, model)
            solutions.extend(rows[~np.isnan(rows[:, 1])])
            continue
        half_turn = wrist.pose_tolerance_rad / s5_abs if s5_abs > 0.0 else np.inf
        if half_turn >= np.pi:   # the singularity: one family (both signs give it), wrist 3 free
            t5, t6, half_turn = t5[:1], np.array([q_ref[5]]), np.pi
        for t5_i, t6_i in zip(t5, t6):
            solutions.extend(kinematics._nearest_in_family(T1, t1, t5_i, t6_i, half_turn, q_ref, model, wrist))
    if not solutions:
        return np.empty((0, 6))
    return np.angle(np.exp(1j * np.array(solutions)))


def _dh_inverse(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """The inverse of _dh_matrix (a rigid transform: transposed rotation, rotated negated translation)."""
    M = _dh_matrix(theta, d, a, alpha)
    inv = np.eye(4)
    inv[:3, :3] = M[:3, :3].T
    inv[:3, 3] = -M[:3, :3].T @ M[:3, 3]
    return inv


def _shoulder_pans(p5: np.ndarray, model: Ur10Model) -> tuple:
    """The two shoulder-pan angles (rad) that put the wrist centre p5 (m) at offset d4 from the arm plane."""
    r = np.hypot(p5[0], p5[1])
    if r < abs(model.d4) - kinematics.REACH_ROUNDING_M:
        return ()
    phi = np.arctan2(p5[1], p5[0])
    psi = np.arccos(np.clip(model.d4 / r, -1.0, 1.0))
    return (phi + psi + np.pi / 2, phi - psi + np.pi / 2)


def _arm_rows(T1: np.ndarray, t1: float, t5, t6, model: Ur10Model) -> np.ndarray:
    """Solutions (2k x 6, rad) for tool0 at T1 (in frame 1) with shoulder pan t1 and wrists 2 and 3 at each
    pair of t5, t6 (k,): elbow up in the first k rows, elbow down in the rest; NaN where it cannot reach."""
    a2, a3 = model.a2, model.a3
    t5, t6 = np.broadcast_arrays(np.atleast_1d(t5), np.atleast_1d(t6))
    c5, s5, c6, s6 = np.cos(t5), np.sin(t5), np.cos(t6), np.sin(t6)
    # Frame 4 = T1 inv(T56) inv(T45), written out: its x axis and origin are all the planar arm needs.
    x, y, z = T1[:3, 0, None], T1[:3, 1, None], T1[:3, 2, None]
    x4 = (x * c6 - y * s6) * c5 - z * s5
    o4 = (x * s6 + y * c6) * model.d5 + (T1[:3, 3] - model.d6 * T1[:3, 2])[:, None]
    px, pz = np.concatenate([o4[0], o4[0]]), np.concatenate([o4[1], o4[1]])
    # In frame 1 the shoulder-elbow plane is x-y (z1 is the shoulder axis): planar 2R + wrist 1.
    c3 = (px * px + pz * pz - a2 * a2 - a3 * a3) / (2 * a2 * a3)
    slack = np.hypot(px, pz) * kinematics.REACH_ROUNDING_M / (a2 * a3)   # c3 change for REACH_ROUNDING_M of reach
    t3 = np.where(np.abs(c3) > 1.0 + slack, np.nan, np.arccos(np.clip(c3, -1, 1)))
    t3[len(t5):] *= -1.0
    t2 = np.arctan2(pz, px) - np.arctan2(a3 * np.sin(t3), a2 + a3 * np.cos(t3))
    phi4 = np.arctan2(x4[1], x4[0])
    t4 = np.concatenate([phi4, phi4]) - t2 - t3
    return np.column_stack([np.full_like(t2, t1), t2, t3, t4, np.concatenate([t5, t5]), np.concatenate([t6, t6])])


def nearest_solution(T: np.ndarray, q_ref, model: Ur10Model = kinematics.UR10) -> np.ndarray | None:
    """The IK solution for T inside the limits nearest q_ref (each joint shifted by 2 pi as allowed)."""
    q_ref = np.asarray(q_ref, dtype=float)
    solutions = inverse_all(T, model, q_ref)
    if not len(solutions):
        return None
    unwrapped, ok = kinematics.unwrap_rows(solutions, q_ref, np.array(model.lower), np.array(model.upper))
    cost = np.where(ok, np.sum(np.abs(unwrapped - q_ref), axis=1), np.inf)
    best = int(np.argmin(cost))
    return unwrapped[best] if ok[best] else None


def place_each(scene, q) -> None:
    """main's BulletScene._place: one resetJointState per joint, through the BulletClient wrapper."""
    for index, angle in zip(scene._arm_joints, q):
        scene._p.resetJointState(scene.robot, index, float(angle))


def contacts(scene) -> list:
    """main's BulletScene.contacts, through the BulletClient wrapper."""
    scene._p.performCollisionDetection()
    raw = scene._p.getContactPoints(scene.robot, scene.robot) + scene._p.getContactPoints(scene.robot, scene.floor)
    return [scene._contact(c) for c in raw if c[8] < 0.0]


def cubic_real_roots(a, b, c) -> np.ndarray:
    """main's feedback.cubic_real_roots: real roots (3 x ...; NaN where absent) of t^3 + a t^2 + b t + c,
    both closed-form branches everywhere, then np.where, Newton-polished."""
    p = b - a * a / 3.0
    q = (2.0 * a * a / 27.0 - b / 3.0) * a + c
    disc = q * q / 4.0 + p * p * p / 27.0
    three = disc < 0.0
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
    """main's feedback.closest_approach: closest times (M x N, s) and distances (M x N, m) of M throws to N
    points, from the five candidate times stacked (5 x M x N) and np.argmin."""
    g = gravity_mps2
    p0, v = np.atleast_2d(launch_points), np.atleast_2d(velocities)
    vx, vy, vz = v[:, 0:1], v[:, 1:2], v[:, 2:3]
    q = np.atleast_2d(np.asarray(points, dtype=float))
    rx, ry, rz = p0[:, 0:1] - q[:, 0], p0[:, 1:2] - q[:, 1], p0[:, 2:3] - q[:, 2]
    T = fall_time(p0[:, 2:3], vz, g)
    times = np.zeros((5,) + rx.shape)
    times[1] = T
    roots = cubic_real_roots(-3.0 * vz / g, 2.0 * (vx * vx + vy * vy + vz * vz - g * rz) / (g * g),
                             2.0 * (rx * vx + ry * vy + rz * vz) / (g * g))
    times[2:] = np.where((roots > 0.0) & (roots < T), roots, 0.0)
    ox, oy = rx + vx * times, ry + vy * times
    oz = rz + (vz - 0.5 * g * times) * times
    d2 = ox * ox + oy * oy + oz * oz
    best = np.argmin(d2, axis=0)
    return np.choose(best, times), np.sqrt(np.min(d2, axis=0))


def errors_grid(launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """main's feedback.errors_grid: distance (M x N, m) and angular (M x N, deg) errors of M throws at N
    tool positions with unit hand vectors (N x 3)."""
    t, distance = closest_approach(launch_points, velocities, gravity_mps2, points)
    v = np.atleast_2d(velocities)
    vx, vy, wz = v[:, 0:1], v[:, 1:2], v[:, 2:3] - gravity_mps2 * t
    h = np.atleast_2d(np.asarray(hands, dtype=float))
    cos = (vx * h[:, 0] + vy * h[:, 1] + wz * h[:, 2]) / np.sqrt(vx * vx + vy * vy + wz * wz)
    return distance, np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def frame_with_z(z_axis, roll_rad: float = 0.0) -> np.ndarray:
    """transforms.frame_with_z with numpy's cross products (main 07795dd)."""
    from ur10_catch.robot.transforms import axis_rotation
    z = np.asarray(z_axis, dtype=float)
    z = z / np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z]) @ axis_rotation(2, roll_rad)


def position_jacobian(q, model: Ur10Model = kinematics.UR10, eps: float = 1e-6) -> np.ndarray:
    """tool0's positional Jacobian (3 x 6) by forward differences of forward kinematics (main 07795dd)."""
    p0 = forward(q, model)[:3, 3]
    J = np.empty((3, 6))
    for i in range(6):
        dq = np.array(q, dtype=float)
        dq[i] += eps
        J[:, i] = (forward(dq, model)[:3, 3] - p0) / eps
    return J


def scoring_rows(theta: np.ndarray, w: np.ndarray) -> tuple:
    """(weights, rows) of the distinct rows of theta in order of first occurrence, each with its copies'
    summed weight, by np.unique(axis=0) (Posterior.scoring_particles, main 07795dd)."""
    rows, first, inverse = np.unique(theta, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return np.bincount(rank[inverse.reshape(-1)], weights=w, minlength=len(order)), rows[order]


def coursework_errors(profile, launch_points, velocities, gravity_mps2: float, points, hands) -> tuple:
    """CourseworkProfile.errors as main 2b0667b had it: every sample's squared distance to every point, the
    first nearest's distance and its chord's angle to the hand."""
    s, counts = profile.samples(launch_points, velocities, gravity_mps2)
    chords = profile.chords(s, counts)
    q = np.atleast_2d(np.asarray(points, dtype=float))                             # N x 3
    h = np.atleast_2d(np.asarray(hands, dtype=float))
    d2 = np.sum((s[:, None, :, :] - q[None, :, None, :]) ** 2, axis=-1)            # M x N x K
    nearest = np.argmin(d2, axis=2)                                                # first nearest sample
    distance = np.sqrt(np.take_along_axis(d2, nearest[..., None], axis=2)[..., 0])
    chord = np.take_along_axis(chords[:, None, :, :], nearest[..., None, None], axis=2)[:, :, 0]
    dot = np.sum(chord * h[None, :, :], axis=-1)
    norms = np.linalg.norm(chord, axis=-1) * np.linalg.norm(h, axis=-1)[None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        angle = np.degrees(np.arccos(np.clip(dot / norms, -1.0, 1.0)))
    return distance, angle


def aim_solutions(aim, position, hand, q_now) -> list:
    """Aim.solutions as main 2b0667b had it: each roll's catch_rotation, each IK row unwrapped alone."""
    q_now = np.asarray(q_now, dtype=float)
    T = np.eye(4)
    T[:3, 3] = position
    found = []
    for roll in aim._rolls:
        T[:3, :3] = aim.profile.catch_rotation(hand, roll)
        for q in kinematics.inverse_all(T, aim.model, q_now):
            if aim.profile.hand_is_tool_z:
                q[5] = q_now[5]
            q = kinematics.unwrap_near(q, q_now, aim._lower, aim._upper)
            if q is not None:
                found.append(q)
    return sorted(found, key=lambda q: float(np.max(np.abs(q - q_now))))


def aim_first_catch(aim, positions, hands, times, q_now):
    """Aim.first_catch as main 2b0667b had it: each bar from scratch, every manipulability taken anew."""
    from itertools import islice

    from ur10_catch.game.reach import manipulability
    from ur10_catch.strategies.model.aim import Target

    def at_bar(bar):
        q = np.asarray(q_now, dtype=float)
        checked = 0
        for position, hand, t in list(zip(positions, hands, times))[:aim.config.max_tried]:
            candidates = [Target(position, hand, x, float(t)) for x in aim_solutions(aim, position, hand, q)]
            good = list(islice((c for c in candidates if manipulability(c.joints, aim.model) >= bar), 2))
            for target in good:
                if aim.path_free(q, target.joints):
                    return target
            checked += bool(good)
            if checked >= aim.config.max_checked:
                break
        return None

    c = aim.config
    target = at_bar(c.min_manipulability)
    if target is None and c.fallback_manipulability < c.min_manipulability:
        target = at_bar(c.fallback_manipulability)
    return target


def coursework_flight_targets(profile, throw, count: int, min_height_m: float = 0.0) -> tuple:
    """CourseworkProfile.flight_targets as main 2b0667b had it (its flight_targets_of_many: this, flight by flight)."""
    s, counts = profile.samples(throw.launch_point, throw.launch_velocity, throw.gravity_mps2)
    last = counts[0] - 1 if min_height_m <= 0.0 else max(int(np.sum(s[0, :counts[0], 2] >= min_height_m)) - 1, 0)
    pick = np.unique(np.linspace(0, last, count).round().astype(int))
    return pick * profile.sample_dt_s, s[0, pick], profile.chords(s, counts)[0, pick]
