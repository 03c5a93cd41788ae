"""The supervisor: runs one submission's whole graph and follows it, inside its sandbox.

``python -m ur10_catch.grade.supervisor PLAN.json`` (the grader starts it, on the run's dilated clock):
1. the program's home: a tmpfs of ``limits.disk_mb`` (in the sandbox) holding a copy of the submission,
   owned by the program's uid;
2. a virtual display (Xvfb) for programs that open a window;
3. the simulation graph: the course's launch through ``ur10_catch.ros.launcher``, its master on loopback,
   the hidden seed in a file only the graph reads, the ledger of what the program does (game.ledger);
4. the program, as typed: ``python3 ENTRY`` in its folder, stdin closed, under the program's uid and limits;
5. until the suite's throws are done, the program ends, the time limit comes or it stops commanding the arm
   for ``hang_after_s`` while a throw is open; then every process of the run is ended, and the RunOutcome goes
   to the run's folder.
Every time here is the dilated clock's (program seconds), but for the start-up bound, which is wall seconds.
"""

from __future__ import annotations

import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from ..game import ledger
from .plan import DONE, EXITED, NOT_STARTED, STALLED, TIME_LIMIT, RunOutcome, RunPlan

POLL_S = 0.25             # program s between looks at the program and the ledger
STOP_WALL_S = 10.0        # wall s for the graph to end on SIGINT before it is killed
END_WALL_S = 1.0          # wall s the program's leftovers are killed for, again and again
GRADER_ENV = (ledger.LEDGER_ENV, ledger.SEED_FILE_ENV)   # what the program must not inherit


def _wall(plan: RunPlan, seconds: float) -> float:
    """``seconds`` of wall time in the run's (dilated) seconds."""
    return seconds * plan.speed


def _run(command: list) -> None:
    subprocess.run(command, check=True, stdin=subprocess.DEVNULL, capture_output=True)


def prepare_home(plan: RunPlan) -> Path:
    """The program's home with its folder copied in; a tmpfs of the disk bound, owned by it, in a sandbox."""
    home = Path(plan.home)
    home.mkdir(parents=True, exist_ok=True)
    if plan.sandboxed:
        _run(["mount", "-t", "tmpfs", "-o", f"size={plan.limits.disk_mb}m,mode=0755", "tmpfs", str(home)])
    folder = home / plan.name
    shutil.copytree(plan.folder, folder, symlinks=False)
    (home / ".ros").mkdir(exist_ok=True)
    if plan.uid is not None:
        for path in [home, *home.rglob("*")]:
            os.lchown(path, plan.uid, plan.uid)
    return folder


def share_clock(plan: RunPlan) -> None:
    """Let the program's uid open libfaketime's shared clock (the faketime command makes it 0600 for its
    user): without it, the program's clock would start at its own start, apart from the graph's."""
    names = os.environ.get("FAKETIME_SHARED", "").split()
    if plan.uid is None or not names:
        return
    for name in names:   # "/faketime_sem_N /faketime_shm_N": a named semaphore and a shared memory object
        for path in (Path("/dev/shm") / name.lstrip("/"), Path("/dev/shm") / ("sem." + name.lstrip("/"))):
            if path.exists():
                os.chown(path, 0, plan.uid)
                os.chmod(path, 0o660)


