"""The two errors against brute-force dense sampling of the flight, and the caught rule at its edges."""

from __future__ import annotations

import numpy as np
import pytest
from oracles import closest_time
from scipy.spatial.transform import Rotation

from ur10_catch.config import CatchConfig
from ur10_catch.game.profiles import EXACT
from ur10_catch.game.throws import Throw, ThrowSampler
from ur10_catch.robot.transforms import Pose

SAMPLES = 200_001


def brute_force(throw: Throw, position, hand) -> tuple:
    """(time s, distance m, angle deg) at the densest-sampled closest point of the flight."""
    g = np.array([0.0, 0.0, -throw.gravity_mps2])
    t = np.linspace(0.0, throw.flight_time_s, SAMPLES)[:, None]
    points = throw.launch_point + throw.launch_velocity * t + 0.5 * g * t * t
    d = np.linalg.norm(points - position, axis=1)
    i = int(np.argmin(d))
    v = throw.launch_velocity + g * t[i, 0]
    angle = np.degrees(np.arccos(np.clip(v @ hand / np.linalg.norm(v), -1.0, 1.0)))
    return float(t[i, 0]), float(d[i]), float(angle)


def pose_with_hand(position, hand, roll: float = 0.3) -> Pose:
    """A Pose at ``position`` whose +z is ``hand`` (any roll), quaternion from scipy."""
    z = np.asarray(hand, dtype=float) / np.linalg.norm(hand)
    x = np.cross([0.3, -0.5, 0.8], z)
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z]) @ Rotation.from_euler("z", roll).as_matrix()
    return Pose(np.asarray(position, dtype=float), Rotation.from_matrix(R).as_quat())


def random_cases(seed: int, n: int):
    rng = np.random.default_rng(seed)
    sampler = ThrowSampler(EXACT, rng)
    for _ in range(n):
        throw = sampler.draw_any()
        position = rng.uniform([-1.0, -0.5, -0.2], [1.0, 1.5, 2.0])
        if rng.uniform() < 0.3:   # some poses close to the flight, where the minimum is sharp
            position = throw.position(rng.uniform(0, throw.flight_time_s)) + rng.normal(scale=0.03, size=3)
        orientation = rng.normal(size=4)
        yield throw, Pose(position, orientation / np.linalg.norm(orientation))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_errors_match_dense_sampling(seed):
    for throw, pose in random_cases(seed, 25):
        hand = Rotation.from_quat(pose.orientation).as_matrix()[:, 2]
        t_s, d_s, angle_s = brute_force(throw, pose.position, hand)
        f = EXACT.measure(throw, pose, CatchConfig())
        assert f.distance_error_m <= d_s + 1e-9
        assert f.distance_error_m == pytest.approx(d_s, abs=1e-5)
        assert abs(closest_time(throw, pose.position) - t_s) < 1e-3
        assert f.angular_error_deg == pytest.approx(angle_s, abs=0.01)


def test_distance_is_exact_between_samples():
    # A point 1 mm beside the flight: the exact distance must be the perpendicular one, not a sample's.
    throw = Throw(np.array([0.0, 0.5, 1.5]), np.array([0.2, 1.0, -0.3]))
    t = 0.2
    side = np.cross(throw.velocity(t), throw.gravity)
    side /= np.linalg.norm(side)
    point = throw.position(t) + 0.001 * side
    assert closest_time(throw, point) == pytest.approx(t, abs=1e-9)
    f = EXACT.measure(throw, pose_with_hand(point, throw.velocity(t)), CatchConfig())
    assert f.distance_error_m == pytest.approx(0.001, abs=1e-12)
    assert f.angular_error_deg == pytest.approx(0.0, abs=1e-5)


