"""Sweeps: every strategy over the same suite in each cell of a grid of settings.

Grammar of ``--sweep`` (one or more AXIS=VALUES words; the cells are their cartesian product, the first
word outermost)::

    AXIS=V1,V2,...              one axis: profile (exact | coursework), distance_noise (m, >= 0),
                                angle_noise (deg, >= 0), max_moves (int >= 1)
    AXIS1:AXIS2=A1:B1,A2:B2     paired axes: levels that go together, one value per axis in each level
    noise=D1:A1,D2:A2           short for distance_noise:angle_noise=D1:A1,D2:A2

An axis not swept keeps its flag's value (--profile, --distance-noise, --angle-noise, --max-moves). Each
cell runs every strategy on the suite of the run's seed, drawn once per profile (in the workers, by
``run_seeded``), through ``run_suite``.
"""

from __future__ import annotations

import dataclasses
import itertools
import time
from dataclasses import dataclass, field

from ..config import NoiseConfig, standard_deviation
from ..exceptions import ConfigError
from ..game.profiles import PROFILES, profile_named
from .options import BenchOptions
from .results import record_dict
from .table import summarise, text_table
from .worker import run_seeded, run_suite

ALIASES = {"noise": ("distance_noise", "angle_noise")}


class SweepError(ValueError):
    """A bad --sweep word: one line saying which and why."""


def _profile(text: str) -> str:
    if text not in PROFILES:
        raise ValueError(f"not a profile (choose {', '.join(sorted(PROFILES))})")
    return text


def _deviation(text: str) -> float:
    try:
        return standard_deviation(float(text), "a noise level")
    except ConfigError as error:
        raise ValueError(str(error)) from None


def _budget(text: str) -> int:
    value = int(text)
    if value < 1:
        raise ValueError("not a move budget >= 1")
    return value


# axis -> (how to read one value, unit for the titles)
AXES = {"profile": (_profile, ""), "distance_noise": (_deviation, " m"), "angle_noise": (_deviation, " deg"),
        "max_moves": (_budget, "")}


@dataclass(frozen=True)
class Axis:
    """One --sweep word: the axes it sets (one, or several paired) and its levels (one value per axis)."""

    names: tuple
    levels: tuple


def parse_word(word: str) -> Axis:
    """An Axis from ``AXIS=V1,V2`` or ``AXIS1:AXIS2=A1:B1,A2:B2`` (``noise`` = distance_noise:angle_noise)."""
    head, sep, tail = word.partition("=")
    if not sep or not head or not tail:
        raise SweepError(f"--sweep {word!r}: expected AXIS=V1,V2,... (axes: {', '.join([*AXES, *ALIASES])})")
    names = tuple(n for part in head.split(":") for n in ALIASES.get(part, (part,)))
    unknown = [n for n in names if n not in AXES]
    if unknown:
        raise SweepError(f"--sweep {word!r}: unknown axis {unknown[0]!r} (axes: {', '.join([*AXES, *ALIASES])})")
    if len(set(names)) != len(names):
        raise SweepError(f"--sweep {word!r}: an axis is named twice")
    levels = tuple(_level(word, names, text) for text in tail.split(","))
    if len(set(levels)) != len(levels):
        raise SweepError(f"--sweep {word!r}: a level is listed twice")
    return Axis(names, levels)


def _level(word: str, names: tuple, text: str) -> tuple:
    parts = text.split(":")
    if len(parts) != len(names):
        raise SweepError(f"--sweep {word!r}: level {text!r} has {len(parts)} value(s), expected {len(names)} "
                         f"({':'.join(names)})")
    try:
        return tuple(AXES[name][0](part.strip()) for name, part in zip(names, parts))
    except ValueError as error:
        raise SweepError(f"--sweep {word!r}: bad value in {text!r}: {error}") from None


def parse_sweep(words) -> tuple:
    """The Axes of the --sweep words; SweepError for a bad word or an axis swept in two words."""
    axes = tuple(parse_word(w) for w in words)
    names = [n for a in axes for n in a.names]
    twice = next((n for n in names if names.count(n) > 1), None)
    if twice:
        raise SweepError(f"--sweep: axis {twice!r} is swept in two words (pair them as AXIS1:AXIS2=... instead)")
    return axes


