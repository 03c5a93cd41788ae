"""``CatchEnv``: the catch game as a Gymnasium environment over the core World (no ROS).

One episode is one throw: ``reset`` draws it (from a World seeded by the env's ``np_random``), every step
is one move, ``terminated`` on the catch (and, with ``robot="real"``, on a protective stop, which ends the
throw as it ends it in the bench); ``gymnasium.make`` adds the move budget (``truncated``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from ..game.profiles import profile_named
from ..game.sim_config import SimConfig
from ..game.world import World
from ..robot import kinematics
from ..robot.bullet import BulletScene, CameraView
from ..robot.motion_rules import rules_named
from .actions import action_space, apply, checked_action
from .config import DEFAULT_BUDGET, ActionScale, EnvConfig, RewardConfig
from .observation import observer_for
from .rewards import reward

SEED_BOUND = 2**63   # the worlds' seeds are drawn below this from np_random
DEFAULTS = EnvConfig()   # the keywords' defaults are EnvConfig's (the course's profile among them)
DEFAULT_SCALE = DEFAULTS.action
DEFAULT_REWARD = DEFAULTS.reward


class CatchEnv(gym.Env):
    """Catch an unseen throw from the two errors. Spaces: ``observation.fields``, ``actions``; rewards:
    ``RewardConfig``. info: ``success`` (False: refused, the arm unmoved, or protective-stopped),
    ``message``, ``caught``, ``protective_stop``, ``duration_s`` (the move's simulated time, s) and
    ``sim_time_s`` (the episode's, s)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, render_mode: str | None = None, profile: str = DEFAULTS.profile, control: str = DEFAULTS.control,
                 reward_type: str = DEFAULTS.reward_type, distance_noise: float = DEFAULTS.distance_noise_m,
                 angle_noise: float = DEFAULTS.angle_noise_deg,
                 action_scale: ActionScale = DEFAULT_SCALE, reward: RewardConfig = DEFAULT_REWARD,
                 camera: CameraView = CameraView(), robot: str = DEFAULTS.robot,
                 observation: str = DEFAULTS.observation):
        """``distance_noise`` (m) and ``angle_noise`` (deg): standard deviations of the readings' noise;
        ``robot``: the motion rules (robot.motion_rules: profile, the profile's own, or strict, ursim, real);
        ``observation``: state (the readings, the pose, the joints) or history (the learned strategy's)."""
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.config = EnvConfig(profile=profile, robot=robot, control=control, reward_type=reward_type,
                                distance_noise_m=distance_noise, angle_noise_deg=angle_noise, action=action_scale,
                                reward=reward, observation=observation)
        self.render_mode = render_mode
        self.camera = camera
        self.model = kinematics.UR10
        self.observer = observer_for(self.config, self.model, DEFAULT_BUDGET)
        self.observation_space = self.observer.space
        self.action_space = action_space()
        self._profile = profile_named(profile)
        self._scene = BulletScene()
        self.world: World | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A new throw from a World seeded by ``np_random``: the same seed gives the same throws."""
        super().reset(seed=seed)
        world_seed = int(self.np_random.integers(SEED_BOUND))
        sim = SimConfig(seed=world_seed, profile=self._profile, noise=self.config.noise,
                        motion_rules=rules_named(self.config.robot))
        self.world = World(sim, self._scene, self.model)
        self._moves = 0
        self._action = np.zeros(self.action_space.shape)
        self._change = (0.0, 0.0)
        self.observer.start(self.world)
        return self._observe(), {"sim_time_s": 0.0}

    def step(self, action):
        """One move; a refused one is a step with the penalty and no motion."""
        if self.world is None:
            raise RuntimeError("call reset() before step()")
        a = checked_action(action)
        before = self.world.feedback
        result = apply(self.world, self.config.control, a, self.config.action)
        self._moves += 1
        self._action = a
        self.observer.moved(self.world, result)
        self._change = (result.feedback.distance_error_m - before.distance_error_m,
                        result.feedback.angular_error_deg - before.angular_error_deg)
        info = {"success": result.success, "message": result.message, "caught": result.caught,
                "protective_stop": result.protective_stop, "duration_s": result.duration_s,
                "sim_time_s": self.world.sim_time_s}
        value = reward(result, self.config.reward_type, self.config.reward, before)
        return self._observe(), value, result.caught or result.protective_stop, False, info

    def render(self):
        """The arm now from ``camera`` (height x width x 3, uint8), by PyBullet's software renderer."""
        if self.render_mode == "rgb_array":
            return self._scene.render(self.camera)
        return None

    def close(self):
        """Disconnect the PyBullet client (again: nothing)."""
        self._scene.close()

    def _observe(self) -> np.ndarray:
        return self.observer.observe(self.world, self._change, self._action, self._moves)
