"""The "where the time goes" table: every part of a move timed, the functions restored after, and the
report rendering the table when the data is there (and not when it is not)."""

from __future__ import annotations

from pathlib import Path

from ur10_catch.bench.move_profile import PARTS, REST, profile_moves, table_lines
from ur10_catch.bench.report import render
from ur10_catch.bench.speed import SpeedOptions
from ur10_catch.game import world
from ur10_catch.robot import kinematics


def test_every_part_is_timed_and_the_functions_are_restored():
    before = [getattr(owner, name) for _, owner, name in PARTS]
    parts = profile_moves(SpeedOptions(moves=30))
    assert [p.part for p in parts] == [p for p, _, _ in PARTS] + [REST]
    assert all(p.us_per_move > 0.0 for p in parts[:4])   # each part ran and was timed
    assert abs(sum(p.share for p in parts) - 1.0) < 1e-9
    assert [getattr(owner, name) for _, owner, name in PARTS] == before
    assert kinematics.nearest_solution.__name__ == "nearest_solution" and world.World.measure.__name__ == "measure"


def doc() -> dict:
    return {"command": "python -m ur10_catch.bench --report docs/", "created": "today",
            "suite": {"throws": 1, "seed": 1, "max_moves": 3, "profile": "exact"}, "workers": 1,
            "wall_time_s": 1.0}


def test_the_report_holds_the_table_when_profiled():
    lines = table_lines(profile_moves(SpeedOptions(moves=10)))
    text = render(doc(), [], Path("."), {}, ["moves/s: 1"], move_profile=lines)
    assert "### Where the time goes" in text
    assert "\n".join(lines) in text and "| IK (kinematics.nearest_solution) |" in text
    assert "### Where the time goes" not in render(doc(), [], Path("."), {}, ["moves/s: 1"])
