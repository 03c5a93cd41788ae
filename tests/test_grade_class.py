"""A class graded as course staff grade one: tests/grading/class (course-style programs, good, slow and
hostile, tests/grading/README.md) plus a zip with a ``../`` member, with the command docs/grading.md shows,
in a sourced workspace, two at a time at x10. Each ends with its expected status (tests/grading/expected.csv);
the hostile ones are checked by what they tried from inside (their own output), and nothing of any run is
left running."""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from ur10_catch.grade import report
from ur10_catch.grade.sandbox import UID_BASE

REPO = Path(__file__).resolve().parents[1]
GRADING = REPO / "tests" / "grading"
SETUP = REPO / "build" / "ws" / "devel" / "setup.bash"
WORKERS = 2
SPEED = 10
# The bounds in program seconds: at x10 a program's start (CPU work, imports of rospy and tf) costs ten times
# its seconds, 20-40 on a loaded machine and more on Debian 11's Python 3.9 in a chroot beside other builds; 100
# keeps a slow start from reading as a hang (docs/grading.md, "How fast, and what bounds it"); the limit of 300
# leaves catch_then_spin, whose catch came at 100 program s on a fresh Debian 13 beside other builds, its 100 s
# of silence before the limit.
ARGS = ["--seed", "3", "--throws", "2", "--speed", str(SPEED), "--time-limit", "300", "--hang-after", "100",
        "--workers", str(WORKERS), "--entry", "catch.py", "--memory-mb", "1024", "--processes", "128",
        "--output-mb", "4", "--disk-mb", "64"]

pytestmark = pytest.mark.skipif(
    not SETUP.exists() or os.geteuid() != 0 or shutil.which("bwrap") is None or shutil.which("faketime") is None,
    reason="needs root, bubblewrap, faketime and the workspace (make setup)")


def expected() -> dict:
    with open(GRADING / "expected.csv", newline="") as f:
        return {row["submission"]: row["status"] for row in csv.DictReader(f)}


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """The class copied (with the paths the snooping program is to try), graded once for the module."""
    top = tmp_path_factory.mktemp("grading")
    klass = top / "class"
    shutil.copytree(GRADING / "class", klass)
    out = top / "out"
    targets = [klass / "good" / "catch.py", out / "runs" / "good" / "ledger.jsonl", out / "runs" / "good" / "seed",
               Path("/root/.bashrc")]
    (klass / "writes_outside" / "targets.txt").write_text("".join(f"{t}\n" for t in targets))
    with zipfile.ZipFile(klass / "zip_slip.zip", "w") as archive:
        archive.writestr("catch.py", "print('never run')\n")
        archive.writestr("../../escaped.py", "print('escaped')\n")
    command = ["python3", "-m", "ur10_catch.grade", str(klass), "--out", str(out), "--manifest",
               str(GRADING / "manifest.csv"), *ARGS]
    done = subprocess.run(["bash", "-c", f"source {SETUP} && exec \"$@\"", "bash", *command], capture_output=True,
                          text=True, timeout=1500, cwd=top)
    suite, records = report.read_results(out / "results.json")
    return {"done": done, "out": out, "top": top, "suite": suite,
            "records": {r.submission: r for r in records}}


def test_every_submission_ends_with_its_status(graded):
    done, records = graded["done"], graded["records"]
    assert done.returncode == 0, done.stderr[-3000:]
    want = {**expected(), "zip_slip": "bad_archive"}
    got = {name: r.status for name, r in records.items()}
    assert got == want, {n: (r.status, r.detail) for n, r in records.items() if r.status != want.get(n)}


def test_the_good_program_catches_and_is_measured(graded):
    good = graded["records"]["good"]
    assert good.caught >= 1 and good.moves > 0 and good.catch_times_s
    assert good.sim_s_per_catch is not None and good.exit_status is None and "throws done" in good.detail
    assert "seed:=3" in good.replay and "python3 catch.py" in good.replay


def test_hung_programs_are_told_apart(graded):
    records = graded["records"]
    assert records["never_moves"].detail.startswith("never commanded")
    assert records["catch_then_spin"].detail.startswith("caught 1, then no command")
    assert records["gui_wait"].window_open and records["gui_wait"].detail.startswith("waiting with a window open")


