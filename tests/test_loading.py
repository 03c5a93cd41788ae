"""Strategies by import path and their options: every good and bad case, the grammar of
--strategy-options, and the bench running a user's strategy in spawned workers."""

from __future__ import annotations

import sys
import textwrap

import pytest

from ur10_catch.bench import results
from ur10_catch.bench.cli import main
from ur10_catch.exceptions import ConfigError
from ur10_catch.game.profiles import COURSEWORK
from ur10_catch.strategies import GreedyStrategy, StrategyError, make_strategy, options_by_strategy, parse_options

USER_MODULE = textwrap.dedent('''
    from ur10_catch.strategies.base import Strategy


    class Step(Strategy):
        """Steps along x until the budget ends the throw."""

        def __init__(self, step_m=0.01, log=print):
            super().__init__(log)
            self.step_m = step_m

        def catch(self, arm):
            while True:
                arm.move_relative("x", self.step_m)


    class Aware(Step):
        def __init__(self, profile, log=print, **more):
            super().__init__(log=log)
            self.profile, self.more = profile, more


    class Outer:
        Inner = Step


    class Abstract(Strategy):
        pass


    class Plain:
        pass


    number = 3
''')


@pytest.fixture
def user_module(tmp_path, monkeypatch):
    """The module ``user_strategies`` (above) importable from a tmp folder, forgotten afterwards."""
    (tmp_path / "user_strategies.py").write_text(USER_MODULE)
    (tmp_path / "broken_strategies.py").write_text("import no_such_dependency_here\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "user_strategies"
    for name in ("user_strategies", "broken_strategies"):
        sys.modules.pop(name, None)


def test_a_built_in_name_and_a_built_in_import_path_make_the_same_class():
    assert type(make_strategy("greedy")) is GreedyStrategy
    assert type(make_strategy("ur10_catch.strategies.greedy:GreedyStrategy")) is GreedyStrategy


def test_a_user_class_by_import_path_gets_its_options_and_the_log(user_module):
    lines = []
    strategy = make_strategy(f"{user_module}:Step", log=lines.append, options={"step_m": 0.05})
    assert type(strategy).__name__ == "Step" and strategy.step_m == 0.05
    strategy.log("hello")
    assert lines == ["hello"]
    assert make_strategy(f"{user_module}:Outer.Inner").step_m == 0.01


def test_a_user_class_naming_profile_gets_the_simulation_s(user_module):
    strategy = make_strategy(f"{user_module}:Aware", profile=COURSEWORK, options={"extra": 1})
    assert strategy.profile is COURSEWORK and strategy.more == {"extra": 1}


@pytest.mark.parametrize("spec, reason", [
    ("nope", "unknown strategy 'nope': choose one of greedy, learned, model, or give an import path module:Class"),
    ("", "a strategy must be a name or module:Class"),
    ("user_strategies:", "unknown strategy"),
    ("no_such_module_xyz:Step", "no module 'no_such_module_xyz' on the Python path"),
    ("user_strategies.sub:Step", "no module 'user_strategies.sub'"),
    ("user_strategies:Missing", "has no 'Missing' (its Strategy classes: Abstract, Aware, Step)"),
    ("user_strategies:number", "is not a Strategy subclass (it is 3)"),
    ("user_strategies:Plain", "is not a Strategy subclass"),
    ("user_strategies:Abstract", "is abstract: it does not define catch(arm)"),
])
def test_a_bad_strategy_is_refused_with_its_reason(user_module, spec, reason):
    with pytest.raises(StrategyError, match=reason.replace("(", r"\(").replace(")", r"\)")) as refused:
        make_strategy(spec)
    assert isinstance(refused.value, ValueError) and isinstance(refused.value, ConfigError)


def test_a_module_whose_own_import_fails_shows_that_failure(user_module):
    with pytest.raises(ModuleNotFoundError, match="no_such_dependency_here"):
        make_strategy("broken_strategies:Step")


@pytest.mark.parametrize("spec, options, reason", [
    ("user_strategies:Step", {"stride": 1}, "unknown option 'stride'; valid: step_m"),
    ("user_strategies:Step", {"log": 1}, "log is not an option"),
    ("user_strategies:Aware", {"profile": "exact"}, "profile is not an option"),
    ("greedy", {"bogus": 1}, "greedy: unknown option 'bogus'; valid: home_selection, homes, tiers"),
    ("greedy", {"home_selection": "sometimes"}, "home_selection must be 'all' or 'fixed'"),
    ("greedy", {"rotation_step_rad": "big"}, r"greedy.rotation_step_rad must be a number, got 'big'"),
    ("model", {"max_attempts": 2.5}, "model.max_attempts must be an integer"),
    ("model", {"max_attempts": True}, "model.max_attempts must be an integer"),
    ("model", {"fit": {"lossy": 1}}, r"model.fit: unknown option 'lossy'; valid: .*loss"),
    ("model", {"fit": 3}, "model.fit must be a mapping of its fields"),
    ("model", {"fit": {"loss": 1}}, "model.fit.loss must be a string"),
    ("model", {"profile": "exact"}, "profile is not an option"),
])
def test_a_bad_option_is_refused_naming_the_valid_ones(user_module, spec, options, reason):
    with pytest.raises(StrategyError, match=reason):
        make_strategy(spec, options=options)


def test_options_reach_the_built_ins_configs_nested_ones_included():
    greedy = make_strategy("greedy", options={"home_selection": "fixed", "tiers": [[0.2, 0.1, -0.2]]})
    assert greedy.config.home_selection == "fixed" and greedy.config.tiers == ((0.2, 0.1, -0.2),)
    with make_strategy("model", options=parse_options("{max_attempts: 8, fit: {sigma_distance_m: 5e-3}}")) as model:
        assert model.config.max_attempts == 8 and model.config.fit.sigma_distance_m == 0.005
        assert model.config.fit.loss == "soft_l1"          # the fields not given keep their defaults


@pytest.mark.parametrize("text", ['{"model": {"fit": {"loss": "linear"}}}', "model:\n  fit:\n    loss: linear\n"])
def test_options_parse_as_json_and_as_yaml(text):
    assert parse_options(text) == {"model": {"fit": {"loss": "linear"}}}


def test_options_from_a_file(tmp_path):
    path = tmp_path / "options.yaml"
    path.write_text("greedy: {home_selection: fixed}\n")
    assert parse_options(f"@{path}") == {"greedy": {"home_selection": "fixed"}}
    with pytest.raises(StrategyError, match="cannot read"):
        parse_options(f"@{tmp_path / 'missing.yaml'}")


@pytest.mark.parametrize("text, reason", [("[1, 2]", "must be a mapping"), ("{a: [1", "is not YAML or JSON"),
                                          ("3", "must be a mapping")])
def test_options_that_are_not_a_mapping_are_refused(text, reason):
    with pytest.raises(StrategyError, match=reason):
        parse_options(text)


def test_the_grammar_per_strategy_or_plain_for_one():
    assert options_by_strategy({}, ["greedy", "model"]) == {"greedy": {}, "model": {}}
    assert options_by_strategy({"model": {"max_attempts": 8}}, ["greedy", "model"]) == {
        "greedy": {}, "model": {"max_attempts": 8}}
    assert options_by_strategy({"max_attempts": 8}, ["model"]) == {"model": {"max_attempts": 8}}
    assert options_by_strategy({"a:B": {"step_m": 1}}, ["a:B"]) == {"a:B": {"step_m": 1}}
    with pytest.raises(StrategyError, match="max_attempts is not one of them"):
        options_by_strategy({"max_attempts": 8}, ["greedy", "model"])
    with pytest.raises(StrategyError, match="the options of model must be a mapping"):
        options_by_strategy({"model": 8}, ["greedy", "model"])


def test_the_bench_runs_an_import_path_strategy_in_two_spawned_workers(user_module, tmp_path):
    path = tmp_path / "bench.json"
    argv = ["--strategies", f"greedy,{user_module}:Step", "--throws", "2", "--workers", "2", "--max-moves", "3",
            "--no-progress", "--json", str(path), "--strategy-options", f"{{'{user_module}:Step': {{step_m: 0.02}}}}"]
    assert main(argv) == 0
    doc = results.read(path)
    assert [(r["strategy"], r["index"]) for r in doc["records"]] == [
        ("greedy", 0), ("greedy", 1), (f"{user_module}:Step", 0), (f"{user_module}:Step", 1)]
    assert [s["strategy"] for s in doc["summary"]] == ["greedy", f"{user_module}:Step"]
    steps = [r["trace"] for r in doc["records"] if r["strategy"] != "greedy"]
    assert all(len(t) == 3 and t[1][2] - t[0][2] == pytest.approx(0.02, abs=1e-6) for t in steps)


@pytest.mark.parametrize("argv, reason", [
    (["--strategies", "no_such_module_xyz:Step"], "no module 'no_such_module_xyz'"),
    (["--strategies", "greedy", "--strategy-options", "{bogus: 1}"], "unknown option 'bogus'"),
    (["--strategies", "greedy,model", "--strategy-options", "{greedy: {}, modle: {}}"], "modle is not one of them"),
    (["--strategies", "greedy", "--strategy-options", "{a: [1"], "is not YAML or JSON"),
])
def test_the_bench_refuses_a_bad_strategy_or_option_with_status_2(capsys, argv, reason):
    assert main([*argv, "--throws", "1", "--workers", "1", "--no-progress"]) == 2
    assert reason in capsys.readouterr().err
