"""Strategy "model": infer the hidden parabola from the readings, then put the hand on it.

Each reading (a tool pose and the distance m and angle deg measured there, the start pose's included)
constrains the throw's unknowns. A throw goes through four phases (Phase), in order, each with its own step:

- PROBES: ``ProbeConfig.initial`` probes where a reading would shrink the fit's uncertainty most
  (strategies.model.probes); none by default, the start reading being enough to aim at.
- POSTERIOR: the throw's posterior as particles (strategies.model.posterior, its likelihood widths from the
  sensor noise); each move goes to the reachable catch pose of greatest posterior catch probability, centred
  in the catch region (strategies.model.choose). A failed attempt is itself a reading near the flight.
  It ends when no particle explains the readings (ranges set differently from the simulation's), when
  its attempts run out, or when neither an attempt nor a probe is in reach.
- FIT: attempts aimed at a least-squares fit's flight (strategies.model.fit), a probe when the flight is out
  of reach. It ends after a few poor fits in a row, or when attempts run out.
- SEARCH: a local search around the best reading (strategies.model.search), with a refit's attempt every
  few moves while attempts remain.

It sees only its own moves and their feedback.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from ...config import MOVE_BUDGET, CatchConfig, NoiseConfig
from ...game.arm import Arm
from ...game.feedback import MoveResult
from ...game.profiles import DEFAULT_PROFILE, Profile
from ...robot.bullet import BulletScene
from ..base import Log, Strategy, ThrowCaught
from .aim import Aim, AimConfig, Target
from .choose import Choice, ChoiceConfig, choose_catch
from .fit import FitConfig, TrajectoryFit
from .forward import Reading, ThrowSpace
from .posterior import Posterior, PosteriorConfig
from .probes import ProbeConfig, Probes
from .search import LocalSearch, SearchConfig


@dataclass(frozen=True)
class ModelConfig:
    """The model strategy's settings. ``profile`` must be the simulation's (its ranges are the prior and
    the fit's bounds); ``noise`` the simulation's sensor noise when known (it sets the likelihood's widths)
    and ``catch`` its catch thresholds.

    The phases' bounds: up to ``posterior_attempts`` attempts are chosen on the posterior, while its best
    particle explains the readings to ``posterior_poor_rms`` (sigmas); then the fit takes over. After
    ``poor_fits`` poor fits in a row (see FitConfig.poor_rms), or ``max_attempts`` catch attempts of every
    phase, the local search takes over; every ``refit_every`` of its moves a refit gets a catch attempt
    (while attempts remain). ``max_moves`` bounds the strategy's own loop per throw; the runner's move budget
    (TrackedArm) may end it sooner.
    """

    profile: Profile = DEFAULT_PROFILE   # the simulation's: its throw ranges bound the fit, its errors are the
                                         # forward model
    noise: NoiseConfig = field(default_factory=NoiseConfig)   # the simulation's sensor noise, when known
    catch: CatchConfig = field(default_factory=CatchConfig)
    posterior: PosteriorConfig = field(default_factory=PosteriorConfig)
    choice: ChoiceConfig = field(default_factory=ChoiceConfig)
    posterior_attempts: int = 10
    posterior_poor_rms: float = 3.0
    fit: FitConfig = field(default_factory=FitConfig)
    aim: AimConfig = field(default_factory=AimConfig)
    probes: ProbeConfig = field(default_factory=ProbeConfig)
    search: SearchConfig = field(default_factory=SearchConfig)
    poor_fits: int = 3
    max_attempts: int = 12
    refit_every: int = 5
    max_moves: int = MOVE_BUDGET


class Phase(Enum):
    """Where a throw stands; phases only move forward, in this order."""

    PROBES = "probes"         # the first ProbeConfig.initial probes, before any attempt
    POSTERIOR = "posterior"   # attempts chosen on the particles, while they explain the readings
    FIT = "fit"               # attempts aimed at the least-squares fit's flight, a probe when it is out of reach
    SEARCH = "search"         # the local search around the best reading, a refit's attempt every refit_every moves


@dataclass
class ThrowState:
    """The current throw as the strategy knows it beyond its readings: the arm's joints, the phase and the
    counts that end phases."""

    joints: np.ndarray                # rad, after the last move
    phase: Phase = Phase.PROBES
    moves: int = 0                    # moves asked for, refused ones included
    attempts: int = 0                 # catch attempts, of every phase
    posterior_attempts: int = 0
    poor_fits: int = 0                # poor fits in a row
    scores: list = field(default_factory=list)   # posterior attempts: (move number, own catch score 0-1)


class ModelStrategy(Strategy):
    """Posterior attempts; then fit, aim, refit, with probes where the fit needs them; a local search when fits
    stay poor (see Phase)."""

    name = "model"

    def __init__(self, config: ModelConfig = ModelConfig(), log: Log = print):
        super().__init__(log)
        self.config = config
        self.scene = BulletScene()     # the robot's own model, for collision checks of planned moves
        self.aim = Aim(self.scene, config=config.aim, profile=config.profile)
        space = ThrowSpace(config.profile)
        self.fit = TrajectoryFit(space, config.fit.for_noise(config.noise))
        self.posterior = Posterior(space, config.posterior, config.noise)
        self.probes = Probes(config.probes)
        self.search = LocalSearch(config.search)
        self.fallbacks = 0             # throws on which the local search was taken, over this instance's life
        self.throw: ThrowState | None = None   # the current (or last) throw's; made by _begin
        self._steps = {Phase.PROBES: self._probes_step, Phase.POSTERIOR: self._posterior_step,
                       Phase.FIT: self._fit_step, Phase.SEARCH: self._search_step}

    @property
    def scores(self) -> list:
        """The current (or last) throw's posterior attempts: (move number, own catch score 0-1)."""
        return self.throw.scores if self.throw else []

    def close(self) -> None:
        """Release the strategy's own physics client."""
        self.scene.close()

    def catch(self, arm: Arm) -> None:
        self._begin(arm)
        try:
            for _ in range(self.config.max_moves):
                target, what = self._next_target()
                if target is None:
                    self.log("GIVING UP: nothing reachable left to try")
                    return
                if self._move(arm, target, what).caught:
                    self.log(f"CAUGHT after {self.throw.moves} moves")
                    return
        except ThrowCaught:
            pass

    def _begin(self, arm: Arm) -> None:
        """A new throw: forget the readings, read the start pose and its feedback."""
        self.fit.reset()
        self.posterior.reset()
        self.probes.reset()
        self.throw = ThrowState(joints=np.asarray(arm.joints(), dtype=float))
        start = arm.feedback()
        self._add(Reading.of(arm.tool_pose(), start, self.config.profile))
        self.log(f"START: d={start.distance_error_m:.3f} m a={start.angular_error_deg:.1f} deg")

    def _add(self, reading: Reading) -> None:
        """Record a reading in the fit and, in the posterior phase, the posterior."""
        self.fit.add(reading)
        if self.throw.phase is Phase.POSTERIOR:
            self.posterior.add(reading)

    def _next_target(self) -> tuple:
        """(target, log label) of the next move, or (None, label) when nothing reachable is left: the current
        phase's step, or, when a phase ends without a move, the next phase's."""
        while True:        # each step either answers or moves the phase forward, and the search always answers
            step = self._steps[self.throw.phase]()
            if step is not None:
                return step

    def _enter(self, phase: Phase) -> None:
        """Move on to ``phase``; returns None, as a step that ended its phase does."""
        self.throw.phase = phase

    def _probes_step(self) -> tuple | None:
        """The next of the first probes; once they are taken, the posterior's phase (the fit's if no
        probe is in reach, or the posterior may choose no attempt)."""
        c = self.config
        if self.probes.taken < c.probes.initial:
            self.fit.fit()
            target, what = self._probe()
            if target is not None:
                return target, what
            return self._enter(Phase.FIT)
        return self._enter(Phase.POSTERIOR if c.posterior_attempts > 0 else Phase.FIT)

    def _posterior_step(self) -> tuple | None:
        """The posterior's best catch attempt; with none reachable, the best particle's or the fitted flight's
        cheapest catch pose, then a probe. Ends when no particle explains the readings, or nothing is in reach."""
        c = self.config
        if len(self.posterior.readings) < len(self.fit.readings):    # entering: the readings taken before
            self.posterior.reset()
            for reading in self.fit.readings:
                self.posterior.add(reading)
        if self.posterior.best_rms() > c.posterior_poor_rms:
            return self._enter(Phase.FIT)
        choice = choose_catch(self.posterior, self.aim, self.throw.joints, c.catch, c.choice)
        if choice.target is None:     # the most likely flight's cheapest reachable catch pose
            best = self.posterior.space.throw(self.posterior.thetas()[np.argmax(self.posterior.cloud.loglik)])
            choice = Choice(self.aim.catch_target(best, self.throw.joints), 0.0)
        if choice.target is None:     # the fitted flight's: the fit is exact where the particles are coarse
            choice = Choice(self.aim.catch_target(self.fit.fit().throw, self.throw.joints), 0.0)
        self.log(f"FIT: posterior over {len(self.posterior.readings)} readings, best rms "
                 f"{self.posterior.best_rms():.3g}, catch score {choice.score:.2f}")
        if choice.target is not None:
            t = self.throw
            t.posterior_attempts += 1
            t.scores.append((t.moves + 1, choice.score))
            if t.posterior_attempts >= c.posterior_attempts:
                self._enter(Phase.FIT)          # from the next move on
            return self._attempt(choice.target)
        self.fit.fit()
        target, what = self._probe()
        if target is not None:
            return target, what
        return self._enter(Phase.FIT)

    def _fit_step(self) -> tuple:
        """A catch attempt on a refit, else a probe; the local search after poor fits or the last attempt."""
        c, t = self.config, self.throw
        solution = self._refit()
        if t.poor_fits >= c.poor_fits or t.attempts >= c.max_attempts:
            return self._start_search()
        step = self._fit_attempt(solution)     # a poor fit is still the best estimate there is
        if step is not None:
            return step
        target, what = self._probe()
        return (target, what) if target is not None else self._start_search()

    def _search_step(self) -> tuple:
        """The search's next move; every refit_every of them, a refit's catch attempt first, while attempts
        remain."""
        if self.search.moves % self.config.refit_every == 0:
            solution = self._refit()
            if self.throw.attempts < self.config.max_attempts:
                step = self._fit_attempt(solution)
                if step is not None:
                    return step
        return self.search.next_target(self.aim, self.throw.joints), "SEARCH"

    def _refit(self):
        """Fit the readings; count the poor fits in a row."""
        solution = self.fit.fit()
        self.throw.poor_fits = 0 if solution.rms <= self.config.fit.poor_rms else self.throw.poor_fits + 1
        self.log(f"FIT: rms {solution.rms:.3g} over {len(self.fit.readings)} readings")
        return solution

    def _fit_attempt(self, solution) -> tuple | None:
        """A catch attempt on the fitted flight, or None when none of its catch poses is in reach."""
        target = self.aim.catch_target(solution.throw, self.throw.joints)
        if target is None:
            self.log("FIT: no reachable catch pose on the fitted flight")
            return None
        return self._attempt(target)

    def _attempt(self, target: Target) -> tuple:
        self.throw.attempts += 1
        return target, f"CATCH ATTEMPT {self.throw.attempts} (t={target.t_s:.2f} s)"

    def _probe(self) -> tuple:
        target = self.probes.choose(self.fit, self.aim, self.throw.joints)
        return target, f"PROBE {self.probes.taken}"

    def _start_search(self) -> tuple:
        self._enter(Phase.SEARCH)
        self.fallbacks += 1
        self.search.start(self.fit.readings)
        self.log("FALLBACK: local search around the best reading")
        return self.search.next_target(self.aim, self.throw.joints), "SEARCH"

    def _move(self, arm: Arm, target: Target, what: str) -> MoveResult:
        """Move to a joint target, record the reading, log one line; a refusal leaves the arm where it was."""
        result = arm.move_joints(target.joints)
        self.throw.moves += 1
        f = result.feedback
        note = "" if result.success else f" REFUSED ({result.message})"
        self.log(f"{what}: d={f.distance_error_m:.3f} m a={f.angular_error_deg:.1f} deg{note}")
        if result.success:
            self.throw.joints = np.asarray(arm.joints(), dtype=float)
            if result.caught:          # the throw is over: its reading would inform nothing
                return result
            reading = Reading.of(result.pose, f, self.config.profile)
            self._add(reading)
            if self.throw.phase is Phase.SEARCH:
                self.search.observe(reading)
        return result
