"""The simulation node: a PyBullet UR10 with a hidden throw, moved through services."""

from __future__ import annotations

import os
import sys
import threading
import time
from collections import deque
from typing import NamedTuple

import numpy as np
import rospy
from geometry_msgs.msg import PoseStamped
from robot_control_simulation.srv import ball_traj, ball_trajResponse
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, Float64MultiArray, String, UInt32
from std_srvs.srv import SetBool, SetBoolResponse, Trigger, TriggerResponse
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from ur10_catch.msg import Feedback as FeedbackMsg
from ur10_catch.srv import MoveJoints, MoveJointsResponse, MovePose, MovePoseResponse

from ..course.script_runner import ProgramRunner
from ..exceptions import MoveRefused
from ..game import ledger
from ..game.feedback import Feedback, MoveResult
from ..game.throws import Throw
from ..game.world import World
from ..robot.bullet import BulletScene
from ..robot.kinematics import forward
from ..robot.transforms import Pose
from ..viz.gui_drawing import GuiDrawing
from ..viz.readings import ThrowReading, ThrowReadings
from . import conversions, markers, params
from .driver_interface import DriverInterface
from .node_threads import FAULT_STATUS, NodeThreads
from .publish_schedule import PublishRound, PublishSchedule
from .throttle import ThrottledLog

SCRIPT_TOPIC = "/ur_hardware_interface/script_command"   # the UR ROS driver's URScript topic
MARKER_PERIOD_S = 0.05     # /catch_markers at most this often (s); the last change always goes out
CHANGES_KEPT = 1000        # changes waiting for /feedback (a bound, never reached at any real move rate)
# Refused moves on rosout at most once a second (s), the first at once, then with the count of those left out:
# a line on rosout costs about 1 ms (two whole moves), and a search refused often paid it on every refusal.
REFUSAL_LOG_PERIOD_S = 1.0
_ROSOUT = {"info": rospy.loginfo, "warn": rospy.logwarn, "error": rospy.logerr, "fatal": rospy.logfatal}


def _rosout(level: str, text: str) -> None:
    """The URScript runner's reports, on rosout at their level."""
    _ROSOUT.get(level, rospy.loginfo)(text)


class _State(NamedTuple):
    """What the topics carry, captured under the lock and published outside it (a tuple: one is made on
    every move, a third of the time of a frozen dataclass)."""

    feedback: Feedback
    pose: Pose
    throw_id: int
    throw: Throw
    stamp: rospy.Time = None    # when the change was made (ROS time): /feedback's header stamp


