cmake_minimum_required(VERSION 3.0.2)
project(robot_control_simulation)

# The course's ball_traj service type (ur10_catch serves it) and its helper library control_lib (ours, on the
# Python path of the devel and install spaces); see ur10_catch's docs/course.md, "Coming from the course".
find_package(catkin REQUIRED COMPONENTS genmsg geometry_msgs)
catkin_python_setup()
add_service_files(FILES ball_traj.srv)
generate_messages(DEPENDENCIES geometry_msgs)
catkin_package(CATKIN_DEPENDS message_runtime geometry_msgs)

# The course's procedure: `roslaunch robot_control_simulation ur_robot_drivers.launch`, then
# `rosrun robot_control_simulation ball_traj` (both start ur10_catch's stand-in).
catkin_install_python(PROGRAMS scripts/ball_traj DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
