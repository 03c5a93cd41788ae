"""The coursework strategy over the real in-process simulation: Table 1, the rotation rule, homes, budget."""

import re

import numpy as np
import pytest

from ur10_catch.config import CatchConfig
from ur10_catch.game.arm import InProcessArm
from ur10_catch.game.profiles import EXACT
from ur10_catch.game.runner import run_throw, run_throws, summary_line
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.game.world import World
from ur10_catch.strategies import make_strategy
from ur10_catch.strategies.greedy import HOME_3, HOMES, TABLE_1, GreedyConfig, GreedyStrategy


class RecordingGreedy(GreedyStrategy):
    """The real strategy, noting each relative move: (kind, axis, amount, error before, result)."""

    def __init__(self, log, **options):
        super().__init__(GreedyConfig(**options), log=log)
        self.calls = []

    def _translate(self, arm, axis, distance):
        before = arm.errors()[0]
        self.calls.append(["move", axis, distance, before, None])
        self.calls[-1][4] = result = super()._translate(arm, axis, distance)
        return result

    def _rotate(self, arm, dimension, angle):
        before = arm.errors()[1]
        self.calls.append(["rotate", dimension, angle, before, None])
        self.calls[-1][4] = result = super()._rotate(arm, dimension, angle)
        return result


def greedy_run(seed, throw_index=0, max_moves=300, **options):
    """One greedy throw on the seed's throw number ``throw_index``: (record, strategy calls, log lines)."""
    world = World(SimConfig(profile=EXACT, seed=seed))
    for _ in range(throw_index):
        world.new_throw()
    lines = []
    strategy = RecordingGreedy(lines.append, **options)
    record = run_throw(strategy, InProcessArm(world), max_moves)
    return record, [c for c in strategy.calls if c[4] is not None], lines


@pytest.fixture(scope="module")
def caught_runs():
    """Greedy runs on the first throws of seed 13 (all caught with the default homes)."""
    return [greedy_run(13, i) for i in range(3)]


def pairs(calls, kind):
    """Group relative moves of ``kind`` into (forward call, back call or None)."""
    out, i = [], 0
    chosen = [c for c in calls if c[0] == kind]
    while i < len(chosen):
        forward = chosen[i]
        back = chosen[i + 1] if i + 1 < len(chosen) and chosen[i + 1][2] < 0 and forward[2] > 0 else None
        out.append((forward, back))
        i += 2 if back else 1
    return out


def test_seeded_throws_are_caught_and_logged_like_the_report(caught_runs):
    for record, _, lines in caught_runs:
        assert record.caught and record.moves <= 300
        assert lines[-1] == "THE BALL HAS BEEN CAUGHT"
        assert "##### --- Distance Threshold Reached! --- #####" in lines
        for line in lines:
            assert re.fullmatch(r"MOVE:\tAxis: [xyz]\tDistance: -?0\.\d+|Distance Error:\t\S+|"
                                r"MOVE:\tDimension: (roll|pitch|yaw)\tDeviation: -?0\.\d+|Rotational Error:\t\S+|"
                                r"REFUSED: .+|##### --- Distance Threshold Reached! --- #####|"
                                r"THE BALL HAS BEEN CAUGHT", line), line


def test_translations_follow_table_1(caught_runs):
    tiers = {forward: (threshold, back) for threshold, forward, back in TABLE_1}
    for _, calls, _ in caught_runs:
        for forward, back in pairs(calls, "move"):
            assert forward[2] in tiers, f"forward step {forward[2]} is not in Table 1"
            threshold, back_step = tiers[forward[2]]
            grew = not forward[4].success or forward[4].feedback.distance_error_m > forward[3]
            assert (back is not None) == grew, "a step back is taken exactly when the error grew"
            if back is not None:
                assert back[1] == forward[1] and back[2] == back_step


def distance_phases(calls):
    """The forward translation steps of each distance phase (phases are separated by rotations)."""
    phases, current = [], []
    for call in calls:
        if call[0] == "rotate":
            if current:
                phases.append(current)
            current = []
        else:
            current.append(call)
    if current:
        phases.append(current)
    return [[f for f, _ in pairs(phase, "move")] for phase in phases]


def test_each_round_steps_x_y_z_in_the_tier_its_starting_error_calls_for(caught_runs):
    threshold = {f: t for t, f, _ in TABLE_1}
    for _, calls, _ in caught_runs:
        for forwards in distance_phases(calls):
            assert [f[1] for f in forwards][:3] == ["x", "y", "z"][:len(forwards)]
            rounds = [forwards[i:i + 3] for i in range(0, len(forwards), 3)]
            first_error, first_step = rounds[0][0][3], rounds[0][0][2]
            expected = next(f for t, f, _ in TABLE_1 if first_error > t)
            assert first_step == expected, "the phase starts in the coarsest tier above the error"
            for previous, current in zip(rounds, rounds[1:]):
                error, step, before = current[0][3], current[0][2], previous[0][2]
                assert step <= before, "tiers run coarse to fine within a phase"
                assert error > threshold[step], "a tier's round starts only above its threshold"
                if step < before:
                    assert error <= threshold[before], "a coarser tier ends only below its threshold"


