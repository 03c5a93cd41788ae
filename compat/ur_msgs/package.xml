<?xml version="1.0"?>
<package format="3">
  <name>ur_msgs</name>
  <version>0.1.0</version>
  <description>
    ur10_catch's copy of the ur_msgs service types the UR driver serves and ur10_catch's simulation serves too
    (SetSpeedSliderFraction, SetPayload, SetIO), field for field; used only where ROS-Industrial's own
    ur_msgs is not installed.
  </description>
  <maintainer email="ur10-catch@example.org">ur10_catch developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>genmsg</build_depend>
  <build_depend>geometry_msgs</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
</package>
