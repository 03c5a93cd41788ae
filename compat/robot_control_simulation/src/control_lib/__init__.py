"""The course's helper library, ``from control_lib import UR_Controller``, written anew for ur10_catch.

The PDE-3433 staff package shipped a ``control_lib.py`` beside the students' scripts; this module has the
same API, as course programs use it (ur10_catch's docs/course.md), and none of its code. It is course-side code, like a
student's controller: it speaks ROS (tf2 for the pose, the /ball_traj service for the errors) and builds the
URScript programs that the student publishes on /ur_hardware_interface/script_command.

Units and frames: positions in m, angles in rad, poses are tool0 in ``base`` (the UR controller's base
frame); URScript poses are p[x, y, z, rx, ry, rz] with (rx, ry, rz) a rotation vector (axis * angle).
``a`` and ``v`` in the programs are ``max_acc`` and ``max_vel``: rad/s^2 and rad/s for movej, m/s^2 and
m/s for movel, as URScript reads them.

Installed by the robot_control_simulation package (catkin_python_setup): after sourcing the workspace it
imports from any folder; a student's own control_lib.py beside their script still comes first (Python puts
the script's folder first on sys.path).
"""

from __future__ import annotations

import math

import rospy
import tf2_ros
from geometry_msgs.msg import Pose

BASE_FRAME = "base"
TOOL_FRAME = "tool0"
POLL_HZ = 10.0          # get_pose and tar_check poll at this rate (Hz)
BALL_TRAJ = "ball_traj"


def _number(x) -> str:
    """A float as URScript reads it (repr: shortest exact form, e.g. 0.1, -1.5, 1e-05)."""
    return repr(float(x))


def _list(values) -> str:
    return "[" + ",".join(_number(x) for x in values) + "]"


class UR_Controller:  # noqa: N801 (the course's name)
    """Helpers for a UR10 driven by URScript: the pose from tf, the errors from /ball_traj, program text.

    ``max_acc`` and ``max_vel`` (1.0 each) are the ``a`` and ``v`` of every program built here. The caller
    owns the ROS node (``rospy.init_node`` before get_pose, check_errors and tar_check).
    """

    def __init__(self, max_acc: float = 1.0, max_vel: float = 1.0):
        self.max_acc = max_acc
        self.max_vel = max_vel

    # ------------------------------------------------------------------------------------------ reading
    def get_pose(self) -> Pose:
        """tool0 in base (geometry_msgs/Pose, m): a fresh tf2 buffer and listener, polled at 10 Hz until
        ``lookup_transform('base', 'tool0', Time(0))`` succeeds (None if ROS shuts down first)."""
        buffer = tf2_ros.Buffer()
        listener = tf2_ros.TransformListener(buffer)   # noqa: F841 (it fills the buffer while it lives)
        rate = rospy.Rate(POLL_HZ)
        while not rospy.is_shutdown():
            try:
                t = buffer.lookup_transform(BASE_FRAME, TOOL_FRAME, rospy.Time(0)).transform
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
                try:
                    rate.sleep()
                except rospy.ROSInterruptException:
                    break
                continue
            pose = Pose()
            pose.position.x, pose.position.y, pose.position.z = t.translation.x, t.translation.y, t.translation.z
            pose.orientation = t.rotation
            return pose
        return None

    def check_errors(self, pose: Pose):
        """The /ball_traj response for ``pose`` (tool0 in base): ee_trans_error (m), ee_rot_error (deg) and
        ball_caught; waits for the service first."""
        from robot_control_simulation.srv import ball_traj  # the course's service type (this package's)
        rospy.wait_for_service(BALL_TRAJ)
        return rospy.ServiceProxy(BALL_TRAJ, ball_traj)(pose)

    def tar_check(self, target_pose: Pose, timeout_s: float | None = None) -> bool:
        """Return once tool0's position equals ``target_pose``'s rounded to 3 decimals (m; orientation
        ignored), polling get_pose at 10 Hz: True. As in the course it waits as long as it takes (a refused
        move is never reached); ``timeout_s`` (s, optional, not the course's) gives up with False."""
        want = _rounded(target_pose.position)
        deadline = None if timeout_s is None else rospy.get_time() + timeout_s
        rate = rospy.Rate(POLL_HZ)
        while not rospy.is_shutdown():
            pose = self.get_pose()
            if pose is not None and _rounded(pose.position) == want:
                return True
            if deadline is not None and rospy.get_time() >= deadline:
                return False
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break
        return False

    # ----------------------------------------------------------------------------------------- converting
    def convert_to_euler(self, quaternion) -> list:
        """The UR rotation vector [rx, ry, rz] (rad; axis * angle, angle in [0, pi]) of a quaternion
        (geometry_msgs/Quaternion, or x, y, z, w). Named as the course named it: it is not Euler angles."""
        if hasattr(quaternion, "w"):
            x, y, z, w = quaternion.x, quaternion.y, quaternion.z, quaternion.w
        else:
            x, y, z, w = (float(c) for c in quaternion)
        norm = math.sqrt(x * x + y * y + z * z + w * w)
        if norm == 0.0 or not math.isfinite(norm):
            raise ValueError(f"not a rotation: quaternion ({x}, {y}, {z}, {w})")
        x, y, z, w = x / norm, y / norm, z / norm, w / norm
        if w < 0.0:                      # q and -q are one rotation: the one turning at most pi
            x, y, z, w = -x, -y, -z, -w
        s = math.sqrt(x * x + y * y + z * z)
        scale = 2.0 / w if s < 1e-12 else 2.0 * math.atan2(s, w) / s
        return [x * scale, y * scale, z * scale]

    def _pose_values(self, pose: Pose) -> list:
        p = pose.position
        return [p.x, p.y, p.z, *self.convert_to_euler(pose.orientation)]

    # ------------------------------------------------------------------------------------------ programs
    def _limits(self) -> str:
        return f"a={_number(self.max_acc)}, v={_number(self.max_vel)}"

    def generate_move_l(self, pose: Pose) -> str:
        """A program moving tool0 in a straight line to ``pose`` (tool0 in base)."""
        return (f"def myProg():\n\tmovel(p{_list(self._pose_values(pose))}, {self._limits()}, t=0, r=0)\nend")

    def generate_move_j(self, waypoint, sequence: bool = False, pose_msg: bool = False) -> str:
        """A joint-space program: ``movej`` to ``waypoint``, 6 joint positions (rad, base to wrist 3);
        with ``sequence=True`` one movej for each joint list of ``waypoint``; with ``pose_msg=True``
        ``waypoint`` is a geometry_msgs/Pose of tool0 in base and the controller solves the joints."""
        if pose_msg:
            targets = ["p" + _list(self._pose_values(waypoint))]
        elif sequence:
            targets = [_list(q) for q in waypoint]
        else:
            targets = [_list(waypoint)]
        moves = "".join(f"\tmovej({t}, {self._limits()}, t=0, r=0)\n" for t in targets)
        return f"def myProg():\n{moves}end"

    def rotate_tool(self, rx: float, ry: float, rz: float) -> str:
        """A program turning tool0 by the rotation vector (rx, ry, rz) (rad) about its own axes, in place."""
        return ("def myProg():\n"
                f"\tglobal pose_wrt_tool = p[0,0,0,{_number(rx)},{_number(ry)},{_number(rz)}]\n"
                "\tglobal pose_wrt_base = pose_trans(get_forward_kin(), pose_wrt_tool)\n"
                f"\tmovel(pose_wrt_base, {self._limits()})\nend")


def _rounded(position) -> tuple:
    return tuple(round(float(c), 3) for c in (position.x, position.y, position.z))
