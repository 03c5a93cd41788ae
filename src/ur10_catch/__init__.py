"""ur10_catch: a simulated UR10 that catches an unseen thrown object from two error numbers.

The core (this package, except ``ur10_catch.ros``) is plain Python over numpy, scipy and pybullet and
never imports rospy; ``ur10_catch.ros`` adapts it to ROS 1.
"""

import importlib
import os
import warnings

__version__ = "0.1.0"

# The same numbers from the same seed on every machine (outcomes are bit-sensitive: greedy turns an ulp into
# another throw), so three settings are made before numpy loads (import ur10_catch first; the environment's own
# values win):
# - BLAS on one thread. A threaded OpenBLAS (Debian's numpy links openblas-pthread) splits some sums between
#   threads and rounds their last bits by the thread count, so the same seed gave other moves in a bench worker
#   with one thread (Ray's) than with two; and the arrays here are small, so the threads bought nothing.
# - numpy's ufuncs without their AVX-512 loops. On a CPU with AVX-512, numpy 1.22-2.x computes sin, cos, arctan2,
#   cbrt ... of arrays with other last bits than on an AVX2 CPU and than the C library's math (which the scalar
#   paths use): the outcome fixture and the fast paths' bit-for-bit tests failed on such a machine only. The
#   list names every release's AVX-512 dispatch targets; a release warns of those it does not dispatch, which is
#   expected here and silenced, and the variable is then narrowed to this numpy's own, so that the processes
#   started from here (nodes, Ray's workers) inherit the setting without that warning. A CPU without AVX-512
#   (Linux tells) is left alone.
# - OpenBLAS's Haswell (AVX2) kernels, where the CPU has AVX2 and FMA. OpenBLAS picks its kernels by the CPU
#   it loads on, and its AVX-512 ones (SkylakeX, Cooperlake) round 4 x 4 products and LAPACK's solves other
#   than the Haswell and Zen ones: on an AMD EPYC with AVX-512 the outcome fixture gave 79 moves for 67 on its
#   first exact throw, and matched with the Haswell kernels. A CPU without AVX2 keeps OpenBLAS's own choice
#   (forcing Haswell there would stop the process at its first AVX2 instruction).
_AVX512_TARGETS = ("AVX512F", "AVX512CD", "AVX512_KNL", "AVX512_KNM", "AVX512_SKX", "AVX512_CLX", "AVX512_CNL",
                   "AVX512_ICL", "AVX512_SPR", "X86_V4")
_NPY_DISABLE = "NPY_DISABLE_CPU_FEATURES"


def _same_numbers_on_every_machine() -> None:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    flags = _cpu_flags()
    if {"avx2", "fma"} <= flags:
        os.environ.setdefault("OPENBLAS_CORETYPE", "Haswell")
    ours = _NPY_DISABLE not in os.environ and (not flags or "avx512f" in flags)
    if ours:
        os.environ[_NPY_DISABLE] = " ".join(_AVX512_TARGETS)
    with warnings.catch_warnings():    # a RuntimeWarning or an ImportWarning, by release
        warnings.filterwarnings("ignore", "During parsing environment variable", Warning)
        import numpy  # loaded now, with the settings above
    if ours:
        dispatched = set(_dispatch_targets(numpy))
        os.environ[_NPY_DISABLE] = " ".join(t for t in _AVX512_TARGETS if t in dispatched)
        if not os.environ[_NPY_DISABLE]:
            del os.environ[_NPY_DISABLE]


def _cpu_flags() -> set:
    """The CPU's feature flags as Linux lists them (/proc/cpuinfo), or an empty set where they cannot be read:
    then numpy's AVX-512 loops are turned off all the same (the CPU may have them), and OpenBLAS chooses."""
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("flags"):
                    return set(line.partition(":")[2].split())
    except OSError:
        pass
    return set()


def _dispatch_targets(numpy) -> list:
    """The CPU features this numpy build has extra loops for (none known before numpy 1.20)."""
    for name in ("numpy._core._multiarray_umath", "numpy.core._multiarray_umath"):
        try:
            return list(importlib.import_module(name).__cpu_dispatch__)
        except (ImportError, AttributeError):
            continue
    return []


_same_numbers_on_every_machine()
