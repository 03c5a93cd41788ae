"""What the course staff read and upload after grading a class: the results folder's files, from the Suite and the
GradeRecords (record.py).

``write_all`` writes them all into one folder: ``results.json`` (everything, read back by ``read_results``),
``results.csv`` (a row a submission, for a spreadsheet), ``report.md`` and ``report.html`` (the table, the plot, each
submission's replay command and log), ``catches.png`` (cumulative catches against the program's time),
``gradescope/NAME.json`` (Gradescope's autograder results, one file a submission) and ``junit.xml`` (for classroom
CI). Times are program seconds (the dilated clock, ``--speed``) unless the name says wall.

Every text a submission produced (detail, traceback, output) is the student's: it is escaped wherever it lands
(HTML, Markdown, XML) and stripped of the control characters XML cannot hold.
"""

from __future__ import annotations

import base64
import csv
import html
import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from urllib.parse import quote

from .record import BAD_ARCHIVE, CRASHED, HUNG, NO_ENTRY, OK, SANDBOX_VIOLATION, STATUSES, TIMED_OUT, GradeRecord, Suite
from .submissions import file_name

# The files write_all writes, by the kind its returned dict names them with (gradescope: the folder).
FILES = {
    "json": "results.json",
    "csv": "results.csv",
    "markdown": "report.md",
    "html": "report.html",
    "plot": "catches.png",
    "gradescope": "gradescope",
    "junit": "junit.xml",
}

CSV_COLUMNS = ("submission", "status", "detail", "entry", "throws", "caught", "moves", "scripts", "service_moves",
               "refused", "would_have_hit", "sim_s", "sim_s_per_catch", "moves_per_catch", "program_s", "wall_s",
               "exit_status", "last_command_s", "window_open", "log")

# Gradescope's leaderboard needs a number: a per-catch figure without a catch ranks last (ascending order).
NO_CATCH_VALUE = 1e9

LEGEND_MAX_NAMES = 20        # more submissions than this: the plot has no legend (it would cover the plot)
EXCERPT_LINES = 40           # a traceback or output longer than this is cut in the middle (its ends say most)

# The status cell's colour in the HTML report (background).
STATUS_COLOURS = {
    OK: "#c8e6c9",
    TIMED_OUT: "#ffe0b2",
    HUNG: "#ffe0b2",
    CRASHED: "#ffcdd2",
    SANDBOX_VIOLATION: "#ffcdd2",
    NO_ENTRY: "#e0e0e0",
    BAD_ARCHIVE: "#e0e0e0",
}

# Characters XML 1.0 cannot hold at all (not even escaped): a student's ANSI colours (ESC), NULs, ...
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")


# ---------------------------------------------------------------------------------------------------------- helpers

def sorted_records(records: list) -> list:
    """The records by submission name: every file lists them in this one order."""
    return sorted(records, key=lambda r: r.submission)


def _fixed(x, digits: int = 3) -> str:
    """A number with ``digits`` decimals ('' for None), for the CSV."""
    return "" if x is None else f"{x:.{digits}f}"


def _shown(x, digits: int = 1) -> str:
    """A number for the tables a person reads: ``digits`` decimals, '-' for None (no catch, never)."""
    return "-" if x is None else f"{x:.{digits}f}"


def _caught_of(record: GradeRecord, suite: Suite) -> str:
    """'caught/throws', out of the suite's throws (every submission is graded out of the same number)."""
    return f"{record.caught}/{suite.throws}"


def _first_line(text: str, width: int = 80) -> str:
    """The first line of ``text``, cut at ``width`` characters: a detail for a one-line display."""
    line = text.strip().splitlines()[0] if text.strip() else ""
    return line if len(line) <= width else line[:width - 3] + "..."


def excerpt(text: str, lines: int = EXCERPT_LINES) -> str:
    """``text`` cut to at most about ``lines`` lines: its first half and its last (a traceback's first lines say
    where it started, its last line what was raised), with how many lines were left out between."""
    all_lines = text.rstrip().splitlines()
    if len(all_lines) <= lines:
        return "\n".join(all_lines)
    head, tail = lines // 2, lines - lines // 2 - 1
    left_out = len(all_lines) - head - tail
    return "\n".join(all_lines[:head] + [f"... ({left_out} lines left out)"] + all_lines[len(all_lines) - tail:])


def xml_text(text: str) -> str:
    """``text`` without the characters XML cannot hold (ElementTree would write them, and no parser reads that)."""
    return _NOT_XML.sub("", text)


