"""Frames as ur_description names them: base_link the root, base = base_link turned pi about z, and
base -> tool0 equal to the UR10's published DH chain, read straight from the URDF."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
from conftest import random_joints
from oracles import urdf_link_pose
from scipy.spatial.transform import Rotation

from ur10_catch.robot import kinematics
from ur10_catch.robot.bullet import URDF_PATH

JOINTS = {j.get("name"): j for j in ET.parse(URDF_PATH).getroot().findall("joint")}


def origin(joint) -> np.ndarray:
    """The joint's fixed transform (xyz, rpy) from the URDF."""
    o = joint.find("origin")
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", [float(v) for v in o.get("rpy", "0 0 0").split()]).as_matrix()
    T[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
    return T


def chain(start: str, end: str, q) -> np.ndarray:
    """The URDF's transform start -> end at joints q (rad), walking parent links from ``end``."""
    by_child = {j.find("child").get("link"): j for j in JOINTS.values()}
    angle = dict(zip(kinematics.JOINT_NAMES, q))
    T, link = np.eye(4), end
    while link != start:
        joint = by_child[link]
        J = origin(joint)
        if joint.get("type") == "revolute":
            J = J @ np.block([[Rotation.from_rotvec([0, 0, angle[joint.get("name")]]).as_matrix(), np.zeros((3, 1))],
                              [np.zeros((1, 3)), np.ones((1, 1))]])
        T, link = J @ T, joint.find("parent").get("link")
    return T


def test_base_is_base_link_turned_pi_about_z():
    joint = JOINTS["base_link-base_fixed_joint"]
    assert joint.find("parent").get("link") == kinematics.ROOT_FRAME
    assert joint.find("child").get("link") == kinematics.BASE_FRAME
    np.testing.assert_allclose(origin(joint)[:3, :3], np.diag([-1.0, -1.0, 1.0]), atol=1e-15)


def test_base_to_tool0_in_the_urdf_is_the_dh_chain(rng):
    for q in random_joints(rng, 300):
        np.testing.assert_allclose(chain("base", "tool0", q), kinematics.forward(q), atol=1e-12)


def test_pybullet_world_is_base(scene):
    root = urdf_link_pose(scene, kinematics.ROOT_FRAME)
    np.testing.assert_allclose(Rotation.from_quat(root.orientation).as_matrix(), np.diag([-1.0, -1.0, 1.0]),
                               atol=1e-12)
    q = np.array([0.3, -1.2, 1.1, -0.8, 1.4, 0.2])
    scene.set_joints(q)
    tool = urdf_link_pose(scene, "tool0")
    np.testing.assert_allclose(tool.matrix(), kinematics.forward(q), atol=1e-6)   # PyBullet: single precision