def cell_settings(axes) -> list:
    """The cells' settings ({axis: value}), the cartesian product of the axes, the first one outermost."""
    return [{n: v for axis, level in zip(axes, combo) for n, v in zip(axis.names, level)}
            for combo in itertools.product(*(a.levels for a in axes))]


def cell_options(options: BenchOptions, settings: dict) -> BenchOptions:
    """``options`` with a cell's settings applied (the rest as the flags set them)."""
    sim, noise = options.sim, options.sim.noise
    if "profile" in settings:
        sim = dataclasses.replace(sim, profile=profile_named(settings["profile"]))
    noise = NoiseConfig(settings.get("distance_noise", noise.distance_m), settings.get("angle_noise", noise.angle_deg))
    return dataclasses.replace(options, sim=dataclasses.replace(sim, noise=noise),
                               max_moves=settings.get("max_moves", options.max_moves))


def settings_of(options: BenchOptions) -> dict:
    """Every setting of a cell, for the JSON and the titles: profile, noise (m, deg), move budget, suite."""
    return {"profile": options.sim.profile.name, "distance_noise_m": options.sim.noise.distance_m,
            "angle_noise_deg": options.sim.noise.angle_deg, "max_moves": options.max_moves,
            "seed": options.seed, "throws": options.throws}


@dataclass
class SweepCell:
    """One cell's run: its swept settings, the options it ran with, records (by strategy, then throw)."""

    swept: dict
    options: BenchOptions
    suite: list
    records: list
    wall_time_s: float
    summaries: list = field(default_factory=list)

    @property
    def title(self) -> str:
        """e.g. "profile exact, distance_noise 0.005 m, angle_noise 0.5 deg"."""
        return ", ".join(f"{n} {v:g}{AXES[n][1]}" if n != "profile" else f"profile {v}" for n, v in self.swept.items())

    def as_dict(self) -> dict:
        return {"swept": dict(self.swept), "settings": settings_of(self.options), "wall_time_s": self.wall_time_s,
                "summary": [s.as_dict() for s in self.summaries], "records": [record_dict(r) for r in self.records]}


def run_sweep(options: BenchOptions, axes, say=print) -> list:
    """Every cell's run (a SweepCell each, in order), its table said as it ends; the suite drawn once per profile."""
    suites, cells = {}, []
    settings = cell_settings(axes)
    for k, swept in enumerate(settings, 1):
        mine = cell_options(options, swept)
        start = time.perf_counter()
        if mine.sim.profile not in suites:     # the profile's first cell: its suite built in the workers
            suites[mine.sim.profile], records = run_seeded(mine)
        else:
            records = run_suite(mine, suites[mine.sim.profile])
        cell = SweepCell(swept, mine, suites[mine.sim.profile], records, time.perf_counter() - start)
        cell.summaries = summarise(records, mine.strategies)
        say(f"\ncell {k}/{len(settings)}: {cell.title}; {mine.throws} throws, seed {mine.seed}, move budget "
            f"{mine.max_moves}; {cell.wall_time_s:.1f} s")
        say(text_table(cell.summaries))
        cells.append(cell)
    return cells


def section(words, axes, cells: list) -> dict:
    """The JSON document's ``sweep`` section: the words as given, the swept axes, every cell."""
    return {"words": list(words), "axes": [n for a in axes for n in a.names], "cells": [c.as_dict() for c in cells]}


def matrix(cells: list, strategies) -> tuple:
    """(head, rows) of the summary matrix from the section's cell dicts: a row per cell, per strategy its
    catch rate and moves median / p95."""
    head = [*cells[0]["swept"], *(f"{name} {what}" for name in strategies for what in ("caught", "moves median / p95"))]
    rows = []
    for cell in cells:
        by_name = {s["strategy"]: s for s in cell["summary"]}
        row = [f"{v:g}" if isinstance(v, float) else str(v) for v in cell["swept"].values()]
        for name in strategies:
            s = by_name.get(name)
            row += [f"{100 * s['catch_rate']:.1f}%", f"{s['moves_median']:g} / {s['moves_p95']}"] if s else ["-", "-"]
        rows.append(row)
    return head, rows
