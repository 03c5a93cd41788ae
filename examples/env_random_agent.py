"""A random agent on ur10_catch/Catch-v0: build/venv/bin/python examples/env_random_agent.py"""

import gymnasium as gym

import ur10_catch.envs  # noqa: F401  (registers ur10_catch/Catch-v0)

env = gym.make("ur10_catch/Catch-v0", profile="coursework", control="tool", reward_type="sparse")
env.action_space.seed(0)
for episode in range(5):
    obs, info = env.reset(seed=episode)
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    print(f"throw {episode}: {'caught' if terminated else 'missed'}, distance {obs[0]:.3f} m, angle {obs[1]:.1f} deg")
env.close()
