"""The profiles: the course staff's model against an independent, sample-by-sample re-implementation, and
the exact profile against the analytic errors; both hand catchable throws, none caught at the arm."""

from __future__ import annotations

import math

import numpy as np
import pytest
from oracles import urdf_link_pose
from scipy.spatial.transform import Rotation

from ur10_catch.config import CatchConfig, ThrowConfig
from ur10_catch.game.feedback import errors as exact_errors
from ur10_catch.game.profiles import COURSEWORK, EXACT, CourseworkProfile, feedback_of, profile_named
from ur10_catch.game.throws import Throw
from ur10_catch.robot.transforms import Pose


def staff_samples(v0, theta_deg, phi_deg, dt=0.01, g=9.81):
    """The staff node's loop, written out: sample while the last sample is above the floor."""
    th, ph = math.radians(theta_deg), math.radians(phi_deg)
    out, k = [], 0
    while not out or out[-1][2] > 0.0:
        t = k * dt
        out.append((v0 * math.sin(ph) * t, v0 * math.cos(th) * t, 2.0 + v0 * math.sin(th) * t - 0.5 * g * t * t))
        k += 1
    return out


def staff_errors(samples, position, quat_xyzw):
    """Distance to the nearest sample; angle between -R^T z and the chord to the next sample (the last
    segment at the last sample), in plain Python."""
    dists = [math.dist(s, position) for s in samples]
    i = min(range(len(dists)), key=lambda k: dists[k])
    j = min(i, len(samples) - 2)
    d = [samples[j + 1][n] - samples[j][n] for n in range(3)]
    x, y, z, w = quat_xyzw
    hand = (-(2 * (x * z - w * y)), -(2 * (y * z + w * x)), -(1 - 2 * (x * x + y * y)))
    cos = sum(a * b for a, b in zip(hand, d)) / (math.hypot(*hand) * math.hypot(*d))
    return dists[i], math.degrees(math.acos(max(-1.0, min(1.0, cos)))), i


def coursework_throw(v0, theta_deg, phi_deg) -> Throw:
    """The profile's throw for the staff node's draws (theta = -down angle)."""
    return Throw(np.array([0.0, 0.0, 2.0]), COURSEWORK.launch_velocity(v0, -theta_deg, phi_deg), 9.81)


def random_pose(rng) -> Pose:
    # Rotation.random(random_state=rng)'s own draw, written out: scipy < 1.4 takes no Generator there.
    return Pose(rng.uniform([-1.0, -0.5, -0.1], [1.0, 1.5, 2.2]), Rotation.from_quat(rng.normal(size=4)).as_quat())


def test_coursework_errors_match_the_staff_loop_sample_by_sample():
    rng = np.random.default_rng(8433)
    for _ in range(150):
        v0, theta, phi = rng.uniform(0.5, 1.5), rng.uniform(-45, 0), rng.uniform(-15, 15)
        throw, samples = coursework_throw(v0, theta, phi), staff_samples(v0, theta, phi)
        s, counts = COURSEWORK.samples(throw.launch_point, throw.launch_velocity, 9.81)
        assert counts[0] == len(samples)
        np.testing.assert_allclose(s[0, :counts[0]], samples, atol=1e-12)
        for _ in range(4):
            pose = random_pose(rng)
            if rng.uniform() < 0.5:   # near the flight, where the nearest sample matters
                pose = Pose(np.array(samples[rng.integers(len(samples))]) + rng.normal(scale=0.02, size=3),
                            pose.orientation)
            d_ref, a_ref, _ = staff_errors(samples, pose.position, pose.orientation)
            f = COURSEWORK.measure(throw, pose, CatchConfig())
            assert f.distance_error_m == pytest.approx(d_ref, abs=1e-12)
            assert f.angular_error_deg == pytest.approx(a_ref, abs=1e-6)


def test_the_last_sample_uses_the_last_segment():
    v0, theta, phi = 1.2, -30.0, 10.0
    throw, samples = coursework_throw(v0, theta, phi), staff_samples(v0, theta, phi)
    below = np.array(samples[-1]) + [0.0, 0.0, -0.3]     # under the floor: the last sample is nearest
    chord = np.array(samples[-1]) - np.array(samples[-2])
    pose = Pose(below, Rotation.from_matrix(COURSEWORK.catch_rotation(chord)).as_quat())
    d_ref, a_ref, i = staff_errors(samples, below, pose.orientation)
    assert i == len(samples) - 1 and samples[-1][2] <= 0.0 < samples[-2][2]
    f = COURSEWORK.measure(throw, pose, CatchConfig())
    assert f.distance_error_m == pytest.approx(0.3, abs=1e-9) and f.angular_error_deg < 1e-5 and a_ref < 1e-5


