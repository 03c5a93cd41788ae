#!/usr/bin/env python3
"""rostest checks of throw_sim: responses match the topics, refusals keep the arm, a catch brings a new throw."""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Pose as PoseMsg
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, Float64MultiArray, UInt32
from ur10_catch.srv import MoveJoints, MovePose

from ur10_catch.game.reach import Reach
from ur10_catch.game.throws import Throw
from ur10_catch.robot import kinematics
from ur10_catch.robot.bullet import BulletScene
from ur10_catch.ros import conversions, params
from ur10_catch.ros.sim_node import REFUSAL_LOG_PERIOD_S

TIMEOUT_S = 20.0


class Topics:
    """Latest message per topic, with a wait for the next one."""

    def __init__(self, kinds: dict):
        self.cond = threading.Condition()
        self.msgs, self.counts = {}, {}
        for topic, kind in kinds.items():
            rospy.Subscriber(topic, kind, self._store(topic), queue_size=1)

    def _store(self, topic):
        def store(msg):
            with self.cond:
                self.msgs[topic] = msg
                self.counts[topic] = self.counts.get(topic, 0) + 1
                self.cond.notify_all()
        return store

    def mark(self) -> dict:
        """How many messages each topic has had so far, for ``next(..., since=mark)``."""
        with self.cond:
            return dict(self.counts)

    def next(self, topic, predicate=lambda msg: True, since=None):
        """The latest message on ``topic`` received after ``since`` (default: now) satisfying ``predicate``."""
        with self.cond:
            start = (self.counts if since is None else since).get(topic, 0)
            ok = self.cond.wait_for(lambda: self.counts.get(topic, 0) > start and predicate(self.msgs[topic]),
                                    timeout=TIMEOUT_S)
            assert ok, f"no fitting message on {topic} within {TIMEOUT_S} s"
            return self.msgs[topic]

    def latest(self, topic):
        """The latest message on a latched ``topic`` (waiting for the first one)."""
        return self.next(topic, since={})


