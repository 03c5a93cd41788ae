"""The launch files: every simulation arg reaches throw_sim from catch.launch too, documented, same default."""

import xml.etree.ElementTree as ET
from pathlib import Path

LAUNCH = Path(__file__).resolve().parents[1] / "launch"
LAUNCH_ONLY = {"rviz"}   # sim.launch's args for other nodes than throw_sim


def args(name: str) -> dict:
    return {a.get("name"): a for a in ET.parse(LAUNCH / name).getroot().findall("arg")}


def test_every_arg_is_documented():
    for name in ("sim.launch", "catch.launch", "coursework.launch"):
        for arg, element in args(name).items():
            assert element.get("doc"), f"{name}: arg {arg} has no doc="


def test_catch_launch_declares_every_sim_arg_with_the_same_default_and_passes_them_all():
    sim, catch = args("sim.launch"), args("catch.launch")
    for arg, element in sim.items():
        assert arg in catch, f"catch.launch does not take sim.launch's {arg}"
        assert catch[arg].get("default") == element.get("default"), arg
    include = ET.parse(LAUNCH / "catch.launch").getroot().find("include")
    assert include.get("pass_all_args") == "true"


def test_every_sim_arg_becomes_a_node_param():
    node = ET.parse(LAUNCH / "sim.launch").getroot().find("node[@name='throw_sim']")
    params = {p.get("name") for p in node.findall("param")} | {p.get("param") for p in node.findall("rosparam")}
    assert set(args("sim.launch")) - LAUNCH_ONLY == params


def test_rviz_opens_catch_rviz_on_loopback_from_every_launch_file():
    node = ET.parse(LAUNCH / "sim.launch").getroot().find("node[@name='rviz']")
    assert node.get("if") == "$(arg rviz)" and "rviz/catch.rviz" in node.get("args")
    assert node.find("env").get("value") == "$(optenv UR10_CATCH_LOOPBACK_PRELOAD)"
    passed = ET.parse(LAUNCH / "coursework.launch").getroot().find("include/arg[@name='rviz']")
    assert passed.get("value") == "$(arg rviz)" and args("coursework.launch")["rviz"].get("default") == "false"


def test_every_controller_arg_becomes_a_controller_param_and_strategy_options_stays_a_string():
    sim, catch = set(args("sim.launch")), args("catch.launch")
    node = ET.parse(LAUNCH / "catch.launch").getroot().find("node[@name='catch_controller']")
    params = {p.get("name"): p for p in node.findall("param")}
    assert set(catch) - sim - {"required"} == set(params)
    assert params["strategy_options"].get("type") == "str"   # "8" or "true" reaches the parser, not an int
    assert "module:Class" in catch["strategy"].get("doc") and catch["strategy_options"].get("default") == ""
