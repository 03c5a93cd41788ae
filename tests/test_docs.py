"""The README and docs/ stay true to the tree: size, links, commands, launch args, tables and the layer diagram.

Each check reads the Markdown as text and the tree as files, so a renamed module, launch arg, make target,
tool or topic fails here rather than in a user's shell.
"""

from __future__ import annotations

import ast
import importlib.util
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = ROOT / "docs"
SRC = ROOT / "src"
ROS = SRC / "ur10_catch" / "ros"
MAX_README_LINES = 300
LAUNCH_DIRS = {"ur10_catch": ROOT / "launch", "robot_control_simulation": ROOT / "compat" /
               "robot_control_simulation" / "launch"}


def pages() -> list:
    """The README and every page of docs/ (docs/benchmarks.md, generated, included)."""
    return [README, *sorted(DOCS.glob("*.md"))]


def page_ids() -> list:
    return [str(p.relative_to(ROOT)) for p in pages()]


def code_of(text: str) -> list:
    """The commands of a page: each fenced block's lines (continuations joined, comments dropped) and each
    inline code span."""
    found = []
    for block in re.findall(r"^```[^\n]*\n(.*?)^```", text, flags=re.S | re.M):
        for line in block.replace("\\\n", " ").splitlines():
            found.append(re.sub(r"\s#\s.*$", "", line))
    prose = re.sub(r"^```[^\n]*\n.*?^```", "", text, flags=re.S | re.M)
    found.extend(re.findall(r"`([^`\n]+)`", prose))
    return found


# ---- size and links ------------------------------------------------------------------------------------

def test_readme_is_at_most_300_lines():
    lines = len(README.read_text().splitlines())
    assert lines <= MAX_README_LINES, f"README.md has {lines} lines; move detail into docs/"


