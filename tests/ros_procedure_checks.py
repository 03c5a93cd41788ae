#!/usr/bin/env python3
"""rostest: the course's handout, line by line, starts our stand-in.

1. ``roslaunch robot_control_simulation ur_robot_drivers.launch`` (the staff's URSim + driver launch) brings
   up the simulation, /ball_traj and /tf;
2. ``rosrun robot_control_simulation ball_traj`` asks distance only or distance and angle on a terminal (a
   pty here; answered 1), and on a stdin that is not a terminal keeps the launched mode without waiting;
3. a program written the course's way (tests/course_style_program.py, control_lib) catches a throw.
Each is a process of its own, on rostest's master, in its own process group, ended by the test.
"""

import os
import pty
import shutil
import signal
import subprocess
import tempfile
import time
import unittest
from pathlib import Path

import rospy
import rostest
from control_lib import UR_Controller
from robot_control_simulation.srv import ball_traj

PROGRAM = Path(__file__).resolve().with_name("course_style_program.py")
START_S = 60.0


class Started:
    """A command in its own process group, its output in a file."""

    def __init__(self, command: list, folder: str, name: str, stdin=subprocess.DEVNULL):
        self.log = Path(folder) / f"{name}.log"
        with open(self.log, "w") as out:
            self.proc = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT, stdin=stdin, cwd=folder,
                                         env=dict(os.environ, PYTHONUNBUFFERED="1"), start_new_session=True)

    def output(self) -> str:
        return self.log.read_text(errors="replace")

    def wait_for(self, text: str, timeout_s: float = START_S) -> None:
        deadline = time.monotonic() + timeout_s
        while text not in self.output():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(f"no {text!r} ({self.proc.poll()}):\n{self.output()[-3000:]}")
            time.sleep(0.1)

    def stop(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()


class CourseProcedure(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("course_procedure_checks")
        cls.folder = tempfile.mkdtemp(prefix="course_procedure_")   # a student's folder: nothing of ours in it
        cls.drivers = Started(["roslaunch", "robot_control_simulation", "ur_robot_drivers.launch", "seed:=4"],
                              cls.folder, "drivers")
        rospy.wait_for_service("ball_traj", timeout=START_S)

    @classmethod
    def tearDownClass(cls):
        cls.drivers.stop()
        shutil.rmtree(cls.folder, ignore_errors=True)

    def test_a_the_launch_line_serves_ball_traj(self):
        answer = rospy.ServiceProxy("ball_traj", ball_traj)(UR_Controller().get_pose())
        self.assertFalse(answer.ball_caught)
        self.assertGreater(answer.ee_trans_error, 0.0)

    def test_b_rosrun_ball_traj_without_a_terminal_keeps_the_mode_and_never_waits(self):
        node = Started(["rosrun", "robot_control_simulation", "ball_traj"], self.folder, "ball_traj_batch")
        try:
            node.wait_for("keeping the launched mode")
            node.wait_for("ball_traj judges the distance and the angle")
            self.assertIsNone(node.proc.poll())       # it stays up, as the staff node did
            self.assertFalse(rospy.get_param("/throw_sim/distance_only"))
        finally:
            node.stop()

    def test_c_rosrun_ball_traj_asks_on_a_terminal_then_a_course_program_catches(self):
        controller, terminal = pty.openpty()
        node = Started(["rosrun", "robot_control_simulation", "ball_traj"], self.folder, "ball_traj_asked",
                       stdin=terminal)
        os.close(terminal)
        try:
            node.wait_for("Judge the distance only (1) or the distance and the angle (2)?")
            os.write(controller, b"1\n")
            node.wait_for("ball_traj judges the distance only")
            self.assertTrue(rospy.get_param("/throw_sim/distance_only"))
            program = subprocess.run(["/usr/bin/python3", str(PROGRAM)], cwd=self.folder, capture_output=True,
                                     text=True, timeout=150)
            tail = (program.stdout + program.stderr)[-3000:]
            rospy.loginfo("course_style_program: %s", program.stdout.strip().splitlines()[-1:])
            self.assertEqual(program.returncode, 0, tail)
            self.assertIn("THE BALL HAS BEEN CAUGHT", program.stdout, tail)
        finally:
            node.stop()
            os.close(controller)


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "course_procedure", CourseProcedure)
