"""Motion rules as part of a profile: exact refuses what a real UR10 would hit (today's strict checks);
coursework executes it as URSim does, warns and counts it, and still refuses what URSim refuses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ur10_catch.course.script_runner import WorldScriptTarget
from ur10_catch.course.urscript import run
from ur10_catch.game.profiles import COURSEWORK, EXACT
from ur10_catch.robot.kinematics import UR10
from ur10_catch.robot.motion_rules import STRICT, URSIM
from ur10_catch.robot.transforms import pose_from_urscript

FLOOR = [0.0, 0.6, 0.0, 0.0, 0.0, 0.0]               # upper arm lowered: the wrist in the floor
FOLDED = [0.0, -1.57, 3.0, 0.0, 0.0, 0.0]            # forearm folded onto the upper arm
ELBOW_BEYOND_PI = [1.5708, -1.5708, -5.0, -0.802851, 4.71239, -0.031]   # a course program's first move
PAST_URSIM = [7.0, -1.5708, 1.6, -1.9, -1.5708, 0.2]    # beyond URSim's own +-2 pi
UNREACHABLE = pose_from_urscript([3.0, 0.0, 0.0, 0.0, 0.0, 0.0])


def test_the_profiles_carry_their_rules():
    assert EXACT.motion is STRICT and COURSEWORK.motion is URSIM
    model = URSIM.joint_model(UR10)
    assert model.lower == (-2 * math.pi,) * 6 and model.upper == (2 * math.pi,) * 6
    assert STRICT.joint_model(UR10) == UR10


@pytest.mark.parametrize("q, reason", [(FLOOR, "collision"), (FOLDED, "collision"),
                                       (ELBOW_BEYOND_PI, "outside the joint limits")])
def test_exact_refuses_what_a_real_ur10_would_hit(make_world, q, reason):
    world = make_world(profile=EXACT)
    before = world.joints.copy()
    result = world.move_joints(q)
    assert not result.success and reason in result.message
    np.testing.assert_array_equal(world.joints, before)
    assert sum(world.would_have_hit.values()) == 0 and world.refused == 1


@pytest.mark.parametrize("q, kind, text", [(FLOOR, "floor", "with floor"), (FOLDED, "self", "collision"),
                                           (ELBOW_BEYOND_PI, "elbow", "the elbow at -3.1")])
def test_coursework_executes_it_warns_and_counts(make_world, q, kind, text):
    world = make_world(profile=COURSEWORK)
    result = world.move_joints(q)
    assert result.success and result.message == "moved"
    assert result.warning.startswith("a real UR10 would have stopped: ") and text in result.warning
    np.testing.assert_allclose(world.joints, q)
    assert world.would_have_hit[kind] == 1 and world.refused == 0


def test_coursework_still_refuses_what_ursim_refuses(make_world):
    world = make_world(profile=COURSEWORK)
    past = world.move_joints(PAST_URSIM)
    assert not past.success and "outside the joint limits" in past.message
    unreachable = world.move_j_pose(UNREACHABLE)
    assert not unreachable.success and "unreachable" in unreachable.message
    assert world.refused == 2 and sum(world.would_have_hit.values()) == 0


def test_a_course_programs_first_move_runs_under_coursework_and_stops_under_exact(make_world):
    program = f"def myProg():\n\tmovej({ELBOW_BEYOND_PI}, a=1.0, v=1.0, t=0, r=0)\n\tsleep(1)\nend"
    course = make_world(profile=COURSEWORK)
    assert run(program, WorldScriptTarget(course)).status == "finished"
    assert course.would_have_hit["elbow"] == 1
    exact = make_world(profile=EXACT)
    outcome = run(program, WorldScriptTarget(exact))
    assert outcome.status == "stopped" and "outside the joint limits" in outcome.message


def test_a_clean_move_has_no_warning_under_either(make_world):
    for profile in (EXACT, COURSEWORK):
        world = make_world(profile=profile)
        result = world.move_joints([-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.2])
        assert result.success and result.warning == "" and sum(world.would_have_hit.values()) == 0
