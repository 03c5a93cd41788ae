"""One source for every default: the dataclasses. The launch files cannot import Python, so their
defaults are checked against the dataclasses here; ros/params.py reads its defaults from the dataclasses
(checked in its source: no second literal), and every way to run defaults to the course's profile."""

from __future__ import annotations

import ast
import inspect
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from ur10_catch.bench.options import BenchOptions
from ur10_catch.config import MOVE_BUDGET, CatchConfig, NoiseConfig
from ur10_catch.game.profiles import COURSEWORK
from ur10_catch.game.reach import Reach
from ur10_catch.game.sim_config import SimConfig
from ur10_catch.robot.motion_rules import PROFILE_RULES
from ur10_catch.strategies.model.aim import Aim
from ur10_catch.strategies.model.forward import Reading, ThrowSpace
from ur10_catch.strategies.model.strategy import ModelConfig

ROOT = Path(__file__).resolve().parents[1]
LAUNCH_FILES = sorted((ROOT / "launch").glob("*.launch")) + sorted(
    (ROOT / "compat" / "robot_control_simulation" / "launch").glob("*.launch"))
PARAMS = ROOT / "src" / "ur10_catch" / "ros" / "params.py"
EMPTY = ""   # a launch arg left empty: the profile's own value (the throw ranges, gravity) or no options



def params_source() -> ast.Module:
    return ast.parse(PARAMS.read_text())


class ParamsRecords:
    """ros/params.py's own records (SimNodeOptions, ControllerOptions) and constants, read from its source:
    the module imports rospy and the package's generated messages, which a plain venv has not."""

    NAMES = {"MOVE_BUDGET": MOVE_BUDGET}   # what params.py's defaults may name (imported there)

    def __init__(self):
        tree = params_source()
        self.constants = {t.id: self._literal(n.value) for n in tree.body if isinstance(n, ast.Assign)
                          for t in n.targets if isinstance(t, ast.Name)}
        self.records = {c.name: self._defaults(c) for c in tree.body if isinstance(c, ast.ClassDef)}

    @staticmethod
    def _literal(node):
        try:
            return ast.literal_eval(node)
        except ValueError:
            return None   # not a literal (e.g. SimConfig().profile.name)

    def _value(self, node):
        if isinstance(node, ast.Name):
            return self.NAMES[node.id]
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "field":
            factory = next(k.value.id for k in node.keywords if k.arg == "default_factory")
            return {"dict": {}, "list": [], "tuple": ()}[factory]
        return ast.literal_eval(node)

    def _defaults(self, cls: ast.ClassDef) -> dict:
        return {n.target.id: self._value(n.value) for n in cls.body if isinstance(n, ast.AnnAssign) and n.value}


def dataclass_defaults() -> dict:
    """Launch arg / node param name -> the dataclass default it must equal (params.py's mapping)."""
    sim, catch, noise, own = SimConfig(), CatchConfig(), NoiseConfig(), ParamsRecords()
    node, controller = own.records["SimNodeOptions"], own.records["ControllerOptions"]
    seed_random = own.constants["SEED_RANDOM"]
    return {
        "profile": sim.profile.name, "seed": seed_random if sim.seed is None else sim.seed,
        "robot": PROFILE_RULES if sim.motion_rules is None else sim.motion_rules.name,
        "catch_pause": sim.catch_pause_s,
        "distance_threshold": catch.distance_threshold_m, "angle_threshold": catch.angle_threshold_deg,
        "distance_only": catch.distance_only, "move_catches": catch.on_move,
        "distance_noise": noise.distance_m, "angle_noise": noise.angle_deg,
        "gui": node["gui"], "real_time": node["real_time"], "publish_rate": node["publish_rate_hz"],
        "reveal_throw": node["reveal_throw"], "joint_state_rate": node["joint_state_rate_hz"],
        "joint_order": node["joint_order"],
        "strategy": controller["strategy"], "throws": controller["throws"], "max_moves": controller["max_moves"],
        "home_selection": controller["home_selection"], "motion": controller["motion"],
        "wait_timeout": controller["wait_timeout_s"], "sim_ns": controller["sim_ns"],
        "strategy_options": EMPTY if not controller["strategy_options"] else controller["strategy_options"],
        **{name: EMPTY for name in ("throw_x_range", "throw_y_range", "throw_z_range", "speed_range",
                                    "down_angle_range", "lateral_angle_range", "gravity")},
    }


