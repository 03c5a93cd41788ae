<?xml version="1.0"?>
<package format="3">
  <name>ur_dashboard_msgs</name>
  <version>0.1.0</version>
  <description>
    ur10_catch's copy of the UR driver's dashboard types (RobotMode, SafetyMode, ProgramState and the dashboard
    services), field for field, so that a program built against the driver's package talks to ur10_catch's
    simulation; used only where the driver's own package is not installed.
  </description>
  <maintainer email="ur10-catch@example.org">ur10_catch developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>genmsg</build_depend>
  <exec_depend>message_runtime</exec_depend>
</package>
