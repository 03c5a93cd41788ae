"""The UR driver's view of the robot, served by the simulation node under the driver's names and types.

In the driver's namespace ``/ur_hardware_interface`` (docs/driver.md has the table, row by row):

- topics (latched, sent when they change): ``robot_program_running`` (std_msgs/Bool: the External Control
  program runs), ``robot_mode`` (ur_dashboard_msgs/RobotMode), ``safety_mode`` (ur_dashboard_msgs/SafetyMode);
  and ``/speed_scaling_factor`` (std_msgs/Float64: the speed slider's fraction);
- ``dashboard/*``: each service sends its command line to the dashboard server (course.dashboard) and
  judges the answer as the driver does, by its text;
- ``set_speed_slider`` (ur_msgs/SetSpeedSliderFraction), ``resend_robot_program``, ``hand_back_control``,
  ``zero_ftsensor`` (std_srvs/Trigger), ``set_payload`` (ur_msgs/SetPayload), ``set_io`` (ur_msgs/SetIO).

Every handler changes the robot under the node's lock, as the moves do.
"""

from __future__ import annotations

import math
import re
import threading
from collections.abc import Callable

import rospy
import ur_dashboard_msgs.msg as dashboard_msg
import ur_dashboard_msgs.srv as dashboard_srv
import ur_msgs.srv as ur_srv
from std_msgs.msg import Bool, Float64
from std_srvs.srv import Trigger, TriggerResponse

from ..course.dashboard import Dashboard
from ..course.script_runner import ProgramRunner
from ..exceptions import ConfigError
from ..game.robot_state import ProgramState, RobotMode, RobotState, SafetyMode

NAMESPACE = "/ur_hardware_interface"
# (service, command line, the answer the driver takes for success): its std_srvs/Trigger dashboard services.
TRIGGERS = (("brake_release", "brake release", "Brake releasing"), ("close_popup", "close popup", "closing popup"),
            ("close_safety_popup", "close safety popup", "closing safety popup"),
            ("pause", "pause", "Pausing program"), ("play", "play", "Starting program"),
            ("power_off", "power off", "Powering off"), ("power_on", "power on", "Powering on"),
            ("restart_safety", "restart safety", "Restarting safety"), ("shutdown", "shutdown", "Shutting down"),
            ("stop", "stop", "Stopped"),
            ("unlock_protective_stop", "unlock protective stop", "Protective stop releasing"))


def _set(**fields):
    """A response filler: each field from the answer's match (a callable of it) or as given."""
    def fill(response, match):
        for name, value in fields.items():
            setattr(response, name, value(match) if callable(value) else value)
    return fill


# (service, type, command line of the request, the answer the driver accepts, the fields it fills from it):
# the driver's other dashboard services, judged as it judges them.
QUERIES = (
    ("program_running", dashboard_srv.IsProgramRunning, lambda _: "running", r"Program running: (true|false)",
     _set(program_running=lambda m: m[1] == "true")),
    ("program_state", dashboard_srv.GetProgramState, lambda _: "programState", r"(STOPPED|PLAYING|PAUSED) (.+)",
     _set(state=lambda m: dashboard_msg.ProgramState(m[1]), program_name=lambda m: m[2])),
    ("get_robot_mode", dashboard_srv.GetRobotMode, lambda _: "robotmode", r"Robotmode: (.+)",
     _set(robot_mode=lambda m: dashboard_msg.RobotMode(int(RobotMode[m[1]]) if m[1] in RobotMode.__members__
                                                       else 0))),
    ("get_safety_mode", dashboard_srv.GetSafetyMode, lambda _: "safetymode", r"Safetymode: (.+)",
     _set(safety_mode=lambda m: dashboard_msg.SafetyMode(int(SafetyMode[m[1]]) if m[1] in SafetyMode.__members__
                                                         else 0))),
    ("get_loaded_program", dashboard_srv.GetLoadedProgram, lambda _: "get loaded program", r"Loaded program: (.+)",
     _set(program_name=lambda m: m[1])),
    ("load_program", dashboard_srv.Load, lambda r: f"load {r.filename}", r"Loading program: .+", _set()),
    ("load_installation", dashboard_srv.Load, lambda r: f"load installation {r.filename}", r"Loading installation: .+",
     _set()),
    ("popup", dashboard_srv.Popup, lambda r: f"popup {r.message}", r"showing popup", _set()),
    ("add_to_log", dashboard_srv.AddToLog, lambda r: f"addToLog {r.message}",
     r"(Added log message|No log message to add)", _set()),
    ("program_saved", dashboard_srv.IsProgramSaved, lambda _: "isProgramSaved", r"(true|false) ([^\s]+)",
     _set(program_saved=lambda m: m[1] == "true", program_name=lambda m: m[2])),
    ("is_in_remote_control", dashboard_srv.IsInRemoteControl, lambda _: "is in remote control", r"(true|false)",
     _set(in_remote_control=lambda m: m[1] == "true")),
    ("raw_request", dashboard_srv.RawRequest, lambda r: r.query, r".*", _set()),
)
PAYLOAD_MAX_KG = 10.0         # the UR10's rated payload
IO_PINS = range(0, 18)        # standard 0-7, configurable 8-15, tool 16-17
IO = ur_srv.SetIORequest
IO_FUNCTIONS = (IO.FUN_SET_DIGITAL_OUT, IO.FUN_SET_FLAG, IO.FUN_SET_ANALOG_OUT, IO.FUN_SET_TOOL_VOLTAGE)


