"""URScript programs on a World: the target binding, and a runner that plays programs one at a time.

The ROS node only hands program text to ``ProgramRunner.submit`` and forwards ``report`` to rosout.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..game.feedback import MoveResult
from ..game.robot_state import RobotState
from ..game.world import World
from ..robot.motion import MoveTiming
from ..robot.transforms import Pose
from . import urscript
from .urscript import Program, ScriptRejected, compile_program

_log = logging.getLogger("ur10_catch.course.urscript")
_LEVELS = {"info": logging.INFO, "warn": logging.WARNING, "error": logging.ERROR, "fatal": logging.CRITICAL}


def log_report(level: str, text: str) -> None:
    """The default ``report``: Python logging (level "info", "warn", "error" or "fatal")."""
    _log.log(_LEVELS.get(level, logging.INFO), text)


class WorldScriptTarget:
    """The URScript target (``urscript.ScriptTarget``) on a World: the same checked, timed, counted moves
    as the services. Poses are tool0 in the base frame (the TCP is tool0)."""

    def __init__(self, world: World, lock=None, wall_sleep: Callable[[float], object] | None = None,
                 serve: Callable[[Callable[[], MoveResult]], MoveResult] | None = None,
                 log: Callable[[str], None] | None = None):
        """``lock``: held around every read of the world and every sleep (share the node's; default a
        private one). ``serve(move)``: runs a move (a no-argument callable) and returns its result -- pass
        the node's own service path (its lock, state publishing, catch bookkeeping) so a URScript move is
        served exactly like a service call; None: the move runs under ``lock``.
        ``wall_sleep(seconds)``: wall-clock wait after each sleep and each move (its simulated duration,
        unless the world animates moves itself), outside the lock; it should return early when the program
        is cancelled (``ProgramRunner.wall_sleep`` does). None: no wall-clock waiting.
        ``log(text)``: where textmsg and notes go (default: Python logging)."""
        self.world = world
        self.lock = lock if lock is not None else threading.Lock()
        self.wall_sleep = wall_sleep
        self._serve = serve or self._locked
        self._log = log or _log.info

    def joints(self) -> np.ndarray:
        with self.lock:
            return self.world.joints.copy()

    def tcp_pose(self) -> Pose:
        with self.lock:
            return self.world.pose

    def movej(self, q, timing: MoveTiming) -> MoveResult:
        return self._move(lambda: self.world.move_joints(q, timing=timing))

    def movej_pose(self, pose: Pose, timing: MoveTiming) -> MoveResult:
        return self._move(lambda: self.world.move_j_pose(pose, timing=timing))

    def movel(self, pose: Pose, timing: MoveTiming) -> MoveResult:
        return self._move(lambda: self.world.move_l(pose, timing=timing))

    def sleep(self, seconds: float) -> None:
        """Advance the simulated clock by ``seconds`` at once, then wait them on the wall clock if asked."""
        with self.lock:
            self.world.advance(seconds)
        self._wait(seconds)

    def log(self, text: str) -> None:
        self._log(text)

    def _locked(self, move: Callable[[], MoveResult]) -> MoveResult:
        with self.lock:
            return move()

    def _move(self, move: Callable[[], MoveResult]) -> MoveResult:
        result = self._serve(move)
        if result.success and not self.world.animate:     # an animating world has played the move already
            self._wait(result.duration_s)
        return result

    def _wait(self, seconds: float) -> None:
        if self.wall_sleep is not None and seconds > 0.0:
            self.wall_sleep(seconds)


@dataclass
class _Run:
    """One submitted program: its cancel event, its play/pause gate (set: playing) and its thread."""

    program: Program
    cancel: threading.Event = field(default_factory=threading.Event)
    playing: threading.Event = field(default_factory=lambda: _set(threading.Event()))
    thread: threading.Thread | None = None


def _set(event: threading.Event) -> threading.Event:
    event.set()
    return event


def script_name(program: Program) -> str:
    """The name the controller shows for a sent program (the dashboard's programState): its def's."""
    return program.name or "<unnamed>"


class ProgramRunner:
    """Runs URScript programs on a background thread, one at a time, the way the UR controller does.

    ``submit(text)`` checks the program whole at once. A valid program cancels the running one (between
    statements, or during a wall-clock wait) and starts when it has ended; while it runs it holds the
    controller's primary slot (``RobotState.start_script``: the External Control program is no longer
    running). A secondary program (``sec``) runs at once beside it and replaces nothing. ``pause()`` holds
    the running program before its next statement until ``resume()``. A rejected program is reported
    and changes nothing: the running program goes on (a typo is not a stop command). Everything is
    reported through ``report(level, text)``, level "info", "warn" (a program stopped: refused move,
    runtime error) or "error" (a rejection), from the submitting thread or the program's thread. An error
    out of the interpreter itself is a bug of ours, not the program's: it goes to ``on_crash(error)`` (a
    node shuts down on it), or without one is reported at "fatal". Thread-safe; ``close()`` cancels the
    running program and ends the runner.
    """

    def __init__(self, target, report: Callable[[str, str], None] = log_report,
                 on_crash: Callable[[BaseException], None] | None = None, robot: RobotState | None = None):
        """``target``: a ``urscript.ScriptTarget`` (e.g. a WorldScriptTarget); ``report``, ``on_crash`` as above;
        ``robot``: the controller state the programs' start and end are shown in (changed under the target's
        lock), None: shown nowhere."""
        self.target = target
        self.robot = robot
        self._report = report
        self._on_crash = on_crash
        self._lock = threading.Lock()
        self._current: _Run | None = None
        self._closed = False
        self._local = threading.local()   # the cancel event of the program running on this thread

    @classmethod
    def for_world(cls, world: World, lock=None, real_time: bool = False,
                  report: Callable[[str, str], None] = log_report,
                  serve: Callable[[Callable[[], MoveResult]], MoveResult] | None = None,
                  on_crash: Callable[[BaseException], None] | None = None) -> ProgramRunner:
        """A runner on a WorldScriptTarget (``lock`` and ``serve`` as there); ``real_time``: moves and
        sleeps also take their time on the wall clock (cut short by a cancel); textmsg goes to ``report``
        at "info"; ``on_crash`` as in the class."""
        runner = cls(None, report, on_crash, world.robot)
        runner.target = WorldScriptTarget(world, lock, runner.wall_sleep if real_time else None, serve,
                                          lambda text: report("info", text))
        return runner

    def submit(self, text: str) -> bool:
        """Check ``text`` and, if valid, replace the running program with it; False (reported) if rejected."""
        try:
            program = compile_program(text)
        except ScriptRejected as rejection:
            self._report("error", f"URScript program rejected: {rejection}")
            return False
        with self._lock:
            if self._closed:
                self._report("warn", "URScript program ignored: the runner is closed")
                return False
            if program.secondary:
                self._run_secondary(program)
                return True
            previous, run = self._current, _Run(program)
            if previous is not None:
                previous.cancel.set()
            run.thread = threading.Thread(target=self._play, args=(run, previous), name="urscript", daemon=True)
            self._current = run
            run.thread.start()
        return True

    def cancel(self) -> None:
        """Stop the running program, if any, at its next statement or wait (like the pendant's stop)."""
        with self._lock:
            if self._current is not None:
                self._current.cancel.set()
                self._current.playing.set()

    def pause(self) -> None:
        """Hold the running program before its next statement (a move under way ends first)."""
        with self._lock:
            if self._current is not None:
                self._current.playing.clear()

    def resume(self) -> None:
        """Let a paused program go on."""
        with self._lock:
            if self._current is not None:
                self._current.playing.set()

    def _run_secondary(self, program: Program) -> None:
        """A sec program on a thread of its own, beside the primary one (it neither moves nor sleeps)."""
        def play():
            self._report("info", f"URScript secondary program {program.label} started")
            self._outcome(program, lambda: urscript.run(program, self.target), "secondary program")
        threading.Thread(target=play, name="urscript-sec", daemon=True).start()

    @property
    def busy(self) -> bool:
        """Whether a program is running or waiting to start."""
        with self._lock:
            current = self._current
        return current is not None and current.thread.is_alive()

    def wait(self, timeout_s: float | None = None) -> bool:
        """Wait until no program runs (at most ``timeout_s``); True if idle."""
        with self._lock:
            current = self._current
        if current is not None:
            current.thread.join(timeout_s)
        return not self.busy

    def wall_sleep(self, seconds: float) -> bool:
        """Wait ``seconds`` on the wall clock, returning early (True) if the calling program is cancelled."""
        cancel = getattr(self._local, "cancel", None) or threading.Event()
        return cancel.wait(seconds)

    def close(self, timeout_s: float = 5.0) -> None:
        """Cancel the running program and refuse new ones; waits up to ``timeout_s`` for it to end."""
        with self._lock:
            self._closed = True
        self.cancel()
        self.wait(timeout_s)

    def _play(self, run: _Run, previous: _Run | None) -> None:
        if previous is not None:
            previous.thread.join()
        if run.cancel.is_set():
            self._report("info", f"URScript program {run.program.label} replaced before it started")
            return
        self._local.cancel = run.cancel
        name = script_name(run.program)
        self._show(lambda robot: robot.start_script(name))
        self._report("info", f"URScript program {run.program.label} started")
        try:
            self._outcome(run.program, lambda: urscript.run(run.program, self.target, run.cancel, run.playing),
                          "program")
        finally:
            self._show(lambda robot: robot.end_script(name))

    def _outcome(self, program: Program, play: Callable, what: str) -> None:
        """Run ``play`` and report how it ended; an error out of the interpreter goes to on_crash."""
        try:
            outcome = play()
        except Exception as error:   # noqa: BLE001 - a bug of ours, never lost on a daemon thread
            if self._on_crash is None:
                self._report("fatal", f"URScript {what} {program.label} failed: {error!r}")
            else:
                self._on_crash(error)
            return
        self._report("warn" if outcome.status == "stopped" else "info", f"URScript {outcome.message}")

    def _show(self, change: Callable[[RobotState], None]) -> None:
        """Apply ``change`` to the controller state, under the target's lock (the services read it there)."""
        if self.robot is not None:
            with self.target.lock:
                change(self.robot)
