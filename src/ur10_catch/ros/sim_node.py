"""The simulation node: a PyBullet UR10 with a hidden throw, moved through services."""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass

import rospy
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, Float64MultiArray, UInt32
from std_srvs.srv import Trigger, TriggerResponse

from ur10_catch.srv import MoveJoints, MoveJointsResponse, MovePose, MovePoseResponse

from ..bullet import BulletScene
from ..feedback import Feedback, MoveResult
from ..throws import Throw
from ..transforms import Pose
from ..world import World
from . import conversions, params


@dataclass(frozen=True)
class _State:
    """What the topics carry, captured under the lock and published outside it."""

    feedback: Feedback
    joints: tuple
    pose: Pose
    throw_id: int
    throw: Throw


class ThrowSimNode:
    """The catch game over ROS. Moves are served one at a time; state goes out on latched topics.

    Publishers (latched; published after every change and republished at ~publish_rate):
        /distance_error (std_msgs/Float64, m), /angular_error (std_msgs/Float64, deg),
        /caught (std_msgs/Bool), /throw_id (std_msgs/UInt32: throws drawn so far),
        /joint_states (sensor_msgs/JointState, rad), /ee_pose (geometry_msgs/PoseStamped, base_link),
        /debug/throw (std_msgs/Float64MultiArray [x0, y0, z0, vx, vy, vz]; only with ~reveal_throw).
    Services:
        /move_j_pose, /move_l (ur10_catch/MovePose), /move_joints (ur10_catch/MoveJoints),
        /new_throw (std_srvs/Trigger).
    Parameters: ~seed (int, -1 random), ~gui, ~real_time, ~publish_rate (Hz), ~catch_pause (s),
        ~reveal_throw, ~throw_x_range, ~throw_y_range, ~throw_z_range (m), ~speed_range (m/s),
        ~down_angle_range, ~lateral_angle_range (deg), ~gravity (m/s^2), ~distance_threshold (m),
        ~angle_threshold (deg).
    """

    def __init__(self):
        self.options = params.sim_options()
        gui = self.options.gui and bool(os.environ.get("DISPLAY"))
        if self.options.gui and not gui:
            rospy.logwarn("~gui is set but there is no DISPLAY: running headless")
        self.world = World(params.sim_config(), BulletScene(gui=gui), animate=gui and self.options.real_time)
        self._lock = threading.Lock()
        self._pubs = self._advertise()
        rospy.Service("move_j_pose", MovePose, lambda req: self._move_pose(req, self.world.move_j_pose))
        rospy.Service("move_l", MovePose, lambda req: self._move_pose(req, self.world.move_l))
        rospy.Service("move_joints", MoveJoints, self._move_joints)
        rospy.Service("new_throw", Trigger, self._new_throw)
        self._wake = threading.Event()
        self._rethrow = None          # (due monotonic s, caught throw id, catches) after a catch
        self._rethrow_logged = False
        with self._lock:
            self._changed()
        threading.Thread(target=self._publish_loop, name="state_publisher", daemon=True).start()
        rospy.loginfo("throw_sim ready: throw %d, distance error %.3f m, angular error %.1f deg",
                      self.world.throws, self.world.feedback.distance_error_m,
                      self.world.feedback.angular_error_deg)

    def _advertise(self) -> dict:
        def latched(topic, kind):
            return rospy.Publisher(topic, kind, queue_size=1, latch=True)
        pubs = {"distance": latched("distance_error", Float64), "angle": latched("angular_error", Float64),
                "caught": latched("caught", Bool), "throw_id": latched("throw_id", UInt32),
                "joints": latched("joint_states", JointState), "pose": latched("ee_pose", PoseStamped)}
        if self.options.reveal_throw:
            pubs["throw"] = latched("debug/throw", Float64MultiArray)
        return pubs

    def _move_pose(self, request, move) -> MovePoseResponse:
        result = self._serve(lambda: move(conversions.pose_from_msg(request.target), request.speed_scale))
        return conversions.fill_response(MovePoseResponse(), result)

    def _move_joints(self, request) -> MoveJointsResponse:
        result = self._serve(lambda: self.world.move_joints(request.positions, request.speed_scale))
        return conversions.fill_response(MoveJointsResponse(), result)

    def _serve(self, move) -> MoveResult:
        with self._lock:
            catches = self.world.catches
            result = move()
            self._changed()
            if not result.success:
                rospy.loginfo("move %d %s", self.world.moves, result.message)
            elif self.world.catches > catches:   # this move made the catch (not a touch of a caught throw)
                self._on_catch()
        return result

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

    def _new_throw(self, _request) -> TriggerResponse:
        with self._lock:
            self.world.new_throw()
            self._changed()
            f = self.world.feedback
        return TriggerResponse(True, f"throw {self.world.throws}: distance error {f.distance_error_m:.3f} m, "
                                     f"angular error {f.angular_error_deg:.1f} deg")

    def _changed(self) -> None:
        """Capture the state for the topics and wake the publisher (call with the lock held)."""
        w = self.world
        self._state = _State(w.feedback, tuple(w.joints), w.pose, w.throws, w.throw)
        self._wake.set()

    def _publish_loop(self) -> None:
        """The housekeeping thread: publish at once after every change and at ~publish_rate otherwise,
        and draw the next throw after a catch's pause; services never wait on it."""
        period, published_throw = 1.0 / self.options.publish_rate_hz, None
        while not rospy.is_shutdown():
            pending = self._rethrow
            wait = period if pending is None else min(period, max(pending[0] - time.monotonic(), 0.0))
            self._wake.wait(timeout=wait)
            self._wake.clear()
            self._rethrow_if_due()
            with self._lock:
                state = self._state
            try:
                self._publish(state, reveal=state.throw_id != published_throw)
            except rospy.ROSException:    # the topics close as rospy shuts down (Ctrl-C): end quietly
                if rospy.is_shutdown():
                    return
                raise
            published_throw = state.throw_id

    def _publish(self, state: _State, reveal: bool) -> None:
        f, now = state.feedback, rospy.Time.now()
        # /throw_id first: whatever a client receives on the other topics after a new id is of the new throw.
        self._pubs["throw_id"].publish(UInt32(state.throw_id))
        self._pubs["distance"].publish(Float64(f.distance_error_m))
        self._pubs["angle"].publish(Float64(f.angular_error_deg))
        self._pubs["caught"].publish(Bool(f.caught))
        self._pubs["joints"].publish(conversions.joint_state(state.joints, now))
        self._pubs["pose"].publish(conversions.pose_stamped(state.pose, now))
        if reveal and "throw" in self._pubs:
            self._pubs["throw"].publish(conversions.throw_msg(state.throw))

    def spin(self) -> None:
        rospy.spin()
        self.world.scene.close()
