"""The UR dashboard server's text protocol over a RobotState: one command line in, one answer line out.

The driver's dashboard services send such a line (``power on``, ``play``, ``robotmode`` ...) and judge the
answer by its text (the ROS adapter, ros/dashboard_node.py, does the same), so a program that speaks to the
dashboard directly (``raw_request``) and one that calls the services see the same robot. The answers are
the ones the driver expects from a CB3's dashboard server; a command that cannot run now answers as the
server does, with the reason after ``Failed to execute:``. What is chosen where UR's documentation is
silent is said beside each command.

``stop_program`` is called when a command stops the program that runs (``stop``, ``power off``, a
protective stop's ``unlock`` does not), so the URScript runner can cancel a script; ``pause`` and ``play``
of a script likewise go through ``pause_program`` / ``resume_program``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from ..game.robot_state import UNLOCK_WAIT_S, ProgramState, RobotMode, RobotState, SafetyMode

PROGRAMS = ("/programs/external_control.urp",)     # the programs this controller's disk holds


def _nothing() -> None:
    return None


@dataclass
class Dashboard:
    """The dashboard server of one controller: ``answer(line)`` runs a command on ``robot``; the protective
    stop's unlock wait is measured on the robot's clock. ``log`` collects the ``addToLog`` lines."""

    robot: RobotState
    stop_program: Callable[[], None] = _nothing
    pause_program: Callable[[], None] = _nothing
    resume_program: Callable[[], None] = _nothing
    log: list = field(default_factory=list)
    connected: bool = True

    def answer(self, line: str) -> str:
        """The server's answer to one command line (a trailing newline is not needed)."""
        text = line.strip()
        if not self.connected:
            return "Disconnected"
        for command, handler in self._commands():
            if text == command:
                return handler("")
            if command.endswith(" ") and text.startswith(command):
                return handler(text[len(command):].strip())
        return f"could not understand: '{text}'"

    def connect(self) -> bool:
        """The driver's ``connect``: a connection after ``quit``; none to a controller that was shut down."""
        self.connected = self.robot.robot_mode is not RobotMode.NO_CONTROLLER
        return self.connected

    def _commands(self) -> tuple:
        """(command, handler) in the order they are matched; a command ending in a space takes an argument."""
        return (
            ("power on", self._power_on), ("power off", self._power_off), ("brake release", self._brake_release),
            ("unlock protective stop", self._unlock), ("close safety popup", lambda _: "closing safety popup"),
            ("close popup", lambda _: "closing popup"), ("restart safety", self._restart_safety),
            ("play", self._play), ("pause", self._pause), ("stop", self._stop),
            ("running", lambda _: f"Program running: {str(self.robot.playing).lower()}"),
            ("programState", self._program_state), ("robotmode", lambda _: f"Robotmode: {self.robot.robot_mode.name}"),
            ("safetymode", lambda _: f"Safetymode: {self.robot.safety_mode.name}"),
            ("get loaded program", self._loaded), ("load installation ", lambda name: f"Loading installation: {name}"),
            ("load ", self._load), ("popup ", lambda _: "showing popup"), ("addToLog ", self._add_to_log),
            ("addToLog", self._add_to_log), ("is in remote control", lambda _: "true"),
            ("isProgramSaved", lambda _: f"true {self.robot.loaded_program.rsplit('/', 1)[-1]}"),
            ("quit", self._quit), ("shutdown", self._shutdown),
        )

    def _power_on(self, _argument: str) -> str:
        # POWER_OFF -> IDLE (powered, brakes held), as a UR goes through POWER_ON to IDLE; else nothing to do.
        if self.robot.robot_mode is RobotMode.POWER_OFF:
            self.robot.robot_mode = RobotMode.IDLE
        return "Powering on"

    def _power_off(self, _argument: str) -> str:
        self._stop_running()
        self.robot.robot_mode = RobotMode.POWER_OFF
        return "Powering off"

    def _brake_release(self, _argument: str) -> str:
        # Powered off, the robot is powered on on the fly (the driver's doc); then its brakes are released.
        if self.robot.safety_mode is not SafetyMode.NORMAL:
            return f"Failed to execute: brake release (safety mode {self.robot.safety_mode.name})"
        self.robot.robot_mode = RobotMode.RUNNING
        return "Brake releasing"

    def _unlock(self, _argument: str) -> str:
        # As on a UR: not before UNLOCK_WAIT_S after the stop; not in a protective stop, nothing to do.
        robot = self.robot
        if robot.safety_mode is SafetyMode.PROTECTIVE_STOP:
            if robot.clock() - robot.stopped_at_s < UNLOCK_WAIT_S:
                return (f"Cannot unlock protective stop until {UNLOCK_WAIT_S:g}s after occurrence. Always "
                        "inspect cause of protective stop before unlocking")
            robot.safety_mode, robot.stop_reason = SafetyMode.NORMAL, ""
        return "Protective stop releasing"

    def _restart_safety(self, _argument: str) -> str:
        # After a safety restart a UR is powered off (the driver's doc).
        self._stop_running()
        self.robot.safety_mode, self.robot.stop_reason = SafetyMode.NORMAL, ""
        self.robot.robot_mode = RobotMode.POWER_OFF
        return "Restarting safety"

    def _play(self, _argument: str) -> str:
        robot = self.robot
        if robot.robot_mode is not RobotMode.RUNNING or robot.safety_mode is not SafetyMode.NORMAL:
            return "Failed to execute: play"
        if robot.program_state is ProgramState.PAUSED:     # a paused program (a script too) resumes
            robot.program_state = ProgramState.PLAYING
            self.resume_program()
        elif robot.program_state is ProgramState.STOPPED:  # the loaded program starts from its beginning
            robot.play_loaded()
        return "Starting program"

    def _pause(self, _argument: str) -> str:
        if self.robot.program_state is not ProgramState.PLAYING:
            return "Failed to execute: pause"
        self.robot.program_state = ProgramState.PAUSED
        self.pause_program()
        return "Pausing program"

    def _stop(self, _argument: str) -> str:
        if self.robot.program_state is ProgramState.STOPPED:
            return "Failed to execute: stop"
        self._stop_running()
        return "Stopped"

    def _stop_running(self) -> None:
        if self.robot.program_state is not ProgramState.STOPPED:
            self.robot.program_state = ProgramState.STOPPED
            self.stop_program()

    def _program_state(self, _argument: str) -> str:
        name = self.robot.program.rsplit("/", 1)[-1] if self.robot.program else "<unnamed>"
        return f"{self.robot.program_state.value} {name}"

    def _loaded(self, _argument: str) -> str:
        return f"Loaded program: {self.robot.loaded_program}" if self.robot.loaded_program else "No program loaded"

    def _load(self, name: str) -> str:
        if name not in PROGRAMS:
            return f"File not found: {name}"
        self._stop_running()
        self.robot.loaded_program = self.robot.program = name
        return f"Loading program: {name}"

    def _add_to_log(self, message: str) -> str:
        if not message:
            return "No log message to add"
        self.log.append(message)
        return "Added log message"

    def _quit(self, _argument: str) -> str:
        # The connection closes; the driver's ``connect`` opens it again.
        self.connected = False
        return "Disconnected"

    def _shutdown(self, _argument: str) -> str:
        # The controller goes away for good: no command works after it, no move runs.
        self._stop_running()
        self.robot.robot_mode = RobotMode.NO_CONTROLLER
        self.connected = False
        return "Shutting down"


__all__ = ["PROGRAMS", "Dashboard"]
