"""Shared fixtures for the core's unit tests: one headless BulletScene per module, fresh seeded Worlds."""

from __future__ import annotations

import ur10_catch  # noqa: F401  before numpy: it holds BLAS to one thread, as in every process it starts

# isort: split
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ur10_catch.game.profiles import EXACT, Profile
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.robot.bullet import BulletScene

# scipy < 1.4 (Noetic's 1.3.3) names Rotation's matrix conversions as_dcm / from_dcm and has no magnitude();
# the tests use the new names.
if not hasattr(Rotation, "as_matrix"):
    Rotation.as_matrix, Rotation.from_matrix = Rotation.as_dcm, Rotation.from_dcm
if not hasattr(Rotation, "magnitude"):
    Rotation.magnitude = lambda self: np.linalg.norm(self.as_rotvec(), axis=-1)

# The measuring instruments are a checkout's tools/ (its package measure), not installed: their tests import them
# from there.
TOOLS = Path(__file__).resolve().parents[1] / "tools"
sys.path.insert(0, str(TOOLS))

# URDF joint limits (rad): +-2 pi on every joint but the elbow (+-pi).
LOWER = np.array([-2 * np.pi, -2 * np.pi, -np.pi, -2 * np.pi, -2 * np.pi, -2 * np.pi])
UPPER = -LOWER


@pytest.fixture(scope="module")
def scene():
    """A headless scene shared by a module's tests (its arm pose is whatever the last test left)."""
    s = BulletScene()
    yield s
    s.close()


@pytest.fixture
def rng():
    """A seeded generator, fresh per test."""
    return np.random.default_rng(20260)


@pytest.fixture
def make_world():
    """Build Worlds (each with its own scene, closed afterwards): ``make_world(seed=3, **SimConfig fields)``.

    Profile ``exact`` unless a test names another: the core's unit tests check this package's strict motion
    rules (refusals) and its analytic errors, and their seeds were chosen on it (SimConfig's own default is
    the course's profile, coursework)."""
    built = []

    def build(seed: int = 11, profile: Profile = EXACT, **fields) -> World:
        world = World(SimConfig(seed=seed, profile=profile, **fields))
        built.append(world)
        return world

    yield build
    for world in built:
        world.scene.close()


@pytest.fixture
def world(make_world):
    """A fresh exact-profile World, seed 11, at the default start joints."""
    return make_world()


def random_joints(rng: np.random.Generator, n: int, elbow_margin: float = 0.0) -> np.ndarray:
    """n x 6 joint vectors (rad) uniform inside the URDF limits (the elbow kept ``elbow_margin`` inside)."""
    lower, upper = LOWER.copy(), UPPER.copy()
    lower[2] += elbow_margin
    upper[2] -= elbow_margin
    return rng.uniform(lower, upper, size=(n, 6))


def rotation_angle_deg(Ra: np.ndarray, Rb: np.ndarray) -> float:
    """Angle (deg) of the rotation taking Ra to Rb."""
    c = (np.trace(Ra.T @ Rb) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
