"""Every fast path against the straightforward implementation it replaced (tests/reference_impl.py), on
thousands of seeded random inputs with the singular and limit cases mixed in."""

from __future__ import annotations

import numpy as np
import pytest
import reference_impl as ref
from oracles import inverse_batch, urdf_link_pose

from ur10_catch.robot import batched_ik, kinematics
from ur10_catch.robot.transforms import axis_rotation

TOL = 1e-9
LOWER, UPPER = np.array(kinematics.UR10.lower), np.array(kinematics.UR10.upper)


def random_rotation(rng) -> np.ndarray:
    q = rng.normal(size=4)
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def special_joints(rng, n: int) -> np.ndarray:
    """Joints with the singular and limit values mixed in: wrist 2 at or near 0 and pi, a straight or
    folded elbow, joints at +-pi and +-2 pi (the limits), the shoulder's wrist centre on the base axis."""
    q = rng.uniform(LOWER, UPPER, size=(n, 6))
    kind = rng.integers(0, 6, n)
    near = rng.choice([0.0, 1e-13, -1e-9, 1e-7, 3e-6, np.pi, np.pi - 1e-8, -np.pi + 1e-12], n)
    q[kind == 0, 4] = near[kind == 0]
    q[kind == 1, 2] = rng.choice([0.0, 1e-9, np.pi, -np.pi], int(np.sum(kind == 1)))
    edges = rng.choice([-1.0, 1.0], (n, 6)) * np.array([2 * np.pi] * 2 + [np.pi] + [2 * np.pi] * 3)
    pick = (kind == 2)[:, None] & (rng.random((n, 6)) < 0.5)
    q[pick] = edges[pick]
    q[kind == 3, 4] = 0.0
    q[kind == 3, 2] = 0.0
    return q


