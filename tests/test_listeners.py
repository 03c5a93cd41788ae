"""The loopback check of the ROS tests (tests/listeners.py) can fail: it sees a socket open to every interface."""

import os
import socket

import pytest
from listeners import open_listeners, ss_missing


@pytest.mark.skipif(ss_missing() is not None, reason=ss_missing() or "")
@pytest.mark.parametrize("address, open_to_all", [("0.0.0.0", True), ("127.0.0.1", False)])
def test_a_listener_on_every_interface_is_found_and_loopback_is_not(address, open_to_all):
    with socket.socket() as s:
        s.bind((address, 0))
        s.listen()
        port = s.getsockname()[1]
        found = [where for where, _ in open_listeners({os.getpid()})]
    assert (f"0.0.0.0:{port}" in found) == open_to_all
