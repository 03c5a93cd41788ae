#!/usr/bin/env python3
"""rostest checks of what a ROS user sees: robot_description, /tf against /ee_pose, /catch_markers against
the errors, /feedback against the plain topics (and a bag of it turned into the plots), RViz under Xvfb."""

import ur10_catch  # noqa: F401  before numpy: the same numbers as the nodes (ur10_catch/__init__.py)

# isort: split
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest
from pathlib import Path

import numpy as np
import rosbag
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped, Quaternion
from geometry_msgs.msg import Pose as PoseMsg
from PIL import Image
from std_msgs.msg import Bool, Float64, Float64MultiArray, UInt32
from ur10_catch.msg import Feedback
from ur10_catch.srv import MovePose
from visualization_msgs.msg import MarkerArray

from ur10_catch.ros import bag
from ur10_catch.viz.screen import no_x_server, screenshot, xvfb

sys.path.insert(0, str(Path(__file__).resolve().parent))
from listeners import descendants, open_listeners, ss_missing  # noqa: E402

TIMEOUT_S = 15.0
REPO = Path(__file__).resolve().parents[1]
SHIM = REPO / "build" / "ws" / "devel" / "lib" / "libur10_catch_loopback.so"
TARGETS = [(0.0, 0.6, 0.7), (0.1, 0.6, 0.7), (0.1, 0.7, 0.6), (-0.1, 0.5, 0.8)]   # tool0 (m, base), hand down
DOWN = Quaternion(1.0, 0.0, 0.0, 0.0)


class Topics:
    """Every message per topic, in order, with a wait for one that fits."""

    def __init__(self, kinds: dict):
        self.cond = threading.Condition()
        self.msgs = {topic: [] for topic in kinds}
        for topic, kind in kinds.items():
            rospy.Subscriber(topic, kind, self._store(topic), queue_size=100)

    def _store(self, topic):
        def store(msg):
            with self.cond:
                self.msgs[topic].append(msg)
                self.cond.notify_all()
        return store

    def wait(self, topic, predicate, timeout_s=TIMEOUT_S):
        """The latest message on ``topic`` once it satisfies ``predicate``."""
        with self.cond:
            ok = self.cond.wait_for(lambda: self.msgs[topic] and predicate(self.msgs[topic][-1]), timeout=timeout_s)
            assert ok, f"no fitting message on {topic} within {timeout_s} s"
            return self.msgs[topic][-1]


def xyz(p) -> np.ndarray:
    return np.array([p.x, p.y, p.z])


def quat(q) -> np.ndarray:
    return np.array([q.x, q.y, q.z, q.w])


def same_rotation(a, b, tol=1e-6) -> bool:
    return abs(abs(float(np.dot(quat(a), quat(b)))) - 1.0) < tol


