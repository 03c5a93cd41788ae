"""Work-arounds for known bugs of a distribution's rospy, applied when ``ur10_catch.ros`` is imported.

Debian 11's rospy (1.15.9) calls ``threading.Thread.isAlive`` as it shuts down (rospy/core.py,
signal_shutdown), a method Python 3.9 removed: every node there ended with an AttributeError traceback at
Ctrl-C and at exit, and the rest of rospy's shutdown (its hooks and client threads) was skipped. Noetic
(Python 3.8) and Debian 12/13's rospy call ``is_alive``.
"""

from __future__ import annotations

import threading


def apply() -> None:
    """Give threading.Thread the ``isAlive`` alias of ``is_alive`` where this Python lacks it."""
    if not hasattr(threading.Thread, "isAlive"):
        threading.Thread.isAlive = threading.Thread.is_alive
