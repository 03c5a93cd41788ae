#!/usr/bin/env python3
"""rostest checks of the UR driver's interface as the simulation serves it (launched by tests/driver.test
with robot:=real): each topic and service against the driver's documented semantics."""

import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Vector3
from std_msgs.msg import Bool, Float64, String
from std_srvs.srv import Trigger
from ur10_catch.srv import MoveJoints, MovePose
from ur_dashboard_msgs.msg import RobotMode, SafetyMode
from ur_dashboard_msgs.srv import (
    AddToLog,
    GetLoadedProgram,
    GetProgramState,
    GetRobotMode,
    GetSafetyMode,
    IsInRemoteControl,
    IsProgramRunning,
    IsProgramSaved,
    Load,
    Popup,
    RawRequest,
)
from ur_msgs.srv import SetIO, SetPayload, SetSpeedSliderFraction

NS = "/ur_hardware_interface"
START = [-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
CLEAN = [-1.5708, -1.3, 1.6, -1.9, -1.5708, 0.2]
FLOOR = [0.0, 0.6, 0.0, 0.0, 0.0, 0.0]             # the upper arm lowered: the wrist meets the floor


def latest(topic: str, kind, timeout_s: float = 10.0):
    return rospy.wait_for_message(topic, kind, timeout=timeout_s)


def until(predicate, timeout_s: float = 10.0, period_s: float = 0.05) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(period_s)
    return False


class DriverChecks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("driver_checks")
        rospy.wait_for_service(f"{NS}/dashboard/play", timeout=60)

        def proxy(name, kind):
            rospy.wait_for_service(name, timeout=30)
            return rospy.ServiceProxy(name, kind)
        cls.trigger = {n: proxy(f"{NS}/dashboard/{n}", Trigger) for n in (
            "play", "pause", "stop", "power_on", "power_off", "brake_release", "unlock_protective_stop",
            "close_popup", "close_safety_popup", "restart_safety", "connect", "quit")}
        cls.running = proxy(f"{NS}/dashboard/program_running", IsProgramRunning)
        cls.state = proxy(f"{NS}/dashboard/program_state", GetProgramState)
        cls.robot_mode = proxy(f"{NS}/dashboard/get_robot_mode", GetRobotMode)
        cls.safety_mode = proxy(f"{NS}/dashboard/get_safety_mode", GetSafetyMode)
        cls.loaded = proxy(f"{NS}/dashboard/get_loaded_program", GetLoadedProgram)
        cls.load = proxy(f"{NS}/dashboard/load_program", Load)
        cls.load_installation = proxy(f"{NS}/dashboard/load_installation", Load)
        cls.saved = proxy(f"{NS}/dashboard/program_saved", IsProgramSaved)
        cls.remote = proxy(f"{NS}/dashboard/is_in_remote_control", IsInRemoteControl)
        cls.popup = proxy(f"{NS}/dashboard/popup", Popup)
        cls.add_to_log = proxy(f"{NS}/dashboard/add_to_log", AddToLog)
        cls.raw = proxy(f"{NS}/dashboard/raw_request", RawRequest)
        cls.resend = proxy(f"{NS}/resend_robot_program", Trigger)
        cls.hand_back = proxy(f"{NS}/hand_back_control", Trigger)
        cls.zero_ft = proxy(f"{NS}/zero_ftsensor", Trigger)
        cls.slider = proxy(f"{NS}/set_speed_slider", SetSpeedSliderFraction)
        cls.payload = proxy(f"{NS}/set_payload", SetPayload)
        cls.io = proxy(f"{NS}/set_io", SetIO)
        cls.move_joints = proxy("/move_joints", MoveJoints)
        cls.move_j_pose = proxy("/move_j_pose", MovePose)
        cls.move_l = proxy("/move_l", MovePose)
        cls.script = rospy.Publisher(f"{NS}/script_command", String, queue_size=10)
        until(lambda: cls.script.get_num_connections() > 0)
        cls.program_running = []
        rospy.Subscriber(f"{NS}/robot_program_running", Bool, lambda m: cls.program_running.append(m.data))

    def send(self, text: str) -> None:
        self.script.publish(String(text))

    def external_control(self) -> bool:
        return latest(f"{NS}/robot_program_running", Bool).data

    def test_1_it_starts_ready_to_run_as_ursim_after_the_course_s_set_up(self):
        self.assertTrue(self.external_control())
        self.assertEqual(latest(f"{NS}/robot_mode", RobotMode).mode, RobotMode.RUNNING)
        self.assertEqual(latest(f"{NS}/safety_mode", SafetyMode).mode, SafetyMode.NORMAL)
        self.assertEqual(latest("/speed_scaling_factor", Float64).data, 1.0)
        mode = self.robot_mode()
        self.assertTrue(mode.success)
        self.assertEqual((mode.robot_mode.mode, mode.answer), (RobotMode.RUNNING, "Robotmode: RUNNING"))
        self.assertEqual(self.safety_mode().safety_mode.mode, SafetyMode.NORMAL)
        running = self.running()
        self.assertTrue(running.success and running.program_running)
        state = self.state()
        self.assertEqual((state.state.state, state.success), ("PLAYING", True))
        self.assertTrue(self.loaded().program_name.endswith("external_control.urp"))

    def test_2_a_script_replaces_the_external_control_program_until_resend_or_play(self):
        self.send("def waits():\n  sleep(1.5)\nend")
        self.assertTrue(until(lambda: not self.external_control()))
        self.assertTrue(self.running().program_running)
        self.assertEqual(self.state().program_name, "waits")
        self.assertTrue(until(lambda: not self.running().program_running))   # the script ended
        self.assertEqual(self.state().answer, "STOPPED waits")
        self.assertFalse(self.external_control())
        resent = self.resend()
        self.assertTrue(resent.success, resent.message)
        self.assertTrue(until(self.external_control))
        self.send("movej([-1.5708, -1.5, 1.5708, -1.5708, -1.5708, 0.0], t=0.5)")
        self.assertTrue(until(lambda: not self.external_control()))
        self.assertTrue(until(lambda: not self.running().program_running))
        played = self.trigger["play"]()
        self.assertEqual((played.success, played.message), (True, "Starting program"))
        self.assertTrue(until(self.external_control))

    def test_3_a_program_waiting_on_program_running_for_its_script_to_end_finishes(self):
        self.send(f"def go():\n  movej({CLEAN}, t=1.0)\n  sleep(0.5)\n  movej({START}, t=1.0)\nend")
        self.assertTrue(until(lambda: self.running().program_running and self.state().program_name == "go"))
        started = time.monotonic()
        while self.running().program_running:       # the driver's users' loop: wait for the script's end
            self.assertLess(time.monotonic() - started, 30.0)
            rospy.sleep(0.05)
        self.assertEqual(self.state().answer, "STOPPED go")
        self.trigger["play"]()

    def test_4_a_sec_program_leaves_robot_program_running_true(self):
        self.assertTrue(until(self.external_control))
        seen = len(self.program_running)
        self.send('sec note():\n  textmsg("beside the primary program")\nend')
        rospy.sleep(1.0)
        self.assertTrue(self.external_control())
        self.assertNotIn(False, self.program_running[seen:])
        self.assertEqual(self.state().state.state, "PLAYING")

    def test_5_the_slider_scales_every_move_and_shows_on_speed_scaling_factor(self):
        there = self.move_joints(CLEAN, 0.0)
        back = self.move_joints(START, 0.0)
        self.assertTrue(there.success and back.success)
        self.assertTrue(self.slider(0.25).success)
        self.assertTrue(until(lambda: latest("/speed_scaling_factor", Float64).data == 0.25))
        slow = self.move_joints(CLEAN, 0.0)
        self.assertAlmostEqual(slow.duration, 4.0 * there.duration, places=9)
        self.move_joints(START, 0.0)
        for bad in (0.0, 1.5, -0.2, float("nan")):
            self.assertFalse(self.slider(bad).success, bad)
        self.assertEqual(latest("/speed_scaling_factor", Float64).data, 0.25)
        self.assertTrue(self.slider(1.0).success)

    def test_6_pause_holds_a_running_script_play_resumes_it_stop_ends_it(self):
        self.send(f"def steps():\n  sleep(1.0)\n  movej({CLEAN}, t=0.5)\n  movej({START}, t=0.5)\nend")
        self.assertTrue(until(lambda: self.state().program_name == "steps"))
        paused = self.trigger["pause"]()
        self.assertEqual((paused.success, paused.message), (True, "Pausing program"))
        self.assertEqual(self.state().state.state, "PAUSED")
        self.assertFalse(self.running().program_running)
        rospy.sleep(1.5)
        self.assertEqual(self.state().state.state, "PAUSED")
        self.assertTrue(self.trigger["play"]().success)
        self.assertTrue(until(lambda: self.state().answer == "STOPPED steps", timeout_s=20.0))
        self.send("def long():\n  sleep(600)\nend")
        self.assertTrue(until(lambda: self.state().program_name == "long"))
        stopped = self.trigger["stop"]()
        self.assertEqual((stopped.success, stopped.message), (True, "Stopped"))
        self.assertTrue(until(lambda: self.state().answer == "STOPPED long"))
        self.assertEqual(self.trigger["stop"]().message, "Failed to execute: stop")
        self.trigger["play"]()

    def test_7_a_protective_stop_at_the_contact_refuses_every_move_until_unlocked(self):
        stopped = self.move_joints(FLOOR, 0.0)
        self.assertFalse(stopped.success)
        self.assertIn("protective stop", stopped.message)
        self.assertTrue(until(lambda: latest(f"{NS}/safety_mode", SafetyMode).mode == SafetyMode.PROTECTIVE_STOP))
        self.assertEqual(self.safety_mode().answer, "Safetymode: PROTECTIVE_STOP")
        self.assertFalse(self.external_control())                 # the program that ran was stopped
        here = stopped.pose
        for move in (lambda: self.move_joints(START, 0.0), lambda: self.move_j_pose(here, 0.0),
                     lambda: self.move_l(here, 0.0)):
            refused = move()
            self.assertFalse(refused.success)
            self.assertIn("protective stop", refused.message)
        self.send(f"movej({START})")
        rospy.sleep(0.5)
        self.assertEqual(self.safety_mode().safety_mode.mode, SafetyMode.PROTECTIVE_STOP)
        early = self.trigger["unlock_protective_stop"]()
        self.assertFalse(early.success)
        self.assertTrue(early.message.startswith("Cannot unlock protective stop until 5s after occurrence"))
        rospy.sleep(5.0)
        unlocked = self.trigger["unlock_protective_stop"]()
        self.assertEqual((unlocked.success, unlocked.message), (True, "Protective stop releasing"))
        self.assertEqual(latest(f"{NS}/safety_mode", SafetyMode).mode, SafetyMode.NORMAL)
        self.assertTrue(self.move_joints(START, 0.0).success)
        self.assertTrue(self.trigger["play"]().success)
        self.assertTrue(until(self.external_control))

    def test_8_a_script_that_hits_the_floor_is_stopped_with_the_robot(self):
        self.send(f"def crash():\n  movej({FLOOR})\n  movej({START})\nend")
        self.assertTrue(until(lambda: self.safety_mode().safety_mode.mode == SafetyMode.PROTECTIVE_STOP))
        self.assertTrue(until(lambda: self.state().answer == "STOPPED crash"))
        rospy.sleep(5.0)
        self.assertTrue(self.trigger["unlock_protective_stop"]().success)
        self.assertTrue(self.move_joints(START, 0.0).success)

    def test_9_power_brakes_and_the_other_services_answer_as_the_driver_s(self):
        off = self.trigger["power_off"]()
        self.assertEqual((off.success, off.message), (True, "Powering off"))
        self.assertEqual(latest(f"{NS}/robot_mode", RobotMode).mode, RobotMode.POWER_OFF)
        refused = self.move_joints(CLEAN, 0.0)
        self.assertFalse(refused.success)
        self.assertIn("POWER_OFF", refused.message)
        self.assertEqual(self.trigger["play"]().message, "Failed to execute: play")
        self.assertEqual(self.trigger["power_on"]().message, "Powering on")
        self.assertEqual(self.robot_mode().robot_mode.mode, RobotMode.IDLE)
        self.assertEqual(self.trigger["brake_release"]().message, "Brake releasing")
        self.assertEqual(latest(f"{NS}/robot_mode", RobotMode).mode, RobotMode.RUNNING)
        self.assertTrue(self.trigger["play"]().success and self.move_joints(START, 0.0).success)
        self.assertTrue(self.trigger["close_popup"]().success and self.trigger["close_safety_popup"]().success)
        self.assertTrue(self.popup("hello").success and self.add_to_log("a line").success)
        self.assertFalse(self.load("/programs/none.urp").success)
        self.assertTrue(self.load("/programs/external_control.urp").success)
        saved = self.saved()
        self.assertTrue(saved.success and saved.program_saved and saved.program_name == "external_control.urp")
        remote = self.remote()
        self.assertTrue(remote.success and remote.in_remote_control)
        self.assertTrue(self.load_installation("default.installation").success)
        self.assertTrue(self.trigger["play"]().success)       # loading a program stopped the one running
        self.assertEqual(self.raw("robotmode").answer, "Robotmode: RUNNING")
        self.assertFalse(self.zero_ft().success)
        self.assertTrue(self.payload(2.0, Vector3(0.0, 0.0, 0.05)).success)
        self.assertFalse(self.payload(25.0, Vector3()).success)
        self.assertTrue(self.io(1, 0, 1.0).success and not self.io(9, 0, 1.0).success)
        handed = self.hand_back()
        self.assertTrue(handed.success)
        self.assertTrue(until(lambda: not self.external_control()))
        self.assertTrue(self.resend().success and until(self.external_control))
        restarted = self.trigger["restart_safety"]()
        self.assertEqual((restarted.success, restarted.message), (True, "Restarting safety"))
        self.assertEqual(self.robot_mode().robot_mode.mode, RobotMode.POWER_OFF)   # as the driver's doc says
        self.assertTrue(self.trigger["brake_release"]().success and self.trigger["play"]().success)
        self.assertEqual(self.trigger["quit"]().message, "Disconnected")
        self.assertFalse(self.robot_mode().success)
        self.assertTrue(self.trigger["connect"]().success and self.robot_mode().success)


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "ros_driver_checks", DriverChecks)
