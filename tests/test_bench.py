"""The benchmark: JSON of the documented schema, the table from the run's own numbers, seeded suites,
records independent of the worker count, the report with its plots, the GIF, and the --ros mode."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from PIL import Image

from ur10_catch.bench import results, ros_bench
from ur10_catch.bench.cli import main, options_from, parser
from ur10_catch.bench.recording import RecordOptions, record_throw
from ur10_catch.bench.ros_bench import Processes, RosBenchError, free_port, ros_environment
from ur10_catch.bench.suite import throw_from_list
from ur10_catch.bench.table import summarise, summarise_one
from ur10_catch.game.runner import ThrowRecord
from ur10_catch.strategies import STRATEGIES

BASE = ["--strategies", "greedy", "--throws", "3", "--workers", "1", "--no-progress"]


def run_bench(tmp_path: Path, *extra: str, name: str = "bench.json") -> dict:
    path = tmp_path / name
    assert main([*BASE, "--json", str(path), *extra]) == 0
    return results.read(path)


WALL_TIMES = ("wall_time_s", "move_wall_time_s")


def without_wall_times(doc: dict) -> list:
    return [{k: v for k, v in r.items() if k not in WALL_TIMES} for r in doc["records"]]


@pytest.fixture(scope="module")
def seed_11(tmp_path_factory) -> dict:
    return run_bench(tmp_path_factory.mktemp("bench"), "--seed", "11")


def test_json_has_the_documented_schema(seed_11):
    assert [k for k, _, _ in results.TOP_FIELDS] == list(seed_11)
    assert seed_11["suite"] == {"throws": 3, "seed": 11, "max_moves": 300, "gravity_mps2": 9.81,
                                "profile": "coursework", "distance_noise_m": 0.0, "angle_noise_deg": 0.0}
    assert seed_11["sweep"] is None
    assert [r["index"] for r in seed_11["records"]] == [0, 1, 2]
    for r in seed_11["records"]:
        assert list(r) == list(results.RECORD_KEYS)
        assert r["strategy"] == "greedy" and len(r["throw"]) == 6
        assert len(r["trace"]) == r["moves"] and all(len(step) == 5 for step in r["trace"])
        assert 0 <= r["refused"] <= r["moves"] <= 300
        assert r["caught"] == (r["distance_error_m"] < 0.05 and r["angular_error_deg"] < 5.0)
        assert r["trace"][-1][:2] == [r["distance_error_m"], r["angular_error_deg"]]


def test_the_printed_table_holds_the_run_s_numbers(tmp_path, capsys):
    doc = run_bench(tmp_path, "--seed", "11")
    out = capsys.readouterr().out
    s = doc["summary"][0]
    row = next(line for line in out.splitlines() if line.startswith("greedy"))
    caught = sum(r["caught"] for r in doc["records"])
    assert s["caught"] == caught and f"({caught}/3)" in row
    assert row.split()[4:7] == [f"{s['moves_median']:g}", str(s["moves_p95"]), str(s["moves_max"])]
    assert s["moves_max"] == max(r["moves"] for r in doc["records"])
    assert "catch rate" in out and "wall ms/move" in out


def test_same_seed_same_records_other_seed_other_records(tmp_path, seed_11):
    again = run_bench(tmp_path, "--seed", "11")
    other = run_bench(tmp_path, "--seed", "12", name="other.json")
    assert without_wall_times(again) == without_wall_times(seed_11)
    assert [r["throw"] for r in other["records"]] != [r["throw"] for r in seed_11["records"]]
    assert without_wall_times(other) != without_wall_times(seed_11)


def test_also_seed_runs_a_second_suite_reported_beside_the_first(tmp_path, seed_11):
    doc = run_bench(tmp_path, "--seed", "11", "--also-seed", "12")
    assert without_wall_times(doc) == without_wall_times(seed_11)
    (other,) = doc["other_suites"]
    assert other["seed"] == 12 and other["throws"] == 3
    twelve = run_bench(tmp_path, "--seed", "12", name="twelve.json")
    assert without_wall_times(other) == without_wall_times(twelve)
    assert other["summary"][0]["caught"] == sum(r["caught"] for r in other["records"])


def test_records_do_not_depend_on_the_worker_count(tmp_path, seed_11):
    doc = run_bench(tmp_path, "--seed", "11", "--workers", "2")
    assert doc["workers"] == 2
    assert without_wall_times(doc) == without_wall_times(seed_11)


def test_summary_figures():
    records = [ThrowRecord(i, "s", caught=m < 50, moves=m, refused=1, sim_time_s=m / 2.0, wall_time_s=m / 1000.0,
                           move_wall_time_s=0.0, distance_error_m=0.1, angular_error_deg=1.0)
               for i, m in enumerate((10, 20, 30, 40, 100))]
    s = summarise_one("s", records)
    assert (s.caught, s.moves_median, s.moves_p95, s.moves_max, s.refused) == (4, 30, 100, 100, 5)
    assert s.sim_time_median_s == 15.0 and s.wall_ms_per_move == pytest.approx(1.0)
    assert s.wall_ms_per_throw_median == pytest.approx(30.0)


def test_default_strategies_are_all_registered_ones():
    assert options_from(parser().parse_args([])).strategies == tuple(STRATEGIES)


def test_an_unknown_strategy_is_refused(capsys):
    assert main(["--strategies", "no_such", "--throws", "1", "--workers", "1", "--no-progress"]) == 2
    assert "unknown strategy 'no_such'" in capsys.readouterr().err


def test_report_embeds_table_and_plots(tmp_path):
    doc = run_bench(tmp_path, "--seed", "11", "--report", str(tmp_path / "docs"))
    text = (tmp_path / "docs" / "benchmarks.md").read_text()
    assert doc["command"] in text and "| strategy |" in text
    moves_per_s = doc["summary"][0]["moves_per_s"]
    assert f"- greedy's moves in the run above: {moves_per_s:.0f} moves/s per process" in text
    assert "`python tools/speed.py moves`" in text   # the simulation's own speed: the tools', not measured here
    links = [line.split("](")[1].rstrip(")") for line in text.splitlines() if line.startswith("![")]
    assert len(links) == 3
    for link in links:
        assert (tmp_path / "docs" / link).stat().st_size > 10_000
    for name, _, _ in results.RECORD_FIELDS:
        assert f"`{name}`" in text


def test_a_document_s_records_read_back_as_throw_records_give_its_summary_and_throw(seed_11):
    records = results.read_records(seed_11["records"])
    assert all(type(r) is ThrowRecord for r in records)
    assert [s.as_dict() for s in summarise(records, ["greedy"])] == seed_11["summary"]
    assert [results.record_dict(r) for r in records] == seed_11["records"]
    index = results.pick_throw(records)
    assert results.throw_of(records, index) == seed_11["records"][index]["throw"]


def test_a_ros_record_keeps_from_start_after_the_bench_s_fields():
    record = results.RosThrowRecord(0, "greedy", True, 2, 0, 4.0, 0.1, 0.05, 0.01, 1.0, [], None, from_start=False)
    written = results.record_dict(record)
    assert list(written) == [*results.RECORD_KEYS, "from_start"] and written["from_start"] is False
    assert results.read_records([written], results.RosThrowRecord) == [record]
    with pytest.raises(ValueError, match="fields"):
        results.read_records([written])          # a bench record has no from_start


def test_recording_renders_the_throw(tmp_path, seed_11):
    record = seed_11["records"][0]
    gif = tmp_path / "throw.gif"
    made = record_throw("greedy", throw_from_list(record["throw"], 9.81), gif, options=RecordOptions(max_frames=4))
    assert (made.record.caught, made.record.moves) == (record["caught"], record["moves"])
    with Image.open(gif) as image:
        assert 3 <= image.n_frames == made.frames <= 4 + 3


SETUP = Path(__file__).resolve().parents[1] / "build" / "ws" / "devel" / "setup.bash"   # make setup's
# The ROS runs start this Python's nodes: they need rospy here too (make test-compat's Python 3.8 has none).
NO_ROS = not SETUP.is_file() or importlib.util.find_spec("rospy") is None


def test_wait_for_master_says_when_no_master_comes_up():
    never = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        with pytest.raises(RosBenchError, match="did not come up within 1 s"):
            ros_bench.wait_for_master(f"http://localhost:{free_port()}", never, 1.0)
    finally:
        never.kill()
        never.wait()


@pytest.mark.skipif(NO_ROS, reason="needs the catkin workspace (make setup) and rospy in this Python")
def test_ros_client_says_when_the_simulation_never_comes_up():
    with tempfile.TemporaryDirectory() as tmp:
        port = free_port()
        procs = Processes(ros_environment(SETUP, port, Path(tmp)), Path(tmp), 5.0)
        try:
            core = procs.start("roscore", ["roscore", "-p", str(port)])
            ros_bench.wait_for_master(f"http://localhost:{port}", core, 30)
            client = procs.start("client", [sys.executable, "-m", "ur10_catch.ros.bench_client", "--strategy",
                                            "greedy", "--throws", "1", "--max-moves", "5", "--timeout", "1",
                                            "--out", str(Path(tmp) / "out.json")])
            assert client.wait(60) == 3
            assert "did not come up within 1 s" in procs.tail("client")
        finally:
            procs.stop_all()


@pytest.mark.skipif(NO_ROS, reason="needs the catkin workspace (make setup) and rospy in this Python")
def test_ros_mode_matches_in_process(tmp_path, seed_11):
    doc = run_bench(tmp_path, "--seed", "11", "--throws", "2", "--ros", "--ros-throws", "2",
                   "--ros-setup", str(SETUP), "--ros-rounds", "2")
    ros = doc["ros"]
    assert list(ros) == ["throws", "records", "comparison"]   # no floors measured beside (tools/speed.py's)
    assert ros["throws"] == 2 and len(ros["records"]) == 2
    row = ros["comparison"][0]
    assert row["rounds"] == 2 and row["same_outcome"] == 2 and row["ros_ms_per_move"] > 0 and row["moves"] == sum(
        r["moves"] for r in doc["records"])
    assert [r["throw"] for r in ros["records"]] == [r["throw"] for r in seed_11["records"][:2]]


def test_paired_rounds_give_the_median_of_each_rounds_own_overhead():
    rows = [{"strategy": "greedy", "same_outcome": same, **dict.fromkeys(ros_bench.MEDIAN_KEYS, 1.0),
             "overhead_ms_per_move": overhead} for same, overhead in ((3, 0.9), (2, 0.2), (3, 0.4))]
    row = ros_bench._median_row(rows)
    assert row["overhead_ms_per_move"] == 0.4 and row["same_outcome"] == 2 and row["rounds"] == 3


def test_also_profile_runs_the_course_model_beside_the_first(tmp_path, seed_11):
    doc = run_bench(tmp_path, "--seed", "11", "--also-profile", "coursework")
    assert without_wall_times(doc) == without_wall_times(seed_11)
    (other,) = doc["other_suites"]
    assert other["profile"] == "coursework" and other["seed"] == 11
    course = run_bench(tmp_path, "--seed", "11", "--profile", "coursework", name="course.json")
    assert course["suite"]["profile"] == "coursework"
    assert without_wall_times(other) == without_wall_times(course)
    assert all(r["throw"][:3] == [0.0, 0.0, 2.0] for r in course["records"])   # the staff's launch point


@pytest.mark.parametrize("flag", ["--speed", "--profile-moves", "--floor-calls=30"])
def test_the_instruments_are_the_tools_not_the_bench_s_flags(flag, capsys):
    with pytest.raises(SystemExit):
        parser().parse_args([flag])
    assert "unrecognized arguments" in capsys.readouterr().err


def test_the_ros_table_has_no_floor_columns():
    row = {"strategy": "greedy", "throws": 2, "caught_over_ros": 2, "moves": 9, "same_outcome": 2,
           **dict.fromkeys(ros_bench.MEDIAN_KEYS, 1.0)}
    headings, (cells,) = ros_bench.ros_cells({"comparison": [row]})
    assert len(headings) == len(cells) and not any("boundary" in h or "floor" in h for h in headings)
    assert cells[headings.index("ROS overhead ms/move")] == "1.00"


def test_the_recorded_command_holds_no_path_of_this_machine(tmp_path):
    """docs/benchmarks.md prints the command that made it: a path below the working folder is written
    relative to it; others stay as typed."""
    from ur10_catch.bench.cli import recorded_command
    setup = tmp_path / "build" / "ws" / "devel" / "setup.bash"
    words = ["--ros", "--ros-setup", str(setup), f"--json={tmp_path / 'b.json'}", "--report", "/opt/x y"]
    assert recorded_command(words, here=tmp_path) == ("python -m ur10_catch.bench --ros --ros-setup "
                                                      "build/ws/devel/setup.bash --json=b.json --report '/opt/x y'")
