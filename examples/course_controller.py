#!/usr/bin/env python3
"""A PDE-3433 course controller, written the way the course's students wrote theirs (the report's strategy).

It uses only what the course gave: URScript on /ur_hardware_interface/script_command, the tool pose from
tf, and the staff's ball_traj service. Home 3 by joints; the distance loops of Table 1 along base x, y, z;
the rotation loop about roll, pitch, yaw; THE BALL HAS BEEN CAUGHT; then the next throw. Run it with:
    roslaunch ur10_catch coursework.launch seed:=7       # then, in a second sourced shell:
    python3 examples/course_controller.py --throws 20
"""

import argparse
import math
import sys
import time

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, Pose, Quaternion
from robot_control_simulation.srv import ball_traj
from std_msgs.msg import String

# The report's home waypoints as joints (rad): home 3 (facing +Y) first, then the same arm turned about
# the base to face +X, -X and -Y (homes 1, 2 and 4).
HOME_3 = [1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]
HOMES = [HOME_3] + [[pan] + HOME_3[1:] for pan in (0.0, 3.14159, -1.5708)]
TABLE_1 = [(0.25, 0.10, -0.20), (0.10, 0.05, -0.10), (0.05, 0.02, -0.04)]  # (while error > m, forward, back)
ANGLE_THRESHOLD = 5.0   # deg
MOVES_PER_TRY = 100     # a search shuttling between two poses starts again from the next home
STALL_TIME = 1.5        # s: a refused move never starts, so tool0 stops changing short of its target


class Caught(Exception):
    """ball_traj answered ball_caught: the next throw is drawn already."""


class Stuck(Exception):
    """MOVES_PER_TRY moves without a catch, or both loops content and still not caught."""


def quat_mul(a, b):
    """Quaternion product a * b, both [qx, qy, qz, qw]."""
    (x1, y1, z1, w1), (x2, y2, z2, w2) = a, b
    return np.array([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])


def rotvec(q):
    """The URScript rotation vector (rad) of a quaternion [qx, qy, qz, qw]."""
    s = math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2)
    return [0.0, 0.0, 0.0] if s < 1e-12 else [2 * math.atan2(s, q[3]) * v / s for v in q[:3]]


def at_target(pose, target):
    """Position and quaternion equal to 3 decimals (q and -q are the same rotation)."""
    def close(a, b):
        return np.all(np.abs(a - b) < 1e-3)
    return close(pose[:3], target[:3]) and (close(pose[3:], target[3:]) or close(pose[3:], -target[3:]))