def test_closest_point_at_launch():
    throw = Throw(np.array([0.1, 0.4, 1.5]), np.array([0.3, 1.2, -0.4]))
    v0 = throw.launch_velocity / np.linalg.norm(throw.launch_velocity)
    behind = throw.launch_point - 0.3 * v0
    hand = np.array([0.0, 0.0, 1.0])
    assert closest_time(throw, behind) == 0.0
    f = EXACT.measure(throw, pose_with_hand(behind, hand), CatchConfig())
    t_s, d_s, angle_s = brute_force(throw, behind, hand)
    assert t_s == 0.0
    assert f.distance_error_m == pytest.approx(0.3, abs=1e-12) == d_s
    assert f.angular_error_deg == pytest.approx(angle_s, abs=1e-9)


def test_closest_point_at_the_floor():
    throw = Throw(np.array([-0.1, 0.5, 1.4]), np.array([0.1, 0.8, -0.2]))
    T = throw.flight_time_s
    below = throw.position(T) + np.array([0.0, 0.1, -0.2])
    hand = np.array([1.0, 0.0, 0.0])
    assert closest_time(throw, below) == pytest.approx(T, abs=1e-12)
    f = EXACT.measure(throw, pose_with_hand(below, hand), CatchConfig())
    t_s, d_s, angle_s = brute_force(throw, below, hand)
    assert t_s == pytest.approx(T)
    assert f.distance_error_m == pytest.approx(np.hypot(0.1, 0.2), abs=1e-12)
    assert f.distance_error_m == pytest.approx(d_s, abs=1e-12)
    assert f.angular_error_deg == pytest.approx(angle_s, abs=1e-9)


def test_nearer_of_two_local_minima_is_chosen():
    # A point under the apex of a steep arc is near the flight twice (rising and falling): two stationary
    # points of the distance. Off-centre, the exact answer must be the nearer one, as dense sampling says.
    throw = Throw(np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.6, 2.0]))
    apex_t = 2.0 / 9.81
    point = throw.position(apex_t) + np.array([0.0, 0.02, -0.15])
    hand = np.array([0.0, 1.0, 0.0])
    t_s, d_s, angle_s = brute_force(throw, point, hand)
    f = EXACT.measure(throw, pose_with_hand(point, hand), CatchConfig())
    assert abs(closest_time(throw, point) - t_s) < 1e-4
    assert f.distance_error_m == pytest.approx(d_s, abs=1e-6)
    assert f.angular_error_deg == pytest.approx(angle_s, abs=0.01)


def offset_pose(throw: Throw, t: float, distance: float, angle_deg: float) -> Pose:
    """tool0 ``distance`` m beside the flight at time t (off the flight's plane, so t stays the closest point),
    with the hand turned ``angle_deg`` from the direction of flight."""
    v = throw.velocity(t)
    side = np.cross(v, throw.gravity)
    side /= np.linalg.norm(side)
    hand = Rotation.from_rotvec(np.radians(angle_deg) * side).apply(v)
    return pose_with_hand(throw.position(t) + distance * side, hand)


THROW = Throw(np.array([0.05, 0.45, 1.55]), np.array([-0.2, 1.1, -0.5]))


@pytest.mark.parametrize("distance, angle, config, caught", [
    (0.0, 0.0, CatchConfig(), True),
    (0.0499, 4.99, CatchConfig(), True),
    (0.0501, 0.0, CatchConfig(), False),
    (0.0, 5.01, CatchConfig(), False),
    (0.0501, 5.01, CatchConfig(), False),
    (0.02, 179.0, CatchConfig(), False),   # hand against the flight
    (0.09, 9.0, CatchConfig(0.1, 10.0), True),
    (0.09, 9.0, CatchConfig(0.08, 10.0), False),
    (0.09, 9.0, CatchConfig(0.1, 8.0), False),
])
def test_caught_iff_both_errors_are_below_their_thresholds(distance, angle, config, caught):
    t = 0.4 * THROW.flight_time_s
    f = EXACT.measure(THROW, offset_pose(THROW, t, distance, angle), config)
    assert f.distance_error_m == pytest.approx(distance, abs=1e-9)
    assert f.angular_error_deg == pytest.approx(angle, abs=1e-6)
    assert f.caught is caught
