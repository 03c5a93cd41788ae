cmake_minimum_required(VERSION 3.0.2)
project(ur_dashboard_msgs)

# The UR driver's dashboard message and service types, field for field (so their md5 sums are the driver's),
# for machines without the driver's own package; where that is installed, make setup builds it instead of
# this copy (ur10_catch's docs/driver.md, "Message types").
find_package(catkin REQUIRED COMPONENTS genmsg)
add_message_files(FILES ProgramState.msg RobotMode.msg SafetyMode.msg)
add_service_files(FILES AddToLog.srv GetLoadedProgram.srv GetProgramState.srv GetRobotMode.srv GetSafetyMode.srv
  IsInRemoteControl.srv IsProgramRunning.srv IsProgramSaved.srv Load.srv Popup.srv RawRequest.srv)
generate_messages()
catkin_package(CATKIN_DEPENDS message_runtime)
