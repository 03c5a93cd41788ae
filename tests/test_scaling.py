"""tools/scaling.py's table: speed-ups against the one-worker run of the same size, records compared."""

from __future__ import annotations

from measure.scaling import ScalingRow, outcomes, table

from ur10_catch.game.runner import ThrowRecord


def test_speed_up_is_against_one_worker_of_the_same_size():
    rows = [ScalingRow(100, 1, 1.0, 9.0, 10.0, True), ScalingRow(100, 2, 1.0, 4.0, 11.0, True),
            ScalingRow(200, 1, 2.0, 18.0, 20.0, True), ScalingRow(200, 2, 2.0, 6.0, 21.0, False)]
    lines = table(rows).splitlines()
    assert lines[3] == "| 100 | 2 | 1.0 | 4.0 | 5.0 | 50 | 11.0 | 110 | 2.00x | yes |"
    assert lines[5] == "| 200 | 2 | 2.0 | 6.0 | 8.0 | 40 | 21.0 | 105 | 2.50x | NO |"


def test_a_size_without_one_worker_has_no_speed_up():
    (line,) = table([ScalingRow(50, 2, 0.5, 2.0, 3.0, True)]).splitlines()[2:]
    assert line == "| 50 | 2 | 0.5 | 2.0 | 2.5 | 50 | 3.0 | 60 | - | yes |"


def test_outcomes_leave_out_wall_times_only():
    def record(wall_s: float, moves: int) -> ThrowRecord:
        return ThrowRecord(index=0, strategy="greedy", caught=True, moves=moves, refused=0, sim_time_s=1.0,
                           wall_time_s=wall_s, move_wall_time_s=wall_s / 2, distance_error_m=0.01,
                           angular_error_deg=1.0, trace=[])

    assert outcomes([], [record(0.1, 5)]) == outcomes([], [record(0.9, 5)])
    assert outcomes([], [record(0.1, 5)]) != outcomes([], [record(0.1, 6)])
