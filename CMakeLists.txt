cmake_minimum_required(VERSION 3.0.2)
project(ur10_catch)

# Debian's ROS 1 ships genmsg (no message_generation wrapper), so messages and services are generated with it
# directly.
find_package(catkin REQUIRED COMPONENTS genmsg std_msgs geometry_msgs)

catkin_python_setup()

# The Makefile passes the virtual environment holding pybullet and lark; sourcing devel/ or install/setup.bash
# then makes it visible to every node (see env-hooks/). A workspace set up by rosdep needs none.
set(UR10_CATCH_VENV "" CACHE PATH "virtual environment made from /usr/bin/python3 --system-site-packages")
if(UR10_CATCH_VENV)
  execute_process(COMMAND ${UR10_CATCH_VENV}/bin/python -c "import site; print(site.getsitepackages()[0])"
                  OUTPUT_VARIABLE UR10_CATCH_VENV_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  catkin_add_env_hooks(50.ur10_catch_venv SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)
endif()

add_message_files(FILES Feedback.msg)
add_service_files(FILES MovePose.srv MoveJoints.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)

# LD_PRELOAD shim that keeps roscpp nodes (robot_state_publisher) on loopback: see native/loopback_bind.c.
add_library(ur10_catch_loopback SHARED native/loopback_bind.c)
target_link_libraries(ur10_catch_loopback ${CMAKE_DL_LIBS})
# LD_PRELOAD shim that keeps timed waits on libfaketime's dilated clock (the grader): native/faketime_waits.c.
add_library(ur10_catch_faketime_waits SHARED native/faketime_waits.c)
target_link_libraries(ur10_catch_faketime_waits ${CMAKE_DL_LIBS})
install(TARGETS ur10_catch_loopback ur10_catch_faketime_waits LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

catkin_install_python(PROGRAMS scripts/throw_sim.py scripts/catch_controller.py
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch msg srv rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# urdf/ur10.urdf links to the Python package's copy (package data, which bullet.py loads): install the file.
install(FILES src/ur10_catch/data/ur10.urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/urdf)
