"""The grading report's files (grade/report.py), from a suite and a few records made by hand: each file is there,
reads back, and holds what staff and Gradescope / CI expect, with a student's text escaped wherever it lands."""

from __future__ import annotations

import csv
import json
import re
import xml.etree.ElementTree as ET

import pytest

from ur10_catch.grade import report
from ur10_catch.grade.record import CRASHED, NO_ENTRY, OK, GradeRecord, Suite
from ur10_catch.grade.submissions import file_name

NASTY = "<script>alert(1)</script>&\"'"
SUITE = Suite(seed=7, throws=3, profile="coursework", speed=4.0, time_limit_s=300.0)


def make_records() -> list:
    alice = GradeRecord("alice", OK, detail="its throws were done", entry="main.py", throws=3, caught=3,
                        catch_times_s=[12.5, 40.25, 101.0], moves=30, scripts=20, service_moves=10, refused=1,
                        would_have_hit=2, sim_s=45.5, program_s=120.25, wall_s=31.4567, exit_status=0,
                        last_command_s=119.0, window_open=True, log="logs/alice.log",
                        replay="ur10_catch replay --seed 7 alice")
    mallory = GradeRecord("mallory", CRASHED, detail=f"exit status 1 {NASTY}", entry="run | me.py", throws=3,
                          caught=1, catch_times_s=[55.0], moves=7, scripts=7, sim_s=9.0, program_s=60.0,
                          wall_s=15.0, exit_status=1, last_command_s=58.5,
                          traceback=f"Traceback (most recent call last):\n  File \"a.py\"\nValueError: {NASTY}",
                          output_tail=f"\x1b[31mred\x1b[0m {NASTY}\n", log="logs/mallory log.txt",
                          replay=f"echo '{NASTY}' ```")
    nobody = GradeRecord("nobody", NO_ENTRY, detail="no entry script")
    evil = GradeRecord("../evil name", OK, throws=3, caught=2, catch_times_s=[3.0, 4.0], moves=4, sim_s=2.0,
                       wall_s=2.6)
    return [nobody, mallory, alice, evil]


@pytest.fixture
def written(tmp_path):
    records = make_records()
    paths = report.write_all(tmp_path / "out", SUITE, records, "ur10_catch grade subs/ --seed 7 --speed 4",
                             wall_s=123.4, workers=4)
    return tmp_path / "out", paths, records


def test_every_file_is_written_where_it_says(written):
    out, paths, _ = written
    assert set(paths) == set(report.FILES)
    for kind, name in report.FILES.items():
        assert paths[kind] == out / name and paths[kind].exists()
    assert sorted(p.name for p in paths["gradescope"].iterdir()) == [
        ".._evil_name.json", "alice.json", "mallory.json", "nobody.json"]


def test_results_json_reads_back_equal(written):
    out, paths, records = written
    data = json.loads(paths["json"].read_text())
    assert list(data) == ["suite", "command", "wall_s", "workers", "submissions"]
    assert data["wall_s"] == 123.4 and data["workers"] == 4 and data["command"].startswith("ur10_catch grade")
    assert [s["submission"] for s in data["submissions"]] == ["../evil name", "alice", "mallory", "nobody"]
    suite, back = report.read_results(paths["json"])
    assert suite == SUITE
    assert [r.as_dict() for r in back] == [r.as_dict() for r in sorted(records, key=lambda r: r.submission)]