def _unique_file_names(records: list) -> dict:
    """{submission: file name} with no two alike: names that map to the same file (``a b``, ``a_b``) get ``-2``,
    ``-3``, ... after the first, in submission order."""
    taken: set = set()
    out = {}
    for r in records:
        base = file_name(r.submission)
        name, k = base, 1
        while name.lower() in taken:        # lower: the folder may land on a case-insensitive file system
            k += 1
            name = f"{base}-{k}"
        taken.add(name.lower())
        out[r.submission] = name
    return out


def status_counts(records: list) -> dict:
    """{status: how many records ended so}, the known statuses in STATUSES' order first, only those that occur."""
    counts: dict = {}
    for s in list(STATUSES) + sorted({r.status for r in records} - set(STATUSES)):
        n = sum(r.status == s for r in records)
        if n:
            counts[s] = n
    return counts


def suite_line(suite: Suite) -> str:
    """The suite's rules in one line, for the reports' heads."""
    return (f"seed {suite.seed}, {suite.throws} throws, profile {suite.profile}, speed x{suite.speed:g}, "
            f"time limit {suite.time_limit_s:g} s, " + ("distance only" if suite.distance_only else "full catch"))


def summary_line(records: list, wall_s: float, workers: int) -> str:
    """How many submissions, how many ended how, and the whole grading's wall time and workers."""
    counts = ", ".join(f"{n} {s}" for s, n in status_counts(records).items()) or "none graded"
    return f"{len(records)} submissions: {counts}; {wall_s:.1f} s wall in all, {workers} workers."


def _fault_output(record: GradeRecord) -> str:
    """The status, the detail and the traceback's excerpt: what the 'ran to the end' test tells a student."""
    parts = [record.status + (f": {record.detail}" if record.detail else "")]
    if record.traceback.strip():
        parts.append(excerpt(record.traceback))
    return "\n".join(parts)


def failed(record: GradeRecord, suite: Suite) -> bool:
    """Whether a record counts as failed for CI: it did not end ok, or missed a throw."""
    return record.status != OK or record.caught < suite.throws


# ------------------------------------------------------------------------------------------------------ results.json

def write_json(path: Path, suite: Suite, records: list, command: str, wall_s: float, workers: int) -> Path:
    """Everything, for reading back (``read_results``) and for tools: the suite, the command that graded, its wall
    time (s) and workers, and each record's dict (with its derived per-catch figures) by submission name."""
    data = {"suite": suite.as_dict(), "command": command, "wall_s": wall_s, "workers": workers,
            "submissions": [r.as_dict() for r in sorted_records(records)]}
    path.write_text(json.dumps(data, indent=1, sort_keys=False) + "\n", encoding="utf-8")
    return path


def read_results(path) -> tuple:
    """(Suite, [GradeRecord, ...]) from a ``results.json`` written by ``write_json``: a report can be written
    again, or compared with another class's, without grading again."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    return Suite(**data["suite"]), [GradeRecord.from_dict(d) for d in data["submissions"]]


# ------------------------------------------------------------------------------------------------------- results.csv

def csv_row(record: GradeRecord) -> dict:
    """One record as CSV cells: '' for None, floats with 3 decimals, booleans as true/false."""
    row = {}
    for column in CSV_COLUMNS:
        value = getattr(record, column)
        if value is None:
            row[column] = ""
        elif isinstance(value, bool):
            row[column] = "true" if value else "false"
        elif isinstance(value, float):
            row[column] = _fixed(value)
        else:
            row[column] = str(value)
    return row


def write_csv(path: Path, records: list) -> Path:
    """A row per submission, the columns of CSV_COLUMNS, for a spreadsheet or the course's grade book."""
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=CSV_COLUMNS)
        writer.writeheader()
        writer.writerows(csv_row(r) for r in sorted_records(records))
    return path


# -------------------------------------------------------------------------------------------------------- the table

TABLE_HEAD = ("submission", "status", "caught/throws", "moves", "moves/catch", "sim s/catch", "refused",
              "would_have_hit", "program s", "wall s", "detail")


def table_row(record: GradeRecord, suite: Suite) -> list:
    """The report table's cells for one record (plain text; each format escapes them its way)."""
    return [record.submission, record.status, _caught_of(record, suite), str(record.moves),
            _shown(record.moves_per_catch), _shown(record.sim_s_per_catch), str(record.refused),
            str(record.would_have_hit), _shown(record.program_s), _shown(record.wall_s), _first_line(record.detail)]


