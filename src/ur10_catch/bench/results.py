"""The benchmark's JSON file: its schema (TOP_FIELDS, RECORD_FIELDS; see the package docstring and
docs/benchmarks.md), writing and reading.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

from ..game.runner import ThrowRecord

SCHEMA = "ur10_catch.bench/1"

# (field, JSON type, meaning): the document's top level.
TOP_FIELDS = (
    ("schema", "str", f"{SCHEMA!r}"),
    ("command", "str", "the command line that made the file"),
    ("created", "str", "when, ISO 8601 in UTC"),
    ("suite", "object", "throws, seed, max_moves (per throw), gravity_mps2, profile (exact | coursework), "
                        "distance_noise_m and angle_noise_deg (the sensor noise's standard deviations; 0: exact)"),
    ("workers", "int", "worker processes of the in-process run"),
    ("wall_time_s", "float", "wall time of the whole in-process run (s), suite drawing included"),
    ("strategies", "list[str]", "the strategies, in the table's order"),
    ("summary", "list[object]", "one per strategy: the table's figures (catch_rate, moves_median, moves_p95, "
                                "moves_max, sim_time_median_s, wall_ms_per_move, wall_ms_per_throw_median, "
                                "refused, moves_per_s, ...)"),
    ("records", "list[object]", "one per strategy and throw, sorted by strategy then index (fields below)"),
    ("other_suites", "list[object]", "with --also-seed / --also-profile: per extra suite, seed, throws, "
                                     "profile, wall_time_s, summary and records (as above)"),
    ("sweep", "object or null", "with --sweep: words (as given), axes (the swept names) and cells, one per cell "
                                "in order: swept ({axis: value}), settings (profile, distance_noise_m, "
                                "angle_noise_deg, max_moves, seed, throws), wall_time_s, summary and records "
                                "(as above); the first cell is also the document's suite, summary and records"),
    ("ros", "object or null", "with --ros: throws, records (same fields, plus from_start) and comparison "
                              "(per strategy: in_process_ms_per_move, ros_ms_per_move, ratio, "
                              "move_call_ms_in_process, move_call_ms_over_ros, overhead_ms_per_move: medians over "
                              "the paired ROS and in-process rounds, the overhead that of the rounds' own "
                              "differences; same_outcome: the worst round's; rounds: --ros-rounds)"),
)

# (field, JSON type, meaning): one per-throw record.
RECORD_FIELDS = (
    ("index", "int", "the throw's position in the suite (0-based); every strategy sees the same throw at an index"),
    ("strategy", "str", "the strategy's name"),
    ("caught", "bool", "caught within the move budget (distance < 0.05 m and angle < 5 deg at once)"),
    ("moves", "int", "moves asked for, refused ones included"),
    ("refused", "int", "moves the simulation refused (collision, unreachable, joint limits); the arm stayed"),
    ("sim_time_s", "float", "simulated time of the moves (s), as a UR controller would take them"),
    ("wall_time_s", "float", "wall-clock time of the throw (s): the strategy's thinking and the simulation"),
    ("move_wall_time_s", "float", "of wall_time_s, the time inside the arm's move calls (s): the simulation's "
                                  "work, and over ROS the round trips"),
    ("distance_error_m", "float", "distance error after the last move (m)"),
    ("angular_error_deg", "float", "angular error after the last move (deg)"),
    ("throw", "list[6]", "the throw, revealed after the fact: [x0, y0, z0] m and [vx, vy, vz] m/s, base"),
    ("trace", "list[moves][5]", "after each move: [distance error m, angular error deg, tool0 x, y, z m]"),
    ("protective_stops", "int", "with --robot real: 1 when a protective stop (a contact on a move's path) ended "
                                "the throw, else 0"),
)
RECORD_KEYS = tuple(name for name, _, _ in RECORD_FIELDS)


@dataclass
class RosThrowRecord(ThrowRecord):
    """A throw's record over ROS (``ros.records``): also whether the arm got back to the start joints
    before the throw."""

    from_start: bool = True


def record_dict(record: ThrowRecord) -> dict:
    """A ThrowRecord as a JSON-ready dict: RECORD_KEYS, then a subclass's own fields (a RosThrowRecord's
    from_start), numbers as plain Python types."""
    d = record.as_dict()
    return {k: _plain(d[k]) for k in (*RECORD_KEYS, *(k for k in d if k not in RECORD_KEYS))}


def read_records(dicts: list, kind: type = ThrowRecord) -> list:
    """The records of a document's ``records`` list as ``kind`` (ThrowRecord, or RosThrowRecord for
    ``ros.records``): every field, no other key."""
    return [kind.from_dict(d) for d in dicts]


def _plain(value):
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    return value


def other_suite(options, wall_time_s: float, records: list, summaries: list) -> dict:
    """An --also-seed or --also-profile suite's section of the document."""
    return {"seed": options.seed, "throws": options.throws, "profile": options.sim.profile.name,
            "wall_time_s": wall_time_s,
            "summary": [s.as_dict() for s in summaries], "records": [record_dict(r) for r in records]}


def document(command: str, options, workers: int, wall_time_s: float, records: list, summaries: list,
             ros: dict | None = None, other_suites: list = (), sweep: dict | None = None) -> dict:
    """The whole JSON document of one run."""
    return {
        "schema": SCHEMA,
        "command": command,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "suite": {"throws": options.throws, "seed": options.seed, "max_moves": options.max_moves,
                  "gravity_mps2": options.sim.throw.gravity_mps2, "profile": options.sim.profile.name,
                  "distance_noise_m": options.sim.noise.distance_m, "angle_noise_deg": options.sim.noise.angle_deg},
        "workers": workers,
        "wall_time_s": wall_time_s,
        "strategies": list(options.strategies),
        "summary": [s.as_dict() for s in summaries],
        "records": [record_dict(r) for r in records],
        "other_suites": list(other_suites),
        "sweep": sweep,
        "ros": ros,
    }


def write(path, doc: dict) -> Path:
    """Write the document as compact JSON (the traces make it large), parent folders made as needed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc) + "\n")
    return path


def read(path) -> dict:
    """Read a document written by ``write``; refuses another schema."""
    doc = json.loads(Path(path).read_text())
    if doc.get("schema") != SCHEMA:
        raise ValueError(f"{path}: not a {SCHEMA} file (schema {doc.get('schema')!r})")
    return doc


def pick_throw(records: list) -> int:
    """The first suite index that every strategy in ``records`` (ThrowRecords) caught; else the first index."""
    caught, indices = {}, sorted({r.index for r in records})
    for r in records:
        caught.setdefault(r.index, []).append(bool(r.caught))
    return next((i for i in indices if all(caught[i])), indices[0])


def throw_of(records: list, index: int) -> list:
    """The [x0, y0, z0, vx, vy, vz] of suite throw ``index``, from the records (ThrowRecords)."""
    return next(r.throw for r in records if r.index == index)
