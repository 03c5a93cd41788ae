"""ROS parameters -> core configuration, read once in the node. Defaults are the core dataclasses'.

Every value is checked for its type here (a launch arg such as ``seed:=abc`` or ``gui:=maybe`` arrives as
a string) and for its range in the dataclasses' ``__post_init__``; either raises ConfigError with one
line naming the parameter, which the scripts turn into a refusal at start-up (``startup.refused_at_start``).
"""

from __future__ import annotations

import math
import os
import secrets
from dataclasses import dataclass, field

import rospy

from ..config import MOVE_BUDGET, CatchConfig, NoiseConfig, ThrowConfig, standard_deviation
from ..exceptions import ConfigError
from ..game import ledger
from ..game.arm import MOTIONS
from ..game.profiles import PROFILES, Profile, profile_named
from ..game.sim_config import SimConfig
from ..robot.motion_rules import MOTION_RULES, PROFILE_RULES, rules_named
from ..strategies import STRATEGIES, StrategyError, options_by_strategy, parse_options, strategy_class
from ..strategies.greedy import HOME_SELECTIONS
from .conversions import JOINT_ORDERS

SEED_RANDOM = -1    # ~seed: draw one (and log it)
DEFAULT_PROFILE = SimConfig().profile.name   # ~profile unset: SimConfig's (the launch files' default too)


def _param(name: str, default, ns: str = "~"):
    return rospy.get_param(ns + name, default)


def _label(name: str, ns: str) -> str:
    return rospy.resolve_name(ns + name)


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _number(name: str, default: float, ns: str = "~") -> float:
    value = _param(name, default, ns)
    if not _is_number(value):
        raise ConfigError(f"{_label(name, ns)} must be a finite number, got {value!r}")
    return float(value)


def _deviation(name: str, default: float, ns: str = "~") -> float:
    """A standard deviation: a finite number >= 0 (a noise level)."""
    return standard_deviation(_number(name, default, ns), _label(name, ns))


def _integer(name: str, default: int, ns: str = "~") -> int:
    value = _param(name, default, ns)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{_label(name, ns)} must be an integer, got {value!r}")
    return value


def _flag(name: str, default: bool, ns: str = "~") -> bool:
    value = _param(name, default, ns)
    if not isinstance(value, bool):
        raise ConfigError(f"{_label(name, ns)} must be true or false, got {value!r}")
    return value


def _choice(name: str, default: str, choices, ns: str = "~") -> str:
    value = _param(name, default, ns)
    if value not in choices:
        raise ConfigError(f"{_label(name, ns)} must be one of {', '.join(sorted(choices))}, got {value!r}")
    return value


def _strategy(name: str, default: str, ns: str = "~") -> str:
    """A strategy's name or import path (module:Class), checked by importing it here."""
    value = _param(name, default, ns)
    try:
        strategy_class(value, STRATEGIES)
    except StrategyError as error:
        raise ConfigError(f"{_label(name, ns)}: {error}") from None
    return value


def _strategy_options(name: str, strategy: str, default: dict, ns: str = "~") -> dict:
    """The options of ``strategy`` from a YAML/JSON mapping (a string, or a mapping set with rosparam):
    its options alone, or {strategy: its options}; ``default`` when the parameter is not set."""
    try:
        return options_by_strategy(parse_options(_param(name, default, ns), _label(name, ns)), [strategy],
                                   _label(name, ns))[strategy]
    except StrategyError as error:
        raise ConfigError(str(error)) from None


def _pair(name: str, default: tuple, ns: str = "~") -> tuple:
    value = _param(name, list(default), ns)
    if not isinstance(value, (list, tuple)) or len(value) != 2 or not all(map(_is_number, value)):
        raise ConfigError(f"{_label(name, ns)} must be a list of two numbers [low, high], got {value!r}")
    return (float(value[0]), float(value[1]))


@dataclass(frozen=True)
class SimNodeOptions:
    """Node-level settings: GUI, animation, publishing rates (Hz), throw reveal."""

    gui: bool = False
    real_time: bool = False
    publish_rate_hz: float = 10.0
    reveal_throw: bool = False
    joint_state_rate_hz: float = 125.0     # the UR driver's rate on a CB3; tf follows /joint_states
    joint_order: str = "urdf"              # /joint_states' name order: urdf, or driver (alphabetical)

    def __post_init__(self):
        for name, rate in (("publish_rate", self.publish_rate_hz), ("joint_state_rate", self.joint_state_rate_hz)):
            if not rate > 0:
                raise ConfigError(f"{name} must be above 0 Hz, got {rate}")


def profile(ns: str = "~") -> Profile:
    """The profile named by ``ns`` + profile (exact | coursework), with the throw ranges given there.

    ``ns`` "~" is the simulation's own; the controller reads the simulation's, e.g. "/throw_sim/".
    """
    base = profile_named(_choice("profile", DEFAULT_PROFILE, PROFILES, ns))
    return profile_named(base.name, throw_config(ns, base.throw))


def throw_config(ns: str = "~", t: ThrowConfig = ThrowConfig()) -> ThrowConfig:
    """The throw ranges and gravity from ``ns`` + throw_x_range ... gravity; each missing one is ``t``'s."""
    return ThrowConfig(
        x_range_m=_pair("throw_x_range", t.x_range_m, ns),
        y_range_m=_pair("throw_y_range", t.y_range_m, ns),
        z_range_m=_pair("throw_z_range", t.z_range_m, ns),
        speed_range_mps=_pair("speed_range", t.speed_range_mps, ns),
        down_angle_range_deg=_pair("down_angle_range", t.down_angle_range_deg, ns),
        lateral_angle_range_deg=_pair("lateral_angle_range", t.lateral_angle_range_deg, ns),
        gravity_mps2=_number("gravity", t.gravity_mps2, ns),
    )


