"""The controller node: catches throw after throw with a strategy over the simulation's services."""

from __future__ import annotations

import rospy
from std_msgs.msg import String

from ..exceptions import ConfigError, ShuttingDown, SimulationUnavailable
from ..game.runner import run_throws, summary_line
from ..strategies import StrategyError, make_strategy
from . import params, startup
from .arm_client import RosArm

SUMMARY_LINGER_S = 0.5   # s the node stays up after publishing its summary, so that subscribers get it


def _say(line: str) -> None:
    print(line, flush=True)


class CatchControllerNode:
    """Runs ~strategy for ~throws throws (0 = until shut down), then prints and publishes a summary.

    Publishers: ~summary (std_msgs/String, latched): e.g. "caught 5/5 throws; moves per throw median 61,
        max 88; simulated time median 95 s", once the throws are done.
    Parameters: ~strategy (greedy | model | learned | an import path module:Class), ~strategy_options (its options: a
        YAML/JSON mapping, e.g. "{max_attempts: 8}"; they override the greedy ones below), ~throws (int,
        0 = forever), ~max_moves (per throw, 300),
        ~home_selection (all | fixed, greedy only), ~motion (move_j | move_l, for relative moves),
        ~wait_timeout (s to wait for the simulation, 30), ~sim_ns (the simulation's namespace, "/throw_sim":
        its throw ranges bound the model strategy's fit, its catch thresholds end greedy's loops, its sensor
        noise goes to the strategy, and its catch pause is added to the wait for the next throw; a missing one
        is the default).
    Uses: the services and topics of throw_sim (see ThrowSimNode).
    """

    def __init__(self):
        self.options = params.controller_options()
        self._summary = rospy.Publisher("~summary", String, queue_size=1, latch=True)

    def _strategy(self):
        """The strategy for the simulation's profile (its name and throw ranges, read from ~sim_ns) and its
        sensor noise (distance_noise, angle_noise there, so that a strategy can weigh its readings), with
        ~strategy_options; ConfigError naming ~strategy_options when one of them does not fit."""
        o = self.options
        extra = {}
        if o.strategy == "greedy":
            catch = params.catch_config(o.sim_prefix)
            extra = {"home_selection": o.home_selection, "distance_threshold_m": catch.distance_threshold_m,
                     "rotation_threshold_deg": catch.angle_threshold_deg}
        try:
            return make_strategy(o.strategy, log=_say, profile=params.profile(o.sim_prefix),
                                 options={**extra, **o.strategy_options}, noise=params.noise_config(o.sim_prefix))
        except StrategyError as error:
            raise ConfigError(f"{rospy.resolve_name('~strategy_options')}: {error}") from None

    def run(self) -> int:
        """Catch the throws: 0 when done (or shut down), 1 when the simulation never came up or was lost past
        ~wait_timeout, 2 when a parameter (the simulation's, read once it is up) is bad. One line says why."""
        o = self.options
        try:
            arm = RosArm(timeout_s=o.wait_timeout_s, relative_motion=o.motion,
                         catch_pause_s=params.catch_pause_s(o.sim_prefix))
            strategy = self._strategy()   # after the simulation is up: it reads the simulation's params
            records = run_throws(strategy, arm, o.throws, o.max_moves, log=_say,
                                 keep_going=lambda: not rospy.is_shutdown())
        except ShuttingDown:
            return 0
        except ConfigError as error:
            return startup.refusal(error)
        except SimulationUnavailable as error:
            if rospy.is_shutdown():
                return 0
            rospy.logfatal("%s: lost the simulation: %s", rospy.get_name(), error)
            return 1
        line = summary_line(records)
        if rospy.is_shutdown():
            _say(f"interrupted: {line}")
            return 0
        _say(line)
        self._summary.publish(String(line))
        try:
            rospy.sleep(SUMMARY_LINGER_S)
        except rospy.ROSInterruptException:
            pass
        return 0