class ThrowSimNode:
    """The catch game over ROS. Moves are served one at a time; state goes out on latched topics.

    Publishers (latched; after every change the topics it changed (a new throw: all), coalesced as
    publish_schedule says, and all republished at ~publish_rate):
        /distance_error (std_msgs/Float64, m), /angular_error (std_msgs/Float64, deg),
        /caught (std_msgs/Bool), /throw_id (std_msgs/UInt32: throws drawn so far),
        /ee_pose (geometry_msgs/PoseStamped, base),
        /debug/throw (std_msgs/Float64MultiArray [x0, y0, z0, vx, vy, vz]; only with ~reveal_throw);
        /feedback (ur10_catch/Feedback: the errors, caught, throw id and tool pose, stamped, in base): once
        per change, not republished; /catch_markers (visualization_msgs/MarkerArray, base): the readings of
        the current throw for RViz (ur10_catch.ros.markers), while someone subscribes;
        and /joint_states (sensor_msgs/JointState, rad, stamped) at ~joint_state_rate, from which
        robot_state_publisher makes /tf; beside each, as the UR driver does, base -> tool0_controller (the
        controller's TCP: tool0 here) as its own one-transform tf2_msgs/TFMessage on /tf, same stamp.
    Subscribes: /ur_hardware_interface/script_command (std_msgs/String): URScript programs, run as the UR
        controller runs them (the subset in ur10_catch.course.urscript); a new program replaces the running one.
    Services:
        /move_j_pose, /move_l (ur10_catch/MovePose), /move_joints (ur10_catch/MoveJoints),
        A move executed under URSim's motion rules (profile coursework) that a real UR10 would have
        stopped (the floor, its own links, the elbow beyond +-pi) answers success True, its message followed
        by "; a real UR10 would have stopped: ..."; on rosout a warning, throttled as the refusals are, with
        the counts so far; ~would_have_hit (std_msgs/UInt32, latched) counts such moves.
        /new_throw (std_srvs/Trigger), /ball_traj (robot_control_simulation/ball_traj: the course's),
        ~set_distance_only (std_srvs/SetBool: the course's mode, distance alone (true) or distance and angle,
        as `rosrun robot_control_simulation ball_traj` asks it; ~distance_only follows).
        A refused move answers success False and its reason; on rosout, refusals go at most once a second
        (REFUSAL_LOG_PERIOD_S), each with the count of those left out before it. Under ~robot real a move
        stopped by a protective stop answers success False, "refused: protective stop: ...", the arm where
        it stopped; every protective stop is a warning on rosout.
    The UR driver's robot state, dashboard, speed slider and the rest of its interface: ros/driver_interface.py.
    Parameters: ~profile (coursework | exact), ~robot (the motion rules: profile, ursim, strict, real),
        ~seed (int, -1 random), ~gui, ~real_time, ~publish_rate
        (Hz), ~joint_state_rate (Hz), ~joint_order (urdf | driver: the UR driver's alphabetical order of
        /joint_states' names), ~catch_pause (s), ~reveal_throw, ~throw_x_range, ~throw_y_range,
        ~throw_z_range (m), ~speed_range (m/s), ~down_angle_range, ~lateral_angle_range (deg), ~gravity
        (m/s^2), ~distance_threshold (m), ~angle_threshold (deg), ~distance_only, ~move_catches,
        ~distance_noise (m) and ~angle_noise (deg): standard deviations of the Gaussian sensor noise on every
        reading published or returned (0: exact; caught is decided on the true errors).
    """

    def __init__(self):
        self.options = params.sim_options()
        gui = self.options.gui and bool(os.environ.get("DISPLAY"))
        if self.options.gui and not gui:
            rospy.logwarn("~gui is set but there is no DISPLAY: running headless")
        self.world = World(params.sim_config(), BulletScene(gui=gui), animate=self.options.real_time)
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._rethrow = None          # (due monotonic s, caught throw id, catches) after a catch
        self._rethrow_logged = False
        self._pubs = self._advertise()
        self._drawing = GuiDrawing(self.world.scene, self.world.profile) if gui else None   # the readings in the GUI
        self._changes = deque(maxlen=CHANGES_KEPT)   # states for /feedback, appended under the lock
        self._readings = ThrowReadings()      # the publisher thread's own
        self._drawn = None                            # the last state in self._readings
        self._markers_stale, self._next_markers = False, 0.0
        self._schedule = PublishSchedule(1.0 / self.options.publish_rate_hz, 1.0 / self.options.joint_state_rate_hz)
        self._sent = {}                               # topic key -> the value last published on it
        self._refusals = ThrottledLog(rospy.loginfo, REFUSAL_LOG_PERIOD_S)   # refused moves, on rosout
        self._hazards = ThrottledLog(rospy.logwarn, REFUSAL_LOG_PERIOD_S)    # moves a real UR10 would stop
        self._hazard_moves = 0
        self._ledger = ledger.writer_from_env()      # the grader's record of the run, or None
        self._threads = NodeThreads()                # a failure in one shuts the node down
        with self._lock:
            self._changed()           # the state exists before any request can come in
        rospy.Service("move_j_pose", MovePose, lambda req: self._move_pose(req, self.world.move_j_pose))
        rospy.Service("move_l", MovePose, lambda req: self._move_pose(req, self.world.move_l))
        rospy.Service("move_joints", MoveJoints, self._move_joints)
        rospy.Service("new_throw", Trigger, self._new_throw)
        rospy.Service("ball_traj", ball_traj, self._ball_traj)
        rospy.Service("~set_distance_only", SetBool, self._set_distance_only)
        self._scripts = ProgramRunner.for_world(self.world, self._lock, self.options.real_time, report=_rosout,
                                                serve=self._serve,
                                                on_crash=lambda error: self._threads.fault("urscript", error))
        rospy.Subscriber(SCRIPT_TOPIC, String, self._script, queue_size=10)
        self.world.robot.clock = rospy.get_time      # a protective stop's unlock wait, on ROS time
        self._driver = DriverInterface(self.world.robot, self._lock, self._scripts, self._changed)
        self._threads.start(self._publish_loop, "state_publisher")
        if self._ledger is not None:
            self._ledger.note(self.world, "ready", force=True)
        rospy.loginfo("throw_sim ready: profile %s (motion rules %s), throw %d, distance error %.3f m, angular "
                      "error %.1f deg", self.world.profile.name, self.world.motion.name, self.world.throws,
                      self.world.feedback.distance_error_m,
                      self.world.feedback.angular_error_deg)

    def _advertise(self) -> dict:
        def latched(topic, kind, queue_size=1):
            return rospy.Publisher(topic, kind, queue_size=queue_size, latch=True)
        pubs = {"distance": latched("distance_error", Float64), "angle": latched("angular_error", Float64),
                "caught": latched("caught", Bool), "throw_id": latched("throw_id", UInt32),
                "joints": latched("joint_states", JointState), "pose": latched("ee_pose", PoseStamped),
                "feedback": latched("feedback", FeedbackMsg, CHANGES_KEPT),   # every change: none dropped
                "markers": latched("catch_markers", MarkerArray),
                "tcp": rospy.Publisher("/tf", TFMessage, queue_size=100),
                "hazards": latched("~would_have_hit", UInt32)}
        pubs["hazards"].publish(UInt32(0))
        if self.options.reveal_throw:
            pubs["throw"] = latched("debug/throw", Float64MultiArray)
        return pubs

    def _count(self, kind: str) -> None:
        """One request of ``kind`` (service_moves, scripts, queries) in the grader's ledger, if there is one."""
        if self._ledger is not None:
            self._ledger.command(kind, self.world)

    def _script(self, msg: String) -> None:
        self._count("scripts")
        self._scripts.submit(msg.data)

    def _move_pose(self, request, move) -> MovePoseResponse:
        self._count("service_moves")
        result = self._serve(lambda: move(conversions.pose_from_msg(request.target), request.speed_scale))
        return conversions.fill_response(MovePoseResponse(), result)

    def _move_joints(self, request) -> MoveJointsResponse:
        self._count("service_moves")
        result = self._serve(lambda: self.world.move_joints(request.positions, request.speed_scale))
        return conversions.fill_response(MoveJointsResponse(), result)

    def _serve(self, move) -> MoveResult:
        with self._lock:
            catches, stops = self.world.catches, self.world.protective_stops
            result = move()
            self._changed()
            if self.world.protective_stops > stops:      # never throttled: the robot is stopped until unlocked
                rospy.logwarn("PROTECTIVE STOP at move %d: %s", self.world.moves, result.reason)
            elif not result.success:
                self._refusals(f"move {self.world.moves} {result.message}")
            elif result.warning:
                self._executed_hazard(result)
            elif self.world.catches > catches:   # this move made the catch (not a touch of a caught throw)
                self._on_catch()
        return result

    def _executed_hazard(self, result: MoveResult) -> None:
        """Warn (throttled) and count a move executed that a real UR10 would have stopped (lock held)."""
        self._hazard_moves += 1
        counts = ", ".join(f"{kind} {n}" for kind, n in self.world.would_have_hit.items())
        self._hazards(f"move {self.world.moves} executed as URSim does; {result.warning} (moves so far: {counts})")
        self._pubs["hazards"].publish(UInt32(self._hazard_moves))

    def _on_catch(self) -> None:
        """Note the catch for the housekeeping thread, which logs it and draws the next throw on time:
        nothing of it delays the catching move's response (call with the lock held)."""
        w = self.world
        self._rethrow = (time.monotonic() + w.config.catch_pause_s, w.throws, w.catches)
        self._rethrow_logged = False
        self._wake.set()

    def _rethrow_if_due(self) -> None:
        """Log a noted catch once, and draw the next throw when its pause is over."""
        pending = self._rethrow
        if pending is None:
            return
        due, caught_throw, catches = pending
        if not self._rethrow_logged:
            rospy.loginfo("CAUGHT throw %d (%d caught so far); next throw in %.1f s", caught_throw, catches,
                          self.world.config.catch_pause_s)
            self._rethrow_logged = True
        if time.monotonic() < due:
            return
        with self._lock:
            if self._rethrow is not pending:       # a later catch (after a /new_throw) replaced it
                return
            if self.world.throws == caught_throw:  # /new_throw may have been called meanwhile
                self.world.new_throw()
                self._changed()
            self._rethrow, self._rethrow_logged = None, False

    def _ball_traj(self, request) -> ball_trajResponse:
        """The course's service: the errors at the pose asked about, the staff node's catch rule and
        re-throw; a pose that is not one gets NaN errors and ball_caught False, and a log line."""
        p, q = request.Message.position, request.Message.orientation
        self._count("queries")
        with self._lock:
            try:
                f = self.world.evaluate_pose((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
            except MoveRefused as refusal:
                rospy.logwarn("ball_traj: %s; answering NaN errors", refusal.reason)
                return ball_trajResponse(float("nan"), float("nan"), False)
            if f.caught:
                rospy.loginfo("CAUGHT throw %d through ball_traj (%d caught so far); throw %d drawn",
                              self.world.throws - 1, self.world.catches, self.world.throws)
                self._changed()
        return ball_trajResponse(f.distance_error_m, f.angular_error_deg, f.caught)

    def _set_distance_only(self, request) -> SetBoolResponse:
        with self._lock:
            self.world.judge_distance_only(request.data)
            rospy.set_param("~distance_only", bool(request.data))
        mode = "the distance only" if request.data else "the distance and the angle"
        rospy.loginfo("ball_traj judges %s", mode)
        return SetBoolResponse(True, f"ball_traj judges {mode}")

    def _new_throw(self, _request) -> TriggerResponse:
        with self._lock:
            self.world.new_throw()
            self._changed()
            f = self.world.feedback
        return TriggerResponse(True, conversions.new_throw_answer(self.world.throws, f))

    def _changed(self) -> None:
        """Capture the state for the topics and wake the publisher (call with the lock held)."""
        w = self.world
        self._state = _State(w.feedback, w.pose, w.throws, w.throw, rospy.Time.now())
        self._schedule.changed()
        self._changes.append(self._state)
        if self._ledger is not None:
            self._ledger.note(w)
        if self._drawing is not None:   # PyBullet is not thread-safe: drawn here, under the lock, by the mover
            shown = w.throw if self.options.reveal_throw else None
            self._drawing.show(ThrowReading(w.throws, w.pose, w.feedback), shown)
        self._wake.set()

    def _publish_loop(self) -> None:
        """The housekeeping thread: the state topics as the PublishSchedule says (soon after every change,
        coalesced, and at ~publish_rate otherwise), /joint_states at ~joint_state_rate, and the next throw
        after a catch's pause; services never wait on it (it reads the last captured state without the lock)."""
        schedule = self._schedule
        while not rospy.is_shutdown():
            pending = self._rethrow
            seconds, wakeable = schedule.nap(pending[0] if pending is not None else np.inf)
            schedule.woke(self._wake.wait(timeout=seconds) if wakeable else self._slept(seconds))
            if schedule.dirty:   # cleared only when seen: a change coming after the look stays for the next one
                self._wake.clear()
            self._rethrow_if_due()
            state = self._state   # read after the wake is cleared: no change is missed
            due = schedule.round(state.throw_id)
            try:
                self._publish_round(due, state)
            except rospy.ROSException:    # the topics close as rospy shuts down (Ctrl-C): end quietly
                if rospy.is_shutdown() or rospy.core.is_shutdown_requested():
                    return
                raise

    def _slept(self, seconds: float) -> bool:
        """Sleep ``seconds`` without being woken by changes; whether one came meanwhile."""
        time.sleep(seconds)
        return self._wake.is_set()

    def _publish_round(self, due: PublishRound, state: _State) -> None:
        self._driver.publish()       # the robot's modes and program: changed by moves, scripts and the dashboard
        if due.changes:
            self._publish_changes()
        self._publish_markers(due.now_s)
        if due.state:
            self._publish(state, everything=due.state_whole, reveal=due.reveal)
        if due.joints:
            self._publish_joints(everything=due.joints_whole)

    def _publish(self, state: _State, everything: bool, reveal: bool) -> None:
        """The state topics: all of them (a republishing tick, a new throw), else only those whose value a
        change changed (a move leaves /throw_id and /caught as they were: re-sending them cost moves time)."""
        f, now = state.feedback, rospy.Time.now()
        # /throw_id first: whatever a client receives on the other topics after a new id is of the new throw.
        topics = (("throw_id", state.throw_id, lambda: UInt32(state.throw_id)),
                  ("distance", f.distance_error_m, lambda: Float64(f.distance_error_m)),
                  ("angle", f.angular_error_deg, lambda: Float64(f.angular_error_deg)),
                  ("caught", f.caught, lambda: Bool(f.caught)),
                  ("pose", (*state.pose.position, *state.pose.orientation),
                   lambda: conversions.pose_stamped(state.pose, now)))
        for key, value, message in topics:
            self._send_if(key, value, message, everything)
        if reveal and "throw" in self._pubs:
            self._pubs["throw"].publish(conversions.throw_msg(state.throw))

    def _publish_joints(self, everything: bool) -> None:
        """/joint_states: at its rate (``everything``), and after a change only if the joints moved."""
        joints = tuple(float(q) for q in self.world.scene.shown_joints)
        if everything or self._sent.get("joints") != joints:
            stamp = rospy.Time.now()
            names = conversions.JOINT_ORDERS[self.options.joint_order]
            self._send_if("joints", joints, lambda: conversions.joint_state(joints, stamp, names), True)
            tcp = Pose.from_matrix(forward(np.array(joints), self.world.model))
            self._pubs["tcp"].publish(conversions.tcp_tf(tcp, stamp))

    def _send_if(self, key: str, value, message, everything: bool) -> None:
        """Publish ``message()`` on topic ``key`` if ``everything``, or if ``value`` is not the one last sent."""
        if everything or self._sent.get(key) != value:
            self._pubs[key].publish(message())
            self._sent[key] = value

    def _publish_changes(self) -> None:
        """/feedback once for every change captured since the last call, in order; each is a reading. With no
        subscriber, only the last change's message is made (the latched one a later subscriber gets): making
        one for each change of a run of moves took the interpreter from the moves themselves."""
        publisher = self._pubs["feedback"]
        listened = publisher.get_num_connections() > 0
        while self._changes:
            state = self._changes.popleft()
            if listened or not self._changes:
                publisher.publish(conversions.feedback_msg(state.throw_id, state.feedback, state.pose, state.stamp))
            self._readings.add(ThrowReading(state.throw_id, state.pose, state.feedback))
            self._drawn, self._markers_stale = state, True

    def _publish_markers(self, now: float) -> None:
        """/catch_markers after changes, at most every MARKER_PERIOD_S, and only while someone listens (the
        next change or republishing tick after a subscriber comes sends the picture)."""
        if not self._markers_stale or now < self._next_markers or not self._pubs["markers"].get_num_connections():
            return
        drawn = self._drawn
        throw = drawn.throw if self.options.reveal_throw else None
        self._pubs["markers"].publish(markers.catch_markers(self._readings, self.world.profile, drawn.stamp, throw))
        self._markers_stale, self._next_markers = False, now + MARKER_PERIOD_S

    def spin(self) -> None:
        """Serve until shutdown; exits with FAULT_STATUS if one of the node's threads failed."""
        rospy.spin()
        self._scripts.close()
        if self._ledger is not None:
            self._ledger.note(self.world, "end", force=True)
            self._ledger.close()
        self.world.scene.close()
        if self._threads.failed:
            sys.exit(FAULT_STATUS)
