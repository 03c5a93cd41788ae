"""The benchmark's plots (matplotlib, Agg backend, PNG), drawn from per-throw record dicts (JSON schema)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen before pyplot is imported)
import numpy as np  # noqa: E402
from mpl_toolkits import mplot3d  # noqa: E402, F401  (registers projection '3d': matplotlib < 3.2 does not itself)

from ..game.sim_config import SimConfig  # noqa: E402
from ..robot import kinematics  # noqa: E402
from .results import pick_throw, throw_of  # noqa: E402
from .suite import throw_from_list  # noqa: E402


@dataclass(frozen=True)
class PlotOptions:
    """Figure size (in), resolution (dpi), the throws whose errors are drawn (and the error axes' lower
    ends, m and deg: an exact catch would otherwise stretch them to 1e-13), trajectory samples."""

    size_in: tuple = (9.0, 4.2)
    dpi: int = 110
    error_throws: tuple = (0, 1, 2)
    floor_m: float = 1e-3
    floor_deg: float = 0.1
    trajectory_samples: int = 200


def _by_strategy(records: list, strategies) -> dict:
    return {name: [r for r in records if r.strategy == name] for name in strategies}


def _color(k: int):
    return plt.get_cmap("tab10")(k % 10)


def _save(fig, path: Path, options: PlotOptions) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=options.dpi)
    plt.close(fig)
    return path


def moves_distribution(records: list, strategies, max_moves: int, path: Path,
                       options: PlotOptions = PlotOptions()) -> Path:
    """Histogram of moves per throw (log bins) and the share of throws caught within n moves."""
    fig, (hist, ecdf) = plt.subplots(1, 2, figsize=options.size_in)
    bins = np.unique(np.geomspace(1, max_moves + 1, 40).astype(int))
    n = np.arange(1, max_moves + 1)
    for k, (name, mine) in enumerate(_by_strategy(records, strategies).items()):
        moves = np.array([r.moves for r in mine])
        caught = np.array([r.moves for r in mine if r.caught])
        hist.hist(moves, bins=bins, histtype="step", lw=1.8, color=_color(k), label=f"{name} ({len(mine)} throws)")
        share = np.searchsorted(np.sort(caught), n, side="right") / max(1, len(mine))
        ecdf.step(n, 100 * share, where="post", color=_color(k), lw=1.8, label=name)
    hist.set(xscale="log", xlabel="moves per throw", ylabel="throws", title="Moves per throw")
    ecdf.set(xscale="log", xlabel="move budget n", ylabel="caught within n moves (%)", ylim=(0, 101),
             title="Catch rate against the move budget")
    for ax in (hist, ecdf):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    return _save(fig, path, options)


def errors_by_move(records: list, strategies, path: Path, sim: SimConfig = SimConfig(),
                   options: PlotOptions = PlotOptions()) -> Path:
    """Distance and angular error after each move, for a few throws of each strategy."""
    fig, (dist, ang) = plt.subplots(1, 2, figsize=options.size_in)
    styles = ("-", "--", ":", "-.")
    for k, (name, mine) in enumerate(_by_strategy(records, strategies).items()):
        for j, r in enumerate(r for r in mine if r.index in options.error_throws):
            trace = np.array(r.trace).reshape(-1, 5)
            moves = np.arange(1, len(trace) + 1)
            label = f"{name}, throw {r.index}" + ("" if r.caught else " (missed)")
            style = dict(color=_color(k), ls=styles[j % len(styles)], lw=1.3, label=label)
            dist.plot(moves, trace[:, 0], **style)
            ang.plot(moves, trace[:, 1], **style)
    dist.axhline(sim.catch.distance_threshold_m, color="k", lw=0.8, ls="--")
    ang.axhline(sim.catch.angle_threshold_deg, color="k", lw=0.8, ls="--")
    dist.set(yscale="log", xlabel="move", ylabel="distance error (m, from 1 mm)",
             title="Distance error (catch below dashed)")
    ang.set(yscale="log", xlabel="move", ylabel="angular error (deg, from 0.1 deg)",
            title="Angular error (catch below dashed)")
    dist.set_ylim(bottom=options.floor_m)
    ang.set_ylim(bottom=options.floor_deg)
    for ax in (dist, ang):
        ax.grid(True, which="both", alpha=0.3)
    dist.legend(loc="best", fontsize=7)
    return _save(fig, path, options)


def throw_3d(records: list, strategies, index: int, path: Path, sim: SimConfig = SimConfig(),
             options: PlotOptions = PlotOptions()) -> Path:
    """One throw in 3D (base, m): its trajectory, each strategy's tool path and catch point."""
    mine = [r for r in records if r.index == index]
    throw = throw_from_list(throw_of(records, index), sim.throw.gravity_mps2)
    flight = throw.position(np.linspace(0.0, throw.flight_time_s, options.trajectory_samples))
    start = kinematics.forward(np.array(sim.start_joints_rad))[:3, 3]
    fig = plt.figure(figsize=(options.size_in[0] * 0.75, options.size_in[0] * 0.8))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*flight.T, color="k", lw=2.0, label="trajectory (revealed after the fact)")
    ax.scatter(*throw.launch_point, color="k", marker="o", s=30, label="launch point")
    paths = [flight, start[None]]
    for k, name in enumerate(strategies):
        for r in (r for r in mine if r.strategy == name):
            tool = np.vstack([start, np.array(r.trace).reshape(-1, 5)[:, 2:]])
            paths.append(tool)
            ax.plot(*tool.T, color=_color(k), lw=1.0, marker=".", ms=3,
                    label=f"{name}: tool path, {r.moves} moves")
            if r.caught:
                ax.scatter(*tool[-1], color=_color(k), marker="*", s=180, edgecolor="k",
                           label=f"{name}: catch point")
    _to_scale(ax, np.vstack(paths))
    ax.set(xlabel="x (m)", ylabel="y (m, forward)", zlabel="z (m, up)",
           title=f"Throw {index}, base frame (to scale)")
    ax.legend(loc="upper left", fontsize=7)
    return _save(fig, path, options)


