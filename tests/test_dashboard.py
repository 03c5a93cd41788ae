"""The dashboard server's text protocol over the robot's state: each command's answer is the one the UR
driver's dashboard services expect (their regular expressions, written out here from the driver's facts),
and each changes the robot as a CB3 controller does."""

from __future__ import annotations

import re

import pytest

from ur10_catch.course.dashboard import Dashboard
from ur10_catch.exceptions import ConfigError
from ur10_catch.game.robot_state import EXTERNAL_CONTROL_PROGRAM, ProgramState, RobotMode, RobotState, SafetyMode

# (command, the driver's expected answer): what its std_srvs/Trigger services judge success by.
TRIGGERS = [("brake release", "Brake releasing"), ("close popup", "closing popup"),
            ("close safety popup", "closing safety popup"), ("pause", "Pausing program"),
            ("play", "Starting program"), ("power off", "Powering off"), ("power on", "Powering on"),
            ("restart safety", "Restarting safety"), ("stop", "Stopped"),
            ("unlock protective stop", "Protective stop releasing")]


class Calls:
    def __init__(self):
        self.seen = []

    def __getattr__(self, name):
        return lambda: self.seen.append(name)


@pytest.fixture
def dash():
    calls = Calls()
    return Dashboard(RobotState(clock=lambda: 0.0), stop_program=calls.stop, pause_program=calls.pause,
                     resume_program=calls.resume), calls


def test_it_starts_as_ursim_after_the_course_s_set_up(dash):
    d, _ = dash
    assert d.answer("robotmode") == "Robotmode: RUNNING" and d.answer("safetymode") == "Safetymode: NORMAL"
    assert d.answer("running") == "Program running: true"
    assert d.answer("programState") == "PLAYING external_control.urp"
    assert d.answer("get loaded program") == f"Loaded program: {EXTERNAL_CONTROL_PROGRAM}"
    assert d.robot.external_control_running and d.robot.speed_slider == 1.0 and d.robot.refusal() == ""


@pytest.mark.parametrize("command, expected", TRIGGERS)
def test_every_trigger_answers_what_the_driver_expects_when_it_can_run(command, expected):
    robot = RobotState(clock=lambda: 100.0)
    if command == "unlock protective stop":
        robot.safety_mode, robot.stopped_at_s = SafetyMode.PROTECTIVE_STOP, 0.0
    if command == "play":
        robot.program_state = ProgramState.STOPPED
    assert re.fullmatch(expected, Dashboard(robot).answer(command + "\n"))


def test_pause_play_and_stop_drive_the_program_and_its_runner(dash):
    d, calls = dash
    assert d.answer("pause") == "Pausing program" and d.answer("programState").startswith("PAUSED")
    assert d.answer("running") == "Program running: false" and not d.robot.external_control_running
    assert d.answer("pause") == "Failed to execute: pause"
    assert d.answer("play") == "Starting program" and d.robot.playing
    assert d.answer("stop") == "Stopped" and d.answer("programState") == "STOPPED external_control.urp"
    assert d.answer("stop") == "Failed to execute: stop"
    assert calls.seen == ["pause", "resume", "stop"]
    assert d.answer("play") == "Starting program" and d.robot.external_control_running   # from its beginning


def test_a_script_replaces_the_external_control_program_until_play(dash):
    d, _ = dash
    d.robot.start_script("myProg")
    assert not d.robot.external_control_running and d.robot.script_running
    assert d.answer("running") == "Program running: true" and d.answer("programState") == "PLAYING myProg"
    d.robot.end_script("myProg")
    assert d.answer("running") == "Program running: false" and not d.robot.script_running
    assert d.answer("play") == "Starting program" and d.robot.external_control_running


def test_power_off_on_and_brake_release(dash):
    d, calls = dash
    assert d.answer("power off") == "Powering off" and d.robot.robot_mode is RobotMode.POWER_OFF
    assert calls.seen == ["stop"] and "not running (robot mode POWER_OFF)" in d.robot.refusal()
    assert d.answer("play") == "Failed to execute: play"
    assert d.answer("power on") == "Powering on" and d.answer("robotmode") == "Robotmode: IDLE"
    assert d.answer("brake release") == "Brake releasing" and d.robot.robot_mode is RobotMode.RUNNING
    d.answer("power off")
    assert d.answer("brake release") == "Brake releasing" and d.robot.robot_mode is RobotMode.RUNNING  # on the fly


def test_a_protective_stop_unlocks_only_after_five_seconds():
    now = [10.0]
    robot = RobotState(clock=lambda: now[0])
    robot.protective_stop("protective stop: collision at 40% of the path: wrist_3_link with floor")
    d = Dashboard(robot)
    assert d.answer("safetymode") == "Safetymode: PROTECTIVE_STOP" and d.answer("running") == "Program running: false"
    assert "protective stop" in robot.refusal() and "unlock_protective_stop" in robot.refusal()
    assert d.answer("play") == "Failed to execute: play"
    now[0] = 14.9
    assert d.answer("unlock protective stop").startswith("Cannot unlock protective stop until 5s after occurrence")
    now[0] = 15.0
    assert d.answer("unlock protective stop") == "Protective stop releasing" and robot.refusal() == ""
    assert d.answer("play") == "Starting program"


def test_queries_loads_popups_and_the_log(dash):
    d, _ = dash
    assert d.answer("load /programs/nothing.urp") == "File not found: /programs/nothing.urp"
    assert d.answer(f"load {EXTERNAL_CONTROL_PROGRAM}") == f"Loading program: {EXTERNAL_CONTROL_PROGRAM}"
    assert d.answer("popup hello there") == "showing popup"
    assert d.answer("addToLog caught one") == "Added log message" and d.log == ["caught one"]
    assert d.answer("addToLog") == "No log message to add"
    assert d.answer("is in remote control") == "true"
    assert re.fullmatch(r"(true|false) ([^\s]+)", d.answer("isProgramSaved"))
    assert d.answer("dance") == "could not understand: 'dance'"


def test_quit_disconnects_until_connect_and_shutdown_ends_the_controller(dash):
    d, _ = dash
    assert d.answer("quit") == "Disconnected" and d.answer("robotmode") == "Disconnected"
    assert d.connect() and d.answer("robotmode") == "Robotmode: RUNNING"
    assert d.answer("shutdown") == "Shutting down" and not d.connect()
    assert "NO_CONTROLLER" in d.robot.refusal()


@pytest.mark.parametrize("fraction", [0.0, -0.1, 1.5, float("nan")])
def test_the_speed_slider_refuses_what_is_not_a_fraction_with_its_reason(fraction):
    robot = RobotState()
    with pytest.raises(ConfigError, match=r"in \(0, 1\]"):
        robot.set_speed_slider(fraction)
    assert robot.speed_slider == 1.0
