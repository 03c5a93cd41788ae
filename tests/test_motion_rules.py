"""Motion rules as part of a profile: exact refuses what a real UR10 would hit (the strict checks);
coursework executes it as URSim does, warns and counts it, and still refuses what URSim refuses; a real
UR10's (robot:=real) stops the arm before the contact, a protective stop, until it is unlocked."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ur10_catch.course.dashboard import Dashboard
from ur10_catch.course.script_runner import WorldScriptTarget
from ur10_catch.course.urscript import run
from ur10_catch.game.profiles import COURSEWORK, EXACT
from ur10_catch.game.robot_state import ProgramState, SafetyMode
from ur10_catch.robot.kinematics import UR10
from ur10_catch.robot.motion_rules import MOTION_RULES, REAL, STRICT, URSIM
from ur10_catch.robot.transforms import Pose, pose_from_urscript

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


# A real UR10's rules (robot:=real): the first contact on the path is a protective stop there.
CLEAN = [-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.2]


def stopped_world(make_world, clock):
    """A coursework world under the real rules, protective-stopped by a move into the floor."""
    world = make_world(profile=COURSEWORK, motion_rules=REAL)
    world.robot.clock = clock
    start = world.joints.copy()
    result = world.move_joints(FLOOR)
    return world, start, result


def test_real_stops_the_arm_before_the_first_contact_and_reports_it(make_world):
    world, start, result = stopped_world(make_world, lambda: 100.0)
    assert not result.success and result.reason.startswith("protective stop: collision at ")
    assert "with floor" in result.reason and 0.0 < result.duration_s
    assert world.protective_stops == 1 and world.refused == 0 and sum(world.would_have_hit.values()) == 0
    assert world.robot.safety_mode is SafetyMode.PROTECTIVE_STOP and world.robot.stopped_at_s == 100.0
    assert not np.allclose(world.joints, start) and not np.allclose(world.joints, FLOOR)   # on the way
    assert world.scene.is_free(world.joints)                       # before the contact, not in it
    np.testing.assert_allclose(result.pose.position, world.pose.position)


def test_real_refuses_every_kind_of_move_until_unlocked_then_moves(make_world):
    now = [100.0]
    world, _, _ = stopped_world(make_world, lambda: now[0])
    here = world.joints.copy()
    tries = [world.move_joints(CLEAN), world.move_j_pose(world.pose), world.move_l(world.pose),
             run("movej([0.0, -1.5, 1.5, -1.5, -1.5, 0.0])", WorldScriptTarget(world))]
    assert all("protective stop" in (t.message if hasattr(t, "message") else "") for t in tries)
    np.testing.assert_array_equal(world.joints, here)
    dashboard = Dashboard(world.robot)
    now[0] += 2.0
    assert dashboard.answer("unlock protective stop").startswith("Cannot unlock protective stop until 5s")
    assert not world.move_joints(CLEAN).success
    now[0] += 4.0
    assert dashboard.answer("unlock protective stop") == "Protective stop releasing"
    assert world.robot.safety_mode is SafetyMode.NORMAL and world.move_joints(CLEAN).success


def test_real_stops_the_program_that_caused_the_stop(make_world):
    world = make_world(profile=COURSEWORK, motion_rules=REAL)
    world.robot.start_script("course_program")
    outcome = run(f"movej({FLOOR})\nmovej({CLEAN})", WorldScriptTarget(world))
    assert outcome.status == "stopped" and "protective stop" in outcome.message
    assert world.robot.program_state is ProgramState.STOPPED and world.moves == 1


def test_real_has_ursim_s_joint_limits_and_the_default_rules_are_unchanged(make_world):
    assert REAL.joint_model(UR10) == URSIM.joint_model(UR10) and MOTION_RULES["real"] is REAL
    assert make_world(profile=COURSEWORK).motion is URSIM and make_world(profile=EXACT).motion is STRICT
    clean = make_world(profile=COURSEWORK, motion_rules=REAL).move_joints(CLEAN)
    assert clean.success and clean.warning == ""


def test_the_speed_slider_scales_every_move_s_duration(make_world):
    durations = {}
    for fraction in (1.0, 0.25):
        world = make_world(profile=COURSEWORK)
        world.robot.set_speed_slider(fraction)
        joint = world.move_joints(CLEAN).duration_s
        lower = Pose(world.pose.position + [0.0, 0.0, -0.05], world.pose.orientation)
        durations[fraction] = [joint, world.move_l(lower).duration_s]
    np.testing.assert_allclose(durations[0.25], 4.0 * np.array(durations[1.0]), rtol=1e-12)


def test_a_protective_stop_ends_the_throw_and_the_runner_unlocks_before_the_next(make_world):
    from ur10_catch.game.arm import InProcessArm
    from ur10_catch.game.runner import run_throws
    from ur10_catch.strategies.base import Strategy

    class IntoTheFloor(Strategy):
        name = "floor"

        def catch(self, arm):
            arm.move_joints(FLOOR)
            arm.move_joints(CLEAN)          # never runs: the stop ended the throw

    world = make_world(profile=COURSEWORK, motion_rules=REAL)
    lines = []
    records = run_throws(IntoTheFloor(), InProcessArm(world), throws=2, max_moves=10, log=lines.append)
    assert [(r.moves, r.caught, r.protective_stops) for r in records] == [(1, False, 1), (1, False, 1)]
    assert "a protective stop ended it" in lines[0] and world.protective_stops == 2
    assert world.robot.safety_mode is SafetyMode.NORMAL and world.robot.external_control_running   # unlocked


def test_the_env_ends_an_episode_at_a_protective_stop():
    gym = pytest.importorskip("gymnasium")
    del gym
    from ur10_catch.envs.catch_env import CatchEnv
    env = CatchEnv(control="joints", robot="real")
    env.reset(seed=1)
    try:
        for _ in range(60):
            _, _, terminated, _, info = env.step(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0], dtype=np.float32))
            if terminated:
                break
        assert terminated and info["protective_stop"] and not info["caught"]
        assert "protective stop" in info["message"]
    finally:
        env.close()


def test_the_bench_takes_the_real_rules_and_counts_the_stops(tmp_path):
    from ur10_catch.bench import results
    from ur10_catch.bench.cli import main
    path = tmp_path / "bench.json"
    assert main(["--strategies", "greedy", "--throws", "3", "--workers", "1", "--no-progress", "--seed", "11",
                 "--robot", "real", "--json", str(path)]) == 0
    records = results.read_records(results.read(path)["records"])
    assert all(r.protective_stops in (0, 1) for r in records)
    assert all(r.caught or r.protective_stops or r.moves == 300 for r in records)
