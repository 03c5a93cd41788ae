"""The model strategy and its parts: the throw space and forward model, the fit, the posterior, the aim
(catch poses and their reach), the choice of the next move, the probes and the search."""

from .strategy import ModelConfig, ModelStrategy

__all__ = ["ModelConfig", "ModelStrategy"]
