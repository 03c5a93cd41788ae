"""A run's status from what the supervisor saw and what the program printed."""

from __future__ import annotations

import re
import signal

from .plan import DONE, EXITED, STALLED, TIME_LIMIT, Limits, RunOutcome
from .record import CRASHED, HUNG, OK, SANDBOX_VIOLATION, TIMED_OUT

TRACEBACK = re.compile(r"^Traceback \(most recent call last\):\n(?:[ \t].*\n|\n)*?(\S.*)$", re.M)
SYNTAX = re.compile(r'^  File ".*", line \d+\n(?:.*\n){0,3}?(SyntaxError|IndentationError|TabError): .*$', re.M)
TAIL_CHARS = 4000


def first_traceback(output: str) -> str:
    """The first Python traceback in ``output`` (a syntax error's report too), or ""."""
    found = [m for m in (TRACEBACK.search(output), SYNTAX.search(output)) if m]
    if not found:
        return ""
    first = min(found, key=lambda m: m.start())
    return first.group(0).strip()


def _exception_line(traceback: str) -> str:
    return traceback.splitlines()[-1] if traceback else ""


def limit_reached(outcome: RunOutcome, traceback: str, limits: Limits) -> str:
    """Which bound of the sandbox the program ran into, in words; "" for none."""
    last = _exception_line(traceback)
    status = outcome.exit_status
    if outcome.output_capped or status == -signal.SIGXFSZ:
        return f"its output or a file reached the {limits.output_mb} MiB bound (SIGXFSZ)"
    if status == -signal.SIGXCPU:
        return "it used up its CPU time (SIGXCPU)"
    words = (("MemoryError", f"the memory bound ({limits.memory_mb} MiB a process): {last}"),
             ("BlockingIOError", f"the process bound ({limits.processes}): {last}"),
             ("Resource temporarily unavailable", f"the process bound ({limits.processes}): {last}"),
             ("No space left on device", f"the disk bound ({limits.disk_mb} MiB): {last}"),
             ("File too large", f"the file-size bound ({limits.output_mb} MiB): {last}"),
             ("Read-only file system", f"a write outside its folder: {last}"),
             ("PermissionError", f"a denied access: {last}"))
    return next((why for key, why in words if key in last), "")


def _signal_name(status: int) -> str:
    try:
        return signal.Signals(-status).name
    except ValueError:
        return f"signal {-status}"


def _stalled(outcome: RunOutcome, hang_after_s: float) -> str:
    catches = outcome.tally.get("catches", 0)
    if outcome.window_open:
        return f"waiting with a window open: no command for {hang_after_s:g} s"
    if outcome.tally.get("last_command_s") is None:
        return f"never commanded the arm in {hang_after_s:g} s"
    if catches:
        return f"caught {catches}, then no command for {hang_after_s:g} s"
    return f"no command for {hang_after_s:g} s, never a catch"


def catch_times_in_time(outcome: RunOutcome, throws: int, time_limit_s: float) -> list:
    """The program times (s) of the catches that count: within the time limit (a catch in the moment between
    the limit and the kill does not), at most one a throw of the suite."""
    return [t for t in outcome.catch_times_s if t <= time_limit_s][:throws]


def status_of(outcome: RunOutcome, output: str, throws: int, limits: Limits, hang_after_s: float,
              time_limit_s: float) -> tuple:
    """(status, detail, traceback) of a run."""
    traceback = first_traceback(output)
    caught = len(catch_times_in_time(outcome, throws, time_limit_s))
    if outcome.reason == DONE:
        return OK, f"its {throws} throws done in {outcome.program_s:.0f} s", traceback
    limit = limit_reached(outcome, traceback, limits)
    if limit:
        return SANDBOX_VIOLATION, limit, traceback
    if outcome.reason == EXITED:
        status = outcome.exit_status
        if status == 0:
            return OK, f"ended by itself (status 0) after {outcome.program_s:.0f} s, {caught} caught", traceback
        why = f"killed by {_signal_name(status)}" if status is not None and status < 0 else f"exit status {status}"
        last = _exception_line(traceback)
        return CRASHED, f"{why}{': ' + last if last else ''} after {outcome.program_s:.0f} s", traceback
    if outcome.reason == STALLED:
        return HUNG, _stalled(outcome, hang_after_s), traceback
    if outcome.reason == TIME_LIMIT:
        return TIMED_OUT, f"still running at the {time_limit_s:g} s limit, {caught} caught", traceback
    raise ValueError(f"no status for the outcome {outcome.reason!r}")


def output_tail(output: str, chars: int = TAIL_CHARS) -> str:
    return output[-chars:]