class DriverInterface:
    """The driver's topics and services over a World's RobotState, its dashboard and the URScript runner."""

    def __init__(self, robot: RobotState, lock: threading.Lock, scripts: ProgramRunner,
                 changed: Callable[[], None]):
        """``lock``: the node's (held while the robot changes); ``changed()``: called after a change, lock held,
        so the node republishes its state."""
        self.robot, self._lock, self._scripts, self._changed = robot, lock, scripts, changed
        self.dashboard = Dashboard(robot, stop_program=scripts.cancel, pause_program=scripts.pause,
                                   resume_program=scripts.resume)
        self.payload_kg = 0.0
        self.io: dict = {}           # (fun, pin) -> state last set
        self._sent: dict = {}

        def latched(topic, kind):
            return rospy.Publisher(topic, kind, queue_size=1, latch=True)
        self._pubs = {"running": latched(f"{NAMESPACE}/robot_program_running", Bool),
                      "robot_mode": latched(f"{NAMESPACE}/robot_mode", dashboard_msg.RobotMode),
                      "safety_mode": latched(f"{NAMESPACE}/safety_mode", dashboard_msg.SafetyMode),
                      "speed": latched("/speed_scaling_factor", Float64)}
        self._advertise()
        self.publish()

    def _advertise(self) -> None:
        dashboard = f"{NAMESPACE}/dashboard"
        for name, command, expected in TRIGGERS:
            rospy.Service(f"{dashboard}/{name}", Trigger, self._trigger(command, expected))
        for name, kind, command, accepted, fill in QUERIES:
            rospy.Service(f"{dashboard}/{name}", kind, self._query(kind, command, accepted, fill))
        rospy.Service(f"{dashboard}/connect", Trigger, self._connect)
        rospy.Service(f"{dashboard}/quit", Trigger, self._quit)
        rospy.Service(f"{NAMESPACE}/set_speed_slider", ur_srv.SetSpeedSliderFraction, self._speed_slider)
        rospy.Service(f"{NAMESPACE}/resend_robot_program", Trigger, self._resend)
        rospy.Service(f"{NAMESPACE}/hand_back_control", Trigger, self._hand_back)
        rospy.Service(f"{NAMESPACE}/zero_ftsensor", Trigger, self._zero_ftsensor)
        rospy.Service(f"{NAMESPACE}/set_payload", ur_srv.SetPayload, self._set_payload)
        rospy.Service(f"{NAMESPACE}/set_io", ur_srv.SetIO, self._set_io)

    def publish(self) -> None:
        """Each topic whose value changed since it was last sent (the node calls this on every round)."""
        r = self.robot
        values = (("running", r.external_control_running, lambda: Bool(r.external_control_running)),
                  ("robot_mode", r.robot_mode, lambda: dashboard_msg.RobotMode(int(r.robot_mode))),
                  ("safety_mode", r.safety_mode, lambda: dashboard_msg.SafetyMode(int(r.safety_mode))),
                  ("speed", r.speed_slider, lambda: Float64(r.speed_slider)))
        for key, value, message in values:
            if key not in self._sent or self._sent[key] != value:
                self._pubs[key].publish(message())
                self._sent[key] = value

    def _ask(self, line: str) -> str:
        """The dashboard server's answer to ``line``, under the node's lock; the topics follow at once."""
        with self._lock:
            answer = self.dashboard.answer(line)
            self._changed()
        self.publish()
        return answer

    def _trigger(self, command: str, expected: str):
        def handle(_request) -> TriggerResponse:
            answer = self._ask(command)
            return TriggerResponse(success=re.fullmatch(expected, answer) is not None, message=answer)
        return handle

    def _query(self, kind, command, accepted: str, fill):
        def handle(request):
            answer = self._ask(command(request))
            response = kind._response_class(answer=answer)
            match = re.fullmatch(accepted, answer)
            if hasattr(response, "success"):       # raw_request's response has no success
                response.success = match is not None
            if match is not None:
                fill(response, match)
            return response
        return handle

    def _connect(self, _request) -> TriggerResponse:
        with self._lock:
            connected = self.dashboard.connect()
        return TriggerResponse(success=connected, message="")

    def _quit(self, _request) -> TriggerResponse:
        answer = self._ask("quit")
        return TriggerResponse(success=answer == "Disconnected", message=answer)

    def _speed_slider(self, request) -> ur_srv.SetSpeedSliderFractionResponse:
        with self._lock:
            try:
                self.robot.set_speed_slider(request.speed_slider_fraction)
            except ConfigError as refusal:
                rospy.logwarn("set_speed_slider refused: %s", refusal)
                return ur_srv.SetSpeedSliderFractionResponse(success=False)
            self._changed()
        self.publish()
        return ur_srv.SetSpeedSliderFractionResponse(success=True)

    def _resend(self, _request) -> TriggerResponse:
        """Headless mode's resend: the External Control program replaces whatever runs in the primary slot
        (a sent script is cancelled), if the robot may run a program."""
        self._scripts.cancel()
        with self._lock:
            why = self.robot.refusal()
            if not why:
                self.robot.play_loaded()
            self._changed()
        self.publish()
        return TriggerResponse(success=not why, message=why or "the External Control program runs again")

    def _hand_back(self, _request) -> TriggerResponse:
        """The External Control program ends and the loaded program goes on after it: here nothing follows
        it, so the program ends (robot_program_running false)."""
        with self._lock:
            running = self.robot.external_control_running
            if running:
                self.robot.program_state = ProgramState.STOPPED
            self._changed()
        self.publish()
        return TriggerResponse(success=running, message="" if running else "the External Control program is not "
                                                                           "running")

    def _zero_ftsensor(self, _request) -> TriggerResponse:
        return TriggerResponse(success=False, message="zeroing the force-torque sensor needs an e-Series robot; "
                                                      "this is a CB3 UR10, which has none")

    def _set_payload(self, request) -> ur_srv.SetPayloadResponse:
        """Kept (no dynamics depend on it here) when the mass is 0 to PAYLOAD_MAX_KG and the centre finite."""
        cog = request.center_of_gravity
        ok = 0.0 <= request.mass <= PAYLOAD_MAX_KG and all(math.isfinite(c) for c in (cog.x, cog.y, cog.z))
        if ok:
            self.payload_kg = request.mass
        else:
            rospy.logwarn("set_payload refused: the mass must be 0 to %g kg and the centre of gravity finite, "
                          "got %r kg", PAYLOAD_MAX_KG, request.mass)
        return ur_srv.SetPayloadResponse(success=ok)

    def _set_io(self, request) -> ur_srv.SetIOResponse:
        """Kept (nothing is wired to the IO here) for a known function, a pin 0-17 and a finite state."""
        ok = (request.fun in IO_FUNCTIONS and math.isfinite(request.state)
              and (request.fun == IO.FUN_SET_TOOL_VOLTAGE or request.pin in IO_PINS))
        if ok:
            self.io[(request.fun, request.pin)] = request.state
        return ur_srv.SetIOResponse(success=ok)


__all__ = ["NAMESPACE", "DriverInterface"]
