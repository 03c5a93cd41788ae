"""tools/targets.py: a cell's pass rule, and the calibration table (forecast catch scores against catches)."""

from __future__ import annotations

import numpy as np
from measure.targets import CELLS, Cell, calibration_table, run_cell

from ur10_catch.config import NoiseConfig


def test_a_cell_passes_only_within_every_bound():
    cell = Cell("exact", NoiseConfig(), 1.0, max_mean=1.75, max_max=3)
    assert cell.passes(1.0, np.array([2, 2, 2, 1]))         # mean 1.75: on the bound passes
    assert not cell.passes(1.0, np.array([2, 2, 2, 2]))
    assert not cell.passes(0.99, np.array([1, 1]))
    assert not cell.passes(1.0, np.array([1, 1, 1, 4]))


def test_calibration_table_counts_each_attempt_over_the_throws_that_reached_it():
    forecasts = [[(0.3, True)], [(0.2, False), (0.8, True)], [(0.4, False), (0.6, False), (1.0, True)]]
    assert calibration_table(forecasts).splitlines() == [
        "  attempt 1: 3 throws, forecast 0.30, caught 0.33",
        "  attempt 2: 2 throws, forecast 0.70, caught 0.50",
        "  attempt 3: 1 throws, forecast 1.00, caught 1.00"]


def test_run_cell_reports_the_model_s_own_forecasts():
    lines = run_cell(CELLS[0], 3, 31337, calibration=True).splitlines()
    assert lines[0].startswith("exact") and "caught 100.0%" in lines[0]
    assert lines[1].startswith("  attempt 1: 3 throws, forecast 0.")
