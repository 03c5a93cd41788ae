"""The ROS way: a throwaway catkin workspace holding this package and its compat/ packages, built
with ``catkin_make install``; with only ``install/setup.bash`` sourced, both launch files catch throws and
every resource (URDF, grammar, RViz config, the loopback shim) comes from the install space.

The workspace is built as README "Install" says, with the Makefile's venv for what Debian lacks
(-DUR10_CATCH_VENV); nothing of the checkout is on the path but what the build copied.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from checkout import ROOT, copy_checkout

from ur10_catch.bench.ros_bench import Processes, free_port, ros_environment, wait_for_master

VENV = ROOT / "build" / "venv"
COURSE_CONTROLLER = ROOT / "examples" / "course_controller.py"
BUILD_TIMEOUT_S = 600
RUN_TIMEOUT_S = 240

pytestmark = [pytest.mark.install, pytest.mark.skipif(shutil.which("catkin_make") is None or not VENV.is_dir(),
                                reason="needs ROS's catkin_make and the Makefile's venv (make setup)")]


def copy_sources(ws: Path) -> None:
    """The package in ws/src/ur10_catch, each of its compat/ packages beside it (catkin finds no package inside
    another)."""
    package = copy_checkout(ws / "src" / "ur10_catch")
    for compat in (package / "compat").iterdir():
        if compat.is_dir():
            compat.rename(ws / "src" / compat.name)


@pytest.fixture(scope="module")
def install_space(tmp_path_factory) -> Path:
    ws = tmp_path_factory.mktemp("ws")
    copy_sources(ws)
    build = subprocess.run(["catkin_make", "-C", str(ws), "install", "-DPYTHON_EXECUTABLE=/usr/bin/python3",
                            f"-DUR10_CATCH_VENV={VENV}"], cwd=ws, capture_output=True, text=True,
                           timeout=BUILD_TIMEOUT_S)
    assert build.returncode == 0, (build.stdout + build.stderr)[-3000:]
    return ws / "install"


@pytest.fixture
def env(install_space, tmp_path) -> dict:
    """install/setup.bash sourced, a master of its own on a free loopback port, the shim of the install space."""
    env = ros_environment(install_space / "setup.bash", free_port(), tmp_path)
    env["UR10_CATCH_LOOPBACK_PRELOAD"] = str(install_space / "lib" / "libur10_catch_loopback.so")
    return env


def run(command: list, env: dict, timeout_s: float = RUN_TIMEOUT_S) -> subprocess.CompletedProcess:
    return subprocess.run(command, env=env, capture_output=True, text=True, timeout=timeout_s,
                          stdin=subprocess.DEVNULL, cwd=env["ROS_HOME"])


def test_every_resource_comes_from_the_install_space(install_space, env):
    where = run(["python3", "-c", "import ur10_catch.robot.bullet as b, ur10_catch.course.urscript as u, "
                                  "control_lib as c, ur10_catch.strategies.learned.policy as p; print(b.URDF_PATH, "
                                  "u.GRAMMAR_PATH, c.__file__, p.SHIPPED_PATH, sep='\\n')"], env)
    assert where.returncode == 0, where.stderr[-2000:]
    for path in where.stdout.split():
        assert Path(path).is_file() and install_space in Path(path).parents, path
    share = Path(run(["rospack", "find", "ur10_catch"], env).stdout.strip())
    assert share == install_space / "share" / "ur10_catch"
    for resource in ("urdf/ur10.urdf", "rviz/catch.rviz", "launch/catch.launch", "launch/coursework.launch"):
        assert (share / resource).is_file() and not (share / resource).is_symlink(), resource
    assert Path(env["UR10_CATCH_LOOPBACK_PRELOAD"]).is_file()
    for script in ("ur10_catch/throw_sim.py", "ur10_catch/catch_controller.py", "robot_control_simulation/ball_traj"):
        assert (install_space / "lib" / script).is_file(), script
    assert (install_space / "share" / "robot_control_simulation" / "launch" / "ur_robot_drivers.launch").is_file()


def test_catch_launch_catches_from_the_install_space(env):
    launch = run(["python3", "-m", "ur10_catch.ros.launcher", "--until", "catch_controller", "ur10_catch",
                  "catch.launch", "required:=false", "throws:=2", "seed:=7"], env)
    out = launch.stdout + launch.stderr
    assert launch.returncode == 0, out[-3000:]
    assert "caught 2/2 throws" in out, out[-3000:]


def test_coursework_launch_catches_a_course_program_from_the_install_space(env, tmp_path):
    procs = Processes(env, tmp_path, 10.0)
    try:
        launch = procs.start("coursework", ["roslaunch", "ur10_catch", "coursework.launch", "seed:=7"])
        wait_for_master(env["ROS_MASTER_URI"], launch, 60.0)
        course = run(["python3", str(COURSE_CONTROLLER), "--throws", "1"], env)
        out = course.stdout + course.stderr
        assert course.returncode == 0, out[-3000:] + procs.tail("coursework")
        assert "THE BALL HAS BEEN CAUGHT" in course.stdout, out[-3000:]
        assert "caught 1 throws" in course.stdout, out[-3000:]
    finally:
        procs.stop_all()


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