def catch_config(ns: str = "~") -> CatchConfig:
    """The catch thresholds from ``ns`` + distance_threshold (m) and angle_threshold (deg)."""
    c = CatchConfig()
    return CatchConfig(_number("distance_threshold", c.distance_threshold_m, ns),
                       _number("angle_threshold", c.angle_threshold_deg, ns),
                       _flag("distance_only", c.distance_only, ns), _flag("move_catches", c.on_move, ns))


def noise_config(ns: str = "~") -> NoiseConfig:
    """The sensor noise from ``ns`` + distance_noise (m) and angle_noise (deg), standard deviations; 0: exact.

    The controller reads the simulation's (``ns`` "/throw_sim/"), so that a strategy can weigh its readings.
    """
    n = NoiseConfig()
    return NoiseConfig(_deviation("distance_noise", n.distance_m, ns), _deviation("angle_noise", n.angle_deg, ns))


def catch_pause_s(ns: str = "~") -> float:
    """The pause (s) between a catch and the next throw, from ``ns`` + catch_pause."""
    return _number("catch_pause", SimConfig().catch_pause_s, ns)


def seed() -> int:
    """~seed, or a freshly drawn one for -1; logged either way, so that a random run can be replayed.

    Under the grader the seed is hidden from the program graded: the file named by ledger.SEED_FILE_ENV holds
    it, is removed once read, and ~seed is deleted; nothing says its value.
    """
    hidden = os.environ.get(ledger.SEED_FILE_ENV)
    if hidden:
        value = ledger.take_seed(hidden)
        if rospy.has_param("~seed"):
            rospy.delete_param("~seed")
        rospy.loginfo("seed: the grader's, hidden")
        return value
    value = _integer("seed", SEED_RANDOM)
    if value < SEED_RANDOM:
        raise ConfigError(f"{_label('seed', '~')} must be -1 (random) or a seed >= 0, got {value}")
    if value == SEED_RANDOM:
        value = secrets.randbelow(2**31)
        rospy.loginfo("seed %d (drawn; pass seed:=%d to replay)", value, value)
    else:
        rospy.loginfo("seed %d", value)
    return value


def sim_config() -> SimConfig:
    """The simulation's SimConfig from ~seed (-1: drawn here), ~profile, the throw ranges, thresholds,
    ~distance_noise, ~angle_noise, ~catch_pause and ~robot (the motion rules: profile, strict, ursim, real)."""
    chosen, catch, noise = profile("~"), catch_config("~"), noise_config("~")   # checked before the seed's log
    pause = catch_pause_s("~")
    rules = rules_named(_choice("robot", PROFILE_RULES, (PROFILE_RULES, *MOTION_RULES)))
    return SimConfig(seed=seed(), profile=chosen, catch=catch, noise=noise, catch_pause_s=pause, motion_rules=rules)


def sim_options() -> SimNodeOptions:
    """The node-level options from ~gui, ~real_time, ~publish_rate, ~reveal_throw, ~joint_state_rate and
    ~joint_order."""
    d = SimNodeOptions()
    return SimNodeOptions(_flag("gui", d.gui), _flag("real_time", d.real_time),
                          _number("publish_rate", d.publish_rate_hz), _flag("reveal_throw", d.reveal_throw),
                          _number("joint_state_rate", d.joint_state_rate_hz),
                          _choice("joint_order", d.joint_order, JOINT_ORDERS))


@dataclass(frozen=True)
class ControllerOptions:
    """The controller's settings; see launch/catch.launch for each one's meaning."""

    strategy: str = "greedy"      # a built-in name or an import path module:Class
    throws: int = 0
    max_moves: int = MOVE_BUDGET
    home_selection: str = "all"
    motion: str = "move_j"
    wait_timeout_s: float = 30.0
    sim_ns: str = "/throw_sim"     # where the simulation's params are: throw ranges, thresholds, catch pause
    strategy_options: dict = field(default_factory=dict)   # the strategy's options (make_strategy's)

    def __post_init__(self):
        if self.throws < 0:
            raise ConfigError(f"throws must be >= 0 (0: forever), got {self.throws}")
        if self.max_moves < 1:
            raise ConfigError(f"max_moves must be >= 1, got {self.max_moves}")
        if not self.wait_timeout_s > 0:
            raise ConfigError(f"wait_timeout must be above 0 s, got {self.wait_timeout_s}")

    @property
    def sim_prefix(self) -> str:
        """``sim_ns`` as a parameter-name prefix, e.g. "/throw_sim/"."""
        return self.sim_ns.rstrip("/") + "/"


def controller_options() -> ControllerOptions:
    """ControllerOptions from ~strategy, ~throws, ~max_moves, ~home_selection, ~motion, ~wait_timeout,
    ~sim_ns, ~strategy_options."""
    d = ControllerOptions()
    strategy = _strategy("strategy", d.strategy)
    return ControllerOptions(strategy, _integer("throws", d.throws), _integer("max_moves", d.max_moves),
                             _choice("home_selection", d.home_selection, HOME_SELECTIONS),
                             _choice("motion", d.motion, MOTIONS), _number("wait_timeout", d.wait_timeout_s),
                             str(_param("sim_ns", d.sim_ns)),
                             _strategy_options("strategy_options", strategy, d.strategy_options))
