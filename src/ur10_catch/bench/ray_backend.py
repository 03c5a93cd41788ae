"""The bench's tasks on Ray: chunks of tasks as Ray tasks, on a local Ray or on a cluster.

Each Ray worker process runs its chunks through ``tasks.run_task``, so it keeps its strategies and
PyBullet scene from chunk to chunk as a local pool worker does; a record depends only on (strategy, throw),
so the records are the local backend's (all but the measured wall times). Ray is started or joined once per
process, by the first ``run_tasks``; later calls (other suites, a sweep's cells) reuse it.

On a cluster every node runs this repository's code from its own checkout (``make setup``; ray started from
``build/venv/bin/ray``), with pybullet installed there.
A chunk refuses to run on a node whose code differs from the driver's (a fingerprint of the sources).
"""

from __future__ import annotations

import functools
import hashlib
import logging
import math
import os
import socket
import threading
from dataclasses import dataclass
from pathlib import Path

from ..exceptions import Ur10CatchError
from .options import BenchOptions
from .tasks import run_task

ROOT = Path(__file__).resolve().parents[1]   # the installed package: ur10_catch/bench/ray_backend.py
SOURCES = ("**/*.py", "**/*.lark", "data/**/*")   # the code, the grammar and the URDF


class RayBackendError(Ur10CatchError):
    """The Ray backend could not run: ray missing, a cluster unreachable, a node with other code."""


@dataclass(frozen=True)
class RayConfig:
    """How the backend talks to Ray: bounds on reaching a cluster (s), chunking, the local Ray's memory."""

    connect_timeout_s: float = 5.0     # TCP connect to the head's GCS port: refused or silent, fail by then
    init_timeout_s: float = 60.0       # ray.init joining a cluster (it would retry forever on a wrong port)
    chunks_per_cpu: int = 4            # chunks per cluster CPU: amortises a Ray task's overhead, keeps balance
    object_store_mb: int = 256         # the local Ray's object store: records are small


def import_ray():
    """The ray module, or RayBackendError saying how to install it."""
    try:
        import ray
    except ImportError:
        raise RayBackendError("the ray backend needs ray: build/venv/bin/pip install -r requirements.txt "
                              "(ray==2.61.0)") from None
    return ray


def split_address(address: str) -> tuple:
    """(host, port) of ``HOST:PORT``; RayBackendError when it is not one."""
    host, sep, port = address.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise RayBackendError(f"--address {address!r} is not HOST:PORT (the head's GCS port, e.g. HEAD:6379)")
    return host.strip("[]"), int(port)


def check_reachable(address: str, timeout_s: float) -> None:
    """Refuse, within ``timeout_s``, an address where nothing accepts a TCP connection."""
    host, port = split_address(address)
    try:
        socket.create_connection((host, port), timeout=timeout_s).close()
    except OSError as error:
        raise RayBackendError(f"no Ray cluster at {address}: {error or 'timed out'} "
                              f"(after at most {timeout_s:g} s; is `ray start --head --port={port}` "
                              f"running there?)") from None


def _join(ray, address: str, config: RayConfig, **settings) -> None:
    """ray.init(address) in a thread, bounded by ``config.init_timeout_s`` (Ray itself would retry forever).

    Joining starts no process of its own, so the thread may end (or be left behind) safely; a local start
    must stay on the calling thread (Ray's children die with the thread that spawned them).
    """
    outcome = {}

    def connect():
        try:
            ray.init(address=address, **settings)
        except Exception as error:   # handed to the caller below
            outcome["error"] = error

    thread = threading.Thread(target=connect, name="ray-init", daemon=True)
    thread.start()
    thread.join(config.init_timeout_s)
    if thread.is_alive():
        raise RayBackendError(f"{address} accepts connections but Ray did not join it within "
                              f"{config.init_timeout_s:g} s: is it the head's GCS port (ray start --port)?")
    if "error" in outcome:
        raise RayBackendError(f"could not join the Ray cluster at {address}: {outcome['error']}") from None


def start_ray(address: str | None, cpus: int, config: RayConfig = RayConfig()):
    """The ray module, initialised once per process (the first call decides how): joined to ``address``
    (HOST:PORT of a cluster's head) or a local Ray of ``cpus`` CPUs. An address is checked on every call.
    The bench and the grader both start theirs here."""
    ray = import_ray()
    if address:
        check_reachable(address, config.connect_timeout_s)
    if ray.is_initialized():
        return ray
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")   # no usage report: it would try the network
    quiet = dict(logging_level=logging.ERROR, log_to_driver=False, include_dashboard=False)
    if address:
        del quiet["include_dashboard"]   # the cluster's, not ours
        _join(ray, address, config, **quiet)
    else:
        # A private Ray, never a cluster this machine happens to run: "local" skips the one `ray start`
        # left in /tmp/ray, and RAY_ADDRESS (which would override even "local") is for --address to say.
        os.environ.pop("RAY_ADDRESS", None)
        ray.init(address="local", num_cpus=cpus, object_store_memory=config.object_store_mb * 2**20,
                 **quiet)
    return ray


@functools.lru_cache(maxsize=None)   # functools.cache is Python >= 3.9
def fingerprint(root: Path = ROOT) -> str:
    """A short hash of the code and the URDF a record depends on (paths relative to the package)."""
    digest = hashlib.sha256()
    for path in sorted({p for pattern in SOURCES for p in root.glob(pattern) if p.is_file()}):
        digest.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def run_chunk(tasks: list, expected: str) -> list:
    """Run ``tasks`` in this (Ray worker) process, reusing its strategies and scene: their records."""
    if fingerprint() != expected:
        raise RayBackendError(f"node {socket.gethostname()} runs other ur10_catch code ({fingerprint()}) than "
                              f"the driver ({expected}): update its ur10_catch ({ROOT})")
    return [run_task(task) for task in tasks]


def chunked(tasks: list, cpus: float, config: RayConfig = RayConfig()) -> list:
    """``tasks`` cut into consecutive chunks, about ``chunks_per_cpu`` per CPU (at least one task each)."""
    size = max(1, math.ceil(len(tasks) / max(1, int(cpus) * config.chunks_per_cpu)))
    return [tasks[k:k + size] for k in range(0, len(tasks), size)]


def run_tasks(tasks: list, options: BenchOptions, bar=None, config: RayConfig = RayConfig()) -> list:
    """The records of ``tasks`` (tasks.Task, of one suite or many) in their order, run on Ray.

    ``bar`` (a tqdm, or None) advances by a chunk's tasks as each chunk completes.
    """
    ray = start_ray(options.address, options.worker_count, config)
    remote = ray.remote(num_cpus=1)(run_chunk)
    chunks = chunked(tasks, ray.cluster_resources().get("CPU", 1), config)
    expected = fingerprint()
    pending = {remote.remote(chunk, expected): k for k, chunk in enumerate(chunks)}
    done = {}
    while pending:
        (ready,), _ = ray.wait(list(pending), num_returns=1)
        k = pending.pop(ready)
        done[k] = ray.get(ready)
        if bar is not None:
            bar.update(len(chunks[k]))
    return [record for k in range(len(chunks)) for record in done[k]]
