"""The settings ur10_catch makes before numpy loads, so a seed gives the same numbers on every machine
(ur10_catch/__init__.py): BLAS on one thread with its AVX2 kernels, numpy's ufuncs without their AVX-512 loops."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import ur10_catch


def test_no_avx512_loop_is_on_in_a_process_that_imported_ur10_catch_first():
    dispatched = ur10_catch._dispatch_targets(np)
    if not dispatched:
        pytest.skip(f"numpy {np.__version__} has no runtime CPU dispatch")
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as on
    except ImportError:
        from numpy.core._multiarray_umath import __cpu_features__ as on
    assert [t for t in dispatched if t in ur10_catch._AVX512_TARGETS and on.get(t)] == []
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"


def test_children_inherit_the_setting_without_a_warning():
    code = "import numpy, ur10_catch, os; print(os.environ.get('NPY_DISABLE_CPU_FEATURES', ''))"
    env = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    first = subprocess.run([sys.executable, "-W", "error", "-c", "import ur10_catch, subprocess, sys; "
                            f"subprocess.run([sys.executable, '-W', 'error', '-c', {code!r}], check=True)"],
                           env=env, capture_output=True, text=True, timeout=60)
    assert first.returncode == 0, first.stderr
    assert first.stderr == ""
    assert set(first.stdout.split()) <= set(ur10_catch._AVX512_TARGETS)


def test_the_environment_s_own_value_wins():
    env = dict(os.environ, NPY_DISABLE_CPU_FEATURES="", OPENBLAS_NUM_THREADS="2")
    out = subprocess.run([sys.executable, "-c", "import ur10_catch, os; "
                          "print(repr(os.environ['NPY_DISABLE_CPU_FEATURES']), os.environ['OPENBLAS_NUM_THREADS'])"],
                         env=env, capture_output=True, text=True, timeout=60, check=True)
    assert out.stdout.split() == ["''", "2"]


def test_openblas_uses_its_avx2_kernels_where_the_cpu_has_avx2():
    flags = ur10_catch._cpu_flags()
    if not {"avx2", "fma"} <= flags:
        pytest.skip("the CPU has no AVX2 and FMA (or Linux does not list its flags): OpenBLAS chooses")
    out = subprocess.run([sys.executable, "-c", "import ur10_catch, numpy; numpy.ones((4, 4)) @ numpy.ones((4, 4))"],
                         env={**os.environ, "OPENBLAS_VERBOSE": "2"}, capture_output=True, text=True, timeout=60,
                         check=True)
    if "Core:" not in out.stdout + out.stderr:
        pytest.skip("this numpy's BLAS is not an OpenBLAS that names its kernels")
    assert "Core: Haswell" in out.stdout + out.stderr
