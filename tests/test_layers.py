"""The package's folders are layers: no import cycles, rospy only in ros/, and each layer imports
only the layers below it. Read from the sources with ``ast`` (nothing is imported), so a cycle dodged by an
import inside a function counts as well."""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "ur10_catch"
NAME = "ur10_catch"

# ROS 1's Python packages and the message packages: only ur10_catch.ros may import them (its .msg / .srv too).
ROS_MODULES = {"rospy", "roslaunch", "rostest", "rosgraph", "rosmaster", "rosbag", "rosparam", "rosnode",
               "rosservice", "roslib", "genpy", "actionlib", "message_filters", "tf", "tf2_ros", "tf2_msgs",
               "std_msgs", "std_srvs", "geometry_msgs", "sensor_msgs", "visualization_msgs",
               "robot_control_simulation", "ur10_catch.msg", "ur10_catch.srv"}

# What each layer folder must not import (the layers above it).
FORBIDDEN = {
    "robot": ("game", "strategies", "bench", "envs", "course", "viz", "grade"),
    "game": ("strategies", "bench", "envs", "course", "viz", "grade"),
    "strategies": ("bench", "envs", "course", "grade"),
    "course": ("strategies", "bench", "grade"),
    "viz": ("strategies", "bench", "envs", "course", "grade"),
    "bench": ("grade",),
    "envs": ("grade",),
    "ros": ("grade",),     # the grader is above ros/: it starts ROS graphs, nothing ROS starts it
}
LAYERS = ("robot", "game", "strategies", "bench", "envs", "course", "viz", "ros", "grade", "data")
TOP_LEVEL = ("config", "exceptions", "backports")

# Third-party modules an import inside a function may load: optional or heavy, loaded by the one use.
LAZY_THIRD_PARTY = {
    "numpy": "ur10_catch/__init__.py sets numpy's CPU-dispatch environment before numpy loads",
    "scipy": "backports' private least_squares helper, and the report's version list",
    "pybullet": "the report's version list",
    "ray": "the optional ray backend (requirements: ray only where it is used)",
    "gymnasium": "the optional environments",
    "matplotlib": "plots only",
    "PIL": "pictures only",
    "rospy": "ROS only, inside ros/",
}
LAZY_THIRD_PARTY.update({m: "ROS only, inside ros/" for m in ROS_MODULES})

# Imports of ur10_catch modules inside functions that remain, each with its reason (none dodges a cycle:
# test_no_import_cycles counts them): modules of an optional dependency, loaded by the one option that uses it.
LAZY_OWN = {
    ("bench/cli.py", "bench/plots.py"): "the plots need matplotlib: loaded by --plots only",
    ("bench/cli.py", "bench/recording.py"): "the recording needs PIL: loaded by --record only",
    ("grade/backends.py", "bench/ray_backend.py"): "the grader's Ray backend: loaded by --backend ray only",
}


@dataclass(frozen=True)
class Edge:
    """``source`` imports ``target`` (both paths relative to the package; a third-party target is its module
    name), at ``line``, inside a function or at module level."""

    source: str
    target: str
    line: int
    in_function: bool


def module_path(module: str) -> str | None:
    """The package-relative path of ur10_catch module ``module`` (dotted), None when it is not a source file."""
    parts = module.split(".")[1:]
    for candidate in ("/".join(parts) + ".py", "/".join(parts + ["__init__.py"])):
        if (PACKAGE / candidate).is_file():
            return candidate.lstrip("/")
    return None


def dotted(path: str) -> str:
    """The dotted module name of a package-relative path."""
    parts = [NAME] + path[:-3].split("/")
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def absolute(path: str, node: ast.ImportFrom) -> str:
    """The absolute module an ImportFrom in file ``path`` names (resolving ``.`` and ``..``)."""
    if node.level == 0:
        return node.module or ""
    package = dotted(path).split(".")
    if not path.endswith("__init__.py"):
        package = package[:-1]
    base = package[:len(package) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def targets(path: str, node) -> list:
    """The modules one import statement loads: a package file where it is ours, else the module's name."""
    if isinstance(node, ast.Import):
        names = [alias.name for alias in node.names]
    else:
        module = absolute(path, node)
        names = [f"{module}.{alias.name}" if module_path(f"{module}.{alias.name}") else module
                 for alias in node.names]
    out = []
    for name in names:
        if name.split(".")[0] == NAME and module_path(name):
            out.append(module_path(name))
        else:
            out.append(name)
    return sorted(set(out))


def edges_of(path: str) -> list:
    """Every import in the file at ``path``, with whether it sits inside a function."""
    tree = ast.parse((PACKAGE / path).read_text(), filename=path)
    found = []

    def visit(node, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                found.extend(Edge(path, t, child.lineno, in_function) for t in targets(path, child))
            visit(child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)))

    visit(tree, False)
    return found


