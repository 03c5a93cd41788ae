"""The backports for old Python / numpy / scipy give what the new functions give, bit for bit: each written-out
path is run here beside the library's own where this environment has it (make test-compat has the old ones)."""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest
from scipy.optimize import least_squares

from ur10_catch import backports


def test_cbrt_is_the_real_cube_root():
    for x in (27.0, -8.0, 0.0, 1e-300, 2.0, -3.5e12):
        assert backports.cbrt(x) == float(np.cbrt(x))
        assert isinstance(backports.cbrt(x), float)
    if hasattr(math, "cbrt"):
        xs = np.random.default_rng(3).normal(scale=100.0, size=2000)
        assert all(math.cbrt(x) == float(np.cbrt(x)) for x in xs)


def test_percentile_inverted_cdf_written_out_equals_numpy_s(monkeypatch):
    rng = np.random.default_rng(11)
    samples = [rng.integers(0, 300, size=n) for n in (1, 2, 3, 19, 20, 21, 40, 199, 200, 201)]
    want = [backports.percentile_inverted_cdf(a, q) for a in samples for q in (0, 5, 50, 95, 99, 100)]
    monkeypatch.setattr(backports, "_PERCENTILE_METHOD", False)
    got = [backports.percentile_inverted_cdf(a, q) for a in samples for q in (0, 5, 50, 95, 99, 100)]
    assert got == want
    if "method" in inspect.signature(np.percentile).parameters:
        assert want == [np.percentile(a, q, method="inverted_cdf") for a in samples for q in (0, 5, 50, 95, 99, 100)]
    assert backports.percentile_inverted_cdf(np.arange(1, 21), 95) == 19     # the 19th of 20, not interpolated


def _problem(seed: int):
    """A small bounded curve fit (exponential decay, 3 unit-scaled parameters) and its start."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 4.0, 30)
    truth = rng.uniform(0.2, 0.8, size=3)
    y = 2.0 * truth[0] * np.exp(-3.0 * truth[1] * t) + truth[2] + rng.normal(scale=0.01, size=t.size)

    def fun(u):
        return (2.0 * u[0] * np.exp(-3.0 * u[1] * t) + u[2] - y) / 0.01

    def jac(u):
        e = np.exp(-3.0 * u[1] * t)
        return np.column_stack([2.0 * e, -6.0 * u[0] * t * e, np.ones_like(t)]) / 0.01

    return fun, jac, rng.uniform(0.05, 0.95, size=3)


@pytest.mark.skipif("callback" not in inspect.signature(least_squares).parameters,
                    reason="scipy < 1.16: least_squares has no callback to compare with")
@pytest.mark.parametrize("loss", ["linear", "soft_l1"])
@pytest.mark.parametrize("seed", range(6))
def test_least_squares_until_written_out_stops_where_the_callback_does(monkeypatch, loss, seed):
    fun, jac, x0 = _problem(seed)
    options = dict(jac=jac, bounds=(0.0, 1.0), method="trf", loss=loss, f_scale=2.0, max_nfev=40)
    full = least_squares(fun, x0, **options)
    for stop_cost in (full.cost * 1.5, full.cost * 3.0, full.cost * 30.0, 0.0, 1e30):
        want = backports.least_squares_until(fun, x0, stop_cost, **options)
        monkeypatch.setattr(backports, "_LEAST_SQUARES_CALLBACK", False)
        got = backports.least_squares_until(fun, x0, stop_cost, **options)
        monkeypatch.setattr(backports, "_LEAST_SQUARES_CALLBACK", True)
        assert np.array_equal(got, want), (stop_cost, got, want)


def test_least_squares_until_stops_below_the_cost():
    fun, jac, x0 = _problem(0)
    options = dict(jac=jac, bounds=(0.0, 1.0), method="trf")
    full = least_squares(fun, x0, **options)
    stopped = backports.least_squares_until(fun, x0, full.cost * 30.0, **options)
    assert full.cost < 0.5 * np.dot(fun(stopped), fun(stopped)) < full.cost * 30.0
    assert backports.least_squares_until(fun, x0, 0.0, **options).tolist() == full.x.tolist()
    with pytest.raises(TypeError, match="callable jac"):
        backports.least_squares_until(fun, x0, 1.0, bounds=(0.0, 1.0))
