"""ROS parameters -> core configuration, read once in the node. Defaults are the core dataclasses'."""

from __future__ import annotations

from dataclasses import dataclass

import rospy

from ..config import CatchConfig, SimConfig, ThrowConfig


def _param(name: str, default):
    return rospy.get_param("~" + name, default)


def _pair(name: str, default: tuple) -> tuple:
    value = _param(name, list(default))
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ValueError(f"~{name} must be a list of two numbers [low, high], got {value!r}")
    return (float(value[0]), float(value[1]))


@dataclass(frozen=True)
class SimNodeOptions:
    """Node-level settings: GUI, animation, publishing rate (Hz), throw reveal."""

    gui: bool = False
    real_time: bool = False
    publish_rate_hz: float = 10.0
    reveal_throw: bool = False


def sim_config() -> SimConfig:
    """The simulation's SimConfig from ~seed, the throw ranges, thresholds and ~catch_pause."""
    t, c = ThrowConfig(), CatchConfig()
    seed = int(_param("seed", -1))
    throw = ThrowConfig(
        x_range_m=_pair("throw_x_range", t.x_range_m),
        y_range_m=_pair("throw_y_range", t.y_range_m),
        z_range_m=_pair("throw_z_range", t.z_range_m),
        speed_range_mps=_pair("speed_range", t.speed_range_mps),
        down_angle_range_deg=_pair("down_angle_range", t.down_angle_range_deg),
        lateral_angle_range_deg=_pair("lateral_angle_range", t.lateral_angle_range_deg),
        gravity_mps2=float(_param("gravity", t.gravity_mps2)),
    )
    catch = CatchConfig(float(_param("distance_threshold", c.distance_threshold_m)),
                        float(_param("angle_threshold", c.angle_threshold_deg)))
    return SimConfig(seed=None if seed < 0 else seed, throw=throw, catch=catch,
                     catch_pause_s=float(_param("catch_pause", SimConfig().catch_pause_s)))


def sim_options() -> SimNodeOptions:
    """The node-level options from ~gui, ~real_time, ~publish_rate and ~reveal_throw."""
    d = SimNodeOptions()
    return SimNodeOptions(bool(_param("gui", d.gui)), bool(_param("real_time", d.real_time)),
                          float(_param("publish_rate", d.publish_rate_hz)),
                          bool(_param("reveal_throw", d.reveal_throw)))


@dataclass(frozen=True)
class ControllerOptions:
    """The controller's settings; see launch/catch.launch for each one's meaning."""

    strategy: str = "greedy"
    throws: int = 0
    max_moves: int = 300
    home_selection: str = "all"
    motion: str = "move_j"
    wait_timeout_s: float = 30.0


def controller_options() -> ControllerOptions:
    """ControllerOptions from ~strategy, ~throws, ~max_moves, ~home_selection, ~motion, ~wait_timeout."""
    d = ControllerOptions()
    return ControllerOptions(str(_param("strategy", d.strategy)), int(_param("throws", d.throws)),
                             int(_param("max_moves", d.max_moves)),
                             str(_param("home_selection", d.home_selection)),
                             str(_param("motion", d.motion)), float(_param("wait_timeout", d.wait_timeout_s)))
