"""Where the runs go: worker threads on this machine, or Ray tasks on a cluster (the bench's Ray).

Each local worker holds a slot (0 .. workers-1): its uid and, unsandboxed, its master's port, so no two
parallel runs share either. On Ray, each task grades one submission on its node, from the submission's
files sent with it, and returns its record and its run folder's logs.
"""

from __future__ import annotations

import io
import queue
import shutil
import tempfile
import zipfile
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import replace
from pathlib import Path
from typing import Callable

from .options import GradeOptions
from .record import GradeRecord
from .run import LOG, GraderFault, grade_one
from .submissions import Submission, file_name


def run_local(submissions: list, options: GradeOptions, done: Callable) -> list:
    """Grade ``submissions`` on ``options.workers`` threads; ``done(record_or_fault)`` after each."""
    slots = queue.Queue()
    for slot in range(options.workers):
        slots.put(slot)

    def graded(submission: Submission):
        slot = slots.get()
        try:
            return grade_one(submission, options, slot)
        except GraderFault as fault:
            return fault
        finally:
            slots.put(slot)

    results = []
    with ThreadPoolExecutor(max_workers=options.workers) as pool:
        for future in as_completed([pool.submit(graded, s) for s in submissions]):
            results.append(future.result())
            done(results[-1])
    return results


def _packed(submission: Submission) -> bytes:
    """The submission as zip bytes (a zip as it is), to travel to a Ray node."""
    if submission.is_zip:
        return submission.path.read_bytes()
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for path in sorted(submission.path.rglob("*")):
            if path.is_file() and not path.is_symlink():
                archive.write(path, path.relative_to(submission.path))
    return buffer.getvalue()


def grade_packed(name: str, packed: bytes, options: GradeOptions) -> tuple:
    """On a node: grade the submission ``packed`` in a folder of its own; (record, the run's log text)."""
    with tempfile.TemporaryDirectory(prefix="ur10_catch_grade_") as folder:
        archive = Path(folder) / "class" / f"{name}.zip"
        archive.parent.mkdir()
        archive.write_bytes(packed)
        local = replace(options, out=Path(folder) / "out", workers=1, backend="local")
        try:
            record = grade_one(Submission(name, archive), local, 0)
        except GraderFault as fault:
            return fault, ""
        log = local.out / record.log
        text = log.read_text(errors="replace") if log.exists() else ""
        shutil.rmtree(local.out, ignore_errors=True)
        return record, text


def run_ray(submissions: list, options: GradeOptions, done: Callable) -> list:
    """Grade ``submissions`` as Ray tasks (one CPU each), on ``options.address`` or a local Ray."""
    from ..bench import ray_backend
    ray = ray_backend.start_ray(options.address, options.workers)
    remote = ray.remote(num_cpus=1)(grade_packed)
    pending = {remote.remote(s.name, _packed(s), options): s for s in submissions}
    results = []
    while pending:
        (ready,), _ = ray.wait(list(pending), num_returns=1)
        submission = pending.pop(ready)
        result, log = ray.get(ready)
        if isinstance(result, GradeRecord):
            path = options.out / "runs" / file_name(submission.name) / LOG
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(log)
            result.log = str(path.relative_to(options.out))
        results.append(result)
        done(result)
    return results
