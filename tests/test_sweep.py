"""The bench's sensor noise and sweeps: noisy runs reproducible (twice, and over 1 or 2 workers), a sweep's
cells equal separate runs of the same settings, bad --sweep words refused in one line, each cell in the JSON."""

from __future__ import annotations

import dataclasses

import pytest

from ur10_catch.bench import results, sweep
from ur10_catch.bench.cli import main
from ur10_catch.bench.options import BenchOptions
from ur10_catch.bench.recording import RecordOptions, record_throw
from ur10_catch.bench.suite import make_suite, throw_from_list
from ur10_catch.bench.table import text_table
from ur10_catch.bench.worker import run_suite
from ur10_catch.config import NoiseConfig
from ur10_catch.game.profiles import COURSEWORK
from ur10_catch.game.sim_config import SimConfig

WALL_TIMES = ("wall_time_s", "move_wall_time_s")
NOISY = SimConfig(noise=NoiseConfig(distance_m=0.01, angle_deg=1.0))
FAST = dict(strategies=("greedy",), throws=3, seed=11, max_moves=60, progress=False)


def plain(records) -> list:
    """Records as JSON dicts without their wall times (the only part that varies from run to run)."""
    return [{k: v for k, v in results.record_dict(r).items() if k not in WALL_TIMES} for r in records]


@pytest.fixture(scope="module")
def noisy_run() -> list:
    options = BenchOptions(**FAST, workers=1, sim=NOISY)
    return plain(run_suite(options, make_suite(options.throws, options.seed, options.sim)))


def test_noise_on_the_bench_changes_the_readings_and_is_reproducible(noisy_run):
    options = BenchOptions(**FAST, workers=1, sim=NOISY)
    again = plain(run_suite(options, make_suite(options.throws, options.seed, options.sim)))
    assert again == noisy_run
    exact = dataclasses.replace(options, sim=SimConfig())
    assert plain(run_suite(exact, make_suite(3, 11, exact.sim)))[0]["trace"] != noisy_run[0]["trace"]


def test_noisy_records_do_not_depend_on_the_worker_count(noisy_run):
    options = BenchOptions(**FAST, workers=2, sim=NOISY)
    assert plain(run_suite(options, make_suite(options.throws, options.seed, options.sim))) == noisy_run


def test_each_cell_of_a_sweep_equals_a_separate_run_of_its_settings():
    options = BenchOptions(**FAST, workers=1)
    cells = sweep.run_sweep(options, sweep.parse_sweep(["profile=exact,coursework", "noise=0.005:0.5"]),
                            say=lambda _line: None)
    assert [c.swept for c in cells] == [{"profile": p, "distance_noise": 0.005, "angle_noise": 0.5}
                                        for p in ("exact", "coursework")]
    for cell, profile in zip(cells, ("exact", "coursework")):
        alone = BenchOptions(**FAST, workers=1, sim=SimConfig(profile=cell.options.sim.profile,
                                                              noise=NoiseConfig(0.005, 0.5)))
        assert alone.sim.profile.name == profile
        assert plain(cell.records) == plain(run_suite(alone, make_suite(3, 11, alone.sim)))


def test_the_cells_are_the_cartesian_product_first_word_outermost():
    axes = sweep.parse_sweep(["profile=exact,coursework", "distance_noise=0,0.01", "max_moves=5"])
    assert sweep.cell_settings(axes) == [
        {"profile": "exact", "distance_noise": 0.0, "max_moves": 5},
        {"profile": "exact", "distance_noise": 0.01, "max_moves": 5},
        {"profile": "coursework", "distance_noise": 0.0, "max_moves": 5},
        {"profile": "coursework", "distance_noise": 0.01, "max_moves": 5}]


def test_paired_levels_go_together_and_unswept_axes_keep_their_flags():
    axes = sweep.parse_sweep(["distance_noise:angle_noise=0:0,0.005:0.5"])
    assert axes == sweep.parse_sweep(["noise=0:0,0.005:0.5"])
    base = BenchOptions(max_moves=9, sim=SimConfig(profile=COURSEWORK, noise=NoiseConfig(angle_deg=2.0)))
    second = sweep.cell_options(base, sweep.cell_settings(axes)[1])
    assert (second.sim.noise, second.sim.profile, second.max_moves) == (NoiseConfig(0.005, 0.5), COURSEWORK, 9)
    only_distance = sweep.cell_options(base, {"distance_noise": 0.01})
    assert only_distance.sim.noise == NoiseConfig(0.01, 2.0)


