"""URScript, the subset the course sent to its UR controller: parsed, checked whole, then run statement by statement.

Programs: one or more top-level ``def name(): ... end`` (the first one runs, as the UR driver does; the
others are checked but never called), or bare statements (run as if wrapped in a def); not both.
Statements: ``name = expr``, ``global name = expr``, calls. Expressions: numbers (float; negative and
scientific), ``True``/``False``, strings, names, ``[..]`` lists, ``p[x, y, z, rx, ry, rz]`` poses (m; a
rotation vector axis * angle in rad, base frame; TCP = tool0), ``+ - * /`` on numbers, parentheses, calls.
Functions: see ``BUILTINS``. ``movej``/``movel`` take ``a``, ``v``, ``t``, ``r`` positionally or by
keyword, in URScript's units (movej rad/s^2, rad/s; movel m/s^2, m/s); ``t > 0`` sets the move's
duration (never faster than the joint velocity limits); an omitted ``a``/``v`` keeps the simulation's
default; ``r`` (blend radius) is accepted but the moves are not blended: each stops at its target.
``stopj(a)`` and ``stopl(a[, aRot])`` (the staff's stop helper) bring the arm to rest: since every move has
ended at its target before the next statement runs, the arm is at rest already and stays where it is (a
deceleration that is not finite and positive stops the program). The simulated clock stays finite: a move
planned to take longer than MotionConfig.max_move_s (a huge ``t``, or ``a``/``v`` too small to ever end) is
refused, and a ``sleep`` over max_sleep_s stops the program (3600 s each), both saying the limit.

A program is rejected whole, before anything moves, when it does not parse, calls an unsupported function,
uses a name before it is assigned, passes the wrong arguments or types, or has a literal or constant
expression that is NaN, infinite or a division by zero (``ScriptRejected``, with line and column). While
it runs, a refused move or a runtime error stops it at that statement, like a protective stop.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import lark
import numpy as np

from ..exceptions import MoveRefused, Ur10CatchError
from ..game.feedback import MoveResult
from ..robot.motion import MoveTiming
from ..robot.transforms import Pose, pose_from_urscript, pose_to_urscript

GRAMMAR_PATH = Path(__file__).with_name("urscript.lark")

NUMBER, BOOL, STRING, POSE, JOINTS, NOTHING, ANY = "number", "bool", "string", "pose", "list6", "nothing", "any"


class ScriptRejected(Ur10CatchError):
    """A program that was refused whole before it ran; the message names the line and column."""


class ScriptStopped(Ur10CatchError):
    """A running program stopped at a statement (a refused move or a runtime error)."""


# ----------------------------------------------------------------------------------------- the syntax tree
@dataclass(frozen=True)
class Node:
    """Where a node starts in the source (1-based line and column)."""

    line: int
    column: int

    @property
    def where(self) -> str:
        return f"line {self.line}, column {self.column}"


@dataclass(frozen=True)
class Num(Node):
    text: str


@dataclass(frozen=True)
class Const(Node):
    value: object           # True, False or a str


@dataclass(frozen=True)
class Var(Node):
    name: str


@dataclass(frozen=True)
class ListLit(Node):
    items: tuple
    is_pose: bool


@dataclass(frozen=True)
class BinOp(Node):
    op: str
    left: Node
    right: Node


@dataclass(frozen=True)
class Neg(Node):
    operand: Node


@dataclass(frozen=True)
class Keyword(Node):
    name: str
    value: Node


@dataclass(frozen=True)
class Call(Node):
    name: str
    args: tuple             # expressions and Keywords, in source order


@dataclass(frozen=True)
class Assign(Node):
    name: str
    value: Node


@dataclass(frozen=True)
class FuncDef(Node):
    name: str
    body: tuple
    secondary: bool = False     # a ``sec``: runs beside the primary program, neither moving nor sleeping


@dataclass(frozen=True)
class Program:
    """A parsed and checked program: the statements that run, the name of their def (None: bare), and
    whether it is a secondary program (``sec``), which runs beside the primary one instead of replacing it."""

    name: str | None
    body: tuple
    secondary: bool = False

    @property
    def label(self) -> str:
        return f"'{self.name}'" if self.name else "(bare statements)"


def _at(meta) -> dict:
    return {"line": getattr(meta, "line", 0), "column": getattr(meta, "column", 0)}


@lark.v_args(meta=True)
class _ToTree(lark.Transformer):
    """lark's parse tree into the frozen nodes above."""

    def start(self, meta, items):
        return [item for item in items if item is not None]

    def funcdef(self, meta, children):
        return FuncDef(name=str(children[0]), body=tuple(children[1:]), **_at(meta))

    def secdef(self, meta, children):
        return FuncDef(name=str(children[0]), body=tuple(children[1:]), secondary=True, **_at(meta))

    def assign(self, meta, children):
        return Assign(name=str(children[0]), value=children[1], **_at(meta))

    global_assign = assign

    def call(self, meta, children):
        return Call(name=str(children[0]), args=tuple(c for c in children[1:] if c is not None), **_at(meta))

    def keyword(self, meta, children):
        return Keyword(name=str(children[0]), value=children[1], **_at(meta))

    def list(self, meta, children):
        return ListLit(items=tuple(c for c in children if c is not None), is_pose=False, **_at(meta))

    def pose(self, meta, children):
        return ListLit(items=tuple(c for c in children[1:] if c is not None), is_pose=True, **_at(meta))

    def number(self, meta, children):
        return Num(text=str(children[0]), **_at(meta))

    def true(self, meta, _):
        return Const(value=True, **_at(meta))

    def false(self, meta, _):
        return Const(value=False, **_at(meta))

    def string(self, meta, children):
        return Const(value=str(children[0])[1:-1], **_at(meta))

    def var(self, meta, children):
        return Var(name=str(children[0]), **_at(meta))

    def neg(self, meta, children):
        return Neg(operand=children[0], **_at(meta))

    def pos(self, meta, children):
        return children[0]

    def add(self, meta, children):
        return BinOp(op="+", left=children[0], right=children[1], **_at(meta))

    def sub(self, meta, children):
        return BinOp(op="-", left=children[0], right=children[1], **_at(meta))

    def mul(self, meta, children):
        return BinOp(op="*", left=children[0], right=children[1], **_at(meta))

    def div(self, meta, children):
        return BinOp(op="/", left=children[0], right=children[1], **_at(meta))


