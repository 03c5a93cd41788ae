"""Strategy "model": infer the hidden parabola from the readings, then put the hand on it.

Each reading (a tool pose and the distance m and angle deg measured there, the start pose's included)
constrains the throw's unknowns. The strategy keeps the throw's posterior as particles (strategies.model.posterior,
its likelihood widths from the sensor noise) and moves to the reachable catch pose of greatest posterior
catch probability, centred in the catch region (strategies.model.choose): from the start reading alone, and
after every failed attempt, which is itself a reading near the flight. When no particle explains the
readings (ranges set differently from the simulation's), or attempts run out, it falls back to a
least-squares fit (strategies.model.fit), probes where a reading would shrink its uncertainty most
(strategies.model.probes), and a local search around the best reading (strategies.model.search). It sees only its
own moves and their feedback.
"""

from __future__ import annotations

from dataclasses import dataclass, field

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

    Up to ``posterior_attempts`` attempts are chosen on the posterior, while its best particle explains
    the readings to ``posterior_poor_rms`` (sigmas); then the fit takes over. After ``poor_fits`` poor fits
    in a row (see FitConfig.poor_rms), or ``max_attempts`` catch attempts, the local search takes over;
    every ``refit_every`` of its moves a refit gets a catch attempt (while attempts remain). ``max_moves``
    bounds the strategy's own loop per throw; the runner's move budget (TrackedArm) may end it sooner.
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


class ModelStrategy(Strategy):
    """Fit, aim, refit; probes where the fit needs them; a local search when fits stay poor."""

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
        self.scores: list = []         # the current throw's posterior attempts (see _begin)
        self._joints = np.zeros(6)     # the arm's joints (rad), read from the arm at each throw's start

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
                    self.log(f"CAUGHT after {self._moves} moves")
                    return
        except ThrowCaught:
            pass

    def _begin(self, arm: Arm) -> None:
        """A new throw: forget the readings, read the start pose and its feedback."""
        self.fit.reset()
        self.posterior.reset()
        self.probes.reset()
        self._pose = arm.tool_pose()
        self._joints = np.asarray(arm.joints(), dtype=float)
        self._moves = self._attempts = self._poor = self._posterior_attempts = 0
        self.scores = []               # this throw's posterior attempts: (move number, own catch score 0-1)
        self._searching = False
        start = arm.feedback()
        self._add(Reading.of(self._pose, start, self.config.profile))
        self.log(f"START: d={start.distance_error_m:.3f} m a={start.angular_error_deg:.1f} deg")

    def _add(self, reading: Reading) -> None:
        """Record a reading in the fit and, while it leads, the posterior."""
        self.fit.add(reading)
        if self._on_posterior():
            self.posterior.add(reading)

    def _on_posterior(self) -> bool:
        """Whether the posterior still chooses the attempts (the probes asked for first come before it)."""
        c = self.config
        return (self._posterior_attempts < c.posterior_attempts and not self._searching
                and self.probes.taken >= c.probes.initial and self.posterior.best_rms() <= c.posterior_poor_rms)

    def _next_target(self) -> tuple:
        """(target, log label) of the next move, or (None, '') when nothing reachable is left."""
        c = self.config
        if self._on_posterior() and self.probes.taken >= c.probes.initial:
            if len(self.posterior.readings) < len(self.fit.readings):
                self.posterior.reset()
                for reading in self.fit.readings:
                    self.posterior.add(reading)
            if self.posterior.best_rms() <= c.posterior_poor_rms:
                target, what = self._posterior_target()
                if target is not None:
                    return target, what
            self._posterior_attempts = c.posterior_attempts     # the fit takes over
        if self.probes.taken < c.probes.initial and not self._searching:
            self.fit.fit()
            target, what = self._probe()
            if target is not None:
                return target, what
        if self._searching and self.search.moves % c.refit_every:
            return self.search.next_target(self.aim, self._joints), "SEARCH"
        solution = self.fit.fit()
        good = solution.rms <= c.fit.poor_rms
        self._poor = 0 if good else self._poor + 1
        self.log(f"FIT: rms {solution.rms:.3g} over {len(self.fit.readings)} readings")
        if not self._searching and (self._poor >= c.poor_fits or self._attempts >= c.max_attempts):
            return self._start_search()
        if self._attempts < c.max_attempts:      # a poor fit is still the best estimate there is
            target = self.aim.catch_target(solution.throw, self._joints)
            if target is not None:
                self._attempts += 1
                return target, f"CATCH ATTEMPT {self._attempts} (t={target.t_s:.2f} s)"
            self.log("FIT: no reachable catch pose on the fitted flight")
        if self._searching:
            return self.search.next_target(self.aim, self._joints), "SEARCH"
        target, what = self._probe()
        return (target, what) if target is not None else self._start_search()

    def _posterior_target(self) -> tuple:
        """The posterior's best catch attempt; with none reachable, the best particle's or the fit's flight's
        cheapest catch pose, then a probe."""
        c = self.config
        choice = choose_catch(self.posterior, self.aim, self._joints, c.catch, c.choice)
        if choice.target is None:     # the most likely flight's cheapest reachable catch pose
            best = self.posterior.space.throw(self.posterior.thetas()[np.argmax(self.posterior.cloud.loglik)])
            choice = Choice(self.aim.catch_target(best, self._joints), 0.0)
        if choice.target is None:     # the fitted flight's: the fit is exact where the particles are coarse
            choice = Choice(self.aim.catch_target(self.fit.fit().throw, self._joints), 0.0)
        self.log(f"FIT: posterior over {len(self.posterior.readings)} readings, best rms "
                 f"{self.posterior.best_rms():.3g}, catch score {choice.score:.2f}")
        if choice.target is not None:
            self._posterior_attempts += 1
            self.scores.append((self._moves + 1, choice.score))
            self._attempts += 1
            return choice.target, f"CATCH ATTEMPT {self._attempts} (t={choice.target.t_s:.2f} s)"
        self.fit.fit()
        return self._probe()

    def _probe(self) -> tuple:
        target = self.probes.choose(self.fit, self.aim, self._joints)
        return target, f"PROBE {self.probes.taken}"

    def _start_search(self) -> tuple:
        self._searching = True
        self.fallbacks += 1
        self.search.start(self.fit.readings)
        self.log("FALLBACK: local search around the best reading")
        return self.search.next_target(self.aim, self._joints), "SEARCH"

    def _move(self, arm: Arm, target: Target, what: str) -> MoveResult:
        """Move to a joint target, record the reading, log one line; a refusal leaves the arm where it was."""
        result = arm.move_joints(target.joints)
        self._moves += 1
        f = result.feedback
        note = "" if result.success else f" REFUSED ({result.message})"
        self.log(f"{what}: d={f.distance_error_m:.3f} m a={f.angular_error_deg:.1f} deg{note}")
        if result.success:
            self._pose = result.pose
            self._joints = np.asarray(arm.joints(), dtype=float)
            if result.caught:          # the throw is over: its reading would inform nothing
                return result
            reading = Reading.of(result.pose, f, self.config.profile)
            self._add(reading)
            if self._searching:
                self.search.observe(reading)
        return result
