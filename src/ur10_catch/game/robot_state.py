"""The robot controller's state as the UR dashboard server and the driver report it: the robot mode, the
safety mode, the loaded program and whether it plays, a sent script, the speed slider.

A World holds one (``World.robot``); every move asks it first (``RobotState.refusal``), so a robot that is
powered off, braked, protective-stopped or paused moves by no way at all. The numbers of RobotMode and
SafetyMode are ur_dashboard_msgs' (RobotMode.msg, SafetyMode.msg), so the ROS adapters publish them as they
are. It starts as URSim stands after the course's set-up: powered on, brakes released, the External Control
program loaded and playing, the slider at 100 %.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum, IntEnum

from ..exceptions import ConfigError, MoveRefused

EXTERNAL_CONTROL_PROGRAM = "/programs/external_control.urp"   # the loaded program the driver's set-up runs
UNLOCK_WAIT_S = 5.0     # a protective stop can be unlocked this long (s) after it happened, as on a UR


class RobotMode(IntEnum):
    """ur_dashboard_msgs/RobotMode's constants."""

    NO_CONTROLLER = -1
    DISCONNECTED = 0
    CONFIRM_SAFETY = 1
    BOOTING = 2
    POWER_OFF = 3
    POWER_ON = 4
    IDLE = 5
    BACKDRIVE = 6
    RUNNING = 7
    UPDATING_FIRMWARE = 8


class SafetyMode(IntEnum):
    """ur_dashboard_msgs/SafetyMode's constants."""

    NORMAL = 1
    REDUCED = 2
    PROTECTIVE_STOP = 3
    RECOVERY = 4
    SAFEGUARD_STOP = 5
    SYSTEM_EMERGENCY_STOP = 6
    ROBOT_EMERGENCY_STOP = 7
    VIOLATION = 8
    FAULT = 9
    VALIDATE_JOINT_ID = 10
    UNDEFINED_SAFETY_MODE = 11
    AUTOMATIC_MODE_SAFEGUARD_STOP = 12
    SYSTEM_THREE_POSITION_ENABLING_STOP = 13


class ProgramState(Enum):
    """ur_dashboard_msgs/ProgramState's states: of the program the controller runs (the loaded one, or a
    sent script that replaced it)."""

    STOPPED = "STOPPED"
    PLAYING = "PLAYING"
    PAUSED = "PAUSED"


@dataclass
class RobotState:
    """What the controller reports. ``program`` is what runs in the controller's primary slot: the loaded
    program (``loaded_program``, the External Control program by default) or a sent script's name, and
    ``program_state`` whether it plays; ``speed_slider`` (0..1] scales every motion's speed.
    ``stopped_at_s`` is when the protective stop happened, on ``clock`` (s; the ROS node gives ROS time)."""

    robot_mode: RobotMode = RobotMode.RUNNING
    safety_mode: SafetyMode = SafetyMode.NORMAL
    loaded_program: str = EXTERNAL_CONTROL_PROGRAM
    program: str = EXTERNAL_CONTROL_PROGRAM
    program_state: ProgramState = ProgramState.PLAYING
    speed_slider: float = 1.0
    stop_reason: str = ""
    stopped_at_s: float = float("-inf")
    clock: Callable[[], float] = field(default=time.monotonic, repr=False, compare=False)

    @property
    def external_control_running(self) -> bool:
        """The driver's ``robot_program_running``: the External Control program plays, so the ROS side
        commands the robot."""
        return self.program == self.loaded_program == EXTERNAL_CONTROL_PROGRAM and self.playing

    @property
    def playing(self) -> bool:
        return self.program_state is ProgramState.PLAYING

    @property
    def script_running(self) -> bool:
        """A sent script holds the primary slot and has not ended (it may be paused)."""
        return self.program != self.loaded_program and self.program_state is not ProgramState.STOPPED

    def refusal(self) -> str:
        """Why no move may run now, or "" when one may: the arm powered and released, no safety stop."""
        if self.safety_mode is SafetyMode.PROTECTIVE_STOP:
            return (f"the robot is in a protective stop ({self.stop_reason}); unlock it with the dashboard's "
                    "unlock_protective_stop")
        if self.safety_mode is not SafetyMode.NORMAL:
            return f"the robot's safety mode is {self.safety_mode.name}"
        if self.robot_mode is not RobotMode.RUNNING:
            return f"the robot is not running (robot mode {self.robot_mode.name}): power it on and release the brakes"
        return ""

    def check(self) -> None:
        """Raise MoveRefused with ``refusal()``'s reason when no move may run."""
        why = self.refusal()
        if why:
            raise MoveRefused(why)

    def protective_stop(self, reason: str) -> None:
        """What a UR controller does at a contact: safety mode PROTECTIVE_STOP, the running program stopped."""
        self.safety_mode = SafetyMode.PROTECTIVE_STOP
        self.stop_reason = reason
        self.stopped_at_s = self.clock()
        self.program_state = ProgramState.STOPPED

    def recover(self) -> None:
        """An operator's unlock and play without the unlock's wait (in-process runs, between throws): the
        safety mode NORMAL, the loaded program playing."""
        self.safety_mode, self.stop_reason = SafetyMode.NORMAL, ""
        self.play_loaded()

    def start_script(self, name: str) -> None:
        """A script sent to the primary slot replaces whatever program ran there, and plays."""
        self.program, self.program_state = name, ProgramState.PLAYING

    def end_script(self, name: str) -> None:
        """Script ``name`` ended (ran out, or was stopped): the slot is empty, STOPPED, until a play or a
        resend starts the loaded program again. A script another has replaced ends nothing."""
        if self.program == name:
            self.program_state = ProgramState.STOPPED

    def play_loaded(self) -> None:
        """The loaded program starts from its beginning (a play after a stop, or a resend)."""
        self.program, self.program_state = self.loaded_program, ProgramState.PLAYING

    def set_speed_slider(self, fraction: float) -> None:
        """The pendant's speed slider; refuses (ConfigError with the reason) what is not in (0, 1]: at 0 no
        motion would ever end."""
        if not 0.0 < fraction <= 1.0:      # NaN too
            raise ConfigError(f"the speed slider fraction must be in (0, 1], got {fraction!r}")
        self.speed_slider = float(fraction)


__all__ = ["EXTERNAL_CONTROL_PROGRAM", "UNLOCK_WAIT_S", "ProgramState", "RobotMode", "RobotState", "SafetyMode"]
