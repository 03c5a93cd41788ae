"""ur10_catch: a simulated UR10 that catches an unseen thrown object from two error numbers.

The core (this package, except ``ur10_catch.ros``) is plain Python over numpy, scipy and pybullet and
never imports rospy; ``ur10_catch.ros`` adapts it to ROS 1.
"""

__version__ = "0.1.0"
