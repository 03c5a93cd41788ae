"""Which of a process tree's TCP sockets listen on every interface (0.0.0.0, [::] or *), from `ss -ltnp`."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

OPEN_ADDRESSES = ("0.0.0.0", "[::]", "*")
SS_LINE = re.compile(r"^LISTEN\s+\d+\s+\d+\s+(?P<address>\S+):(?P<port>\d+)\s+\S+(?:\s+(?P<users>.*))?$")


def ss_missing() -> str | None:
    """Why the check cannot run here, or None."""
    return None if shutil.which("ss") else "`ss` (iproute2) is not installed: cannot list listening sockets"


def descendants(root: int) -> set:
    """``root`` and every process below it (from /proc's parent pids)."""
    children = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    found, todo = set(), [root]
    while todo:
        pid = todo.pop()
        found.add(pid)
        todo += children.get(pid, [])
    return found


def open_listeners(pids: set) -> list:
    """``[(address:port, users)]`` of the sockets of ``pids`` that listen on every interface."""
    out = subprocess.run(["ss", "-ltnpH"], capture_output=True, text=True, check=True).stdout
    found = []
    for line in out.splitlines():
        m = SS_LINE.match(line)
        if not m or m["address"] not in OPEN_ADDRESSES:
            continue
        owners = {int(p) for p in re.findall(r"pid=(\d+)", m["users"] or "")}
        if owners & pids:
            found.append((f"{m['address']}:{m['port']}", m["users"]))
    return found
