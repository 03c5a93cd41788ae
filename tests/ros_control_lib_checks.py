#!/usr/bin/env python3
"""rostest: control_lib, the course's helper library (ours, from compat/robot_control_simulation), against a
running sim on coursework.launch.

Imported the way a student's script imports it (``from control_lib import UR_Controller`` from a folder that
has no control_lib), a student's own copy beside the script winning; then get_pose against /ee_pose,
check_errors against /distance_error and /angular_error, and tar_check after a move it built.
"""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import os
import subprocess
import tempfile
import textwrap
import unittest

import numpy as np
import rospy
import rostest
from control_lib import UR_Controller
from geometry_msgs.msg import PoseStamped
from std_msgs.msg import Float64, String

HOME_3 = [1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]   # the report's home 3 (rad)
TIMEOUT_S = 20.0


def run_script(folder: str, source: str) -> subprocess.CompletedProcess:
    """Run ``source`` as a student's script in ``folder`` (its own folder first on sys.path)."""
    path = os.path.join(folder, "my_controller.py")
    with open(path, "w") as f:
        f.write(textwrap.dedent(source))
    return subprocess.run(["/usr/bin/python3", path], cwd=folder, capture_output=True, text=True, timeout=30)


class ControlLib(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("control_lib_checks")
        cls.ur = UR_Controller()
        cls.script = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
        while cls.script.get_num_connections() == 0 and not rospy.is_shutdown():
            rospy.sleep(0.05)

    def test_a_imports_from_any_folder_and_a_students_own_copy_wins(self):
        with tempfile.TemporaryDirectory() as folder:
            ours = run_script(folder, """
                import control_lib
                from control_lib import UR_Controller
                print(control_lib.__file__, UR_Controller().max_vel)
            """)
            self.assertEqual(ours.returncode, 0, ours.stderr)
            self.assertIn("control_lib/__init__.py 1.0", ours.stdout)
            self.assertNotIn(folder, ours.stdout)
            with open(os.path.join(folder, "control_lib.py"), "w") as f:
                f.write("class UR_Controller:\n    max_vel = 'the student copy'\n")
            theirs = run_script(folder, """
                from control_lib import UR_Controller
                print(UR_Controller.max_vel)
            """)
            self.assertEqual(theirs.stdout.strip(), "the student copy", theirs.stderr)

    def test_b_get_pose_is_tool0_in_base(self):
        pose = self.ur.get_pose()
        ee = rospy.wait_for_message("ee_pose", PoseStamped, timeout=TIMEOUT_S).pose
        np.testing.assert_allclose([pose.position.x, pose.position.y, pose.position.z],
                                   [ee.position.x, ee.position.y, ee.position.z], atol=1e-6)
        q, e = pose.orientation, ee.orientation
        self.assertAlmostEqual(abs(np.dot([q.x, q.y, q.z, q.w], [e.x, e.y, e.z, e.w])), 1.0, places=6)

    def test_c_check_errors_is_ball_traj_at_the_pose(self):
        answer = self.ur.check_errors(self.ur.get_pose())
        distance = rospy.wait_for_message("distance_error", Float64, timeout=TIMEOUT_S).data
        angle = rospy.wait_for_message("angular_error", Float64, timeout=TIMEOUT_S).data
        self.assertAlmostEqual(answer.ee_trans_error, distance, places=5)
        self.assertAlmostEqual(answer.ee_rot_error, angle, places=3)
        self.assertFalse(answer.ball_caught)

    def test_d_tar_check_returns_once_a_built_move_is_there(self):
        self.script.publish(String(self.ur.generate_move_j(HOME_3)))
        rospy.sleep(0.5)
        home = self.ur.get_pose()
        target = self.ur.get_pose()
        target.position.z -= 0.05
        self.script.publish(String(self.ur.generate_move_l(target)))
        self.assertTrue(self.ur.tar_check(target, timeout_s=TIMEOUT_S))
        reached = self.ur.get_pose().position
        self.assertAlmostEqual(reached.z, home.position.z - 0.05, places=3)
        self.script.publish(String(self.ur.rotate_tool(0.0, 0.0, 0.3)))
        self.assertTrue(self.ur.tar_check(target, timeout_s=TIMEOUT_S))   # position kept, orientation ignored

    def test_e_tar_check_times_out_on_a_target_never_reached(self):
        target = self.ur.get_pose()
        target.position.x += 5.0            # out of reach: the move is refused, the arm stays
        self.script.publish(String(self.ur.generate_move_l(target)))
        self.assertFalse(self.ur.tar_check(target, timeout_s=1.0))


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "control_lib", ControlLib)
