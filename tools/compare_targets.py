"""Old and new code side by side on tools/targets.py's cells: ``python tools/compare_targets.py OLD_TREE NEW_TREE``.

A measuring instrument, not part of the package. Each round runs every cell once in each tree, the two
interleaved (their order swapped every round), each in a fresh process with the tree's ``src`` first on
PYTHONPATH, running the tree's tools/targets.py (a tree from before tools/: its bench's module, OLD_TARGETS);
the table gives per cell the median over rounds of each tree's ms a throw, their ratio, and the catches and
moves of each (the same every round: the suites are seeded). Shared, noisy machines make one run's absolute
figures unreliable; the ratio from one interleaved run is the figure to quote.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys

LINE = re.compile(r"caught\s+(?P<caught>[\d.]+)%\s+moves mean (?P<mean>[\d.]+) median (?P<median>[\d.]+) "
                  r"p95 (?P<p95>[\d.]+) max (?P<max>\d+)\s+(?P<ms>[\d.]+) ms/throw")
NAMES = ("exact", "exact noisy", "coursework", "coursework noisy")
OLD_TARGETS = "ur10_catch.bench.targets"   # where a tree from before tools/ kept them


def targets_command(tree: str) -> list:
    """How ``tree`` runs the targets: its tools/targets.py, or an old tree's module OLD_TARGETS."""
    script = os.path.join(os.path.abspath(tree), "tools", "targets.py")
    return [sys.executable, script] if os.path.isfile(script) else [sys.executable, "-m", OLD_TARGETS]


def run_cell(tree: str, cell: int, throws: int, seed: int) -> dict:
    """One cell of the targets in ``tree`` (a checkout): its figures parsed from the line it prints."""
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.abspath(tree), "src"))
    out = subprocess.run([*targets_command(tree), "--throws", str(throws), "--seed", str(seed), "--cells", str(cell)],
                         env=env, capture_output=True, text=True, check=True)
    found = LINE.search(out.stdout)
    if found is None:
        raise SystemExit(f"no figures in {tree}'s output:\n{out.stdout}{out.stderr}")
    return {k: float(v) for k, v in found.groupdict().items()}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--throws", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=31337)
    parser.add_argument("--cells", default="0,1,2,3")
    args = parser.parse_args(argv)
    cells = [int(c) for c in args.cells.split(",")]
    runs = {(tree, c): [] for tree in ("old", "new") for c in cells}
    for r in range(args.rounds):
        order = ("old", "new") if r % 2 == 0 else ("new", "old")
        for c in cells:
            for tree in order:
                runs[tree, c].append(run_cell(getattr(args, tree), c, args.throws, args.seed))
                print(f"round {r + 1} {NAMES[c]:16s} {tree}: {runs[tree, c][-1]['ms']:.1f} ms/throw",
                      file=sys.stderr, flush=True)
    print(f"{args.throws} throws a cell, seed {args.seed}, median of {args.rounds} interleaved rounds\n")
    print("| cell | old ms/throw | new ms/throw | new / old | old caught, moves mean / max | "
          "new caught, moves mean / max |")
    print("|---|---|---|---|---|---|")
    for c in cells:
        old, new = (statistics.median(x["ms"] for x in runs[tree, c]) for tree in ("old", "new"))
        figures = [f"{runs[tree, c][0]['caught']:.1f}%, {runs[tree, c][0]['mean']:.2f} / "
                   f"{runs[tree, c][0]['max']:g}" for tree in ("old", "new")]
        print(f"| {NAMES[c]} | {old:.1f} | {new:.1f} | {new / old:.2f} | {figures[0]} | {figures[1]} |")


if __name__ == "__main__":
    main()
