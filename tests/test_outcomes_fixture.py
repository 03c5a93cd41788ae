"""Speed without changing a single outcome: a short default-suite bench, recorded as
tests/data/bench_outcomes.json, must come out the same (suites, moves, catches, errors and traces to 1e-9).

Regenerate (only when an outcome changes on purpose, and say so in the commit and CHANGELOG.md):
``build/venv/bin/python tests/test_outcomes_fixture.py``.

Outcomes are bit-sensitive (greedy turns an ulp into another throw), and the C library's math and a
pybullet built from source round differently from one Debian release to the next, so the exact comparison
runs on the platform the fixture was recorded on (Debian 12: Python 3.11, glibc 2.36) and is skipped, with
that reason, elsewhere. Measured: Debian 12's own numpy 1.24.2 / scipy 1.10.1, and Python 3.8 with numpy
1.24.4 / scipy 1.10.1 / pybullet 3.2.5, reproduce it bit for bit; Noetic's numpy 1.17.4 (and Debian 11's
1.19.5) do not: their wheels' OpenBLAS rounds 4 x 4 matrix products (1.17.4) and LAPACK's det / solve
(both) differently in the last bit, and greedy turns that into other moves (make test-compat skips here).
The CPU matters too: numpy's AVX-512 loops give sin, cos, arctan2 ... of arrays other last bits than its
AVX2 loops, so ur10_catch/__init__.py turns the AVX-512 ones off.
"""

from __future__ import annotations

import json
import platform
import sys
from pathlib import Path

import pytest

from ur10_catch.bench.options import BenchOptions
from ur10_catch.bench.suite import make_suite, throw_to_list
from ur10_catch.bench.worker import run_suite
from ur10_catch.game.profiles import profile_named
from ur10_catch.game.sim_config import SimConfig

FIXTURE = Path(__file__).parent / "data" / "bench_outcomes.json"
SUITES = {"exact": 12, "coursework": 6}   # profile: throws (seed 2026, both strategies)
SEED = 2026
TOLERANCE = 1e-9
WALL_TIMES = ("wall_time_s", "move_wall_time_s")


def this_platform() -> dict:
    """What the outcomes' last bits depend on beyond the pinned packages: Python and the C library."""
    return {"python": f"{sys.version_info.major}.{sys.version_info.minor}", "libc": " ".join(platform.libc_ver())}


def bench_outcomes(profile: str) -> dict:
    """The suite and every per-throw record (wall times left out) of the bench on ``profile``, one process."""
    options = BenchOptions(throws=SUITES[profile], seed=SEED, workers=1, progress=False,
                           sim=SimConfig(profile=profile_named(profile)))
    suite = make_suite(options.throws, options.seed, options.sim)
    records = run_suite(options, suite)
    return {"suite": [throw_to_list(t) for t in suite],
            "records": [{k: v for k, v in r.as_dict().items() if k not in WALL_TIMES} for r in records]}


def assert_close(got, want, where: str) -> None:
    """Equal structure; bools, ints and strings exactly, floats to TOLERANCE."""
    if isinstance(want, dict):
        assert list(got) == list(want), where
        for k in want:
            assert_close(got[k], want[k], f"{where}.{k}")
    elif isinstance(want, list):
        assert len(got) == len(want), f"{where}: {len(got)} items, expected {len(want)}"
        for i, (g, w) in enumerate(zip(got, want)):
            assert_close(g, w, f"{where}[{i}]")
    elif isinstance(want, float) and not isinstance(want, bool):
        assert abs(got - want) <= TOLERANCE, f"{where}: {got!r} != {want!r}"
    else:
        assert got == want and type(got) is type(want), f"{where}: {got!r} != {want!r}"


@pytest.mark.parametrize("profile", sorted(SUITES))
def test_the_bench_reproduces_the_recorded_outcomes(profile):
    fixture = json.loads(FIXTURE.read_text())
    if fixture["platform"] != this_platform():
        pytest.skip(f"outcomes recorded on {fixture['platform']}, this is {this_platform()}: the last bits differ")
    want = fixture[profile]
    got = json.loads(json.dumps(bench_outcomes(profile)))
    assert_close(got, want, profile)


def test_the_comparison_can_fail():
    want = {"records": [{"caught": True, "moves": 3, "trace": [[0.1, 2.0]]}]}
    for bad in ({"records": [{"caught": False, "moves": 3, "trace": [[0.1, 2.0]]}]},
                {"records": [{"caught": True, "moves": 4, "trace": [[0.1, 2.0]]}]},
                {"records": [{"caught": True, "moves": 3, "trace": [[0.1 + 1e-8, 2.0]]}]}):
        with pytest.raises(AssertionError):
            assert_close(bad, want, "doc")
    assert_close({"records": [{"caught": True, "moves": 3, "trace": [[0.1 + 1e-12, 2.0]]}]}, want, "doc")


if __name__ == "__main__":
    FIXTURE.parent.mkdir(exist_ok=True)
    FIXTURE.write_text(json.dumps({"platform": this_platform(), **{p: bench_outcomes(p) for p in sorted(SUITES)}},
                                  indent=1) + "\n")
    print(f"wrote {FIXTURE}")
