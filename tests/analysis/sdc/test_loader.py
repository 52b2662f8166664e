"""The check-sdc loader: a model or one clean SDCFileError for any input, never code run.

Fuzzed with Hypothesis: random text, random TOML documents, random expression trees
(valid ones compared against sympy built directly, invalid ones must be rejected),
and the nasty inputs of the issue.  A sentinel proves nothing is executed.
"""
from __future__ import annotations

import builtins
import json
import math
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.sdc._loader import load_sdc, loads_sdc, parse_expression
from vehicle_workbench.analysis.sdc._model import SDCFileError, SDCModel

X1, X2 = sp.symbols("x1 x2", real=True)
G = sp.Rational(981, 100)
SCOPE = {"x1": X1, "x2": X2, "g": G}
EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"

PENDULUM = """
name = "p"
states = ["x1", "x2"]
inputs = ["u"]
[parameters]
g = 9.81
[model]
f = [{f0}, {f1}]
B = [["0"], ["1"]]
A = [["0", "1"], [{a10}, "0"]]
[domain]
x1 = [-3.0, 3.0]
x2 = [-5.0, 5.0]
"""


def _toml(f0='"x2"', f1='"-g*sin(x1)"', a10='"-g*sinc(x1)"', extra=""):
    return PENDULUM.format(f0=f0, f1=f1, a10=a10) + extra


# -- the sentinel: anything that executed file content would trip it ---------------------
class _Tripwire:
    """Replaces eval/exec/sympify/parse_expr (and compile, except ast.parse's
    syntax-tree-only compile) while the loader runs; also the builtin ``boom()``."""

    def __init__(self, monkeypatch):
        self.calls = []
        self.monkeypatch = monkeypatch

    def trip(self, *args, **kwargs):
        self.calls.append(args[:1])
        raise AssertionError("file content was executed")

    def __enter__(self):
        import ast

        import sympy.parsing.sympy_parser as parser

        real_compile, real_exec, real_eval = builtins.compile, builtins.exec, builtins.eval

        def compile_(source, filename, mode, flags=0, *args, **kwargs):
            if not flags & ast.PyCF_ONLY_AST:
                self.trip(source)
            return real_compile(source, filename, mode, flags, *args, **kwargs)

        def guarded(real):
            def run(code, *args, **kwargs):
                # importing a module (a code object of a real file) is not file content
                if not (hasattr(code, "co_filename") and not code.co_filename.startswith("<")):
                    self.trip(code)
                return real(code, *args, **kwargs)
            return run
        mp = self.monkeypatch
        mp.setattr(builtins, "boom", self.trip, raising=False)
        mp.setattr(builtins, "eval", guarded(real_eval))
        mp.setattr(builtins, "exec", guarded(real_exec))
        mp.setattr(builtins, "compile", compile_)
        mp.setattr(parser, "parse_expr", self.trip)
        mp.setattr(sp, "sympify", self.trip)
        mp.setattr(sp, "parse_expr", self.trip)
        return self

    def __exit__(self, *exc):
        self.monkeypatch.undo()
        assert not self.calls, f"file content reached eval/exec/sympify: {self.calls}"
        return False


@pytest.fixture
def tripwire(monkeypatch):
    return _Tripwire(monkeypatch)


def _outcome(fn, *args):
    """'ok' or the SDCFileError; anything else propagates and fails the test."""
    try:
        return fn(*args)
    except SDCFileError as exc:
        assert str(exc) and exc.field
        return exc