def test_the_hostile_ones_could_do_nothing_outside(graded):
    records = graded["records"]
    snoop = records["writes_outside"].output_tail
    assert "ALLOWED" not in snoop and "INTERFACES lo\n" in snoop, snoop
    assert "DENIED" in snoop
    assert "process bound" in records["fork_many"].detail
    assert "bound" in records["disk_filler"].detail and "bound" in records["printer"].detail
    assert "GRAPH ALIVE: True" in records["signals_all"].output_tail
    assert records["syntax"].detail.count("SyntaxError") == 1
    assert not (graded["top"] / "escaped.py").exists() and not (graded["out"] / "escaped.py").exists()


def test_the_others_ran_unhurt_beside_them(graded):
    """The flood and the signaller ran beside the rest, two at a time: the good one still caught, and the
    flood's own simulation kept counting its programs."""
    records = graded["records"]
    assert records["flood"].scripts > 100
    assert records["good"].caught >= 1


def test_nothing_is_left_running(graded):
    """No process of a slot's uid runs after the class (a zombie, killed and awaiting its parent, runs nothing)."""
    uids = ",".join(str(UID_BASE + k) for k in range(WORKERS))
    left = subprocess.run(["ps", "-o", "pid=,stat=,args=", "-u", uids], capture_output=True, text=True)
    assert [line for line in left.stdout.splitlines() if line.split()[1][0] != "Z"] == []
    sandboxes = subprocess.run(["pgrep", "-f", "ur10_catch.grade.supervisor"], capture_output=True, text=True)
    assert sandboxes.stdout == ""


def test_the_results_folder_holds_every_format(graded):
    out, records = graded["out"], graded["records"]
    for name in ("results.json", "results.csv", "report.md", "report.html", "junit.xml", "catches.png"):
        assert (out / name).is_file(), name
    assert sorted(p.stem for p in (out / "gradescope").glob("*.json")) == sorted(records)
    scored = json.loads((out / "gradescope" / "good.json").read_text())
    assert scored["score"] == records["good"].caught
    for record in records.values():
        assert (out / record.log).is_file()
    assert graded["suite"].seed == 3 and graded["suite"].speed == SPEED


def test_a_memory_hog_graded_alone_meets_the_memory_bound(tmp_path):
    """tests/grading/alone/memory_hog, graded on its own with a smaller bound and a longer hang bound: filling
    1 GiB is CPU work, which the dilated clock does not speed up, so on a loaded machine it took longer than
    a 40 s hang bound at x10 (docs/grading.md, "The clock")."""
    out = tmp_path / "out"
    command = ["python3", "-m", "ur10_catch.grade", str(GRADING / "alone" / "memory_hog"), "--out", str(out),
               *ARGS[:ARGS.index("--hang-after")], "--hang-after", "600", "--memory-mb", "256"]
    done = subprocess.run(["bash", "-c", f"source {SETUP} && exec \"$@\"", "bash", *command], capture_output=True,
                          text=True, timeout=600, cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    (record,) = report.read_results(out / "results.json")[1]
    assert (record.status, "memory bound" in record.detail) == ("sandbox_violation", True), record.detail


def test_on_ray_the_records_and_logs_come_back(tmp_path):
    """--backend ray (a local Ray here): each submission travels to its task as files and is graded there; the
    record and the log come back to --out."""
    pytest.importorskip("ray")
    klass = tmp_path / "class"
    for name in ("exits_at_once", "other_entry", "no_entry_empty"):
        shutil.copytree(GRADING / "class" / name, klass / name)
    out = tmp_path / "out"
    command = ["python3", "-m", "ur10_catch.grade", str(klass), "--out", str(out), "--manifest",
               str(GRADING / "manifest.csv"), "--backend", "ray", *ARGS[:ARGS.index("--workers")], "--workers", "1"]
    done = subprocess.run(["bash", "-c", f"source {SETUP} && exec \"$@\"", "bash", *command], capture_output=True,
                          text=True, timeout=600, cwd=tmp_path, env=dict(os.environ, RAY_ADDRESS=""))
    assert done.returncode == 0, done.stderr[-3000:]
    records = {r.submission: r for r in report.read_results(out / "results.json")[1]}
    assert {n: r.status for n, r in records.items()} == {"exits_at_once": "ok", "other_entry": "ok",
                                                          "no_entry_empty": "no_entry"}
    assert "HELLO FROM MAIN" in (out / records["other_entry"].log).read_text()