class Viz(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.wait_for_service("/move_j_pose", timeout=30.0)
        cls.move = rospy.ServiceProxy("/move_j_pose", MovePose, persistent=True)
        cls.topics = Topics({"/feedback": Feedback, "/catch_markers": MarkerArray, "/ee_pose": PoseStamped,
                             "/distance_error": Float64, "/angular_error": Float64, "/caught": Bool,
                             "/throw_id": UInt32, "/debug/throw": Float64MultiArray})
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        cls.topics.wait("/feedback", lambda m: True)

    def go(self, target):
        response = self.move(PoseMsg(position=Point(*target), orientation=DOWN), 0.0)
        self.assertTrue(response.success, response.message)
        return response

    def test_robot_description_is_the_urdf(self):
        urdf = rospy.get_param("/robot_description")
        self.assertIn('<robot name="ur10"', urdf)
        self.assertIn('link name="tool0"', urdf)

    def test_tf_base_to_tool0_equals_ee_pose_after_each_move(self):
        for target in TARGETS:
            response = self.go(target)
            at = xyz(response.pose.position)
            pose = self.topics.wait("/ee_pose", lambda m, at=at: np.allclose(xyz(m.pose.position), at, atol=1e-12)).pose
            deadline, t = time.monotonic() + TIMEOUT_S, None
            while time.monotonic() < deadline:     # /tf follows /joint_states: wait for the move to reach it
                t = self.tf.lookup_transform("base", "tool0", rospy.Time(0), rospy.Duration(TIMEOUT_S)).transform
                if np.linalg.norm(xyz(t.translation) - xyz(pose.position)) < 1e-6 and same_rotation(t.rotation,
                                                                                                    pose.orientation):
                    break
                time.sleep(0.02)
            self.assertLess(np.linalg.norm(xyz(t.translation) - xyz(pose.position)), 1e-6, target)
            self.assertTrue(same_rotation(t.rotation, pose.orientation), target)

    def test_markers_are_in_base_with_the_latest_sphere_of_radius_the_distance_error(self):
        for target in TARGETS[:3]:
            r = self.go(target)
            at = xyz(r.pose.position)

            def latest_is_this_move(array, at=at):
                latest = [m for m in array.markers if m.ns == "latest"]
                return latest and np.allclose(xyz(latest[0].pose.position), at, atol=1e-12)
            array = self.topics.wait("/catch_markers", latest_is_this_move)
            self.assertTrue(all(m.header.frame_id == "base" for m in array.markers[1:]))
            latest = next(m for m in array.markers if m.ns == "latest")
            self.assertAlmostEqual(latest.scale.x / 2, r.distance_error, places=12)
            # /feedback and /catch_markers come over separate connections: wait for the change they both show.
            self.topics.wait("/feedback", lambda m, stamp=latest.header.stamp: m.header.stamp == stamp)
            every = self.topics.msgs["/feedback"]
            feedback = [f for f in every if f.throw_id == every[-1].throw_id]
            spheres = [m for m in array.markers if m.ns in ("readings", "latest")]
            radii = sorted(m.scale.x / 2 for m in spheres)
            self.assertEqual(radii, sorted(f.distance_error for f in feedback[-len(spheres):]))
            self.assertTrue({"path", "hand", "flight", "closest", "direction"} <= {m.ns for m in array.markers})

    def test_feedback_once_per_change_matching_the_plain_topics_and_a_bag_of_it_plots(self):
        before = len(self.topics.msgs["/feedback"])
        for target in TARGETS:
            r = self.go(target)
            f = self.topics.wait("/feedback", lambda m, r=r: np.allclose(xyz(m.tool_pose.position),
                                                                           xyz(r.pose.position), atol=1e-12))
            self.assertEqual((f.distance_error, f.angular_error, f.caught),
                             (r.distance_error, r.angular_error, r.caught))
            self.topics.wait("/distance_error", lambda m, f=f: m.data == f.distance_error)
            self.topics.wait("/angular_error", lambda m, f=f: m.data == f.angular_error)
            self.topics.wait("/caught", lambda m, f=f: m.data == f.caught)
            self.topics.wait("/throw_id", lambda m, f=f: m.data == f.throw_id)
            self.assertEqual(f.header.frame_id, "base")
        time.sleep(0.3)      # the state is republished meanwhile; /feedback is not
        got = self.topics.msgs["/feedback"][before:]
        self.assertEqual(len(got), len(TARGETS), "one /feedback per move")
        stamps = [m.header.stamp.to_sec() for m in got]
        self.assertEqual(stamps, sorted(stamps))
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp, "run.bag")
            with rosbag.Bag(str(path), "w") as out:
                out.write("/debug/throw", self.topics.msgs["/debug/throw"][-1], got[0].header.stamp)
                for m in [self.topics.msgs["/feedback"][before - 1]] + got:
                    out.write("/feedback", m, m.header.stamp)
            records = bag.read_records(path)
            self.assertEqual([r.moves for r in records], [len(TARGETS)])
            self.assertEqual(records[0].trace[-1][0], got[-1].distance_error)
            written = bag.write_plots(records, Path(tmp))
            self.assertEqual(sorted(p.name for p in written), ["errors_by_move.png", "throw_3d.png"])

    def test_rviz_renders_catch_rviz_under_xvfb_on_loopback(self):
        if no_x_server():
            self.skipTest(f"no X server can be started: {no_x_server()}")
        with xvfb() as display, tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, DISPLAY=display, LD_PRELOAD=str(SHIM) if SHIM.exists() else "")
            log = open(Path(tmp, "rviz.log"), "w+")
            rviz = subprocess.Popen(["rosrun", "rviz", "rviz", "-d", str(REPO / "rviz" / "catch.rviz")], env=env,
                                    stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
            try:
                self._wait_for_rviz_subscribing(rviz)
                self.go(TARGETS[1])
                time.sleep(3.0)                       # a few frames drawn with the markers
                self.assertIsNone(rviz.poll(), "rviz exited")
                image = np.asarray(Image.open(screenshot(display, Path(tmp, "rviz.png"))).convert("RGB"))
                if not ss_missing():
                    self.assertEqual(open_listeners(descendants(rviz.pid)), [], "rviz listens beyond loopback")
            finally:
                rviz.terminate()
                rviz.wait(10)
            log.seek(0)
            errors = [line for line in log.read().splitlines() if "[ERROR]" in line or "[FATAL]" in line]
            self.assertEqual(errors, [])
        view = image[100:650, 400:1150].reshape(-1, 3)        # the 3D view, right of the Displays panel
        background = np.all(np.abs(view.astype(int) - 48) <= 2, axis=1)
        self.assertGreater(background.mean(), 0.2, "the view's dark background is not there: nothing rendered")
        self.assertGreater(1.0 - background.mean(), 0.05, "nothing drawn over the background")

    def _wait_for_rviz_subscribing(self, rviz):
        """Until a node named /rviz... subscribes to /catch_markers: it has loaded catch.rviz."""
        master = rospy.get_master()
        deadline = time.monotonic() + 40.0
        while time.monotonic() < deadline:
            self.assertIsNone(rviz.poll(), "rviz exited before it came up")
            _, subscribers, _ = master.getSystemState()[2]
            if any(t == "/catch_markers" and any(n.startswith("/rviz") for n in nodes) for t, nodes in subscribers):
                return
            time.sleep(0.3)
        self.fail("rviz never subscribed to /catch_markers")


if __name__ == "__main__":
    rospy.init_node("viz_checks")
    rostest.rosrun("ur10_catch", "viz_checks", Viz)