NASTY = [
    "__import__('os').system('touch {marker}')",
    "__import__",
    "boom()",
    "x1.__class__.__base__.__subclasses__()",
    "sin.__globals__",
    "(lambda: boom())()",
    "lambda x1: x1",
    "[boom() for _ in (1,)]",
    "{boom() for _ in (1,)}",
    "{1: boom()}",
    "(boom() for _ in (1,))",
    "x1[0]",
    "x1[::-1]",
    "sin(*x1)",
    "sin(x=x1)",
    "f'{boom()}'",
    "open('{marker}', 'w')",
    "exec('boom()')",
    "eval('1')",
    "getattr(x1, 'subs')",
    "2**10**10",
    "9**9**9**9",
    "x1**100000",
    "(x1**64)**64",
    "10**4000 * 10**4000 * 10**4000",
    "1" + "0" * 5000,
    "1e999",
    "-1e999",
    "nan",
    "x1 if x1 else x2",
    "x1 and x2",
    "x1 == x2",
    "x1 := 3",
    "await x1",
    "yield x1",
    "x1; boom()",
    "x1\nboom()",
    "x1 // 2",
    "x1 % 2",
    "x1 ^ 2",
    "x1 @ x2",
    "~x1",
    "not x1",
    "1/0",
    "x1/(x2 - x2)",
    "log(0)",
    "sqrt(-1)",
    "0**-1",
    "1j",
    "'text'",
    "b'bytes'",
    "...",
    "None",
    "True",
    "",
    "   ",
    "(" * 500 + "x1" + ")" * 500,
    "-" * 100_000 + "x1",
    "+".join(["x1"] * 5000),
    "sin(" * 80 + "x1" + ")" * 80,
    "\x00",
    "x1 # comment",
    "sinc",
    "sin()",
    "sin(x1, x2)",
    "pi(x1)",
    "u",
    "y",
]


@pytest.mark.parametrize("text", NASTY, ids=range(len(NASTY)))
def test_nasty_expressions_are_rejected_cleanly(text, tmp_path, tripwire):
    marker = tmp_path / "pwned"
    text = text.replace("{marker}", str(marker))
    with tripwire:
        result = _outcome(parse_expression, text, SCOPE, "model.f[1]")
    assert isinstance(result, SDCFileError), f"accepted {text[:40]!r} as {result}"
    assert result.field == "model.f[1]"
    assert not marker.exists()


@pytest.mark.parametrize("text", NASTY[:30], ids=range(30))
def test_nasty_expressions_in_a_file(text, tmp_path, tripwire):
    marker = tmp_path / "pwned"
    text = text.replace("{marker}", str(marker))
    with tripwire:
        result = _outcome(loads_sdc, _toml(f1=json.dumps(text)))
    assert isinstance(result, SDCFileError) and result.field == "model.f[1]"
    assert not marker.exists()


# -- random expression trees with a sympy oracle ------------------------------------------
FUNCS = {"sin": sp.sin, "cos": sp.cos, "exp": sp.exp, "atan": sp.atan, "tanh": sp.tanh,
         "sinc": sp.sinc, "abs": sp.Abs, "sign": sp.sign}
_leaf = st.one_of(
    st.sampled_from([("x1", X1), ("x2", X2), ("g", G), ("pi", sp.pi)]),
    st.integers(0, 50).map(lambda k: (str(k), sp.Integer(k))),
    st.sampled_from(["0.5", "2.25", "1e-3", "3.0"]).map(lambda t: (t, sp.Rational(t))),
)


def _combine(children):
    def binary(pair):
        (a, ea), (b, eb), op = pair
        if op == "**":
            return (f"({a})**2", ea ** 2)
        return (f"({a}) {op} ({b})", {"+": ea + eb, "-": ea - eb, "*": ea * eb}[op])
    return st.one_of(
        st.tuples(children, children, st.sampled_from(["+", "-", "*", "**"])).map(binary),
        st.tuples(st.sampled_from(sorted(FUNCS)), children).map(
            lambda p: (f"{p[0]}({p[1][0]})", FUNCS[p[0]](p[1][1]))),
        children.map(lambda c: (f"-({c[0]})", -c[1])),
        st.tuples(children, st.integers(1, 9)).map(
            lambda p: (f"({p[0][0]}) / {p[1]}", p[0][1] / p[1])),
    )


VALID_TREES = st.recursive(_leaf, _combine, max_leaves=12)


@given(VALID_TREES)
def test_valid_trees_build_the_same_sympy_object(tree):
    text, oracle = tree
    assert parse_expression(text, SCOPE, "f") == oracle