def poses(rng, n: int) -> list:
    """Tool transforms: of random and special joints, and random rotations at random points (some beyond
    reach, some near the base axis)."""
    q = np.vstack([rng.uniform(LOWER, UPPER, size=(n // 3, 6)), special_joints(rng, n // 3)])
    out = [ref.forward(x) for x in q]
    for _ in range(n - len(out)):
        T = np.eye(4)
        T[:3, :3] = random_rotation(rng)
        T[:3, 3] = rng.uniform(-1.6, 1.6, 3) * rng.choice([1.0, 0.1, 1e-3])
        out.append(T)
    return out


def edge_poses(rng, n: int, at_edges: int, inside: float) -> list:
    """poses(rng, n), the first ``at_edges`` of them moved to an edge of reach: the wrist centre onto the
    shoulder's cylinder (radius d4 about the base axis), or its distance from that axis scaled by 1 + 1e-9 or
    1 - ``inside`` (poses at full stretch stay about there)."""
    targets = poses(rng, n)
    for T in targets[:at_edges]:
        p5 = T[:3, 3] - kinematics.UR10.d6 * T[:3, 2]
        scale = rng.choice([kinematics.UR10.d4 / max(np.hypot(p5[0], p5[1]), 1e-9), 1.0 + 1e-9, 1.0 - inside])
        T[:2, 3] = p5[:2] * scale + kinematics.UR10.d6 * T[:2, 2]
    return targets


# Within this |sin| of the wrist singularity (wrist 2 at 0 or pi: wrist 3 is rounding over sin(wrist 2), the
# family search resolves 1e-7 rad) or of a straight or folded elbow (an ulp in cos(elbow) near +-1 is
# sqrt(1e-16) rad of elbow) the solutions are ill-conditioned: an ulp in the transform moves them by more than
# TOL, so there the two must agree to SINGULAR_TOL and both reach the pose.
NEAR_SINGULAR = 1e-5
SINGULAR_TOL = 1e-6


def tolerance(q) -> float:
    return SINGULAR_TOL if min(abs(np.sin(q[4])), abs(np.sin(q[2]))) < NEAR_SINGULAR else TOL


def equal_nan(a, b) -> bool:
    """np.array_equal(a, b, equal_nan=True), which numpy < 1.19 lacks: equal shapes, equal values or both NaN."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def same_angles(a, b) -> bool:
    """Equal to TOL (SINGULAR_TOL near the wrist singularity), angles modulo 2 pi (pi and -pi are one); NaN
    where the other is NaN (the family search can return a NaN row, main 57ee01d's too)."""
    return all(np.array_equal(np.isnan(x), np.isnan(y))
               and np.all(np.abs(np.angle(np.exp(1j * (x - y))))[~np.isnan(y)] <= tolerance(y)) for x, y in zip(a, b))


def reaches(q, T) -> bool:
    return bool(np.allclose(ref.forward(q), T, atol=1e-7))


@pytest.fixture(scope="module")
def cases():
    rng = np.random.default_rng(12)
    targets = poses(rng, 3000)
    refs = [rng.uniform(LOWER, UPPER) if k % 3 else special_joints(rng, 1)[0] for k in range(len(targets))]
    return targets, refs


def test_inverse_all_equals_the_reference(cases):
    for T, q_ref in zip(*cases):
        got, want = kinematics.inverse_all(T, q_ref=q_ref), ref.inverse_all(T, q_ref=q_ref)
        assert got.shape == want.shape, (T, q_ref)
        assert same_angles(got, want), (T, q_ref)
        assert all(reaches(q, T) for q in got if tolerance(q) > TOL and not np.any(np.isnan(q)))


def test_inverse_all_many_stacks_inverse_all_bit_for_bit(cases):
    targets, refs = cases
    for start in range(0, 600, 6):      # 6 transforms a call, each group with its first reference
        Ts, q_ref = targets[start:start + 6], refs[start]
        want = np.concatenate([kinematics.inverse_all(T, q_ref=q_ref) for T in Ts])
        assert equal_nan(kinematics.inverse_all_many(Ts, q_ref=q_ref), want), start
    assert kinematics.inverse_all_many(np.empty((0, 4, 4))).shape == (0, 6)


def same_choice(got, want, T, q_ref) -> bool:
    """got is want (to its tolerance), or an equally near solution: the elbow-up and elbow-down solutions
    have one sum of shoulder-lift, elbow and wrist 1, so their L1 distances to a far reference tie exactly
    and rounding picks one (an ulp either way)."""
    if np.all(np.abs(got - want) <= tolerance(want)):
        return True
    cost = np.sum(np.abs(got - q_ref))
    unwrapped, ok = kinematics.unwrap_rows(ref.inverse_all(T, q_ref=q_ref), q_ref, LOWER, UPPER)
    tie = abs(cost - np.sum(np.abs(want - q_ref))) <= TOL
    return tie and any(np.all(np.abs(got - u) <= TOL) for u in unwrapped[ok])


def test_nearest_solution_equals_the_reference(cases):
    solved = ties = 0
    for T, q_ref in zip(*cases):
        got, want = kinematics.nearest_solution(T, q_ref), ref.nearest_solution(T, q_ref)
        assert (got is None) == (want is None), (T, q_ref)
        if want is not None:
            solved += 1
            ties += not np.all(np.abs(got - want) <= tolerance(want))
            assert same_choice(got, want, T, q_ref), (T, q_ref, got, want)
            assert kinematics.UR10.within_limits(got)
    assert solved > 1000   # the cases do reach the solver's every branch, not just the refusals
    assert ties < solved / 50


def test_nearest_solution_near_a_move_s_start(cases):
    """The move's own case: the reference is the joints a pose came from, a little perturbed."""
    rng = np.random.default_rng(5)
    for q in special_joints(rng, 1500):
        T = ref.forward(q)
        q_ref = np.clip(q + rng.normal(0.0, 0.05, 6), LOWER, UPPER)
        got, want = kinematics.nearest_solution(T, q_ref), ref.nearest_solution(T, q_ref)
        assert (got is None) == (want is None)
        if want is not None and not np.all(np.abs(got - want) <= tolerance(want)):
            # Only at the wrist singularity may two members of its family come out: both must reach the pose,
            # and the fast path's may be no farther from q_ref (the C library's rounding can tip the search).
            assert tolerance(want) > TOL, (q, q_ref, got, want)
            np.testing.assert_allclose(ref.forward(got), T, atol=1e-9)
            assert np.sum(np.abs(got - q_ref)) <= np.sum(np.abs(want - q_ref)) + 0.01, (q, q_ref, got, want)


def test_a_wrist_singular_pose_gets_its_family_member():
    q = np.array([0.3, -1.2, 1.1, -0.4, 0.0, 0.7])
    T = ref.forward(q) @ np.block([[axis_rotation(2, 0.0), np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]])
    got = kinematics.nearest_solution(T, q)
    assert got is not None and np.allclose(ref.forward(got), T, atol=1e-9)


def test_forward_equals_the_dh_chain_bit_for_bit():
    rng = np.random.default_rng(3)
    for q in np.vstack([special_joints(rng, 2000), rng.uniform(-50.0, 50.0, (500, 6))]):
        assert np.array_equal(kinematics.forward(q), ref.forward(q)), q


def test_feedback_for_one_pose_equals_the_arrays_bit_for_bit():
    from ur10_catch.game.feedback import errors, errors_grid
    rng = np.random.default_rng(4)
    for _ in range(4000):
        p0 = rng.uniform([-1.0, 1.0, 0.5], [1.0, 3.0, 2.5]) * rng.choice([1.0, 0.0, 1e-9])
        v = rng.normal(0.0, 3.0, 3) * rng.choice([1.0, 1e-12, 0.0], p=[0.8, 0.1, 0.1])
        point = rng.uniform(-1.5, 1.5, 3) if rng.random() < 0.8 else p0 + rng.normal(0.0, 1e-6, 3)
        hand = rng.normal(size=3)
        hand /= np.linalg.norm(hand)
        got, want = errors(p0, v, 9.81, point, hand), errors_grid(p0, v, 9.81, point, hand[None])
        assert got[0].shape == want[0].shape == (1, 1)
        for g, w in zip(got, want):
            assert equal_nan(g, w), (p0, v, point, hand)


def flights(rng, n: int) -> tuple:
    """n throws (launch points m, velocities m/s): the profile's ranges and wider, launched at the floor,
    with vz = 0, straight up or down, nearly still and still, up from the floor and back (end points tie)."""
    from ur10_catch.game.profiles import EXACT
    from ur10_catch.strategies.model.forward import ThrowSpace
    space = ThrowSpace(EXACT)
    wide = space.widened(1.0)
    p0, v = (np.vstack(x) for x in zip(space.launch_state(space.params(space.sample(rng, n // 2))),
                                          wide.launch_state(wide.params(wide.sample(rng, n - n // 2)))))
    kind = rng.integers(0, 8, n)
    p0[kind == 1, 2] = 0.0                                   # at the floor
    v[kind == 2, 2] = 0.0                                    # level
    v[kind == 3, :2] = 0.0                                   # straight up or down
    v[kind == 4] *= rng.choice([1e-12, 0.0], (np.sum(kind == 4), 1))
    p0[kind == 5] = rng.uniform([-1.0, 1.0, 0.0], [1.0, 3.0, 2.5], (np.sum(kind == 5), 3))
    v[kind == 5] = rng.normal(0.0, 4.0, (np.sum(kind == 5), 3))
    p0[kind == 6, 2], v[kind == 6] = 0.0, [0.0, 0.0, 9.81 / 2.0]   # back at its launch point at T = 1 s exactly
    return p0, v


def points_for(rng, p0, v, n: int) -> np.ndarray:
    """n points (m) for the throws: near and far, on a throw's flight (near its launch, its landing and in
    between) and at its launch point, so that roots fall near 0, near the flight time and inside."""
    from ur10_catch.game.throws import fall_time
    q = rng.uniform([-0.5, 0.3, 0.5], [0.5, 1.0, 1.5], (n, 3)) * rng.choice([1.0, 4.0], (n, 1))
    i = rng.integers(0, len(p0), n)
    T = fall_time(p0[i, 2], v[i, 2], 9.81)
    t = T * rng.choice([0.0, 1e-9, 1e-4, 0.3, 0.5, 1.0 - 1e-9, 1.0], n)
    on = p0[i] + v[i] * t[:, None] - 0.5 * 9.81 * (t * t)[:, None] * np.array([0.0, 0.0, 1.0])
    on += rng.normal(0.0, 1.0, (n, 1)) * rng.choice([0.0, 1e-9, 1e-3], (n, 1)) * rng.normal(size=(n, 3))
    kind = rng.integers(0, 3, n)
    return np.where((kind == 0)[:, None], q, np.where((kind == 1)[:, None], on, p0[i]))


def unit_hands(rng, n: int) -> np.ndarray:
    h = rng.normal(size=(n, 3))
    return h / np.linalg.norm(h, axis=1, keepdims=True)


@pytest.mark.parametrize("throws, poses", [(300, 40), (250, 160), (600, 1), (600, 3), (60000, 1)])
def test_errors_array_equals_main_s_bit_for_bit(throws, poses):
    """Distances and angles as main's stacked errors_grid gives them, in one block and (250 x 160,
    60000 x 1) in several."""
    from ur10_catch.game.feedback import errors_grid
    rng = np.random.default_rng(throws + poses)
    p0, v = flights(rng, throws)
    q, h = points_for(rng, p0, v, poses), unit_hands(rng, poses)
    got, want = errors_grid(p0, v, 9.81, q, h), ref.errors_grid(p0, v, 9.81, q, h)
    for g, w in zip(got, want):
        assert g.shape == w.shape == (throws, poses)
        bad = ~((g == w) | (np.isnan(g) & np.isnan(w)))
        assert not bad.any(), (np.argwhere(bad)[:3], g[bad][:3], w[bad][:3])


def test_closest_approach_equals_main_s_on_every_kind_of_candidate():
    """Times and distances bit for bit; the inputs give the end points, interior roots and ties each."""
    from ur10_catch.game.feedback import closest_approach
    from ur10_catch.game.throws import fall_time
    rng = np.random.default_rng(11)
    p0, v = flights(rng, 400)
    q = points_for(rng, p0, v, 120)
    (t, d), (t_ref, d_ref) = closest_approach(p0, v, 9.81, q), ref.closest_approach(p0, v, 9.81, q)
    assert np.array_equal(t, t_ref) and np.array_equal(d, d_ref)
    T = fall_time(p0[:, 2:3], v[:, 2:3], 9.81)
    inside, at_end = (t > 0.0) & (t < T), (t == T) & (T > 0.0)
    assert inside.sum() > 1000 and at_end.sum() > 1000 and (t == 0.0).sum() > 1000
    ties = (t == 0.0) & (T == 1.0) & (q[:, 2] <= 0.0)   # up from the floor and back, the point below: ties
    assert ties.sum() > 100 and np.sum((t == 0.0) & (T == 0.0)) > 100   # time 0 kept, as argmin keeps it


def test_cubic_roots_equal_main_s_in_both_branches():
    from oracles import cubic_real_roots
    rng = np.random.default_rng(12)
    a = rng.normal(0.0, 2.0, (200, 1)) * rng.choice([1.0, 1e-6, 0.0], (200, 1))
    b, c = rng.normal(0.0, 2.0, (2, 200, 50)) * rng.choice([1.0, 1e-6, 0.0], (2, 200, 50))
    b[:20], c[:20] = a[:20] ** 2 / 3.0, a[:20] ** 3 / 27.0   # (t + a / 3)^3: triple roots
    got, want = cubic_real_roots(a, b, c), ref.cubic_real_roots(a, b, c)
    assert got.shape == want.shape == (3, 200, 50)
    assert equal_nan(got, want)
    three = ~np.isnan(want[1])
    assert 0.2 < three.mean() < 0.8


def test_extreme_roots_are_the_polished_least_and_greatest_well_inside_the_candidates_margin():
    """cubic_extreme_roots against cubic_real_roots' polished roots: on the coursework's closest-approach
    cubics (times in samples of 10 ms) within a tenth of CANDIDATE_MARGIN, near double roots too."""
    from oracles import cubic_real_roots

    from ur10_catch.game.feedback import cubic_extreme_roots
    from ur10_catch.game.profiles import CANDIDATE_MARGIN, COURSEWORK
    rng = np.random.default_rng(13)
    p0, v = coursework_flights(rng, 4000)
    q = coursework_points(rng, COURSEWORK, p0, v, 4000)
    g = 9.81
    r = p0 - q
    a = -3.0 * v[:, 2] / g
    b = 2.0 * (np.sum(v * v, axis=1) - g * r[:, 2]) / (g * g)
    c = 2.0 * np.sum(r * v, axis=1) / (g * g)
    b[:300] = a[:300] ** 2 / 3.0 * (1.0 - rng.uniform(0.0, 1e-6, 300))     # two of three roots nearly one
    got, want = cubic_extreme_roots(a, b, c), cubic_real_roots(a, b, c)
    least, greatest = np.nanmin(want, axis=0), np.nanmax(want, axis=0)
    error = np.maximum(np.abs(got[0] - least), np.abs(got[1] - greatest)) / COURSEWORK.sample_dt_s
    assert got.shape == (2, 4000) and np.max(error) < CANDIDATE_MARGIN / 10
    assert 0.2 < np.mean(~np.isnan(want[1])) and np.mean(np.isnan(want[1])) > 0.01     # both branches
    assert cubic_extreme_roots(1.0, 0.0, 0.0).shape == (2,)


def test_collision_checks_equal_main_s_placing(scene):
    """first_collision and contacts with one multi-DOF reset against six single resets, on configurations
    near collision (the elbow folded, the arm low) and the limits; the arm is shown where it was after."""
    rng = np.random.default_rng(6)
    shown = np.array([0.0, -1.5, 1.0, -1.0, -1.5, 0.0])
    scene.set_joints(shown)
    qs = special_joints(rng, 1500)
    qs[::3, 2] = rng.choice([-1.0, 1.0], len(qs[::3])) * rng.uniform(2.6, np.pi, len(qs[::3]))
    hits = 0
    for q in qs:
        ref.place_each(scene, q)
        want = ref.contacts(scene)
        ref.place_each(scene, shown)
        scene._placed = None   # the scene's own record of what is placed is stale after the reference's resets
        got = scene.first_collision(q[None])
        assert (got is None) == (not want), q
        if want:
            hits += 1
            assert got == (0, want[0])
        scene._place(q)
        assert scene.contacts() == want
        assert np.allclose(urdf_link_pose(scene, "tool0").position, kinematics.forward(q)[:3, 3], atol=1e-6)
        scene.set_joints(shown)
    assert 100 < hits < len(qs) - 100
    ref.place_each(scene, shown)


@pytest.mark.parametrize("radius_m", [0.05, 0.3])
def test_errors_near_are_the_arrays_where_near_and_inf_only_where_far(radius_m):
    """errors_grid_near: errors_grid's bits wherever it computes, inf only where the exact distance is at least
    the radius (may_pass_within never rules out a near pair), and most far pairs ruled out."""
    from ur10_catch.game.feedback import errors_grid, errors_grid_near, may_pass_within
    rng = np.random.default_rng(31)
    p0, v = flights(rng, 300)
    q = points_for(rng, p0, v, 200)
    near_flight = p0[rng.integers(0, 300, 100)] + rng.normal(0.0, 0.03, (100, 3))   # points near launches
    q, h = np.vstack([q, near_flight]), unit_hands(rng, 300)
    (d, a), (dn, an) = errors_grid(p0, v, 9.81, q, h), errors_grid_near(p0, v, 9.81, q, h, radius_m)
    computed = np.isfinite(dn)
    assert np.array_equal(computed, may_pass_within(p0, v, 9.81, q, radius_m))
    assert np.array_equal(dn[computed], d[computed]) and equal_nan(an[computed], a[computed])
    assert np.all(d[~computed] >= radius_m) and np.all(np.isinf(an[~computed]))
    near, far = d < radius_m, d >= radius_m
    assert near.sum() > 300 and np.mean(~computed[far]) > 0.5


def test_errors_pairs_equal_the_arrays_bit_for_bit():
    from oracles import errors_pairs

    from ur10_catch.game.feedback import errors_grid
    rng = np.random.default_rng(32)
    p0, v = flights(rng, 200)
    q, h = points_for(rng, p0, v, 60), unit_hands(rng, 60)
    d, a = errors_grid(p0, v, 9.81, q, h)
    i, j = rng.integers(0, 200, 5000), rng.integers(0, 60, 5000)
    dp, ap = errors_pairs(p0[i], v[i], 9.81, q[j], h[j])
    assert np.array_equal(dp, d[i, j]) and equal_nan(ap, a[i, j])


def test_frame_with_z_equals_numpy_s_cross_products_bit_for_bit():
    from ur10_catch.robot.transforms import frame_with_z
    rng = np.random.default_rng(33)
    for _ in range(3000):
        z = rng.normal(size=3) * rng.choice([1.0, 1e-9, 1e9])
        if rng.random() < 0.2:
            z = np.eye(3)[rng.integers(0, 3)] * rng.choice([-1.0, 1.0])
        roll = rng.uniform(0.0, 2 * np.pi)
        assert np.array_equal(frame_with_z(z, roll), ref.frame_with_z(z, roll)), (z, roll)


def test_position_jacobian_is_the_forward_kinematics_derivative():
    """The exact Jacobian against forward differences (1e-6 rad: their error is ~1e-6 m/rad), and the
    manipulability built on it against the differences', at random joints and at singular ones."""
    from ur10_catch.game.reach import manipulability
    rng = np.random.default_rng(34)
    for q in np.vstack([rng.uniform(LOWER, UPPER, size=(300, 6)), special_joints(rng, 300)]):
        J, J_ref = kinematics.position_jacobian(q), ref.position_jacobian(q)
        assert np.allclose(J, J_ref, atol=5e-6), q
        m_ref = np.sqrt(max(np.linalg.det(J_ref @ J_ref.T), 0.0))
        assert abs(manipulability(q, kinematics.UR10) - m_ref) < 1e-5, q


def test_scoring_rows_group_as_numpy_s_unique():
    from ur10_catch.strategies.model.posterior import distinct_rows
    rng = np.random.default_rng(35)
    for _ in range(300):
        base = rng.uniform(size=(int(rng.integers(1, 300)), 6))
        theta = base[rng.integers(0, len(base), 250)]
        theta[:, rng.integers(0, 6)] = rng.choice([0.5, theta[0, 0]])     # a shared column: ties in one key
        w = rng.uniform(size=250)
        first, inverse = distinct_rows(theta)
        weights, rows = ref.scoring_rows(theta, w)
        assert np.array_equal(theta[first], rows)
        assert np.array_equal(np.bincount(inverse, weights=w, minlength=len(first)), weights)


def coursework_flights(rng, n: int) -> tuple:
    """n throws for the coursework profile: its own draws and wider ones (other launch points and heights,
    faster, up as well as down, level, straight down, at the floor)."""
    from ur10_catch.game.profiles import COURSEWORK
    from ur10_catch.strategies.model.forward import ThrowSpace
    space = ThrowSpace(COURSEWORK)
    p0, v = space.launch_state(space.params(space.sample(rng, n)))
    p0, v = np.array(p0, dtype=float), np.array(v, dtype=float)
    kind = rng.integers(0, 6, n)
    wide = kind == 1
    p0[wide] = rng.uniform([-1.0, -1.0, 0.2], [1.0, 1.0, 3.0], (np.sum(wide), 3))
    v[wide] = rng.normal(0.0, 3.0, (np.sum(wide), 3))
    v[kind == 2, 2] = 0.0                                    # level
    v[kind == 3, :2] = 0.0                                   # straight up or down
    p0[kind == 4, 2] = rng.choice([0.0, 1e-9, 0.05], np.sum(kind == 4))   # at (or just above) the floor
    return p0, v


def coursework_points(rng, profile, p0, v, n: int) -> np.ndarray:
    """n points (m) that put the nearest sample everywhere and make ties: far and near, on a sample, halfway
    between two samples (equidistant: the first is kept), at the launch, at and below the last sample."""
    s, counts = profile.samples(p0, v, 9.81)
    i = rng.integers(0, len(p0), n)
    k = (rng.random(n) * counts[i]).astype(int)
    k[: n // 8] = counts[i[: n // 8]] - 1                                         # the last sample
    k[n // 8: n // 4] = 0                                                       # the launch
    nxt = np.minimum(k + 1, counts[i] - 1)
    kind = rng.integers(0, 5, n)
    far = rng.uniform([-1.5, -1.5, -0.5], [1.5, 1.5, 2.5], (n, 3))
    on = s[i, k]
    half = 0.5 * (s[i, k] + s[i, nxt])
    jitter = on + rng.normal(0.0, 1.0, (n, 3)) * rng.choice([1e-9, 1e-4, 3e-3, 0.03], (n, 1))
    below = on - np.array([0.0, 0.0, 0.2])
    return np.select([(kind == j)[:, None] for j in range(4)], [far, on, half, jitter], below)


@pytest.mark.parametrize("throws, poses, seed", [(300, 40, 1), (250, 160, 2), (3000, 1, 3), (600, 3, 4), (1, 500, 5)])
def test_coursework_errors_equal_main_s_bit_for_bit(throws, poses, seed):
    """The nearest sample found among a few candidates gives the search over every sample's distances and
    angles (2b0667b's CourseworkProfile.errors), ties kept on the first sample, at the last sample too."""
    from ur10_catch.game.profiles import COURSEWORK
    rng = np.random.default_rng(seed)
    p0, v = coursework_flights(rng, throws)
    q, h = coursework_points(rng, COURSEWORK, p0, v, poses), unit_hands(rng, poses)
    got, want = COURSEWORK.errors(p0, v, 9.81, q, h), ref.coursework_errors(COURSEWORK, p0, v, 9.81, q, h)
    for g, w in zip(got, want):
        assert g.shape == w.shape == (throws, poses)
        bad = ~((g == w) | (np.isnan(g) & np.isnan(w)))
        assert not bad.any(), (np.argwhere(bad)[:3], g[bad][:3], w[bad][:3])


@pytest.mark.parametrize("radius", [0.0, 1e-6, 0.02, 0.05, 0.3])
def test_coursework_errors_near_are_errors_or_certainly_far(radius):
    """errors_grid_near: errors' figures, bit for bit, wherever it gives them, and inf only where the nearest
    sample is at least the radius away."""
    from ur10_catch.game.profiles import COURSEWORK
    rng = np.random.default_rng(int(radius * 1e6) + 7)
    p0, v = coursework_flights(rng, 300)
    q, h = coursework_points(rng, COURSEWORK, p0, v, 60), unit_hands(rng, 60)
    d, a = COURSEWORK.errors_grid_near(p0, v, 9.81, q, h, radius)
    want_d, want_a = ref.coursework_errors(COURSEWORK, p0, v, 9.81, q, h)
    kept = np.isfinite(d)
    assert np.array_equal(d[kept], want_d[kept]) and equal_nan(a[kept], want_a[kept])
    assert np.all(want_d[~kept] >= radius) and np.all(np.isinf(a[~kept]))
    assert np.all(kept[want_d < radius]) and (radius == 0.0 or kept.sum() > 100)


@pytest.fixture(scope="module")
def aims():
    """An Aim for each profile (one roll where the hand is tool0's +z, eight for coursework's -R^T z)."""
    from ur10_catch.game.profiles import COURSEWORK, EXACT
    from ur10_catch.robot.bullet import BulletScene
    from ur10_catch.strategies.model.aim import Aim
    scene = BulletScene()
    yield [Aim(scene, profile=p) for p in (EXACT, COURSEWORK)]
    scene.close()


def catch_poses(rng, n: int) -> tuple:
    """n catch poses (points m, unit hands, times s) in and beyond reach, hands every way and straight down."""
    points = rng.uniform([-1.3, -1.3, -0.2], [1.3, 1.3, 1.5], (n, 3)) * rng.choice([1.0, 0.3, 0.05], (n, 1))
    hands = unit_hands(rng, n)
    hands[rng.random(n) < 0.1] = [0.0, 0.0, -1.0]
    return points, hands, rng.uniform(0.0, 0.7, n)


def test_aim_solutions_equal_main_s(aims):
    """One unwrap of every roll's IK rows, the frame taken once per hand: the same joints, in the same order."""
    rng = np.random.default_rng(21)
    points, hands, _ = catch_poses(rng, 1500)
    q_now = special_joints(rng, 1500)
    count = 0
    for aim in aims:
        for p, h, q in zip(points, hands, q_now):
            got, want = aim.solutions(p, h, q), ref.aim_solutions(aim, p, h, q)
            assert len(got) == len(want) and all(np.array_equal(g, w) for g, w in zip(got, want)), (p, h, q)
            count += len(got)
    assert count > 5000


def test_coursework_catch_rotations_equal_catch_rotation():
    from ur10_catch.game.profiles import COURSEWORK, EXACT
    rng = np.random.default_rng(22)
    rolls = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    for h in np.vstack([unit_hands(rng, 500), [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]]]):
        for profile in (EXACT, COURSEWORK):
            got = profile.catch_rotations(h, rolls)
            assert all(np.array_equal(g, profile.catch_rotation(h, r)) for g, r in zip(got, rolls))


def test_aim_first_catch_equals_main_s(aims):
    """Both bars sharing each pose's solutions and manipulabilities, the poses' rolls bounded in one batch and
    only those that may reach a bar solved: the same target (or none), with many poses passed over unsolved."""
    from ur10_catch.game.reach import MANIPULABILITY_BOUND
    rng = np.random.default_rng(23)
    found, passed_over = 0, 0
    for trial in range(200):
        aim = aims[trial % 2]
        points, hands, times = catch_poses(rng, 50)
        points[:rng.choice([0, 20, 35])] *= 3.0             # out of reach: nothing to solve
        q_now = rng.uniform(LOWER, UPPER) * 0.3
        got, want = aim.first_catch(points, hands, times, q_now), ref.aim_first_catch(aim, points, hands, times, q_now)
        assert (got is None) == (want is None)
        if got is not None:
            found += 1
            assert np.array_equal(got.joints, want.joints) and np.array_equal(got.position, want.position)
        bounds = aim._roll_bounds(points[:40], hands[:40]).max(axis=1)
        passed_over += int(np.sum(bounds < aim.config.min_manipulability - MANIPULABILITY_BOUND))
    assert found > 80 and passed_over > 1000


def test_batched_ik_finds_inverse_all_s_solutions_outside_its_doubtful_poses(cases):
    """The batched IK (oracles.inverse_batch over batched_ik.branches) against kinematics.inverse_all on random,
    singular and limit poses: the same
    solutions (angles modulo 2 pi) where it is not in doubt, and in doubt only near the edges it names."""
    targets = np.array(cases[0])
    Q, doubtful = inverse_batch(targets, kinematics.UR10)
    assert Q.shape == (len(targets), batched_ik.SOLUTIONS, 6) and doubtful.shape == (len(targets),)
    worst = 0.0
    for T, rows, doubt in zip(targets, Q, doubtful):
        if doubt:
            continue
        want, got = kinematics.inverse_all(T, q_ref=np.zeros(6)), rows[~np.isnan(rows[:, 0])]
        assert len(got) == len(want), T
        for w in want:
            worst = max(worst, float(np.min(np.max(np.abs(np.angle(np.exp(1j * (got - w)))), axis=1))))
        assert all(reaches(q, T) for q in got)
    assert worst < 1e-11, worst
    assert 0 < doubtful.sum() < 0.3 * len(targets)          # the special joints' singular poses, not most
    assert len(targets) - doubtful.sum() > 1500


def test_best_manipulabilities_bound_the_scalar_ik_s_solutions():
    """The greatest manipulability among a pose's IK solutions, in one batch: within MANIPULABILITY_BOUND of the
    scalar IK's and manipulability's where not in doubt (+inf there), -inf only where it has none; over random,
    singular and limit poses and poses at the shoulder's cylinder and the arm's stretch."""
    from ur10_catch.game.reach import MANIPULABILITY_BOUND, best_manipulabilities, manipulability
    rng = np.random.default_rng(28)
    targets = edge_poses(rng, 3000, 600, 1e-7)
    bound = best_manipulabilities(np.array(targets), kinematics.UR10)
    worst = 0.0
    for T, b in zip(targets, bound):
        solutions = kinematics.inverse_all(T, q_ref=np.zeros(6))
        best = max((manipulability(q, kinematics.UR10) for q in solutions), default=-np.inf)
        if np.isinf(b) and b > 0:
            continue
        assert (b == -np.inf) == (best == -np.inf), T
        if best > -np.inf:
            worst = max(worst, abs(b - best))
    assert worst < 1e-12 < MANIPULABILITY_BOUND, worst
    assert np.sum(np.isfinite(bound)) > 1000 and np.sum(bound == -np.inf) > 300 and np.sum(bound == np.inf) > 50
    assert best_manipulabilities(np.zeros((0, 4, 4)), kinematics.UR10).shape == (0,)


def test_catch_rotations_in_one_batch_equal_them_to_rounding():
    from ur10_catch.game.profiles import COURSEWORK, EXACT
    from ur10_catch.robot.transforms import frame_with_z, frames_with_z
    rng = np.random.default_rng(29)
    rolls = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    hands = np.vstack([unit_hands(rng, 1000), [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.9, 0.0, 0.1]]])
    for profile in (EXACT, COURSEWORK):
        got = profile.catch_rotations_many(hands, rolls)
        want = np.array([profile.catch_rotations(h, rolls) for h in hands])
        assert got.shape == (len(hands), 8, 3, 3) and np.max(np.abs(got - want)) < 1e-15
    frames = frames_with_z(hands * 2.0)
    assert np.max(np.abs(frames - np.array([frame_with_z(h) for h in hands]))) < 1e-15


def test_batched_manipulabilities_within_their_rounding_bound():
    """The batch's manipulabilities against the scalar one's over random, singular and limit joints: far
    inside MANIPULABILITY_ROUNDING, so at_least decides as the scalar does; at the bar, it asks the scalar."""
    from ur10_catch.game.reach import MANIPULABILITY_ROUNDING, at_least, manipulabilities, manipulability
    rng = np.random.default_rng(24)
    q = np.vstack([rng.uniform(LOWER, UPPER, (3000, 6)), special_joints(rng, 3000)])
    batched = manipulabilities(q, kinematics.UR10)
    scalar = np.array([manipulability(x, kinematics.UR10) for x in q])
    assert batched.shape == (6000,) and np.max(np.abs(batched - scalar)) < 1e-12 < MANIPULABILITY_ROUNDING
    assert np.sum(scalar < 0.005) > 100                     # badly conditioned ones among them
    for x, m in zip(q[:500], scalar[:500]):
        for bar in (0.1, 0.005, m, np.nextafter(m, 1.0), np.nextafter(m, -1.0)):
            assert at_least(x, m + 1e-10, bar, kinematics.UR10) == (m >= bar)
    assert manipulabilities(np.zeros((0, 6)), kinematics.UR10).shape == (0,)


def test_coursework_errors_of_a_few_pairs_equal_main_s():
    """A move's feedback (one throw at one pose, up to SEARCH_ALL_PAIRS pairs) searches every sample, as main."""
    from ur10_catch.game.profiles import COURSEWORK, SEARCH_ALL_PAIRS
    rng = np.random.default_rng(25)
    p0, v = coursework_flights(rng, 600)
    q, h = coursework_points(rng, COURSEWORK, p0, v, 600), unit_hands(rng, 600)
    for i in range(600):
        m, n = (1, 1) if i % 3 else (1, SEARCH_ALL_PAIRS)
        args = (p0[i:i + m], v[i:i + m], 9.81, q[i:i + n], h[i:i + n])
        got, want = COURSEWORK.errors(*args), ref.coursework_errors(COURSEWORK, *args)
        assert all(equal_nan(g, w) for g, w in zip(got, want))
    got = COURSEWORK.errors(p0[0], v[0], 9.81, q[0], h[0])                          # 3-vectors, as measure gives them
    want = ref.coursework_errors(COURSEWORK, p0[:1], v[:1], 9.81, q[:1], h[:1])
    assert all(np.array_equal(g, w) for g, w in zip(got, want)) and got[0].shape == (1, 1)


@pytest.mark.parametrize("count, min_height", [(10, 0.2), (16, 0.0), (3, 1.9), (200, 0.2)])
def test_coursework_flights_targets_in_one_batch_equal_main_s_one_by_one(count, min_height):
    from ur10_catch.game.profiles import COURSEWORK
    from ur10_catch.game.throws import Throw
    rng = np.random.default_rng(count)
    p0, v = coursework_flights(rng, 300)
    got = COURSEWORK.flight_targets_of_many(p0, v, 9.81, count, min_height)
    parts = [ref.coursework_flight_targets(COURSEWORK, Throw(a, b, 9.81), count, min_height) for a, b in zip(p0, v)]
    want = [np.concatenate([part[j] for part in parts]) for j in range(3)]
    assert all(np.array_equal(g, w) for g, w in zip(got, want)) and len(got[0]) > 300
    one = COURSEWORK.flight_targets(Throw(p0[0], v[0], 9.81), count, min_height)
    assert all(np.array_equal(g, w) for g, w in zip(one, parts[0]))


def test_coursework_sample_counts_from_the_fall_time_equal_samples_own():
    """The first sample at or below the floor found around the fall time: samples()' counts, for launches
    above, at, just above and below the floor, up, down and level, and batches of one and of many."""
    from ur10_catch.game.profiles import COURSEWORK
    rng = np.random.default_rng(26)
    p0, v = coursework_flights(rng, 5000)
    p0[::7, 2] = rng.choice([-0.3, -1e-12, 0.0, 1e-12, 1e-6, 1e-3], len(p0[::7]))
    v[::11, 2] = rng.choice([0.0, 1e-9, -1e-9, 4.9, -4.9], len(v[::11]))
    got, want = COURSEWORK._sample_counts(p0, v, 9.81), COURSEWORK.samples(p0, v, 9.81)[1]
    assert np.array_equal(got, want)
    for i in range(0, 5000, 37):
        one = COURSEWORK._sample_counts(p0[i:i + 1], v[i:i + 1], 9.81)[0]
        assert one == COURSEWORK.samples(p0[i], v[i], 9.81)[1][0]


def test_may_solve_is_false_only_where_inverse_all_finds_nothing():
    """The batched reach tests prune: wherever may_solve is False inverse_all returns no row, over random
    transforms in and out of reach, near the shoulder's cylinder and the arm's full stretch, and the wrist
    singularity; and they prune most of the unreachable ones."""
    rng = np.random.default_rng(27)
    targets = edge_poses(rng, 3000, 1000, 1e-9)
    may = kinematics.may_solve(np.array(targets))
    found = np.array([len(kinematics.inverse_all(T, q_ref=np.zeros(6))) for T in targets])
    assert not np.any(~may & (found > 0)), np.flatnonzero(~may & (found > 0))[:5]
    assert np.sum(~may) > 0.8 * np.sum(found == 0) and np.sum(found == 0) > 300
