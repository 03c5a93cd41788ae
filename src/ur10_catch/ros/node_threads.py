"""A node's own threads, which never die alone.

An unexpected error in a thread of a node (its publisher, a URScript program's runner) is a bug of ours: the
thread logs it FATAL with its traceback and shuts the whole node down, so that its services stop answering
with it, its process ends with FAULT_STATUS and a launch's ``required="true"`` ends the launch. A thread that
died quietly would leave the topics frozen while the services went on answering, and nothing would fail.
"""

from __future__ import annotations

import threading
import traceback
from collections.abc import Callable

import rospy

FAULT_STATUS = 1    # exit status of a node one of whose threads failed


class NodeThreads:
    """The threads of one node and whether one failed (``failed``: the first failure's text, or None)."""

    def __init__(self):
        self.failed: str | None = None

    def start(self, target: Callable[[], None], name: str) -> threading.Thread:
        """Run ``target`` on a daemon thread called ``name``; an error out of it is ``fault``."""
        def guarded() -> None:
            try:
                target()
            except Exception as error:   # noqa: BLE001 - every error of a node thread ends the node
                self.fault(name, error)
        thread = threading.Thread(target=guarded, name=name, daemon=True)
        thread.start()
        return thread

    def fault(self, name: str, error: BaseException) -> None:
        """Log ``error`` of the thread ``name`` FATAL, with its traceback, and shut the node down."""
        text = "".join(traceback.format_exception(type(error), error, error.__traceback__)).rstrip()
        if self.failed is None:
            self.failed = f"the {name} thread failed: {error!r}"
        rospy.logfatal("%s: the %s thread failed, shutting the node down:\n%s", rospy.get_name(), name, text)
        rospy.signal_shutdown(self.failed)