def test_csv_rows_and_columns(written):
    _, paths, _ = written
    with paths["csv"].open(newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    assert tuple(reader.fieldnames) == report.CSV_COLUMNS
    by_name = {r["submission"]: r for r in rows}
    assert [r["submission"] for r in rows] == ["../evil name", "alice", "mallory", "nobody"]
    alice, nobody, mallory = by_name["alice"], by_name["nobody"], by_name["mallory"]
    assert alice["wall_s"] == "31.457" and alice["sim_s_per_catch"] == "15.167" and alice["moves_per_catch"] == "10.000"
    assert alice["caught"] == "3" and alice["window_open"] == "true" and alice["exit_status"] == "0"
    assert nobody["exit_status"] == "" and nobody["last_command_s"] == "" and nobody["sim_s_per_catch"] == ""
    assert nobody["moves_per_catch"] == "" and nobody["sim_s"] == "0.000" and nobody["window_open"] == "false"
    assert mallory["detail"] == f"exit status 1 {NASTY}" and mallory["entry"] == "run | me.py"


def test_html_escapes_the_students_text(written):
    _, paths, _ = written
    text = paths["html"].read_text()
    assert "<script>" not in text
    assert "&lt;script&gt;alert(1)&lt;/script&gt;&amp;&quot;&#x27;" in text
    assert "data:image/png;base64,iVBORw0KGgo" in text        # the plot inline: the PNG signature, base64
    assert 'href="logs/mallory%20log.txt"' in text
    assert "background: #ffcdd2" in text and "background: #c8e6c9" in text   # crashed and ok cells coloured
    assert text.count("<tr>") == 1 + 4


def test_markdown_has_a_row_per_submission(written):
    _, paths, records = written
    text = paths["markdown"].read_text()
    rows = [line for line in text.splitlines() if line.startswith("| ")]
    assert len(rows) == 1 + len(records)              # the head and a row each
    assert rows[0].startswith("| submission | status | caught/throws")
    for r in records:
        assert sum(line.startswith(f"| {r.submission} |") for line in rows) == 1
    assert "| alice | ok | 3/3 | 30 | 10.0 | 15.2 |" in text
    assert "| nobody | no_entry | 0/3 | 0 | - | - |" in text
    outside_code = re.sub(r"(`{3,})\n.*?\n\1", "", text, flags=re.S)   # code blocks hold it verbatim, rightly
    assert "<script>" in text and "<script>" not in outside_code and "&lt;script&gt;" in outside_code
    assert "![" in text and "(catches.png)" in text
    assert "seed 7, 3 throws, profile coursework, speed x4, time limit 300 s, full catch" in text
    assert "4 submissions: 2 ok, 1 crashed, 1 no_entry; 123.4 s wall in all, 4 workers." in text
    assert "````\necho '" in text                     # a replay holding ``` gets a longer fence
    assert "[logs/alice.log](logs/alice.log)" in text


def test_gradescope_results_format(written):
    _, paths, _ = written
    folder = paths["gradescope"]
    for name, caught, status in (("alice", 3, OK), ("mallory", 1, CRASHED), ("nobody", 0, NO_ENTRY),
                                 (".._evil_name", 2, OK)):
        data = json.loads((folder / f"{name}.json").read_text())
        assert {"score", "execution_time", "output", "tests", "leaderboard"} <= set(data)
        assert isinstance(data["score"], float) and data["score"] == caught
        assert isinstance(data["execution_time"], int) and isinstance(data["output"], str)
        assert data["output"].startswith(status)
        names = [t["name"] for t in data["tests"]]
        assert names == ["throw 1 caught", "throw 2 caught", "throw 3 caught", "ran to the end without a fault"]
        for t in data["tests"]:
            assert {"name", "score", "max_score", "output", "visibility"} <= set(t)
            assert t["visibility"] in ("hidden", "after_due_date", "after_published", "visible")
            assert isinstance(t["output"], str)
        assert [t["max_score"] for t in data["tests"]] == [1, 1, 1, 0]
        assert [t["score"] for t in data["tests"][:3]] == [1.0 if k < caught else 0.0 for k in range(3)]
        assert sum(t["score"] for t in data["tests"]) == data["score"]
        board = data["leaderboard"]
        assert [(e["name"], e["order"]) for e in board] == [
            ("caught", "desc"), ("moves per catch", "asc"), ("sim s per catch", "asc")]
        assert all(isinstance(e["value"], (int, float)) for e in board) and board[0]["value"] == caught
    alice = json.loads((folder / "alice.json").read_text())
    assert alice["execution_time"] == 31 and alice["leaderboard"][1]["value"] == 10.0
    assert alice["tests"][1]["output"] == "caught at 40.2 s of the program's time"
    nobody = json.loads((folder / "nobody.json").read_text())
    assert nobody["leaderboard"][1]["value"] == report.NO_CATCH_VALUE
    assert nobody["tests"][0]["output"] == "not caught"
    mallory = json.loads((folder / "mallory.json").read_text())
    assert "ValueError" in mallory["tests"][-1]["output"] and mallory["tests"][-1]["output"].startswith("crashed")


def test_a_name_with_slashes_stays_inside_the_gradescope_folder(written):
    _, paths, _ = written
    folder = paths["gradescope"].resolve()
    for p in folder.parent.rglob("*.json"):
        if p.name != "results.json":
            assert p.resolve().parent == folder
    assert file_name("../evil name") == ".._evil_name"
    assert file_name("..") == "_.." and file_name("") == "_"
    assert "/" not in file_name("a/b\\c") and file_name("ok-1.2_x") == "ok-1.2_x"


def test_names_that_map_to_one_file_get_distinct_files(tmp_path):
    records = [GradeRecord("a b", OK), GradeRecord("a_b", OK), GradeRecord("A_B", OK)]
    written = report.write_gradescope(tmp_path, SUITE, records)
    assert len({p.name.lower() for p in written.values()}) == 3


def test_junit_parses_and_counts_failures(written):
    _, paths, _ = written
    root = ET.parse(paths["junit"]).getroot()          # parses: the ESC in mallory's output was dropped
    assert root.tag == "testsuite" and root.get("name") == "ur10_catch grading"
    assert root.get("tests") == "4" and root.get("errors") == "0" and root.get("time") == "123.400"
    assert root.get("failures") == "3"                 # mallory crashed, nobody had no entry, evil missed one
    cases = {c.get("name"): c for c in root.iter("testcase")}
    assert set(cases) == {"alice", "mallory", "nobody", "../evil name"}
    assert cases["alice"].find("failure") is None and cases["alice"].get("time") == "31.457"
    assert all(c.get("classname") == "grading" for c in cases.values())
    message = cases["mallory"].find("failure").get("message")
    assert message == f"caught 1 of 3: crashed: exit status 1 {NASTY}"
    assert cases["../evil name"].find("failure").get("message") == "caught 2 of 3: ok"
    assert cases["mallory"].find("system-out").text == f"[31mred[0m {NASTY}\n"


def test_the_plot_is_a_png(written):
    _, paths, _ = written
    assert paths["plot"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_no_records_and_many_records(tmp_path):
    paths = report.write_all(tmp_path / "none", SUITE, [], "grade", wall_s=0.0, workers=1)
    assert paths["plot"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert ET.parse(paths["junit"]).getroot().get("tests") == "0"
    assert report.read_results(paths["json"]) == (SUITE, [])
    many = [GradeRecord(f"s{k:02d}", OK, caught=k % 4, catch_times_s=[10.0 * j for j in range(k % 4)])
            for k in range(30)]
    paths = report.write_all(tmp_path / "many", SUITE, many, "grade", wall_s=10.0, workers=8)
    assert paths["plot"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(list(paths["gradescope"].iterdir())) == 30


def test_catch_steps_run_from_zero_to_the_time_limit():
    r = GradeRecord("x", OK, caught=2, catch_times_s=[50.0, 20.0, 400.0])
    assert report.catch_steps(r, 300.0) == ([0.0, 20.0, 50.0, 300.0], [0, 1, 2, 2])
    assert report.catch_steps(GradeRecord("y", OK), 300.0) == ([0.0, 300.0], [0, 0])


def test_progress_line():
    alice = make_records()[2]
    assert report.progress_line(3, 10, alice, 42.7) == "[ 3/10] 00:42 alice: ok, caught 3/3"
    mallory = make_records()[1]
    assert report.progress_line(10, 10, mallory, 3725).startswith("[10/10] 1:02:05 mallory: crashed, caught 1/3 (")
    assert report.progress_line(0, 5, None, 0.0) == "[0/5] 00:00 grading..."


def test_long_tracebacks_keep_both_ends():
    text = "\n".join(f"line {k}" for k in range(100))
    cut = report.excerpt(text, 10).splitlines()
    assert len(cut) == 10 and cut[0] == "line 0" and cut[-1] == "line 99" and "left out" in cut[5]
    assert report.excerpt("a\nb", 10) == "a\nb"