def _to_scale(ax, points: np.ndarray, pad_m: float = 0.05, least_share: float = 0.4) -> None:
    """Axis limits around ``points`` with the box to scale; no axis shorter than ``least_share`` of the longest."""
    low, high = points.min(axis=0) - pad_m, points.max(axis=0) + pad_m
    extent = np.maximum(high - low, least_share * np.max(high - low))
    centre = (low + high) / 2
    ax.set_xlim(centre[0] - extent[0] / 2, centre[0] + extent[0] / 2)
    ax.set_ylim(centre[1] - extent[1] / 2, centre[1] + extent[1] / 2)
    ax.set_zlim(centre[2] - extent[2] / 2, centre[2] + extent[2] / 2)
    if hasattr(ax, "set_box_aspect"):   # matplotlib >= 3.3 (Noetic's 3.1.2: the limits alone, not to scale)
        ax.set_box_aspect(extent)


def _noise_label(distance_m: float, angle_deg: float) -> str:
    return f"{distance_m:g} m\n{angle_deg:g} deg"


def sweep_plot(cells: list, strategies, path: Path, options: PlotOptions = PlotOptions()) -> Path:
    """Catch rate and median moves against the noise level (distance m / angle deg), a line per strategy
    (colour) and profile (line style; and move budget, where swept), from the JSON sweep's cell dicts."""
    levels = list(dict.fromkeys((c["settings"]["distance_noise_m"], c["settings"]["angle_noise_deg"]) for c in cells))
    groups = list(dict.fromkeys((c["settings"]["profile"], c["settings"]["max_moves"]) for c in cells))
    budgets = {m for _, m in groups}
    fig, (rate, moves) = plt.subplots(1, 2, figsize=options.size_in)
    styles, markers = ("-", "--", ":", "-."), ("o", "s", "^", "D")
    for k, name in enumerate(strategies):
        for j, (profile, budget) in enumerate(groups):
            mine = [c for c in cells if (c["settings"]["profile"], c["settings"]["max_moves"]) == (profile, budget)]
            points = sorted((levels.index((c["settings"]["distance_noise_m"], c["settings"]["angle_noise_deg"])), s)
                            for c in mine for s in c["summary"] if s["strategy"] == name)
            if not points:
                continue
            x = [p for p, _ in points]
            label = f"{name}, {profile}" + (f", budget {budget}" if len(budgets) > 1 else "")
            style = dict(color=_color(k), ls=styles[j % len(styles)], marker=markers[j % len(markers)], lw=1.6,
                         label=label)
            rate.plot(x, [100 * s["catch_rate"] for _, s in points], **style)
            moves.plot(x, [s["moves_median"] for _, s in points], **style)
    rate.set(ylabel="caught (%)", title="Catch rate against sensor noise", ylim=(0, 101))
    moves.set(yscale="log", ylabel="moves per throw, median", title="Median moves against sensor noise")
    for ax in (rate, moves):
        ax.set_xticks(range(len(levels)), [_noise_label(d, a) for d, a in levels], fontsize=8)
        ax.set_xlabel("noise level (standard deviations: distance, angle)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize=7)
    return _save(fig, path, options)


def write_all(records: list, strategies, max_moves: int, folder, sim: SimConfig = SimConfig()) -> dict:
    """Every plot into ``folder``; returns {name: path}."""
    folder = Path(folder)
    index = pick_throw(records)
    return {
        "moves": moves_distribution(records, strategies, max_moves, folder / "moves_per_throw.png"),
        "errors": errors_by_move(records, strategies, folder / "errors_by_move.png", sim),
        "throw3d": throw_3d(records, strategies, index, folder / "throw_3d.png", sim),
    }
