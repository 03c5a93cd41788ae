"""The package as the three install ways see it: one version, every subpackage and resource installed, every
import a declared dependency (package.xml's rosdep keys, pyproject.toml's requirements)."""

from __future__ import annotations

import ast
import importlib.util
import re
import sys
import sysconfig
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import ur10_catch
from ur10_catch.course import urscript
from ur10_catch.robot import bullet

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "ur10_catch"

# Third-party imports of src/ (top-level module) -> the rosdep key that provides them. ROS's own packages are
# keys under their package names. gymnasium and ray have no rosdep key (pip's, see package.xml).
ROSDEP_KEYS = {
    "numpy": "python3-numpy", "scipy": "python3-scipy", "pybullet": "python3-pybullet-pip",
    "pybullet_utils": "python3-pybullet-pip", "lark": "python3-lark-parser", "yaml": "python3-yaml",
    "tqdm": "python3-tqdm", "matplotlib": "python3-matplotlib", "mpl_toolkits": "python3-matplotlib",
    "PIL": "python3-pil",
    "rospy": "rospy", "roslaunch": "roslaunch", "rosgraph": "rospy", "rosmaster": "rospy", "rosbag": "rosbag",
    "std_msgs": "std_msgs", "std_srvs": "std_srvs", "geometry_msgs": "geometry_msgs",
    "sensor_msgs": "sensor_msgs", "visualization_msgs": "visualization_msgs", "tf2_ros": "tf2_ros",
    "tf2_msgs": "tf2_msgs",
    "robot_control_simulation": "robot_control_simulation",
    "ur_dashboard_msgs": "ur_dashboard_msgs",      # the driver's, or compat/'s copy where it is missing
    "ur_msgs": "ur_msgs",
}
PIP_ONLY = {"gymnasium", "ray"}
# pyproject.toml's distribution names of the same imports
PIP_NAMES = {"numpy": "numpy", "scipy": "scipy", "pybullet": "pybullet", "pybullet_utils": "pybullet", "lark": "lark",
             "yaml": "PyYAML", "tqdm": "tqdm", "matplotlib": "matplotlib", "mpl_toolkits": "matplotlib",
             "PIL": "pillow", "gymnasium": "gymnasium", "ray": "ray"}


def third_party_imports(folder: Path, skip: Path | None = None) -> set:
    """Top-level names imported anywhere under ``folder`` (but ``skip``) that are neither the standard library
    nor ours."""
    names = set()
    for path in folder.rglob("*.py"):
        if skip is not None and skip in path.parents:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split(".")[0])
    return {n for n in names if n not in ("ur10_catch", "__future__") and not is_stdlib(n)}


def is_stdlib(name: str) -> bool:
    """Whether ``name`` is a module of the standard library: sys.stdlib_module_names from Python 3.10; before,
    a module built in or found in the interpreter's own library folder (outside site- and dist-packages)."""
    if hasattr(sys, "stdlib_module_names"):
        return name in sys.stdlib_module_names
    if name in sys.builtin_module_names:
        return True
    spec = importlib.util.find_spec(name)
    if spec is None or spec.origin is None:
        return False
    if spec.origin in ("built-in", "frozen"):
        return True
    origin = Path(spec.origin).resolve()
    library = {Path(sysconfig.get_paths()[key]).resolve() for key in ("stdlib", "platstdlib")}
    return (any(folder in origin.parents for folder in library)
            and not {"site-packages", "dist-packages"} & set(origin.parts))


def package_xml_keys(path: Path = ROOT / "package.xml") -> set:
    root = ET.parse(path).getroot()
    return {e.text.strip() for e in root if e.tag.endswith("depend")}


def pyproject_requirements() -> set:
    """The distribution names in pyproject.toml's [project] dependencies and its extras."""
    text = (ROOT / "pyproject.toml").read_text()
    project = text[text.index("[project]"):text.index("[project.scripts]")]
    return {m.group(1) for m in re.finditer(r'"([A-Za-z0-9_.-]+)\s*(?:[<>=!~;\[]|")', project)}


