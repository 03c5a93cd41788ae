<?xml version="1.0"?>
<package format="3">
  <name>ur10_catch</name>
  <version>0.1.0</version>
  <description>
    A simulated UR10 (PyBullet) that catches an unseen thrown object from two numbers alone:
    the distance and angular errors to its hidden parabolic trajectory.
  </description>
  <maintainer email="ur10-catch@example.org">ur10_catch developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>genmsg</build_depend>
  <build_depend>std_msgs</build_depend>
  <build_depend>geometry_msgs</build_depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>python3-yaml</exec_depend>   <!-- the strategy options (YAML or JSON) -->

  <test_depend>rostest</test_depend>
  <test_depend>rosgraph_msgs</test_depend>   <!-- tests/ros_sim_checks.py reads /rosout -->
</package>
