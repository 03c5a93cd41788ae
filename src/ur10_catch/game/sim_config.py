"""SimConfig: everything the simulation needs, the throw model (a profile) included.

It lives in the game layer, not in ur10_catch.config, because its profile is a game object (game.profiles):
config.py stays below every layer folder, and the profiles build on its records (ThrowConfig, CatchConfig)
without an import cycle. The default profile is the course's, ``coursework``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..config import CatchConfig, MotionConfig, NoiseConfig, ReachConfig, ThrowConfig
from ..exceptions import ConfigError
from ..robot.motion_rules import MotionRules
from .profiles import DEFAULT_PROFILE, Profile


@dataclass(frozen=True)
class SimConfig:
    """Everything the simulation needs; ``seed`` None draws a fresh seed. ``profile`` is the throw model
    and its errors (``profiles.COURSEWORK``, the default, or ``profiles.EXACT``), holding the throw ranges.
    ``seed`` also seeds the sensor noise, per throw (see World). ``motion_rules``: which moves the arm
    executes (robot.motion_rules; ``REAL`` for a real UR10's protective stops), None for the profile's."""

    seed: int | None = None
    profile: Profile = DEFAULT_PROFILE
    catch: CatchConfig = field(default_factory=CatchConfig)
    noise: NoiseConfig = field(default_factory=NoiseConfig)
    motion: MotionConfig = field(default_factory=MotionConfig)
    reach: ReachConfig = field(default_factory=ReachConfig)
    motion_rules: MotionRules | None = None
    catch_pause_s: float = 1.0
    start_joints_rad: tuple = (-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0)  # hand down, in front

    def __post_init__(self):
        if self.seed is not None and not (isinstance(self.seed, int) and self.seed >= 0):
            raise ConfigError(f"seed must be None (draw one) or an integer >= 0, got {self.seed!r}")
        if not self.catch_pause_s >= 0:
            raise ConfigError(f"catch_pause_s must be >= 0, got {self.catch_pause_s}")

    @property
    def throw(self) -> ThrowConfig:
        """The throw ranges (the profile's)."""
        return self.profile.throw


__all__ = ["SimConfig"]
