"""Course code run with ``python3`` in a sourced workspace sees the Python the course had: the distribution's
own numpy (the venv does not shadow it), so that what Noetic's numpy allowed still works here."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

SETUP = Path(__file__).resolve().parents[1] / "build" / "ws" / "devel" / "setup.bash"
DIST_PACKAGES = "/usr/lib/python3/dist-packages/"

pytestmark = pytest.mark.skipif(not SETUP.is_file(), reason="needs the catkin workspace (make setup)")


def sourced_python3(code: str) -> str:
    """What ``python3 -c code`` prints in a shell that sourced the workspace, as a student's would."""
    run = subprocess.run(["bash", "-c", f'source "{SETUP}" && exec python3 -c "$0"', code], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout.strip()


@pytest.fixture(scope="module")
def numpy_major() -> int:
    path, version = sourced_python3("import numpy; print(numpy.__file__, numpy.__version__)").split()
    assert path.startswith(DIST_PACKAGES), f"python3 gets {path}, not the distribution's numpy"
    return int(version.split(".")[0])


def test_python3_gets_the_distributions_numpy_and_scipy(numpy_major):
    assert sourced_python3("import scipy; print(scipy.__file__)").startswith(DIST_PACKAGES)


def test_a_movej_of_numpy_floats_is_a_program(numpy_major):
    """str() of a list of numpy floats, pasted into movej(...), as course programs build their URScript."""
    if numpy_major >= 2:
        pytest.skip("this distribution's numpy is 2.x, whose repr is np.float64(...): not URScript, here or on URSim")
    code = ("import numpy; from ur10_catch.course.urscript import compile_program; "
            "q = [numpy.float64(1.5708), numpy.float64(-1.5708), numpy.float64(1.5708), 0.0, 1.5708, 0.0]; "
            "print(len(compile_program('movej(' + str(q) + ', a=1.0, v=1.0)').body))")
    assert sourced_python3(code) == "1"


def test_tf_transformations_takes_a_list_of_lists(numpy_major):
    if numpy_major >= 2:
        pytest.skip("this distribution's numpy is 2.x; the behaviour asked for is numpy 1's, as on Noetic")
    angles = sourced_python3("import tf.transformations as t; "
                             "print(t.euler_from_matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]))")
    assert [round(float(a), 6) for a in angles.strip("()").split(",")] == [0.0, 0.0, 1.570796]