# ------------------------------------------------------------------------------------------------ parsing
_TOKEN_NAMES = {"$END": "the end of the program", "_NL": "the end of the line", "RPAR": "')'", "LPAR": "'('",
                "RSQB": "']'", "LSQB": "'['", "COMMA": "','", "EQUAL": "'='", "COLON": "':'", "NAME": "a name",
                "NUMBER": "a number", "STRING": "a string", "POSE_OPEN": "'p['", "END": "'end'", "DEF": "'def'",
                "GLOBAL": "'global'", "PLUS": "'+'", "MINUS": "'-'", "STAR": "'*'", "SLASH": "'/'",
                "TRUE": "'True'", "FALSE": "'False'"}


def _describe(token_type: str) -> str:
    return _TOKEN_NAMES.get(token_type, token_type)


_parser = None
_parser_lock = threading.Lock()


def _lalr() -> lark.Lark:
    """The parser, built once (call with _parser_lock held)."""
    global _parser
    if _parser is None:
        _parser = lark.Lark(GRAMMAR_PATH.read_text(), parser="lalr", propagate_positions=True)
    return _parser


def _syntax_error(error: lark.exceptions.UnexpectedInput) -> ScriptRejected:
    if isinstance(error, lark.exceptions.UnexpectedCharacters):
        what = f"unexpected character {error.char!r}"
        expected = error.allowed
    else:
        token = getattr(error, "token", None)
        what = "unexpected " + (_describe(token.type) if token is None or token.type in ("$END", "_NL")
                                else f"{token.value!r}")
        expected = getattr(error, "expected", None) or ()
    hint = ", ".join(sorted(_describe(t) for t in expected)[:8])
    return ScriptRejected(f"syntax error at line {error.line}, column {error.column}: {what}"
                          + (f"; expected {hint}" if hint else ""))