# --------------------------------------------------------------------------------------------------------- report.md

_MD_SPECIAL = re.compile(r"([\\`*\[\]|])")


def md_cell(text: str) -> str:
    """Text for Markdown (a table cell, a line): one line, HTML-escaped (Markdown passes raw HTML through), and
    the characters that would start code, emphasis, a link or a new cell backslash-escaped."""
    return _MD_SPECIAL.sub(r"\\\1", html.escape(" ".join(text.split()), quote=False))


def md_code_block(text: str) -> str:
    """A fenced code block holding ``text`` verbatim: the fence is longer than any run of backticks inside."""
    runs = [len(m) for m in re.findall(r"`+", text)]
    fence = "`" * max(3, max(runs, default=0) + 1)
    return f"{fence}\n{text.rstrip()}\n{fence}"


def md_link(label: str, target: str) -> str:
    """A Markdown link to a relative path (percent-encoded, so spaces and brackets in names cannot break it)."""
    return f"[{md_cell(label)}]({quote(target)})"


def markdown(suite: Suite, records: list, command: str, wall_s: float, workers: int, plot: str) -> str:
    """The report as Markdown: heading, suite, command, summary, table, plot, then each submission's replay
    command and log."""
    records = sorted_records(records)
    lines = ["# ur10_catch grading report", "", f"Suite: {md_cell(suite_line(suite))}", "", "Graded with:", "",
             md_code_block(command), "", md_cell(summary_line(records, wall_s, workers)), ""]
    lines.append("| " + " | ".join(TABLE_HEAD) + " |")
    lines.append("|" + "|".join("---" for _ in TABLE_HEAD) + "|")
    lines.extend("| " + " | ".join(md_cell(c) for c in table_row(r, suite)) + " |" for r in records)
    lines += ["", f"![Cumulative catches against the program's time]({quote(plot)})", "", "## Submissions", ""]
    for r in records:
        lines += [f"### {md_cell(r.submission)}", "",
                  f"{md_cell(r.status)}, caught {_caught_of(r, suite)}"
                  + (f": {md_cell(_first_line(r.detail, 200))}" if r.detail else ""), ""]
        if r.replay:
            lines += ["Replay it locally (with a GUI, the same throws):", "", md_code_block(r.replay), ""]
        if r.log:
            lines += [f"Log: {md_link(r.log, r.log)}", ""]
    return "\n".join(lines)


# ------------------------------------------------------------------------------------------------------- report.html

CSS = """
body { font-family: sans-serif; margin: 2em; color: #222; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
pre { background: #f5f5f5; padding: 0.5em; overflow-x: auto; }
img { max-width: 100%; }
""".strip()

_NUMERIC_COLUMNS = {"caught/throws", "moves", "moves/catch", "sim s/catch", "refused", "would_have_hit",
                    "program s", "wall s"}


def _e(text) -> str:
    """HTML-escaped text (quotes too: it may land in an attribute)."""
    return html.escape(str(text), quote=True)


def html_status_cell(status: str) -> str:
    """The status cell, its background coloured by status (an unknown status: no colour)."""
    colour = STATUS_COLOURS.get(status)
    style = f' style="background: {colour}"' if colour else ""
    return f"<td{style}>{_e(status)}</td>"


def html_table(suite: Suite, records: list) -> str:
    """The report's table as HTML, every cell escaped."""
    out = ["<table>", "<tr>" + "".join(f"<th>{_e(h)}</th>" for h in TABLE_HEAD) + "</tr>"]
    for r in records:
        cells = []
        for head, cell in zip(TABLE_HEAD, table_row(r, suite)):
            if head == "status":
                cells.append(html_status_cell(cell))
            else:
                cells.append(f'<td class="num">{_e(cell)}</td>' if head in _NUMERIC_COLUMNS else f"<td>{_e(cell)}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def page(suite: Suite, records: list, command: str, wall_s: float, workers: int, png: bytes | None) -> str:
    """The report as one self-contained HTML page: the Markdown report's content, the plot inline (a data: URI),
    the status cells coloured. ``png`` None: no plot (it could not be drawn)."""
    records = sorted_records(records)
    body = ["<h1>ur10_catch grading report</h1>", f"<p>Suite: {_e(suite_line(suite))}</p>",
            "<p>Graded with:</p>", f"<pre><code>{_e(command)}</code></pre>",
            f"<p>{_e(summary_line(records, wall_s, workers))}</p>", html_table(suite, records)]
    if png is not None:
        data = base64.b64encode(png).decode("ascii")
        body.append(f'<p><img alt="Cumulative catches against the program\'s time" '
                    f'src="data:image/png;base64,{data}"></p>')
    body.append("<h2>Submissions</h2>")
    for r in records:
        body.append(f"<h3>{_e(r.submission)}</h3>")
        body.append(f"<p>{_e(r.status)}, caught {_e(_caught_of(r, suite))}"
                    + (f": {_e(_first_line(r.detail, 200))}" if r.detail else "") + "</p>")
        if r.replay:
            body += ["<p>Replay it locally (with a GUI, the same throws):</p>",
                     f"<pre><code>{_e(r.replay)}</code></pre>"]
        if r.log:
            body.append(f'<p>Log: <a href="{_e(quote(r.log))}">{_e(r.log)}</a></p>')
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<title>ur10_catch grading report</title>\n"
            f"<style>\n{CSS}\n</style>\n</head>\n<body>\n" + "\n".join(body) + "\n</body>\n</html>\n")