_BAD_WRAPPERS = [
    "({})." + "real", "({})[0]", "(lambda: {})()", "[{} for _ in (1,)]", "f'{{{}}}'",
    "sin(*({},))", "sin(x={})", "boom({})", "eval('{}')", "({}) // 2", "({}) ^ 2",
    "({}) if x1 else 0", "__import__('os')", "({})**1000", "({}) == 1", "not ({})",
]


@given(VALID_TREES, st.sampled_from(_BAD_WRAPPERS), st.sampled_from(["+", "*", "-"]))
def test_trees_with_a_forbidden_part_are_rejected(tree, wrapper, op):
    bad = wrapper.format(tree[0])
    text = f"({tree[0]}) {op} ({bad})"
    result = _outcome(parse_expression, text, SCOPE, "model.A[1][0]")
    assert isinstance(result, SDCFileError)


@given(st.text(max_size=300))
def test_random_text_as_an_expression(text):
    result = _outcome(parse_expression, text, SCOPE, "f")
    assert isinstance(result, (SDCFileError, sp.Expr))
    if isinstance(result, sp.Expr):
        assert result.free_symbols <= {X1, X2}


_PY_CHARS = st.sampled_from(list("x12+-*/().,_ []:'{}=\n\"") + ["sin", "**", "lambda",
                                                                   "for", "in", "if"])


@given(st.lists(_PY_CHARS, max_size=40).map("".join))
def test_random_python_like_text(text):
    with pytest.MonkeyPatch.context() as mp, _Tripwire(mp):
        result = _outcome(parse_expression, text, SCOPE, "f")
    assert isinstance(result, (SDCFileError, sp.Expr))


@given(st.text(max_size=600))
@settings(max_examples=80)
def test_random_text_as_a_file(text):
    result = _outcome(loads_sdc, text)
    assert isinstance(result, (SDCFileError, SDCModel))


_toml_scalar = st.one_of(
    st.integers(-10**6, 10**6).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(
        lambda v: "nan" if math.isnan(v) else ("inf" if v == math.inf else
                                               "-inf" if v == -math.inf else repr(v))),
    st.text(max_size=20).map(json.dumps),
    VALID_TREES.map(lambda t: json.dumps(t[0])),
    st.sampled_from(['"x1"', '"y"', '"__import__(\'os\')"', "true", '"1/0"']),
)
_toml_value = st.recursive(_toml_scalar,
                           lambda inner: st.lists(inner, max_size=3).map(
                               lambda xs: "[" + ", ".join(xs) + "]"), max_leaves=8)


@st.composite
def _documents(draw):
    """A pendulum file with random sections replaced or removed."""
    sections = {
        "head": 'name = "p"\nstates = ["x1", "x2"]\ninputs = ["u"]\n',
        "parameters": "[parameters]\ng = 9.81\n",
        "model": '[model]\nf = ["x2", "-g*sin(x1)"]\nB = [["0"], ["1"]]\n'
                 'A = [["0", "1"], ["-g*sinc(x1)", "0"]]\n',
        "domain": "[domain]\nx1 = [-3.0, 3.0]\nx2 = [-5.0, 5.0]\n",
        "weights": "[weights]\nQ = [[1, 0], [0, 1]]\nR = [[1]]\n",
    }
    keys = {"head": ["name", "states", "inputs"], "parameters": ["g", "x1", "sin"],
            "model": ["f", "B", "A", "b", "C"], "domain": ["x1", "x2", "x3"],
            "weights": ["Q", "R", "S"]}
    out = []
    for name, body in sections.items():
        choice = draw(st.sampled_from(["keep", "keep", "drop", "mutate"]))
        if choice == "drop":
            continue
        if choice == "mutate":
            key = draw(st.sampled_from(keys[name]))
            header = "" if name == "head" else f"[{name}]\n"
            body = header + f"{key} = {draw(_toml_value)}\n"
        out.append(body)
    return "".join(out)


@given(_documents())
@settings(max_examples=120)
def test_random_documents(doc):
    with pytest.MonkeyPatch.context() as mp, _Tripwire(mp):
        result = _outcome(loads_sdc, doc)
    assert isinstance(result, (SDCFileError, SDCModel))


