"""Without ROS, the README's pip way: ``pip install .`` of a copy of this checkout into a plain venv (no system
site-packages, so no rospy) gives the bench (``python -m ur10_catch.bench``, ``ur10-catch-bench``), and
``pip install ".[env]"`` the Gymnasium environment. On Noetic's Python (3.8) with its numpy 1.17.4 and scipy
1.3.3 held by requirements-compat.txt as a constraints file, ``pip install -c requirements-compat.txt .``
gives the bench, and the environment says what it needs.

It downloads from PyPI what pip's cache does not hold (numpy, scipy, pybullet, gymnasium ...), as a
researcher's ``pip install`` would.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from checkout import copy_checkout

import ur10_catch

INSTALL_TIMEOUT_S = 900
PYTHON = "/usr/bin/python3"   # the machine's Python, without its dist-packages (Debian's ROS)
ROOT = Path(__file__).resolve().parents[1]
# A researcher's shell: no PYTHONPATH (a sourced ROS workspace's would put its own ur10_catch first)
PLAIN = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}

pytestmark = [pytest.mark.install,
              pytest.mark.skipif(not Path(PYTHON).is_file(), reason=f"needs {PYTHON} to make a plain venv from")]


def pip_venv(root: Path, python: str, *installs: list) -> Path:
    """A venv of ``python`` in ``root`` with each of ``installs`` (pip install's words; "SOURCE" stands for a
    copy of the checkout) done in turn; its bin/ folder."""
    source = copy_checkout(root / "ur10_catch")
    subprocess.run([python, "-m", "venv", str(root / "venv")], check=True, timeout=120, env=PLAIN)
    bin_dir = root / "venv" / "bin"
    pip = [str(bin_dir / "python"), "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "install", "--upgrade", "pip"], check=True, timeout=INSTALL_TIMEOUT_S, env=PLAIN)
    for words in installs:
        words = [w.replace("SOURCE", str(source)) for w in words]
        install = subprocess.run([*pip, "install", *words], capture_output=True, text=True, timeout=INSTALL_TIMEOUT_S,
                                 env=PLAIN)
        assert install.returncode == 0, (install.stdout + install.stderr)[-3000:]
    return bin_dir


@pytest.fixture(scope="module")
def plain_venv(tmp_path_factory) -> Path:
    """The README's pip way: ``pip install .``, then ``pip install ".[env]"``."""
    return pip_venv(tmp_path_factory.mktemp("pip"), PYTHON, ["SOURCE"], ["SOURCE[env]"])


def python38() -> str | None:
    """A Python 3.8 (Noetic's): PY38, pyenv's, or python3.8 on PATH."""
    found = [os.environ.get("PY38", "")]
    pyenv = shutil.which("pyenv")
    if pyenv:
        prefix = subprocess.run([pyenv, "prefix", "3.8"], capture_output=True, text=True).stdout.strip()
        found.append(os.path.join(prefix.splitlines()[0], "bin", "python") if prefix else "")
    found.append(shutil.which("python3.8") or "")
    for python in found:
        if python and os.access(python, os.X_OK) and subprocess.run(
                [python, "-c", "import sys, venv; assert sys.version_info[:2] == (3, 8)"],
                capture_output=True).returncode == 0:
            return python
    return None


@pytest.fixture(scope="module")
def noetic_venv(tmp_path_factory) -> Path:
    """Python 3.8 with Noetic's numpy 1.17.4 and scipy 1.3.3 held: ``pip install -c requirements-compat.txt .``."""
    python = python38()
    if python is None:
        pytest.skip("needs a Python 3.8 (pyenv install 3.8, or PY38=/path/to/python3.8)")
    constraints = str(ROOT / "requirements-compat.txt")
    return pip_venv(tmp_path_factory.mktemp("pip38"), python, ["-c", constraints, "SOURCE"])


def python(bin_dir: Path, code: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(bin_dir / "python"), "-c", code], capture_output=True, text=True, timeout=300,
                          cwd=cwd, env=PLAIN)


def test_no_ros_in_the_venv_and_the_package_is_the_installed_one(plain_venv, tmp_path):
    assert python(plain_venv, "import rospy", tmp_path).returncode != 0
    where = python(plain_venv, "import importlib.metadata as m, ur10_catch, ur10_catch.robot.bullet as b, "
                               "ur10_catch.strategies.learned.policy as p; print(m.version('ur10_catch'), "
                               "ur10_catch.__file__, b.URDF_PATH.is_file(), p.load().inputs > 0)", tmp_path)
    version, path, urdf, policy = where.stdout.split()
    assert (version, urdf, policy) == (ur10_catch.__version__, "True", "True") and str(plain_venv.parent) in path, \
        where.stderr


@pytest.mark.parametrize("command", [["python", "-m", "ur10_catch.bench"], ["ur10-catch-bench"]])
def test_the_bench_runs(plain_venv, tmp_path, command):
    out = tmp_path / "bench.json"
    run = subprocess.run([str(plain_venv / command[0]), *command[1:], "--throws", "2", "--strategies", "greedy",
                          "--profile", "coursework", "--json", str(out), "--no-progress"], capture_output=True,
                         text=True, timeout=300, cwd=tmp_path, env=PLAIN)
    assert run.returncode == 0, (run.stdout + run.stderr)[-3000:]
    assert len(json.loads(out.read_text())["records"]) == 2


def test_the_gymnasium_environment_runs(plain_venv, tmp_path):
    run = python(plain_venv, "import gymnasium, ur10_catch.envs; env = gymnasium.make('ur10_catch/Catch-v0'); "
                             "env.reset(seed=3); print(len(env.step(env.action_space.sample())))", tmp_path)
    assert run.returncode == 0 and run.stdout.split()[-1] == "5", run.stderr[-3000:]


def test_on_noetic_s_python_the_held_numpy_and_scipy_install_and_the_bench_runs(noetic_venv, tmp_path):
    versions = python(noetic_venv, "import sys, numpy, scipy; print(sys.version_info[1], numpy.__version__, "
                                   "scipy.__version__)", tmp_path)
    assert versions.stdout.split() == ["8", "1.17.4", "1.3.3"], versions.stderr
    run = subprocess.run([str(noetic_venv / "ur10-catch-bench"), "--throws", "2", "--strategies",
                          "greedy,model,learned", "--no-progress"], capture_output=True, text=True, timeout=300,
                         cwd=tmp_path, env=PLAIN)
    assert run.returncode == 0 and "greedy" in run.stdout and "learned" in run.stdout, (run.stdout + run.stderr)[-3000:]


def test_without_the_env_extra_the_environment_says_what_it_needs(noetic_venv, tmp_path):
    run = python(noetic_venv, "import ur10_catch.envs", tmp_path)
    assert run.returncode != 0 and "pip install 'ur10_catch[env]'" in run.stderr, run.stderr[-3000:]


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-v"]))
