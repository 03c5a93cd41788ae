"""The README's own strategy is examples/my_search.py, in at most 30 lines, and the bench runs it as pasted."""

import ast
import re
from pathlib import Path

from ur10_catch.bench import results
from ur10_catch.bench.cli import main

ROOT = Path(__file__).resolve().parents[1]


def readme_example() -> str:
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    return next(b for b in blocks if "class RandomSearch" in b)


def test_readme_example_is_examples_my_search_in_at_most_30_lines():
    source = (ROOT / "examples" / "my_search.py").read_text()
    docstring = ast.get_docstring(ast.parse(source), clean=False)
    body = source.split('"""', 2)[2].lstrip("\n")
    assert docstring and body == readme_example()
    assert len(readme_example().strip().splitlines()) <= 30


def test_readme_commands_name_the_example_by_its_import_path():
    readme = (ROOT / "README.md").read_text()
    assert "--strategies greedy,my_search:RandomSearch" in readme
    assert "catch.launch strategy:=my_search:RandomSearch" in readme


def test_readme_example_pasted_into_a_module_catches_on_the_bench(tmp_path, monkeypatch):
    (tmp_path / "readme_search.py").write_text(readme_example())
    monkeypatch.syspath_prepend(str(tmp_path))
    out = tmp_path / "bench.json"
    assert main(["--strategies", "readme_search:RandomSearch", "--throws", "3", "--workers", "1",
                 "--no-progress", "--json", str(out)]) == 0
    records = results.read(out)["records"]
    assert [r["strategy"] for r in records] == ["readme_search:RandomSearch"] * 3
    assert all(r["caught"] for r in records)
