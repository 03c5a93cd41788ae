#!/usr/bin/env python3
"""A program written the course's way, with the course's helper library: ``from control_lib import
UR_Controller``, URScript on /ur_hardware_interface/script_command, tar_check to wait for each move,
check_errors (ball_traj) for the errors. Nothing from ur10_catch. For the distance-only mode (the answer 1
to `rosrun robot_control_simulation ball_traj`): home 3, then a coordinate search along base x, y, z with
halving steps until ball_traj says caught. Prints THE BALL HAS BEEN CAUGHT and exits 0; 1 if MAX_MOVES
moves did not catch it. Run by tests/course_procedure.test after the course's two lines.
"""

import copy
import sys

import rospy
from control_lib import UR_Controller
from std_msgs.msg import String

HOME_3 = [1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]
STEPS = [0.2, 0.1, 0.05, 0.02, 0.01]     # m
MAX_MOVES = 200
MOVE_WAIT_S = 3.0       # a refused move never arrives: tar_check gives up on it after this


def main():
    rospy.init_node("course_style_program")
    ur = UR_Controller()
    pub = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
    while pub.get_num_connections() == 0 and not rospy.is_shutdown():
        rospy.sleep(0.1)
    pub.publish(ur.generate_move_j(HOME_3))
    rospy.sleep(1.0)
    pose = ur.get_pose()
    best = ur.check_errors(pose)
    print("HOME:\tDistance Error:", best.ee_trans_error)
    moves = 1
    for step in STEPS:
        improved = True
        while improved and moves < MAX_MOVES:
            improved = False
            for axis in "xyz":
                for sign in (1, -1):
                    target = copy.deepcopy(pose)
                    setattr(target.position, axis, getattr(target.position, axis) + sign * step)
                    pub.publish(ur.generate_move_j(target, pose_msg=True))
                    moves += 1
                    if not ur.tar_check(target, timeout_s=MOVE_WAIT_S):
                        print("MOVE REFUSED:\tAxis:", axis, "Distance:", sign * step)
                        continue
                    errors = ur.check_errors(ur.get_pose())
                    print("MOVE:\tAxis:", axis, "Distance:", sign * step, "Distance Error:", errors.ee_trans_error)
                    if errors.ball_caught:
                        print("THE BALL HAS BEEN CAUGHT after", moves, "moves")
                        return 0
                    if errors.ee_trans_error < best.ee_trans_error:
                        best, pose, improved = errors, target, True
                        break
                    pub.publish(ur.generate_move_j(pose, pose_msg=True))   # back to the best pose
                    ur.tar_check(pose, timeout_s=MOVE_WAIT_S)
    print("NOT CAUGHT after", moves, "moves; best distance error", best.ee_trans_error)
    return 1


if __name__ == "__main__":
    sys.exit(main())
