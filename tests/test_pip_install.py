"""Without ROS: ``pip install .`` of a copy of this checkout into a plain venv (no system site-packages, so no
rospy) gives the bench (``python -m ur10_catch.bench``, ``ur10-catch-bench``) and the Gymnasium environment.

It downloads from PyPI what pip's cache does not hold (numpy, scipy, pybullet, gymnasium ...), as a
researcher's ``pip install`` would.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from checkout import copy_checkout

import ur10_catch

INSTALL_TIMEOUT_S = 900
PYTHON = "/usr/bin/python3"   # the machine's Python, without its dist-packages (Debian's ROS)

pytestmark = [pytest.mark.install,
              pytest.mark.skipif(not Path(PYTHON).is_file(), reason=f"needs {PYTHON} to make a plain venv from")]


@pytest.fixture(scope="module")
def plain_venv(tmp_path_factory) -> Path:
    """A venv with only ``pip install <checkout copy>`` in it; its bin/ folder."""
    root = tmp_path_factory.mktemp("pip")
    source = copy_checkout(root / "ur10_catch")
    subprocess.run([PYTHON, "-m", "venv", str(root / "venv")], check=True, timeout=120)
    bin_dir = root / "venv" / "bin"
    pip = [str(bin_dir / "python"), "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "install", "--upgrade", "pip"], check=True, timeout=INSTALL_TIMEOUT_S)
    install = subprocess.run([*pip, "install", str(source)], capture_output=True, text=True,
                             timeout=INSTALL_TIMEOUT_S)
    assert install.returncode == 0, (install.stdout + install.stderr)[-3000:]
    return bin_dir


def python(bin_dir: Path, code: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(bin_dir / "python"), "-c", code], capture_output=True, text=True, timeout=300,
                          cwd=cwd)


def test_no_ros_in_the_venv_and_the_package_is_the_installed_one(plain_venv, tmp_path):
    assert python(plain_venv, "import rospy", tmp_path).returncode != 0
    where = python(plain_venv, "import importlib.metadata as m, ur10_catch, ur10_catch.robot.bullet as b; "
                               "print(m.version('ur10_catch'), ur10_catch.__file__, b.URDF_PATH.is_file())", tmp_path)
    version, path, urdf = where.stdout.split()
    assert (version, urdf) == (ur10_catch.__version__, "True") and str(plain_venv.parent) in path, where.stderr


@pytest.mark.parametrize("command", [["python", "-m", "ur10_catch.bench"], ["ur10-catch-bench"]])
def test_the_bench_runs(plain_venv, tmp_path, command):
    out = tmp_path / "bench.json"
    run = subprocess.run([str(plain_venv / command[0]), *command[1:], "--throws", "2", "--strategies", "greedy",
                          "--profile", "coursework", "--json", str(out), "--no-progress"], capture_output=True,
                         text=True, timeout=300, cwd=tmp_path)
    assert run.returncode == 0, (run.stdout + run.stderr)[-3000:]
    assert len(json.loads(out.read_text())["records"]) == 2


def test_the_gymnasium_environment_runs(plain_venv, tmp_path):
    run = python(plain_venv, "import gymnasium, ur10_catch.envs; env = gymnasium.make('ur10_catch/Catch-v0'); "
                             "env.reset(seed=3); print(len(env.step(env.action_space.sample())))", tmp_path)
    assert run.returncode == 0 and run.stdout.split()[-1] == "5", run.stderr[-3000:]


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
