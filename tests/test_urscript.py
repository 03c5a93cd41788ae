"""URScript as the course sent it: every supported form, static rejections, protective stops, the runner."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ur10_catch.course.script_runner import ProgramRunner, WorldScriptTarget
from ur10_catch.course.urscript import ScriptRejected, compile_program, run
from ur10_catch.game.feedback import Feedback, MoveResult
from ur10_catch.game.robot_state import ProgramState
from ur10_catch.robot.motion import joint_limit_time, trapezoid_time
from ur10_catch.robot.transforms import Pose, pose_from_urscript, pose_to_urscript, quat_to_rotvec, rotvec_to_quat

# The course's joint move (rad), and two reachable tool poses near the start (hand down, in front).
COURSE_Q = [1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]
NEAR_Q = [-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.2]
REACHABLE = "p[-0.1, 0.6, 0.5, 3.14159, 0, 0]"
UNREACHABLE = "p[3.0, 0, 0, 0, 0, 0]"


def snapshot(world) -> tuple:
    """Everything a rejected program must leave as it was."""
    return tuple(world.joints), world.sim_time_s, world.moves, world.refused


@pytest.fixture
def logged():
    return []


@pytest.fixture
def target(world, logged):
    return WorldScriptTarget(world, log=logged.append)


# ------------------------------------------------------------------------------------ parsing and forms
@pytest.mark.parametrize("program", [
    "def myProg():\n\tmovej(p[0.16,0.42,0.30,1.2,-0.3,0.1], a=1.0, v=1.0, t=0, r=0)\nend",
    "movej([1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031], a=1.0, v=1.0, t=0, r=0)",
    "movel(p[0.1, 0.5, 0.4, 3.14, 0, 0], a=1.0, v=1.0, t=0, r=0)",
    "global pose_wrt_tool = p[0, 0, 0, 0.1, 0, 0]\n"
    "global pose_wrt_base = pose_trans(get_forward_kin(), pose_wrt_tool)\nmovel(pose_wrt_base, a=1.0, v=1.0)",
    "# a comment\n\ndef f():  # another\n  x = -1.5e-3 * (2 + 3) / -4\n  y = +x - 2E2\nend\n",
    "textmsg(\"at \", get_actual_tcp_pose())\ntextmsg('q', get_actual_joint_positions())\nz = True\nw = False",
    "def empty():\nend",
    "sleep(.5)\r\nsleep(1.)\r\n",
    "",
])
def test_supported_forms_parse(program):
    compile_program(program)


def test_course_joint_move_reaches_its_joints(world, target):
    outcome = run(f"movej({COURSE_Q}, a=1.0, v=1.0, t=0, r=0)", target)
    assert outcome.status == "finished"
    np.testing.assert_allclose(world.joints, COURSE_Q, atol=1e-12)
    assert world.moves == 1


def test_bare_statements_run_like_a_def(make_world):
    results = []
    for program in (f"movej({NEAR_Q})\nsleep(0.25)", f"def myProg():\n  movej({NEAR_Q})\n  sleep(0.25)\nend"):
        world = make_world()
        run(program, WorldScriptTarget(world))
        results.append((tuple(world.joints), world.sim_time_s))
    assert results[0] == results[1]
    np.testing.assert_allclose(results[0][0], NEAR_Q)


@pytest.mark.parametrize("move", ["movej", "movel"])
def test_pose_moves_reach_the_urscript_pose(world, target, move):
    outcome = run(f"{move}({REACHABLE})", target)
    assert outcome.status == "finished", outcome.message
    np.testing.assert_allclose(world.pose.position, [-0.1, 0.6, 0.5], atol=1e-9)
    expected = Rotation.from_rotvec([3.14159, 0, 0]).as_matrix()
    np.testing.assert_allclose(world.pose.matrix()[:3, :3], expected, atol=1e-9)


def test_keyword_and_positional_arguments_mean_the_same(make_world):
    durations = []
    for args in ("a=1.0, v=0.5, t=0, r=0", "1.0, 0.5, 0, 0", "v=0.5, a=1.0", "1.0, v=0.5"):
        world = make_world()
        run(f"movej({NEAR_Q}, {args})", WorldScriptTarget(world))
        durations.append(world.sim_time_s)
    start = np.array(make_world().joints)
    lead = np.max(np.abs(np.array(NEAR_Q) - start))
    assert durations == [pytest.approx(trapezoid_time(lead, 0.5, 1.0), rel=1e-12)] * 4


def test_omitted_a_and_v_keep_the_worlds_defaults(make_world):
    by_script, by_call = make_world(), make_world()
    run(f"movej({NEAR_Q})", WorldScriptTarget(by_script))
    expected = by_call.move_joints(NEAR_Q).duration_s
    assert by_script.sim_time_s == expected > 0.0


def test_movel_speed_and_accel_set_the_tool_speed(world, target):
    start = world.pose.position.copy()
    run("movel(pose_trans(get_actual_tcp_pose(), p[0, 0, 0.1, 0, 0, 0]), a=0.5, v=0.05)", target)
    length = np.linalg.norm(world.pose.position - start)
    assert length == pytest.approx(0.1, abs=1e-9)
    assert world.sim_time_s == pytest.approx(trapezoid_time(0.1, 0.05, 0.5), rel=1e-9)


def test_t_sets_the_duration(world, target):
    run(f"movej({NEAR_Q}, t=4.5)", target)
    assert world.sim_time_s == pytest.approx(4.5)


def test_t_is_never_faster_than_the_joint_velocity_limits(world, target):
    start = world.joints.copy()
    assert run(f"movej({COURSE_Q}, a=1, v=1, t=0.01)", target).status == "finished"
    fastest = joint_limit_time(np.array([start, COURSE_Q]), world.model)   # the lead joint at its limit
    assert fastest > 1.0
    assert world.sim_time_s == pytest.approx(fastest, rel=1e-12)


def test_sleep_advances_the_simulated_clock_and_arithmetic_evaluates(world, target, logged):
    run("x = -2 * 3 + 1e-1 / 2\nglobal y = x + 7.0\nsleep(y)\ntextmsg(\"y=\", y)\ntextmsg(True)", target)
    assert world.sim_time_s == pytest.approx(1.05, abs=1e-12)
    assert logged == ["y=1.05", "True"]
    assert world.moves == 0


def test_textmsg_prints_poses_and_joints(world, target, logged):
    run("textmsg(get_actual_joint_positions())\ntextmsg(\"pose \", get_forward_kin())", target)
    assert logged[0] == "[" + ", ".join(f"{q:.6g}" for q in world.joints) + "]"
    assert logged[1].startswith("pose p[")


def test_the_first_of_several_defs_runs(world, target):
    run("def first():\n  sleep(1)\nend\ndef second():\n  sleep(2)\nend", target)
    assert world.sim_time_s == 1.0


def test_the_courses_tool_rotation_turns_0_1_rad_about_tool_x(world, target):
    before = world.pose.matrix()
    outcome = run("def rot():\n"
                  "  global pose_wrt_tool = p[0, 0, 0, 0.1, 0, 0]\n"
                  "  global pose_wrt_base = pose_trans(get_forward_kin(), pose_wrt_tool)\n"
                  "  movel(pose_wrt_base, a=1.0, v=1.0)\n"
                  "end", target)
    assert outcome.status == "finished", outcome.message
    after = world.pose.matrix()
    np.testing.assert_allclose(after[:3, 3], before[:3, 3], atol=1e-9)
    relative = before[:3, :3].T @ after[:3, :3]   # the turn, in the tool's own frame
    np.testing.assert_allclose(Rotation.from_matrix(relative).as_rotvec(), [0.1, 0.0, 0.0], atol=1e-9)


class RecordingTarget:
    """A ScriptTarget without a world: records the moves, every move succeeds at once."""

    def __init__(self):
        self.q, self.pose = np.zeros(6), Pose(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))
        self.calls, self.texts = [], []

    def joints(self):
        return self.q.copy()

    def tcp_pose(self):
        return self.pose

    def _moved(self, kind, target, timing):
        self.calls.append((kind, target, timing))
        return MoveResult(True, Feedback(1.0, 90.0, False), self.pose, self.q, 0.0)

    def movej(self, q, timing):
        return self._moved("movej", q, timing)

    def movej_pose(self, pose, timing):
        return self._moved("movej_pose", pose, timing)

    def movel(self, pose, timing):
        return self._moved("movel", pose, timing)

    def sleep(self, seconds):
        self.calls.append(("sleep", seconds, None))

    def log(self, text):
        self.texts.append(text)


def test_pose_trans_is_the_matrix_composition(rng):
    a, b = rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6)
    target = RecordingTarget()
    run(f"movel(pose_trans(p{a.tolist()}, p{b.tolist()}))", target)
    (_, got, _), = target.calls

    def matrix(v):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = Rotation.from_rotvec(v[3:]).as_matrix(), v[:3]
        return T
    np.testing.assert_allclose(got.matrix(), matrix(a) @ matrix(b), atol=1e-12)


def test_timing_arguments_reach_the_target():
    target = RecordingTarget()
    run(f"movej({NEAR_Q}, 0.7, 0.3, 0, 0.05)\nmovel(p[0,0,0,0,0,0], t=2)\nmovej(p[0,0,0,0,0,0])", target)
    (k1, q, t1), (k2, _, t2), (k3, _, t3) = target.calls
    assert (k1, k2, k3) == ("movej", "movel", "movej_pose")
    assert (t1.accel, t1.speed, t1.duration_s) == (0.7, 0.3, None)      # t = 0: not set
    assert (t2.accel, t2.speed, t2.duration_s) == (None, None, 2.0)
    assert t3 == type(t3)()
    assert list(q) == NEAR_Q
    assert any("blend radius" in text and "not blended" in text for text in target.texts)


# ------------------------------------------------------------------------------------ rotation vectors
@pytest.mark.parametrize("rotvec", [
    [0.0, 0.0, 0.0], [1e-12, 0.0, 0.0], [0.0, -3e-7, 2e-7], [0.1, 0.0, 0.0], [1.2, -0.3, 0.1],
    [np.pi - 1e-9, 0.0, 0.0], [0.0, 0.0, -2.5], [1.0, 2.0, -1.5],
])
def test_rotvec_round_trip(rotvec):
    q = rotvec_to_quat(rotvec)
    reference = Rotation.from_rotvec(rotvec).as_quat()      # (x, y, z, w), scipy's independent code
    assert np.allclose(q, reference, atol=1e-15) or np.allclose(q, -reference, atol=1e-15)
    np.testing.assert_allclose(quat_to_rotvec(q), rotvec, atol=1e-12, rtol=1e-12)


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -2, 3]])
def test_rotvec_at_half_a_turn_round_trips_up_to_the_sign(axis):
    rotvec = np.pi * np.array(axis, dtype=float) / np.linalg.norm(axis)
    back = quat_to_rotvec(rotvec_to_quat(rotvec))
    assert np.linalg.norm(back) == pytest.approx(np.pi)
    assert np.allclose(back, rotvec, atol=1e-12) or np.allclose(back, -rotvec, atol=1e-12)


def test_rotvec_beyond_half_a_turn_comes_back_as_the_shorter_turn():
    back = quat_to_rotvec(rotvec_to_quat([0.0, 0.0, 4.0]))
    np.testing.assert_allclose(back, [0.0, 0.0, 4.0 - 2 * np.pi], atol=1e-12)


def test_urscript_pose_round_trip(rng):
    values = [*rng.uniform(-1, 1, 3), *rng.uniform(-1.5, 1.5, 3)]
    np.testing.assert_allclose(pose_to_urscript(pose_from_urscript(values)), values, atol=1e-12)


# ------------------------------------------------------------------------------------ rejected whole
@pytest.mark.parametrize("program, expected", [
    (f"movej({NEAR_Q})\nmovej([1, 2", "syntax error at line 2, column 11"),
    (f"movej({NEAR_Q})\nmovej({NEAR_Q}) movej({NEAR_Q})", "syntax error at line 2"),
    (f"def p():\n  movej({NEAR_Q})\n", "syntax error"),
    (f"movej({NEAR_Q})\nset_digital_out(1, True)", "line 2, column 1: set_digital_out() is not supported"),
    (f"movej({NEAR_Q})\nspeedj([0.1, 0, 0, 0, 0, 0], 0.5, 1)", "speedj() is not supported"),
    (f"movej({NEAR_Q})\nmovej([nan, 0, 0, 0, 0, 0])", "line 2, column 8: unknown name 'nan' (NaN"),
    (f"movej({NEAR_Q})\nsleep(1e999)", "line 2, column 7: 1e999 is not a finite number"),
    (f"movej({NEAR_Q})\nx = 1e308 * 10", "not a finite number"),
    (f"movej({NEAR_Q})\nsleep(1 / (2 - 2))", "division by zero"),
    (f"movej({NEAR_Q})\nsleep(1, 2)", "sleep() takes at most 1 argument, got 2"),
    (f"movej({NEAR_Q})\nmovej()", "movej() is missing its argument 'q'"),
    (f"movej({NEAR_Q})\nmovej({NEAR_Q}, 1, 1, 0, 0, 0)", "takes at most 5 arguments"),
    (f"movej({NEAR_Q})\nmovej({NEAR_Q}, speed=1)", "movej() has no parameter 'speed'"),
    (f"movej({NEAR_Q})\nmovej({NEAR_Q}, a=1, 2)", "positional argument after a keyword"),
    (f"movej({NEAR_Q})\nmovej([1, 2, 3])", "got a list of 3 numbers"),
    (f"movej({NEAR_Q})\nmovel({NEAR_Q})", "movel() needs a pose for 'pose'"),
    (f"movej({NEAR_Q})\nmovej(p[1, 2, 3])", "needs 6 numbers, got 3"),
    (f"movej({NEAR_Q})\nsleep(True)", "sleep() needs a number"),
    (f"movej({NEAR_Q})\nx = get_forward_kin() + 1", "'+' needs numbers, got a pose"),
    (f"movej({NEAR_Q})\nmovel(target_pose)", "line 2, column 7: unknown name 'target_pose'"),
    (f"movej({NEAR_Q})\nx = movej({NEAR_Q})", "movej() returns no value"),
    ("sleep(x)\nx = 1", "line 1, column 7: unknown name 'x'"),
    (f"def a():\n  movej({NEAR_Q})\nend\ndef b():\n  foo()\nend", "line 5, column 3: foo() is not supported"),
    (f"def a():\n  sleep(1)\nend\nmovej({NEAR_Q})", "either defs or bare statements"),
    ("x = " + "-" * 5000 + "1", "nests its expressions too deeply"),
    (b"movej([0, 0, 0, 0, 0, 0])", "a program is text"),
])
def test_rejected_programs_leave_the_arm_exactly_as_it_was(world, target, program, expected):
    before = snapshot(world)
    with pytest.raises(ScriptRejected) as rejection:
        run(program, target)
    assert expected in str(rejection.value)
    assert snapshot(world) == before


# ------------------------------------------------------------------------------------ protective stops
def test_a_refused_motion_stops_the_program_at_that_statement(world, target):
    outcome = run(f"movej({NEAR_Q})\nmovel({UNREACHABLE})\nmovej({COURSE_Q})\nsleep(5)", target)
    assert outcome.status == "stopped"
    assert "line 2, column 1: movel refused: the pose is unreachable" in outcome.message
    np.testing.assert_allclose(world.joints, NEAR_Q)
    assert (world.moves, world.refused) == (2, 1)
    assert world.sim_time_s < 5.0                      # the sleep never ran


@pytest.mark.parametrize("statement, expected", [
    ("x = -1\nsleep(x)", "line 2, column 1: sleep() needs a finite time >= 0 s, got -1.0"),
    ("x = 0\nsleep(1 / x)", "line 2, column 7: division by zero"),
    (f"movej({NEAR_Q}, a=-1)", "movej refused: the move's accel must be finite and positive"),
    (f"movej({NEAR_Q}, t=-2)", "movej refused: the move's duration_s must be finite and positive"),
])
def test_runtime_errors_stop_the_program_there(world, target, statement, expected):
    before = snapshot(world)
    outcome = run(statement + "\nsleep(3)", target)
    assert outcome.status == "stopped" and expected in outcome.message
    assert snapshot(world)[:2] == before[:2]           # the arm and the clock are untouched


# ----------------------------------------------------------------------- the staff's stop and pose maths
def test_stopj_and_stopl_leave_the_arm_at_rest_where_it_is(world, target):
    """The staff's stop helper: stopj(a) / stopl(a) decelerate to rest; every move here has ended at its target
    before the next statement, so the arm stays where it is and the program goes on."""
    outcome = run(f"def stop():\n  movej({NEAR_Q})\n  stopj(2)\n  stopl(1.5)\n  stopl(1.5, 3.0)\n"
                  f"  movej({COURSE_Q})\nend", target)
    assert outcome.status == "finished" and outcome.moves == 2
    np.testing.assert_allclose(world.joints, COURSE_Q, atol=1e-12)


@pytest.mark.parametrize("statement", ["x = 0\nstopj(x)", "x = -1\nstopl(x)", "stopl(1, 0 - 2)"])
def test_stop_needs_a_positive_deceleration(world, target, statement):
    outcome = run(statement, target)
    assert outcome.status == "stopped" and "needs a finite deceleration" in outcome.message


def test_pose_inv_and_pose_add_are_urscripts(world, target, logged):
    a, b = [0.1, 0.2, 0.3, 0.4, -0.2, 0.1], [-0.3, 0.05, 0.2, 0.0, 0.5, -0.3]
    run(f"p = pose_trans(p{a}, pose_inv(p{a}))\ntextmsg(p)\nq = pose_add(p{a}, p{b})\ntextmsg(q)", target)
    identity, added = (pose_from_urscript([float(v) for v in text[2:-1].split(",")]) for text in logged)
    np.testing.assert_allclose(identity.position, 0.0, atol=1e-6)
    ra, rb, rq = (Rotation.from_quat(rotvec_to_quat(v[3:])) for v in (a, b, pose_to_urscript(added)))
    np.testing.assert_allclose(added.position, np.add(a[:3], b[:3]), atol=1e-6)
    np.testing.assert_allclose(rq.as_matrix(), (ra * rb).as_matrix(), atol=1e-5)


# ------------------------------------------------------------------------------- a finite simulated clock
@pytest.mark.parametrize("statement, expected", [
    ("sleep(1e308)", "sleep() refused: a sleep must be 0 to 3600 s (the simulated clock stays finite), got 1e+308 s"),
    ("sleep(3600.5)", "a sleep must be 0 to 3600 s"),
    (f"movej({NEAR_Q}, t=1e308)", "movej refused: the move would take 1e+308 s, over the limit of 3600 s a move"),
    (f"movej({NEAR_Q}, v=1e-320)", "over the limit of 3600 s a move"),
    (f"movej({NEAR_Q}, a=1e-320)", "over the limit of 3600 s a move"),
    ("movel(p[-0.1, 0.6, 0.5, 3.14159, 0, 0], v=1e-320)", "over the limit of 3600 s a move"),
    ("movel(p[-0.1, 0.6, 0.5, 3.14159, 0, 0], t=1e308)", "over the limit of 3600 s a move"),
])
def test_the_simulated_clock_stays_finite(world, target, statement, expected):
    before = snapshot(world)
    outcome = run(statement + "\nsleep(1)", target)
    assert outcome.status == "stopped" and expected in outcome.message, outcome.message
    assert snapshot(world)[:2] == before[:2] and np.isfinite(world.sim_time_s)


def test_the_limits_themselves_are_allowed(world, target):
    assert run(f"sleep(3600)\nmovej({NEAR_Q}, t=3600)", target).status == "finished"
    assert world.sim_time_s == pytest.approx(7200.0)


def test_a_set_cancel_event_runs_nothing(world, target):
    cancel = threading.Event()
    cancel.set()
    before = snapshot(world)
    assert run(f"movej({NEAR_Q})", target, cancel).status == "cancelled"
    assert snapshot(world) == before


# ------------------------------------------------------------------------------------ the runner
class Reports:
    """A report callback that keeps (level, text) and lets a test wait for a text."""

    def __init__(self):
        self.items, self._changed = [], threading.Condition()

    def __call__(self, level, text):
        with self._changed:
            self.items.append((level, text))
            self._changed.notify_all()

    def wait_for(self, fragment, timeout_s=5.0) -> bool:
        with self._changed:
            return self._changed.wait_for(lambda: any(fragment in t for _, t in self.items), timeout_s)


def wait_until(predicate, timeout_s=5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


@pytest.fixture
def reports():
    return Reports()


@pytest.fixture
def realtime_runner(world, reports):
    """A runner whose sleeps also wait on the wall clock (cut short by a cancel)."""
    runner = ProgramRunner.for_world(world, real_time=True, report=reports)
    yield runner
    runner.close()


def test_runner_runs_a_program_and_reports_it(world, reports):
    runner = ProgramRunner.for_world(world, report=reports)
    assert runner.submit(f"def go():\n  movej({NEAR_Q})\n  textmsg(\"done\")\nend")
    assert runner.wait(5.0)
    np.testing.assert_allclose(world.joints, NEAR_Q)
    assert [t for _, t in reports.items] == ["URScript program 'go' started", "done",
                                             "URScript program 'go' finished (1 moves)"]
    runner.close()


def test_cancelling_a_long_sleep_stops_the_program_promptly(world, realtime_runner, reports):
    assert realtime_runner.submit(f"sleep(600)\nmovej({NEAR_Q})")
    assert wait_until(lambda: world.sim_time_s == 600.0)          # the program is in its wall-clock sleep
    assert realtime_runner.busy
    realtime_runner.cancel()
    assert realtime_runner.wait(5.0)                              # far less than the 600 s sleep
    assert reports.wait_for("cancelled")
    assert world.moves == 0                                       # the movej after the sleep never ran


def test_a_new_program_replaces_the_running_one(world, realtime_runner, reports):
    assert realtime_runner.submit("def first():\n  sleep(600)\n  sleep(1)\nend")
    assert wait_until(lambda: world.sim_time_s == 600.0)
    assert realtime_runner.submit(f"def second():\n  movej({NEAR_Q}, t=0.01)\nend")
    assert realtime_runner.wait(5.0)
    np.testing.assert_allclose(world.joints, NEAR_Q)
    texts = [t for _, t in reports.items]
    assert texts.index("URScript program 'first' cancelled") < texts.index("URScript program 'second' started")
    assert world.sim_time_s < 601.0                               # first's second sleep never ran


def test_a_rejected_program_is_reported_and_the_running_one_goes_on(world, realtime_runner, reports):
    assert realtime_runner.submit("sleep(600)")
    assert wait_until(lambda: world.sim_time_s == 600.0)
    assert not realtime_runner.submit("set_digital_out(1, True)")
    assert ("error", "URScript program rejected: line 1, column 1: set_digital_out() is not supported here "
                     "(supported: get_actual_joint_positions, get_actual_tcp_pose, get_forward_kin, movej, "
                     "movel, pose_add, pose_inv, pose_trans, sleep, stopj, stopl, textmsg)") in reports.items
    assert realtime_runner.busy
    assert not any("cancelled" in t for _, t in reports.items)


def test_moves_go_through_the_nodes_serve_path(world, reports):
    lock, served = threading.Lock(), []

    def serve(move):                     # what the node's _serve does: its lock, then its bookkeeping
        with lock:
            result = move()
            served.append((result.success, world.moves))
        return result
    runner = ProgramRunner.for_world(world, lock, report=reports, serve=serve)
    runner.submit(f"movej({NEAR_Q})\nsleep(1)\nmovel({UNREACHABLE})")
    assert runner.wait(5.0)
    assert served == [(True, 1), (False, 2)]
    runner.close()


def test_a_stopped_program_is_reported_as_a_warning(world, reports):
    runner = ProgramRunner.for_world(world, report=reports)
    runner.submit(f"movel({UNREACHABLE})")
    assert runner.wait(5.0)
    level, text = reports.items[-1]
    assert level == "warn" and "stopped at line 1, column 1: movel refused" in text
    runner.close()


class BlockingTarget(RecordingTarget):
    """Each movej blocks until released; counts how many run at once."""

    def __init__(self):
        super().__init__()
        self.release, self.entered = threading.Event(), threading.Semaphore(0)
        self.active = self.most_active = 0
        self._count = threading.Lock()

    def movej(self, q, timing):
        with self._count:
            self.active += 1
            self.most_active = max(self.most_active, self.active)
        self.entered.release()
        self.release.wait(5.0)
        with self._count:
            self.active -= 1
        return super().movej(q, timing)


def test_the_runner_runs_one_program_at_a_time(reports):
    target = BlockingTarget()
    runner = ProgramRunner(target, report=reports)
    assert runner.submit(f"movej({NEAR_Q})\nmovej({NEAR_Q})")
    assert target.entered.acquire(timeout=5.0)                    # the first program is inside its move
    assert runner.submit(f"movej({COURSE_Q})")
    assert not target.entered.acquire(timeout=0.2)                # the second waits for the first to end
    target.release.set()
    assert runner.wait(5.0)
    assert target.most_active == 1
    assert [list(q) for kind, q, _ in target.calls] == [NEAR_Q, COURSE_Q]   # the first's 2nd move never ran
    runner.close()


def test_a_closed_runner_refuses_programs(world, reports):
    runner = ProgramRunner.for_world(world, report=reports)
    runner.close()
    assert not runner.submit(f"movej({NEAR_Q})")
    assert world.moves == 0 and reports.items[-1][0] == "warn"


# The controller's primary slot: a sent program replaces the External Control program while it runs; a
# secondary program (sec) runs beside it; pause holds a program between statements.
def test_a_sent_program_holds_the_primary_slot_from_its_start_to_its_end(world, realtime_runner, reports):
    robot = world.robot
    assert robot.external_control_running
    assert realtime_runner.submit("def waits():\n  sleep(2)\nend")
    assert wait_until(lambda: robot.program == "waits" and robot.playing)
    assert not robot.external_control_running and robot.script_running
    assert realtime_runner.wait(10.0) and reports.wait_for("finished")
    assert robot.program == "waits" and robot.program_state is ProgramState.STOPPED
    assert not robot.external_control_running and not robot.script_running


def test_a_replaced_program_leaves_the_slot_to_its_successor(world, realtime_runner):
    assert realtime_runner.submit("def first():\n  sleep(600)\nend")
    assert wait_until(lambda: world.robot.program == "first")
    assert realtime_runner.submit("def second():\n  sleep(2)\nend")
    assert wait_until(lambda: world.robot.program == "second" and world.robot.playing)


def test_a_secondary_program_runs_beside_the_primary_and_replaces_nothing(world, realtime_runner, reports):
    assert realtime_runner.submit("def primary():\n  sleep(600)\nend")
    assert wait_until(lambda: world.robot.program == "primary")
    assert realtime_runner.submit('sec beside():\n  textmsg("from the side")\nend')
    assert reports.wait_for("secondary program 'beside' started") and reports.wait_for("program 'beside' finished")
    assert reports.wait_for("from the side")
    assert realtime_runner.busy and world.robot.program == "primary" and world.robot.playing


def test_a_secondary_program_leaves_the_external_control_program_running(world, reports):
    runner = ProgramRunner.for_world(world, report=reports)
    assert runner.submit('sec note():\n  x = 1\n  textmsg("x is ", x)\nend')
    assert reports.wait_for("finished")
    assert world.robot.external_control_running
    runner.close()


def test_pause_holds_a_program_before_its_next_statement_until_resumed(world, realtime_runner):
    assert realtime_runner.submit(f"def steps():\n  sleep(0.3)\n  movej({NEAR_Q})\nend")
    assert wait_until(lambda: world.sim_time_s == 0.3)
    realtime_runner.pause()
    time.sleep(0.8)                       # past the sleep's end: held before the movej
    assert world.moves == 0 and realtime_runner.busy
    realtime_runner.resume()
    assert realtime_runner.wait(10.0) and world.moves == 1


def test_a_paused_program_is_stopped_by_a_cancel(world, realtime_runner, reports):
    assert realtime_runner.submit(f"def steps():\n  sleep(0.2)\n  movej({NEAR_Q})\nend")
    realtime_runner.pause()
    realtime_runner.cancel()
    assert realtime_runner.wait(5.0) and world.moves == 0 and reports.wait_for("cancelled")


@pytest.mark.parametrize("statement", ["movej([0, -1.5, 1.5, -1.5, -1.5, 0])", "sleep(1)", "stopj(2)"])
def test_a_secondary_program_that_would_take_time_is_rejected(statement):
    with pytest.raises(ScriptRejected, match="secondary program"):
        compile_program(f"sec busy():\n  {statement}\nend")
