"""The catch attempt of greatest posterior catch probability among the particles' own catch poses.

Candidates are points on a few particles' flights with the hand along the flight there (where that
particle would be caught dead centre), within the arm's reach. Each is scored by the posterior's catch
score (strategies.posterior: the weighted share of particles it catches, counting those caught near a
threshold less, so the winner is the centre of the catch region, not its edge); the best-scoring one the
arm reaches without collision is taken.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import kinematics
from ..config import CatchConfig
from .aim import Aim, Target
from .posterior import Posterior, systematic


@dataclass(frozen=True)
class ChoiceConfig:
    """``flights`` particles (drawn by weight, distinct) give ``points`` catch poses each, from the launch
    down to ``min_height_m``; scores are taken over ``score_particles`` particles, a catch inside both
    thresholds by ``soft`` of them scoring fully (see Posterior.catch_scores)."""

    flights: int = 16
    points: int = 10
    min_height_m: float = 0.2
    score_particles: int = 250
    soft: float = 0.3
    seed: int = 3


@dataclass(frozen=True)
class Choice:
    """The chosen attempt and its posterior catch score (0-1)."""

    target: Target | None
    score: float


def candidate_poses(posterior: Posterior, config: ChoiceConfig) -> tuple:
    """(times s, positions m, hands) of catch poses on distinct particles' flights, in the arm's reach."""
    rng = np.random.default_rng(config.seed)
    picks = np.unique(systematic(posterior.weights, config.flights, rng))
    thetas = posterior.thetas()[picks]
    times, points, hands = [], [], []
    for theta in thetas:
        t, p, h = posterior.space.profile.flight_targets(posterior.space.throw(theta), config.points,
                                                        config.min_height_m)
        near = kinematics.in_reach(p)
        times.append(t[near])
        points.append(p[near])
        hands.append(h[near] / np.linalg.norm(h[near], axis=1, keepdims=True))
    return np.concatenate(times), np.concatenate(points), np.concatenate(hands)


def choose_catch(posterior: Posterior, aim: Aim, q_now, catch: CatchConfig, config: ChoiceConfig) -> Choice:
    """The reachable candidate of best posterior catch score (None if none is reachable)."""
    times, points, hands = candidate_poses(posterior, config)
    if len(times) == 0:
        return Choice(None, 0.0)
    scores = posterior.catch_scores(points, hands, catch, config.soft, config.score_particles)
    order = np.argsort(-scores, kind="stable")
    target = aim.first_catch(points[order], hands[order], times[order], q_now)
    if target is None:
        return Choice(None, 0.0)
    i = order[[np.array_equal(points[k], target.position) for k in order].index(True)]
    return Choice(target, float(scores[i]))
