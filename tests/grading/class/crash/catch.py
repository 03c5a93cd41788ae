"""crash: two moves the course's way, then a division by zero -> crashed (ZeroDivisionError)."""
import time

import rospy
from control_lib import UR_Controller
from std_msgs.msg import String

rospy.init_node("crash")
ur = UR_Controller()
pub = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
time.sleep(1)
pub.publish(ur.generate_move_j([1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]))
time.sleep(2)
pub.publish(ur.generate_move_j([1.4708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031]))
time.sleep(2)
print("step:", 1 / 0)