class SimServices(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_checks")
        for name in ("move_j_pose", "move_joints", "new_throw"):
            rospy.wait_for_service(name, timeout=TIMEOUT_S)
        cls.move_j_pose = rospy.ServiceProxy("move_j_pose", MovePose)
        cls.move_joints = rospy.ServiceProxy("move_joints", MoveJoints)
        cls.topics = Topics({"distance_error": Float64, "angular_error": Float64, "caught": Bool,
                             "joint_states": JointState, "throw_id": UInt32, "debug/throw": Float64MultiArray})

    def test_response_errors_match_published_errors(self):
        target = PoseMsg()
        target.position.x, target.position.y, target.position.z = 0.1, 0.6, 0.9
        target.orientation.x, target.orientation.y, target.orientation.z, target.orientation.w = 1, 0, 0, 0
        response = self.move_j_pose(target, 0.0)
        self.assertTrue(response.success, response.message)
        self.assertGreater(response.duration, 0.0)
        distance = self.topics.next("distance_error").data
        angle = self.topics.next("angular_error").data
        self.assertAlmostEqual(distance, response.distance_error, places=9)
        self.assertAlmostEqual(angle, response.angular_error, places=9)
        self.assertAlmostEqual(response.pose.position.y, 0.6, places=6)

    def test_refused_move_leaves_joint_states_unchanged(self):
        before = self.topics.next("joint_states").position
        target = PoseMsg()
        target.position.x = float("nan")
        target.orientation.w = 1.0
        response = self.move_j_pose(target, 0.0)
        self.assertFalse(response.success)
        self.assertIn("NaN", response.message)
        past = self.move_joints([7.0, -1.57, 1.6, 0.0, 0.0, 0.0], 0.0)   # beyond +-2 pi: refused by URSim too
        self.assertFalse(past.success)
        self.assertIn("outside the joint limits", past.message)
        after = self.topics.next("joint_states").position
        np.testing.assert_allclose(after, before, atol=1e-12)

    def test_a_burst_of_refusals_is_logged_once_and_counted_in_the_next_line(self):
        lines = []
        rosout = rospy.Subscriber("/rosout", Log, lambda m: lines.append(m.msg)
                                  if m.name.endswith("throw_sim") and m.msg.startswith("move ") else None)
        deadline = time.monotonic() + TIMEOUT_S
        while rosout.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(REFUSAL_LOG_PERIOD_S + 0.2)     # earlier tests' refusals are a period behind
        nan = PoseMsg()
        nan.position.x, nan.orientation.w = float("nan"), 1.0
        for _ in range(5):
            self.assertFalse(self.move_j_pose(nan, 0.0).success)
        time.sleep(0.5)
        self.assertEqual(len(lines), 1, lines)
        self.assertIn("NaN", lines[0])
        time.sleep(REFUSAL_LOG_PERIOD_S)
        self.assertFalse(self.move_j_pose(nan, 0.0).success)
        while len(lines) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        rosout.unregister()
        self.assertEqual(len(lines), 2, lines)
        self.assertTrue(lines[1].endswith("(4 more since the last logged)"), lines[1])

    def test_extreme_requests_are_refused_and_the_node_keeps_serving(self):
        far = PoseMsg()
        far.position.x, far.orientation.w = 1e300, 1.0
        for service in (self.move_j_pose, rospy.ServiceProxy("move_l", MovePose)):
            response = service(far, 0.0)
            self.assertFalse(response.success)
            self.assertIn("unreachable", response.message)
        self.assertFalse(self.move_joints([0.0] * 6, 1e-300).success)
        self.assertFalse(self.move_joints([0.0] * 6, 1e9).success)
        self.assertFalse(self.move_joints([1e308] * 6, 0.0).success)
        here = list(self.topics.latest("joint_states").position)
        self.assertTrue(self.move_joints(here, 0.0).success)   # still serving

    def test_concurrent_requests_are_served_one_at_a_time(self):
        """Clients in four threads alternate two targets; each response shows its own target reached."""
        start = np.array(self.topics.latest("joint_states").position)
        targets = [start + [0.1, 0.0, 0.0, 0.0, 0.0, 0.0], start + [-0.1, 0.05, 0.0, 0.0, 0.0, 0.0]]
        mismatches, lock = [], threading.Lock()

        def client(k):
            proxy = rospy.ServiceProxy("move_joints", MoveJoints)
            for i in range(5):
                target = targets[(k + i) % 2]
                response = proxy(list(target), 0.0)
                reached = kinematics.forward(target)[:3, 3]
                got = conversions.pose_from_msg(response.pose).position
                if not response.success or np.linalg.norm(reached - got) > 1e-9:
                    with lock:
                        mismatches.append((k, i, response.message))

        threads = [threading.Thread(target=client, args=(k,)) for k in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=TIMEOUT_S)
        self.assertEqual(mismatches, [])

    def test_move_onto_revealed_throw_is_caught_and_a_new_throw_follows(self):
        throw_id = self.topics.latest("throw_id").data
        revealed = self.topics.latest("debug/throw").data
        throw = Throw.from_array(revealed)
        scene = BulletScene()
        profile = params.profile("/throw_sim/")
        options = Reach(scene, profile=profile).options(throw, q_ref=self.topics.next("joint_states").position)
        scene.close()
        self.assertTrue(options, "the simulation handed out a throw with no catch configuration")
        response, mark = None, self.topics.mark()
        for option in options:
            response = self.move_joints(list(option.joints), 0.0)
            if response.success:
                break
        self.assertTrue(response.success, response.message)
        self.assertTrue(response.caught, f"{response.distance_error} m, {response.angular_error} deg")
        self.assertLess(response.distance_error, 0.05)
        self.assertLess(response.angular_error, 5.0)
        new_id = self.topics.next("throw_id", lambda msg: msg.data > throw_id, since=mark).data
        self.assertEqual(new_id, throw_id + 1)
        new_throw = self.topics.next("debug/throw", since=mark).data
        self.assertFalse(np.allclose(new_throw, revealed))
        self.assertFalse(self.topics.next("caught").data)
        new_distance = self.topics.next("distance_error").data
        self.assertNotAlmostEqual(new_distance, response.distance_error, places=6)
        conversions.pose_from_msg(response.pose)  # the response pose converts back to a core pose


if __name__ == "__main__":
    rostest.rosrun("ur10_catch", "sim_services", SimServices)