def test_the_strategies_reach_both_outcomes():
    """The document strategy produces valid models and errors in every section."""
    from hypothesis import find

    find(_documents(), lambda d: isinstance(_outcome(loads_sdc, d), SDCModel))
    for field in ("model", "domain", "weights", "parameters", "states"):
        find(_documents(), lambda d, f=field: isinstance(e := _outcome(loads_sdc, d),
                                                          SDCFileError)
             and e.field.startswith(f))


# -- file-level errors: one message naming the field ---------------------------------------
@pytest.mark.parametrize("doc, field", [
    (_toml(f0='"y"'), "model.f[0]"),
    (_toml(f1='"u*x1"'), "model.f[1]"),
    (_toml(a10='"x1.real"'), "model.A[1][0]"),
    (_toml().replace('B = [["0"], ["1"]]', 'B = [["0"]]'), "model.B"),
    (_toml().replace('A = [["0", "1"], ["-g*sinc(x1)", "0"]]', 'A = [["0", "1"], ["0"]]'),
     "model.A[1]"),
    (_toml().replace("x2 = [-5.0, 5.0]\n", ""), "domain.x2"),
    (_toml().replace("x2 = [-5.0, 5.0]", "x2 = [5.0, -5.0]"), "domain.x2"),
    (_toml().replace("x2 = [-5.0, 5.0]", "x2 = [nan, 5.0]"), "domain.x2"),
    (_toml().replace("x2 = [-5.0, 5.0]", "x2 = [-inf, 5.0]"), "domain.x2"),
    (_toml().replace("x2 = [-5.0, 5.0]", "x2 = [-5.0, 5.0]\nx3 = [0, 1]"), "domain.x3"),
    (_toml().replace("g = 9.81", "g = nan"), "parameters.g"),
    (_toml().replace("g = 9.81", 'g = "9.81*x1"'), "parameters.g"),
    (_toml().replace("g = 9.81", "g = 1e999999999"), "parameters.g"),
    (_toml().replace("g = 9.81", "x1 = 1"), "parameters.x1"),
    (_toml().replace('states = ["x1", "x2"]', 'states = ["x1", "x1"]'), "states"),
    (_toml().replace('states = ["x1", "x2"]', 'states = ["x1", "sin"]'), "states[1]"),
    (_toml().replace('states = ["x1", "x2"]', 'states = ["x1", "lambda"]'), "states[1]"),
    (_toml().replace('inputs = ["u"]', "inputs = []"), "inputs"),
    (_toml().replace("[domain]", "[domain]\n").replace("[model]", "[modle]"), "modle"),
    (_toml(extra="[weights]\nQ = [[1, 0], [0, -1]]\n"), "weights.Q"),
    (_toml(extra="[weights]\nQ = [[1, 2], [0, 1]]\n"), "weights.Q"),
    (_toml(extra="[weights]\nR = [[0]]\n"), "weights.R"),
    (_toml(extra="[weights]\nR = [[1, 0]]\n"), "weights.R[0]"),
    (_toml(extra='[weights]\nR = [["1"]]\n'), "weights.R[0][0]"),
    ("states = [", "file"),
    ("", "states"),
])
def test_bad_files_name_the_field(doc, field):
    with pytest.raises(SDCFileError) as info:
        loads_sdc(doc)
    assert info.value.field == field, str(info.value)


def test_unreadable_and_binary_files(tmp_path):
    with pytest.raises(SDCFileError, match="cannot read"):
        load_sdc(tmp_path / "missing.toml")
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe\x00name")
    with pytest.raises(SDCFileError, match="UTF-8"):
        load_sdc(path)


def test_numbers_are_exact_and_multiline_expressions_work():
    model = loads_sdc(_toml(f1='"""-g*\n  sin(x1)"""'))
    assert model.f[1] == -G * sp.sin(X1)
    assert model.parameters["g"] == G
    assert model.domain[0] == (-3, 3)


@pytest.mark.parametrize("name", ["pendulum", "braking_chord", "braking_secant"])
def test_example_files_load(name):
    model = load_sdc(EXAMPLES / f"{name}.sdc.toml")
    assert model.name == name and model.A.shape == (model.n, model.n)
    assert model.B.shape == (model.n, model.m)
