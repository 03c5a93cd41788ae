"""The catch attempt of greatest posterior catch probability among the particles' own catch poses.

Candidates are points on a few particles' flights with the hand along the flight there (where that
particle would be caught dead centre), within the arm's reach. Each is scored by the posterior's catch
score (strategies.model.posterior: the weighted share of particles it catches, counting those caught near a
threshold less, so the winner is the centre of the catch region, not its edge); the best-scoring one the
arm reaches without collision is taken. With ``lookahead`` K > 0, the K best-scoring candidates are
ordered instead by the chance of a catch within two attempts: their own score plus, for the particles they
miss, the best second candidate's score among the particles whose reading there would look alike (a
Gaussian kernel on the predicted readings), so a first attempt that tells the flights apart wins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...config import CatchConfig
from ...robot import kinematics
from .aim import Aim, Target
from .posterior import Posterior, systematic


@dataclass(frozen=True)
class ChoiceConfig:
    """``flights`` particles (drawn by weight, distinct) give ``points`` catch poses each, from the launch
    down to ``min_height_m``; scores are taken over ``score_particles`` particles, a catch inside both
    thresholds by ``soft`` of them scoring fully (see Posterior.catch_matrix)."""

    flights: int = 16
    points: int = 10
    min_height_m: float = 0.2
    score_particles: int = 250
    soft: float = 0.3
    seed: int = 3
    lookahead: int = 0                   # top candidates re-ranked by P(catch within two attempts); 0: off
    lookahead_distance_m: float = 0.01   # kernel widths telling readings at the first candidate apart
    lookahead_angle_deg: float = 1.0


@dataclass(frozen=True)
class Choice:
    """The chosen attempt and its posterior catch score (0-1)."""

    target: Target | None
    score: float


def candidate_poses(posterior: Posterior, config: ChoiceConfig) -> tuple:
    """(times s, positions m, hands) of catch poses on distinct particles' flights, in the arm's reach."""
    rng = np.random.default_rng(config.seed)
    picks = np.unique(systematic(posterior.weights, config.flights, rng))
    space = posterior.space
    p0, v0 = space.launch_state(posterior.thetas()[picks])
    times, points, hands = space.profile.flight_targets_of_many(p0, v0, space.gravity_mps2, config.points,
                                                         config.min_height_m)
    near = kinematics.in_reach(points)
    return times[near], points[near], hands[near] / np.linalg.norm(hands[near], axis=1, keepdims=True)


def choose_catch(posterior: Posterior, aim: Aim, q_now, catch: CatchConfig, config: ChoiceConfig) -> Choice:
    """The reachable candidate of best posterior catch score (None if none is reachable)."""
    times, points, hands = candidate_poses(posterior, config)
    if len(times) == 0:
        return Choice(None, 0.0)
    w, theta, caught = posterior.catch_matrix(points, hands, catch, config.soft, config.score_particles)
    scores = w @ caught
    order = np.argsort(-scores, kind="stable")
    if config.lookahead > 0:
        order = _looked_ahead(order, posterior, points, hands, w, theta, caught, config)
    target = aim.first_catch(points[order], hands[order], times[order], q_now)
    if target is None:
        return Choice(None, 0.0)
    i = order[np.flatnonzero(np.all(points[order] == target.position, axis=1))[0]]
    return Choice(target, float(scores[i]))


def _looked_ahead(order, posterior: Posterior, points, hands, w, theta, caught, config: ChoiceConfig) -> np.ndarray:
    """``order`` with its first ``lookahead`` candidates sorted by two_attempt_scores, best first."""
    top = order[:config.lookahead]
    values = two_attempt_scores(posterior, points[top], hands[top], w, theta, caught, caught[:, top], config)
    return np.concatenate([top[np.argsort(-values, kind="stable")], order[config.lookahead:]])


def two_attempt_scores(posterior: Posterior, points, hands, w, theta, caught, first, config: ChoiceConfig):
    """P(catch at a first candidate) + P(missed there, then caught by the best second candidate given the
    reading the first gives), for K first candidates; ``caught`` (S x N) and ``first`` (S x K) are the
    particles' soft catches of all candidates and of the first ones."""
    d, a = posterior.space.predict(theta, points, hands)                         # S x K
    values = np.empty(len(points))
    for k in range(len(points)):
        z = ((d[:, k, None] - d[None, :, k]) / config.lookahead_distance_m) ** 2 \
            + ((a[:, k, None] - a[None, :, k]) / config.lookahead_angle_deg) ** 2
        missed = w * (1.0 - first[:, k])                                         # S: weight left after a miss
        alike = np.exp(-0.5 * z) * missed[None, :]                               # S (true) x S (alike)
        second = np.max(alike @ caught, axis=1) / np.maximum(alike.sum(axis=1), 1e-300)
        values[k] = w @ first[:, k] + missed @ second
    return values
