cmake_minimum_required(VERSION 3.0.2)
project(ur10_catch)

# Debian's ROS 1 ships genmsg (no message_generation wrapper), so services are generated with it directly.
find_package(catkin REQUIRED COMPONENTS genmsg std_msgs geometry_msgs)

catkin_python_setup()

add_service_files(FILES MovePose.srv MoveJoints.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)

catkin_install_python(PROGRAMS scripts/throw_sim.py scripts/catch_controller.py
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch urdf srv DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
