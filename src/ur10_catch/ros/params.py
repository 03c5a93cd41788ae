"""ROS parameters -> core configuration, read once in the node. Defaults are the core dataclasses'."""

from __future__ import annotations

from dataclasses import dataclass

import rospy

from ..config import CatchConfig, SimConfig, ThrowConfig
from ..profiles import Profile, profile_named

DEFAULT_PROFILE = "coursework"   # what the node mirrors when ~profile is not set (the launch files' default too)


def _param(name: str, default, ns: str = "~"):
    return rospy.get_param(ns + name, default)


def _pair(name: str, default: tuple, ns: str = "~") -> tuple:
    value = _param(name, list(default), ns)
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ValueError(f"{ns}{name} must be a list of two numbers [low, high], got {value!r}")
    return (float(value[0]), float(value[1]))


@dataclass(frozen=True)
class SimNodeOptions:
    """Node-level settings: GUI, animation, publishing rates (Hz), throw reveal."""

    gui: bool = False
    real_time: bool = False
    publish_rate_hz: float = 10.0
    reveal_throw: bool = False
    joint_state_rate_hz: float = 125.0     # the UR driver's rate on a CB3; tf follows /joint_states


def profile(ns: str = "~") -> Profile:
    """The profile named by ``ns`` + profile (exact | coursework), with the throw ranges given there.

    ``ns`` "~" is the simulation's own; the controller reads the simulation's, e.g. "/throw_sim/".
    """
    base = profile_named(str(_param("profile", DEFAULT_PROFILE, ns)))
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
        gravity_mps2=float(_param("gravity", t.gravity_mps2, ns)),
    )


def catch_config(ns: str = "~") -> CatchConfig:
    """The catch thresholds from ``ns`` + distance_threshold (m) and angle_threshold (deg)."""
    c = CatchConfig()
    return CatchConfig(float(_param("distance_threshold", c.distance_threshold_m, ns)),
                       float(_param("angle_threshold", c.angle_threshold_deg, ns)),
                       bool(_param("distance_only", c.distance_only, ns)))


def catch_pause_s(ns: str = "~") -> float:
    """The pause (s) between a catch and the next throw, from ``ns`` + catch_pause."""
    return float(_param("catch_pause", SimConfig().catch_pause_s, ns))


def sim_config() -> SimConfig:
    """The simulation's SimConfig from ~seed, ~profile, the throw ranges, thresholds and ~catch_pause."""
    seed = int(_param("seed", -1))
    return SimConfig(seed=None if seed < 0 else seed, profile=profile("~"), catch=catch_config("~"),
                     catch_pause_s=catch_pause_s("~"))


def sim_options() -> SimNodeOptions:
    """The node-level options from ~gui, ~real_time, ~publish_rate, ~reveal_throw and ~joint_state_rate."""
    d = SimNodeOptions()
    return SimNodeOptions(bool(_param("gui", d.gui)), bool(_param("real_time", d.real_time)),
                          float(_param("publish_rate", d.publish_rate_hz)),
                          bool(_param("reveal_throw", d.reveal_throw)),
                          float(_param("joint_state_rate", d.joint_state_rate_hz)))


@dataclass(frozen=True)
class ControllerOptions:
    """The controller's settings; see launch/catch.launch for each one's meaning."""

    strategy: str = "greedy"
    throws: int = 0
    max_moves: int = 300
    home_selection: str = "all"
    motion: str = "move_j"
    wait_timeout_s: float = 30.0
    sim_ns: str = "/throw_sim"     # where the simulation's params are: throw ranges, thresholds, catch pause

    @property
    def sim_prefix(self) -> str:
        """``sim_ns`` as a parameter-name prefix, e.g. "/throw_sim/"."""
        return self.sim_ns.rstrip("/") + "/"


def controller_options() -> ControllerOptions:
    """ControllerOptions from ~strategy, ~throws, ~max_moves, ~home_selection, ~motion, ~wait_timeout,
    ~sim_ns."""
    d = ControllerOptions()
    return ControllerOptions(str(_param("strategy", d.strategy)), int(_param("throws", d.throws)),
                             int(_param("max_moves", d.max_moves)),
                             str(_param("home_selection", d.home_selection)),
                             str(_param("motion", d.motion)), float(_param("wait_timeout", d.wait_timeout_s)),
                             str(_param("sim_ns", d.sim_ns)))
