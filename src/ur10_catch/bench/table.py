"""The summary table: one row per strategy, side by side, from the per-throw records of one run."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..backports import percentile_inverted_cdf


@dataclass(frozen=True)
class StrategySummary:
    """One strategy over a suite. Times: simulated s per throw, wall ms per move and per throw."""

    strategy: str
    throws: int
    caught: int
    moves_total: int
    moves_median: float
    moves_p95: int
    moves_max: int
    sim_time_median_s: float
    wall_ms_per_move: float
    wall_ms_per_throw_median: float
    refused: int

    @property
    def catch_rate(self) -> float:
        return self.caught / self.throws

    @property
    def moves_per_s(self) -> float:
        """Moves per second of one process, strategy included (1000 / wall ms per move)."""
        return 1000.0 / self.wall_ms_per_move if self.wall_ms_per_move > 0 else float("inf")

    def as_dict(self) -> dict:
        return {**asdict(self), "catch_rate": self.catch_rate, "moves_per_s": self.moves_per_s}


def summarise_one(name: str, records: list) -> StrategySummary:
    """The summary of one strategy's records (ThrowRecords; a document's read back by results.read_records)."""
    moves = np.array([r.moves for r in records])
    wall = np.array([r.wall_time_s for r in records])
    return StrategySummary(
        strategy=name, throws=len(records), caught=int(sum(bool(r.caught) for r in records)),
        moves_total=int(moves.sum()), moves_median=float(np.median(moves)),
        moves_p95=int(percentile_inverted_cdf(moves, 95)), moves_max=int(moves.max()),
        sim_time_median_s=float(np.median([r.sim_time_s for r in records])),
        wall_ms_per_move=1000.0 * float(wall.sum()) / max(1, int(moves.sum())),
        wall_ms_per_throw_median=1000.0 * float(np.median(wall)),
        refused=int(sum(r.refused for r in records)))


def summarise(records: list, strategies) -> list:
    """One StrategySummary per strategy, in the order given (strategies without records are left out)."""
    out = []
    for name in strategies:
        mine = [r for r in records if r.strategy == name]
        if mine:
            out.append(summarise_one(name, mine))
    return out


# (heading, how to show a StrategySummary): the columns of both the printed and the Markdown table.
COLUMNS = (
    ("strategy", lambda s: s.strategy),
    ("throws", lambda s: f"{s.throws}"),
    ("catch rate", lambda s: f"{100 * s.catch_rate:.1f}% ({s.caught}/{s.throws})"),
    ("moves median", lambda s: f"{s.moves_median:g}"),
    ("moves p95", lambda s: f"{s.moves_p95}"),
    ("moves max", lambda s: f"{s.moves_max}"),
    ("sim time median (s)", lambda s: f"{s.sim_time_median_s:.1f}"),
    ("wall ms/move", lambda s: f"{s.wall_ms_per_move:.2f}"),
    ("wall ms/throw median", lambda s: f"{s.wall_ms_per_throw_median:.1f}"),
    ("refused moves", lambda s: f"{s.refused} ({100 * s.refused / max(1, s.moves_total):.1f}%)"),
)


def _cells(summaries: list) -> tuple:
    return [h for h, _ in COLUMNS], [[show(s) for _, show in COLUMNS] for s in summaries]


def text_table(summaries: list, columns=None) -> str:
    """An aligned plain-text table for the terminal."""
    head, rows = columns or _cells(summaries)
    widths = [max(len(str(c)) for c in col) for col in zip(head, *rows)]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(line, widths)).rstrip() for line in (head, *rows)]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def markdown_table(summaries: list, columns=None) -> str:
    """The same table in GitHub Markdown."""
    head, rows = columns or _cells(summaries)
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] * len(head)) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)