def start_display(plan: RunPlan) -> tuple:
    """(Xvfb, its display ":N") on a display number Xvfb chooses; (None, "") where Xvfb is missing."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        return None, ""
    read, write = os.pipe()
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}   # the X server keeps the wall clock
    server = subprocess.Popen([xvfb, "-displayfd", str(write), "-nolisten", "tcp", "-screen", "0", "1280x800x24"],
                              pass_fds=(write,), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, env=env, start_new_session=True)
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()
    return server, f":{number}" if number else ""


def ros_env(plan: RunPlan) -> dict:
    """The environment of the graph: the grader's (a sourced workspace), the master on loopback."""
    env = dict(os.environ)
    env.update(ROS_MASTER_URI=f"http://127.0.0.1:{plan.master_port}", ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1")
    env.pop("DISPLAY", None)
    return env


def start_graph(plan: RunPlan) -> subprocess.Popen:
    """The simulation graph; its output in the run's graph log."""
    env = ros_env(plan)
    graph_home = Path(plan.work) / "ros_home"
    graph_home.mkdir(mode=0o700, exist_ok=True)
    plan.seed_file.chmod(0o600)
    env.update({ledger.LEDGER_ENV: str(plan.ledger), ledger.SEED_FILE_ENV: str(plan.seed_file),
                "ROS_HOME": str(graph_home), "PYTHONUNBUFFERED": "1",
                # robot_state_publisher's LD_PRELOAD (launch/sim.launch) is this variable: keep it on the clock
                "UR10_CATCH_LOOPBACK_PRELOAD": os.environ.get("LD_PRELOAD", "")})
    log = open(plan.graph_log, "wb")
    return subprocess.Popen([plan.python, "-m", "ur10_catch.ros.launcher", *plan.launch], stdout=log,
                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=env, start_new_session=True)


def wait_ready(plan: RunPlan, graph: subprocess.Popen) -> bool:
    """Whether the simulation wrote its ready line before the start-up bound (and the graph still runs)."""
    deadline = time.monotonic() + _wall(plan, plan.start_timeout_wall_s)
    while time.monotonic() < deadline and graph.poll() is None:
        if ledger.last(plan.ledger) is not None:
            return True
        time.sleep(POLL_S)
    return False


def program_env(plan: RunPlan, home: Path, folder: Path, display: str) -> dict:
    """The program's environment: a sourced workspace's, as the student's shell had it, without the grader's
    own variables; its home and ROS_HOME in its tmpfs, the virtual display."""
    env = {k: v for k, v in ros_env(plan).items() if k not in GRADER_ENV and not k.startswith("UR10_CATCH_")}
    env.update(HOME=str(home), ROS_HOME=str(home / ".ros"), PWD=str(folder), USER="student", LOGNAME="student",
               PYTHONUNBUFFERED="1")
    if display:
        env["DISPLAY"] = display
    return env


def _limit_program(plan: RunPlan):
    """The preexec function of the program: its limits, then its uid (no groups, no way back)."""
    limits = plan.limits
    cpu_s = int(limits.cpu_s or plan.time_limit_s / plan.speed + 60)

    def apply():
        resource.setrlimit(resource.RLIMIT_AS, (limits.memory_mb * 2**20,) * 2)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limits.output_mb * 2**20,) * 2)
        resource.setrlimit(resource.RLIMIT_CPU, (cpu_s, cpu_s))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if plan.uid is not None:
            resource.setrlimit(resource.RLIMIT_NPROC, (limits.processes,) * 2)
            os.setgroups([])
            os.setgid(plan.uid)
            os.setuid(plan.uid)
    return apply


def start_program(plan: RunPlan, home: Path, folder: Path, display: str) -> subprocess.Popen:
    """``python3 ENTRY`` in its folder, as typed: stdin closed, its output (stdout and stderr) to the log."""
    env = program_env(plan, home, folder, display)
    python3 = shutil.which("python3", path=env.get("PATH")) or "python3"
    out = open(plan.program_log, "wb")
    return subprocess.Popen([python3, plan.entry], cwd=folder, env=env, stdin=subprocess.DEVNULL, stdout=out,
                            stderr=subprocess.STDOUT, preexec_fn=_limit_program(plan), start_new_session=True)


def window_open(display: str) -> bool:
    """Whether a window is open on ``display`` (the root window has a child)."""
    if not display or shutil.which("xwininfo") is None:
        return False
    shown = subprocess.run(["xwininfo", "-root", "-children", "-display", display], capture_output=True,
                           text=True, stdin=subprocess.DEVNULL).stdout
    found = re.search(r"(\d+) child", shown)
    return bool(found and int(found.group(1)) > 0)


