"""The one module that talks to PyBullet: the UR10 and the floor in a private physics client.

Bodies and links are addressed by name and raw tuples come back as named records, so the rest of the
package never sees pybullet's indices (the pattern of panda-gym's PyBullet wrapper).
"""

from __future__ import annotations

import ctypes
import os
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np


@contextmanager
def _c_output_discarded() -> Iterator[None]:
    """Discard what the C library writes to fd 1 and 2 meanwhile: pybullet prints "pybullet build time: ..."
    (stderr) on import and "argv[0]=" (stdout) on every connect (BulletClient always passes ``options``),
    noise in a node's log. C's stdio buffers are flushed before the fds are given back, so none of it
    leaks out later; Python exceptions raised meanwhile are printed after."""
    libc = ctypes.CDLL(None)
    sys.stdout.flush()
    sys.stderr.flush()
    devnull = os.open(os.devnull, os.O_WRONLY)
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    for fd in saved:
        os.dup2(devnull, fd)
    try:
        yield
    finally:
        libc.fflush(None)
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


with _c_output_discarded():
    import pybullet
from pybullet_utils.bullet_client import BulletClient  # noqa: E402

from .kinematics import JOINT_NAMES, ROOT_FRAME  # noqa: E402

# Package data, so it is there wherever the package is installed (catkin devel or install space, pip); the
# ROS package's urdf/ur10.urdf (robot_description) is the same file.
URDF_PATH = Path(__file__).resolve().parents[1] / "data" / "ur10.urdf"   # the package's data/

# The URDF's root is base_link (kinematics.ROOT_FRAME, REP-103); it is loaded turned pi about z, so that
# PyBullet's world frame is base (kinematics.BASE_FRAME), the frame of every pose in this package.
ROOT_IN_BASE = (0.0, 0.0, 1.0, 0.0)   # base_link's orientation in base, quaternion (x, y, z, w)


class Contact(NamedTuple):
    """One contact: the two link names and the penetration depth in m (negative when overlapping)."""

    link_a: str
    link_b: str
    distance: float


@dataclass(frozen=True)
class CameraView:
    """A camera for headless rendering: target (m, base), distance (m), yaw and pitch (deg), size (px),
    vertical field of view (deg) and near and far clipping planes (m)."""

    target: tuple = (0.0, 0.4, 0.6)
    distance: float = 2.8
    yaw_deg: float = 35.0
    pitch_deg: float = -25.0
    width: int = 480
    height: int = 360
    fov_deg: float = 60.0
    near_m: float = 0.05
    far_m: float = 10.0


# The GUI's camera: the arm and the region where throws are caught (about 0.3-1.4 m forward, 0-1.6 m up),
# seen from the side, so a throw's flight along +y is seen across the picture.
GUI_VIEW = CameraView(target=(0.0, 0.5, 0.9), distance=1.7, yaw_deg=70.0, pitch_deg=-18.0, width=1200, height=720)