def parse(text: str) -> list:
    """The top-level items of ``text``: FuncDefs and statements."""
    try:
        with _parser_lock:     # one parse at a time: programs are short, and lark's state is then never shared
            tree = _lalr().parse(text)
        return _ToTree().transform(tree)
    except lark.exceptions.UnexpectedInput as error:
        raise _syntax_error(error) from None


# ------------------------------------------------------------------------------------------- the builtins
@dataclass(frozen=True)
class Param:
    """One parameter: its name, the static types it takes, and whether it may be left out."""

    name: str
    types: tuple
    optional: bool = False


@dataclass(frozen=True)
class Builtin:
    params: tuple
    returns: str


_MOVE_ARGS = (Param("a", (NUMBER,), True), Param("v", (NUMBER,), True), Param("t", (NUMBER,), True),
              Param("r", (NUMBER,), True))
BUILTINS = {
    "movej": Builtin((Param("q", (JOINTS, POSE)), *_MOVE_ARGS), NOTHING),
    "movel": Builtin((Param("pose", (POSE,)), *_MOVE_ARGS), NOTHING),
    "sleep": Builtin((Param("t", (NUMBER,)),), NOTHING),
    "stopj": Builtin((Param("a", (NUMBER,)),), NOTHING),
    "stopl": Builtin((Param("a", (NUMBER,)), Param("aRot", (NUMBER,), True)), NOTHING),
    "pose_inv": Builtin((Param("p_from", (POSE,)),), POSE),
    "pose_add": Builtin((Param("p_1", (POSE,)), Param("p_2", (POSE,))), POSE),
    "pose_trans": Builtin((Param("p_from", (POSE,)), Param("p_from_to", (POSE,))), POSE),
    "get_forward_kin": Builtin((), POSE),
    "get_actual_tcp_pose": Builtin((), POSE),
    "get_actual_joint_positions": Builtin((), JOINTS),
    "textmsg": Builtin((Param("s1", (ANY,)), Param("s2", (ANY,), True)), NOTHING),
}
PAUSE_POLL_S = 0.05   # a paused program looks for a cancel this often (s)
TAKES_TIME = frozenset({"movej", "movel", "sleep", "stopj", "stopl"})   # not allowed in a sec program


def bind(call: Call) -> dict:
    """The call's arguments by parameter name (positional, then keywords); rejects what does not fit."""
    builtin = BUILTINS.get(call.name)
    if builtin is None:
        raise ScriptRejected(f"{call.where}: {call.name}() is not supported here "
                             f"(supported: {', '.join(sorted(BUILTINS))})")
    names = [p.name for p in builtin.params]
    bound, keywords_started = {}, False
    for arg in call.args:
        if isinstance(arg, Keyword):
            keywords_started = True
            if arg.name not in names:
                raise ScriptRejected(f"{arg.where}: {call.name}() has no parameter '{arg.name}'")
            if arg.name in bound:
                raise ScriptRejected(f"{arg.where}: {call.name}() got '{arg.name}' twice")
            bound[arg.name] = arg.value
        elif keywords_started:
            raise ScriptRejected(f"{arg.where}: a positional argument after a keyword argument")
        elif len(bound) >= len(names):
            plural = "" if len(names) == 1 else "s"
            raise ScriptRejected(f"{call.where}: {call.name}() takes at most {len(names)} argument{plural}, "
                                 f"got {len(call.args)}")
        else:
            bound[names[len(bound)]] = arg
    missing = [p.name for p in builtin.params if not p.optional and p.name not in bound]
    if missing:
        raise ScriptRejected(f"{call.where}: {call.name}() is missing its argument '{missing[0]}'")
    return bound


