"""When the simulation node publishes: its state topics after changes and at their rates, as a plain schedule.

No rospy here: the node's publisher thread asks the schedule how long to wait and, once awake, what is due
(``PublishRound``); the schedule's clock is injected, so its timing is tested on a fake one
(tests/test_publish_schedule.py), beside ``ThrottledLog``.

The rules, all times monotonic s:
- changes (a move, a new throw) go out at most once every CHANGE_PERIOD_S, always with the latest state; while
  changes keep coming in a run, a round waits for them to pause for CHANGE_QUIET_S, up to CHANGE_MAX_DELAY_S
  past the period's end: a client moving flat out gets the state every 50 ms, one that waits for the topics
  after each move gets them at once;
- the state topics go out whole every ``state_period_s`` and on a new throw; /joint_states every
  ``joint_period_s`` (and after a change if the joints moved).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

# The state topics after changes at most this often (s; 200 Hz, above the UR driver's 125 Hz /joint_states):
# a move's publishes cost about as much as the move, so a client moving 1000 times a second gets the latest
# state each 5 ms rather than every state; a single move still goes out at once.
CHANGE_PERIOD_S = 0.005
CHANGE_QUIET_S = 0.002       # moves in a run: wait for a pause this long ...
CHANGE_MAX_DELAY_S = 0.05    # ... but at most this long past the period's end


@dataclass(frozen=True)
class PublishRound:
    """What is due in one round: ``changes`` (the waiting changes' /feedback, then the changed topics),
    ``state`` (the state topics, whole if ``state_whole``, revealing a new throw if ``reveal``) and
    ``joints`` (/joint_states, whole if ``joints_whole``); ``now_s`` the round's time."""

    now_s: float
    changes: bool
    state: bool
    state_whole: bool
    reveal: bool
    joints: bool
    joints_whole: bool


class PublishSchedule:
    """The publisher thread's timetable; ``changed()`` comes from the threads that change the state."""

    def __init__(self, state_period_s: float, joint_period_s: float, clock: Callable[[], float] = time.monotonic):
        self.state_period_s, self.joint_period_s, self._clock = state_period_s, joint_period_s, clock
        self.next_state_s = self.next_joints_s = clock()
        self.next_change_s = 0.0          # from when the next change may go out
        self.first_change_s = None        # the first change not yet sent
        self.last_change_s = None         # the latest change
        self.dirty = False                # a change seen and not yet sent
        self._published_throw = None

    def changed(self) -> None:
        """A change of the state (call where the state changes, under its lock)."""
        self.last_change_s = self._clock()
        if self.first_change_s is None:
            self.first_change_s = self.last_change_s

    def change_due_s(self) -> float:
        """When waiting changes may go out: at the period's end; for changes still coming in a run at the
        period's end, once they pause for CHANGE_QUIET_S, or CHANGE_MAX_DELAY_S past it at the latest."""
        first, next_change = self.first_change_s, self.next_change_s
        if first is None or first >= next_change or self._clock() < next_change:
            return next_change
        return min(max(self.last_change_s + CHANGE_QUIET_S, next_change), next_change + CHANGE_MAX_DELAY_S)

    def nap(self, other_due_s: float = float("inf")) -> tuple:
        """(seconds to wait, whether a change may end the wait early), with ``other_due_s`` (another
        deadline of the thread, e.g. the next throw). Before the period's end, or with a change waiting,
        changes do not wake the thread (a wake is a thread switch during a move): it sleeps to its deadline."""
        due = min(self.next_state_s, self.next_joints_s, other_due_s,
                  self.change_due_s() if self.dirty else float("inf"))
        now = self._clock()
        if self.dirty or now < self.next_change_s:
            return max((due if self.dirty else min(due, self.next_change_s)) - now, 0.0), False
        return max(due - now, 0.0), True

    def woke(self, change_seen: bool) -> None:
        """After the wait: whether a change was seen (the wake event, which the caller clears)."""
        self.dirty = self.dirty or change_seen

    def round(self, throw_id) -> PublishRound:
        """What is due now, for the state of throw ``throw_id``; the timetable moves on as if it is done."""
        now = self._clock()
        changes = self.dirty and now >= self.change_due_s()
        if changes:
            self.first_change_s, self.dirty, self.next_change_s = None, False, now + CHANGE_PERIOD_S
        tick, new_throw = now >= self.next_state_s, throw_id != self._published_throw
        state = changes or tick
        if state:
            self._published_throw = throw_id
            if tick or new_throw:
                self.next_state_s = now + self.state_period_s
        joints_due = now >= self.next_joints_s
        if joints_due:
            self.next_joints_s = max(self.next_joints_s + self.joint_period_s, now)
        return PublishRound(now, changes, state, tick or new_throw, new_throw and state, changes or joints_due,
                            joints_due)
