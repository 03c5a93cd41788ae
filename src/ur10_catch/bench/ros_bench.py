"""The --ros mode: the same strategies and throws through the real nodes, and what ROS costs per move.

It starts its own ROS master (``rosmaster --core``, no rosout: roscpp's rosout listens on every interface
whatever ROS_IP says) on a free loopback port, then per strategy a fresh ``throw_sim`` (``~seed`` = the suite's
seed, a short ``~catch_pause``) and the client ``ur10_catch.ros.bench_client`` (RosArm, persistent service
connections) in the ROS environment sourced from the workspace. Each of these runs in its own process
group, and every one is stopped in a ``finally``. Rounds are paired: each ROS round runs between two
in-process runs of the same throws in this process (averaged, as the machine's load drifts), so a round's
ROS cost per move = its ROS ms per move - its in-process ms per move; the figures are medians over rounds.
No rospy here: everything ROS happens in the child processes.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import xmlrpc.client
from dataclasses import dataclass, replace
from pathlib import Path

from ..exceptions import Ur10CatchError
from ..game.runner import ThrowRecord
from .options import BenchOptions
from .results import RosThrowRecord, read_records, record_dict
from .suite import throw_to_list
from .table import summarise_one
from .worker import run_suite


class RosBenchError(Ur10CatchError):
    """The ROS benchmark could not run: no ROS environment, the master or the simulation did not come up."""


@dataclass(frozen=True)
class RosOptions:
    """Throws per strategy, how long to wait for the master and the simulation (s), the workspace setup."""

    throws: int = 10
    timeout_s: float = 30.0
    stop_timeout_s: float = 5.0
    seconds_per_move: float = 0.05   # a generous bound on one move over ROS, for the client's time limit
    # The simulation's ~catch_pause (s). Not 0: the next throw is drawn (about 15 ms of Python) in a timer
    # thread, and with no pause that work shares the interpreter with sending the catching move's response,
    # which then measured about 3 ms slower; the pause itself is spent outside any measured move.
    catch_pause_s: float = 0.05
    rounds: int = 3                  # paired ROS and in-process rounds; the figures are their medians
    setup_bash: Path | None = None   # a workspace's setup.bash to source; None: this environment, already sourced


def ros_environment(setup_bash: Path | None, port: int, ros_home: Path) -> dict:
    """This environment with the workspace sourced (``setup_bash``; None: as it is, which must have one
    sourced), the master on loopback ``port``, every node on loopback only, and logs under ``ros_home``."""
    if setup_bash is None:
        env = dict(os.environ)
        if "ROS_PACKAGE_PATH" not in env:
            raise RosBenchError("no ROS workspace in this environment: source one's setup.bash first "
                                "(make setup builds build/ws) or pass its path (--ros-setup)")
    elif not Path(setup_bash).is_file():
        raise RosBenchError(f"{setup_bash} not found: run `make setup` to build the catkin workspace")
    else:
        dump = subprocess.run(["bash", "-c", f'source "{setup_bash}" && env -0'], capture_output=True, check=True)
        env = dict(line.split("=", 1) for line in dump.stdout.decode().split("\0") if "=" in line)
    env.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1", ROS_HOSTNAME="localhost",
               ROS_HOME=str(ros_home), ROS_LOG_DIR=str(ros_home / "log"))
    return env


def free_port() -> int:
    """A TCP port that was free a moment ago (the kernel's pick)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Processes:
    """Child processes, each in its own process group, stopped together (SIGINT, then SIGKILL)."""

    def __init__(self, env: dict, logs: Path, stop_timeout_s: float):
        self.env, self.logs, self.stop_timeout_s = env, logs, stop_timeout_s
        self.running: list = []

    def start(self, name: str, command: list) -> subprocess.Popen:
        log = open(self.logs / f"{name}.log", "w")
        proc = subprocess.Popen(command, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)
        log.close()
        self.running.append(proc)
        return proc

    def stop(self, proc: subprocess.Popen) -> None:
        for sig in (signal.SIGINT, signal.SIGKILL):
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                proc.wait(self.stop_timeout_s)
                break
            except subprocess.TimeoutExpired:
                continue
        if proc in self.running:
            self.running.remove(proc)

    def stop_all(self) -> None:
        for proc in reversed(list(self.running)):
            self.stop(proc)

    def tail(self, name: str, lines: int = 15) -> str:
        path = self.logs / f"{name}.log"
        text = path.read_text(errors="replace").splitlines() if path.exists() else []
        return "\n".join(text[-lines:])


def wait_for_master(uri: str, core: subprocess.Popen, timeout_s: float) -> None:
    """Until the master at ``uri`` answers; raises if the master exits or ``timeout_s`` passes."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if core.poll() is not None:
            raise RosBenchError(f"rosmaster exited with status {core.returncode} before it came up")
        try:
            xmlrpc.client.ServerProxy(uri).getPid("/ur10_catch_bench")
            return
        except OSError:
            time.sleep(0.2)
    raise RosBenchError(f"the ROS master at {uri} did not come up within {timeout_s:.0f} s")


def _client(procs: Processes, strategy: str, options: BenchOptions, ros: RosOptions, out: Path) -> list:
    sim = procs.start(f"throw_sim_{strategy}", ["rosrun", "ur10_catch", "throw_sim.py", f"_seed:={options.seed}",
                                                 f"_catch_pause:={ros.catch_pause_s}",
                                                 f"_profile:={options.sim.profile.name}",
                                                 f"_distance_noise:={options.sim.noise.distance_m}",
                                                 f"_angle_noise:={options.sim.noise.angle_deg}"])
    try:
        command = [sys.executable, "-m", "ur10_catch.ros.bench_client", "--strategy", strategy,
                   "--throws", str(ros.throws), "--max-moves", str(options.max_moves),
                   "--timeout", str(ros.timeout_s), "--out", str(out),
                   "--options", json.dumps(options.options_of(strategy))]
        limit = ros.timeout_s + ros.throws * options.max_moves * ros.seconds_per_move + 30.0
        client = procs.start(f"client_{strategy}", command)
        try:
            status = client.wait(limit)
        except subprocess.TimeoutExpired:
            raise RosBenchError(f"the ROS client for {strategy} did not finish within {limit:.0f} s") from None
        if status != 0:
            raise RosBenchError(f"the ROS client for {strategy} failed (status {status}):\n"
                                f"{procs.tail(f'client_{strategy}')}\n-- throw_sim log:\n"
                                f"{procs.tail(f'throw_sim_{strategy}')}")
        return read_records(json.loads(out.read_text()), RosThrowRecord)
    finally:
        procs.stop(sim)


def run_ros(options: BenchOptions, ros: RosOptions, suite: list) -> dict:
    """{strategy: records over ROS, or the RosBenchError it failed with} for the first ``ros.throws`` throws.

    The master not coming up fails the whole run; one strategy's client failing does not stop the others.
    """
    with tempfile.TemporaryDirectory(prefix="ur10_catch_bench_ros_") as tmp:
        tmp = Path(tmp)
        port = free_port()
        procs = Processes(ros_environment(ros.setup_bash, port, tmp), tmp, ros.stop_timeout_s)
        try:
            core = procs.start("rosmaster", ["rosmaster", "--core", "-p", str(port)])
            wait_for_master(f"http://127.0.0.1:{port}", core, ros.timeout_s)
            found = {}
            for name in options.strategies:
                try:
                    records = _client(procs, name, options, ros, tmp / f"{name}.json")
                except RosBenchError as error:
                    found[name] = error
                    continue
                for r in records:
                    r.throw = throw_to_list(suite[r.index])
                found[name] = records
            return found
        finally:
            procs.stop_all()


def _same(a: ThrowRecord, b: ThrowRecord) -> bool:
    return bool(a.caught) == bool(b.caught) and a.moves == b.moves and a.refused == b.refused


def move_call_ms(records: list) -> float:
    """Mean wall time (ms) inside the arm's move calls per move: the strategy's thinking left out."""
    moves = sum(r.moves for r in records)
    return 1000.0 * sum(r.move_wall_time_s for r in records) / max(1, moves)


def _row(name: str, throws: int, there: list, before: list, after: list) -> dict:
    """The comparison of one strategy; ROS overhead = move-call time over ROS minus in-process."""
    b = summarise_one(name, there)
    local_ms = (summarise_one(name, before).wall_ms_per_move + summarise_one(name, after).wall_ms_per_move) / 2
    local_call_ms = (move_call_ms(before) + move_call_ms(after)) / 2
    ros_call_ms = move_call_ms(there)
    return {"strategy": name, "throws": throws, "error": None, "moves": b.moves_total,
            "in_process_ms_per_move": local_ms, "ros_ms_per_move": b.wall_ms_per_move,
            "ratio": b.wall_ms_per_move / local_ms, "move_call_ms_in_process": local_call_ms,
            "move_call_ms_over_ros": ros_call_ms, "overhead_ms_per_move": ros_call_ms - local_call_ms,
            "same_outcome": sum(_same(x, y) for x, y in zip(there, before)), "caught_over_ros": b.caught}


MEDIAN_KEYS = ("in_process_ms_per_move", "ros_ms_per_move", "ratio", "move_call_ms_in_process",
               "move_call_ms_over_ros", "overhead_ms_per_move")


def _median_row(rows: list) -> dict:
    """A strategy's row over paired rounds: each figure's median over the rounds (the overhead the median of
    the rounds' own differences), the worst round's same_outcome."""
    return {**rows[0], **{k: statistics.median(r[k] for r in rows) for k in MEDIAN_KEYS},
            "same_outcome": min(r["same_outcome"] for r in rows), "rounds": len(rows)}


def compare(options: BenchOptions, ros: RosOptions, suite: list) -> dict:
    """``ros.rounds`` ROS runs, each between in-process runs of the same throws: the JSON ``ros`` section
    (the records: the first round's).

    A strategy whose ROS client failed in any round gets a row with ``error`` set (its message), no figures.
    """
    throws = min(ros.throws, len(suite))
    ros = replace(ros, throws=throws)
    local_options = replace(options, throws=throws, workers=1, progress=False)
    local = [run_suite(local_options, suite[:throws])]
    over_ros = []
    for _ in range(ros.rounds):   # before and after each round: machine load drifts, so average
        over_ros.append(run_ros(options, ros, suite))
        local.append(run_suite(local_options, suite[:throws]))
    rows, records = [], []
    for name in options.strategies:
        failed = next((r[name] for r in over_ros if isinstance(r[name], RosBenchError)), None)
        if failed is not None:
            rows.append({"strategy": name, "throws": throws, "error": str(failed)})
            continue
        records += over_ros[0][name]
        mine = [[r for r in run if r.strategy == name] for run in local]
        rows.append(_median_row([_row(name, throws, there[name], mine[i], mine[i + 1])
                                 for i, there in enumerate(over_ros)]))
    return {"throws": throws, "records": [record_dict(r) for r in records], "comparison": rows}


def failures(section: dict) -> list:
    """The rows of strategies whose ROS run failed."""
    return [c for c in section["comparison"] if c.get("error")]


ROS_COLUMNS = (
    ("strategy", lambda c: c["strategy"]),
    ("throws", lambda c: f"{c['throws']}"),
    ("caught over ROS", lambda c: f"{c['caught_over_ros']}/{c['throws']}"),
    ("moves", lambda c: f"{c['moves']}"),
    ("in-process ms/move", lambda c: f"{c['in_process_ms_per_move']:.2f}"),
    ("ROS ms/move", lambda c: f"{c['ros_ms_per_move']:.2f}"),
    ("ratio", lambda c: f"{c['ratio']:.2f}x"),
    ("move call ms in-process", lambda c: f"{c['move_call_ms_in_process']:.2f}"),
    ("move call ms over ROS", lambda c: f"{c['move_call_ms_over_ros']:.2f}"),
    ("ROS overhead ms/move", lambda c: f"{c['overhead_ms_per_move']:.2f}"),
    ("same outcome as in-process", lambda c: f"{c['same_outcome']}/{c['throws']}"),
)


def _cells_of(row: dict) -> list:
    if row.get("error"):
        return [row["strategy"], f"{row['throws']}", "failed (see below)"] + ["-"] * (len(ROS_COLUMNS) - 3)
    return [show(row) for _, show in ROS_COLUMNS]


def ros_cells(section: dict) -> tuple:
    """(headings, rows) of the ROS comparison, for text_table / markdown_table."""
    return [h for h, _ in ROS_COLUMNS], [_cells_of(c) for c in section["comparison"]]
