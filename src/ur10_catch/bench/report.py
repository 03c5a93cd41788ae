"""docs/benchmarks.md: written by ``python -m ur10_catch.bench --report docs/``, never by hand.

Holds the command, the machine, the summary table, the sweep (its matrix, plot and cells' tables), the
run's moves per second, the ROS comparison when run, the plots (relative PNG links), the recording when it lies in
the report folder, and the JSON schema.
"""

from __future__ import annotations

import os
import platform
from dataclasses import fields
from pathlib import Path

from . import results
from .sweep import matrix
from .table import StrategySummary, markdown_table


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo (or what platform says)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict:
    """CPU, cores, OS, and the versions of Python, numpy, scipy and pybullet."""
    import numpy
    import pybullet
    import scipy
    return {"cpu": cpu_model(), "cores": os.cpu_count(), "os": platform.platform(),
            "python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
            "pybullet": str(pybullet.getAPIVersion())}


def _link(path: Path, folder: Path) -> str:
    return os.path.relpath(Path(path).resolve(), folder.resolve())


def _machine_lines(m: dict) -> list:
    return [f"- CPU: {m['cpu']}, {m['cores']} cores (shared with other work while it ran)",
            f"- OS: {m['os']}",
            f"- Python {m['python']}, numpy {m['numpy']}, scipy {m['scipy']}, pybullet API {m['pybullet']}"]


def _field_table(fields) -> list:
    lines = ["| field | type | meaning |", "|---|---|---|"]
    lines += [f"| `{name}` | {kind} | {meaning} |" for name, kind, meaning in fields]
    return lines


def _noise_words(suite: dict) -> str:
    """", sensor noise 0.005 m / 0.5 deg" for a noisy suite, "" for exact readings."""
    d, a = suite.get("distance_noise_m", 0.0), suite.get("angle_noise_deg", 0.0)
    return f", sensor noise {d:g} m / {a:g} deg" if d or a else ""


def _summaries(dicts: list) -> list:
    """StrategySummary objects back from the JSON's summary dicts."""
    names = [f.name for f in fields(StrategySummary)]
    return [StrategySummary(**{k: s[k] for k in names}) for s in dicts]


def _sweep_lines(doc: dict, folder: Path, images: dict) -> list:
    """The --sweep section: the summary matrix, the plot against noise, then a table per cell."""
    section = doc.get("sweep")
    if not section:
        return []
    cells = section["cells"]
    s = cells[0]["settings"]
    budget = "as each cell says" if "max_moves" in section["axes"] else s["max_moves"]
    out = ["## Sweep: profiles and sensor noise", "",
           f"`--sweep {' '.join(section['words'])}`: {len(cells)} cells, in each every strategy on the same "
           f"{s['throws']} throws (seed {s['seed']}, drawn per profile), from the start joints, move budget "
           f"{budget}. Noise levels are the standard deviations of the zero-mean Gaussian added to every "
           "reading a strategy is told (distance m, angle deg), drawn per throw from the seed and the throw's "
           "index, so every strategy reads the same noise at the same reading; caught is decided on the true "
           "errors. Catch rate and moves per throw (median / p95):", "",
           markdown_table([], matrix(cells, doc["strategies"])), ""]
    if "sweep" in images:
        out += [f"![Catch rate and median moves against noise]({_link(images['sweep'], folder)})", ""]
    for cell in cells:
        t = cell["settings"]
        out += [f"### {t['profile']}, noise {t['distance_noise_m']:g} m / {t['angle_noise_deg']:g} deg, budget "
                f"{t['max_moves']} ({cell['wall_time_s']:.1f} s wall time)", "",
                markdown_table(_summaries(cell["summary"])), ""]
    return out


def _other_suite_lines(doc: dict) -> list:
    """A table per --also-seed or --also-profile suite, the same strategies on other throws."""
    out = []
    for other in doc.get("other_suites", []):
        summaries = _summaries(other["summary"])
        profile = other.get("profile", doc["suite"].get("profile", "exact"))
        out += [f"Again on another suite: {other['throws']} throws drawn with seed {other['seed']}, profile "
                f"`{profile}` ({other['wall_time_s']:.1f} s wall time):", "", markdown_table(summaries), ""]
    return out


