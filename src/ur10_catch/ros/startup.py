"""Starting a node: whole lines on stdout, and bad parameters refused with one line and exit status 2."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

import rospy

from ..exceptions import ConfigError

BAD_PARAMETER = 2   # exit status of a node that refuses its parameters


def init_node(name: str) -> None:
    """rospy.init_node, with stdout flushed at every line: several nodes write to one terminal (or pipe),
    and a block-buffered stdout would splice one node's lines into the middle of another's."""
    sys.stdout.reconfigure(line_buffering=True)
    rospy.init_node(name)


def refusal(error: ConfigError) -> int:
    """Log a bad parameter as one FATAL line; the exit status to end with."""
    rospy.logfatal("%s: bad parameter: %s", rospy.get_name(), error)
    return BAD_PARAMETER


@contextmanager
def refused_at_start() -> Iterator[None]:
    """Turn a ConfigError raised while a node is built into one FATAL line and exit status 2."""
    try:
        yield
    except ConfigError as error:
        sys.exit(refusal(error))
