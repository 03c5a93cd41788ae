#!/usr/bin/env python3
"""A course-style program that meets a protective stop and recovers through the UR driver's dashboard, as
one must on the lab's UR10 (docs/driver.md, "Protective stops").

It speaks only what the driver offers (URScript on script_command, robot_program_running, safety_mode, the
dashboard services), so it runs unchanged against URSim or a real robot behind the driver. Here:

    roslaunch ur10_catch coursework.launch robot:=real real_time:=true
    python3 examples/protective_stop_recovery.py

1. It sends a movej that drives the wrist into the floor: the robot stops at the contact, safety_mode
   becomes PROTECTIVE_STOP and the program it ran is stopped.
2. It waits (a UR refuses an unlock in the first 5 s after the stop), calls unlock_protective_stop until it
   is accepted, then play so that the External Control program runs again.
3. It sends a safe movej and waits for the dashboard's program_running to say the script has ended.

Exit status 0 when the robot moved again after the stop, 1 otherwise.
"""

import sys
import time

import rospy
from std_msgs.msg import Bool, String
from std_srvs.srv import Trigger
from ur_dashboard_msgs.msg import SafetyMode
from ur_dashboard_msgs.srv import GetSafetyMode, IsProgramRunning

DRIVER = "/ur_hardware_interface"
INTO_THE_FLOOR = "movej([0.0, 0.6, 0.0, 0.0, 0.0, 0.0], a=1.0, v=0.5)"
HOME = "movej([-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0], a=1.0, v=0.5)"


def service(name, kind):
    rospy.wait_for_service(name, timeout=30)
    return rospy.ServiceProxy(name, kind)


def wait_for(predicate, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end and not rospy.is_shutdown():
        if predicate():
            return
        rospy.sleep(0.1)
    raise RuntimeError(f"timed out waiting for {what}")


def main():
    rospy.init_node("protective_stop_recovery", anonymous=True)
    script = rospy.Publisher(f"{DRIVER}/script_command", String, queue_size=1)
    safety = service(f"{DRIVER}/dashboard/get_safety_mode", GetSafetyMode)
    running = service(f"{DRIVER}/dashboard/program_running", IsProgramRunning)
    unlock = service(f"{DRIVER}/dashboard/unlock_protective_stop", Trigger)
    play = service(f"{DRIVER}/dashboard/play", Trigger)
    wait_for(lambda: script.get_num_connections() > 0, 10, "the driver's script_command")

    script.publish(String(INTO_THE_FLOOR))
    wait_for(lambda: safety().safety_mode.mode == SafetyMode.PROTECTIVE_STOP, 20, "the protective stop")
    print("PROTECTIVE STOP:", safety().answer)

    while True:                         # a UR accepts the unlock only 5 s after the stop
        answer = unlock()
        print("unlock_protective_stop:", answer.message)
        if answer.success:
            break
        rospy.sleep(1.0)
    print("play:", play().message)
    wait_for(lambda: rospy.wait_for_message(f"{DRIVER}/robot_program_running", Bool, timeout=5).data, 10,
             "the External Control program")

    script.publish(String(HOME))
    wait_for(lambda: running().program_running, 10, "the script to start")
    wait_for(lambda: not running().program_running, 60, "the script to end")
    moved_again = safety().safety_mode.mode == SafetyMode.NORMAL
    print("moved again after the stop" if moved_again else "still stopped")
    return 0 if moved_again else 1


if __name__ == "__main__":
    sys.exit(main())
