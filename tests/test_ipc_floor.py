"""The out-of-process floor: the World in a forked child over a pipe plays the same throws as in-process."""

from __future__ import annotations

from measure.ipc_floor import Child, IpcOptions, ms_per_move, run_records

from ur10_catch.bench.suite import make_suite
from ur10_catch.game.sim_config import SimConfig


def test_the_world_in_a_child_gives_the_in_process_records():
    options, sim = IpcOptions(throws=2, max_moves=60), SimConfig()
    suite = make_suite(options.throws, options.seed, sim)
    local = run_records(options, sim, suite)
    with Child(sim, suite, options.seed) as conn:
        piped = run_records(options, sim, suite, conn)
    assert [(r.caught, r.moves, r.refused, r.trace) for r in piped] == \
        [(r.caught, r.moves, r.refused, r.trace) for r in local]
    assert sum(r.moves for r in local) > 0 and ms_per_move(piped) > 0
