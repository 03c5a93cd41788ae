"""The docs' PyBullet picture of a throw being worked on, taken from a real window on a private X server.

``python tools/pybullet_picture.py OUT.png`` opens PyBullet's GUI on Xvfb (``ur10_catch.viz.screen``), lets the
greedy strategy make a few moves of a throw (profile coursework, the throw revealed) with the readings drawn
(``viz.gui_drawing``) and writes a screenshot, e.g. docs/img/pybullet.png. The RViz picture
(tools/rviz_picture.py) takes its options from here.
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import dataclass
from pathlib import Path

from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.profiles import COURSEWORK
from ur10_catch.game.runner import run_throw
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.robot.bullet import BulletScene
from ur10_catch.strategies import make_strategy
from ur10_catch.viz.gui_drawing import GuiDrawing
from ur10_catch.viz.readings import ThrowReading
from ur10_catch.viz.screen import screenshot, xvfb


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


def picture_main(argv, take, prog: str, description: str, example: str) -> int:
    """A picture tool's command line: the PNG to write, the throw's seed and the moves shown, then
    ``take(out, options)``, whose path it prints."""
    parser = argparse.ArgumentParser(prog=prog, description=description)
    parser.add_argument("out", type=Path, help=f"the PNG to write, e.g. {example}")
    parser.add_argument("--seed", type=int, default=PictureOptions.seed)
    parser.add_argument("--moves", type=int, default=PictureOptions.moves)
    args = parser.parse_args(argv)
    print(take(args.out, PictureOptions(seed=args.seed, moves=args.moves)))
    return 0


def main(argv=None) -> int:
    return picture_main(argv, pybullet_picture, "python tools/pybullet_picture.py", __doc__.splitlines()[0],
                        "docs/img/pybullet.png")


if __name__ == "__main__":
    raise SystemExit(main())
