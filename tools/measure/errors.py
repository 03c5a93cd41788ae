"""errors_grid against main's (reference_impl.errors_grid), side by side in one process: per shape (throws x
poses), 5 interleaved rounds of old then new, each the best of 3 repeats; medians and their ratio.

Run: ``python tools/speed.py errors`` (seeded; throws of the exact profile's ranges). The reference is the
tests' (tests/reference_impl.py of this checkout)."""

from __future__ import annotations

import argparse
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np

from ur10_catch.game.feedback import errors_grid
from ur10_catch.game.profiles import EXACT
from ur10_catch.strategies.model.forward import ThrowSpace

PROG = "python tools/speed.py errors"
TESTS = Path(__file__).resolve().parents[2] / "tests"   # reference_impl.py, the tests' reference

SHAPES = ((250, 160), (600, 1), (600, 3), (60000, 1))


def inputs(throws: int, poses: int, seed: int = 0) -> tuple:
    """Launch points, velocities, g, tool positions and unit hands, as the model strategy's forward model."""
    rng, space = np.random.default_rng(seed), ThrowSpace(EXACT)
    p0, v0 = space.launch_state(space.params(space.sample(rng, throws)))
    hands = rng.normal(size=(poses, 3))
    return p0, v0, 9.81, rng.uniform([-0.5, 0.3, 0.5], [0.5, 1.0, 1.5], (poses, 3)), \
        hands / np.linalg.norm(hands, axis=1, keepdims=True)


def seconds(f, args: tuple, number: int) -> float:
    return min(timeit.repeat(lambda: f(*args), number=number, repeat=3)) / number


def main(argv=None, rounds: int = 5) -> int:
    argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0]).parse_args(argv)
    sys.path.insert(0, str(TESTS))
    import reference_impl as ref

    for throws, poses in SHAPES:
        args = inputs(throws, poses)
        number = max(1, 200000 // (throws * poses))
        old, new = [], []
        for _ in range(rounds):
            old.append(seconds(ref.errors_grid, args, number))
            new.append(seconds(errors_grid, args, number))
        o, n = statistics.median(old), statistics.median(new)
        print(f"{throws} x {poses}: main {o * 1e3:.3f} ms, now {n * 1e3:.3f} ms: {o / n:.2f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