def watch(plan: RunPlan, program: subprocess.Popen, started_s: float) -> str:
    """Follow the program until the run ends; why it ended."""
    while True:
        now = time.time()
        tally = ledger.last(plan.ledger)
        if tally is not None and tally.throws - 1 >= plan.throws:
            return DONE
        if program.poll() is not None:
            return EXITED
        if now - started_s >= plan.time_limit_s:
            return TIME_LIMIT
        last = tally.last_command_s if tally is not None and tally.last_command_s is not None else started_s
        if now - max(last, started_s) >= plan.hang_after_s:
            return STALLED
        time.sleep(POLL_S)


def end_uid(uid: int, timeout_s: float) -> list:
    """SIGKILL every process of ``uid`` until none is left or ``timeout_s`` (on this process's clock) has
    passed; the pids still there (a killed process takes a moment to be reaped, longer on a loaded machine)."""
    end = time.monotonic() + timeout_s
    while True:
        pids = _pids_of(uid)
        if not pids or time.monotonic() >= end:
            return pids
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.01)


def _pids_of(uid: int) -> list:
    """The processes of ``uid`` that still run: a zombie (killed, waiting for its parent's wait) runs nothing."""
    pids = []
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            text = status.read_text()
            if re.search(rf"^Uid:\s+{uid}\s", text, re.M) and not re.search(r"^State:\s+Z", text, re.M):
                pids.append(int(status.parent.name))
        except (OSError, ValueError):
            continue
    return pids


def end_program(plan: RunPlan, program: subprocess.Popen) -> None:
    """End the program and everything it started: every process of its uid (it may have left its session)."""
    if program.poll() is None:
        os.killpg(program.pid, signal.SIGKILL)
    program.wait()
    if plan.uid is not None:
        end_uid(plan.uid, _wall(plan, END_WALL_S))    # the grader sweeps again after the sandbox is gone


def end_group(process: subprocess.Popen | None, plan: RunPlan, first=signal.SIGINT) -> None:
    """End a process group: ``first``, then SIGKILL after STOP_WALL_S."""
    if process is None or process.poll() is not None:
        return
    try:
        os.killpg(process.pid, first)
        process.wait(timeout=_wall(plan, STOP_WALL_S))
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    except ProcessLookupError:
        pass


def catch_times(plan: RunPlan, started_s: float) -> list:
    """When each catch came (program s from its start), from the ledger's lines."""
    times, caught = [], 0
    for tally in ledger.read(plan.ledger):
        while tally.catches > caught:
            times.append(max(0.0, tally.t_s - started_s))
            caught += 1
    return times


def supervise(plan: RunPlan) -> RunOutcome:
    """Run the plan; what was seen."""
    home = Path(plan.home)
    folder = prepare_home(plan)
    share_clock(plan)
    display_server, display = start_display(plan)
    graph = program = None
    try:
        graph = start_graph(plan)
        if not wait_ready(plan, graph):
            return RunOutcome(NOT_STARTED, note=f"the simulation did not start (graph status {graph.poll()})")
        started_s = time.time()
        program = start_program(plan, home, folder, display)
        reason = watch(plan, program, started_s)
        program_s = time.time() - started_s
        window = window_open(display) if reason == STALLED else False
        end_program(plan, program)
        capped = plan.program_log.stat().st_size >= plan.limits.output_mb * 2**20
        end_group(graph, plan)
        tally = ledger.last(plan.ledger) or ledger.Tally(started_s, "none")
        last = None if tally.last_command_s is None else max(0.0, tally.last_command_s - started_s)
        return RunOutcome(reason, program.returncode if reason == EXITED else None, program_s,
                       catch_times(plan, started_s), vars(tally), last, window, capped)
    finally:
        if program is not None and program.poll() is None:
            end_program(plan, program)
        end_group(graph, plan)
        end_group(display_server, plan, signal.SIGTERM)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    plan = RunPlan.load(argv[0])
    supervise(plan).dump(plan.outcome_file)
    return 0


if __name__ == "__main__":
    sys.exit(main())