@pytest.mark.parametrize("words, reason", [
    (["profiles=exact"], "unknown axis 'profiles'"),
    (["profile"], "expected AXIS=V1,V2"),
    (["profile="], "expected AXIS=V1,V2"),
    (["profile=exact,nope"], "not a profile"),
    (["distance_noise=-0.01"], "standard deviation >= 0"),
    (["angle_noise=nan"], "standard deviation >= 0"),
    (["distance_noise=abc"], "bad value in 'abc'"),
    (["max_moves=0"], "move budget >= 1"),
    (["max_moves=2.5"], "bad value"),
    (["noise=0.005"], "has 1 value(s), expected 2"),
    (["noise=0:0,0:0"], "listed twice"),
    (["noise:angle_noise=0:0:0"], "named twice"),
    (["noise=0:0", "angle_noise=1"], "swept in two words"),
])
def test_a_bad_sweep_word_is_refused_in_one_line_with_exit_2(capsys, words, reason):
    with pytest.raises(sweep.SweepError, match=reason.replace("(", r"\(").replace(")", r"\)")):
        sweep.parse_sweep(words)
    assert main(["--strategies", "greedy", "--throws", "1", "--workers", "1", "--no-progress", "--sweep", *words]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and reason in err and "ur10_catch.bench" in err


@pytest.mark.parametrize("flag", ["--distance-noise", "--angle-noise"])
def test_a_negative_noise_flag_is_refused_with_exit_2(capsys, flag):
    assert main(["--strategies", "greedy", "--throws", "1", "--workers", "1", "--no-progress", flag, "-1"]) == 2
    assert "standard deviation" in capsys.readouterr().err


def test_the_json_holds_each_cell_with_its_settings_and_records_and_the_matrix_shows_them(tmp_path, capsys):
    path = tmp_path / "sweep.json"
    argv = ["--strategies", "greedy", "--throws", "2", "--seed", "11", "--max-moves", "40", "--workers", "1",
            "--no-progress", "--sweep", "noise=0:0,0.01:1", "--json", str(path)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    doc = results.read(path)
    assert [k for k, _, _ in results.TOP_FIELDS] == list(doc)
    section = doc["sweep"]
    assert section["words"] == ["noise=0:0,0.01:1"] and section["axes"] == ["distance_noise", "angle_noise"]
    assert [c["settings"] for c in section["cells"]] == [
        {"profile": "coursework", "distance_noise_m": d, "angle_noise_deg": a, "max_moves": 40, "seed": 11,
         "throws": 2}
        for d, a in ((0.0, 0.0), (0.01, 1.0))]
    for cell in section["cells"]:
        assert [(r["strategy"], r["index"]) for r in cell["records"]] == [("greedy", 0), ("greedy", 1)]
        assert cell["summary"][0]["throws"] == 2
    assert section["cells"][0]["records"] == doc["records"]             # the first cell stands for the run
    assert doc["suite"]["distance_noise_m"] == 0.0
    assert section["cells"][0]["records"] != section["cells"][1]["records"]
    head, rows = sweep.matrix(section["cells"], ["greedy"])
    assert head == ["distance_noise", "angle_noise", "greedy caught", "greedy moves median / p95"]
    assert [row[:2] for row in rows] == [["0", "0"], ["0.01", "1"]]
    assert text_table([], (head, rows)) in out


def test_a_recorded_noisy_throw_reads_the_noise_the_bench_s_run_read(tmp_path, noisy_run):
    bench = noisy_run[1]
    made = record_throw("greedy", throw_from_list(bench["throw"], 9.81), tmp_path / "throw.gif", NOISY,
                        FAST["max_moves"], index=1, seed=FAST["seed"], options=RecordOptions(max_frames=4))
    assert results.record_dict(made.record)["trace"] == bench["trace"]
