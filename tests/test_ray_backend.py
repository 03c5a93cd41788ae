"""The bench on Ray: a local Ray of 2 CPUs gives the local backend's records; bad addresses fail fast."""

from __future__ import annotations

import dataclasses
import importlib.util
import socket
import subprocess
import sys
import textwrap

import pytest

from ur10_catch.bench import ray_backend
from ur10_catch.bench.cli import main
from ur10_catch.bench.options import BenchOptions
from ur10_catch.bench.ray_backend import RayBackendError, RayConfig
from ur10_catch.bench.suite import make_suite
from ur10_catch.bench.worker import run_suite, run_tasks, tasks_for

# ray, the bench's optional backend, is not among make test-compat's pins (Python 3.8).
pytestmark = pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")

SHORT = BenchOptions(strategies=("greedy", "model"), throws=4, seed=5, workers=2, progress=False)
WALL_TIMES = ("wall_time_s", "move_wall_time_s")   # measured on the clock: the only fields that may differ


def without_wall_times(records) -> list:
    return [{k: v for k, v in r.as_dict().items() if k not in WALL_TIMES} for r in records]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def ray_session():
    """One local Ray of 2 CPUs for the module, started the way the bench starts it: a RAY_ADDRESS of a
    closed port is not joined (it would hang), so the bench without --address always starts its own."""
    with pytest.MonkeyPatch.context() as env:
        env.setenv("RAY_ADDRESS", f"127.0.0.1:{free_port()}")
        options = dataclasses.replace(SHORT, backend="ray")
        ray = ray_backend.start_ray(options.address, options.worker_count)
    yield ray
    ray.shutdown()


@pytest.fixture(scope="module")
def suite():
    return make_suite(SHORT.throws, SHORT.seed, SHORT.sim)


def test_ray_records_equal_the_local_backend_s(ray_session, suite):
    local = run_suite(dataclasses.replace(SHORT, workers=1), suite)
    on_ray = run_suite(dataclasses.replace(SHORT, backend="ray"), suite)
    assert ray_session.cluster_resources()["CPU"] == 2
    assert [(r.strategy, r.index) for r in on_ray] == [(s, i) for s in SHORT.strategies for i in range(4)]
    assert len({r.moves for r in local}) > 1   # the throws differ: a record mixed up with another would show
    assert without_wall_times(on_ray) == without_wall_times(local)


class CountingBar:
    def __init__(self):
        self.updates = []

    def update(self, n):
        self.updates.append(n)


def test_chunks_complete_in_the_task_order_and_advance_the_bar_by_their_tasks(ray_session, suite):
    tasks = tasks_for(SHORT, suite)[:7]
    bar = CountingBar()
    records = ray_backend.run_tasks(tasks, dataclasses.replace(SHORT, backend="ray"), bar,
                                    RayConfig(chunks_per_cpu=2))
    assert [(r.strategy, r.index) for r in records] == [(t.strategy, t.index) for t in tasks]
    assert sorted(bar.updates) == [1, 2, 2, 2] and sum(bar.updates) == len(tasks)


def test_run_tasks_keeps_the_task_order_on_both_backends(ray_session, suite):
    tasks = [t for t in reversed(tasks_for(SHORT, suite)) if t.strategy == "greedy"]
    for backend in ("local", "ray"):
        records = run_tasks(tasks, dataclasses.replace(SHORT, backend=backend))
        assert [(r.strategy, r.index) for r in records] == [(t.strategy, t.index) for t in tasks]


@pytest.mark.parametrize("count, cpus, sizes", [(10, 2, [2, 2, 2, 2, 2]), (3, 2, [1, 1, 1]), (9, 1, [3, 3, 3])])
def test_chunked_covers_every_task_once_in_order(count, cpus, sizes):
    chunks = ray_backend.chunked(list(range(count)), cpus, RayConfig(chunks_per_cpu=3 if cpus == 1 else 4))
    assert [len(c) for c in chunks] == sizes
    assert [t for c in chunks for t in c] == list(range(count))


def test_a_closed_port_fails_at_once_with_the_address_in_the_message(capsys):
    port = free_port()
    assert main(["--backend", "ray", "--address", f"127.0.0.1:{port}", "--strategies", "greedy",
                 "--throws", "1", "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert f"no Ray cluster at 127.0.0.1:{port}" in err and "ray start --head" in err


@pytest.mark.parametrize("address", ["nocolon", ":6379", "head:port", "head:70000"])
def test_an_address_that_is_not_host_port_is_refused(address):
    with pytest.raises(RayBackendError, match="is not HOST:PORT"):
        ray_backend.split_address(address)


def test_an_address_without_the_ray_backend_is_bad_usage(capsys):
    assert main(["--address", "head:6379", "--throws", "1", "--no-progress"]) == 2
    assert "an address is for the ray backend" in capsys.readouterr().err


JOIN_A_SILENT_PORT = textwrap.dedent("""
    import socket
    from ur10_catch.bench.ray_backend import RayBackendError, RayConfig, start_ray
    server = socket.create_server(("127.0.0.1", 0))   # accepts, and never speaks Ray
    address = "127.0.0.1:%d" % server.getsockname()[1]
    try:
        start_ray(address, 1, RayConfig(init_timeout_s=2.0))
    except RayBackendError as error:
        print("refused:", error)
""")


def test_a_port_that_is_not_ray_s_is_given_up_within_the_bound():
    # In a child process: the ray.init left behind retries until that process exits. Without the bound
    # the child would hang, and the timeout below would fail the test.
    done = subprocess.run([sys.executable, "-c", JOIN_A_SILENT_PORT], capture_output=True, text=True, timeout=60)
    assert "refused:" in done.stdout and "accepts connections but Ray did not join it within 2 s" in done.stdout, \
        done.stderr


def test_without_ray_installed_the_error_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)   # makes `import ray` raise ImportError
    with pytest.raises(RayBackendError, match=r"needs ray: .*requirements.txt"):
        ray_backend.import_ray()


def test_a_node_with_other_code_is_refused(suite):
    with pytest.raises(RayBackendError, match="runs other ur10_catch code"):
        ray_backend.run_chunk(tasks_for(SHORT, suite)[:1], expected="0" * 16)


def test_a_sweep_on_ray_gives_the_local_sweep_s_records(ray_session):
    """Every cell of a sweep (both profiles, noisy and exact readings) goes through the Ray backend unchanged."""
    from ur10_catch.bench import sweep
    axes = sweep.parse_sweep(["profile=exact,coursework", "noise=0:0,0.01:1"])
    options = dataclasses.replace(SHORT, throws=2)
    local = sweep.run_sweep(dataclasses.replace(options, workers=1), axes, say=lambda _line: None)
    on_ray = sweep.run_sweep(dataclasses.replace(options, backend="ray"), axes, say=lambda _line: None)
    assert [c.options.sim for c in on_ray] == [c.options.sim for c in local] and len(on_ray) == 4
    assert [without_wall_times(c.records) for c in on_ray] == [without_wall_times(c.records) for c in local]
