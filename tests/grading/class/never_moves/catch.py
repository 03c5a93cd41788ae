"""never_moves: joins the graph and waits -> hung (never commanded the arm)."""
import rospy

rospy.init_node("never_moves")
rospy.spin()
