"""A rosbag of a run turned into the bench's plots: the errors against move number, and a throw in 3D.

``python -m ur10_catch.ros.bag RUN.bag --plots DIR`` reads ``/feedback`` (ur10_catch/Feedback: one message
per change, the first of a throw where it was drawn, each later one a move) and, when the run had
``reveal_throw``, ``/debug/throw``; it groups the readings by throw id into the bench's per-throw records
(ur10_catch.bench.results) and draws them with ur10_catch.bench.plots: DIR/errors_by_move.png, and
DIR/throw_3d.png when a throw was revealed.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import rosbag

from ..bench.plots import PlotOptions, errors_by_move, throw_3d
from ..game.profiles import DEFAULT_PROFILE, profile_named
from ..game.runner import ThrowRecord, trace_row
from ..game.sim_config import SimConfig

FEEDBACK, THROW = "/feedback", "/debug/throw"
NAME = "bag"   # the records' strategy: the bag does not say which controller made the moves


def read_records(path: Path) -> list:
    """One bench record per throw in the bag (index: its order; throw: [x0, y0, z0, vx, vy, vz] or None)."""
    throws, revealed = {}, []          # throw id -> [(t, msg)]; [(t, data)]
    with rosbag.Bag(str(path)) as bag:
        for topic, msg, t in bag.read_messages(topics=[FEEDBACK, THROW]):
            if topic == FEEDBACK:
                throws.setdefault(msg.throw_id, []).append((t.to_sec(), msg))
            else:
                revealed.append((t.to_sec(), list(msg.data)))
    starts = sorted((readings[0][0], throw_id) for throw_id, readings in throws.items())
    records = []
    for index, (start, throw_id) in enumerate(starts):
        end = starts[index + 1][0] if index + 1 < len(starts) else float("inf")
        throw = next((data for t, data in revealed if start <= t < end), None)
        records.append(_record(index, [msg for _, msg in throws[throw_id]], throw))
    return records


def _record(index: int, readings: list, throw) -> ThrowRecord:
    """The bench's record of one throw's readings: the first is the start, every later one a move."""
    moves = readings[1:]
    trace = [trace_row(m.distance_error, m.angular_error, (m.tool_pose.position.x, m.tool_pose.position.y,
                                                          m.tool_pose.position.z)) for m in moves]
    last = readings[-1]
    wall = readings[-1].header.stamp.to_sec() - readings[0].header.stamp.to_sec()
    return ThrowRecord(index=index, strategy=NAME, caught=any(m.caught for m in readings), moves=len(moves),
                       refused=0, sim_time_s=float("nan"), wall_time_s=wall, move_wall_time_s=float("nan"),
                       distance_error_m=last.distance_error, angular_error_deg=last.angular_error, throw=throw,
                       trace=trace)


def write_plots(records: list, folder: Path, profile: str = DEFAULT_PROFILE.name) -> list:
    """The plots of ``records`` (ThrowRecords) into ``folder``; the 3D view of the first revealed throw with
    moves."""
    folder, sim = Path(folder), SimConfig(profile=profile_named(profile))
    moved = [r for r in records if r.moves]
    options = replace(PlotOptions(), error_throws=tuple(r.index for r in moved))
    written = [errors_by_move(moved, [NAME], folder / "errors_by_move.png", sim, options)]
    shown = next((r for r in moved if r.throw is not None), None)
    if shown is not None:
        written.append(throw_3d(moved, [NAME], shown.index, folder / "throw_3d.png", sim, options))
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag", type=Path, help="a bag holding /feedback (and /debug/throw for the 3D view)")
    parser.add_argument("--plots", type=Path, required=True, help="folder for the PNGs")
    parser.add_argument("--profile", default=DEFAULT_PROFILE.name, help="the run's profile (its catch thresholds)")
    args = parser.parse_args(argv)
    records = read_records(args.bag)
    if not any(r.moves for r in records):
        parser.error(f"{args.bag}: no moves on {FEEDBACK}")
    for path in write_plots(records, args.plots, args.profile):
        print(path)
    caught = sum(r.caught for r in records)
    print(f"{len(records)} throws ({caught} caught), {sum(r.moves for r in records)} moves")
    if not any(r.throw is not None for r in records):
        print(f"no {THROW} in the bag (run with reveal_throw:=true): no 3D view")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
