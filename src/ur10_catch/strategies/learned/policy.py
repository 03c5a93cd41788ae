"""The learned policy's network, run by numpy alone from its data file (no torch at run time).

The file is a numpy ``.npz``: ``weight_0, bias_0, ..., weight_n, bias_n`` (float32; layer i maps
``weight_i.shape[1]`` inputs to ``weight_i.shape[0]`` outputs, as torch's Linear stores them), ``activation``
(the hidden layers' nonlinearity, tanh or relu) and ``metadata`` (a JSON object: what it was trained on, the
feature and action versions it expects). The last layer is linear: its output is the action's mean, which the
policy takes, clipped to [-1, 1] (the action space).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...exceptions import ConfigError
from . import features
from .steps import ACTION_SIZE

# The shipped policy, package data (wherever the package is installed), trained by make train (docs/learned.md).
SHIPPED_PATH = Path(__file__).resolve().parents[2] / "data" / "learned_policy.npz"
ACTIVATIONS = {"tanh": np.tanh, "relu": lambda x: np.maximum(x, 0.0)}


@dataclass(frozen=True)
class MlpPolicy:
    """A multilayer perceptron from an observation (``inputs`` floats) to ``ACTION_SIZE`` outputs."""

    weights: tuple
    biases: tuple
    activation: str = "tanh"
    metadata: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.activation not in ACTIVATIONS:
            raise ConfigError(f"activation must be one of {', '.join(ACTIVATIONS)}, got {self.activation!r}")
        if not self.weights or len(self.weights) != len(self.biases):
            raise ConfigError("a policy needs one bias per weight matrix, and at least one layer")
        inputs = self.inputs
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            if w.ndim != 2 or w.shape[1] != inputs or b.shape != (w.shape[0],):
                raise ConfigError(f"layer {i}: weight {w.shape} and bias {b.shape} do not take {inputs} inputs")
            inputs = w.shape[0]
        if inputs != ACTION_SIZE:
            raise ConfigError(f"the policy gives {inputs} outputs; the action has {ACTION_SIZE}")

    @property
    def inputs(self) -> int:
        """The size of the observation the network takes (features.SIZE for the learned strategy's)."""
        return self.weights[0].shape[-1]

    def act(self, observation) -> np.ndarray:
        """The action (ACTION_SIZE floats in [-1, 1]) for one feature vector."""
        x = np.asarray(observation, dtype=np.float32)
        hidden = ACTIVATIONS[self.activation]
        for w, b in zip(self.weights[:-1], self.biases[:-1]):
            x = hidden(w @ x + b)
        return np.clip(self.weights[-1] @ x + self.biases[-1], -1.0, 1.0).astype(float)

    def save(self, path) -> None:
        """Write the policy as an .npz (see the module docstring)."""
        arrays = {}
        for i, (w, b) in enumerate(zip(self.weights, self.biases)):
            arrays[f"weight_{i}"] = np.asarray(w, dtype=np.float32)
            arrays[f"bias_{i}"] = np.asarray(b, dtype=np.float32)
        np.savez_compressed(path, activation=np.array(self.activation), metadata=np.array(json.dumps(self.metadata)),
                            **arrays)


def load(path=None) -> MlpPolicy:
    """The policy in ``path`` (an .npz), or the shipped one; ConfigError if the file is not a policy over this
    package's features (``features.VERSION``)."""
    return _read(SHIPPED_PATH if path is None else Path(path))


def _read(path: Path) -> MlpPolicy:
    try:
        with np.load(path, allow_pickle=False) as data:
            count = sum(1 for name in data.files if name.startswith("weight_"))
            weights = tuple(data[f"weight_{i}"].astype(np.float32) for i in range(count))
            biases = tuple(data[f"bias_{i}"].astype(np.float32) for i in range(count))
            activation = str(data["activation"])
            metadata = json.loads(str(data["metadata"]))
    except (OSError, KeyError, ValueError) as error:
        raise ConfigError(f"{path} is not a learned policy (.npz of weight_i, bias_i, activation, metadata): "
                          f"{error}") from error
    trained_on = metadata.get("features")
    loaded = MlpPolicy(weights, biases, activation, metadata)
    if trained_on != features.VERSION or loaded.inputs != features.SIZE:
        raise ConfigError(f"{path} takes {loaded.inputs} inputs of features {trained_on!r}; the learned strategy "
                          f"makes {features.SIZE} of {features.VERSION!r}")
    return loaded
