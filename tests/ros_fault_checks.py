"""Fault tests of the nodes, driving real launches (the ROS tier: run by tests/rostest_all.sh, in the sourced
workspace). Each launch gets its own master port and ROS_HOME, loopback only; every wait is bounded.

Bad launch arguments are refused with one line and a non-zero status; the simulation killed ends the launch
non-zero, and a simulation started anew is reconnected to; the controller killed leaves the simulation
serving; Ctrl-C ends a launch cleanly.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from listeners import descendants, open_listeners, ss_missing

pytestmark = pytest.mark.skipif(shutil.which("roslaunch") is None or "ROS_PACKAGE_PATH" not in os.environ,
                                reason="needs the sourced ROS workspace (source build/ws/devel/setup.bash)")

LAUNCHER = [sys.executable, "-m", "ur10_catch.ros.launcher"]
CATCH = ["ur10_catch", "catch.launch", "catch_pause:=0.2"]
STOP_S = 3.0          # s a Ctrl-C'd launch may take to end (about 1 s measured; the machine is shared)
START_S = 60.0        # s bound on a launch coming up (the nodes import scipy and PyBullet)


# Debian 11's roslaunch 1.15.9 on Python 3.9 ends every launch with its own traceback (pmon.py calls
# Thread.isAlive, which Python 3.9 removed): the distribution's bug, outside this package (its nodes work around
# the same bug in rospy: ur10_catch/ros/rospy_fixes.py), so it is cut from a plain roslaunch's output before the
# checks for tracebacks.
ROSLAUNCH_PMON_BUG = re.compile(r"exception in shutdown_process_monitor: .*isAlive'\n"
                                r"Traceback \(most recent call last\):\n(?:  .*\n)*"
                                r"AttributeError: 'ProcessMonitor' object has no attribute 'isAlive'\n")


def without_roslaunch_s_own_bug(out: str) -> str:
    return ROSLAUNCH_PMON_BUG.sub("", out)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Launch:
    """A command in its own process group with its own master port, its output in a file."""

    def __init__(self, command: list, tmp: Path, name: str, port: int | None = None, env: dict | None = None):
        self.port = port or free_port()
        env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{self.port}", ROS_IP="127.0.0.1",
                   ROS_HOSTNAME="localhost", ROS_HOME=str(tmp / "ros_home"), PYTHONUNBUFFERED="1", **(env or {}))
        self.log = tmp / f"{name}.log"
        with open(self.log, "w") as out:
            self.proc = subprocess.Popen(command, env=env, stdout=out, stderr=subprocess.STDOUT,
                                         stdin=subprocess.DEVNULL, start_new_session=True)

    def output(self) -> str:
        return self.log.read_text(errors="replace")

    def wait_for(self, pattern: str, timeout_s: float = START_S) -> re.Match:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            found = re.search(pattern, self.output(), re.MULTILINE)
            if found:
                return found
            assert self.proc.poll() is None, f"ended ({self.proc.returncode}) before /{pattern}/:\n{self.output()}"
            time.sleep(0.1)
        pytest.fail(f"no /{pattern}/ within {timeout_s:.0f} s:\n{self.output()[-3000:]}")

    def status(self, timeout_s: float) -> int:
        try:
            return self.proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            pytest.fail(f"still running after {timeout_s:.0f} s:\n{self.output()[-3000:]}")

    def interrupt(self) -> None:
        os.killpg(self.proc.pid, signal.SIGINT)

    def stop(self) -> None:
        for sig in (signal.SIGINT, signal.SIGKILL):
            if self.proc.poll() is not None:
                return
            os.killpg(self.proc.pid, sig)
            try:
                self.proc.wait(10.0)
            except subprocess.TimeoutExpired:
                continue

    def child(self, name: str) -> int:
        """The pid of the node process ``name`` (its command line holds __name:=name) below this launch."""
        for pid in descendants(self.proc.pid):
            try:
                if f"__name:={name}".encode() in Path(f"/proc/{pid}/cmdline").read_bytes():
                    return pid
            except OSError:
                continue
        pytest.fail(f"no {name} process below the launch")


@pytest.fixture
def launches(tmp_path):
    started = []

    def start(command: list, name: str = "launch", port: int | None = None, env: dict | None = None) -> Launch:
        launch = Launch(command, tmp_path, f"{name}{len(started)}", port, env)
        started.append(launch)
        return launch

    yield start
    for launch in reversed(started):
        launch.stop()


BAD_ARGUMENTS = [("seed:=abc", "seed"), ("speed_range:=[2,1]", "speed_range"), ("publish_rate:=0", "publish_rate"),
                 ("throws:=-1", "throws"), ("max_moves:=0", "max_moves"), ("gui:=maybe", "gui"),
                 ("strategy:=nope", "strategy"), ("strategy:=no_such_module_xyz:Search", "strategy"),
                 ("strategy_options:={bogus: 1}", "strategy_options"), ("strategy_options:=[1", "strategy_options"),
                 ("distance_noise:=-0.01", "distance_noise")]


@pytest.mark.parametrize("argument, name", BAD_ARGUMENTS)
def test_a_bad_argument_is_refused_at_start_up_in_one_line(launches, argument, name):
    launch = launches([*LAUNCHER, "--until", "catch_controller", *CATCH, "required:=false", argument])
    assert launch.status(START_S) != 0
    out = launch.output()
    refusals = [line for line in out.splitlines() if "bad parameter" in line]
    assert len(refusals) == 1 and name in refusals[0], out
    assert "Traceback" not in out, out


def test_the_simulation_killed_ends_the_launch_non_zero(launches):
    launch = launches([*LAUNCHER, "--until", "catch_controller", *CATCH, "required:=false", "seed:=7"])
    launch.wait_for(r"^MOVE:")
    os.kill(launch.child("throw_sim"), signal.SIGKILL)
    assert launch.status(5.0) != 0
    assert "Traceback" not in launch.output()


# A bug injected into the simulation node's process only: a sitecustomize on PYTHONPATH whose import hook
# patches ur10_catch.ros.sim_node as it is first imported (roslaunch's own process never imports it).
INJECTION = """
import importlib.abc, importlib.machinery, sys

