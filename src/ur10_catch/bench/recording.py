"""A GIF of one throw, rendered headless with PyBullet's software renderer (no display needed).

The World's ``animate`` hook plays each move's joint path through the scene, calling ``sleep`` after each
sample; the recorder's ``sleep`` advances a simulated clock and renders a frame every ``interval`` of it,
so the frame count stays near ``max_frames`` however long the throw takes. After the last move the
trajectory (revealed after the fact) is drawn as a chain of dots and the catch point as a sphere.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from ..config import MOVE_BUDGET
from ..game.arm import InProcessArm
from ..game.runner import ThrowRecord, run_throw
from ..game.sim_config import SimConfig
from ..game.throws import Throw
from ..robot.bullet import BulletScene, CameraView
from ..strategies import Strategy, make_strategy
from .tasks import fresh_world, quiet


@dataclass(frozen=True)
class RecordOptions:
    """Frames of motion (about), GIF frame time and final hold (ms), the camera, trajectory dots."""

    max_frames: int = 120
    frame_ms: int = 80
    hold_ms: int = 3000
    view: CameraView = CameraView(target=(0.0, 0.3, 0.85), distance=2.0, yaw_deg=55.0, pitch_deg=-12.0,
                                  width=400, height=300)
    trajectory_dots: int = 45


@dataclass(frozen=True)
class Recording:
    """What was written: the GIF's path, its frame count, the throw's record and the playback speed-up."""

    path: Path
    frames: int
    record: ThrowRecord
    speedup: float


class _FrameClock:
    """The animate hook: counts simulated time (s) and renders a frame every ``interval_s`` of it."""

    def __init__(self, scene: BulletScene, view: CameraView, interval_s: float, caption):
        self.scene, self.view, self.interval_s, self.caption = scene, view, interval_s, caption
        self.clock_s = 0.0
        self.next_s = 0.0
        self.frames: list = []

    def snap(self, text: str | None = None) -> None:
        self.frames.append(_captioned(self.scene.render(self.view), text or self.caption(self.clock_s)))

    def __call__(self, pause_s: float) -> None:
        self.clock_s += pause_s
        if self.clock_s >= self.next_s:
            self.snap()
            self.next_s = max(self.next_s + self.interval_s, self.clock_s)


def _captioned(rgb: np.ndarray, text: str) -> Image.Image:
    image = Image.fromarray(rgb)
    draw = ImageDraw.Draw(image)
    draw.rectangle((0, 0, image.width, 18), fill=(255, 255, 255))
    draw.text((6, 3), text, fill=(0, 0, 0))
    return image


def _reveal(scene: BulletScene, throw: Throw, tool_position, caught: bool, dots: int) -> None:
    for p in throw.position(np.linspace(0.0, throw.flight_time_s, dots)):
        scene.add_marker(p, radius=0.012, rgba=(1.0, 0.45, 0.0, 1.0))
    scene.add_marker(throw.launch_point, radius=0.025, rgba=(0.2, 0.2, 0.2, 1.0))
    scene.add_marker(tool_position, radius=0.04, rgba=(0.1, 0.8, 0.2, 1.0) if caught else (0.9, 0.1, 0.1, 1.0))


def record_throw(strategy: str, throw: Throw, path, sim: SimConfig = SimConfig(), max_moves: int = MOVE_BUDGET,
                 index: int = 0, options: RecordOptions = RecordOptions(), seed: int = 0,
                 strategy_options: dict | None = None) -> Recording:
    """Run ``strategy`` (with ``strategy_options``) on ``throw`` (index ``index`` of the suite seeded ``seed``,
    so it reads the sensor noise the bench's run read) from the start joints; write the GIF to ``path``.

    A first, unrendered run of the same throw gives its simulated time, which sets the frame interval.
    """
    def made() -> Strategy:
        return make_strategy(strategy, log=quiet, profile=sim.profile, options=strategy_options, noise=sim.noise)

    with made() as dry_run:
        dry = run_throw(dry_run, InProcessArm(fresh_world(sim, throw, seed=seed, index=index)), max_moves)
    interval_s = max(dry.sim_time_s, 1e-3) / options.max_frames
    scene = BulletScene()
    try:
        holder = {}

        def caption(clock_s: float) -> str:
            world = holder.get("world")
            moves = world.moves if world is not None else 0
            return f"{strategy}: move {moves}, simulated {clock_s:.0f} s"

        clock = _FrameClock(scene, options.view, interval_s, caption)
        world = fresh_world(sim, throw, scene=scene, seed=seed, index=index, animate=True, sleep=clock)
        holder["world"] = world
        clock.snap()
        with made() as shown:
            record = run_throw(shown, InProcessArm(world), max_moves, index)
        outcome = "caught" if record.caught else "missed"
        _reveal(scene, throw, world.pose.position, record.caught, options.trajectory_dots)
        clock.snap(f"{strategy}: {outcome} in {record.moves} moves, {record.sim_time_s:.0f} s; trajectory revealed")
    finally:
        scene.close()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    durations = [options.frame_ms] * (len(clock.frames) - 1) + [options.hold_ms]
    clock.frames[0].save(path, save_all=True, append_images=clock.frames[1:], duration=durations, loop=0,
                         optimize=True)
    speedup = interval_s * 1000.0 / options.frame_ms
    return Recording(path, len(clock.frames), record, speedup)
