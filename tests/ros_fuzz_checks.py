#!/usr/bin/env python3
"""rostest fuzz of throw_sim's move services: hostile requests mixed with valid ones, seeded and bounded.

Through /move_j_pose, /move_l and /move_joints: NaN, +-inf, 1e+-300, huge, zero, tiny and subnormal
quaternions, 0/5/7/100 joints, joints one ulp past their limits and exactly at them, unreachable, floor-diving
and self-colliding targets, speed_scale extremes, and small valid moves. Asserts, per request: it is
answered (no service exception) within CALL_TIMEOUT_S; what the interface forbids is refused; a refusal
leaves the arm where it was (the response's pose, and /joint_states after it); a success ends exactly inside
the joint limits, at the joints or the pose asked for (1e-6 m, 1e-5 rad, the quaternion normalised here).
Then ~concurrent_requests more from 3 client threads at once (answers and successes checked).
Under profile exact (tests/fuzz.test): its strict motion rules refuse the floor and self-collisions, which
coursework's URSim rules execute (tests/ursim_motion.test).
Params: ~requests (int, 2000), ~concurrent_requests (int, 300), ~seed (int, 1).
"""

from __future__ import annotations

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import collections
import concurrent.futures
import threading
import time
import unittest
from dataclasses import dataclass

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Pose as PoseMsg
from sensor_msgs.msg import JointState
from ur10_catch.srv import MoveJoints, MovePose

from ur10_catch.robot import kinematics
from ur10_catch.robot.transforms import Pose, quat_to_matrix
from ur10_catch.ros import conversions

CALL_TIMEOUT_S = 10.0          # per request: longer is a hang
LOWER, UPPER = np.array(kinematics.UR10.lower), np.array(kinematics.UR10.upper)
FOLDED = [0.0, -1.57, 3.0, 0.0, 0.0, 0.0]            # forearm folded onto the upper arm: self-collision
FLOOR = [0.0, 0.6, 0.0, 0.0, 0.0, 0.0]               # upper arm lowered: the wrist in the floor
BAD_SPEEDS = [-1.0, 1e-300, 1e300, float("nan"), float("inf"), -float("inf"), 1e-3, 11.0]
GOOD_SPEEDS = [0.0, 0.0, 0.0, 1.0, 0.5, 2.0, 10.0, 0.01]


@dataclass
class Request:
    """One call: ``service``, its argument, speed_scale; what a success must reach; whether it must fail."""

    label: str
    service: str
    argument: object            # joint list (move_joints) or geometry_msgs/Pose
    speed: float
    joints: np.ndarray | None = None     # move_joints: the joints a success must end at
    target: tuple | None = None          # pose moves: (position m, unit quaternion) a success must reach
    must_refuse: bool = False


def unit_quaternion(q) -> np.ndarray | None:
    """q normalised by hand (scaled by its largest component first); None if zero, NaN or infinite."""
    q = np.asarray(q, dtype=float)
    if not np.all(np.isfinite(q)) or np.max(np.abs(q)) == 0.0:
        return None
    q = q / np.max(np.abs(q))
    return q / np.linalg.norm(q)


def pose_msg(position, quaternion) -> PoseMsg:
    msg = PoseMsg()
    msg.position.x, msg.position.y, msg.position.z = (float(v) for v in position)
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = (float(v) for v in quaternion)
    return msg