def test_the_coursework_hand_is_minus_r_transpose_z_not_tool_z():
    R = Rotation.from_euler("xyz", [0.3, -0.5, 1.1]).as_matrix()
    np.testing.assert_allclose(COURSEWORK.hands(R[None])[0], -R.T @ [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(EXACT.hands(R[None])[0], R @ [0, 0, 1], atol=1e-15)
    for profile in (EXACT, COURSEWORK):
        direction = np.array([0.2, 0.7, -0.6])
        R = profile.catch_rotation(direction, roll_rad=0.8)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(profile.hands(R[None])[0], direction / np.linalg.norm(direction), atol=1e-12)


def test_coursework_velocity_has_no_cos_phi_on_y_and_the_distance_is_to_samples_not_the_curve():
    v = COURSEWORK.launch_velocity(1.0, 30.0, 10.0)
    np.testing.assert_allclose(v, [math.sin(math.radians(10)), math.cos(math.radians(-30)),
                                   math.sin(math.radians(-30))], atol=1e-15)
    throw = coursework_throw(1.5, -45.0, 0.0)
    s, counts = COURSEWORK.samples(throw.launch_point, throw.launch_velocity, 9.81)
    midpoint = 0.5 * (s[0, counts[0] - 3] + s[0, counts[0] - 2])    # between two fast, far-apart samples
    d_samples, _ = COURSEWORK.errors(throw.launch_point, throw.launch_velocity, 9.81, midpoint, [[0, 0, 1]])
    d_curve, _ = exact_errors(throw.launch_point, throw.launch_velocity, 9.81, midpoint, [[0, 0, 1]])
    assert d_samples[0, 0] > 0.02 > 100 * d_curve[0, 0]


def test_catch_rule_is_strict_and_has_a_distance_only_mode():
    c = CatchConfig()
    assert feedback_of(0.0499, 4.99, c).caught
    assert not feedback_of(0.05, 1.0, c).caught and not feedback_of(0.01, 5.0, c).caught
    assert not feedback_of(float("nan"), 1.0, c).caught
    assert feedback_of(0.01, 90.0, CatchConfig(distance_only=True)).caught


@pytest.mark.parametrize("profile", [EXACT, COURSEWORK], ids=lambda p: p.name)
def test_throws_handed_out_are_catchable_by_the_profiles_own_errors_and_not_caught_at_the_arm(make_world, profile):
    world = make_world(seed=31, profile=profile)
    for _ in range(6):
        throw = world.throw
        assert not world.feedback.caught
        options = world.reach.options(throw, first_only=True)
        assert options
        world.scene.set_joints(options[0].joints)
        tool = urdf_link_pose(world.scene, "tool0")
        assert profile.measure(throw, tool, CatchConfig()).caught
        world.scene.set_joints(world.joints)
        world.new_throw()


def test_coursework_draws_follow_the_staff_ranges(make_world):
    rng = np.random.default_rng(3)
    for _ in range(300):
        throw = COURSEWORK.draw(rng)
        v = throw.launch_velocity
        np.testing.assert_array_equal(throw.launch_point, [0.0, 0.0, 2.0])
        speed = math.hypot(v[1], v[2])            # |(cos theta, sin theta)| = 1: v0 without phi
        assert 0.5 <= speed <= 1.5 and v[2] <= 0.0 and abs(v[0]) <= speed * math.sin(math.radians(15)) + 1e-12


def test_profile_by_name_and_custom_ranges():
    assert profile_named("exact") is EXACT and profile_named("coursework") is COURSEWORK
    custom = profile_named("coursework", ThrowConfig(speed_range_mps=(1.0, 1.0)))
    assert isinstance(custom, CourseworkProfile) and custom.throw.speed_range_mps == (1.0, 1.0)
    with pytest.raises(ValueError, match="unknown profile 'nope'"):
        profile_named("nope")
