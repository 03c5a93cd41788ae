cmake_minimum_required(VERSION 3.0.2)
project(ur_msgs)

# The UR driver's ur_msgs service types that ur10_catch serves (the speed slider, payload, IO), field for
# field (so their md5 sums are the driver's), for machines without ROS-Industrial's own package; where that
# is installed, make setup builds it instead of this copy (ur10_catch's docs/driver.md, "Message types").
find_package(catkin REQUIRED COMPONENTS genmsg geometry_msgs)
add_service_files(FILES SetIO.srv SetPayload.srv SetSpeedSliderFraction.srv)
generate_messages(DEPENDENCIES geometry_msgs)
catkin_package(CATKIN_DEPENDS message_runtime geometry_msgs)