class Fuzzer:
    """Seeded hostile and valid requests around the arm's current joints (rad)."""

    def __init__(self, rng: np.random.Generator):
        self.rng = rng

    def request(self, q_now: np.ndarray) -> Request:
        rng = self.rng
        kind = rng.choice(["joints", "pose"], p=[0.45, 0.55])
        request = self.joint_request(q_now) if kind == "joints" else self.pose_request(q_now)
        if rng.random() < 0.15:                   # speed_scale extremes on any request
            request.speed = float(rng.choice(BAD_SPEEDS))
            request.label += "+bad_speed"
            request.must_refuse = True
        elif rng.random() < 0.2:
            request.speed = float(rng.choice(GOOD_SPEEDS))
        return request

    def joint_request(self, q_now: np.ndarray) -> Request:
        rng, q = self.rng, q_now.copy()
        label = str(rng.choice(["small", "small", "small", "random", "at_limit", "past_limit", "nan", "inf",
                                "huge", "tiny", "length", "folded", "floor"]))
        must = label in ("past_limit", "nan", "inf", "huge", "length", "folded", "floor")
        j = int(rng.integers(6))
        if label == "small":
            q = q + rng.uniform(-0.05, 0.05, 6)
        elif label == "random":
            q = rng.uniform(LOWER, UPPER)
        elif label == "at_limit":
            q[j] = UPPER[j] if rng.random() < 0.5 else LOWER[j]
        elif label == "past_limit":
            q[j] = np.nextafter(UPPER[j], np.inf) if rng.random() < 0.5 else np.nextafter(LOWER[j], -np.inf)
        elif label in ("nan", "inf"):
            q[j] = float("nan") if label == "nan" else float(rng.choice([np.inf, -np.inf]))
        elif label == "huge":
            q[j] = float(rng.choice([1e300, -1e300]))
        elif label == "tiny":
            q = rng.choice([1e-300, -1e-300, 5e-324], 6)
        elif label == "length":
            q = rng.uniform(-1.0, 1.0, int(rng.choice([0, 5, 7, 100])))
        elif label in ("folded", "floor"):
            q = np.array(FOLDED if label == "folded" else FLOOR)
        joints = q if len(q) == 6 and np.all(np.isfinite(q)) else None
        return Request(f"joints:{label}", "move_joints", [float(v) for v in q], 0.0, joints=joints,
                       must_refuse=must)

    def pose_request(self, q_now: np.ndarray) -> Request:
        rng = self.rng
        T = kinematics.forward(q_now)
        p, quat = T[:3, 3].copy(), Pose.from_matrix(T).orientation.copy()
        label = str(rng.choice(["small", "small", "small", "turn", "nan", "inf", "huge_position",
                                "tiny_position", "huge_quat", "tiny_quat", "subnormal_quat", "zero_quat",
                                "unreachable", "floor"]))
        must = label in ("nan", "inf", "huge_position", "zero_quat", "unreachable", "floor")
        p_small = p + rng.uniform(-0.03, 0.03, 3)
        if label in ("small", "huge_quat", "tiny_quat", "subnormal_quat"):
            p = p_small
        if label == "turn":
            axis = rng.normal(size=3)
            half = 0.05 * rng.random()
            turn = np.concatenate([np.sin(half) * axis / np.linalg.norm(axis), [np.cos(half)]])
            quat = _quat_product(quat, turn)
        elif label in ("nan", "inf"):
            values = np.concatenate([p, quat])
            values[int(rng.integers(7))] = float("nan") if label == "nan" else float(rng.choice([np.inf, -np.inf]))
            p, quat = values[:3], values[3:]
        elif label == "huge_position":
            p[int(rng.integers(3))] = float(rng.choice([1e300, -1e300]))
        elif label == "tiny_position":
            p = rng.choice([1e-300, -1e-300], 3)
        elif label == "huge_quat":
            quat = quat * float(rng.choice([1e154, 1e200, 1e300]))
        elif label == "tiny_quat":
            quat = quat * float(rng.choice([1e-154, 1e-300]))
        elif label == "subnormal_quat":
            quat = quat * 1e-310
        elif label == "zero_quat":
            quat = np.zeros(4)
        elif label == "unreachable":
            p = rng.normal(size=3)
            p = 2.5 * p / np.linalg.norm(p) + np.array([0.0, 0.0, 0.1273])
        elif label == "floor":
            p = np.array([rng.uniform(-0.6, 0.6), rng.uniform(0.3, 0.8), -rng.uniform(0.05, 0.4)])
        # movel is the costlier plan (IK per sample): mostly for the small moves, where it matters most.
        line = (label in ("small", "turn") and rng.random() < 0.5) or rng.random() < 0.1
        service = "move_l" if line else "move_j_pose"
        unit = unit_quaternion(quat)
        target = (np.array(p, dtype=float), unit) if unit is not None and np.all(np.isfinite(p)) else None
        return Request(f"{service}:{label}", service, pose_msg(p, quat), 0.0, target=target, must_refuse=must)


