"""A learned strategy: a small policy (an MLP trained with Stable-Baselines3, see docs/learned.md) run by
numpy alone over a history of the readings. ``features`` says what the policy sees, ``steps`` what its
action means, ``policy`` runs the network from its data file, ``strategy`` plays it through the Arm."""