# ------------------------------------------------------------------------------------------------------ catches.png

def catch_steps(record: GradeRecord, time_limit_s: float) -> tuple:
    """(x, y) of a record's step line: at each catch time (program s) the count of catches so far, from (0, 0) to
    the time limit (a catch after it is not drawn: it did not count)."""
    times = sorted(t for t in record.catch_times_s if t <= time_limit_s)
    xs = [0.0] + [float(t) for t in times] + [float(time_limit_s)]
    ys = [0] + list(range(1, len(times) + 1)) + [len(times)]
    return xs, ys


def plot_catches(path: Path, suite: Suite, records: list, dpi: int = 110) -> Path:
    """Cumulative catches (y) against the program's time (x, s, 0 to the time limit), a step line a submission;
    the names in a legend when there are at most LEGEND_MAX_NAMES. matplotlib is loaded here only (Agg, as in
    bench/plots.py): the other files need none of it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    records = sorted_records(records)
    fig, ax = plt.subplots(figsize=(9.0, 4.8))
    tab20 = plt.get_cmap("tab20")
    order = list(range(0, 20, 2)) + list(range(1, 20, 2))   # the ten strong hues first, then their light pairs
    for k, r in enumerate(records):
        xs, ys = catch_steps(r, suite.time_limit_s)
        ax.step(xs, ys, where="post", lw=1.5, color=tab20(order[k % 20]), label=r.submission)
    if not records:
        ax.text(0.5, 0.5, "no submissions", transform=ax.transAxes, ha="center", va="center", color="#777777")
    top = max([suite.throws, 1] + [len(r.catch_times_s) for r in records])
    ax.set(xlim=(0, suite.time_limit_s), ylim=(-0.2, top + 0.2), xlabel="program time (s)",
           ylabel="catches so far", title=f"Catches: seed {suite.seed}, {suite.throws} throws")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(True, alpha=0.3)
    if 0 < len(records) <= LEGEND_MAX_NAMES:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


# -------------------------------------------------------------------------------------------------------- gradescope

def gradescope_result(record: GradeRecord, suite: Suite) -> dict:
    """One submission in Gradescope's autograder results format: a point a caught throw (test 'throw k caught'),
    a zero-point test saying whether it ran to the end without a fault, and the leaderboard's three columns."""
    times = sorted(record.catch_times_s)
    tests = []
    for k in range(1, suite.throws + 1):
        caught = k <= record.caught
        if caught and k <= len(times):
            output = f"caught at {times[k - 1]:.1f} s of the program's time"
        else:
            output = "caught" if caught else "not caught"
        tests.append({"name": f"throw {k} caught", "score": 1.0 if caught else 0.0, "max_score": 1.0,
                      "output": output, "visibility": "visible", "status": "passed" if caught else "failed"})
    tests.append({"name": "ran to the end without a fault", "score": 0.0, "max_score": 0.0,
                  "output": _fault_output(record), "visibility": "visible",
                  "status": "passed" if record.status == OK else "failed"})

    def per_catch(value):
        return float(value) if value is not None else NO_CATCH_VALUE

    return {
        "score": float(record.caught),
        "execution_time": int(round(record.wall_s)),
        "output": record.status + (f": {record.detail}" if record.detail else ""),
        "tests": tests,
        "leaderboard": [
            {"name": "caught", "value": record.caught, "order": "desc"},
            {"name": "moves per catch", "value": per_catch(record.moves_per_catch), "order": "asc"},
            {"name": "sim s per catch", "value": per_catch(record.sim_s_per_catch), "order": "asc"},
        ],
    }


