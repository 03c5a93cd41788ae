"""Grading one submission: its private copy and entry, its sandboxed run on the dilated clock, its record.

Runs in the grader's process (a worker thread); the run itself is the supervisor inside the sandbox
(``grade.supervisor``), which this starts, bounds in wall time, and reads back.
"""

from __future__ import annotations

import dataclasses
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from ..exceptions import Ur10CatchError
from . import clock, sandbox, verdict
from .options import GradeOptions
from .plan import NOT_STARTED, RunOutcome, RunPlan
from .record import TIMED_OUT, GradeRecord
from .submissions import BadSubmission, Submission, file_name, find_entry, private_copy
from .supervisor import end_uid

LOG = "log.txt"
LEFTOVER_WALL_S = 10.0   # how long (wall s) a run's processes get to be gone after its end, killed again and again


class GraderFault(Ur10CatchError):
    """The grader could not run a submission (the simulation did not start, the supervisor failed): ours,
    never the submission's; the message holds the run's own log."""


def replay_command(folder: Path, entry: str, options: GradeOptions) -> str:
    """The commands that replay a submission locally with PyBullet's GUI and the same throws (a sourced
    shell; the second line in another one)."""
    launch = " ".join(shlex.quote(w) for w in options.launch_words)
    return (f"roslaunch {launch} seed:={options.suite.seed} gui:=true\n"
            f"cd {shlex.quote(str(folder))} && python3 {shlex.quote(entry)}")


def hidden_folders(submission: Submission, options: GradeOptions) -> list:
    """The folders the sandbox covers: the results and the class's submissions, but never one holding what
    the graph runs (the workspace, the interpreter, this package)."""
    needed = sandbox.needed_paths()
    wanted = [options.out.resolve(), submission.path.resolve().parent]
    return [h for h in wanted if h != Path("/") and not any(n == h or h in n.parents for n in needed)]


def _plan(submission: Submission, entry: str, folder: Path, run_dir: Path, options: GradeOptions,
          slot: int) -> RunPlan:
    inside = Path(sandbox.WORK) if options.sandbox else run_dir
    home = sandbox.PROGRAM_HOME if options.sandbox else str(run_dir / "home")
    return RunPlan(name=file_name(submission.name), entry=entry, folder=str(inside / folder.relative_to(run_dir)),
                work=str(inside),
                home=home, launch=options.launch_words, python=sys.executable, throws=options.suite.throws,
                time_limit_s=options.suite.time_limit_s, hang_after_s=options.suite.hang_after_s,
                speed=options.suite.speed, master_port=11311 if options.sandbox else 11411 + slot,
                uid=sandbox.UID_BASE + slot if options.sandbox else None, sandboxed=options.sandbox,
                limits=options.limits, start_timeout_wall_s=options.start_timeout_wall_s)


def _command(plan: RunPlan, run_dir: Path, options: GradeOptions, hidden) -> list:
    inner = [*clock.prefix(options.suite.speed), sys.executable, "-m", "ur10_catch.grade.supervisor",
             str(Path(plan.work) / "plan.json")]
    return sandbox.command(run_dir, hidden, inner) if options.sandbox else inner


def _run_supervisor(command: list, run_dir: Path, budget_s: float) -> bool:
    """Run the supervisor to its end, or end it after ``budget_s`` wall seconds; whether it ended by itself."""
    with open(run_dir / "supervisor.log", "wb") as log:
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                   cwd=run_dir, start_new_session=True)
        try:
            process.wait(timeout=budget_s)
            return True
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)    # the sandbox's PID namespace ends with it
            process.wait()
            return False


def _read(path: Path) -> str:
    return path.read_text(errors="replace") if path.exists() else ""


def _write_log(run_dir: Path, plan: RunPlan) -> None:
    """The run's log for the staff: the program's output, then the simulation's."""
    parts = [("the program's output", plan.program_log.name), ("the simulation", plan.graph_log.name),
             ("the supervisor", "supervisor.log")]
    with open(run_dir / LOG, "w") as log:
        for title, name in parts:
            log.write(f"===== {title} ({name}) =====\n{_read(run_dir / name)}\n")