def _speed_lines(summaries: list) -> list:
    """Each strategy's moves per second in the run; the simulation's own figures are the tools' (a checkout's)."""
    if not summaries:
        return []
    return ["## Speed of the simulation", "",
            *[f"- {x.strategy}'s moves in the run above: {x.moves_per_s:.0f} moves/s per process "
              "(strategy included)" for x in summaries], "",
            "The simulation's own speed (moves, IK solves, collision checks and feedback per second, the Gymnasium "
            "env's steps) and where a move's time goes are measured apart, not by this run, with a checkout's "
            "tools: `python tools/speed.py moves`, `python tools/speed.py env`, `python tools/speed.py profile` "
            "(tools/README.md).", ""]


def render(doc: dict, summaries: list, folder: Path, images: dict, ros_table: str | None = None,
           recording=None) -> str:
    """The Markdown text of the report."""
    s = doc["suite"]
    out = ["# Benchmarks", "",
           "Generated by the benchmark; do not edit by hand. Regenerate with:", "",
           "```", doc["command"], "```", "",
           f"Run on {doc['created']} on this machine:", "", *_machine_lines(machine()), "",
           "## Catch strategies, side by side", "",
           f"{s['throws']} seeded throws (seed {s['seed']}, profile `{s.get('profile', 'exact')}`: see "
           f"[profiles](course.md#profiles-and-the-errors){_noise_words(s)}), the same throws for every strategy, "
           f"each from the start joints; move budget {s['max_moves']} per throw (a refused move counts). "
           f"In-process (no ROS), {doc['workers']} worker processes, {doc['wall_time_s']:.1f} s wall time in all.", "",
           markdown_table(summaries), "",
           *_other_suite_lines(doc),
           "Wall time per move is the strategy's thinking plus the simulation's planning, path checks and "
           "feedback, in one process; simulated time is what a UR controller would take for the moves.", "",
           *_sweep_lines(doc, folder, images), *_speed_lines(summaries)]
    if ros_table:
        out += ["## The same over ROS", "",
                f"The first {doc['ros']['throws']} throws of the suite through the real nodes (own roscore, "
                "`throw_sim`, the strategy on `RosArm` with persistent service connections), against in-process "
                "runs of the same throws just before and just after (averaged), in paired rounds (the figures: "
                "medians over the rounds, the overhead the median of each round's own difference). A move call "
                "is the arm's move as the strategy sees it (in-process: the simulation's planning, path checks and "
                "feedback; over ROS: the same in the node, plus the service round trip); ROS overhead = move call "
                "ms over ROS minus in-process, the strategy's own thinking left out (target: at most 0.3 ms). The "
                "whole-run ms/move columns include the thinking, which varies from run to run.", "", ros_table, ""]
        for row in (c for c in doc["ros"]["comparison"] if c.get("error")):
            out += [f"{row['strategy']} failed over ROS:", "", "```", row["error"], "```", ""]
    out += ["## Scaling", "",
            "Cost per throw against suite size and worker count, and what a second worker gains: "
            "[scaling.md](scaling.md) (`python tools/scaling.py` in a checkout, which runs the bench six times, "
            "so not part of this run).", ""]
    out += ["## Plots", ""]
    titles = {"moves": "Moves per throw", "errors": "Errors against move number",
              "throw3d": "One throw in 3D: trajectory, tool paths, catch points"}
    for key, path in ((k, p) for k, p in images.items() if k != "sweep"):   # the sweep's is in its section
        out += [f"### {titles.get(key, key)}", "", f"![{titles.get(key, key)}]({_link(path, folder)})", ""]
    if recording is not None:
        r = recording.record
        out += ["### Recording", "",
                f"{r.strategy} on throw {r.index}: {'caught' if r.caught else 'missed'} in {r.moves} moves "
                f"({recording.frames} frames, about {recording.speedup:.0f}x real time).", "",
                f"![Recording]({_link(recording.path, folder)})", ""]
    out += ["## The JSON records (`--json FILE`)", "",
            f"Schema `{results.SCHEMA}`. The document:", "", *_field_table(results.TOP_FIELDS), "",
            "Each record (in `records`, and in `ros.records`, which also carry `from_start`: whether the arm "
            "got back to the start joints before the throw):", "", *_field_table(results.RECORD_FIELDS), ""]
    return "\n".join(out)


def write_report(folder, doc: dict, summaries: list, images: dict, ros_table: str | None = None,
                 recording=None) -> Path:
    """Write ``folder``/benchmarks.md and return its path."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "benchmarks.md"
    path.write_text(render(doc, summaries, folder, images, ros_table, recording))
    return path
