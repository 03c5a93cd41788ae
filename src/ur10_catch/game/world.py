"""The catch game: the arm, the current hidden throw, the simulated clock and the counters.

Every move is planned and checked along its whole path before the arm moves; a refused move returns a
MoveResult with success False and leaves the world exactly as it was. What is refused is the profile's
motion rules' (``SimConfig.motion_rules``, else ``Profile.motion``): under URSim's (coursework) a path through
the floor or the arm's own links, or with the elbow beyond +-pi, is executed, its MoveResult carrying a
warning, and counted in ``would_have_hit``; under a real UR10's (``REAL``) the arm stops before the first such
contact, a protective stop (``protective_stops``), and ``robot`` (game.robot_state) refuses every move until
it is unlocked. The robot's speed slider scales every move's duration.

Sensor noise (SimConfig.noise) is drawn per throw from a stream seeded by (seed, throw index): throw k of a
seeded simulation reads the same noise wherever it is replayed (the ROS node, the bench's workers).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from ..exceptions import MoveRefused, ProtectiveStop
from ..robot import kinematics
from ..robot.bullet import BulletScene
from ..robot.kinematics import JOINT_NAMES, Ur10Model
from ..robot.motion import MoveTiming, Plan, plan_joint_move, plan_linear_move, plan_pose_move
from ..robot.motion_rules import HAZARD_KINDS, Hazard
from ..robot.transforms import Pose, checked_pose
from .feedback import Feedback, MoveResult
from .reach import Reach
from .robot_state import RobotState
from .sim_config import SimConfig
from .throws import Throw, ThrowSampler


class World:
    """A UR10 in PyBullet playing the catch game; the throw stays hidden behind ``feedback``."""

    def __init__(self, config: SimConfig = SimConfig(), scene: BulletScene | None = None,
                 model: Ur10Model = kinematics.UR10, animate: bool = False,
                 sleep: Callable[[float], None] = time.sleep, first_throw: Throw | None = None,
                 first_index: int = 0):
        """``first_throw``: start with this throw instead of drawing one (the bench replays suites);
        ``first_index``: that throw's index in its seeded sequence (it picks the throw's noise stream)."""
        self.config = config
        self.model = model
        self.scene = scene or BulletScene()
        self.profile = config.profile
        self.motion = config.motion_rules or self.profile.motion
        self.robot = RobotState()      # the controller's modes, program and speed slider
        self._move_model = self.motion.joint_model(model)   # the joint limits moves are planned in
        self.reach = Reach(self.scene, model, config.reach, self.profile, catch=lambda: self.config.catch)
        self.sampler = ThrowSampler(self.profile, np.random.default_rng(config.seed), self._acceptable)
        self._noise_entropy = config.seed if config.seed is not None else np.random.SeedSequence().entropy
        self._noise_rng: np.random.Generator | None = None
        self._first_index = first_index
        self.animate = animate
        self._sleep = sleep
        self.joints = np.array(config.start_joints_rad, dtype=float)
        self._pose_key = None          # the joints (bytes) that the cached pose belongs to
        self.scene.set_joints(self.joints)
        self.sim_time_s = 0.0
        self.moves = 0
        self.refused = 0
        # Moves executed that a real UR10 would have hit (the floor, its own links) or stopped at (the elbow
        # beyond +-pi), by kind (motion_rules.HAZARD_KINDS): a move counts once per kind.
        self.would_have_hit = dict.fromkeys(HAZARD_KINDS, 0)
        self.protective_stops = 0      # moves a real UR10's rules stopped at a contact (motion rules REAL)
        self.catches = 0
        self.throws = 0
        self._throw: Throw = None
        self.feedback: Feedback = None
        self.new_throw(first_throw)

    @property
    def pose(self) -> Pose:
        """tool0 in base at the current joints (forward kinematics once per joints: a copy of the cached
        pose, so a caller changing its arrays changes nothing here)."""
        key = self.joints.tobytes()
        if self._pose_key != key:
            self._pose_key, self._pose = key, Pose.from_matrix(kinematics.forward(self.joints, self.model))
        return Pose(self._pose.position.copy(), self._pose.orientation.copy())

    @property
    def throw(self) -> Throw:
        """The hidden throw: for the bench's after-the-fact records and ~reveal_throw only."""
        return self._throw

    def new_throw(self, throw: Throw | None = None) -> Feedback:
        """Start a new throw (drawn, or the one given) and return the feedback for it."""
        self._throw = throw if throw is not None else self.sampler.sample()
        self._throw_caught = False
        self._noise_rng = self._noise_stream(self._first_index + self.throws)
        self.throws += 1
        self.feedback = self.measure(self.pose)
        return self.feedback

    def measure(self, pose: Pose) -> Feedback:
        """The current throw's feedback for tool0 at ``pose`` as the controller is told it: the profile's
        errors plus the sensor noise, ``caught`` decided on the true errors (the catch rule)."""
        true = self.profile.measure(self._throw, pose, self.config.catch)
        if self._noise_rng is None:
            return true
        noise = self._noise_rng.normal(size=2) * (self.config.noise.distance_m, self.config.noise.angle_deg)
        return Feedback(true.distance_error_m + float(noise[0]), true.angular_error_deg + float(noise[1]), true.caught)

    def _noise_stream(self, index: int) -> np.random.Generator | None:
        """Throw ``index``'s noise generator (None without noise: exact readings draw nothing)."""
        if not self.config.noise.enabled:
            return None
        return np.random.default_rng(np.random.SeedSequence(self._noise_entropy, spawn_key=(index,)))

    def advance(self, seconds: float) -> None:
        """Let ``seconds`` (s) of simulated time pass with the arm still (a URScript sleep); raises MoveRefused,
        the clock as it was, for a time that is not finite, negative or over MotionConfig.max_sleep_s."""
        limit = self.config.motion.max_sleep_s
        if not 0.0 <= seconds <= limit:
            raise MoveRefused(f"a sleep must be 0 to {limit:g} s (the simulated clock stays finite), got {seconds:g} s")
        self.sim_time_s += seconds

    def evaluate_pose(self, position, orientation) -> Feedback:
        """The course's ``ball_traj`` rule: the errors at the pose *asked about* (the arm does not move);
        a catch there is counted and a new throw drawn at once, the answer carrying the errors just computed.
        Raises MoveRefused for a pose that is not one (NaN, infinite, zero quaternion)."""
        feedback = self.measure(checked_pose(position, orientation))
        if feedback.caught:
            self.catches += not self._throw_caught    # a throw the arm has caught already is not counted twice
            self.new_throw()
        return feedback

    def judge_distance_only(self, distance_only: bool) -> None:
        """The course's mode, chosen at run time as the staff's ball_traj node asked it: catch on the distance
        alone (True) or on the distance and the angle (False). From the next reading on."""
        self.config = replace(self.config, catch=replace(self.config.catch, distance_only=bool(distance_only)))

    def _acceptable(self, throw: Throw) -> bool:
        """A throw worth handing out: not already caught where the arm stands, and catchable."""
        return (not self.profile.measure(throw, self.pose, self.config.catch).caught
                and self.reach.is_catchable(throw))

    def move_joints(self, positions, speed_scale: float = 0.0, timing: MoveTiming | None = None) -> MoveResult:
        """Joint-space move to ``positions`` (rad, URDF joint order); ``timing``: URScript's a, v, t."""
        def plan() -> Plan:
            q = np.asarray(positions, dtype=float).reshape(-1)
            if q.shape != (len(JOINT_NAMES),):
                raise MoveRefused(f"expected {len(JOINT_NAMES)} joint positions, got {q.size}")
            if not np.all(np.isfinite(q)):
                raise MoveRefused("the joint positions contain NaN or infinite values")
            return plan_joint_move(self.joints, q, self.config.motion, self._move_model, speed_scale, timing)
        return self._execute(plan)

    def move_j_pose(self, target: Pose, speed_scale: float = 0.0, timing: MoveTiming | None = None) -> MoveResult:
        """IK to the tool0 pose, then a joint-space move; ``timing``: URScript's a, v, t."""
        return self._execute(lambda: plan_pose_move(
            self.joints, _checked(target), self.config.motion, self._move_model, speed_scale, timing))

    def move_l(self, target: Pose, speed_scale: float = 0.0, timing: MoveTiming | None = None) -> MoveResult:
        """tool0 along a straight line to the pose; ``timing``: URScript's a, v, t."""
        return self._execute(lambda: plan_linear_move(
            self.joints, self.pose, _checked(target), self.config.motion, self._move_model, speed_scale, timing))

    def _execute(self, plan: Callable[[], Plan]) -> MoveResult:
        """Plan, check and run one move. What the request caused (a robot that may not move, a pose out of
        reach, a timing past the limits, a collision) each planner and rule raises as MoveRefused with its
        reason, the world as it was; a protective stop runs the path up to the contact. Any other error is a
        bug of ours and comes out as it is."""
        self.moves += 1
        try:
            self.robot.check()
            chosen = plan()
            duration_s = chosen.duration_s / self.robot.speed_slider
            self._check_duration(duration_s)
            executed_with = self.motion.judge(self._check_path(chosen.path))
        except ProtectiveStop as stop:
            return self._stop_before(chosen.path, duration_s, stop)
        except MoveRefused as refusal:
            self.refused += 1
            return self._result(False, 0.0, reason=refusal.reason)
        self._run(chosen.path, duration_s)
        for kind in {h.kind for h in executed_with}:
            self.would_have_hit[kind] += 1
        warning = "a real UR10 would have stopped: " + "; ".join(h.text for h in executed_with) if executed_with else ""
        return self._result(True, duration_s, warning=warning)

    def _run(self, path: np.ndarray, duration_s: float) -> None:
        """The arm along ``path`` (n x 6 rad) in ``duration_s``: the clock, the pose's feedback, a catch there
        counted once."""
        if self.animate:
            self._play(path, duration_s)
        self.joints = path[-1].copy()
        self.scene.set_joints(self.joints)
        self.sim_time_s += duration_s
        self.feedback = self.measure(self.pose)
        if self.feedback.caught and self.config.catch.on_move and not self._throw_caught:   # caught once
            self.catches += 1
            self._throw_caught = True

    def _stop_before(self, path: np.ndarray, duration_s: float, stop: ProtectiveStop) -> MoveResult:
        """A protective stop: the arm runs to the last sample before the contact (within one sample of it)
        and stays; the robot is protective-stopped. Not a success: the move did not reach its goal. Its time
        is the move's in proportion to the samples run (the path's samples are evenly spaced along it, not
        in time: a stop's time is approximate)."""
        last = max(stop.index - 1, 0)
        taken_s = duration_s * last / max(1, len(path) - 1)
        self._run(path[:last + 1], taken_s)
        self.protective_stops += 1
        self.robot.protective_stop(stop.reason)
        return self._result(False, taken_s, reason=stop.reason, protective_stop=True)

    def _check_duration(self, duration_s: float) -> None:
        limit = self.config.motion.max_move_s
        if not duration_s <= limit:     # NaN and inf too
            raise MoveRefused(f"the move would take {duration_s:g} s, over the limit of {limit:g} s a move "
                              "(the simulated clock stays finite: a smaller t, or larger a and v)")

    def _check_path(self, path: np.ndarray) -> list:
        """What a real UR10 would meet on ``path`` (n x 6, rad): the first collision (the floor or its own
        links), then the elbow beyond ur_description's limits (Hazard, for the motion rules to judge)."""
        hazards = []
        hit = self.scene.first_collision(path)
        if hit is not None:
            index, contact = hit
            kind = "floor" if "floor" in (contact.link_a, contact.link_b) else "self"
            hazards.append(Hazard(kind, f"collision {_where(index, path)}: {contact.link_a} with {contact.link_b}",
                                  index))
        elbow, lower, upper = path[:, 2], self.model.lower[2], self.model.upper[2]
        beyond = (elbow < lower) | (elbow > upper)
        if beyond.any():
            index = int(np.argmax(beyond))
            hazards.append(Hazard("elbow", f"the elbow at {elbow[index]:.3f} rad {_where(index, path)}, beyond "
                                           f"ur_description's [{lower:.4f}, {upper:.4f}] rad", index))
        return hazards

    def _play(self, path: np.ndarray, duration_s: float) -> None:
        pause = duration_s / max(1, len(path) - 1)
        for q in path[1:]:
            self.scene.set_joints(q)
            self._sleep(pause)

    def _result(self, success: bool, duration_s: float, reason: str = "", warning: str = "",
                protective_stop: bool = False) -> MoveResult:
        """The move's outcome as the world stands after it: executed, or refused (or stopped) for ``reason``."""
        return MoveResult(success, self.feedback, self.pose, self.joints.copy(), duration_s, reason, warning,
                          protective_stop)


def _where(index: int, path: np.ndarray) -> str:
    return "at the goal" if index == len(path) - 1 else f"at {100 * index / (len(path) - 1):.0f}% of the path"


def _checked(target: Pose) -> Pose:
    return checked_pose(target.position, target.orientation)