def grade_one(submission: Submission, options: GradeOptions, slot: int = 0) -> GradeRecord:
    """Grade ``submission`` in worker slot ``slot`` (its uid and, unsandboxed, its master's port)."""
    started = time.monotonic()
    run_dir = options.out / "runs" / file_name(submission.name)
    shutil.rmtree(run_dir, ignore_errors=True)
    run_dir.mkdir(parents=True, mode=0o700)
    log = str(Path("runs") / run_dir.name / LOG)
    try:
        folder = private_copy(submission, run_dir / "source", options.unpacking)
        entry = find_entry(folder, options.entry_for(submission.name))
    except BadSubmission as bad:
        (run_dir / LOG).write_text(f"{bad.status}: {bad.reason}\n")
        return GradeRecord(submission.name, bad.status, bad.reason, throws=options.suite.throws, log=log,
                           wall_s=time.monotonic() - started)
    plan = _plan(submission, entry, folder, run_dir, options, slot)
    plan.dump(run_dir / "plan.json")
    host_plan = dataclasses.replace(plan, work=str(run_dir))   # the same files, as the grader sees them
    host_plan.seed_file.write_text(f"{options.suite.seed}\n")
    host_plan.seed_file.chmod(0o600)
    command = _command(plan, run_dir, options, hidden_folders(submission, options))
    ended = _run_supervisor(command, run_dir, options.wall_budget_s)
    if plan.uid is not None:       # the slot's uid runs the next submission: nothing of this one may stay
        left = end_uid(plan.uid, LEFTOVER_WALL_S)
        if left:
            raise GraderFault(f"{submission.name}: processes {left} of uid {plan.uid} outlived "
                              f"{LEFTOVER_WALL_S:g} s of SIGKILLs")
    _write_log(run_dir, host_plan)
    record = GradeRecord(submission.name, "", entry=entry, throws=options.suite.throws, log=log,
                         replay=replay_command(submission.path.resolve(), entry, options))
    if not ended:
        record.status, record.detail = TIMED_OUT, f"ended by the grader after {options.wall_budget_s:.0f} wall s"
        record.wall_s = time.monotonic() - started
        return record
    if not host_plan.outcome_file.exists():
        supervisor = _read(run_dir / "supervisor.log")[-3000:]
        raise GraderFault(f"{submission.name}: the supervisor left no outcome:\n{supervisor}")
    outcome = RunOutcome.load(host_plan.outcome_file)
    if outcome.reason == NOT_STARTED:
        raise GraderFault(f"{submission.name}: {outcome.note}:\n{_read(host_plan.graph_log)[-3000:]}")
    return _filled(record, outcome, _read(host_plan.program_log), options, time.monotonic() - started)


def _filled(record: GradeRecord, outcome: RunOutcome, output: str, options: GradeOptions, wall_s: float) -> GradeRecord:
    """``record`` with the run's figures and status."""
    suite, tally = options.suite, outcome.tally
    record.status, record.detail, record.traceback = verdict.status_of(
        outcome, output, suite.throws, options.limits, suite.hang_after_s, suite.time_limit_s)
    in_time = verdict.catch_times_in_time(outcome, suite.throws, suite.time_limit_s)
    record.caught, record.catch_times_s = len(in_time), in_time
    record.scripts, record.service_moves = tally.get("scripts", 0), tally.get("service_moves", 0)
    record.moves = record.scripts + record.service_moves
    record.refused, record.would_have_hit = tally.get("refused", 0), tally.get("would_have_hit", 0)
    record.sim_s, record.program_s, record.wall_s = tally.get("sim_s", 0.0), outcome.program_s, wall_s
    record.exit_status, record.window_open = outcome.exit_status, outcome.window_open
    record.last_command_s = outcome.last_command_s
    record.output_tail = verdict.output_tail(output)
    return record
