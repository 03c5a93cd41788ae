<?xml version="1.0"?>
<package format="3">
  <name>ur10_catch</name>
  <!-- The same as ur10_catch.__version__ (src/ur10_catch/__init__.py), which pip reads: tests/test_packaging.py -->
  <version>0.1.0</version>
  <description>
    A simulated UR10 (PyBullet) that catches an unseen thrown object from two numbers alone:
    the distance and angular errors to its hidden parabolic trajectory.
  </description>
  <maintainer email="ur10-catch@example.org">ur10_catch developers</maintainer>
  <license>BSD-3-Clause</license>

  <!-- Every dependency by its rosdep key (rosdistro's rosdep/base.yaml and python.yaml, or a ROS package), so
       that rosdep installs them all (README, "Install"). gymnasium (the env) and ray (the bench's backend)
       have no rosdep key: pip installs them (pyproject.toml). -->
  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>genmsg</build_depend>
  <build_depend>std_msgs</build_depend>
  <build_depend>geometry_msgs</build_depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>           <!-- ur10_catch.ros.launcher -->
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>robot_control_simulation</exec_depend>   <!-- the course's ball_traj service (compat/) -->
  <exec_depend>ur_dashboard_msgs</exec_depend>   <!-- the UR driver's types: the real package, or compat/'s copy -->
  <exec_depend>ur_msgs</exec_depend>
  <!-- What the course's programs import beside rospy: tf, tf2_ros, tf2_msgs and a Tk GUI -->
  <exec_depend>tf</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-tk</exec_depend>
  <!-- The core: the distribution's numerical stack, pybullet from pip (rosdep has no system package for it) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-pybullet-pip</exec_depend>
  <exec_depend>python3-lark-parser</exec_depend>  <!-- the URScript grammar: lark >= 1.1 -->
  <exec_depend>python3-yaml</exec_depend>         <!-- the strategy options (YAML or JSON) -->
  <exec_depend>python3-tqdm</exec_depend>         <!-- the bench's progress bar -->
  <exec_depend>python3-matplotlib</exec_depend>   <!-- the bench's plots -->
  <exec_depend>python3-pil</exec_depend>          <!-- the bench's recordings -->

  <test_depend>rostest</test_depend>
  <test_depend>rosgraph_msgs</test_depend>   <!-- tests/ros_sim_checks.py reads /rosout -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>xvfb</test_depend>            <!-- the RViz and PyBullet GUI tests' screen -->
  <test_depend>imagemagick</test_depend>     <!-- their screenshots -->
</package>
