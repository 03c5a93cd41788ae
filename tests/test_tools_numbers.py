"""The tools compute the product's numbers: tools/measure imports ur10_catch before numpy loads, so that BLAS runs
on one thread as in the nodes and the bench (ur10_catch/__init__.py; with two OpenBLAS threads the noisy
exact target cell took 1.96 moves a throw, not 1.97)."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Records the order in which numpy and ur10_catch are first imported, then imports a tool's module.
PROBE = """
import sys
order = []
class Watch:
    def find_spec(self, name, path=None, target=None):
        if name in ("numpy", "ur10_catch") and name not in order:
            order.append(name)
sys.meta_path.insert(0, Watch())
sys.path.insert(0, "tools")
import measure.targets
print(" ".join(order))
"""


def test_a_tool_imports_the_package_before_numpy():
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    done = subprocess.run([sys.executable, "-c", PROBE], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["ur10_catch", "numpy"]


def test_the_model_trace_is_the_same_run_after_run(tmp_path):
    """tools/model_trace.py, the model's refactor check: two runs of a case write the same bytes."""
    outputs = []
    for k in range(2):
        out = tmp_path / f"trace{k}.json"
        done = subprocess.run([sys.executable, "tools/model_trace.py", str(out), "--cases", "wrong"], cwd=ROOT,
                              env=dict(os.environ, PYTHONPATH=str(ROOT / "src")), capture_output=True, text=True,
                              timeout=300)
        assert done.returncode == 0, done.stderr[-2000:]
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1] and b"FALLBACK" in outputs[0] and b"SEARCH" in outputs[0]
