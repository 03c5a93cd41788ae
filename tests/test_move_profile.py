"""tools/speed.py profile, "where the time goes": every part of a move timed, the functions restored after, and
the table's lines."""

from __future__ import annotations

from measure.move_profile import PARTS, REST, profile_moves, table_lines
from measure.moves import SpeedOptions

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


def test_the_table_has_a_line_per_part_and_the_whole_move_last():
    lines = table_lines(profile_moves(SpeedOptions(moves=10)))
    assert lines[:2] == ["| part of a move | µs per move | share |", "|---|---:|---:|"]
    assert len(lines) == 2 + len(PARTS) + 2 and "| IK (kinematics.nearest_solution) |" in lines[2]
    assert lines[-1].startswith("| whole move |") and lines[-1].endswith("| 100% |")
