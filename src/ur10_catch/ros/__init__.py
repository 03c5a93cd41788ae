"""The rospy adapter: the only part of ur10_catch that imports rospy.

conversions (messages <-> core types), params (ROS params -> core config), sim_node (the simulation
node), arm_client (the Arm interface over ROS services and topics), controller_node (the controller),
node_threads (a node's threads, whose failure shuts the node down), publish_schedule (when the simulation
publishes; no rospy).
rospy_fixes works around a distribution's rospy bugs (Debian 11's shutdown) before any of them runs.
"""

from . import rospy_fixes

rospy_fixes.apply()