def test_one_version_for_catkin_and_pip():
    assert ET.parse(ROOT / "package.xml").getroot().findtext("version") == ur10_catch.__version__
    assert 'dynamic = ["version"]' in (ROOT / "pyproject.toml").read_text()


def test_setup_installs_every_subpackage():
    import setuptools
    found = set(setuptools.find_packages(str(ROOT / "src")))
    on_disk = {".".join(p.parent.relative_to(ROOT / "src").parts) for p in PACKAGE.rglob("__init__.py")}
    assert found == on_disk and "ur10_catch.bench" in found and "ur10_catch.envs" in found


def test_every_resource_is_package_data():
    """Files the code opens at run time live in the package and are listed as its data in setup.py."""
    setup_py = (ROOT / "setup.py").read_text()
    for resource in (bullet.URDF_PATH, urscript.GRAMMAR_PATH):
        assert resource.is_file() and PACKAGE in resource.parents, resource
        package = ".".join(("ur10_catch", *resource.parent.relative_to(PACKAGE).parts))
        assert re.search(rf'"{re.escape(package)}": \[[^]]*"(\*{resource.suffix}|{resource.name})"', setup_py), resource


def test_the_ros_urdf_is_the_package_copy():
    """robot_description (launch/sim.launch: urdf/ur10.urdf) and the simulation load the same file."""
    assert (ROOT / "urdf" / "ur10.urdf").resolve() == bullet.URDF_PATH
    assert "src/ur10_catch/data/ur10.urdf" in (ROOT / "CMakeLists.txt").read_text()


def test_package_xml_names_every_import_by_its_rosdep_key():
    keys = package_xml_keys()
    imported = third_party_imports(PACKAGE)
    assert imported - PIP_ONLY <= set(ROSDEP_KEYS), f"no rosdep key known for {imported - PIP_ONLY - set(ROSDEP_KEYS)}"
    missing = {ROSDEP_KEYS[n] for n in imported - PIP_ONLY} - keys
    assert not missing, f"package.xml does not depend on {missing}"


def test_pyproject_requires_every_import_outside_ros():
    core = third_party_imports(PACKAGE, skip=PACKAGE / "ros")
    unknown = core - set(PIP_NAMES)
    assert not unknown, f"no pip name known for {unknown}"
    assert {PIP_NAMES[n] for n in core} <= pyproject_requirements()


@pytest.mark.parametrize("module", ["numpy", "scipy", "pybullet", "lark", "gymnasium"])
def test_pyproject_gives_every_dependency_a_lower_bound(module):
    text = (ROOT / "pyproject.toml").read_text()
    assert re.search(rf'"{PIP_NAMES[module]}>=[0-9]', text), module


def _imported_modules(path: Path) -> set:
    """The modules ``path`` imports, absolute (relative imports resolved against its package)."""
    package = ".".join(path.relative_to(ROOT / "src").with_suffix("").parts[:-1])
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = ".".join(package.split(".")[:len(package.split(".")) - node.level + 1]) if node.level else ""
            found.add(".".join(p for p in (base, node.module or "") if p))
    return found


def test_the_measuring_instruments_are_not_installed():
    """tools/ (the instruments, package measure) is the checkout's: src/ never imports it, and outside ros/
    nothing imports ros/ (its tools import the package, not the other way)."""
    for path in PACKAGE.rglob("*.py"):
        modules = _imported_modules(path)
        assert not {m for m in modules if m.split(".")[0] in ("measure", "tools", "speed")}, path
        if PACKAGE / "ros" not in path.parents:
            assert not {m for m in modules if m.startswith("ur10_catch.ros")}, path
    text = (ROOT / "pyproject.toml").read_text()
    scripts = text[text.index("[project.scripts]"):].split("\n\n")[0].splitlines()[1:]
    assert scripts and all(re.fullmatch(r'[\w-]+ = "ur10_catch[\w.]*:\w+"', line) for line in scripts), scripts
    assert not re.search(r"\btools\b", (ROOT / "setup.py").read_text())
