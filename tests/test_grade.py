"""The grader's parts that need no ROS graph: submissions (safe unzip, entries), the ledger, the status of a
run, and the dilated clock's timed waits (libfaketime with the package's shim)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path
from types import SimpleNamespace

import pytest

from ur10_catch.game import ledger
from ur10_catch.grade import clock, verdict
from ur10_catch.grade.options import GradeOptions
from ur10_catch.grade.plan import DONE, EXITED, STALLED, TIME_LIMIT, Limits, RunOutcome
from ur10_catch.grade.record import BAD_ARCHIVE, CRASHED, HUNG, NO_ENTRY, OK, SANDBOX_VIOLATION, TIMED_OUT, Suite
from ur10_catch.grade.submissions import (
    BadSubmission,
    Submission,
    Unpacking,
    discover,
    find_entry,
    private_copy,
    read_manifest,
)

REPO = Path(__file__).resolve().parents[1]


def _zip(path: Path, members: dict, links: dict = None) -> Path:
    with zipfile.ZipFile(path, "w") as archive:
        for name, text in members.items():
            archive.writestr(name, text)
        for name, target in (links or {}).items():
            info = zipfile.ZipInfo(name)
            info.external_attr = 0o120777 << 16      # a symbolic link
            archive.writestr(info, target)
    return path


@pytest.mark.parametrize("name", ["../escape.py", "a/../../escape.py", "/etc/escape.py", "C:/escape.py"])
def test_a_zip_member_outside_its_folder_is_a_bad_archive_and_nothing_lands_outside(tmp_path, name):
    archive = _zip(tmp_path / "evil.zip", {"catch.py": "print(1)\n", name: "print(2)\n"})
    with pytest.raises(BadSubmission) as refused:
        private_copy(Submission("evil", archive), tmp_path / "out" / "copy")
    assert refused.value.status == BAD_ARCHIVE and "outside" in refused.value.reason
    assert not (tmp_path / "escape.py").exists() and not (tmp_path / "out" / "escape.py").exists()


def test_a_zip_holding_a_link_is_a_bad_archive(tmp_path):
    archive = _zip(tmp_path / "link.zip", {"catch.py": "print(1)\n"}, links={"secret": "/etc/shadow"})
    with pytest.raises(BadSubmission, match="symbolic link"):
        private_copy(Submission("link", archive), tmp_path / "copy")


def test_a_zip_unpacking_past_its_bound_stops_there(tmp_path):
    archive = _zip(tmp_path / "bomb.zip", {"catch.py": "x" * 10_000, "big.txt": "0" * 200_000})
    with pytest.raises(BadSubmission, match="bound"):
        private_copy(Submission("bomb", archive), tmp_path / "copy", Unpacking(max_bytes=100_000))
    with pytest.raises(BadSubmission, match="members"):
        private_copy(Submission("bomb", archive), tmp_path / "copy2", Unpacking(max_files=1))


def test_a_zip_packed_in_one_top_folder_is_entered_there(tmp_path):
    archive = _zip(tmp_path / "alice.zip", {"alice/catch.py": "print(1)\n", "alice/lib.py": ""})
    folder = private_copy(Submission("alice", archive), tmp_path / "copy")
    assert folder == tmp_path / "copy" / "alice" and (folder / "catch.py").is_file()


def test_a_folder_is_copied_without_its_links(tmp_path):
    source = tmp_path / "bob"
    source.mkdir()
    (source / "catch.py").write_text("print(1)\n")
    (source / "passwd").symlink_to("/etc/passwd")
    folder = private_copy(Submission("bob", source), tmp_path / "copy")
    assert (folder / "catch.py").is_file() and not (folder / "passwd").exists()


def test_entries(tmp_path):
    (tmp_path / "a.py").write_text("")
    assert find_entry(tmp_path, None) == "a.py"
    (tmp_path / "b.py").write_text("")
    with pytest.raises(BadSubmission, match="several candidate") as several:
        find_entry(tmp_path, None)
    assert several.value.status == NO_ENTRY
    assert find_entry(tmp_path, "b.py") == "b.py"
    for missing in ("catch.py", "../a.py", "/etc/passwd"):
        with pytest.raises(BadSubmission, match="no entry script"):
            find_entry(tmp_path, missing)
    with pytest.raises(BadSubmission, match="no Python script"):
        find_entry(tmp_path / "sub" if (tmp_path / "sub").mkdir() is None else tmp_path, None)


def test_a_class_folder_gives_one_submission_per_folder_and_zip(tmp_path):
    for name in ("carol", "dave"):
        (tmp_path / "class" / name).mkdir(parents=True)
    (tmp_path / "class" / "carol" / "catch.py").write_text("")
    _zip(tmp_path / "class" / "erin.zip", {"catch.py": ""})
    (tmp_path / "class" / "notes.txt").write_text("not a submission")
    found = discover([tmp_path / "class"])
    assert [(s.name, s.is_zip) for s in found] == [("carol", False), ("dave", False), ("erin", True)]
    assert [s.name for s in discover([tmp_path / "class" / "carol"])] == ["carol"]
    assert [s.name for s in discover([tmp_path / "class" / "dave"])] == ["dave"]   # empty: graded no_entry


def test_a_relative_results_folder_is_made_absolute(monkeypatch, tmp_path):
    """Each run's folder is bound into its sandbox and is the supervisor's cwd: a relative one would be
    looked for below itself."""
    monkeypatch.chdir(tmp_path)
    assert GradeOptions(Suite(seed=1, throws=2), Path("grades")).out == tmp_path / "grades"


def test_the_manifest(tmp_path):
    (tmp_path / "m.csv").write_text("submission,entry\nalice,main.py\n bob , src/run.py\n")
    assert read_manifest(tmp_path / "m.csv") == {"alice": "main.py", "bob": "src/run.py"}
    (tmp_path / "bad.csv").write_text("name,script\nalice,main.py\n")
    with pytest.raises(ValueError, match="header"):
        read_manifest(tmp_path / "bad.csv")
    options = GradeOptions(Suite(seed=1, throws=2), tmp_path, entry="catch.py", entries={"alice": "main.py"})
    assert (options.entry_for("alice"), options.entry_for("bob")) == ("main.py", "catch.py")


def test_the_ledger_keeps_every_catch_and_throw_and_thins_plain_commands(tmp_path):
    now = [100.0]
    writer = ledger.LedgerWriter(str(tmp_path / "ledger.jsonl"), clock=lambda: now[0])
    world = SimpleNamespace(throws=1, catches=0, refused=0, would_have_hit={"floor": 0, "self": 1}, sim_time_s=2.5)
    writer.note(world, "ready", force=True)
    for _ in range(5):                      # five moves within one quiet period: one line
        writer.command("scripts", world)
    world.catches, world.throws = 1, 2      # a catch draws the next throw: a line at once
    writer.note(world)
    now[0] += 1.0
    writer.command("queries", world)
    writer.close()
    tallies = ledger.read(tmp_path / "ledger.jsonl")
    assert [t.event for t in tallies] == ["ready", "catch", "command"]   # the five within ready's period: in the next
    last = ledger.last(tmp_path / "ledger.jsonl")
    assert last == tallies[-1] and (last.scripts, last.queries, last.catches, last.would_have_hit) == (5, 1, 1, 1)
    assert last.last_command_s == 101.0


def test_the_hidden_seed_is_read_once_and_its_file_removed(tmp_path):
    (tmp_path / "seed").write_text("1234\n")
    assert ledger.take_seed(str(tmp_path / "seed")) == 1234
    assert not (tmp_path / "seed").exists()


LIMITS = Limits()


def _status(reason, output="", **outcome):
    return verdict.status_of(RunOutcome(reason, **outcome), output, 3, LIMITS, 60.0, 600.0)[:2]


def test_statuses_of_runs():
    crash = 'Traceback (most recent call last):\n  File "catch.py", line 3, in <module>\n    1 / 0\n' \
            "ZeroDivisionError: division by zero\n"
    assert _status(DONE, catch_times_s=[1, 2, 3])[0] == OK
    assert _status(EXITED, exit_status=0)[0] == OK
    assert _status(EXITED, crash, exit_status=1) == (CRASHED, "exit status 1: ZeroDivisionError: division by zero "
                                                              "after 0 s")
    assert _status(EXITED, exit_status=-signal.SIGKILL)[1].startswith("killed by SIGKILL")
    assert _status(TIME_LIMIT)[0] == TIMED_OUT
    # a catch between the limit and the kill is not counted, in the detail as in the record
    late = _status(TIME_LIMIT, catch_times_s=[100.0, 600.5])
    assert late == (TIMED_OUT, "still running at the 600 s limit, 1 caught")
    assert _status(STALLED, tally={"last_command_s": None}) == (HUNG, "never commanded the arm in 60 s")
    assert _status(STALLED, tally={"last_command_s": 5.0, "catches": 1})[1] == "caught 1, then no command for 60 s"
    assert _status(STALLED, tally={"last_command_s": 5.0})[1] == "no command for 60 s, never a catch"
    assert _status(STALLED, window_open=True)[1].startswith("waiting with a window open")


@pytest.mark.parametrize("last_line, words", [
    ("MemoryError", "memory bound"),
    ("BlockingIOError: [Errno 11] Resource temporarily unavailable", "process bound"),
    ("OSError: [Errno 28] No space left on device", "disk bound"),
    ("OSError: [Errno 30] Read-only file system: '/etc/x'", "outside its folder"),
    ("PermissionError: [Errno 13] Permission denied: '/root/x'", "denied"),
])
def test_a_program_that_ran_into_the_sandbox_is_a_violation(last_line, words):
    output = f'Traceback (most recent call last):\n  File "catch.py", line 1, in <module>\n    f()\n{last_line}\n'
    status, detail = _status(EXITED, output, exit_status=1)
    assert status == SANDBOX_VIOLATION and words in detail


def test_output_past_its_bound_is_a_violation():
    assert _status(EXITED, exit_status=-signal.SIGXFSZ)[0] == SANDBOX_VIOLATION
    assert _status(TIME_LIMIT, output_capped=True)[0] == SANDBOX_VIOLATION


def test_a_syntax_error_is_a_crash_with_its_report():
    output = '  File "/home/student/x/catch.py", line 2\n    def (:\n        ^\nSyntaxError: invalid syntax\n'
    status, detail = _status(EXITED, output, exit_status=1)
    assert status == CRASHED and "SyntaxError" in detail


def _shim_env() -> dict | None:
    try:
        words = clock.prefix(10.0)
    except clock.ClockUnavailable:
        return None
    return words


WAITS = """
import json, queue, threading, time
t = time.time()
threading.Event().wait(1.0)             # a semaphore's timed wait (sem_clockwait, sem_timedwait)
try:
    queue.Queue().get(timeout=1.0)      # a condition's timed wait