# Launch args with no dataclass counterpart: they start other nodes or steer roslaunch itself.
LAUNCH_ONLY = {"rviz": "opens RViz, another node", "required": "roslaunch's required= of the controller"}


def launch_value(text: str):
    """A launch file's text as the value a ROS param gets: true/false, a number, or the string."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def declared(path: Path) -> list:
    """(where, name, literal value) of every ``<arg default=...>`` and every literal ``<param value=...>``."""
    root = ET.parse(path).getroot()
    out = [(f"{path.name}: arg", a.get("name"), a.get("default")) for a in root.iter("arg")
           if a.get("default") is not None]
    out += [(f"{path.name}: param", p.get("name"), p.get("value")) for p in root.iter("param")
            if p.get("value") is not None and "$(" not in p.get("value")]
    return out


def test_the_launch_files_are_found():
    names = {p.name for p in LAUNCH_FILES}
    assert {"sim.launch", "catch.launch", "coursework.launch", "ur_robot_drivers.launch"} <= names


@pytest.mark.parametrize("path", LAUNCH_FILES, ids=lambda p: p.name)
def test_every_launch_default_equals_its_dataclass_default(path):
    defaults = dataclass_defaults()
    for where, name, text in declared(path):
        if name in LAUNCH_ONLY:
            continue
        assert name in defaults, f"{where} {name}: map it to its dataclass field in dataclass_defaults()"
        assert launch_value(text) == defaults[name], f"{where} {name}={text!r}, the dataclass says {defaults[name]!r}"


def test_the_launch_files_default_to_the_course_profile():
    sim = ET.parse(ROOT / "launch" / "sim.launch").getroot()
    assert sim.find("arg[@name='profile']").get("default") == COURSEWORK.name == SimConfig().profile.name


def literal_defaults_in_params() -> list:
    """Calls in ros/params.py that read a parameter with a literal default (a second source of a default)."""
    readers = {"_param", "_number", "_deviation", "_integer", "_flag", "_choice", "_strategy", "_pair"}
    found = []
    for node in ast.walk(params_source()):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in readers
                and len(node.args) >= 2 and isinstance(node.args[1], (ast.Constant, ast.List, ast.Tuple, ast.Dict))):
            found.append((node.lineno, node.func.id, ast.literal_eval(node.args[1])))
    return found


def test_params_read_their_defaults_from_the_dataclasses():
    assert literal_defaults_in_params() == []


def test_params_default_profile_is_sim_configs_not_a_second_literal():
    source = PARAMS.read_text()
    assigned = [n.value for n in ast.walk(ast.parse(source)) if isinstance(n, ast.Assign)
                and any(isinstance(t, ast.Name) and t.id == "DEFAULT_PROFILE" for t in n.targets)]
    assert len(assigned) == 1
    assert ast.get_source_segment(source, assigned[0]) == "SimConfig().profile.name"   # ast.unparse: 3.9 on


def test_every_way_to_run_defaults_to_the_course_profile():
    assert SimConfig().profile is COURSEWORK
    assert BenchOptions().sim.profile is COURSEWORK
    assert ModelConfig().profile is COURSEWORK


def test_the_env_defaults_to_the_course_profile():
    pytest.importorskip("gymnasium", reason="the env needs gymnasium (not on Debian 11's numpy, nor Noetic's)")
    from ur10_catch.envs.config import EnvConfig  # ur10_catch.envs registers the env with gymnasium
    assert EnvConfig().profile == COURSEWORK.name


def test_the_profile_taking_parts_default_to_the_course_profile_too():
    """Reach, Aim and the model's throw space and readings take the same default as SimConfig (one source:
    profiles.DEFAULT_PROFILE), so a part built without a profile never measures another model than the World."""
    for made in (Reach.__init__, Aim.__init__, ThrowSpace.__init__, Reading.of):
        assert inspect.signature(made).parameters["profile"].default is COURSEWORK, made


def test_the_move_budget_is_one_number():
    controller = ParamsRecords().records["ControllerOptions"]
    assert BenchOptions().max_moves == controller["max_moves"] == ModelConfig().max_moves == MOVE_BUDGET
