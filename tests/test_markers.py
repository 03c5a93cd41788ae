"""The drawings of a throw being worked on: the RViz markers (no master needed), the readings they are
built from, and the same readings as PyBullet debug items (headless, so the calls are PyBullet's no-ops)."""

import numpy as np
import pytest

from ur10_catch.game.feedback import Feedback
from ur10_catch.game.profiles import COURSEWORK, EXACT
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.robot.transforms import Pose
from ur10_catch.viz.gui_drawing import GuiDrawing, sphere_dots
from ur10_catch.viz.readings import ThrowReading, ThrowReadings, angle_colour, closest_on_flight

markers = pytest.importorskip("ur10_catch.ros.markers", reason="Debian's python3-visualization-msgs is missing")
Marker = markers.Marker
DOWN = np.array([1.0, 0.0, 0.0, 0.0])    # tool0 turned half a turn about x


def reading(throw_id, x, distance, angle, caught=False):
    return ThrowReading(throw_id, Pose(np.array([x, 0.6, 0.7]), DOWN), Feedback(distance, angle, caught))


def by_ns(array, ns):
    return [m for m in array.markers if m.ns == ns]


@pytest.fixture
def world(scene):
    return World(SimConfig(seed=3, profile=COURSEWORK), scene)


def test_every_reading_is_a_sphere_in_base_of_radius_the_distance_error_at_the_tool():
    state = ThrowReadings()
    for i, d in enumerate((0.4, 0.25, 0.1)):
        state.add(reading(1, 0.1 * i, d, 30.0 * i))
    array = markers.catch_markers(state, COURSEWORK, stamp=None)
    assert array.markers[0].action == Marker.DELETEALL          # the last picture goes first
    spheres = by_ns(array, "readings") + by_ns(array, "latest")
    assert [m.scale.x / 2 for m in spheres] == pytest.approx([0.4, 0.25, 0.1])
    assert [m.pose.position.x for m in spheres] == pytest.approx([0.0, 0.1, 0.2])
    assert all(m.header.frame_id == "base" and m.type == Marker.SPHERE for m in spheres)
    assert len(by_ns(array, "latest")) == 1 and by_ns(array, "latest")[0].color.a > spheres[0].color.a
    assert len(by_ns(array, "path")[0].points) == 3


def test_the_hand_arrow_is_the_profiles_hand_vector():
    state = ThrowReadings()
    state.add(reading(1, 0.0, 0.3, 10.0))
    for profile in (COURSEWORK, EXACT):
        arrow = by_ns(markers.catch_markers(state, profile, None), "hand")[0]
        a, b = (np.array([p.x, p.y, p.z]) for p in arrow.points)
        hand = profile.hand(state.latest.pose)
        assert (b - a) / np.linalg.norm(b - a) == pytest.approx(hand)
    assert EXACT.hand(state.latest.pose) == pytest.approx(-COURSEWORK.hand(state.latest.pose))


def test_a_catch_is_marked_until_the_next_throw_and_a_new_throw_starts_afresh():
    state = ThrowReadings()
    state.add(reading(1, 0.0, 0.3, 10.0))
    state.add(reading(1, 0.1, 0.01, 1.0, caught=True))
    state.add(reading(1, 0.2, 0.2, 1.0))                         # moved off: the catch stays marked
    catch = by_ns(markers.catch_markers(state, COURSEWORK, None), "catch")
    assert len(catch) == 1 and catch[0].pose.position.x == pytest.approx(0.1)
    state.add(reading(2, 0.3, 0.5, 40.0))
    array = markers.catch_markers(state, COURSEWORK, None)
    assert by_ns(array, "catch") == [] and len(by_ns(array, "latest") + by_ns(array, "readings")) == 1


def test_the_readings_kept_are_bounded():
    state = ThrowReadings(max_readings=5)
    for i in range(12):
        state.add(reading(1, 0.01 * i, 0.1 + 0.01 * i, 5.0))
    spheres = by_ns(markers.catch_markers(state, COURSEWORK, None), "readings")
    assert len(spheres) == 4 and spheres[0].scale.x / 2 == pytest.approx(0.17)   # the last five, one latest


def test_the_revealed_flight_touches_the_sphere_at_its_closest_point(world):
    f, pose = world.feedback, world.pose
    state = ThrowReadings()
    state.add(ThrowReading(world.throws, pose, f))
    array = markers.catch_markers(state, world.profile, None, throw=world.throw)
    closest = by_ns(array, "closest")[0].pose.position
    gap = np.linalg.norm(np.array([closest.x, closest.y, closest.z]) - pose.position)
    assert gap == pytest.approx(f.distance_error_m, abs=1e-9)    # coursework: the nearest sample, exactly
    point, direction = closest_on_flight(world.profile, world.throw, pose.position)
    cos = float(np.dot(direction, world.profile.hand(pose)))
    assert np.degrees(np.arccos(np.clip(cos, -1, 1))) == pytest.approx(f.angular_error_deg, abs=1e-6)
    assert len(by_ns(array, "flight")[0].points) == markers.MarkerOptions().flight_samples


def test_no_flight_is_drawn_unless_revealed(world):
    state = ThrowReadings()
    state.add(ThrowReading(world.throws, world.pose, world.feedback))
    array = markers.catch_markers(state, world.profile, None)
    assert not by_ns(array, "flight") and not by_ns(array, "closest") and not by_ns(array, "direction")


@pytest.mark.parametrize("angle, rgb", [(0.0, (0.0, 1.0, 0.0)), (45.0, (1.0, 1.0, 0.0)), (90.0, (1.0, 0.0, 0.0)),
                                        (170.0, (1.0, 0.0, 0.0)), (float("nan"), (0.5, 0.5, 0.5))])
def test_colour_runs_from_green_to_red_with_the_angle(angle, rgb):
    assert angle_colour(angle) == pytest.approx(rgb)


def test_sphere_dots_lie_on_the_sphere():
    dots = sphere_dots((1.0, 2.0, 3.0), 0.25, 30)
    assert dots.shape == (90, 3)
    assert np.linalg.norm(dots - (1.0, 2.0, 3.0), axis=1) == pytest.approx(np.full(90, 0.25))


def test_the_gui_drawing_keeps_its_bound_and_starts_afresh_per_throw(scene):
    drawing = GuiDrawing(scene, COURSEWORK)
    drawing.options = type(drawing.options)(max_readings=3)
    drawing.readings = ThrowReadings(3)
    for i in range(7):
        drawing.show(reading(1, 0.01 * i, 0.2, 10.0))
    assert len(drawing._items) == 3 and len(drawing.readings.readings) == 3
    drawing.show(reading(2, 0.0, 0.2, 10.0, caught=True))
    assert len(drawing._items) == 1 and drawing.readings.throw_id == 2 and "catch" in drawing._live