def all_edges() -> list:
    return [e for p in sorted(PACKAGE.rglob("*.py")) for e in edges_of(p.relative_to(PACKAGE).as_posix())]


def own(edge: Edge) -> bool:
    """Whether the edge's target is a ur10_catch source file."""
    return edge.target.endswith(".py")


def cycles(edges: list) -> list:
    """The strongly connected components (Tarjan) of more than one module, or a module importing itself."""
    graph: dict = {}
    for e in edges:
        if own(e):
            graph.setdefault(e.source, set()).add(e.target)
            graph.setdefault(e.target, set())
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def connect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in graph[v]:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return found


def layer(path: str) -> str:
    """The layer folder of a package-relative path ('' for the top-level modules)."""
    return path.split("/")[0] if "/" in path else ""


EDGES = all_edges()


def test_the_graph_sees_relative_absolute_and_function_imports():
    """The parser itself: known edges of each kind are found (a broken resolver would pass every test)."""
    found = {(e.source, e.target, e.in_function) for e in EDGES}
    assert ("game/profiles.py", "config.py", False) in found                        # from ..config import
    assert ("strategies/__init__.py", "strategies/greedy.py", False) in found       # from .greedy import
    assert ("ros/conversions.py", "ur10_catch.msg", False) in found                 # absolute
    assert ("bench/ray_backend.py", "ray", True) in found                           # third party, in a function
    assert ("bench/cli.py", "bench/plots.py", True) in found                        # inside a function
    assert ("bench/worker.py", "bench/ray_backend.py", False) in found              # from . import module
    assert len({e.source for e in EDGES}) > 60


def test_no_import_cycles():
    assert cycles(EDGES) == []


def test_the_cycle_finder_finds_one():
    made = [Edge("a.py", "b.py", 1, False), Edge("b.py", "c.py", 1, True), Edge("c.py", "a.py", 1, False),
            Edge("c.py", "d.py", 1, False)]
    assert cycles(made) == [["a.py", "b.py", "c.py"]]


def test_only_ros_imports_ros():
    outside = [e for e in EDGES if layer(e.source) != "ros"
               and (e.target in ROS_MODULES or e.target.split(".")[0] in ROS_MODULES
                    or any(e.target.startswith(m + ".") or e.target == m for m in ROS_MODULES))]
    assert outside == []


def test_nothing_outside_ros_imports_ur10_catch_ros():
    outside = [e for e in EDGES if layer(e.source) != "ros" and own(e) and layer(e.target) == "ros"]
    assert outside == []


@pytest.mark.parametrize("low", sorted(FORBIDDEN))
def test_a_layer_imports_no_layer_above_it(low):
    wrong = [e for e in EDGES if layer(e.source) == low and own(e) and layer(e.target) in FORBIDDEN[low]]
    assert wrong == []


def test_top_level_modules_import_no_layer_folder():
    wrong = [e for e in EDGES if e.source[:-3] in TOP_LEVEL and own(e) and layer(e.target) in LAYERS]
    assert wrong == []


def test_imports_inside_functions_are_only_optional_heavy_deps_or_listed():
    """No ur10_catch import hides inside a function to dodge a cycle; the listed ones have their reason."""
    lazy = [e for e in EDGES if e.in_function]
    own_unlisted = [e for e in lazy if own(e) and (e.source, e.target) not in LAZY_OWN]
    foreign = [e for e in lazy if not own(e) and e.target.split(".")[0] not in LAZY_THIRD_PARTY
               and ".".join(e.target.split(".")[:2]) not in LAZY_THIRD_PARTY]
    assert own_unlisted == [] and foreign == []


def test_every_listed_lazy_import_still_exists():
    """The allowlist shrinks with the code: an entry no longer needed is an error, so it gets removed."""
    lazy = {(e.source, e.target) for e in EDGES if e.in_function and own(e)}
    assert set(LAZY_OWN) - lazy == set()
