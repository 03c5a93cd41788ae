"""The simulation node's publishing timetable (ros/publish_schedule.py) on a fake clock: a single change goes
out at once, changes in a run are coalesced but never held past CHANGE_MAX_DELAY_S, the rates tick, a new
throw is published whole and revealed, and changes do not wake the thread inside a period."""

from __future__ import annotations

import pytest

from ur10_catch.ros.publish_schedule import CHANGE_MAX_DELAY_S, CHANGE_PERIOD_S, CHANGE_QUIET_S, PublishSchedule

STATE_PERIOD_S, JOINT_PERIOD_S = 0.1, 0.008


class Clock:
    def __init__(self):
        self.now_s = 100.0

    def __call__(self) -> float:
        return self.now_s

    def advance(self, seconds: float) -> None:
        self.now_s += seconds


@pytest.fixture
def clock():
    return Clock()


@pytest.fixture
def schedule(clock):
    made = PublishSchedule(STATE_PERIOD_S, JOINT_PERIOD_S, clock)
    made.round(throw_id=1)           # the start: everything once
    return made


def change(schedule: PublishSchedule) -> None:
    """A change, as the node makes it: noted under the lock, then the wake the thread sees."""
    schedule.changed()
    schedule.woke(True)


def test_the_first_round_publishes_everything_and_reveals_the_throw(clock):
    first = PublishSchedule(STATE_PERIOD_S, JOINT_PERIOD_S, clock).round(throw_id=1)
    assert first.state and first.state_whole and first.reveal and first.joints and first.joints_whole
    assert not first.changes


def test_a_single_change_goes_out_at_once_and_only_what_changed(schedule, clock):
    clock.advance(JOINT_PERIOD_S / 2)                      # no rate due yet
    change(schedule)
    due = schedule.round(throw_id=1)
    assert due.changes and due.state and not due.state_whole and not due.reveal
    assert due.joints and not due.joints_whole


def test_changes_in_a_run_are_coalesced_and_held_at_most_the_max_delay(schedule, clock):
    clock.advance(0.02)
    change(schedule)
    assert schedule.round(1).changes                       # the first goes out; the period starts
    sent_at, rounds = [clock.now_s], 0
    while clock.now_s < sent_at[0] + 0.5:                  # a client moving every 1 ms, without pause
        clock.advance(0.001)
        change(schedule)
        seconds, wakeable = schedule.nap()
        assert not wakeable                                # a change waiting: no wake, a sleep to the deadline
        if schedule.round(1).changes:
            sent_at.append(clock.now_s)
        rounds += 1
    gaps = [b - a for a, b in zip(sent_at, sent_at[1:])]
    assert len(gaps) >= 5 and all(CHANGE_PERIOD_S <= g <= CHANGE_PERIOD_S + CHANGE_MAX_DELAY_S + 1e-9 for g in gaps)


def test_a_run_that_pauses_goes_out_after_the_quiet_time(schedule, clock):
    clock.advance(0.02)
    change(schedule)
    schedule.round(1)
    clock.advance(CHANGE_PERIOD_S / 2)
    change(schedule)                                      # inside the period: waits for its end
    assert not schedule.round(1).changes
    clock.advance(CHANGE_PERIOD_S)
    change(schedule)                                      # still coming at the period's end
    assert not schedule.round(1).changes
    clock.advance(CHANGE_QUIET_S)                         # then a pause
    assert schedule.round(1).changes


def test_the_state_and_joints_tick_at_their_rates_with_no_change(schedule, clock):
    states = joints = 0
    for _ in range(1000):                                  # 1 s in 1 ms steps
        clock.advance(0.001)
        due = schedule.round(throw_id=1)
        states += due.state and due.state_whole
        joints += due.joints and due.joints_whole
        assert not due.changes and not due.reveal
    assert states == pytest.approx(1.0 / STATE_PERIOD_S, abs=1)
    assert joints == pytest.approx(1.0 / JOINT_PERIOD_S, abs=1)


def test_a_new_throw_is_published_whole_and_revealed_once(schedule, clock):
    clock.advance(0.02)
    change(schedule)
    due = schedule.round(throw_id=2)
    assert due.state and due.state_whole and due.reveal
    clock.advance(0.02)
    change(schedule)
    assert not schedule.round(throw_id=2).reveal


def test_outside_a_period_the_thread_waits_to_be_woken_by_a_change(schedule, clock):
    clock.advance(1.0)
    schedule.round(1)
    schedule.round(1)                                      # the joints caught up after the long gap
    clock.advance(0.001)
    seconds, wakeable = schedule.nap(other_due_s=clock.now_s + 0.003)
    assert wakeable and seconds == pytest.approx(0.003)    # the nearest deadline: here another one's
