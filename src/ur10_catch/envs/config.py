"""The Gymnasium environment's settings, with their defaults (units in the names), validated on construction."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..config import EPISODE_MOVES, NoiseConfig
from ..exceptions import ConfigError
from ..game.profiles import DEFAULT_PROFILE, PROFILES
from ..robot.motion_rules import MOTION_RULES, PROFILE_RULES
from ..strategies.learned.steps import ScaledStep

CONTROLS = ("tool", "joints", "scaled")
REWARD_TYPES = ("sparse", "dense", "progress")
OBSERVATIONS = ("state", "history")
DEFAULT_BUDGET = EPISODE_MOVES   # moves (steps) before truncation: the report's restart point


def _positive(name: str, value) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ConfigError(f"{name} must be a finite number above 0, got {value!r}")


@dataclass(frozen=True)
class ActionScale:
    """What an action of 1 means: tool0 moves ``tool_step_m`` (m) along a base axis or turns
    ``tool_turn_rad`` (rad) about its own axis; a joint turns ``joint_step_rad`` (rad); under control
    ``scaled``, ``scaled`` says (steps in proportion to the readings, the learned strategy's action)."""

    tool_step_m: float = 0.05
    tool_turn_rad: float = 0.15
    joint_step_rad: float = 0.1
    scaled: ScaledStep = field(default_factory=ScaledStep)

    def __post_init__(self):
        for name in ("tool_step_m", "tool_turn_rad", "joint_step_rad"):
            _positive(name, getattr(self, name))


@dataclass(frozen=True)
class RewardConfig:
    """sparse: -1 a move, 0 on the catch; dense: -(distance / distance_scale_m + angle / angle_scale_deg),
    0 on the catch; progress: the move's gain in the potential -(log(distance / the catch threshold) +
    log(angle / its threshold)), each log held at 0 or above, less ``move_cost``, plus ``catch_bonus`` on the
    catch. A refused move costs ``refusal_penalty`` more on each."""

    refusal_penalty: float = 1.0
    distance_scale_m: float = 0.5
    angle_scale_deg: float = 90.0
    move_cost: float = 0.1
    catch_bonus: float = 2.0

    def __post_init__(self):
        if not (math.isfinite(self.refusal_penalty) and self.refusal_penalty >= 0):
            raise ConfigError(f"refusal_penalty must be finite and >= 0, got {self.refusal_penalty!r}")
        _positive("distance_scale_m", self.distance_scale_m)
        _positive("angle_scale_deg", self.angle_scale_deg)
        for name in ("move_cost", "catch_bonus"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ConfigError(f"{name} must be finite and >= 0, got {getattr(self, name)!r}")


@dataclass(frozen=True)
class EnvConfig:
    """One environment: the profile (exact | coursework), the motion rules (``robot``: the profile's, or
    real: a protective stop at a contact ends the episode), the control (tool | joints | scaled), the reward
    (sparse | dense | progress), the observation (state | history), the sensor noise (standard deviations, m
    and deg) and the state observation's clip bounds."""

    profile: str = DEFAULT_PROFILE.name
    robot: str = PROFILE_RULES
    control: str = "tool"
    reward_type: str = "sparse"
    observation: str = "state"
    distance_noise_m: float = 0.0
    angle_noise_deg: float = 0.0
    action: ActionScale = field(default_factory=ActionScale)
    reward: RewardConfig = field(default_factory=RewardConfig)
    max_distance_m: float = 5.0       # the distance reading is clipped to [0, max_distance_m]
    moves_observed_max: int = 1000    # the observation's moves counter is clipped to [0, this] (not the budget)

    def __post_init__(self):
        for name, value, choices in (("profile", self.profile, tuple(PROFILES)), ("control", self.control, CONTROLS),
                                     ("robot", self.robot, (PROFILE_RULES, *MOTION_RULES)),
                                     ("reward_type", self.reward_type, REWARD_TYPES),
                                     ("observation", self.observation, OBSERVATIONS)):
            if value not in choices:
                raise ConfigError(f"{name} must be one of {', '.join(choices)}, got {value!r}")
        NoiseConfig(self.distance_noise_m, self.angle_noise_deg)   # raises ConfigError for a bad deviation
        _positive("max_distance_m", self.max_distance_m)
        if not (isinstance(self.moves_observed_max, int) and self.moves_observed_max > 0):
            raise ConfigError(f"moves_observed_max must be an integer above 0, got {self.moves_observed_max!r}")

    @property
    def noise(self) -> NoiseConfig:
        """The world's sensor noise from the two standard deviations."""
        return NoiseConfig(distance_m=self.distance_noise_m, angle_deg=self.angle_noise_deg)
