"""Motion rules: which planned paths the arm executes, part of a profile (``Profile.motion``).

Every way to move (the services, URScript, the bench's in-process arm) ends in World's move calls, which
plan a path in the rules' joint limits and then hand the path's hazards to ``judge``:

- ``StrictMotion`` (profile ``exact``): this package's checks. ur_description's limits (+-2 pi, the elbow
  +-pi) and any collision on the path (the floor, the arm's own links) refuse the move.
- ``UrsimMotion`` (profile ``coursework``): URSim as the course ran it (a CB3 UR10). URSim has no floor, does
  not stop a path through the arm's own links and allows +-2 pi on every joint, the elbow too (ur_description's
  +-pi elbow is a planning convention), so such paths are executed; each is a hazard a real UR10 would have
  met, warned and counted by the world (``World.would_have_hit``). What URSim itself refuses stays refused: no
  IK solution, its own +-2 pi joint limits.
- ``RealMotion`` (``robot:=real``, any profile): a real UR10's. URSim's limits, but the first hazard on the
  path is a protective stop there (``ProtectiveStop``): the arm stops before the contact, the robot's safety
  mode is PROTECTIVE_STOP and no move runs until it is unlocked (game.robot_state).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, replace
from typing import ClassVar

from ..exceptions import MoveRefused, ProtectiveStop
from .kinematics import Ur10Model

HAZARD_KINDS = ("floor", "self", "elbow")   # through the floor, through the arm's own links, elbow beyond +-pi


@dataclass(frozen=True)
class Hazard:
    """Something on a planned path that a real UR10 would hit or stop at: its kind (HAZARD_KINDS), a
    sentence saying where (the refusal's reason, or the warning's) and the path sample it is first met at."""

    kind: str
    text: str
    index: int = 0


@dataclass(frozen=True)
class MotionRules(ABC):
    """Which joint limits moves are planned in, and which hazards refuse a move."""

    name: ClassVar[str] = "rules"

    @abstractmethod
    def joint_model(self, model: Ur10Model) -> Ur10Model:
        """``model`` with the joint position limits (rad) moves are planned, solved and refused in."""

    @abstractmethod
    def judge(self, hazards: list) -> tuple:
        """The hazards (Hazard, in path order) the move is executed with, each to be warned and counted;
        raises MoveRefused for a hazard these rules refuse, ProtectiveStop for one they stop the arm at."""


@dataclass(frozen=True)
class StrictMotion(MotionRules):
    """This package's checks: ur_description's joint limits; any collision on the path refuses the move."""

    name: ClassVar[str] = "strict"

    def joint_model(self, model: Ur10Model) -> Ur10Model:
        return model

    def judge(self, hazards: list) -> tuple:
        if hazards:
            raise MoveRefused(hazards[0].text)
        return ()


@dataclass(frozen=True)
class UrsimMotion(MotionRules):
    """URSim's: +-``joint_limit_rad`` on every joint (the elbow too); paths through the floor or the arm's own
    links, and the elbow beyond ur_description's +-pi, are executed (a real UR10 would have hit or stopped)."""

    name: ClassVar[str] = "ursim"
    joint_limit_rad: float = 2.0 * math.pi

    def joint_model(self, model: Ur10Model) -> Ur10Model:
        n = len(model.lower)
        return replace(model, lower=(-self.joint_limit_rad,) * n, upper=(self.joint_limit_rad,) * n)

    def judge(self, hazards: list) -> tuple:
        return tuple(hazards)


@dataclass(frozen=True)
class RealMotion(UrsimMotion):
    """A real UR10's: URSim's joint limits; the first hazard met along the path (the earliest sample) stops
    the arm there, a protective stop."""

    name: ClassVar[str] = "real"

    def judge(self, hazards: list) -> tuple:
        if hazards:
            first = min(hazards, key=lambda hazard: hazard.index)
            raise ProtectiveStop(f"protective stop: {first.text}", first.index)
        return ()


STRICT = StrictMotion()
URSIM = UrsimMotion()
REAL = RealMotion()
MOTION_RULES = {rules.name: rules for rules in (STRICT, URSIM, REAL)}   # by name: robot:=real, --robot real
PROFILE_RULES = "profile"     # robot:=profile (the default): the profile's own rules


def rules_named(name: str) -> MotionRules | None:
    """The rules ``robot:=name`` asks for: None for PROFILE_RULES (the profile's), else MOTION_RULES[name];
    ValueError naming the choices for another name."""
    if name == PROFILE_RULES:
        return None
    if name not in MOTION_RULES:
        raise ValueError(f"robot must be one of {', '.join([PROFILE_RULES, *MOTION_RULES])}, got {name!r}")
    return MOTION_RULES[name]
