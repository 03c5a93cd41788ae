"""``rosrun robot_control_simulation ball_traj``: the course's second line, on our stand-in.

The staff's ball_traj node asked on stdin whether to judge the distance only or the distance and the angle,
then served /ball_traj. Here the simulation (``roslaunch robot_control_simulation ur_robot_drivers.launch``)
serves /ball_traj already; this node asks the same question, sets the simulation's mode
(/throw_sim/set_distance_only) and stays up until Ctrl-C, as the staff node did. It never waits on a stdin
that is not a terminal: then the mode is ~distance_only if given, else the simulation's as launched. It
waits at most WAIT_S for the simulation, then ends with status 1 and says why.
"""

from __future__ import annotations

import sys

import rospy
from std_srvs.srv import SetBool

SERVICE = "/throw_sim/set_distance_only"
WAIT_S = 60.0
QUESTION = "Judge the distance only (1) or the distance and the angle (2)? [2] "


def ask(stdin=None, stdout=None) -> bool | None:
    """The answer from a terminal: True for distance only, False for both; None when stdin is not a
    terminal (nothing is read) or is closed. Asks again on any other answer."""
    stdin, stdout = stdin or sys.stdin, stdout or sys.stdout
    if not stdin.isatty():
        return None
    while True:
        stdout.write(QUESTION)
        stdout.flush()
        line = stdin.readline()
        if not line:
            return None
        answer = line.strip().lower()
        if answer in ("", "2", "both", "distance and angle"):
            return False
        if answer in ("1", "distance", "distance only"):
            return True
        stdout.write(f"please answer 1 or 2, not {line.strip()!r}\n")


def main() -> int:
    rospy.init_node("ball_traj")
    given = rospy.get_param("~distance_only", None)
    choice = bool(given) if given is not None else ask()
    try:
        rospy.wait_for_service(SERVICE, timeout=WAIT_S)
    except rospy.ROSException:
        rospy.logerr("ball_traj: the simulation is not running (no %s after %.0f s): start it first with "
                     "roslaunch robot_control_simulation ur_robot_drivers.launch", SERVICE, WAIT_S)
        return 1
    if choice is None:     # no terminal and no ~distance_only: the mode as launched
        choice = bool(rospy.get_param("/throw_sim/distance_only", False))
        rospy.loginfo("ball_traj: stdin is not a terminal: keeping the launched mode")
    answer = rospy.ServiceProxy(SERVICE, SetBool)(choice)
    rospy.loginfo("%s; /ball_traj is served by the simulation (Ctrl-C ends this node)", answer.message)
    rospy.spin()
    return 0