class BulletScene:
    """The UR10 (self-collision on) and a floor plane at z = 0, in one private BulletClient."""

    def __init__(self, urdf_path: Path = URDF_PATH, gui: bool = False, gui_view: CameraView = GUI_VIEW):
        """With ``gui``, PyBullet's window (``gui_view``'s width and height, px) opens framed on ``gui_view``,
        its side panels off."""
        mode = pybullet.GUI if gui else pybullet.DIRECT
        with _c_output_discarded():
            self._p = BulletClient(connection_mode=mode, options=f"--width={gui_view.width} --height={gui_view.height}"
                                   if gui else "")
        self.gui = gui
        plane = self._p.createCollisionShape(pybullet.GEOM_PLANE)
        self.floor = self._p.createMultiBody(baseMass=0, baseCollisionShapeIndex=plane)
        with _c_output_discarded():   # the loader warns that base_link has no inertia: on purpose, for KDL
            self.robot = self._p.loadURDF(str(urdf_path), useFixedBase=True, baseOrientation=ROOT_IN_BASE,
                                          flags=pybullet.URDF_USE_SELF_COLLISION)
        self._link_index = {ROOT_FRAME: -1}
        self._joint_index = {}
        for j in range(self._p.getNumJoints(self.robot)):
            info = self._p.getJointInfo(self.robot, j)
            self._link_index[info[12].decode()] = j
            self._joint_index[info[1].decode()] = j
        self._link_name = {i: n for n, i in self._link_index.items()}
        self._arm_joints = [self._joint_index[n] for n in JOINT_NAMES]
        self._shown = np.zeros(len(JOINT_NAMES))
        # Parent-child link pairs are excluded by PyBullet's self-collision default; base_link and the
        # shoulder are joined through the fixed, shapeless base frame, so that pair is excluded by hand;
        # the base rests on the floor, so that pair is filtered too.
        self._p.setCollisionFilterPair(self.robot, self.robot, -1, self._link_index["shoulder_link"], 0)
        self._p.setCollisionFilterPair(self.robot, self.floor, -1, -1, 0)
        if gui:
            self.frame_gui(gui_view)

    def close(self) -> None:
        """Disconnect the physics client."""
        if self._p is not None:
            self._p.disconnect()
            self._p = None

    def set_joints(self, q: Sequence[float]) -> None:
        """Place and show the arm at joint angles q (rad), kinematically (no dynamics are stepped)."""
        self._shown = np.array(q, dtype=float)
        self._place(q)

    @property
    def shown_joints(self) -> np.ndarray:
        """The joints (rad) the arm is shown at: mid-move while a move is played at wall speed."""
        return self._shown

    def _place(self, q: Sequence[float]) -> None:
        """Put the arm at q (rad): one resetJointStatesMultiDof call straight to pybullet (not through the
        BulletClient wrapper, which builds a partial per call); nothing to do where it already is."""
        values = [float(a) for a in q]
        if values == getattr(self, "_placed", None):
            return
        pybullet.resetJointStatesMultiDof(self.robot, self._arm_joints, [[a] for a in values],
                                          physicsClientId=self._p._client)
        self._placed = values

    def contacts(self) -> list[Contact]:
        """Self-contacts and floor contacts (overlapping shapes only) of the arm at its current joints."""
        client = self._p._client
        pybullet.performCollisionDetection(physicsClientId=client)
        raw = (pybullet.getContactPoints(self.robot, self.robot, physicsClientId=client)
               + pybullet.getContactPoints(self.robot, self.floor, physicsClientId=client))
        return [self._contact(c) for c in raw if c[8] < 0.0]

    def _contact(self, raw) -> Contact:
        name_b = "floor" if raw[2] == self.floor else self._link_name[raw[4]]
        return Contact(self._link_name[raw[3]], name_b, float(raw[8]))

    def first_collision(self, path: np.ndarray) -> tuple[int, Contact] | None:
        """The first (index, contact) along a joint path (n x 6, rad), or None if the path is free.

        The arm is shown where it was before the query.
        """
        try:
            for i, q in enumerate(path):
                self._place(q)
                found = self.contacts()
                if found:
                    return i, found[0]
            return None
        finally:
            self._place(self._shown)

    def is_free(self, q: Sequence[float]) -> bool:
        """Whether joint vector q (rad) is free of self- and floor collision."""
        return self.first_collision(np.asarray([q], dtype=float)) is None

    def add_marker(self, position, radius: float = 0.03, rgba=(1.0, 0.5, 0.0, 1.0)) -> None:
        """A small visual-only sphere at ``position`` (m), e.g. a revealed catch point."""
        shape = self._p.createVisualShape(pybullet.GEOM_SPHERE, radius=radius, rgbaColor=list(rgba))
        self._p.createMultiBody(baseMass=0, baseVisualShapeIndex=shape, basePosition=list(position))

    def frame_gui(self, view: CameraView = GUI_VIEW) -> None:
        """Point the GUI's camera at ``view`` (target, distance, yaw, pitch) and hide its side panels."""
        self._p.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)
        self._p.resetDebugVisualizerCamera(view.distance, view.yaw_deg, view.pitch_deg, list(view.target))

    def debug_line(self, start, end, rgb, width_px: float = 2.0, replace: int = -1) -> int:
        """A GUI line from ``start`` to ``end`` (m, base); ``replace``: the id of one to move. Its id (-1 headless)."""
        return self._p.addUserDebugLine(list(map(float, start)), list(map(float, end)), list(rgb),
                                        lineWidth=width_px, replaceItemUniqueId=replace)

    def debug_points(self, points, rgb, size_px: float = 3.0) -> int:
        """GUI dots at ``points`` (n x 3, m, base), all of colour ``rgb`` (0-1); its id (-1 headless)."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        return self._p.addUserDebugPoints(points.tolist(), [list(rgb)] * len(points), pointSize=size_px)

    def debug_text(self, text: str, position, rgb, size: float = 1.3, replace: int = -1) -> int:
        """GUI text at ``position`` (m, base), facing the camera; its id (-1 headless)."""
        return self._p.addUserDebugText(text, list(map(float, position)), list(rgb), textSize=size,
                                        replaceItemUniqueId=replace)

    def remove_debug(self, item: int) -> None:
        """Remove one GUI debug item (ids below 0, as headless ones are, are ignored)."""
        if item >= 0:
            self._p.removeUserDebugItem(item)

    def clear_debug(self) -> None:
        """Remove every GUI debug item."""
        self._p.removeAllUserDebugItems()

    def render(self, view: CameraView = CameraView()) -> np.ndarray:
        """An RGB image (height x width x 3, uint8) from PyBullet's software renderer (no display needed)."""
        vm = self._p.computeViewMatrixFromYawPitchRoll(list(view.target), view.distance, view.yaw_deg,
                                                       view.pitch_deg, 0.0, 2)
        pm = self._p.computeProjectionMatrixFOV(view.fov_deg, view.width / view.height, view.near_m, view.far_m)
        _, _, rgba, _, _ = self._p.getCameraImage(view.width, view.height, vm, pm,
                                                  renderer=pybullet.ER_TINY_RENDERER)
        return np.asarray(rgba, dtype=np.uint8).reshape(view.height, view.width, 4)[:, :, :3]
