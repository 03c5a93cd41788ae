"""A private X server (Xvfb) and screenshots of it: how pictures of windows are taken headless (the docs'
pictures, tools/pybullet_picture.py and tools/rviz_picture.py; the RViz rostest, tests/ros_viz_checks.py)."""

from __future__ import annotations

import os
import shutil
import subprocess
from contextlib import contextmanager
from pathlib import Path

from ..exceptions import Ur10CatchError


def no_x_server() -> str | None:
    """Why no private X server can be started here (None when Xvfb and ImageMagick's import are there)."""
    missing = [tool for tool in ("Xvfb", "import") if shutil.which(tool) is None]
    return f"{' and '.join(missing)} not installed (Debian: xvfb, imagemagick)" if missing else None


@contextmanager
def xvfb(width: int = 1200, height: int = 720, timeout_s: float = 20.0):
    """A private X server (Xvfb, TCP off) on a free display for the duration; yields its DISPLAY (":N")."""
    reason = no_x_server()
    if reason:
        raise Ur10CatchError(f"no X server: {reason}")
    read, write = os.pipe()
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", f"{width}x{height}x24",
                               "-nolisten", "tcp"], pass_fds=(write,), stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True)
    os.close(write)
    try:
        with os.fdopen(read) as displayfd:      # Xvfb writes its display number once it accepts clients
            number = displayfd.readline().strip()
        if not number:
            raise Ur10CatchError(f"Xvfb exited with status {server.wait(timeout_s)} before it came up")
        yield f":{number}"
    finally:
        server.terminate()
        try:
            server.wait(timeout_s)
        except subprocess.TimeoutExpired:
            server.kill()


def screenshot(display: str, path: Path) -> Path:
    """The whole screen of ``display`` as a PNG at ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run(["import", "-display", display, "-window", "root", str(path)], check=True)
    return path
