"""The UR driver's message types as compat/ has them: their md5 sums are the driver's, so a program built
against the real ur_dashboard_msgs / ur_msgs talks to ur10_catch's nodes; and make setup links a copy only
where the machine lacks the real package (compat/link-into-workspace.sh).

The expected sums are not computed from our files: they are those published in rosserial's headers generated
from the driver's packages (getMD5() of each class), and for IsInRemoteControl, which those headers lack,
the sum genmsg computes from the driver's definition written out below.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SETUP = ROOT / "build" / "ws" / "devel" / "setup.bash"
LINK = ROOT / "compat" / "link-into-workspace.sh"
EMPTY = "d41d8cd98f00b204e9800998ecf8427e"      # the md5 of nothing: a request without fields

PUBLISHED = {
    "ur_dashboard_msgs/RobotMode": "73b72d58742c4889c47118411b03a3b4",
    "ur_dashboard_msgs/SafetyMode": "5da08725a63d4237bad689481131a84b",
    "ur_dashboard_msgs/ProgramState": "0cf2a8b9397741f9e4ac8b71fd354966",
    "ur_dashboard_msgs/AddToLog": ("5f003d6bcc824cbd51361d66d8e4f76c", "65799ee96af2388b8938f25b419f5c8d"),
    "ur_dashboard_msgs/GetLoadedProgram": (EMPTY, "0193dad3cdb834b9f37e420a88468ebe"),
    "ur_dashboard_msgs/GetProgramState": (EMPTY, "522d35a6f2ebd9702cb1e33489e1aa96"),
    "ur_dashboard_msgs/GetRobotMode": (EMPTY, "ef94c03da2e53bb8c576236bb003fe8a"),
    "ur_dashboard_msgs/GetSafetyMode": (EMPTY, "42900ff79a0c74f885536dc5add71b7e"),
    "ur_dashboard_msgs/IsProgramRunning": (EMPTY, "290f0cb02c3a44353957f0a92f954209"),
    "ur_dashboard_msgs/IsProgramSaved": (EMPTY, "e922e4e4f5e4157c23417860c8b2336a"),
    "ur_dashboard_msgs/Load": ("030824f52a0628ead956fb9d67e66ae9", "65799ee96af2388b8938f25b419f5c8d"),
    "ur_dashboard_msgs/Popup": ("5f003d6bcc824cbd51361d66d8e4f76c", "65799ee96af2388b8938f25b419f5c8d"),
    "ur_dashboard_msgs/RawRequest": ("6490a46152f373285fe18f491ed93702", "d7e708f879c94bb931716d8f4f130f30"),
    "ur_msgs/SetSpeedSliderFraction": ("64134244ab4dfc72a3406fe06d580274", "358e233cde0c8a8bcfea4ce193f8fc15"),
    "ur_msgs/SetPayload": ("6a2cd594b640cc49946d268b22a837bd", "358e233cde0c8a8bcfea4ce193f8fc15"),
    "ur_msgs/SetIO": ("85200c86fbe60ea3e047bae3d6574bfd", "358e233cde0c8a8bcfea4ce193f8fc15"),
}
# The driver's IsInRemoteControl.srv, its fields as the driver defines them.
IS_IN_REMOTE_CONTROL = "---\nstring answer\nbool in_remote_control\nbool success\n"

SUMS = """
import genmsg, genmsg.msg_loader as loader, importlib, json, sys
types = json.loads(sys.argv[1])
out = {}
for name in types:
    package, kind = name.split("/")
    for module in ("msg", "srv"):
        try:
            found = getattr(importlib.import_module(f"{package}.{module}"), kind, None)
        except ModuleNotFoundError:       # ur_msgs' copy holds services only
            found = None
        if found is not None:
            break
    out[name] = found._md5sum if module == "msg" else [found._request_class._md5sum, found._response_class._md5sum,
                                                       found._md5sum]
context = genmsg.MsgContext.create_default()
spec = loader.load_srv_from_string(context, sys.argv[2], "ur_dashboard_msgs/IsInRemoteControl")
out["IsInRemoteControl written out"] = genmsg.compute_md5(context, spec)
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def generated() -> dict:
    """The md5 sums of the classes the workspace generated from compat/'s definitions."""
    if not SETUP.is_file():
        pytest.skip("needs the catkin workspace (make setup)")
    types = [*PUBLISHED, "ur_dashboard_msgs/IsInRemoteControl"]
    run = subprocess.run(["bash", "-c", f'source "{SETUP}" && exec /usr/bin/python3 -c "$0" "$1" "$2"', SUMS,
                          json.dumps(types), IS_IN_REMOTE_CONTROL], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    return json.loads(run.stdout)


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_each_copy_has_the_driver_s_md5(generated, name):
    want = PUBLISHED[name]
    got = generated[name]
    assert (got if isinstance(want, str) else tuple(got[:2])) == want


def test_is_in_remote_control_has_the_sum_of_the_driver_s_definition(generated):
    assert generated["ur_dashboard_msgs/IsInRemoteControl"][2] == generated["IsInRemoteControl written out"]


def link(tmp_path: Path, package_path: str) -> tuple:
    """Run the workspace step's linking into a fresh src folder; (its output lines, the names linked)."""
    src = tmp_path / "src"
    src.mkdir(exist_ok=True)
    env = dict(os.environ, ROS_PACKAGE_PATH=package_path)
    run = subprocess.run([str(LINK), str(src)], env=env, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    return run.stdout.splitlines(), sorted(p.name for p in src.iterdir())


def test_without_the_driver_s_packages_every_copy_is_linked(tmp_path):
    lines, linked = link(tmp_path, "")
    assert linked == ["robot_control_simulation", "ur_dashboard_msgs", "ur_msgs"], lines


def test_an_installed_driver_package_is_used_instead_of_the_copy(tmp_path):
    theirs = tmp_path / "share" / "ur_msgs"
    theirs.mkdir(parents=True)
    (theirs / "package.xml").write_text(
        '<package format="2"><name>ur_msgs</name><version>1.3.4</version><description>the real one</description>'
        '<maintainer email="m@example.org">m</maintainer><license>BSD</license>'
        '<buildtool_depend>catkin</buildtool_depend></package>')
    link(tmp_path, "")                                   # an earlier set-up's link, removed now
    lines, linked = link(tmp_path, str(tmp_path / "share"))
    assert linked == ["robot_control_simulation", "ur_dashboard_msgs"], lines
    assert f"ur_msgs: the installed package is used ({theirs})" in lines


def test_our_own_copies_on_the_package_path_are_not_taken_for_installed_ones(tmp_path):
    lines, linked = link(tmp_path, os.pathsep.join([str(ROOT), str(ROOT / "compat"), str(tmp_path / "src")]))
    assert linked == ["robot_control_simulation", "ur_dashboard_msgs", "ur_msgs"], lines
