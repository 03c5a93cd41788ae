"""sleeps_forever: one move, then sleeps for ever -> hung (no command, never a catch)."""
import time

import rospy
from control_lib import UR_Controller
from std_msgs.msg import String

rospy.init_node("sleeps_forever")
ur = UR_Controller()
pub = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
time.sleep(1)
pub.publish(ur.generate_move_j([1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]))
time.sleep(10**6)
