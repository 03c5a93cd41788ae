"""Strategies named by import path, and their options from one YAML or JSON mapping.

A strategy is a built-in name (``greedy``, ``model``) or ``module:Class``, a Strategy subclass importable
from the Python path (``my_search:RandomSearch``, ``my_pkg.search:RandomSearch``). Options are plain
mappings: for a built-in they set its config dataclass's fields (a mapping for a nested dataclass field sets
that one's fields), for a user class they are keywords of its constructor. Everything that cannot be used
is refused with a StrategyError saying why, before any strategy is made.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
from collections.abc import Mapping, Sequence
from pathlib import Path

import yaml

from ..exceptions import ConfigError
from .base import Strategy

EXAMPLE_PATH = "my_search:RandomSearch"   # the README's example, named in the refusals


class StrategyError(ConfigError, ValueError):
    """A strategy or an option that cannot be used: a ConfigError for the nodes, a ValueError for the bench."""


def strategy_class(spec: str, built_in: Mapping) -> type:
    """The Strategy subclass ``spec`` names: a key of ``built_in``, or ``module:Class`` imported here."""
    if not isinstance(spec, str) or not spec.strip():
        raise StrategyError(f"a strategy must be a name or module:Class, got {spec!r}")
    if spec in built_in:
        return built_in[spec]
    module_name, colon, attribute = spec.partition(":")
    if not colon or not module_name or not attribute:
        raise StrategyError(f"unknown strategy {spec!r}: choose one of {', '.join(sorted(built_in))}, "
                            f"or give an import path module:Class (e.g. {EXAMPLE_PATH})")
    found = _attribute(_module(spec, module_name), spec, attribute)
    if not (inspect.isclass(found) and issubclass(found, Strategy)):
        raise StrategyError(f"strategy {spec!r} is not a Strategy subclass (it is {found!r})")
    if inspect.isabstract(found):
        raise StrategyError(f"strategy {spec!r} is abstract: it does not define catch(arm)")
    return found


def _module(spec: str, name: str):
    """The module ``name``; a refusal when it (or a package above it) is not on the Python path."""
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as error:
        if error.name is None or not (name == error.name or name.startswith(error.name + ".")):
            raise   # the module exists but an import inside it fails: its own traceback says where
        raise StrategyError(f"strategy {spec!r}: no module {name!r} on the Python path "
                            f"(is its folder on PYTHONPATH?)") from None


def _attribute(module, spec: str, path: str):
    """``module``'s attribute ``path`` (dots for nested classes); a refusal naming the Strategy classes there."""
    found = module
    for part in path.split("."):
        if not hasattr(found, part):
            there = sorted(n for n, v in vars(module).items()
                           if inspect.isclass(v) and issubclass(v, Strategy) and v is not Strategy)
            raise StrategyError(f"strategy {spec!r}: module {module.__name__!r} has no {path!r} "
                                f"(its Strategy classes: {', '.join(there) or 'none'})")
        found = getattr(found, part)
    return found


def configured(config, options: Mapping, owner: str, reserved: Sequence[str] = ()):
    """``config`` (a dataclass) with ``options`` set, each checked against its field: a refusal for an
    unknown, reserved or mistyped option (naming the valid ones); a mapping for a dataclass field sets its
    fields; a list for a tuple field becomes a tuple."""
    valid = [f.name for f in dataclasses.fields(config) if f.init and f.name not in reserved]
    for name in options:
        if name in reserved:
            raise StrategyError(f"{owner}: {name} is not an option (it is the simulation's)")
        if name not in valid:
            raise StrategyError(f"{owner}: unknown option {name!r}; valid: {', '.join(valid)}")
    changes = {name: _value(getattr(config, name), value, f"{owner}.{name}") for name, value in options.items()}
    try:
        return dataclasses.replace(config, **changes)
    except (TypeError, ValueError) as error:
        raise StrategyError(f"{owner}: {error}") from None