# ---------------------------------------------------------------------------------------- static checking
def _finite(value: float, text: str, node: Node) -> float:
    if not np.isfinite(value):
        raise ScriptRejected(f"{node.where}: {text} is not a finite number (NaN and infinity are refused)")
    return value


def _arith(op: str, a: float, b: float, node: Node, error=ScriptRejected) -> float:
    if op == "/" and b == 0.0:
        raise error(f"{node.where}: division by zero")
    with np.errstate(all="ignore"):
        value = float({"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide}[op](a, b))
    if not np.isfinite(value):
        raise error(f"{node.where}: {a} {op} {b} is not a finite number")
    return value


class _Checker:
    """Types every expression of a straight-line block in order (names must be assigned before use) and
    folds constant arithmetic, so that anything knowable before the run is rejected before the run."""

    def __init__(self, secondary: bool = False):
        self.names: dict = {}
        self.secondary = secondary    # a sec program: no motion, no sleep (they take physical time)

    def statement(self, node) -> None:
        if isinstance(node, Assign):
            kind, _ = self.expr(node.value)
            if kind == NOTHING:
                raise ScriptRejected(f"{node.value.where}: {node.value.name}() returns no value to assign")
            self.names[node.name] = kind
        else:
            self.call(node)

    def expr(self, node) -> tuple:
        """(static type, constant value or None)."""
        if isinstance(node, Num):
            return NUMBER, _finite(float(node.text), node.text, node)
        if isinstance(node, Const):
            return (BOOL if isinstance(node.value, bool) else STRING), None
        if isinstance(node, Var):
            return self._var(node), None
        if isinstance(node, ListLit):
            return self._sequence(node), None
        if isinstance(node, Neg):
            kind, value = self._number(node.operand, "unary '-'")
            return kind, None if value is None else -value
        if isinstance(node, BinOp):
            _, a = self._number(node.left, f"'{node.op}'")
            _, b = self._number(node.right, f"'{node.op}'")
            if node.op == "/" and b == 0.0:
                raise ScriptRejected(f"{node.where}: division by zero")
            return NUMBER, None if a is None or b is None else _arith(node.op, a, b, node)
        return self.call(node), None

    def _var(self, node: Var) -> str:
        if node.name not in self.names:
            hint = " (NaN and infinity are refused)" if node.name.lower() in ("nan", "inf", "infinity") else ""
            raise ScriptRejected(f"{node.where}: unknown name '{node.name}'{hint}")
        return self.names[node.name]

    def _number(self, node, what: str) -> tuple:
        kind, value = self.expr(node)
        if kind != NUMBER:
            raise ScriptRejected(f"{node.where}: {what} needs numbers, got {_type_name(kind)}")
        return kind, value

    def _sequence(self, node: ListLit) -> str:
        for item in node.items:
            self._number(item, "a pose" if node.is_pose else "a list")
        if node.is_pose and len(node.items) != 6:
            raise ScriptRejected(f"{node.where}: a pose p[x, y, z, rx, ry, rz] needs 6 numbers, "
                                 f"got {len(node.items)}")
        return POSE if node.is_pose else f"list{len(node.items)}"

    def call(self, node: Call) -> str:
        builtin = BUILTINS.get(node.name)
        bound = bind(node)
        if self.secondary and node.name in TAKES_TIME:
            raise ScriptRejected(f"{node.where}: {node.name}() in a secondary program (sec): it runs beside the "
                                 "primary program and may neither move nor sleep")
        for param in builtin.params:
            if param.name in bound:
                value = bound[param.name]
                kind, _ = self.expr(value)
                if kind == NOTHING or ANY not in param.types and kind not in param.types:
                    wanted = " or ".join(_type_name(t) for t in param.types)
                    raise ScriptRejected(f"{value.where}: {node.name}() needs {wanted} for '{param.name}', "
                                         f"got {_type_name(kind)}")
        return builtin.returns


def _type_name(kind: str) -> str:
    if kind == JOINTS:
        return "a list of 6 joint positions"
    if kind.startswith("list"):
        return f"a list of {kind[4:]} numbers"
    return {NOTHING: "a call that returns nothing", ANY: "a value"}.get(kind, f"a {kind}")


def compile_program(text: str) -> Program:
    """Parse and check ``text`` whole; raises ScriptRejected (with line and column) before anything runs."""
    if not isinstance(text, str):
        raise ScriptRejected(f"a program is text, got {type(text).__name__}")
    try:
        return _compile(text)
    except RecursionError:
        raise ScriptRejected("the program nests its expressions too deeply") from None


def _compile(text: str) -> Program:
    items = parse(text)
    defs = [item for item in items if isinstance(item, FuncDef)]
    if defs and len(defs) != len(items):
        raise ScriptRejected("a program is either defs or bare statements, not both: "
                             "put the statements into a def")
    blocks = [(d.name, d.body, d.secondary) for d in defs] or [(None, tuple(items), False)]
    for _, body, secondary in blocks:
        checker = _Checker(secondary)
        for statement in body:
            checker.statement(statement)
    name, body, secondary = blocks[0]
    return Program(name, tuple(body), secondary)


# ------------------------------------------------------------------------------------------------ running
class ScriptTarget(Protocol):
    """What a program drives: a UR arm (poses are tool0 in the base frame; each move returns its result)."""

    def joints(self) -> np.ndarray: ...
    def tcp_pose(self) -> Pose: ...
    def movej(self, q, timing: MoveTiming) -> MoveResult: ...
    def movej_pose(self, pose: Pose, timing: MoveTiming) -> MoveResult: ...
    def movel(self, pose: Pose, timing: MoveTiming) -> MoveResult: ...
    def sleep(self, seconds: float) -> None: ...
    def log(self, text: str) -> None: ...


@dataclass(frozen=True)
class ScriptOutcome:
    """How a run ended: status "finished", "stopped" (a refusal or runtime error) or "cancelled"."""

    status: str
    message: str
    moves: int


class _Interpreter:
    """Runs one checked program against a target, statement by statement."""

    def __init__(self, target: ScriptTarget, cancel: threading.Event | None):
        self.target, self.cancel = target, cancel
        self.names: dict = {}
        self.moves = 0

    def cancelled(self) -> bool:
        return self.cancel is not None and self.cancel.is_set()

    def statement(self, node) -> None:
        if isinstance(node, Assign):
            self.names[node.name] = self.expr(node.value)
        else:
            self.call(node)

    def expr(self, node):
        if isinstance(node, Num):
            return float(node.text)
        if isinstance(node, Const):
            return node.value
        if isinstance(node, Var):
            return self.names[node.name]
        if isinstance(node, ListLit):
            values = [float(self.expr(item)) for item in node.items]
            return self._pose(values, node) if node.is_pose else tuple(values)
        if isinstance(node, Neg):
            return -self.expr(node.operand)
        if isinstance(node, BinOp):
            return _arith(node.op, self.expr(node.left), self.expr(node.right), node, ScriptStopped)
        return self.call(node)

    def _pose(self, values: list, node: Node) -> Pose:
        if not np.all(np.isfinite(values)):
            raise ScriptStopped(f"{node.where}: the pose contains NaN or infinite values")
        return pose_from_urscript(values)

    def call(self, node: Call):
        args = {name: self.expr(value) for name, value in bind(node).items()}
        return getattr(self, f"_{node.name}")(node, **args)

    def _move(self, node: Call, result: MoveResult, r) -> None:
        self.moves += 1
        if not result.success:
            raise ScriptStopped(f"{node.where}: {node.name} refused: {result.reason}")
        if r:
            self.target.log(f"{node.where}: {node.name} blend radius r={r} accepted, not blended")

    def _movej(self, node, q, a=None, v=None, t=None, r=None):
        timing = _timing(a, v, t)
        if isinstance(q, Pose):
            self._move(node, self.target.movej_pose(q, timing), r)
        else:
            self._move(node, self.target.movej(np.array(q, dtype=float), timing), r)

    def _movel(self, node, pose, a=None, v=None, t=None, r=None):
        self._move(node, self.target.movel(pose, _timing(a, v, t)), r)

    def _sleep(self, node, t):
        if not (np.isfinite(t) and t >= 0.0):
            raise ScriptStopped(f"{node.where}: sleep() needs a finite time >= 0 s, got {t}")
        try:
            self.target.sleep(t)
        except MoveRefused as refusal:
            raise ScriptStopped(f"{node.where}: sleep() refused: {refusal.reason}") from None

    def _stopj(self, node, a):
        """Decelerate the joints to rest at ``a`` (rad/s^2): each move here ends at its target before the next
        statement runs, so the arm is at rest already and nothing moves."""
        _deceleration(node, "a", a)

    def _stopl(self, node, a, aRot=None):  # noqa: N803 (URScript's name)
        """Decelerate the tool to rest at ``a`` (m/s^2; ``aRot`` rad/s^2): as stopj, the arm is at rest."""
        _deceleration(node, "a", a)
        if aRot is not None:
            _deceleration(node, "aRot", aRot)

    def _pose_inv(self, node, p_from):
        return Pose.from_matrix(np.linalg.inv(p_from.matrix()))

    def _pose_add(self, node, p_1, p_2):
        """URScript's pose addition: the positions added, the rotations composed (R_1 R_2), both in base."""
        m = p_1.matrix() @ p_2.matrix()
        m[:3, 3] = p_1.position + p_2.position
        return Pose.from_matrix(m)

    def _pose_trans(self, node, p_from, p_from_to):
        return Pose.from_matrix(p_from.matrix() @ p_from_to.matrix())

    def _get_forward_kin(self, node):
        return self.target.tcp_pose()

    _get_actual_tcp_pose = _get_forward_kin

    def _get_actual_joint_positions(self, node):
        return tuple(float(q) for q in self.target.joints())

    def _textmsg(self, node, s1, s2=""):
        self.target.log(format_value(s1) + format_value(s2))


def _deceleration(node: Call, name: str, value: float) -> None:
    if not (np.isfinite(value) and value > 0.0):
        raise ScriptStopped(f"{node.where}: {node.name}() needs a finite deceleration {name} > 0, got {value}")


def _timing(a, v, t) -> MoveTiming:
    """URScript's a, v, t: t = 0 means "not set"; a negative t is passed on for the move to refuse."""
    return MoveTiming(speed=v, accel=a, duration_s=None if t is None or t == 0.0 else t)


def format_value(value) -> str:
    """A value as URScript's textmsg prints it (poses as p[...], lists as [...])."""
    if isinstance(value, Pose):
        return "p[" + ", ".join(f"{x:.6g}" for x in pose_to_urscript(value)) + "]"
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{x:.6g}" for x in value) + "]"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def run(program: Program | str, target: ScriptTarget, cancel: threading.Event | None = None,
        playing: threading.Event | None = None) -> ScriptOutcome:
    """Run a program (text is compiled first, raising ScriptRejected) until it ends, stops or is cancelled.

    ``cancel`` is checked before every statement: a set event ends the run there ("cancelled"). While
    ``playing`` is clear (a pause) the run waits before its next statement.
    """
    program = program if isinstance(program, Program) else compile_program(program)
    interpreter = _Interpreter(target, cancel)
    for statement in program.body:
        while playing is not None and not playing.is_set() and not interpreter.cancelled():
            playing.wait(PAUSE_POLL_S)
        if interpreter.cancelled():
            break
        try:
            interpreter.statement(statement)
        except ScriptStopped as stop:
            return ScriptOutcome("stopped", f"program {program.label} stopped at {stop}", interpreter.moves)
    if interpreter.cancelled():
        return ScriptOutcome("cancelled", f"program {program.label} cancelled", interpreter.moves)
    return ScriptOutcome("finished", f"program {program.label} finished ({interpreter.moves} moves)", interpreter.moves)
