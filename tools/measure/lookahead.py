"""How far a two-move lookahead could take the model on exact readings: ``python tools/lookahead.py``.

After each throw's start reading, the ``candidates`` best-scoring first catch poses (strategies.model.choose's,
reach ignored) are each judged by throws drawn from the posterior: caught there on move 1, or else by the
best-scoring pose of the posterior after the reading that pose would give (strategies.model.posterior's, by
projection), on move 2. The draws are split in two: one half ranks the candidates by P(caught within two
moves), the other judges the candidate so chosen and the best-scoring one, so that the ranking's luck
does not count. The figures are the posterior's own view (it thinks itself right), so they bound from
above what a lookahead over these candidates could gain; each throw costs candidates x samples
projections (seconds), far from a strategy's budget.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np

from ur10_catch.bench.suite import make_suite
from ur10_catch.bench.tasks import fresh_world
from ur10_catch.config import CatchConfig
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.feedback import caught as catch_rule
from ur10_catch.game.profiles import profile_named
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.strategies.model.choose import ChoiceConfig, candidate_poses
from ur10_catch.strategies.model.forward import Reading, ThrowSpace
from ur10_catch.strategies.model.posterior import Posterior


@dataclass(frozen=True)
class Lookahead:
    """Held-out shares of one throw's draws: (caught on move 1, caught within two moves) for the
    best-scoring first pose and for the one the other half's P(caught within two) chose."""

    best_scoring: tuple
    looked_ahead: tuple


def best_pose(posterior: Posterior, catch: CatchConfig, choice: ChoiceConfig) -> tuple:
    """(positions N x 3 m, hands N x 3, catch scores N) of the posterior's candidate catch poses, best first."""
    _, points, hands = candidate_poses(posterior, choice)
    w, _, caught = posterior.catch_matrix(points, hands, catch, choice.soft, choice.score_particles)
    order = np.argsort(-(w @ caught), kind="stable")
    return points[order], hands[order], (w @ caught)[order]


def caught(space: ThrowSpace, thetas, points, hands, catch: CatchConfig) -> np.ndarray:
    """Whether each throw (M x 6) is caught at each pose (N): M x N, both errors under their thresholds."""
    return catch_rule(*space.predict(thetas, points, hands), catch)


def look_ahead(posterior: Posterior, candidates: int, samples: int, rng: np.random.Generator,
               catch: CatchConfig = CatchConfig(),
               choice: ChoiceConfig = ChoiceConfig()) -> Lookahead:  # noqa: B008 (frozen: a safe default)
    """The Lookahead of a posterior after the start reading: ``candidates`` first poses, 2 x ``samples``
    draws (half to rank, half to judge)."""
    space, start = posterior.space, posterior.readings
    points, hands, _ = best_pose(posterior, catch, choice)
    points, hands = points[:candidates], hands[:candidates]
    thetas = posterior.thetas()[rng.choice(len(posterior.weights), 2 * samples, p=posterior.weights)]
    d, a = space.predict(thetas, points, hands)
    first = catch_rule(d, a, catch)                                                   # 2S x K
    within = first.copy()
    for m, k in zip(*np.nonzero(~first)):
        after = posterior.given(start + [Reading(points[k], hands[k], float(d[m, k]), float(a[m, k]))])
        q2, h2, _ = best_pose(after, catch, choice)
        within[m, k] = caught(space, thetas[m:m + 1], q2[:1], h2[:1], catch)[0, 0]
    pick = int(np.argmax(within[:samples].mean(axis=0)))
    judge = slice(samples, 2 * samples)
    return Lookahead((first[judge, 0].mean(), within[judge, 0].mean()),
                     (first[judge, pick].mean(), within[judge, pick].mean()))


def mean_moves(on_first: float, within_two: float) -> float:
    """Mean moves if the throws missed twice are caught on move 3: 1 + P(missed once) + P(missed twice)."""
    return 1.0 + (1.0 - on_first) + (1.0 - within_two)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python tools/lookahead.py", description=__doc__.splitlines()[0])
    parser.add_argument("--throws", type=int, default=30)
    parser.add_argument("--seed", type=int, default=777, help="of the suite")
    parser.add_argument("--candidates", type=int, default=16, help="first poses looked ahead from, best-scoring first")
    parser.add_argument("--samples", type=int, default=20, help="posterior draws to rank, and as many to judge")
    args = parser.parse_args(argv)
    sim = SimConfig(profile=profile_named("exact"))
    space = ThrowSpace(sim.profile)
    posterior = Posterior(space)
    results = []
    for i, throw in enumerate(make_suite(args.throws, args.seed, sim)):
        arm = InProcessArm(fresh_world(sim, throw, seed=args.seed, index=i))
        posterior.reset()
        posterior.add(Reading.of(arm.tool_pose(), arm.feedback(), sim.profile))
        results.append(look_ahead(posterior, args.candidates, args.samples, np.random.default_rng(i)))
    for label, field_ in (("best-scoring first pose", "best_scoring"), ("looked ahead", "looked_ahead")):
        on_first, within = np.mean([getattr(r, field_) for r in results], axis=0)
        print(f"{label:24s} caught on move 1 {on_first:.3f}, within two {within:.3f}, "
              f"mean moves {mean_moves(on_first, within):.3f} (if move 3 always catches)")


if __name__ == "__main__":
    main()
