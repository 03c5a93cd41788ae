"""tools/: one speed command whose subcommands are the measurements, the ROS floor's figure parsing, and the
comparisons across checkouts, which run a tree's tools/ or, in a tree from before tools/, its package's module."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parents[1] / "tools"   # on sys.path: conftest.py puts it there
import compare_targets  # noqa: E402
import speed  # noqa: E402
from measure import moves  # noqa: E402
from measure.ros_floor import FIGURE, _ms_per_call  # noqa: E402

NEEDS_ROSPY = {"tf"}   # imports rospy and tf2_ros on import


def test_help_lists_every_subcommand():
    out = subprocess.run([sys.executable, str(TOOLS / "speed.py"), "--help"], capture_output=True, text=True,
                         check=True).stdout
    assert list(speed.SUBCOMMANDS) == ["moves", "latency", "profile", "ipc", "ros-floor", "tf", "env", "errors"]
    for name, (_, what) in speed.SUBCOMMANDS.items():
        assert f"  {name:10s} {what}" in out


@pytest.mark.parametrize("name", list(speed.SUBCOMMANDS))
def test_each_subcommand_is_its_module_s_main_with_its_own_options(name, capsys):
    if name in NEEDS_ROSPY and importlib.util.find_spec("rospy") is None:
        pytest.skip("needs rospy")
    if name == "env" and importlib.util.find_spec("gymnasium") is None:
        pytest.skip("needs gymnasium")
    with pytest.raises(SystemExit) as exit_:
        speed.main([name, "--help"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.startswith(f"usage: python tools/speed.py {name} ")


def test_an_unknown_subcommand_is_refused(capsys):
    with pytest.raises(SystemExit) as exit_:
        speed.main(["nothing"])
    assert exit_.value.code == 2 and "invalid choice: 'nothing'" in capsys.readouterr().err


def test_the_floor_client_s_figure_is_found_past_rospy_s_shutdown_error():
    """Debian 11's rospy 1.15 on Python 3.9 prints an error after the client's figure as it shuts down."""
    log = (f"{FIGURE} 0.1234\nException in thread Thread-3:\n"
           "AttributeError: 'Thread' object has no attribute 'isAlive'\n")
    assert _ms_per_call(log) == 0.1234
    with pytest.raises(RuntimeError, match="printed no figure"):
        _ms_per_call("AttributeError: 'Thread' object has no attribute 'isAlive'")


def test_the_floor_s_server_and_client_are_the_speed_command_again():
    from measure import ros_floor
    assert ros_floor.COMMAND[1:] == (str(TOOLS / "speed.py"), "ros-floor")


def old_tree(tmp_path: Path) -> Path:
    """A checkout from before tools/: the package's modules only."""
    (tmp_path / "old" / "src" / "ur10_catch").mkdir(parents=True)
    return tmp_path / "old"


def test_moves_compare_runs_a_tree_s_tool_or_an_old_tree_s_module(tmp_path):
    root = TOOLS.parent
    command, path = moves.child_command(root)
    assert "from measure.moves import measure_speed" in command[-1]
    assert path.split(":") == [str(root / "src"), str(root / "tools")]
    command, path = moves.child_command(old_tree(tmp_path))
    assert "from ur10_catch.bench.speed import measure_speed" in command[-1]
    assert path == str(tmp_path / "old" / "src")


def test_compare_targets_runs_a_tree_s_tool_or_an_old_tree_s_module(tmp_path):
    assert compare_targets.targets_command(str(TOOLS.parent)) == [sys.executable, str(TOOLS / "targets.py")]
    assert compare_targets.targets_command(str(old_tree(tmp_path))) == [sys.executable, "-m",
                                                                        "ur10_catch.bench.targets"]


@pytest.mark.parametrize("tool", ["scaling", "targets", "lookahead"])
def test_the_other_tools_run_by_path(tool):
    out = subprocess.run([sys.executable, str(TOOLS / f"{tool}.py"), "--help"], capture_output=True, text=True,
                         check=True).stdout
    assert out.startswith(f"usage: python tools/{tool}.py ")
