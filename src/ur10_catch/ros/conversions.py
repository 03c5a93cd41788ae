"""Message <-> core-type conversions, in one place (the pattern of moveit_commander.conversions)."""

from __future__ import annotations

import re

import numpy as np
from geometry_msgs.msg import Pose as PoseMsg
from geometry_msgs.msg import PoseStamped, TransformStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header
from tf2_msgs.msg import TFMessage

from ur10_catch.msg import Feedback as FeedbackMsg

from ..game.feedback import REFUSED_PREFIX, Feedback, MoveResult
from ..game.throws import Throw
from ..robot.kinematics import BASE_FRAME, JOINT_NAMES
from ..robot.transforms import Pose

FRAME = BASE_FRAME


def pose_from_msg(msg: PoseMsg) -> Pose:
    """A core Pose from geometry_msgs/Pose (not validated: the world refuses NaN and zero quaternions)."""
    p, q = msg.position, msg.orientation
    return Pose(np.array([p.x, p.y, p.z], dtype=float), np.array([q.x, q.y, q.z, q.w], dtype=float))


def pose_to_msg(pose: Pose) -> PoseMsg:
    """geometry_msgs/Pose from a core Pose."""
    return set_pose_msg(PoseMsg(), pose)


def set_pose_msg(msg: PoseMsg, pose: Pose) -> PoseMsg:
    """Write a core Pose into a geometry_msgs/Pose, in place (every move's request and response carry one:
    setting the fields from tolist takes a quarter of the time of messages made with keywords and a float()
    per value); a position that is not 3 values or a quaternion that is not 4 raises ValueError."""
    p, q = msg.position, msg.orientation
    p.x, p.y, p.z = np.asarray(pose.position, dtype=float).tolist()
    q.x, q.y, q.z, q.w = np.asarray(pose.orientation, dtype=float).tolist()
    return msg


def pose_stamped(pose: Pose, stamp) -> PoseStamped:
    """tool0's pose as geometry_msgs/PoseStamped in base."""
    return PoseStamped(header=Header(stamp=stamp, frame_id=FRAME), pose=pose_to_msg(pose))


# /joint_states' name orders: the URDF's (base to wrist 3), or the UR driver's (alphabetical, elbow first)
JOINT_ORDERS = {"urdf": JOINT_NAMES, "driver": tuple(sorted(JOINT_NAMES))}


def joint_state(joints, stamp, names=JOINT_NAMES) -> JointState:
    """sensor_msgs/JointState (rad) of ``joints`` (URDF order), its names and positions in the order ``names``."""
    position = [float(joints[JOINT_NAMES.index(n)]) for n in names]
    return JointState(header=Header(stamp=stamp, frame_id=FRAME), name=list(names), position=position,
                      velocity=[], effort=[])


def joints_of(msg: JointState) -> np.ndarray:
    """The positions (rad) of a sensor_msgs/JointState in the URDF's joint order, read by name."""
    by_name = dict(zip(msg.name, msg.position))
    return np.array([by_name[n] for n in JOINT_NAMES], dtype=float)


TCP_FRAME = "tool0_controller"   # the UR driver's name for the controller's own TCP


def tcp_tf(pose: Pose, stamp) -> TFMessage:
    """The UR driver's /tf message: one transform, base -> tool0_controller (the TCP pose, m, in base)."""
    t = TransformStamped(header=Header(stamp=stamp, frame_id=FRAME), child_frame_id=TCP_FRAME)
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = pose.position.tolist()
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = pose.orientation.tolist()
    return TFMessage(transforms=[t])


# An executed move's warning (URSim's motion rules) follows its message in a response: "moved; a real UR10 ..."
WARNING_SEPARATOR = "; "


def fill_response(response, result: MoveResult):
    """Fill a MovePose or MoveJoints response from a core MoveResult."""
    response.success = result.success
    response.message = f"{result.message}{WARNING_SEPARATOR}{result.warning}" if result.warning else result.message
    response.distance_error = result.feedback.distance_error_m
    response.angular_error = result.feedback.angular_error_deg
    response.caught = result.feedback.caught
    response.pose = pose_to_msg(result.pose)
    response.duration = result.duration_s
    response.protective_stop = result.protective_stop
    return response


def result_from_response(response) -> MoveResult:
    """A core MoveResult from a MovePose or MoveJoints response (joints are not in the response)."""
    feedback = Feedback(response.distance_error, response.angular_error, response.caught)
    reason, warning = "", ""
    if response.success:
        warning = response.message.partition(WARNING_SEPARATOR)[2]
    else:   # the wire holds the message alone: "refused: <reason>"
        reason = response.message
        reason = reason[len(REFUSED_PREFIX):] if reason.startswith(REFUSED_PREFIX) else reason
    return MoveResult(response.success, feedback, pose_from_msg(response.pose), np.full(len(JOINT_NAMES), np.nan),
                      response.duration, reason, warning, response.protective_stop)


def throw_msg(throw: Throw) -> Float64MultiArray:
    """/debug/throw: [x0, y0, z0, vx, vy, vz], launch point in m and velocity in m/s, base."""
    return Float64MultiArray(data=[float(v) for v in throw.as_array()])


def feedback_msg(throw_id: int, feedback: Feedback, pose: Pose, stamp) -> FeedbackMsg:
    """/feedback: the errors (m, deg), caught and tool0's pose in base, stamped with the change's time."""
    return FeedbackMsg(header=Header(stamp=stamp, frame_id=FRAME), throw_id=int(throw_id),
                       distance_error=float(feedback.distance_error_m), angular_error=float(feedback.angular_error_deg),
                       caught=bool(feedback.caught), tool_pose=pose_to_msg(pose))


NEW_THROW_ANSWER = re.compile(r"throw (\d+): ")   # /new_throw's message begins with the new throw's number


def new_throw_answer(throw_id: int, feedback: Feedback) -> str:
    """/new_throw's message: the new throw's number (its /throw_id) and its errors."""
    return (f"throw {throw_id}: distance error {feedback.distance_error_m:.3f} m, "
            f"angular error {feedback.angular_error_deg:.1f} deg")


def throw_of_new_throw_answer(message: str) -> int:
    """The /throw_id of the throw a /new_throw answer drew (new_throw_answer's format)."""
    match = NEW_THROW_ANSWER.match(message)
    if match is None:
        raise ValueError(f"not an answer of /new_throw: {message!r}")
    return int(match[1])
