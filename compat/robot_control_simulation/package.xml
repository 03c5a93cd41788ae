<?xml version="1.0"?>
<package format="3">
  <name>robot_control_simulation</name>
  <version>0.1.0</version>
  <description>
    The course's service definition (srv/ball_traj.srv), so that a controller written for the PDE-3433
    coursework imports `from robot_control_simulation.srv import ball_traj` unchanged (ur10_catch's
    throw_sim serves it), and the course's helper library `control_lib` (UR_Controller), ur10_catch's own.
  </description>
  <maintainer email="ur10-catch@example.org">ur10_catch developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>genmsg</build_depend>
  <build_depend>geometry_msgs</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
</package>
