"""The Arm interface over ROS: persistent service proxies for moves, the latched topics for state."""

from __future__ import annotations

import threading

import numpy as np
import rospy
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, UInt32
from std_srvs.srv import Trigger

from ur10_catch.srv import MoveJoints, MovePose

from .. import kinematics
from ..arm import Arm, checked_motion
from ..exceptions import SimulationUnavailable
from ..feedback import Feedback, MoveResult
from ..transforms import Pose
from . import conversions

SERVICES = {"move_j_pose": MovePose, "move_l": MovePose, "move_joints": MoveJoints, "new_throw": Trigger}


class _Latest:
    """The latest message of each state topic, and a condition to wait on a change."""

    def __init__(self):
        self.cond = threading.Condition()
        self.values = {}
        self.stamps = {}        # topic -> count of messages received
        self.at_new_throw = {}  # the counts when /throw_id last changed: later messages are the new throw's

    def callback(self, key):
        def store(msg):
            with self.cond:
                if key == "throw_id" and (key not in self.values or msg.data != self.values[key].data):
                    self.at_new_throw = dict(self.stamps)
                self.values[key] = msg
                self.stamps[key] = self.stamps.get(key, 0) + 1
                self.cond.notify_all()
        return store

    def wait(self, predicate, timeout_s: float, what: str):
        with self.cond:
            if not self.cond.wait_for(lambda: predicate(self), timeout=timeout_s):
                raise SimulationUnavailable(f"no {what} from the simulation within {timeout_s:.0f} s")


class RosArm(Arm):
    """Moves through /move_j_pose, /move_l, /move_joints; reads /distance_error, /angular_error, /caught."""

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
        for topic, kind in (("distance_error", Float64), ("angular_error", Float64), ("caught", Bool),
                            ("throw_id", UInt32), ("ee_pose", PoseStamped), ("joint_states", JointState)):
            rospy.Subscriber(self._name(topic), kind, self._latest.callback(topic), queue_size=1)
        self._proxies = {name: self._connect(name) for name in SERVICES}
        self._latest.wait(lambda s: len(s.values) == 6, timeout_s, "state topics")
        self._last: MoveResult | None = None
        self._commanded = None   # the joints of the last successful move_joints, while no other move followed
        self._throw = self._throw_id()  # the throw being worked on

    def _name(self, name: str) -> str:
        return rospy.names.ns_join(self._ns, name) if self._ns else name

    def _connect(self, name: str):
        try:
            rospy.wait_for_service(self._name(name), timeout=self.timeout_s)
        except rospy.ROSException:
            raise SimulationUnavailable(
                f"service {rospy.resolve_name(self._name(name))} did not come up within {self.timeout_s:.0f} s: "
                "is the simulation (throw_sim.py, launch/sim.launch) running?") from None
        return rospy.ServiceProxy(self._name(name), SERVICES[name], persistent=True)

    def _call(self, name: str, *args):
        """Call a service; a broken persistent link is reconnected and a move retried once (moves name
        absolute targets, so a retry cannot move twice; /new_throw is never retried)."""
        try:
            return self._proxies[name](*args)
        except (rospy.ServiceException, rospy.ROSSerializationException) as error:
            if name == "new_throw" or "responded with an error" in str(error):
                raise SimulationUnavailable(f"{self._name(name)} failed: {error}") from None
            self._proxies[name].close()
            self._proxies[name] = self._connect(name)
            try:
                return self._proxies[name](*args)
            except (rospy.ServiceException, rospy.ROSSerializationException) as again:
                raise SimulationUnavailable(f"{self._name(name)} failed twice: {again}") from None

    def _move(self, name: str, *args) -> MoveResult:
        self._last = conversions.result_from_response(self._call(name, *args))
        self._commanded = None if self._last.success else self._commanded
        return self._last

    def move_j_pose(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self._move("move_j_pose", conversions.pose_to_msg(pose), speed_scale)

    def move_l(self, pose: Pose, speed_scale: float = 0.0) -> MoveResult:
        return self._move("move_l", conversions.pose_to_msg(pose), speed_scale)

    def move_joints(self, positions, speed_scale: float = 0.0) -> MoveResult:
        commanded = [float(q) for q in positions]
        result = self._move("move_joints", commanded, speed_scale)
        self._commanded = np.array(commanded) if result.success else self._commanded
        return result

    def feedback(self) -> Feedback:
        if self._last is not None:
            return self._last.feedback
        v = self._latest.values
        return Feedback(v["distance_error"].data, v["angular_error"].data, v["caught"].data)

    def tool_pose(self) -> Pose:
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
            q = s.values["joint_states"].position
            return np.linalg.norm(kinematics.forward(q)[:3, 3] - self._last.pose.position) < 1e-9

        self._latest.wait(current, self.timeout_s, "joint states after the last move")
        with self._latest.cond:
            return np.array(self._latest.values["joint_states"].position, dtype=float)

    def _throw_id(self) -> int:
        with self._latest.cond:
            return self._latest.values["throw_id"].data

    def new_throw(self) -> Feedback:
        self._call("new_throw")
        return self._await_next_throw()

    def next_throw(self) -> Feedback:
        return self._await_next_throw()

    def _await_next_throw(self) -> Feedback:
        """Wait for /throw_id to pass the throw worked on, then for fresh errors of the new throw."""
        latest = self._latest
        latest.wait(lambda s: s.values["throw_id"].data > self._throw, self.catch_pause_s + self.timeout_s,
                    "new throw")
        self._throw = self._throw_id()
        # The simulation publishes /throw_id before the rest, so what arrives after the change is new.
        latest.wait(lambda s: all(s.stamps[k] > s.at_new_throw.get(k, 0)
                                  for k in ("distance_error", "angular_error", "caught", "ee_pose")),
                    self.timeout_s, "errors for the new throw")
        self._last = None
        return self.feedback()