def relative_links(text: str) -> list:
    """The targets of Markdown links and images that are not URLs or bare anchors, anchors cut off."""
    targets = re.findall(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", text)
    return [t.split("#", 1)[0] for t in targets if not re.match(r"[a-z]+:", t) and not t.startswith("#")]


@pytest.mark.parametrize("page", pages(), ids=page_ids())
def test_every_relative_link_points_at_a_file(page):
    broken = [t for t in relative_links(page.read_text()) if not (page.parent / t).exists()]
    assert not broken, f"{page.relative_to(ROOT)} links to missing files: {broken}"


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors(page: Path) -> set:
    text = re.sub(r"^```.*?^```", "", page.read_text(), flags=re.S | re.M)
    return {slug(h) for h in re.findall(r"^#+\s+(.*)$", text, flags=re.M)}


@pytest.mark.parametrize("page", pages(), ids=page_ids())
def test_every_anchor_of_a_relative_link_is_a_heading_there(page):
    links = re.findall(r"\]\(([^)\s#]*)#([^)\s]+)\)", page.read_text())
    broken = [f"{t}#{a}" for t, a in links if not re.match(r"[a-z]+:", t)
              and (page.parent / t if t else page).is_file() and a not in anchors(page.parent / t if t else page)]
    assert not broken, f"{page.relative_to(ROOT)} links to headings that do not exist: {broken}"


def test_every_docs_page_is_linked_from_the_readme():
    linked = {(ROOT / t).resolve() for t in relative_links(README.read_text())}
    unlinked = [p.name for p in sorted(DOCS.glob("*.md")) if p.resolve() not in linked]
    assert not unlinked, f"docs pages the README does not link to: {unlinked}"


# ---- commands ------------------------------------------------------------------------------------------

def launch_args(path: Path) -> set:
    """The names of a launch file's own <arg>s (top level: those a caller may set)."""
    return {arg.get("name") for arg in ET.parse(path).getroot().findall("arg")}


def launch_commands(text: str) -> list:
    """(package, launch file, [arg names]) of every `PACKAGE FILE.launch name:=value ...` in the code."""
    found = []
    for line in code_of(text):
        for match in re.finditer(r"\b(ur10_catch|robot_control_simulation)\s+([\w-]+\.launch)\b((?:\s+\S+)*)",
                                 line):
            names = re.findall(r"(?:^|\s)([A-Za-z_]\w*):=", match.group(3))
            found.append((match.group(1), match.group(2), names))
    return found


def test_the_launch_command_finder_sees_the_readme_commands():
    found = launch_commands(README.read_text())
    assert ("ur10_catch", "catch.launch", ["throws", "seed"]) in found
    assert len(found) >= 8


@pytest.mark.parametrize("page", pages(), ids=page_ids())
def test_every_roslaunch_names_a_launch_file_and_args_it_declares(page):
    problems = []
    for package, name, args in launch_commands(page.read_text()):
        path = LAUNCH_DIRS[package] / name
        if not path.is_file():
            problems.append(f"{package} {name}: no such launch file")
            continue
        unknown = sorted(set(args) - launch_args(path))
        if unknown:
            problems.append(f"{package} {name}: no arg {', '.join(unknown)}")
    assert not problems, f"{page.relative_to(ROOT)}: " + "; ".join(problems)


def module_exists(dotted: str) -> bool:
    """Whether ``python -m dotted`` finds a module or package under src/."""
    base = SRC.joinpath(*dotted.split("."))
    return base.with_suffix(".py").is_file() or (base / "__main__.py").is_file()


@pytest.mark.parametrize("page", pages(), ids=page_ids())
def test_every_python_m_names_a_module_under_src(page):
    modules = re.findall(r"python3?\s+-m\s+(ur10_catch(?:\.\w+)*)", page.read_text())
    missing = sorted({m for m in modules if not module_exists(m)})
    assert not missing, f"{page.relative_to(ROOT)} runs modules that do not exist: {missing}"


@pytest.mark.parametrize("page", pages(), ids=page_ids())
def test_every_python_tools_names_a_file_in_tools(page):
    tools = re.findall(r"python3?\s+tools/([\w-]+\.py)", page.read_text())
    missing = sorted({t for t in tools if not (ROOT / "tools" / t).is_file()})
    assert not missing, f"{page.relative_to(ROOT)} runs tools that do not exist: {missing}"


def make_targets() -> set:
    """The Makefile's targets: every name before a ':' at the start of a rule line."""
    text = (ROOT / "Makefile").read_text()
    return set(re.findall(r"^([A-Za-z][\w-]*)\s*:(?!=)", text, flags=re.M))


@pytest.mark.parametrize("page", pages(), ids=page_ids())
def test_every_make_target_exists(page):
    targets = {t for line in code_of(page.read_text()) for t in re.findall(r"(?:^|[\s(])make\s+([a-z][\w-]*)", line)}
    missing = sorted(targets - make_targets())
    assert not missing, f"{page.relative_to(ROOT)} names make targets the Makefile lacks: {missing}"


# ---- the README's tables against src/ur10_catch/ros/ ------------------------------------------------------

def ros_strings() -> set:
    """Every string literal of src/ur10_catch/ros/ (names of topics, services and params are among them)."""
    found = set()
    for path in ROS.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                found.add(node.value)
    return found


def table_names(text: str) -> list:
    """The `/topic`, `/service` and `~param` names in the first cell of the page's table rows."""
    names = []
    for row in re.findall(r"^\|([^|\n]*)\|", text, flags=re.M):
        names.extend(re.findall(r"`([~/][\w/]+)`", row))
    return names


def used_in_ros(name: str, strings: set) -> bool:
    """Whether the code names ``name`` as given, or relative to its node (``~x``, ``x``, ``/throw_sim/x``)."""
    bare = name.lstrip("~/")
    node_relative = bare.split("/", 1)[1] if bare.startswith("throw_sim/") else None
    candidates = {name, bare, "/" + bare, "~" + bare}
    if node_relative:
        candidates |= {"~" + node_relative, node_relative}
    return bool(candidates & strings)


def test_the_readme_tables_hold_the_interface():
    names = table_names(README.read_text())
    for expected in ("/distance_error", "/move_j_pose", "~profile", "~strategy", "~gravity"):
        assert expected in names


def test_every_topic_service_and_param_of_the_readme_tables_is_used_in_ros():
    strings = ros_strings()
    unused = [n for n in table_names(README.read_text()) if not used_in_ros(n, strings)]
    assert not unused, f"the README's tables name what src/ur10_catch/ros/ never uses: {unused}"


# ---- the layers ----------------------------------------------------------------------------------------

def architecture_tool():
    spec = importlib.util.spec_from_file_location("architecture_tool", ROOT / "tools" / "architecture.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_layer_diagram_is_the_one_generated_from_the_code():
    tool = architecture_tool()
    page = (DOCS / "architecture.md").read_text()
    assert tool.page_block(page) == tool.block(), "docs/architecture.md is stale: python tools/architecture.py --write"


def test_the_generator_sees_function_level_imports(tmp_path):
    tool = architecture_tool()
    module = tmp_path / "ur10_catch" / "game" / "late.py"
    module.parent.mkdir(parents=True)
    module.write_text("def f():\n    from ..robot import kinematics\n    from . import world\n")
    tool.PACKAGE = tmp_path / "ur10_catch"
    assert tool.imported_modules(module) >= {"ur10_catch.robot.kinematics", "ur10_catch.game.world"}
    assert tool.layer("ur10_catch.config") == "base"


def test_only_the_ros_layer_imports_rospy():
    tool = architecture_tool()
    offenders = []
    for path in sorted((SRC / "ur10_catch").rglob("*.py")):
        if ROS in path.parents:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
            if any(n == "rospy" or n.startswith("rospy.") for n in names):
                offenders.append(tool.module_name(path))
    assert not offenders, f"rospy imported outside ros/: {offenders}"


# ---- each documented command line answers --help and knows its flags -------------------------------------

# A command: `python -m` with a module of the package, or `python tools/X.py` (with the tool's subcommand,
# if it takes one), then its words up to a shell operator or the end.
COMMAND = re.compile(r"python3?\s+(-m\s+ur10_catch(?:\.\w+)*|tools/[\w-]+\.py)((?:\s+[^\s|&;<>`]+)*)")
SUBCOMMAND_TOOLS = {"tools/speed.py"}
GENERATED = {"ur10_catch.msg", "ur10_catch.srv"}   # the workspace's messages: a sourced shell has them


def documented_commands() -> dict:
    """{(program, subcommand or ''): the --flags written after it anywhere in the README and docs/}."""
    found: dict = {}
    for page in pages():
        for line in code_of(page.read_text()):
            for program, words in COMMAND.findall(line):
                program, words = re.sub(r"\s+", " ", program), words.split()
                sub = words[0] if program in SUBCOMMAND_TOOLS and words and not words[0].startswith("-") else ""
                words = [w.strip("[]") for w in words]                         # [--optional] in a synopsis
                flags = {w.split("=")[0] for w in words if re.fullmatch(r"--[a-z][\w-]*(=.*)?", w)}
                found.setdefault((program, sub), set()).update(flags)
    return found


COMMANDS = documented_commands()


def test_the_command_finder_sees_the_docs_commands():
    assert ("-m ur10_catch.bench", "") in COMMANDS and "--sweep" in COMMANDS[("-m ur10_catch.bench", "")]
    assert ("tools/speed.py", "moves") in COMMANDS and ("tools/targets.py", "") in COMMANDS


@pytest.mark.parametrize("program, sub", sorted(COMMANDS), ids=[" ".join(filter(None, k)) for k in sorted(COMMANDS)])
def test_every_documented_command_answers_help_with_its_flags(program, sub):
    """Run as the docs show it, with --help: it must start (imports, argument parser) and list every flag
    the docs pass it. A ROS adapter that needs the workspace's messages is checked by the rostests instead."""
    import os
    import subprocess
    import sys
    argv = [sys.executable, *program.split(), *([sub] if sub else []), "--help"]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")]))
    done = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    missing = re.search(r"No module named '([\w.]+)'", done.stderr) if done.returncode != 0 else None
    if missing and not missing.group(1).startswith("ur10_catch") or missing and missing.group(1) in GENERATED:
        pytest.skip(f"{program} needs {missing.group(1)} (ROS, gymnasium or ray), not installed here")
    assert done.returncode == 0, done.stderr[-2000:]
    unknown = sorted(f for f in COMMANDS[(program, sub)] if f not in done.stdout)
    assert not unknown, f"{program} {sub}: the docs pass flags its --help does not list: {unknown}"