def _quat_product(a, b) -> np.ndarray:
    """a * b for quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz])


class Client:
    """Persistent proxies for the three move services, each call bounded by CALL_TIMEOUT_S."""

    KINDS = {"move_j_pose": MovePose, "move_l": MovePose, "move_joints": MoveJoints}

    def __init__(self):
        self.proxies = {name: rospy.ServiceProxy(name, kind, persistent=True) for name, kind in self.KINDS.items()}
        self.pool = concurrent.futures.ThreadPoolExecutor(max_workers=1)

    def call(self, request: Request):
        """The response; raises AssertionError on a hang, rospy.ServiceException where the handler failed."""
        future = self.pool.submit(self.proxies[request.service], request.argument, request.speed)
        try:
            return future.result(timeout=CALL_TIMEOUT_S)
        except concurrent.futures.TimeoutError:
            raise AssertionError(f"{request.label}: no answer within {CALL_TIMEOUT_S} s (a hang)") from None
        except rospy.ServiceException:
            self.proxies[request.service].close()   # a failed call drops the persistent connection
            self.proxies[request.service] = rospy.ServiceProxy(
                request.service, self.KINDS[request.service], persistent=True)
            raise

    def close(self) -> None:
        for proxy in self.proxies.values():
            proxy.close()
        self.pool.shutdown(wait=False)


class JointStates:
    """/joint_states, counted, with a wait for a message after a mark."""

    def __init__(self):
        self.cond = threading.Condition()
        self.count, self.position = 0, None
        rospy.Subscriber("joint_states", JointState, self._store, queue_size=10)

    def _store(self, msg: JointState) -> None:
        with self.cond:
            self.count += 1
            self.position = np.array(msg.position)
            self.cond.notify_all()

    def after(self, mark: int, predicate=lambda q: True) -> np.ndarray:
        """The first joints (rad) received after message number ``mark`` that satisfy ``predicate``."""
        with self.cond:
            ok = self.cond.wait_for(lambda: self.count > mark and predicate(self.position), timeout=CALL_TIMEOUT_S)
            assert ok, "no fitting /joint_states message after the move"
            return self.position.copy()


def pose_error(T: np.ndarray, target: tuple) -> tuple:
    """(position error m, rotation angle rad) of transform T against (position, unit quaternion)."""
    R = quat_to_matrix(target[1])
    c = np.clip((np.trace(R.T @ T[:3, :3]) - 1.0) / 2.0, -1.0, 1.0)
    s = np.linalg.norm(R.T @ T[:3, :3] - (R.T @ T[:3, :3]).T) / (2.0 * np.sqrt(2.0))
    return float(np.linalg.norm(T[:3, 3] - target[0])), float(np.arctan2(s, c))


def success_problem(request: Request, response, joints: np.ndarray | None) -> str | None:
    """Why a successful response breaks the contract, or None. ``joints``: the arm's joints after it, if known."""
    if request.must_refuse:
        return "accepted, but the interface forbids it"
    reached = conversions.pose_from_msg(response.pose)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = quat_to_matrix(reached.orientation), reached.position
    if joints is not None:
        if not (np.all(joints >= LOWER) and np.all(joints <= UPPER)):
            return f"ended outside the joint limits: {joints.tolist()}"
        T = kinematics.forward(joints)
    if request.joints is not None:
        if joints is not None and not np.array_equal(joints, request.joints):
            return f"ended at {joints.tolist()}, not at the joints asked for"
        if np.linalg.norm(T[:3, 3] - kinematics.forward(request.joints)[:3, 3]) > 1e-6:
            return "the response's pose is not that of the joints asked for"
    if request.target is not None:
        dp, dr = pose_error(T, request.target)
        if dp > 1e-6 or dr > 1e-5:
            return f"reached a pose {dp:.3g} m, {dr:.3g} rad from the one asked for"
    if not (np.isfinite(response.duration) and response.duration >= 0.0):
        return f"duration {response.duration}"
    return None


