"""Log lines at most once a period: the first at once, the rest counted and the count told with the next."""

from __future__ import annotations

import time
from collections.abc import Callable


class ThrottledLog:
    """Passes a line to ``log`` unless one went out less than ``period_s`` (s) ago; a line left out is
    counted, and the next line that goes out says how many were. For lines that may come a thousand times a
    second (a search whose moves are refused), where each costs about a millisecond on rosout."""

    def __init__(self, log: Callable[[str], None], period_s: float, clock: Callable[[], float] = time.monotonic):
        self._log, self.period_s, self._clock = log, period_s, clock
        self._next_s = -float("inf")   # clock time (s) from which the next line goes out
        self.left_out = 0              # lines left out since the last one that went out

    def __call__(self, line: str) -> bool:
        """Log ``line`` (with the count left out before it), or count it; whether it went out."""
        now = self._clock()
        if now < self._next_s:
            self.left_out += 1
            return False
        self._log(f"{line} ({self.left_out} more since the last logged)" if self.left_out else line)
        self.left_out, self._next_s = 0, now + self.period_s
        return True
