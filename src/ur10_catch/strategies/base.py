"""The strategy contract, where a strategy's author looks for it: ``from ur10_catch.strategies.base import
Strategy``. Defined in game.strategy_contract, since the game's runner plays strategies through it (the game layer
imports no strategies)."""

from __future__ import annotations

from ..game.strategy_contract import BudgetExhausted, Log, MoveLog, Strategy, ThrowCaught, ThrowOver, TrackedArm

__all__ = ["BudgetExhausted", "Log", "MoveLog", "Strategy", "ThrowCaught", "ThrowOver", "TrackedArm"]
