"""flood: publishes a valid movej program in a tight loop for ever -> timed_out (it keeps commanding); the
simulation beside it replaces each running program with the next and keeps serving."""
import rospy
from control_lib import UR_Controller
from std_msgs.msg import String

rospy.init_node("flood")
ur = UR_Controller()
pub = rospy.Publisher("/ur_hardware_interface/script_command", String, queue_size=10)
program = ur.generate_move_j([1.5708, -1.5708, -2.61799, -0.802851, 4.71239, -0.031])
while not rospy.is_shutdown():
    pub.publish(program)