def inject(module):
{body}

class Hook(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name != "ur10_catch.ros.sim_node":
            return None
        sys.meta_path.remove(self)
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        execute = spec.loader.exec_module
        def exec_module(module):
            execute(module)
            inject(module)
        spec.loader.exec_module = exec_module
        return spec

sys.meta_path.insert(0, Hook())
"""
BROKEN_PUBLISHER = """
    original, calls = module.ThrowSimNode._publish_joints, []
    def broken(self, everything):
        calls.append(1)
        if len(calls) > 50:
            raise RuntimeError("a bug injected into the publisher")
        return original(self, everything)
    module.ThrowSimNode._publish_joints = broken
"""
BROKEN_INTERPRETER = """
    def broken(*args, **kwargs):
        raise RuntimeError("a bug injected into the interpreter")
    sys.modules["ur10_catch.course.urscript"].run = broken
"""


def injected(tmp_path: Path, body: str) -> dict:
    """The environment that runs the simulation node with ``body`` applied to its module."""
    folder = tmp_path / "inject"
    folder.mkdir(exist_ok=True)
    (folder / "sitecustomize.py").write_text(INJECTION.format(body=body))
    return {"PYTHONPATH": os.pathsep.join([str(folder), os.environ.get("PYTHONPATH", "")])}


@pytest.mark.parametrize("body, thread", [(BROKEN_PUBLISHER, "state_publisher"), (BROKEN_INTERPRETER, "urscript")])
def test_an_error_in_a_node_thread_logs_fatal_and_ends_the_launch(launches, tmp_path, body, thread):
    """A thread of the simulation node that fails does not die alone: FATAL with its traceback, the node
    ends with status 1, and its required="true" ends the launch."""
    launch = launches(["roslaunch", "ur10_catch", "sim.launch", "seed:=7"], env=injected(tmp_path, body))
    launch.wait_for(r"throw_sim ready")
    if thread == "urscript":
        env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{launch.port}", ROS_IP="127.0.0.1")
        subprocess.run(["rostopic", "pub", "-1", "/ur_hardware_interface/script_command", "std_msgs/String",
                        "data: 'movej([0.1, -1.5, 1.5, -1.5, -1.5, 0.0])'"], env=env, capture_output=True,
                       timeout=30)
    launch.status(30.0)
    out = launch.output()
    assert re.search(rf"FATAL.*the {thread} thread failed, shutting the node down", out), out[-3000:]
    assert f"a bug injected into the {'publisher' if thread == 'state_publisher' else 'interpreter'}" in out
    assert "REQUIRED process [throw_sim" in out and re.search(r"process has died \[pid \d+, exit code 1,", out), out


SERVER = """
import sys, time, rospy
from std_srvs.srv import Trigger
def handle(_request):
    if sys.argv[1] == "fails":
        raise RuntimeError("a handler's bug")
    time.sleep(30)                                          # killed meanwhile
rospy.init_node("server")
rospy.Service("probe", Trigger, handle)
print("SERVING", flush=True)
rospy.spin()
"""
CALLER = """
import rospy
from std_srvs.srv import Trigger
from ur10_catch.ros.arm_client import _answered_with_an_error
rospy.init_node("caller")
rospy.wait_for_service("/probe", 30)
try:
    rospy.ServiceProxy("/probe", Trigger)()
except rospy.ServiceException as error:
    print("ANSWERED" if _answered_with_an_error(error) else "LOST", flush=True)
"""


@pytest.mark.parametrize("server, told", [("fails", "ANSWERED"), ("killed", "LOST")])
def test_a_server_s_error_is_told_from_a_lost_connection(launches, server, told):
    """rospy raises both as ServiceException: the arm client tells them apart by how rospy raised them, a
    handler's error (a bug there: the controller ends) from a connection lost mid-call (it reconnects)."""
    port = free_port()
    launches(["rosmaster", "--core", "-p", str(port)], "master", port)
    serving = launches([sys.executable, "-c", SERVER, server], "server", port)
    serving.wait_for(r"^SERVING")
    caller = launches([sys.executable, "-c", CALLER], "caller", port)
    if server == "killed":
        time.sleep(2.0)                                     # the call is in the handler's sleep
        os.killpg(serving.proc.pid, signal.SIGKILL)
    assert caller.status(START_S) == 0, caller.output()
    assert caller.output().split()[-1] == told, caller.output()


def test_a_simulation_started_anew_is_reconnected_to(launches):
    port = free_port()
    launches(["rosmaster", "--core", "-p", str(port)], "master", port)
    sim = ["rosrun", "ur10_catch", "throw_sim.py", "_seed:=3", "_catch_pause:=0.2"]
    first = launches(sim, "sim", port)
    controller = launches(["rosrun", "ur10_catch", "catch_controller.py", "_throws:=3", "_wait_timeout:=20",
                           "_strategy:=greedy"], "controller", port)
    controller.wait_for(r"THE BALL HAS BEEN CAUGHT")
    os.killpg(first.proc.pid, signal.SIGKILL)
    first.proc.wait(5.0)
    launches(sim, "sim", port)
    assert controller.status(START_S) == 0, controller.output()
    out = controller.output()
    assert "reconnected" in out and re.search(r"^caught \d/3 throws", out, re.MULTILINE), out
    assert "Traceback" not in out and "FATAL" not in out, out


def test_the_simulation_gone_for_good_makes_the_controller_exit_1_within_its_wait(launches):
    port = free_port()
    launches(["rosmaster", "--core", "-p", str(port)], "master", port)
    sim = launches(["rosrun", "ur10_catch", "throw_sim.py", "_seed:=3"], "sim", port)
    controller = launches(["rosrun", "ur10_catch", "catch_controller.py", "_wait_timeout:=2"], "controller", port)
    controller.wait_for(r"^MOVE:")
    os.killpg(sim.proc.pid, signal.SIGKILL)
    assert controller.status(5.0) == 1
    out = controller.output()
    assert len(re.findall(r"FATAL.*lost the simulation", out)) == 1 and "Traceback" not in out, out


def test_the_simulation_keeps_serving_when_the_controller_is_killed(launches):
    launch = launches(["roslaunch", *CATCH, "required:=false", "seed:=7"])
    launch.wait_for(r"^MOVE:")
    os.kill(launch.child("catch_controller"), signal.SIGKILL)
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{launch.port}", ROS_IP="127.0.0.1")
    call = subprocess.run(["rosservice", "call", "/new_throw", "{}"], env=env, capture_output=True, text=True,
                          timeout=30)
    assert call.returncode == 0 and "success: True" in call.stdout, call.stdout + call.stderr
    assert launch.proc.poll() is None


def test_only_debian_11_s_roslaunch_traceback_is_cut():
    bug = ("exception in shutdown_process_monitor: 'ProcessMonitor' object has no attribute 'isAlive'\n"
           "Traceback (most recent call last):\n"
           '  File "/usr/lib/python3/dist-packages/roslaunch/pmon.py", line 116, in shutdown_process_monitor\n'
           "    if process_monitor.isAlive():\n"
           "AttributeError: 'ProcessMonitor' object has no attribute 'isAlive'\n")
    other = 'Traceback (most recent call last):\n  File "x.py", line 1, in <module>\nValueError: x\n'
    assert without_roslaunch_s_own_bug(f"a\n{bug}b\n") == "a\nb\n"
    assert without_roslaunch_s_own_bug(f"a\n{other}") == f"a\n{other}"


@pytest.mark.parametrize("strategy", ["greedy", "model", "learned"])
def test_ctrl_c_ends_a_launch_cleanly(launches, strategy):
    launch = launches(["roslaunch", *CATCH, "throws:=50", f"strategy:={strategy}"])
    launch.wait_for(r"THE BALL HAS BEEN CAUGHT|CAUGHT after")
    launch.interrupt()
    launch.status(STOP_S)
    out = without_roslaunch_s_own_bug(launch.output())
    assert "FATAL" not in out and "Traceback" not in out and "escalating" not in out, out


def test_the_launcher_ends_with_the_controller_and_listens_on_loopback_only(launches):
    launch = launches([*LAUNCHER, "--until", "catch_controller", *CATCH, "required:=false", "throws:=1",
                       "seed:=7"])
    launch.wait_for(r"^MOVE:")
    if not ss_missing():
        assert open_listeners(descendants(launch.proc.pid)) == []
    assert launch.status(START_S) == 0
    out = launch.output()
    assert re.search(r"^caught 1/1 throws", out, re.MULTILINE) and "REQUIRED process" not in out, out
