"""syntax: a syntax error -> crashed (SyntaxError)."""
import rospy

def main(:
    rospy.init_node("syntax")
