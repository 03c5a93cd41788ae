"""slow: good's search (a copy of good/catch.py), sleeping 4 s after every command it sends (a move or a
ball_traj call), as many course programs do -> timed_out: still working (commanding every 4 s, so never
hung) when the time limit comes, with fewer throws caught than given. At about 60 ball_traj calls a throw
that is some 4 minutes of sleeps a throw, more than the class's time limit holds for two throws
(tests/test_grade_class.py, ARGS).
"""

import copy
import math
import time

import rospy
import tf2_ros
from control_lib import UR_Controller
from geometry_msgs.msg import Pose
from std_msgs.msg import String
from tf.transformations import quaternion_about_axis, quaternion_multiply

HOME_3 = [1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]
POS_STEPS = [0.2, 0.1, 0.05, 0.02, 0.01]            # m
ROT_STEPS = [0.4, 0.2, 0.1, 0.05, 0.02, 0.01]       # rad
START_OFFSETS = [(0, 0, 0), (0, 0.3, 0.2), (0, -0.3, 0.2), (0.3, 0.3, 0), (-0.3, 0.3, 0)]   # m, per restart
MAX_CALLS = 400         # ball_traj calls per try
REACH = 1.2             # m from the shoulder: candidates beyond it are not asked about
SHOULDER_Z = 0.1273     # m


class Caught(Exception):
    pass


class Catcher:
    def __init__(self):
        self.ur = UR_Controller()
        self.pub = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
        self.tf_buffer = tf2_ros.Buffer()       # one listener for the whole run (one per call leaks)
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        while self.pub.get_num_connections() == 0 and not rospy.is_shutdown():
            time.sleep(0.1)
        self.calls = 0
        self.home = None

    def get_pose(self):
        t = self.tf_buffer.lookup_transform("base", "tool0", rospy.Time(0), rospy.Duration(5.0)).transform
        pose = Pose()
        pose.position.x, pose.position.y, pose.position.z = t.translation.x, t.translation.y, t.translation.z
        pose.orientation = t.rotation
        return pose

    def move(self, program, target=None):
        """Publish a program; wait until tool0 is at target (position and orientation to 3 decimals) or
        has stopped for 2 s (a refused move never gets there)."""
        self.pub.publish(program)
        time.sleep(4)
        last, last_change = None, time.time()
        while time.time() - last_change < 2.0 and not rospy.is_shutdown():
            now = values(self.get_pose())
            if target is not None and at(now, values(target)):
                return True
            if last is None or not at(now, last, 1e-4):
                last, last_change = now, time.time()
            time.sleep(0.05)
        return target is None

    def ask(self, pose):
        self.calls += 1
        errors = self.ur.check_errors(pose)
        time.sleep(4)
        if errors.ball_caught:
            raise Caught(pose)
        return errors

    def search(self, pose, score, candidate, steps):
        """Coordinate search over the six directions (+-x, +-y, +-z): keep the first candidate that lowers
        the score, trying the last successful direction first; at no improvement, halve the step."""
        best, first = score(self.ask(pose)), 0
        for step in steps:
            improved = True
            while improved and self.calls < MAX_CALLS:
                improved = False
                for k in [(first + i) % 6 for i in range(6)]:
                    target = candidate(pose, step, k)
                    value = score(self.ask(target)) if target is not None else best
                    if value < best:
                        best, pose, first, improved = value, target, k, True
                        break
        return pose, best

    def catch_one(self, tries):
        self.calls = 0
        self.move(self.ur.generate_move_j(HOME_3), self.home)
        self.home = self.get_pose()             # home 3's pose: the next home move waits for it
        pose = copy.deepcopy(self.home)
        for axis, d in zip("xyz", START_OFFSETS[tries % len(START_OFFSETS)]):
            setattr(pose.position, axis, getattr(pose.position, axis) + d)
        pose, distance = self.search(pose, lambda e: e.ee_trans_error, shifted, POS_STEPS)
        print("POSITION:\tDistance Error:", round(distance, 4), "after", self.calls, "ball_traj calls")
        if distance >= 0.05:
            return
        self.move(self.ur.generate_move_j(pose, pose_msg=True), pose)
        self.search(pose, lambda e: e.ee_rot_error, rotated, ROT_STEPS)


def values(pose):
    p, o = pose.position, pose.orientation
    return [p.x, p.y, p.z, o.x, o.y, o.z, o.w]


def at(a, b, tol=1e-3):
    """Equal within tol (the quaternions up to sign: q and -q are one rotation)."""
    def close(u, v):
        return all(abs(x - y) < tol for x, y in zip(u, v))
    return close(a[:3], b[:3]) and (close(a[3:], b[3:]) or close(a[3:], [-x for x in b[3:]]))


def shifted(pose, step, k):
    """pose moved step along base axis k // 2, its sign by k % 2 (None if out of reach)."""
    target = copy.deepcopy(pose)
    axis = "xyz"[k // 2]
    setattr(target.position, axis, getattr(target.position, axis) + (-1) ** k * step)
    p = target.position
    if math.sqrt(p.x ** 2 + p.y ** 2 + (p.z - SHOULDER_Z) ** 2) < REACH and p.z > 0.05:
        return target
    return None


def rotated(pose, step, k):
    """pose turned step rad about tool0's own axis k // 2 (x, y, z), its sign by k % 2."""
    o = pose.orientation
    axis = [0, 0, 0]
    axis[k // 2] = 1
    q = quaternion_multiply([o.x, o.y, o.z, o.w], quaternion_about_axis((-1) ** k * step, axis))
    target = copy.deepcopy(pose)
    target.orientation.x, target.orientation.y, target.orientation.z, target.orientation.w = q
    return target


def main():
    rospy.init_node("slow_catcher")
    catcher, caught, start = Catcher(), 0, time.time()
    while not rospy.is_shutdown():
        tries = 0
        try:
            while True:
                catcher.catch_one(tries)
                tries += 1
                print("NOT CAUGHT: starting again from home")
        except Caught as catch:
            catcher.move(catcher.ur.generate_move_j(catch.args[0], pose_msg=True), catch.args[0])
            caught += 1
            print("THE BALL HAS BEEN CAUGHT", caught, "at", round(time.time() - start, 1), "s,",
                  catcher.calls, "ball_traj calls", flush=True)


if __name__ == "__main__":
    try:
        main()
    except (rospy.ROSException, rospy.ServiceException):
        if not rospy.is_shutdown():
            raise
        # stopped from outside (SIGINT, SIGTERM) in a wait or a ball_traj call: end quietly
