"""The run's one dilated clock: libfaketime (Debian's ``faketime``) at ``speed`` times real time.

``faketime -f "+0 xN"`` starts the supervisor, and through it the whole graph and the program, on one clock
shared through shared memory: ``time.sleep``, ``time.time``, rospy's clock, the simulation's motion timing and
the supervisor's time limit all run N times faster than the wall. libfaketime 0.9.10 leaves the timed waits
of semaphores and condition variables off its clock (Python's locks and events, rospy's and tf's waits), so
the package's shim ``libur10_catch_faketime_waits.so`` (native/faketime_waits.c) goes first in LD_PRELOAD.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from ..exceptions import Ur10CatchError

SHIM = "libur10_catch_faketime_waits.so"


class ClockUnavailable(Ur10CatchError):
    """The dilated clock cannot be had: faketime or the shim is missing."""


def shim_path(environ=os.environ) -> Path:
    """The waits shim, from the sourced workspace (CMAKE_PREFIX_PATH's lib folders, as catkin lays them)."""
    for prefix in filter(None, environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep)):
        path = Path(prefix) / "lib" / SHIM
        if path.is_file():
            return path
    raise ClockUnavailable(f"{SHIM} is not in the sourced workspace (CMAKE_PREFIX_PATH): build it with "
                           "catkin_make (make setup does) and source its setup.bash")


def prefix(speed: float, environ=os.environ) -> list:
    """The words that start a command on the dilated clock; none at 1x (the wall clock as it is)."""
    if speed == 1:
        return []
    faketime = shutil.which("faketime")
    if faketime is None:
        raise ClockUnavailable("--speed needs libfaketime: apt-get install faketime (make setup does)")
    return [faketime, "-f", f"+0 x{speed:g}", "env", f"LD_PRELOAD={shim_path(environ)}:"
            f"{libfaketime(faketime)}"]


def libfaketime(faketime: str) -> str:
    """libfaketime's path, as the faketime command preloads it (Debian: /usr/lib/<triplet>/faketime)."""
    candidates = sorted(Path("/usr/lib").glob("*/faketime/libfaketime.so.1"))
    for lib in [*candidates, Path("/usr/lib/faketime/libfaketime.so.1")]:
        if lib.is_file():
            return str(lib)
    raise ClockUnavailable(f"libfaketime.so.1 not found beside {faketime}")
