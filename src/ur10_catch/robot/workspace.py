"""Cheap, vectorised necessary conditions for a tool0 pose to have an inverse-kinematics solution.

Sound by construction: a pose this module rules out has no analytic IK solution (``kinematics.inverse_all``
returns none), so callers may skip the IK there without changing any answer. A pose it lets through may
still have none. Used to spare the IK where most of it would fail: the catch search along a flight and the
samples of a long move_l.
"""

from __future__ import annotations

import numpy as np

from .kinematics import Ur10Model, in_reach

# Slack (m) for rounding and the IK's own tolerances (|c3| <= 1 + 1e-9, clipped arccos): far above either,
# far below any distance that matters for reach.
MARGIN_M = 1e-6


def wrist_reach_m(model: Ur10Model) -> float:
    """An upper bound (m) on the wrist centre's (wrist 3's axis at d6 behind tool0) distance from the
    shoulder point (0, 0, d1).

    The wrist-1 frame lies within hypot(|a2| + |a3|, |d4| + d5) of the shoulder (the planar arm in the
    shoulder's plane, the offset along the shoulder axis at most |d4| + d5), the wrist centre d5 from it.
    """
    return model.d5 + float(np.hypot(abs(model.a2) + abs(model.a3), abs(model.d4) + model.d5))


def wrist_centres(points, tool_z, model: Ur10Model) -> np.ndarray:
    """The wrist centres (n x 3, m): tool0 positions ``points`` (n x 3) less d6 along tool0's +z (n x 3)."""
    return np.atleast_2d(points) - model.d6 * np.atleast_2d(tool_z)


def may_have_ik(points, tool_z, model: Ur10Model) -> np.ndarray:
    """Per tool0 pose (positions n x 3 in m, +z axes n x 3, base): False where IK certainly has no solution.

    No solution where the wrist centre is within |d4| of the base axis (the shoulder's offset cannot be
    made) or beyond ``wrist_reach_m`` of the shoulder (the arm is too short).
    """
    centre = wrist_centres(points, tool_z, model)
    off_axis = np.hypot(centre[:, 0], centre[:, 1]) >= abs(model.d4) - MARGIN_M
    shoulder = np.array([0.0, 0.0, model.d1])
    within = np.linalg.norm(centre - shoulder, axis=1) <= wrist_reach_m(model) + MARGIN_M
    return off_axis & within


def point_may_be_reached(points, model: Ur10Model) -> np.ndarray:
    """Per tool0 position (n x 3, m): False where no orientation at all has an IK solution (the wrist centre
    is d6 from tool0, so beyond ``wrist_reach_m`` + d6 of the shoulder it is out of reach).

    kinematics.in_reach's test with this module's tighter radius (its default, the links' summed lengths, is
    looser: sound too, and what the move refusal and the model strategy's filters have always used, so
    their outcomes stay as they were)."""
    return in_reach(points, model, wrist_reach_m(model) + model.d6 + MARGIN_M)