def _value(current, value, owner: str):
    """``value`` for a field now holding ``current``, of the same kind, or a refusal saying what is wanted."""
    if dataclasses.is_dataclass(current) and not isinstance(value, type(current)):
        if not isinstance(value, Mapping):
            raise StrategyError(f"{owner} must be a mapping of its fields, got {value!r}")
        return configured(current, value, owner)
    if isinstance(current, bool):
        if not isinstance(value, bool):
            raise StrategyError(f"{owner} must be true or false, got {value!r}")
        return value
    if isinstance(current, (int, float)):
        return _number(current, value, owner)
    if isinstance(current, str) and not isinstance(value, str):
        raise StrategyError(f"{owner} must be a string, got {value!r}")
    if isinstance(current, tuple) and isinstance(value, list):
        return _tuples(value)
    return value


def _number(current, value, owner: str):
    """``value`` as ``current``'s kind of number; a string such as "1e-3" (YAML 1.1 reads it so) is read."""
    if isinstance(value, str) and isinstance(current, float):
        try:
            value = float(value)
        except ValueError:
            pass
    wrong = isinstance(value, bool) or not isinstance(value, int if isinstance(current, int) else (int, float))
    if wrong:
        raise StrategyError(f"{owner} must be {_kind(current)}, got {value!r}")
    return type(current)(value)


def _kind(current) -> str:
    return "an integer" if isinstance(current, int) else "a number"


def _tuples(value):
    return tuple(_tuples(v) for v in value) if isinstance(value, list) else value


def constructed(cls: type, spec: str, options: Mapping, **given) -> Strategy:
    """``cls(**options)`` plus those of ``given`` (log, profile, noise) its constructor names (log also through
    **kwargs); options checked against the constructor's signature first."""
    parameters = inspect.signature(cls).parameters
    anything = any(p.kind is p.VAR_KEYWORD for p in parameters.values())
    named = [n for n, p in parameters.items() if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    for name in options:
        if name in given:
            raise StrategyError(f"{spec}: {name} is not an option (the runner passes it)")
        if name not in named and not anything:
            choices = [n for n in named if n not in given]
            raise StrategyError(f"{spec}: unknown option {name!r}; valid: {', '.join(choices) or 'none'}")
    passed = {k: v for k, v in given.items() if k in named or (k == "log" and anything)}
    try:
        inspect.signature(cls).bind(**passed, **options)
    except TypeError as error:
        raise StrategyError(f"{spec}: {error}") from None
    return cls(**passed, **options)


def parse_options(text, source: str = "--strategy-options") -> dict:
    """The mapping written in ``text`` (YAML, of which JSON is a subset; ``@FILE``: read from FILE; empty:
    none); a mapping given as such (e.g. a ROS parameter set from YAML) is taken as it is."""
    if isinstance(text, Mapping):
        return dict(text)
    if not isinstance(text, str):
        raise StrategyError(f"{source} must be a YAML or JSON mapping, got {text!r}")
    if text.startswith("@"):
        try:
            text = Path(text[1:]).read_text()
        except OSError as error:
            raise StrategyError(f"{source}: cannot read {text[1:]}: {error.strerror}") from None
    try:
        value = yaml.safe_load(text) if text.strip() else None
    except yaml.YAMLError as error:
        raise StrategyError(f"{source} is not YAML or JSON: {' '.join(str(error).split())}") from None
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise StrategyError(f"{source} must be a mapping, e.g. '{{max_attempts: 8}}', got {value!r}")
    return value


def options_by_strategy(options: Mapping, strategies: Sequence[str], source: str = "--strategy-options") -> dict:
    """Each of ``strategies``' options (name -> mapping) from ``options``: a mapping strategy -> options
    (every key a strategy being run), or, when one strategy is run, that strategy's options themselves."""
    names = list(strategies)
    keyed = [k for k in options if k in names]
    if len(keyed) == len(options):
        for name, own in options.items():
            if own is not None and not isinstance(own, Mapping):
                raise StrategyError(f"{source}: the options of {name} must be a mapping, got {own!r}")
        return {name: dict(options.get(name) or {}) for name in names}
    if len(names) == 1 and not keyed:
        return {names[0]: dict(options)}
    others = [str(k) for k in options if k not in names]
    raise StrategyError(f"{source}: with strategies {', '.join(names)}, give a mapping from each to its options "
                        f"(e.g. '{{model: {{max_attempts: 8}}}}'); {', '.join(others)} is not one of them")
