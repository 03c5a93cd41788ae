"""The Arm interface over ROS: persistent service proxies for moves, the latched topics for state."""

from __future__ import annotations

import threading
import time

import numpy as np
import rosgraph
import rospy
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, UInt32
from std_srvs.srv import Trigger

from ur10_catch.srv import MoveJoints, MovePose, MovePoseRequest

from ..exceptions import ShuttingDown, SimulationUnavailable, ThrowInterrupted
from ..game.arm import Arm, checked_motion
from ..game.feedback import Feedback, MoveResult
from ..game.robot_state import UNLOCK_WAIT_S
from ..robot import kinematics
from ..robot.transforms import Pose
from . import conversions
from .driver_interface import NAMESPACE

DASHBOARD = f"{NAMESPACE}/dashboard"   # the driver's dashboard services
RECOVER_RETRY_S = 0.5     # how often an unlock is tried again while the stop's wait runs (s)
SERVICES = {"move_j_pose": MovePose, "move_l": MovePose, "move_joints": MoveJoints, "new_throw": Trigger}
TOPICS = {"distance_error": Float64, "angular_error": Float64, "caught": Bool, "throw_id": UInt32,
          "ee_pose": PoseStamped, "joint_states": JointState}
SERVER_CHECK_S = 0.5   # s between looks at the master, while waiting, for a simulation started anew


class _Latest:
    """The latest message of each state topic, and a condition to wait on a change (or on shutdown)."""

    def __init__(self):
        self.cond = threading.Condition()
        self.values = {}
        self.stamps = {}        # topic -> count of messages received
        self.at_new_throw = {}  # the counts when /throw_id last changed: later messages are the new throw's
        self.restarts = 0       # times /throw_id went back: a simulation started anew

    def callback(self, key):
        def store(msg):
            with self.cond:
                if key == "throw_id" and (key not in self.values or msg.data != self.values[key].data):
                    self.at_new_throw = dict(self.stamps)
                    self.restarts += key in self.values and msg.data < self.values[key].data
                self.values[key] = msg
                self.stamps[key] = self.stamps.get(key, 0) + 1
                self.cond.notify_all()
        return store

    def wake(self) -> None:
        """Wake every waiter (rospy's shutdown hook): they see rospy.is_shutdown() and stop."""
        with self.cond:
            self.cond.notify_all()

    def until(self, predicate, timeout_s: float) -> bool:
        """Wait up to ``timeout_s`` (s) for ``predicate``; raises ShuttingDown when rospy shuts down."""
        with self.cond:
            met = self.cond.wait_for(lambda: rospy.is_shutdown() or predicate(self), timeout=max(timeout_s, 0.0))
        if rospy.is_shutdown():
            raise ShuttingDown("rospy is shutting down")
        return met

    def wait(self, predicate, timeout_s: float, what: str) -> None:
        if not self.until(predicate, timeout_s):
            raise SimulationUnavailable(f"no {what} from the simulation within {timeout_s:.0f} s")


def _answered_with_an_error(error: Exception) -> bool:
    """Whether a failed call reached the service, which answered that its handler failed, rather than losing
    the connection. rospy raises both as ServiceException: a lost connection while it handles the transport's
    or the socket's error (the exception's context), the server's answer with none."""
    return isinstance(error, rospy.ServiceException) and error.__context__ is None and error.__cause__ is None


def _stop_if_shut_down() -> None:
    if rospy.is_shutdown():
        raise ShuttingDown("rospy is shutting down")


