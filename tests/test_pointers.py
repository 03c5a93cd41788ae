"""Every pointer in the tree's prose points at something that exists.

- A dotted name of the package (``ur10_catch.game.world.World``, or ``strategies.model.fit`` written from inside
  it) in a docstring, a comment, a docs page, a launch file or the Makefile names a module and, past it, an
  attribute defined there: a module that moves takes its pointers with it.
- A reference to a section, written ``README, "Install"`` or ``docs/network.md, "Two machines"``, names a
  heading of that page.
- A generated page holds no absolute path of the machine that made it.

The tree is read as text and ``ast`` (nothing is imported), so the ROS modules are checked without rospy.
"""

from __future__ import annotations

import ast
import io
import re
import tokenize
from functools import lru_cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "ur10_catch"
SUBPACKAGES = sorted(p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file())
MODULE_NAMES = {p.stem for p in PACKAGE.rglob("*.py") if p.stem != "__init__"}
PROSE_DIRS = ("src", "docs", "launch", "tools", "compat", "native", "scripts", "examples", "tests", "env-hooks")
PROSE_SUFFIXES = (".py", ".md", ".launch", ".c", ".txt", ".xml", ".test", ".sh")
TOP_FILES = ("README.md", "Makefile", "CMakeLists.txt", "package.xml", "pyproject.toml")
STUDENT_PROGRAMS = ROOT / "tests" / "grading"      # course-style programs, some broken on purpose
GENERATED_MSGS = {"msg": ROOT / "msg", "srv": ROOT / "srv"}    # ur10_catch.msg / .srv: made by catkin

DOTTED = re.compile(r"(?<![\w./-])(ur10_catch(?:\.\w+)+|(?:" + "|".join(SUBPACKAGES) + r")(?:\.[A-Za-z_]\w*)+)")
FILE_SUFFIX = re.compile(r"\.(py|md|launch|json|ya?ml|txt|csv|xml|urdf|so|c|toml|sh|png|html|test|msg|srv|cfg)$")
SECTION = re.compile(r"\b(README(?:\.md)?|docs/[\w-]+\.md)[,:] \"([^\"]+)\"")
UNQUOTED_SECTION = re.compile(r"\bREADME(?:'s)? (?:section|profiles|pip install)\b|\bREADME[,:] (?!\")[A-Z]")


def prose_files() -> list:
    found = [ROOT / name for name in TOP_FILES if (ROOT / name).is_file()]
    for folder in PROSE_DIRS:
        found += [p for p in sorted((ROOT / folder).rglob("*")) if p.is_file() and p.suffix in PROSE_SUFFIXES
                  and STUDENT_PROGRAMS not in p.parents and "__pycache__" not in p.parts]
    return found


def prose_of(path: Path) -> str:
    """What a file says to its reader: a Python file's comments and docstrings, any other file whole."""
    text = path.read_text(errors="replace")
    if path.suffix != ".py":
        return text
    said = []
    for token in tokenize.generate_tokens(io.StringIO(text).readline):
        if token.type == tokenize.COMMENT or (token.type == tokenize.STRING and
                                              token.string.lstrip("rbuRBUf").startswith(('"""', "'''"))):
            said.append(token.string)
    return "\n".join(said)


def bound_names(path: Path) -> set:
    """Names a Python file binds (parameters, assignments): ``ros.rounds`` there is a variable's field."""
    if path.suffix != ".py":
        return set()
    tree = ast.parse(path.read_text())
    names = {a.arg for a in ast.walk(tree) if isinstance(a, ast.arg)}
    return names | {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}


@lru_cache(maxsize=None)
def defined_in(path: Path) -> dict:
    """{name: the class node or None} of what a module defines or imports at its top level."""
    names = {}
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = node
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            names[node.name] = None
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            names.update({t.id: None for t in targets if isinstance(t, ast.Name)})
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names.update({(a.asname or a.name).split(".")[0]: None for a in node.names})
    return names


