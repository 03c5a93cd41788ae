"""rosrun robot_control_simulation ball_traj's question: asked only on a terminal, never waiting otherwise."""

from __future__ import annotations

import io

import pytest

pytest.importorskip("rospy", reason="ball_traj's question is asked by a ROS node (make test-compat runs without ROS)")
from ur10_catch.ros.ball_traj_node import QUESTION, ask


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_stdin_that_is_not_a_terminal_is_not_read():
    stdin, stdout = io.StringIO("1\n"), io.StringIO()
    assert ask(stdin, stdout) is None
    assert stdin.tell() == 0 and stdout.getvalue() == ""


@pytest.mark.parametrize("typed, distance_only", [("1\n", True), ("2\n", False), ("\n", False),
                                                  ("x\n1\n", True), ("", None)])
def test_the_answer_on_a_terminal(typed, distance_only):
    stdout = io.StringIO()
    assert ask(Terminal(typed), stdout) is distance_only
    assert stdout.getvalue().startswith(QUESTION)