class RosArm(Arm):
    """Moves through /move_j_pose, /move_l, /move_joints; reads /distance_error, /angular_error, /caught.

    A simulation started anew (its /throw_id went back, or its services moved) or a lost connection is
    reconnected to within ``timeout_s``; the move that finds it raises ThrowInterrupted (the throw worked on
    is gone), and a wait for the next throw takes the new simulation's throw. Past ``timeout_s``:
    SimulationUnavailable. Once rospy shuts down, every call and wait raises ShuttingDown at once.
    """

    def __init__(self, timeout_s: float = 30.0, relative_motion: str = "move_j", namespace: str = "",
                 catch_pause_s: float = 0.0):
        """Connect to the simulation's services and topics (in ``namespace``, default the node's own);
        raises SimulationUnavailable after ``timeout_s`` (s) if they are not there. After a catch the
        next throw is awaited for ``catch_pause_s`` (the simulation's ~catch_pause) plus ``timeout_s``."""
        self.relative_motion = checked_motion(relative_motion)
        self.catch_pause_s = catch_pause_s
        self.timeout_s = timeout_s
        self._ns = namespace
        self._latest = _Latest()
        self._request = MovePoseRequest()
        rospy.on_shutdown(self._latest.wake)
        for topic, kind in TOPICS.items():
            rospy.Subscriber(self._name(topic), kind, self._latest.callback(topic), queue_size=1, tcp_nodelay=True)
        self._proxies, self._server = {}, None
        self._connect_all(time.monotonic() + timeout_s)
        self._latest.wait(lambda s: len(s.values) == len(TOPICS), timeout_s, "state topics")
        self._forget(self._latest.restarts)

    def _forget(self, restarts: int) -> None:
        """Start afresh on the simulation's current throw: nothing of an earlier move is kept."""
        self._last: MoveResult | None = None
        self._commanded = None   # the joints of the last successful move_joints, while no other move followed
        self._restarts = restarts
        self._throw = self._throw_id()  # the throw being worked on

    def _name(self, name: str) -> str:
        return rospy.names.ns_join(self._ns, name) if self._ns else name

    def _connect(self, name: str, deadline: float):
        try:
            rospy.wait_for_service(self._name(name), timeout=max(deadline - time.monotonic(), 0.001))
        except rospy.ROSInterruptException:
            raise ShuttingDown("rospy is shutting down") from None
        except rospy.ROSException:
            _stop_if_shut_down()
            raise SimulationUnavailable(
                f"service {rospy.resolve_name(self._name(name))} did not come up within {self.timeout_s:.0f} s: "
                "is the simulation (throw_sim.py, launch/sim.launch) running?") from None
        return rospy.ServiceProxy(self._name(name), SERVICES[name], persistent=True)

    def _connect_all(self, deadline: float) -> None:
        for proxy in self._proxies.values():
            proxy.close()
        self._proxies = {name: self._connect(name, deadline) for name in SERVICES}
        self._server = self._server_uri()

    def _server_uri(self) -> str | None:
        """Where the master says /move_j_pose is served (a simulation started anew serves it elsewhere)."""
        try:
            return rosgraph.Master(rospy.get_name()).lookupService(rospy.resolve_name(self._name("move_j_pose")))
        except (OSError, rosgraph.MasterException):
            return None

    def _reconnect(self, reason: str) -> None:
        """Connect again (within ``timeout_s``) and wait for fresh state; SimulationUnavailable past it."""
        rospy.logwarn("%s: %s; reconnecting (up to %.0f s)", rospy.get_name(), reason, self.timeout_s)
        deadline = time.monotonic() + self.timeout_s
        with self._latest.cond:
            mark = dict(self._latest.stamps)
        self._connect_all(deadline)
        self._latest.wait(lambda s: all(s.stamps.get(k, 0) > mark.get(k, 0) for k in TOPICS),
                          deadline - time.monotonic(), "state after reconnecting")
        self._forget(self._latest.restarts)
        rospy.loginfo("%s: reconnected; throw %d is next", rospy.get_name(), self._throw)

    def _check_world(self) -> None:
        """Stop at shutdown; on a simulation started anew, reconnect and raise ThrowInterrupted."""
        _stop_if_shut_down()
        if self._latest.restarts != self._restarts:
            self._reconnect("the simulation started anew (/throw_id went back)")
            raise ThrowInterrupted("the simulation started anew")

    def _call(self, name: str, *args):
        """Call a service. A lost connection (the simulation gone, perhaps back) is made again and raises
        ThrowInterrupted: nothing is retried, as the world the call was meant for may be gone."""
        self._check_world()
        try:
            return self._proxies[name](*args)
        except (rospy.ServiceException, rospy.ROSSerializationException) as error:
            _stop_if_shut_down()
            if _answered_with_an_error(error):
                raise SimulationUnavailable(f"{self._name(name)} failed: {error}") from None
            self._reconnect(f"lost the connection to {self._name(name)} ({error})")
            raise ThrowInterrupted(f"lost the connection to the simulation ({error})") from None

    def _move(self, name: str, *args) -> MoveResult:
        self._last = conversions.result_from_response(self._call(name, *args))
        self._commanded = None if self._last.success else self._commanded
        return self._last

    def _pose_request(self, pose: Pose, speed_scale: float) -> MovePoseRequest:
        """The one MovePose request, filled in: the call serializes it before returning, so each move
        reuses it rather than making four messages (RosArm, like a persistent ServiceProxy, serves one
        thread)."""
        conversions.set_pose_msg(self._request.target, pose)
        self._request.speed_scale = speed_scale
        return self._request

    def move_j_pose(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self._move("move_j_pose", self._pose_request(pose, speed_scale))

    def move_l(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self._move("move_l", self._pose_request(pose, speed_scale))

    def move_joints(self, positions, speed_scale: float = 0.0) -> MoveResult:
        commanded = [float(q) for q in positions]
        result = self._move("move_joints", commanded, speed_scale)
        self._commanded = np.array(commanded) if result.success else self._commanded
        return result

    def feedback(self) -> Feedback:
        _stop_if_shut_down()
        if self._last is not None:
            return self._last.feedback
        v = self._latest.values
        return Feedback(v["distance_error"].data, v["angular_error"].data, v["caught"].data)

    def tool_pose(self) -> Pose:
        _stop_if_shut_down()
        if self._last is not None:
            return self._last.pose
        return conversions.pose_from_msg(self._latest.values["ee_pose"].pose)

    def joints(self) -> np.ndarray:
        """The joints a successful move_joints was given, else from /joint_states once they show the last
        move's outcome (they are published right after it; the responses do not carry joints)."""
        if self._commanded is not None:
            return self._commanded.copy()

        def current(s) -> bool:
            if self._last is None:
                return True
            q = conversions.joints_of(s.values["joint_states"])
            return np.linalg.norm(kinematics.forward(q)[:3, 3] - self._last.pose.position) < 1e-9

        self._latest.wait(current, self.timeout_s, "joint states after the last move")
        with self._latest.cond:
            return conversions.joints_of(self._latest.values["joint_states"])

    def _throw_id(self) -> int:
        with self._latest.cond:
            return self._latest.values["throw_id"].data

    def skip_throw(self) -> Feedback:
        """A new throw, the one /new_throw drew: not one the simulation drew meanwhile by itself (after a catch
        the arm did not wait for), whose /throw_id may arrive first."""
        try:
            answer = self._call("new_throw")
        except ThrowInterrupted:   # reconnected: ask the simulation found there for a fresh throw
            answer = self._call("new_throw")
        return self._await_next_throw(conversions.throw_of_new_throw_answer(answer.message))

    def wait_for_next_throw(self) -> Feedback:
        return self._await_next_throw()

    def recover(self) -> None:
        """After a protective stop, what an operator does at the pendant, through the driver's dashboard:
        ``unlock_protective_stop``, again until the stop's wait is over (UNLOCK_WAIT_S after it), then ``play``."""
        deadline = time.monotonic() + UNLOCK_WAIT_S + self.timeout_s
        unlock, play = (self._connect_dashboard(name, deadline) for name in ("unlock_protective_stop", "play"))
        while not (answer := unlock()).success:
            if time.monotonic() > deadline:
                raise SimulationUnavailable(f"the protective stop was not unlocked within "
                                            f"{UNLOCK_WAIT_S + self.timeout_s:.0f} s: {answer.message}")
            rospy.sleep(RECOVER_RETRY_S)
        play()

    def _connect_dashboard(self, name: str, deadline: float) -> rospy.ServiceProxy:
        service = f"{DASHBOARD}/{name}"
        try:
            rospy.wait_for_service(service, timeout=max(deadline - time.monotonic(), 0.001))
        except rospy.ROSException:
            _stop_if_shut_down()
            raise SimulationUnavailable(f"service {service} did not come up: no dashboard to unlock the "
                                        "protective stop with") from None
        return rospy.ServiceProxy(service, Trigger)

    def _await_next_throw(self, throw_id: int | None = None) -> Feedback:
        """Wait for /throw_id to pass the throw worked on (or to reach ``throw_id``), then for fresh errors of
        the new throw. A simulation started anew meanwhile is reconnected to, and its current throw is the
        next one."""
        latest = self._latest
        deadline = time.monotonic() + self.catch_pause_s + self.timeout_s

        def arrived(s) -> bool:
            shown = s.values["throw_id"].data
            return (shown != self._throw if throw_id is None else shown >= throw_id) or s.restarts != self._restarts
        while not latest.until(arrived, min(SERVER_CHECK_S, deadline - time.monotonic())):
            if self._server_uri() not in (self._server, None):
                break
            if time.monotonic() >= deadline:
                raise SimulationUnavailable(f"no new throw from the simulation within "
                                            f"{self.catch_pause_s + self.timeout_s:.0f} s")
        if latest.restarts != self._restarts or self._server_uri() not in (self._server, None):
            self._reconnect("the simulation started anew")
            return self.feedback()
        self._throw = self._throw_id()
        # The simulation publishes /throw_id before the rest, so what arrives after the change is new.
        latest.wait(lambda s: all(s.stamps[k] > s.at_new_throw.get(k, 0)
                                  for k in ("distance_error", "angular_error", "caught", "ee_pose")),
                    self.timeout_s, "errors for the new throw")
        self._last = None
        return self.feedback()