def class_members(node: ast.ClassDef) -> set:
    members = set()
    for item in node.body:
        if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            members.add(item.name)
        elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
            members.add(item.target.id)
        elif isinstance(item, ast.Assign):
            members.update(t.id for t in item.targets if isinstance(t, ast.Name))
    return members


def resolves(dotted: str) -> bool:
    """Whether ``dotted`` (with or without ``ur10_catch.``) names a module of the package, and past it an
    attribute of that module (a class's member one level further)."""
    parts = dotted.split(".")
    if parts[0] == "ur10_catch":
        parts = parts[1:]
    if parts and parts[0] in GENERATED_MSGS:
        return len(parts) == 1 or (GENERATED_MSGS[parts[0]] / f"{parts[1]}.{parts[0]}").is_file()
    folder = PACKAGE
    while parts and (folder / parts[0] / "__init__.py").is_file():
        folder, parts = folder / parts[0], parts[1:]
    if parts and (folder / f"{parts[0]}.py").is_file():
        module, parts = folder / f"{parts[0]}.py", parts[1:]
    else:
        module = folder / "__init__.py"
    if not parts:
        return True
    names = defined_in(module)
    if parts[0] not in names:
        return False
    node = names[parts[0]]
    return len(parts) == 1 or node is None or parts[1] in class_members(node)


def pointers(path: Path) -> list:
    """The dotted package names ``path`` says, but for a name of the same first word it binds in code and
    relative names whose next word is no module of the package (``ros.records``: a field, not a pointer)."""
    bound = bound_names(path)
    found = []
    for match in DOTTED.finditer(prose_of(path)):
        name = FILE_SUFFIX.sub("", match.group(1))
        parts = name.split(".")
        relative = parts[0] != "ur10_catch"
        if len(parts) < 2 or relative and (parts[0] in bound or parts[1] not in MODULE_NAMES | set(SUBPACKAGES)):
            continue
        found.append(name)
    return found


def test_the_resolver_tells_a_moved_module_from_a_present_one():
    assert resolves("ur10_catch.game.world.World") and resolves("strategies.model.fit")
    assert resolves("ur10_catch.grade.sandbox.UID_BASE") and resolves("ur10_catch.msg")
    assert not resolves("strategies.posterior") and not resolves("ur10_catch.game.world.NoSuchThing")
    assert not resolves("ur10_catch.game.world.World.no_such_method")


@pytest.mark.parametrize("path", prose_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_dotted_name_in_the_prose_resolves(path):
    broken = sorted({name for name in pointers(path) if not resolves(name)})
    assert not broken, f"{path.relative_to(ROOT)} names what does not exist: {broken}"


def headings(page: Path) -> set:
    text = re.sub(r"^```.*?^```", "", page.read_text(), flags=re.S | re.M)
    return {h.strip() for h in re.findall(r"^#+\s+(.*)$", text, flags=re.M)}


@pytest.mark.parametrize("path", prose_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_section_named_is_a_heading_of_its_page(path):
    text = path.read_text(errors="replace")
    broken = []
    for page, heading in SECTION.findall(text):
        target = ROOT / ("README.md" if page.startswith("README") else page)
        if not target.is_file() or heading not in headings(target):
            broken.append(f'{page}, "{heading}"')
    broken += [m.group(0) for m in UNQUOTED_SECTION.finditer(text)]
    assert not broken, (f"{path.relative_to(ROOT)} sends the reader to sections that do not exist (or are "
                        f"not named as PAGE, \"Heading\"): {broken}")


def test_generated_docs_hold_no_path_of_the_machine_that_made_them():
    text = (ROOT / "docs" / "benchmarks.md").read_text()
    absolute = re.findall(r"(?<![\w.:/])/(?:work|home|root|srv|tmp|opt)/[\w./-]+", text)
    assert not absolute, f"docs/benchmarks.md holds absolute paths: {sorted(set(absolute))}"
