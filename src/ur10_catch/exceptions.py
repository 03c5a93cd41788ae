"""The package's exceptions: one base class, and refusals that carry their reason."""


class Ur10CatchError(Exception):
    """Base class of every error raised by ur10_catch."""


class MoveRefused(Ur10CatchError):
    """A move that was not executed; ``reason`` says why. The arm has not moved."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class ProtectiveStop(Ur10CatchError):
    """A move stopped where a real UR10 would have stopped it (motion rules ``real``): ``reason`` says what it
    met, ``index`` is the path sample (0-based) of the first contact."""

    def __init__(self, reason: str, index: int):
        super().__init__(reason)
        self.reason = reason
        self.index = index


class SimulationUnavailable(Ur10CatchError):
    """The simulation could not be reached (e.g. its services never came up)."""


class ConfigError(Ur10CatchError):
    """A configuration value is out of its valid range."""


class ThrowInterrupted(Ur10CatchError):
    """The throw being worked on is gone (the simulation restarted or its connection was lost and made
    again); the next throw is the simulation's current one."""


class ShuttingDown(Ur10CatchError):
    """The process is shutting down (e.g. Ctrl-C): stop now, without waiting or retrying."""
