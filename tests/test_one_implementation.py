"""One implementation per concept: a class name means one class, the catch rule is one function,
the reach test one, the rotation vector's quaternion one, base_link one constant, a throw record one type."""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

from ur10_catch.config import CatchConfig
from ur10_catch.game.feedback import caught, feedback_of
from ur10_catch.game.runner import ThrowRecord
from ur10_catch.robot import kinematics, workspace

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "ur10_catch"


def trees() -> dict:
    return {p.relative_to(PACKAGE).as_posix(): ast.parse(p.read_text()) for p in sorted(PACKAGE.rglob("*.py"))}


TREES = trees()


def definitions(kind) -> dict:
    """Name -> the files that define a ``kind`` (ast.ClassDef, ast.FunctionDef) of that name, at any depth."""
    found = defaultdict(list)
    for path, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, kind):
                found[node.name].append(path)
    return found


def test_class_names_are_unique_across_the_package():
    assert {name: paths for name, paths in definitions(ast.ClassDef).items() if len(paths) > 1} == {}


def test_rotation_vector_to_quaternion_is_written_once():
    functions = definitions(ast.FunctionDef)
    assert [n for n in functions if "rotvec" in n and "quat" in n and not n.startswith("quat")] == ["rotvec_to_quat"]
    assert functions["rotvec_to_quat"] == ["robot/transforms.py"]
    assert functions["quat_product"] == ["robot/transforms.py"]


def test_base_link_is_one_constant():
    literals = [path for path, tree in TREES.items() for node in ast.walk(tree)
                if isinstance(node, ast.Constant) and node.value == "base_link"]
    assert literals == ["robot/kinematics.py"] and kinematics.ROOT_FRAME == "base_link"


def test_the_catch_rule_is_written_once():
    """Only game/feedback.py compares errors with the thresholds (tools/ included: the lookahead study uses
    feedback.caught too)."""
    thresholds = ("distance_threshold_m", "angle_threshold_deg")
    tools = {p.relative_to(PACKAGE.parents[1]).as_posix(): ast.parse(p.read_text())
             for p in sorted((PACKAGE.parents[1] / "tools").rglob("*.py"))}
    compared = sorted({path for path, tree in {**TREES, **tools}.items() for node in ast.walk(tree)
                       if isinstance(node, ast.Compare) and any(
                           isinstance(side, ast.Attribute) and side.attr in thresholds
                           for side in (node.left, *node.comparators))})
    assert compared == ["game/feedback.py"]


@pytest.mark.parametrize("distance_m, angle_deg, distance_only, expected", [
    (0.0499, 4.99, False, True), (0.05, 1.0, False, False), (0.01, 5.0, False, False),
    (float("nan"), 1.0, False, False), (0.01, float("nan"), False, False), (0.01, 90.0, True, True),
    (0.01, float("nan"), True, True), (0.06, 1.0, True, False)])
def test_caught_is_both_errors_strictly_under_their_thresholds(distance_m, angle_deg, distance_only, expected):
    catch = CatchConfig(distance_only=distance_only)
    assert caught(distance_m, angle_deg, catch) is expected
    assert feedback_of(distance_m, angle_deg, catch).caught is expected


def test_caught_takes_arrays_element_by_element():
    d, a = np.array([[0.01, 0.06], [0.01, np.nan]]), np.array([[1.0, 1.0], [6.0, 1.0]])
    assert caught(d, a, CatchConfig()).tolist() == [[True, False], [False, False]]
    assert caught(d, a, CatchConfig(distance_only=True)).tolist() == [[True, False], [True, False]]


def test_the_workspace_reach_bound_is_kinematics_in_reach_with_a_tighter_radius():
    rng = np.random.default_rng(3)
    points = rng.uniform(-2.0, 2.0, size=(2000, 3))
    tight = workspace.wrist_reach_m(kinematics.UR10) + kinematics.UR10.d6 + workspace.MARGIN_M
    assert tight <= kinematics.UR10.max_reach_m
    assert np.array_equal(workspace.point_may_be_reached(points, kinematics.UR10),
                          kinematics.in_reach(points, kinematics.UR10, tight))
    assert not np.any(workspace.point_may_be_reached(points, kinematics.UR10) & ~kinematics.in_reach(points))


def test_a_throw_record_read_back_is_a_throw_record():
    record = ThrowRecord(3, "greedy", True, 12, 1, 40.0, 0.5, 0.2, 0.01, 2.0, [[0.1, 2.0, 0.0, 0.5, 1.0]],
                         [0.0, 0.0, 2.0, 0.1, 1.0, 0.0])
    assert ThrowRecord.from_dict(record.as_dict()) == record
    with pytest.raises(ValueError, match="fields"):
        ThrowRecord.from_dict({**record.as_dict(), "extra": 1})