def test_rotation_rule(caught_runs):
    for _, calls, _ in caught_runs:
        rotations = pairs(calls, "rotate")
        assert rotations, "each seeded throw needs a rotation phase"
        assert [f[1] for f, _ in rotations][:3] == ["roll", "pitch", "yaw"][:len(rotations)]
        for forward, back in rotations:
            assert forward[2] == 0.1
            grew = not forward[4].success or forward[4].feedback.angular_error_deg > forward[3]
            assert (back is not None) == grew
            if back is not None:
                assert back[2] == -0.2 and back[1] == forward[1]
        for previous, current in zip(calls, calls[1:]):
            if current[0] == "rotate":  # rotations keep tool0 where it was
                np.testing.assert_allclose(current[4].pose.position, previous[4].pose.position, atol=1e-6)


@pytest.mark.parametrize("selection, homes", [("all", HOMES), ("fixed", (HOMES[HOME_3],))])
def test_home_selection_visits_the_homes_then_keeps_the_best(selection, homes):
    world = World(SimConfig(profile=EXACT, seed=13))
    visited = []
    arm = InProcessArm(world)
    original = arm.move_j_pose

    def noting(pose, speed_scale=0.0):
        result = original(pose, speed_scale)
        visited.append((pose, result))
        return result

    arm.move_j_pose = noting
    strategy = make_strategy("greedy", profile=EXACT, log=lambda line: None, home_selection=selection)
    strategy.go_home(arm)
    for (pose, _), home in zip(visited, homes):
        np.testing.assert_allclose(pose.position, home.position)
    errors = [r.feedback.distance_error_m for _, r in visited[:len(homes)]]
    best = homes[int(np.argmin(errors))]
    np.testing.assert_allclose(world.pose.position, best.position, atol=1e-6)
    assert len(visited) == len(homes) + (0 if int(np.argmin(errors)) == len(homes) - 1 else 1)


def test_a_tiny_budget_ends_the_throw_as_a_miss():
    record, calls, lines = greedy_run(13, max_moves=7)
    assert not record.caught
    assert record.moves == 7
    assert "THE BALL HAS BEEN CAUGHT" not in lines


def test_runner_asks_for_a_new_throw_after_a_miss_and_goes_on():
    world = World(SimConfig(profile=EXACT, seed=13))
    records = run_throws(make_strategy("greedy", profile=EXACT, log=lambda line: None), InProcessArm(world), throws=2,
                         max_moves=5, log=lambda line: None)
    assert [r.moves for r in records] == [5, 5] and not any(r.caught for r in records)
    assert world.throws == 3  # the first throw, then one new throw after each miss
    assert summary_line(records).startswith("caught 0/2 throws; moves per throw median 5, max 5;")


def test_a_refused_move_counts_and_is_treated_as_the_error_grew():
    for throw_index in range(12):
        record, calls, lines = greedy_run(3, throw_index, max_moves=120)
        refused = [i for i, c in enumerate(calls) if c[0] == "move" and not c[4].success and c[2] > 0]
        if refused:
            break
    else:
        pytest.fail("no refused forward step in the first 12 throws of seed 3")
    i = refused[0]
    forward, back = calls[i], calls[i + 1]
    assert back[1] == forward[1] and back[2] == dict((f, b) for _, f, b in TABLE_1)[forward[2]]
    assert record.refused >= 1 and any(line.startswith("REFUSED: ") for line in lines)
    assert not any(line.startswith("REFUSED: refused") for line in lines)  # one prefix, not two


def test_invalid_home_selection_is_refused_clearly():
    with pytest.raises(ValueError, match="home_selection"):
        GreedyConfig(home_selection="best")


def test_tighter_simulation_thresholds_are_worked_to_and_never_hang():
    """With the simulation's thresholds at 0.03 m / 3 deg the loops run down to those (given them), and
    without them the strategy ends the throw instead of looping forever once its own are met."""
    tight = CatchConfig(distance_threshold_m=0.03, angle_threshold_deg=3.0)
    world = World(SimConfig(profile=EXACT, seed=7, catch=tight))
    told = make_strategy("greedy", profile=EXACT, log=lambda line: None, distance_threshold_m=0.03,
                         rotation_threshold_deg=3.0)
    record = run_throw(told, InProcessArm(world), max_moves=300)
    assert record.caught or record.moves == 300
    lines = []
    untold = make_strategy("greedy", profile=EXACT, log=lines.append)
    tiny = CatchConfig(distance_threshold_m=0.001, angle_threshold_deg=0.01)
    world = World(SimConfig(profile=EXACT, seed=7, catch=tiny))
    record = run_throw(untold, InProcessArm(world), max_moves=300)
    assert not record.caught
    assert record.moves < 300 and lines[-1].startswith("STUCK")
