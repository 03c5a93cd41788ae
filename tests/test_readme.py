"""The README's example strategy is the file in examples/, and it runs and catches as shown."""

import ast
import re
from pathlib import Path

from ur10_catch.arm import InProcessArm
from ur10_catch.config import SimConfig
from ur10_catch.runner import run_throws
from ur10_catch.world import World

ROOT = Path(__file__).resolve().parents[1]


def readme_example() -> str:
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    return next(b for b in blocks if "class PatternSearch" in b)


def test_readme_example_is_examples_my_strategy():
    source = (ROOT / "examples" / "my_strategy.py").read_text()
    docstring = ast.get_docstring(ast.parse(source), clean=False)
    body = source.split('"""', 2)[2].lstrip("\n")
    assert docstring and body == readme_example()


def test_readme_example_catches_in_process():
    namespace = {"__name__": "readme_example"}
    exec(compile(readme_example(), "README.md", "exec"), namespace)
    records = run_throws(namespace["PatternSearch"](), InProcessArm(World(SimConfig(seed=1))), throws=3,
                         max_moves=300, log=lambda line: None)
    assert sum(r.caught for r in records) == 3