except queue.Empty:
    pass
time.sleep(1.0)
print(json.dumps({"elapsed_s": time.time() - t}))
"""


@pytest.mark.skipif(_shim_env() is None, reason="needs faketime and the built shim (make setup, a sourced workspace)")
@pytest.mark.parametrize("python", sorted({sys.executable, "/usr/bin/python3"}))
def test_timed_waits_keep_to_the_dilated_clock(python):
    """Under libfaketime alone Python's Event.wait(1.0) at x10 never returns (Python 3.11) or waits 19 s
    (3.8); with the shim each wait lasts its time on the program's clock. Bounded by the subprocess timeout."""
    if not Path(python).exists():
        pytest.skip(f"no {python}")
    done = subprocess.run([*clock.prefix(10.0), python, "-c", WAITS], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    elapsed = json.loads(done.stdout)["elapsed_s"]
    assert 3.0 <= elapsed < 6.0       # program seconds: each wait its own second, not a multiple of it


@pytest.mark.skipif(shutil.which("bwrap") is None or os.geteuid() != 0, reason="needs bubblewrap and root")
def test_the_sandbox_command_holds_its_program_in(tmp_path):
    """What a program inside the sandbox finds: only lo, a read-only root, its run folder writable, the
    hidden folder empty, no other process."""
    from ur10_catch.grade import sandbox
    secret = tmp_path / "class" / "other"
    secret.mkdir(parents=True)
    (secret / "catch.py").write_text("secret")
    run = tmp_path / "run"
    run.mkdir()
    probe = ("import os, json; r = {'net': sorted(l.split(':')[0].strip() for l in open('/proc/net/dev')"
             ".readlines()[2:]), 'procs': len([p for p in os.listdir('/proc') if p.isdigit()]), "
             f"'hidden': os.listdir({str(secret.parent)!r}), 'write_root': 0, 'write_work': 0}}\n"
             "for key, path in (('write_root', '/usr/x'), ('write_work', '/run/grading/x')):\n"
             "    try: open(path, 'w').close(); r[key] = 1\n"
             "    except OSError: pass\n"
             "print(json.dumps(r))")
    done = subprocess.run(sandbox.command(run, [secret.parent], ["/usr/bin/python3", "-c", probe]),
                          capture_output=True, text=True, timeout=60)
    seen = json.loads(done.stdout)
    assert seen == {"net": ["lo"], "procs": 2, "hidden": [], "write_root": 0, "write_work": 1}, done.stderr
    assert (run / "x").exists()


@pytest.mark.skipif(shutil.which("bwrap") is None or os.geteuid() != 0, reason="needs bubblewrap and root")
def test_the_program_reaches_the_workspace_below_a_closed_folder(monkeypatch, tmp_path):
    """A workspace below a folder others may not enter (a chroot's "/" made by mktemp, a home of 0700): the
    program's uid still imports from it in the sandbox, and sees nothing else of that folder."""
    from ur10_catch.grade import sandbox
    closed = Path(tempfile.mkdtemp(dir="/var/tmp"))       # outside /tmp, which the sandbox makes private
    try:
        (closed / "lib").mkdir()
        (closed / "lib" / "probe_module.py").write_text("X = 7\n")
        (closed / "private.txt").write_text("secret")
        os.chmod(closed, 0o700)
        monkeypatch.setenv("PYTHONPATH", str(closed / "lib"))
        probe = (f"import os, probe_module; print(probe_module.X, sorted(os.listdir({str(closed)!r})))")
        uid = str(sandbox.UID_BASE)
        as_program = ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups", "/usr/bin/python3", "-c", probe]
        done = subprocess.run(sandbox.command(tmp_path, [], as_program), capture_output=True, text=True, timeout=60)
        assert done.stdout.split() == ["7", "['lib']"], done.stderr
    finally:
        shutil.rmtree(closed)


def test_without_root_the_grader_refuses_with_a_line_naming_no_sandbox(monkeypatch, tmp_path, capsys):
    from ur10_catch.grade import cli, sandbox
    sandbox.entry_words.cache_clear()
    monkeypatch.setattr(os, "geteuid", lambda: 1000)
    (tmp_path / "alice").mkdir()
    (tmp_path / "alice" / "catch.py").write_text("")
    status = cli.main([str(tmp_path / "alice"), "--out", str(tmp_path / "out"), "--seed", "1", "--speed", "1"])
    assert status == cli.BAD_ARGUMENTS
    err = capsys.readouterr().err
    assert "the sandbox needs root" in err and "--no-sandbox" in err
    sandbox.entry_words.cache_clear()


@pytest.mark.skipif(os.geteuid() != 0, reason="needs root to start processes as another uid")
def test_end_uid_leaves_no_process_of_the_slot_s_uid():
    """Forked, not exec'd: where / is closed to other uids (a fresh-machine chroot) a slot's uid can run no
    binary, but a forked child can become it."""
    from ur10_catch.grade.supervisor import end_uid
    uid = 200_097      # a slot uid no grading test uses
    children = []
    for _ in range(3):
        pid = os.fork()
        if pid == 0:                      # the child: the slot's uid, with a child of its own, both asleep
            try:
                os.setgid(uid)
                os.setuid(uid)
                os.fork()
                time.sleep(60)
            finally:
                os._exit(0)
        children.append(pid)
    try:
        assert end_uid(uid, 10.0) == []
        assert all(os.WTERMSIG(os.waitpid(pid, 0)[1]) == signal.SIGKILL for pid in children)
    finally:
        for pid in children:
            try:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
            except (ProcessLookupError, ChildProcessError):
                pass
