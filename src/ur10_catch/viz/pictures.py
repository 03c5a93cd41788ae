"""The docs' pictures of a throw being worked on, taken from a real window on a private X server (Xvfb).

``python -m ur10_catch.viz.pictures [OUT.png]`` opens PyBullet's GUI on Xvfb, lets the greedy strategy make a
few moves of a throw (profile coursework, the throw revealed) with the readings drawn (``gui_drawing``)
and writes a screenshot (ImageMagick's ``import``), docs/img/pybullet.png by default. The RViz picture
is a checkout's ``python tools/rviz_picture.py``; both use ``xvfb`` and ``screenshot`` from here, as do the
rostests (tests/ros_viz_checks.py).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..exceptions import Ur10CatchError
from ..game.arm import InProcessArm
from ..game.profiles import COURSEWORK
from ..game.runner import run_throw
from ..game.sim_config import SimConfig
from ..game.world import World
from ..robot.bullet import BulletScene
from ..strategies import make_strategy
from .gui_drawing import GuiDrawing
from .readings import ThrowReading


@dataclass(frozen=True)
class PictureOptions:
    """The throw's seed, the moves shown, the screen (px), and how long the window gets to draw (s)."""

    seed: int = 7
    moves: int = 24
    strategy: str = "greedy"
    width: int = 1200
    height: int = 720
    settle_s: float = 3.0
    timeout_s: float = 20.0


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


class DrawnArm(InProcessArm):
    """The in-process arm, drawing every reading (the pose and feedback after each move) in the GUI."""

    def __init__(self, world: World, drawing: GuiDrawing):
        super().__init__(world)
        self.drawing = drawing
        self._draw()

    def _draw(self):
        w = self.world
        self.drawing.show(ThrowReading(w.throws, w.pose, w.feedback), w.throw)

    def move_j_pose(self, pose, speed_scale=0.0):
        result = super().move_j_pose(pose, speed_scale)
        self._draw()
        return result

    def move_l(self, pose, speed_scale=0.0):
        result = super().move_l(pose, speed_scale)
        self._draw()
        return result

    def move_joints(self, positions, speed_scale=0.0):
        result = super().move_joints(positions, speed_scale)
        self._draw()
        return result


def pybullet_picture(path: Path, options: PictureOptions = PictureOptions()) -> Path:
    """PyBullet's GUI on Xvfb after ``options.moves`` moves of one throw, the readings drawn, as a PNG."""
    with xvfb(options.width, options.height, options.timeout_s) as display:
        os.environ["DISPLAY"] = display
        scene = BulletScene(gui=True)
        try:
            world = World(SimConfig(seed=options.seed, profile=COURSEWORK), scene)
            arm = DrawnArm(world, GuiDrawing(scene, world.profile))
            strategy = make_strategy(options.strategy, log=lambda line: None, profile=world.profile)
            run_throw(strategy, arm, max_moves=options.moves)
            time.sleep(options.settle_s)
            return screenshot(display, path)
        finally:
            scene.close()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="the PNG to write, e.g. docs/img/pybullet.png")
    parser.add_argument("--seed", type=int, default=PictureOptions.seed)
    parser.add_argument("--moves", type=int, default=PictureOptions.moves)
    args = parser.parse_args(argv)
    print(pybullet_picture(args.out, PictureOptions(seed=args.seed, moves=args.moves)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