class Controller:
    def __init__(self):
        self.script = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
        # One listener for the whole run: a fresh TransformListener per call (as many of us wrote it) is
        # never garbage collected, so every one keeps its /tf subscription and the script slows down.
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        rospy.wait_for_service("ball_traj")
        self.ball_traj = rospy.ServiceProxy("ball_traj", ball_traj)
        while self.script.get_num_connections() == 0 and not rospy.is_shutdown():
            rospy.sleep(0.1)
        self.moves = self.try_start = 0

    def get_pose(self):
        """tool0 in base from tf, as [x, y, z, qx, qy, qz, qw]."""
        t = self.tf_buffer.lookup_transform("base", "tool0", rospy.Time(0), rospy.Duration(5.0)).transform
        return np.array([t.translation.x, t.translation.y, t.translation.z,
                         t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w])

    def read_errors(self):
        """Ask ball_traj about the pose tf shows now; a catching call draws the next throw at once (so
        the next call, at the same pose, answers about that throw)."""
        pose = self.get_pose()
        answer = self.ball_traj(Pose(Point(*pose[:3]), Quaternion(*pose[3:])))
        self.distance, self.angle, self.caught = answer.ee_trans_error, answer.ee_rot_error, answer.ball_caught

    def move(self, command, target=None):
        """Run one URScript command and poll tf until tool0 is at ``target`` or has stopped short of it (a
        refused move); then read the errors. Returns whether it got there (``target`` None: it stopped)."""
        program = command.replace("\n", "\n\t")
        self.script.publish(String(f"def myProg():\n\t{program}\nend"))
        last, last_change, arrived = None, time.time(), target is None
        while time.time() - last_change < STALL_TIME and not rospy.is_shutdown():
            pose = self.get_pose()
            if target is not None and at_target(pose, target):
                arrived = True
                break
            if last is None or np.any(np.abs(pose - last) > 1e-5):
                last, last_change = pose, time.time()
            rospy.sleep(0.01)
        self.moves += 1
        self.read_errors()
        if not arrived:
            print("REFUSED: tool0 did not get there; counted as 'the error grew'")
        return arrived

    def report(self, line):
        """Print the move's error line; end the search at a catch, or when this try's moves are spent."""
        print(line)
        if self.caught:
            raise Caught()
        if self.moves - self.try_start >= MOVES_PER_TRY:
            raise Stuck()

    def translate(self, axis, distance):
        """Move tool0 ``distance`` m along base ``axis``, orientation kept."""
        print(f"MOVE:\tAxis: {axis}\tDistance: {distance}")
        target = self.get_pose()
        target["xyz".index(axis)] += distance
        pose = ", ".join(f"{v:.6f}" for v in list(target[:3]) + rotvec(target[3:]))
        arrived = self.move(f"movej(p[{pose}], a=1.0, v=1.0, t=0, r=0)", target)
        self.report(f"Distance Error:\t{self.distance}")
        return arrived

    def rotate(self, dimension, angle):
        """Turn tool0 ``angle`` rad about its own roll, pitch or yaw axis, position kept."""
        print(f"MOVE:\tDimension: {dimension}\tDeviation: {angle}")
        i = ["roll", "pitch", "yaw"].index(dimension)
        step, turn = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, math.cos(angle / 2)]
        step[i], turn[i] = angle, math.sin(angle / 2)
        target = self.get_pose()
        target[3:] = quat_mul(target[3:], turn)
        arrived = self.move(f"global pose_wrt_tool = p[0, 0, 0, {step[0]}, {step[1]}, {step[2]}]\n"
                            "global pose_wrt_base = pose_trans(get_forward_kin(), pose_wrt_tool)\n"
                            "movel(pose_wrt_base, a=1.0, v=1.0)", target)
        self.report(f"Rotational Error:\t{self.angle}")
        return arrived

    def search(self):
        """The report's loops (Table 1, then the rotations), until Caught or Stuck is raised."""
        while True:
            round_start = self.moves
            for limit, forward, back in TABLE_1:
                while self.distance > limit:
                    for axis in "xyz":
                        before = self.distance
                        if not self.translate(axis, forward) or self.distance > before:
                            self.translate(axis, back)
            print("##### --- Distance Threshold Reached! --- #####")
            while self.angle > ANGLE_THRESHOLD:
                for dimension in ("roll", "pitch", "yaw"):
                    before = self.angle
                    if not self.rotate(dimension, 0.1) or self.angle > before:
                        self.rotate(dimension, -0.2)
            if self.moves == round_start:   # both under their thresholds, yet not caught
                raise Stuck()

    def catch_one(self):
        """Home 3, then search; if the search gets stuck, start again from the next home (twice round the
        four at most: there is no way to skip a throw). Returns the restarts it took."""
        self.moves = 0
        for tries in range(2 * len(HOMES)):
            try:
                self.try_start = self.moves
                joints = ", ".join(map(str, HOMES[tries % len(HOMES)]))
                self.move(f"movej([{joints}], a=1.0, v=1.0, t=0, r=0)")
                self.report(f"HOME:\tDistance Error: {self.distance}\tRotational Error: {self.angle}")
                self.search()
            except Caught:
                print("THE BALL HAS BEEN CAUGHT")
                return tries
            except Stuck:
                print(f"STUCK after {self.moves} moves: starting again from home {(1, 2, 4, 3)[tries % 4]}")
        raise Stuck()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=0, help="throws to catch, then a summary (0: forever)")
    args = parser.parse_args(rospy.myargv()[1:])
    if args.throws < 0:
        parser.error(f"--throws must be 0 (forever) or more, got {args.throws}")
    rospy.init_node("course_controller")
    controller, moves, times, restarted, status = Controller(), [], [], 0, 0
    try:
        while args.throws == 0 or len(moves) < args.throws:
            start = time.time()
            restarted += controller.catch_one() > 0
            moves.append(controller.moves)
            times.append(time.time() - start)
            print(f"throw {len(moves)} caught in {moves[-1]} moves, {times[-1]:.1f} s")
    except (KeyboardInterrupt, rospy.ROSException, rospy.ServiceException) as stop:
        print("interrupted:", type(stop).__name__, stop)
    except Stuck:
        print("GAVE UP: no home found this throw, and only a catch brings the next one")
        status = 1
    summary = f"caught {len(moves)} throws ({restarted} after a restart from another home)"
    if moves:
        summary += (f"; moves per throw median {np.median(moves):.0f}, max {max(moves)}; "
                    f"wall time per throw median {np.median(times):.1f} s")
    print(summary)
    return status


if __name__ == "__main__":
    sys.exit(main())