def write_gradescope(folder: Path, suite: Suite, records: list) -> dict:
    """``folder/NAME.json`` a submission (NAME: ``file_name``, made unique); {submission: path}."""
    folder.mkdir(parents=True, exist_ok=True)
    names = _unique_file_names(sorted_records(records))
    out = {}
    for r in sorted_records(records):
        path = folder / f"{names[r.submission]}.json"
        path.write_text(json.dumps(gradescope_result(r, suite), indent=1) + "\n", encoding="utf-8")
        out[r.submission] = path
    return out


# ------------------------------------------------------------------------------------------------------------- junit

def failure_message(record: GradeRecord, suite: Suite) -> str:
    """'caught C of T: STATUS: detail', the JUnit failure's message."""
    return f"caught {record.caught} of {suite.throws}: {record.status}" + (
        f": {_first_line(record.detail, 200)}" if record.detail else "")


def junit_tree(suite: Suite, records: list, wall_s: float) -> ET.ElementTree:
    """One testsuite, a testcase a submission (its wall s), a failure where it did not end ok or missed a throw,
    its output's tail as system-out. ``wall_s``: the whole grading's wall time (s), the testsuite's time."""
    records = sorted_records(records)
    root = ET.Element("testsuite", {"name": "ur10_catch grading", "tests": str(len(records)),
                                    "failures": str(sum(failed(r, suite) for r in records)), "errors": "0",
                                    "time": f"{wall_s:.3f}"})
    for r in records:
        case = ET.SubElement(root, "testcase", {"classname": "grading", "name": xml_text(r.submission),
                                                "time": f"{r.wall_s:.3f}"})
        if failed(r, suite):
            failure = ET.SubElement(case, "failure", {"message": xml_text(failure_message(r, suite))})
            failure.text = xml_text(_fault_output(r))
        if r.output_tail:
            ET.SubElement(case, "system-out").text = xml_text(r.output_tail)
    return ET.ElementTree(root)


def write_junit(path: Path, suite: Suite, records: list, wall_s: float) -> Path:
    """``junit.xml`` for classroom CI (the test-report views of GitHub / GitLab read it)."""
    junit_tree(suite, records, wall_s).write(path, encoding="utf-8", xml_declaration=True)
    return path


# ------------------------------------------------------------------------------------------------------------ all

def write_all(out_dir, suite: Suite, records: list, command: str, wall_s: float, workers: int) -> dict:
    """Every file of the results folder ``out_dir`` (made if need be); {kind: path}, the kinds of FILES.

    ``command``: the command line that graded (shown so the grading can be run again); ``wall_s``: its whole
    wall time (s); ``workers``: how many submissions ran at once.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {kind: out / name for kind, name in FILES.items()}
    write_json(paths["json"], suite, records, command, wall_s, workers)
    write_csv(paths["csv"], records)
    plot_catches(paths["plot"], suite, records)
    paths["markdown"].write_text(markdown(suite, records, command, wall_s, workers, FILES["plot"]) + "\n",
                                 encoding="utf-8")
    paths["html"].write_text(page(suite, records, command, wall_s, workers, paths["plot"].read_bytes()),
                             encoding="utf-8")
    write_gradescope(paths["gradescope"], suite, records)
    write_junit(paths["junit"], suite, records, wall_s)
    return paths


# --------------------------------------------------------------------------------------------------------- progress

def clock(seconds: float) -> str:
    """Elapsed wall seconds as mm:ss (h:mm:ss from an hour on)."""
    s = max(0, int(seconds))
    h, m = divmod(s // 60, 60)
    return f"{h}:{m:02d}:{s % 60:02d}" if h else f"{m:02d}:{s % 60:02d}"


def progress_line(done: int, total: int, record: GradeRecord | None, elapsed_s: float) -> str:
    """One line of the progress display, e.g. ``[ 3/10] 00:42 alice: ok, caught 3/3`` (caught out of the throws
    the record saw; a detail after a status other than ok). ``record`` None: none finished yet. Wall s elapsed."""
    head = f"[{done:>{len(str(total))}}/{total}] {clock(elapsed_s)}"
    if record is None:
        return f"{head} grading..."
    line = f"{head} {record.submission}: {record.status}, caught {record.caught}/{record.throws}"
    if record.status != OK and record.detail:
        line += f" ({_first_line(record.detail, 60)})"
    return line
