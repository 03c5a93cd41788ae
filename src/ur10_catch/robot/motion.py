"""Time-parameterised joint and Cartesian paths, planned before the arm moves (rad, m, s).

Timing follows a UR controller: a trapezoidal profile at the leading axis (movej) or along the tool path
(movel), scaled by ``speed_scale`` and slowed wherever a joint would exceed its velocity limit. A
``MoveTiming`` sets URScript's own ``a``, ``v`` and ``t`` for one move instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import MotionConfig
from ..exceptions import MoveRefused
from . import kinematics, workspace
from .kinematics import Ur10Model
from .transforms import Pose, rotation_angle, slerp


@dataclass(frozen=True)
class MoveTiming:
    """URScript's ``a``, ``v`` and ``t`` of one move; None keeps the MotionConfig default times speed_scale.

    movej: ``speed`` rad/s and ``accel`` rad/s^2 of the leading joint; movel: m/s and m/s^2 of the tool
    along its line (its rotation keeps the configured bound). ``duration_s``: the move takes this long,
    ignoring speed and accel, but never less than the joint velocity limits allow.
    """

    speed: float | None = None
    accel: float | None = None
    duration_s: float | None = None


@dataclass(frozen=True)
class Plan:
    """A path of joint vectors (n x 6, rad; first = start, last = goal) and its duration (s)."""

    path: np.ndarray
    duration_s: float


def trapezoid_time(distance: float, speed: float, accel: float) -> float:
    """Time (s) to travel ``distance`` from rest to rest at most ``speed`` with ``accel`` (any units)."""
    if distance <= 0.0:
        return 0.0
    if distance >= speed * speed / accel:
        return distance / speed + speed / accel
    return 2.0 * np.sqrt(distance / accel)


def joint_limit_time(path: np.ndarray, model: Ur10Model) -> float:
    """The least time (s) the path needs with each joint at its velocity limit at most.

    Each segment takes at least as long as its slowest joint needs; the segments' times add up.
    """
    steps = np.abs(np.diff(path, axis=0)) / np.array(model.max_velocity)
    return float(np.sum(np.max(steps, axis=1))) if len(steps) else 0.0


def lead_speed_cap(delta: np.ndarray, model: Ur10Model) -> float:
    """The fastest lead-joint speed (rad/s) of a synchronous joint move with joint travels ``delta`` (rad)
    at which no joint exceeds its velocity limit (scalar math: numpy's elementwise operations, in its order)."""
    delta = [abs(d) for d in np.asarray(delta, dtype=float).reshape(-1).tolist()]
    if any(d != d for d in delta):   # NaN: left to numpy's own propagation
        return _lead_speed_cap_numpy(np.asarray(delta), model)
    lead = max(delta)
    caps = [v * lead / d for v, d in zip(model.max_velocity, delta) if d > 0.0]
    return min(caps) if caps else np.inf


def _lead_speed_cap_numpy(delta: np.ndarray, model: Ur10Model) -> float:
    delta = np.abs(delta)
    moving = delta > 0.0
    if not np.any(moving):
        return np.inf
    return float(np.min(np.array(model.max_velocity)[moving] * np.max(delta) / delta[moving]))


def check_speed_scale(speed_scale: float, config: MotionConfig) -> float:
    """0 means the default, 1.0; refuses NaN, inf and values outside config.speed_scale_range."""
    low, high = config.speed_scale_range
    if speed_scale == 0.0:
        return 1.0
    if not np.isfinite(speed_scale) or not low <= speed_scale <= high:
        raise MoveRefused(f"speed_scale must be 0 (the default) or within [{low}, {high}], got {speed_scale}")
    return float(speed_scale)


def check_timing(timing: MoveTiming | None) -> MoveTiming:
    """The timing (None: all defaults); refuses values that are not finite and positive."""
    timing = timing if timing is not None else MoveTiming()
    for name in ("speed", "accel", "duration_s"):
        value = getattr(timing, name)
        if value is not None and not (np.isfinite(value) and value > 0.0):
            raise MoveRefused(f"the move's {name} must be finite and positive, got {value}")
    return timing


def _or_default(value: float | None, default: float) -> float:
    return default if value is None else float(value)


def sampled_segment(q0: np.ndarray, q1: np.ndarray, step_rad: float) -> np.ndarray:
    """Straight joint-space samples from q0 to q1, no joint changing more than ``step_rad`` per step; the last
    is q1 itself (q0 + 1.0 (q1 - q0) can round an ulp past it, and so past a joint limit)."""
    n = max(1, int(np.ceil(np.max(np.abs(q1 - q0)) / step_rad)))
    s = _fractions(n)
    path = q0 + s * (q1 - q0)
    path[-1] = q1
    return path


_FRACTIONS: dict = {}


def _fractions(n: int) -> np.ndarray:
    """np.linspace(0, 1, n + 1) as a column (read-only), made once per n."""
    if n not in _FRACTIONS:
        if len(_FRACTIONS) > 4096:
            _FRACTIONS.clear()
        column = np.linspace(0.0, 1.0, n + 1)[:, None]
        column.flags.writeable = False
        _FRACTIONS[n] = column
    return _FRACTIONS[n]


def densified(path: np.ndarray, step_rad: float) -> np.ndarray:
    """``path`` with joint-space samples added so no joint changes more than ``step_rad`` between checks."""
    pieces = [sampled_segment(a, b, step_rad)[:-1] for a, b in zip(path[:-1], path[1:])]
    return np.vstack([*pieces, path[-1:]])


def plan_joint_move(q0, q1, config: MotionConfig, model: Ur10Model, speed_scale: float = 0.0,
                    timing: MoveTiming | None = None) -> Plan:
    """A movej from q0 to q1 (rad): refused outside the joint limits."""
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    if not model.within_limits(q1):
        raise MoveRefused("the target is outside the joint limits")
    scale = check_speed_scale(speed_scale, config)
    timing = check_timing(timing)
    path = sampled_segment(q0, q1, config.check_step_rad)
    if timing.duration_s is not None:
        return Plan(path, max(timing.duration_s, joint_limit_time(path, model)))
    lead = float(np.max(np.abs(q1 - q0)))
    speed = min(_or_default(timing.speed, config.joint_speed_radps * scale), lead_speed_cap(q1 - q0, model))
    return Plan(path, trapezoid_time(lead, speed, _or_default(timing.accel, config.joint_accel_radps2 * scale)))


def plan_pose_move(q0, target: Pose, config: MotionConfig, model: Ur10Model,
                   speed_scale: float = 0.0, timing: MoveTiming | None = None) -> Plan:
    """A move_j_pose: the IK solution nearest q0, then a movej; refused where no solution exists."""
    q1 = kinematics.nearest_solution(target.matrix(), q0, model)
    if q1 is None:
        raise MoveRefused("the pose is unreachable: no inverse-kinematics solution within the joint limits")
    return plan_joint_move(q0, q1, config, model, speed_scale, timing)


def plan_linear_move(q0, start: Pose, target: Pose, config: MotionConfig, model: Ur10Model,
                     speed_scale: float = 0.0, timing: MoveTiming | None = None) -> Plan:
    """A movel: tool0 on a straight line (orientation slerped), IK at each sample from the last one.

    Refused where a sample has no IK solution (the line leaves the workspace) or the joints jump between
    samples (a wrist flip or a change of arm configuration). Lines certain to leave the workspace are refused
    before the per-sample IK (``_refuse_unsolvable``): the same refusals, only sooner.
    """
    scale = check_speed_scale(speed_scale, config)
    timing = check_timing(timing)
    if not kinematics.in_reach(target.position, model)[0]:
        raise MoveRefused("the pose is unreachable: beyond the arm's length")
    length = float(np.linalg.norm(target.position - start.position))
    turn = rotation_angle(start.matrix()[:3, :3], target.matrix()[:3, :3])
    n = max(1, int(np.ceil(max(length / config.line_step_m, turn / config.line_step_rad))))
    fractions = np.linspace(0.0, 1.0, n + 1)[1:]
    matrices = [line_pose(start, target, s).matrix() for s in fractions]
    _refuse_unsolvable(matrices, fractions, model)
    path = [np.asarray(q0, dtype=float)]
    for s, T in zip(fractions, matrices):
        q = kinematics.nearest_solution(T, path[-1], model)
        if q is None:
            raise MoveRefused(f"the line leaves the workspace at {100 * s:.0f}% of the way")
        if np.max(np.abs(q - path[-1])) > config.max_line_joint_step_rad:
            raise MoveRefused(f"the line passes a singularity (wrist flip) at {100 * s:.0f}% of the way")
        path.append(q)
    path = densified(np.array(path), config.check_step_rad)
    return Plan(path, _linear_duration(length, turn, path, config, model, scale, timing))


def line_pose(start: Pose, target: Pose, s: float) -> Pose:
    """The pose ``s`` (0..1) of the way along movel's line: position interpolated, orientation slerped."""
    position = start.position + s * (target.position - start.position)
    return Pose(position, slerp(start.orientation, target.orientation, s))


def _refuse_unsolvable(matrices: list, fractions: np.ndarray, model: Ur10Model) -> None:
    """Refuses a line some sample of which (4x4 tool0 transforms at ``fractions`` of the way) has no IK
    solution at all, found without following the line: the target's own IK first, then
    ``workspace.may_have_ik`` on every sample at once. The per-sample IK would refuse such a line too, at
    that sample or before it, after solving every sample up to there.
    """
    if len(kinematics.inverse_all(matrices[-1], model)) == 0:
        raise MoveRefused("the line leaves the workspace at its end: the pose is unreachable "
                          "(no inverse-kinematics solution)")
    stacked = np.array(matrices)
    solvable = workspace.may_have_ik(stacked[:, :3, 3], stacked[:, :3, 2], model)
    if not np.all(solvable):
        first = int(np.argmin(solvable))
        raise MoveRefused(f"the line leaves the workspace by {100 * fractions[first]:.0f}% of the way "
                          "(out of the arm's reach there)")


def _linear_duration(length_m: float, turn_rad: float, path: np.ndarray, config: MotionConfig,
                     model: Ur10Model, scale: float, timing: MoveTiming) -> float:
    """A movel's time (s): its trapezoids (or the timing's duration), never below the joint limits' time."""
    if timing.duration_s is not None:
        return max(timing.duration_s, joint_limit_time(path, model))
    speed = _or_default(timing.speed, config.linear_speed_mps * scale)
    accel = _or_default(timing.accel, config.linear_accel_mps2 * scale)
    return max(
        trapezoid_time(length_m, speed, accel),
        trapezoid_time(turn_rad, config.linear_rot_speed_radps * scale, config.linear_rot_accel_radps2 * scale),
        joint_limit_time(path, model),
    )
