"""What newer Python, numpy and scipy provide, for the oldest supported ones (Python 3.8, numpy 1.17.4 and
scipy 1.3.3: ROS Noetic's). Each is the library's own function where it exists, and where it does not,
the same arithmetic written out, so that the results are the same bit for bit on every version.
"""

from __future__ import annotations

import inspect
import math

import numpy as np
from scipy.optimize import least_squares

# math.cbrt is Python >= 3.11; before it numpy's cbrt, the C library's cbrt as math.cbrt is.
cbrt = getattr(math, "cbrt", None) or (lambda x: float(np.cbrt(x)))


_PERCENTILE_METHOD = "method" in inspect.signature(np.percentile).parameters     # numpy >= 1.22


def percentile_inverted_cdf(a, q: float):
    """np.percentile(a, q, method="inverted_cdf") of a 1-D array: the smallest value whose share of ``a``
    at or below it is at least q / 100 (q in percent). Before numpy 1.22, numpy's own index arithmetic."""
    if _PERCENTILE_METHOD:
        return np.percentile(a, q, method="inverted_cdf")
    index = len(a) * (q / 100) - 1
    previous = math.floor(index)
    return np.sort(a)[max(previous if index - previous == 0 else previous + 1, 0)]


_LEAST_SQUARES_CALLBACK = "callback" in inspect.signature(least_squares).parameters    # scipy >= 1.16


class _Stopped(Exception):
    """Raised from the residuals where least_squares' callback would have stopped the fit; holds the point."""

    def __init__(self, x):
        super().__init__("stopped")
        self.x = x


def least_squares_until(fun, x0, stop_cost: float, **options) -> np.ndarray:
    """The point of scipy's least_squares(fun, x0, method="trf", **options), stopped at the end of the first
    iteration whose cost (its 0.5 sum of rho(f^2)) is below ``stop_cost``.

    With scipy >= 1.16 through least_squares' ``callback``. Before, the residuals are watched as the TRF loop
    sees them: its first evaluation is x0; a trial point is taken iff its cost is below the current one (the
    loop's ``cost - cost_new > 0``, costs computed by scipy's own loss function), and the first point taken
    with a cost below ``stop_cost`` ends the fit there, which is the point the callback would have stopped at.
    ``jac`` must be a callable (finite differences would evaluate ``fun`` too).
    """
    if not callable(options.get("jac")):
        raise TypeError("least_squares_until needs a callable jac")
    if _LEAST_SQUARES_CALLBACK:
        def done(intermediate_result):
            if intermediate_result.cost < stop_cost:
                raise StopIteration

        return least_squares(fun, x0, callback=done, **options).x
    from scipy.optimize._lsq.least_squares import construct_loss_function

    state = {"loss": None, "cost": None}

    def watched(x):
        f = np.atleast_1d(fun(x))
        if state["cost"] is None:       # x0: the loop's starting cost, computed as least_squares computes it
            state["loss"] = construct_loss_function(f.size, options.get("loss", "linear"), options.get("f_scale", 1.0))
            state["cost"] = (0.5 * np.dot(f, f) if state["loss"] is None else 0.5 * np.sum(state["loss"](f)[0]))
        elif np.all(np.isfinite(f)):
            cost = 0.5 * np.dot(f, f) if state["loss"] is None else state["loss"](f, cost_only=True)
            if state["cost"] - cost > 0:
                state["cost"] = cost
                if cost < stop_cost:
                    raise _Stopped(np.array(x, copy=True))
        return f

    try:
        return least_squares(watched, x0, **options).x
    except _Stopped as stopped:
        return stopped.x
