"""A hand-written policy on ur10_catch/Catch-v0: coordinate descent on the two readings, in tool space.

While the distance error is above ``NEAR_M`` it steps tool0 along base x, y, z; then it turns tool0 about
its roll, pitch and yaw for the angle. Each axis is stepped until its error grows (or the move is refused):
then it turns back at half the step, and below ``SMALLEST`` it takes the next axis.
Run: build/venv/bin/python examples/env_descent_policy.py [THROWS [PROFILE]]
"""

import sys

import gymnasium as gym
import numpy as np

import ur10_catch.envs  # noqa: F401  (registers ur10_catch/Catch-v0)

NEAR_M = 0.03        # distance error (m) below which the policy works on the angle
SMALLEST = 0.1       # the smallest step, as a fraction of the action's scale


class ErrorDescent:
    """Called with each observation (fields: ``observation.fields``), returns the next action."""

    def __init__(self):
        self.axis, self.step = 0, 1.0

    def __call__(self, obs, refused: bool) -> np.ndarray:
        distance, distance_change, angle_change = obs[0], obs[2], obs[3]
        translating = self.axis < 3
        if obs[-1] > 0 and (refused or (distance_change if translating else angle_change) > 0):
            self.step *= -0.5                                        # the error grew: back, half as far
        if translating != (distance > NEAR_M):                      # the other error's turn: its first axis
            self.axis = 0 if distance > NEAR_M else 3
            self.step = self.first_step(distance)
        elif abs(self.step) < SMALLEST:                             # this axis is done: the next of its three
            self.axis = 3 * (self.axis // 3) + (self.axis + 1) % 3
            self.step = self.first_step(distance)
        action = np.zeros(6)
        action[self.axis] = self.step
        return action

    def first_step(self, distance: float) -> float:
        """A full step, but short of overshooting when the tool is near (translations)."""
        return min(1.0, distance / NEAR_M / 2) if self.axis < 3 else 1.0


if __name__ == "__main__":
    throws, profile = int(sys.argv[1]) if len(sys.argv) > 1 else 20, sys.argv[2] if len(sys.argv) > 2 else "coursework"
    env, caught = gym.make("ur10_catch/Catch-v0", profile=profile, control="tool"), 0
    for seed in range(throws):
        obs, info = env.reset(seed=seed)
        policy, terminated, truncated, info = ErrorDescent(), False, False, {"success": True}
        while not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step(policy(obs, not info["success"]))
        caught += terminated
        print(f"throw {seed}: {'caught' if terminated else 'missed'} after {int(obs[-1])} moves")
    print(f"caught {caught}/{throws}")
    env.close()