def at_pose(pose: Pose):
    """A predicate on joints (rad): whether tool0 is at ``pose`` there (1e-9 m, 1e-8 rad). Orientation too: a
    move that only turns the hand keeps the position, and a republish of the joints before it must not pass."""
    target = (np.asarray(pose.position, dtype=float), np.asarray(pose.orientation, dtype=float))

    def reached(q) -> bool:
        dp, dr = pose_error(kinematics.forward(q), target)
        return dp <= 1e-9 and dr <= 1e-8
    return reached


class FuzzServices(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("fuzz_checks")
        for name in ("move_j_pose", "move_l", "move_joints"):
            rospy.wait_for_service(name, timeout=30.0)
        cls.requests = int(rospy.get_param("~requests", 2000))
        cls.concurrent_requests = int(rospy.get_param("~concurrent_requests", 300))
        cls.seed = int(rospy.get_param("~seed", 1))
        cls.states = JointStates()
        cls.states.after(0)

    def test_1_single_client(self):
        client, fuzzer = Client(), Fuzzer(np.random.default_rng(self.seed))
        problems, tally = [], collections.Counter()
        q_now = self.states.after(0)
        start = time.monotonic()
        try:
            for i in range(self.requests):
                request = fuzzer.request(q_now)
                mark = self.states.count
                response = client.call(request)
                tally[(request.label, response.success)] += 1
                problem = None
                if not (np.isfinite(response.distance_error) and np.isfinite(response.angular_error)):
                    problem = f"non-finite errors {response.distance_error}, {response.angular_error}"
                elif response.success:
                    joints = self.states.after(mark, at_pose(conversions.pose_from_msg(response.pose)))
                    problem = success_problem(request, response, joints)
                    q_now = joints
                else:
                    joints = self.states.after(mark)
                    if not np.array_equal(joints, q_now):
                        problem = f"refused ({response.message}) but /joint_states moved to {joints.tolist()}"
                    elif not np.array_equal(conversions.pose_from_msg(response.pose).position,
                                            kinematics.forward(q_now)[:3, 3]):
                        problem = f"refused ({response.message}) but the response's pose moved"
                    elif "refused" not in response.message:
                        problem = f"refused without a reason: {response.message!r}"
                if problem:
                    problems.append(f"#{i} {request.label} speed={request.speed}: {problem}")
        finally:
            client.close()
        elapsed = time.monotonic() - start
        print(f"fuzz: {self.requests} requests in {elapsed:.1f} s; (label, success): count")
        for key, count in sorted(tally.items()):
            print(f"  {key}: {count}")
        self.assertEqual(problems[:20], [], f"{len(problems)} problems:\n" + "\n".join(problems[:20]))
        self.assertTrue(any(ok for (_, ok) in tally), "no request succeeded: the fuzz tested refusals only")

    def test_2_concurrent_clients(self):
        q_start = self.states.after(0)
        problems, lock = [], threading.Lock()
        per_thread = max(1, self.concurrent_requests // 3)

        def run(k: int) -> None:
            client, fuzzer = Client(), Fuzzer(np.random.default_rng(self.seed + 1 + k))
            try:
                for i in range(per_thread):
                    request = fuzzer.request(q_start)
                    try:
                        response = client.call(request)
                    except (AssertionError, rospy.ServiceException) as error:
                        problem = f"no answer: {error}"
                    else:
                        problem = success_problem(request, response, None) if response.success else None
                    if problem:
                        with lock:
                            problems.append(f"thread {k} #{i} {request.label}: {problem}")
            finally:
                client.close()

        threads = [threading.Thread(target=run, args=(k,)) for k in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=per_thread * CALL_TIMEOUT_S)
        self.assertFalse(any(t.is_alive() for t in threads), "a client thread hangs")
        self.assertEqual(problems[:20], [], f"{len(problems)} problems:\n" + "\n".join(problems[:20]))
        still = Client()   # the node still serves
        try:
            here = self.states.after(self.states.count - 1)
            self.assertTrue(still.call(Request("final", "move_joints", list(here), 0.0)).success)
        finally:
            still.close()


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "fuzz_services", FuzzServices)
