r"""The safe TOML loader of ``workbench check-sdc``.

The file format: top-level ``name`` (optional), ``states`` and ``inputs`` (lists of
names), a ``[parameters]`` table of numbers (optional), a ``[model]`` table with ``f``
(one expression per state), ``B`` (``n x m`` rows), ``A`` (``n x n`` rows) and the
optional bias ``b``, a ``[domain]`` table giving ``[low, high]`` for every state, and
an optional ``[weights]`` table with the matrices ``Q`` and ``R`` (default identities),
and an optional ``[check]`` table of test settings (:mod:`analysis.sdc._check_table`:
validated here, read by the pytest plugin).  Any other key is an error.  An expression
is a string (or a number).

A file is parsed with :mod:`tomllib` (numbers as :class:`decimal.Decimal`, so ``9.81``
means 981/100 exactly) and every expression string is parsed by :func:`ast.parse`
into a syntax tree that is **walked**, never run: only numbers, the declared names,
``+ - * / **``, unary ``±`` and calls of the whitelisted functions (``sin cos tan exp
log sqrt atan sinc abs sign tanh``) are turned into sympy objects, node by node.
Nothing from a file reaches ``eval``, ``exec``, ``compile``, ``sympify`` or
``parse_expr``.  Anything else -- attribute access, subscripts, lambdas,
comprehensions, f-strings, keywords, starred arguments, ``__import__`` or any other
name -- is rejected, as are exponents larger than :data:`~analysis.sdc._model.MAX_EXPONENT`,
numbers whose float overflows, constant parts that are not real and finite (``log(0)``,
``(-8)**(1/3)``), deep nesting and over-long text.  Names (states, inputs, parameters)
are plain identifiers in Unicode normal form NFKC, not reserved
(:func:`~analysis.sdc._model.check_name`).  The file is read only if it is a regular
file, with a bound on its size.  Every problem is one
:class:`~analysis.sdc._model.SDCFileError` naming the field.

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x", real=True)
>>> parse_expression("-g*sin(x)/2", {"x": x, "g": sp.Rational(981, 100)}, "model.f[1]")
-981*sin(x)/200
>>> parse_expression("__import__('os')", {"x": x}, "model.f[0]")
Traceback (most recent call last):
...
vehicle_workbench.proofs.infra.errors.SDCFileError: model.f[0]: calls __import__, which is ...
"""

from __future__ import annotations

import ast
import os
import tomllib
import warnings
from collections.abc import Mapping, Sequence
from decimal import Decimal
from pathlib import Path
from typing import Any

import sympy as sp

from vehicle_workbench.analysis.sdc._check_table import check_table
from vehicle_workbench.analysis.sdc._model import (
    FUNCTIONS,
    MAX_BITS,
    MAX_EXPONENT,
    SDCFileError,
    SDCModel,
    check_constant,
    check_name,
    field_key,
    sdc_model,
    to_rational,
    walk_checked,
)
from vehicle_workbench.proofs.infra.errors import InvalidArgumentType
from vehicle_workbench.proofs.infra.growth import Shape, shape, shape_problem
from vehicle_workbench.proofs.infra.safe_io import read_regular, regular_file_problem

__all__ = ["load_sdc", "loads_sdc", "parse_expression", "MAX_TEXT", "MAX_NODES", "MAX_DEPTH"]

#: Longest expression text (characters), syntax-tree size and nesting depth accepted.
MAX_TEXT = 20_000
MAX_NODES = 4_000
MAX_DEPTH = 60
_MAX_FILE = 2_000_000

_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_UNARY = {ast.USub: "-", ast.UAdd: "+"}
_HINTS = {ast.BitXor: " (use ** for powers)", ast.FloorDiv: "", ast.Mod: "", ast.MatMult: ""}
_CONSTANTS = {"pi": sp.pi}
_TOP_KEYS = {
    "name",
    "states",
    "inputs",
    "parameters",
    "definitions",
    "model",
    "domain",
    "weights",
    "check",
}
#: Names a constant expression (a parameter, a domain bound) may use besides numbers.
_EXACT = {"pi": sp.pi, "e": sp.E}
_MODEL_KEYS = {"f", "B", "A", "b"}


def _describe(node: ast.AST) -> str:
    return {
        ast.Attribute: "attribute access",
        ast.Subscript: "subscripts",
        ast.Lambda: "lambdas",
        ast.ListComp: "comprehensions",
        ast.SetComp: "comprehensions",
        ast.DictComp: "comprehensions",
        ast.GeneratorExp: "comprehensions",
        ast.JoinedStr: "f-strings",
        ast.Starred: "starred arguments",
        ast.Compare: "comparisons",
        ast.BoolOp: "and/or",
        ast.IfExp: "conditional expressions",
        ast.NamedExpr: "assignments",
        ast.Await: "await",
        ast.Yield: "yield",
        ast.Tuple: "tuples",
        ast.List: "lists",
        ast.Dict: "dicts",
        ast.Set: "sets",
        ast.Slice: "slices",
    }.get(type(node), type(node).__name__)


def _syntax_tree(text: object, field: str) -> ast.Expression:
    if not isinstance(text, str):
        raise SDCFileError(
            field, f"expected an expression string or a number, got {type(text).__name__}"
        )
    if len(text) > MAX_TEXT:
        raise SDCFileError(field, f"expression longer than {MAX_TEXT} characters")
    if "\x00" in text:
        raise SDCFileError(field, "NUL character in expression")
    if "#" in text:  # with newlines made spaces, a comment would swallow the rest
        raise SDCFileError(field, "'#' inside an expression; put TOML comments outside the string")
    flat = " ".join(text.split())  # TOML multi-line strings: newlines are spaces
    if not flat:
        raise SDCFileError(field, "empty expression")
    try:
        with warnings.catch_warnings():  # "1(2)" or "'\\d'" warn on stderr; a rejection follows
            warnings.simplefilter("ignore")
            tree = ast.parse(flat, mode="eval")
    except SyntaxError as exc:
        raise SDCFileError(field, f"not a valid expression ({exc.msg})") from None
    except (ValueError, RecursionError, MemoryError, OverflowError) as exc:
        raise SDCFileError(
            field, f"not a valid expression ({type(exc).__name__}: {str(exc)[:80]})"
        ) from None
    # size and depth, iteratively (a recursive walk could itself overflow);
    # a chain a + b + c ... counts as one level
    stack: list[tuple[ast.AST, int]] = [(tree.body, 1)]
    count = 0
    while stack:
        node, depth = stack.pop()
        count += 1
        if count > MAX_NODES:
            raise SDCFileError(field, f"expression has more than {MAX_NODES} parts")
        if depth > MAX_DEPTH:
            raise SDCFileError(field, f"expression nested deeper than {MAX_DEPTH} levels")
        for child in ast.iter_child_nodes(node):
            same_chain = (
                isinstance(node, ast.BinOp)
                and isinstance(child, ast.BinOp)
                and child is node.left
                and type(node.op) in (ast.Add, ast.Sub, ast.Mult, ast.Div)
                and type(child.op) in (ast.Add, ast.Sub, ast.Mult, ast.Div)
            )
            stack.append((child, depth if same_chain else depth + 1))
    return tree


def _number(value: Any, field: str) -> sp.Expr:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SDCFileError(field, f"constant {value!r} is not allowed (numbers only)")
    if isinstance(value, int) and value.bit_length() > MAX_BITS:
        raise SDCFileError(field, f"number too large (more than {MAX_BITS} bits)")
    if isinstance(value, float) and value in (float("inf"), float("-inf")):
        raise SDCFileError(field, "a number too large for a float (it overflows to inf)")
    return to_rational(value, field)


def _guard(value: sp.Expr, field: str, measured: Shape) -> sp.Expr:
    """``value`` if it is a real, finite expression of bounded size, else the error.

    The flags come from ``measured`` (:func:`~proofs.infra.growth.shape`, one walk of
    the DAG for the whole file), never from a tree walk: a definition used twice in
    each of 40 others is a tree of :math:`2^{40}` nodes, and ``free_symbols`` or
    ``has`` on it would never return."""
    problem = shape_problem(measured)
    if problem:
        raise SDCFileError(
            field,
            f"too large for the checker's symbolic steps: {problem}, "
            "with the definitions it uses substituted",
        )
    if not measured.free:  # a constant part: real, finite, a float's magnitude
        check_constant(value, field)
    if value.is_Number:
        if not value.is_finite or value is sp.nan:
            raise SDCFileError(field, "division by zero or a non-finite number")
        if (
            value.is_Rational
            and max(int(value.p).bit_length(), int(value.q).bit_length()) > MAX_BITS
        ):
            raise SDCFileError(field, "number too large")
    elif measured.nonfinite:
        raise SDCFileError(field, "division by zero or a non-finite number")
    if measured.imaginary:
        raise SDCFileError(
            field, "the expression is not real (e.g. sqrt or log of a negative number)"
        )
    return value


def _power(base: sp.Expr, exponent: sp.Expr, field: str) -> sp.Expr:
    if exponent.is_Number:
        if abs(exponent) > MAX_EXPONENT:
            raise SDCFileError(field, f"exponent {exponent} is larger than {MAX_EXPONENT}")
        if exponent.is_Rational and exponent.q > MAX_EXPONENT:
            raise SDCFileError(
                field, f"exponent {exponent} has a denominator larger than {MAX_EXPONENT}"
            )
    elif exponent.free_symbols and base.is_Rational and base <= 0:
        raise SDCFileError(field, "a variable power of a non-positive number is not real")
    if (
        base.is_Pow
        and base.exp.is_Number
        and exponent.is_Number
        and abs(base.exp * exponent) > MAX_EXPONENT
    ):
        raise SDCFileError(field, f"exponent {base.exp * exponent} is larger than {MAX_EXPONENT}")
    return sp.Pow(base, exponent)


def parse_expression(
    text: str | int | Decimal,
    names: Mapping[str, sp.Expr],
    field: str,
    witnesses: list[sp.Expr] | None = None,
    witnesses_of: Mapping[str, Sequence[sp.Expr]] | None = None,
    shapes: dict | None = None,
) -> sp.Expr:
    """Build a sympy expression from a file's text by walking its syntax tree.

    sympy folds while it builds: ``log(x - 5) - log(x - 5)`` becomes 0 and
    ``sqrt(x - 5)**2/(x - 5)`` becomes 1, erasing parts that are undefined on the whole
    box.  So every partial operation of the text (a quotient, a power that is not a
    non-negative integer, ``log``, ``sqrt``, ``tan``) is also appended, as built, to
    ``witnesses``: the checker proves each real and finite on the domain before it
    proves anything about the pair (``SDCModel.guards``).

    Parameters
    ----------
    text : str, int or decimal.Decimal
        The expression (or a TOML number).
    names : Mapping[str, sympy.Expr]
        What each allowed name means (a state symbol or a parameter's rational value).
    field : str
        Where the text comes from, for the error message.
    witnesses : list of sympy.Expr, optional
        Where the partial sub-expressions (with free symbols) are appended.
    witnesses_of : Mapping[str, sequence of sympy.Expr], optional
        The witnesses of each name that stands for a definition: a use of the name
        appends them too.
    shapes : dict, optional
        The memo of :func:`~proofs.infra.growth.shape`, shared by the expressions of
        one file: every value built is measured on the DAG (its tree size and depth,
        definitions substituted, bounded by :data:`~proofs.infra.growth.MAX_TREE_NODES`
        and :data:`~proofs.infra.growth.MAX_EXPRESSION_DEPTH`) before anything walks it.

    Returns
    -------
    sympy.Expr
        The expression, with exact rational numbers.

    Raises
    ------
    SDCFileError
        Naming ``field``, for anything outside the whitelist of the module docstring.
    """
    if isinstance(text, Decimal) or (isinstance(text, int) and not isinstance(text, bool)):
        return to_rational(text, field)
    tree = _syntax_tree(text, field)
    shapes = {} if shapes is None else shapes
    # post-order walk with an explicit stack: no recursion on user input
    results: dict[int, sp.Expr] = {}
    stack: list[tuple[ast.AST, bool]] = [(tree.body, False)]
    used: set[str] = set()  # definitions whose witnesses are appended already
    while stack:
        node, ready = stack.pop()
        if not ready:
            children = _children(node, field)
            stack.append((node, True))
            stack.extend((c, False) for c in reversed(children))
            continue
        value = _build(node, results, names, field)
        measured = shape(value, shapes)
        value = _guard(value, field, measured)
        results[id(node)] = value
        if witnesses is not None:
            if isinstance(node, ast.Name) and witnesses_of and node.id in witnesses_of:
                if node.id not in used:
                    used.add(node.id)
                    witnesses.extend(witnesses_of[node.id])
            elif _partial(node) and measured.free:
                witnesses.append(value)
    return results[id(tree.body)]


def _partial(node: ast.AST) -> bool:
    """Whether the operation at ``node`` is defined only on part of the reals."""
    if isinstance(node, ast.BinOp):
        return isinstance(node.op, (ast.Div, ast.Pow))
    # _children let through only calls of a name
    return (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id in ("log", "sqrt", "tan")
    )


def _children(node: ast.AST, field: str) -> list[ast.AST]:
    if isinstance(node, ast.BinOp):
        if type(node.op) not in _BINARY:
            raise SDCFileError(
                field,
                f"operator {type(node.op).__name__} is not allowed"
                + _HINTS.get(type(node.op), "")
                + "; use + - * / **",
            )
        return [node.left, node.right]
    if isinstance(node, ast.UnaryOp):
        if type(node.op) not in _UNARY:
            raise SDCFileError(field, f"operator {type(node.op).__name__} is not allowed")
        return [node.operand]
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name):
            raise SDCFileError(
                field,
                f"calls {_describe(node.func)}; only the functions "
                + " ".join(FUNCTIONS)
                + " may be called",
            )
        if node.func.id not in FUNCTIONS:
            raise SDCFileError(
                field, f"calls {node.func.id}, which is not one of " + " ".join(FUNCTIONS)
            )
        if node.keywords or len(node.args) != 1 or isinstance(node.args[0], ast.Starred):
            raise SDCFileError(field, f"{node.func.id} takes exactly one plain argument")
        return [node.args[0]]
    if isinstance(node, (ast.Constant, ast.Name)):
        return []
    raise SDCFileError(
        field,
        f"{_describe(node)}: not allowed in an expression (numbers, "
        "declared names, + - * / ** and calls of " + " ".join(FUNCTIONS) + " only)",
    )


def _build(
    node: ast.AST, results: dict[int, sp.Expr], names: Mapping[str, sp.Expr], field: str
) -> sp.Expr:
    if isinstance(node, ast.Constant):
        return _number(node.value, field)
    if isinstance(node, ast.Name):
        if node.id in names:
            return names[node.id]
        if node.id in _CONSTANTS:
            return _CONSTANTS[node.id]
        if node.id in FUNCTIONS:
            raise SDCFileError(field, f"function {node.id} used without an argument")
        raise SDCFileError(
            field, f"undeclared name {node.id!r} (declare it in states, inputs or parameters)"
        )
    if isinstance(node, ast.UnaryOp):
        operand = results[id(node.operand)]
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.BinOp):
        left, right = results[id(node.left)], results[id(node.right)]
        op = type(node.op)
        if op is ast.Add:
            return left + right
        if op is ast.Sub:
            return left - right
        if op is ast.Mult:
            return left * right
        if op is ast.Div:
            if right == 0:
                raise SDCFileError(field, "division by zero")
            return left / right
        return _power(left, right, field)
    assert isinstance(node, ast.Call) and isinstance(node.func, ast.Name)  # see _children
    return FUNCTIONS[node.func.id](results[id(node.args[0])])


def _get(table: Mapping, key: str, field: str, kind: type, required: bool = True):
    if key not in table:
        if required:
            raise SDCFileError(field, "missing")
        return None
    value = table[key]
    if not isinstance(value, kind):
        raise SDCFileError(
            field,
            f"expected a {'table' if kind is dict else kind.__name__}, got {type(value).__name__}",
        )
    return value


def _names(value, field: str) -> list[str]:
    if not isinstance(value, list):
        raise SDCFileError(field, "expected a list of names")
    return [check_name(name, f"{field}[{i}]") for i, name in enumerate(value)]


def loads_sdc(text: str, *, default_name: str = "sdc") -> SDCModel:
    r"""Parse the text of a check-sdc TOML file into an :class:`SDCModel`.

    The expressions are parsed by walking their syntax trees over the whitelist of the
    module docstring (never evaluated); the result is validated by
    :func:`~analysis.sdc._model.sdc_model`.

    Parameters
    ----------
    text : str
        The TOML document (format in the module docstring).
    default_name : str
        The model's name when the file gives none.

    Returns
    -------
    SDCModel
        The validated model, parameters substituted as exact rationals.

    Raises
    ------
    SDCFileError
        Naming the field, for anything that is not a valid model; no other exception
        is raised for any text.

    Notes
    -----
    The work is bounded by the size of the expressions measured on their DAG (each
    definition counted at each use, :data:`~proofs.infra.growth.MAX_TREE_NODES`, and
    :data:`~proofs.infra.growth.MAX_EXPRESSION_DEPTH` levels), not by time: sympy's own
    evaluation as it builds (the sign queries of a sum raised to a negative power) can
    take minutes on a nest of quotients well inside those bounds.  Every front end
    (``workbench check-sdc``, :func:`~analysis.sdc._assert.assert_sdc`, the pytest
    plugin) therefore loads in the check process, under the time limit.
    InvalidArgumentType
        When ``text`` or ``default_name`` is not a str.

    Examples
    --------
    >>> model = loads_sdc('''
    ... states = ["x1", "x2"]
    ... inputs = ["u"]
    ... [parameters]
    ... g = 9.81
    ... [model]
    ... f = ["x2", "-g*sin(x1)"]
    ... B = [["0"], ["1"]]
    ... A = [["0", "1"], ["-g*sinc(x1)", "0"]]
    ... [domain]
    ... x1 = [-3.0, 3.0]
    ... x2 = [-5.0, 5.0]
    ... ''', default_name="pendulum")
    >>> model.name, model.names, model.f.T
    ('pendulum', ('x1', 'x2'), Matrix([[x2, -981*sin(x1)/100]]))
    >>> loads_sdc('states = ["x"]\ninputs = ["u"]\n[model]\nf = ["eval(x)"]')
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCFileError: model.f[0]: calls eval, which is not ...
    """
    if not isinstance(text, str):
        raise InvalidArgumentType(
            "text", f"expected the TOML text as a str, got {type(text).__name__}"
        )
    if not isinstance(default_name, str):
        raise InvalidArgumentType(
            "default_name", f"expected a str, got {type(default_name).__name__}"
        )
    try:
        return _loads(text, default_name)
    except RecursionError:  # a bound above was missed: still the loader's own error
        raise SDCFileError(
            "file", "nested too deeply to be read (the interpreter's recursion limit)"
        ) from None
    except MemoryError:
        raise SDCFileError("file", "too large to be read in the memory available") from None


def _loads(text: str, default_name: str) -> SDCModel:
    """The body of :func:`loads_sdc`, its argument types checked."""
    if len(text) > _MAX_FILE:
        raise SDCFileError("file", f"larger than {_MAX_FILE} characters")
    try:
        doc = tomllib.loads(text, parse_float=Decimal)
    except tomllib.TOMLDecodeError as exc:
        raise SDCFileError("file", f"not valid TOML ({exc}){_unicode_key_hint(text)}") from None
    except ValueError as exc:
        if "integer string conversion" in str(exc):  # Python's int-digits limit
            raise SDCFileError("file", "a number has more than 4300 digits") from None
        raise SDCFileError(
            "file", f"not valid TOML ({type(exc).__name__}: {str(exc)[:80]})"
        ) from None
    except (RecursionError, MemoryError, OverflowError) as exc:
        raise SDCFileError(
            "file", f"not valid TOML ({type(exc).__name__}: {str(exc)[:80]})"
        ) from None
    extra = set(doc) - _TOP_KEYS
    if extra:
        raise SDCFileError(
            field_key(sorted(extra)[0]),
            "unknown key (expected " + ", ".join(sorted(_TOP_KEYS)) + ")",
        )
    check_table(doc)  # the test settings: validated, not part of the model
    name = _get(doc, "name", "name", str, required=False) or default_name
    states = _names(_get(doc, "states", "states", list), "states")
    inputs = _names(_get(doc, "inputs", "inputs", list), "inputs")
    params = _get(doc, "parameters", "parameters", dict, required=False) or {}
    for key in params:
        check_name(key, f"parameters.{field_key(key)}")
        if key in states or key in inputs:
            raise SDCFileError(f"parameters.{key}", "is also a state or an input")
    if len(set(states)) != len(states):
        raise SDCFileError("states", "names must be distinct")
    if len(set(inputs)) != len(inputs):
        raise SDCFileError("inputs", "names must be distinct")
    symbols = {s: sp.Symbol(s, real=True) for s in (*states, *inputs)}
    values: dict[str, sp.Expr] = {}
    for k, v in params.items():
        values[k] = _constant(v, f"parameters.{k}", {**_EXACT, **values}, states)
    scope: dict[str, sp.Expr] = {**symbols, **values}
    definitions = _get(doc, "definitions", "definitions", dict, required=False) or {}
    defined: dict[str, tuple[sp.Expr, ...]] = {}
    shapes: dict = {}  # one DAG measure for the whole file (parse_expression)
    scope.update(_definitions(definitions, scope, states, inputs, defined, shapes))
    guards: list[sp.Expr] = []
    model = _get(doc, "model", "model", dict)
    extra = set(model) - _MODEL_KEYS
    if extra:
        raise SDCFileError(
            f"model.{field_key(sorted(extra)[0])}", "unknown key (expected f, B, A, b)"
        )

    def parse_vector(key: str, required: bool = True):
        value = _get(model, key, f"model.{key}", list, required)
        if value is None:
            return None
        return [
            parse_expression(v, scope, f"model.{key}[{i}]", guards, defined, shapes)
            if not isinstance(v, list)
            else _nested(f"model.{key}[{i}]")
            for i, v in enumerate(value)
        ]

    def parse_matrix(key: str):
        value = _get(model, key, f"model.{key}", list)
        rows = []
        for i, row in enumerate(value):
            if not isinstance(row, list):
                raise SDCFileError(f"model.{key}[{i}]", "expected a row (a list)")
            rows.append(
                [
                    parse_expression(v, scope, f"model.{key}[{i}][{j}]", guards, defined, shapes)
                    for j, v in enumerate(row)
                ]
            )
        return rows

    f = parse_vector("f")
    b = parse_vector("b", required=False)
    A = parse_matrix("A")
    B = parse_matrix("B")
    domain = _get(doc, "domain", "domain", dict)
    weights = _get(doc, "weights", "weights", dict, required=False) or {}
    extra = set(weights) - {"Q", "R"}
    if extra:
        raise SDCFileError(f"weights.{field_key(sorted(extra)[0])}", "unknown key (expected Q, R)")
    st = [symbols[s] for s in states]
    return sdc_model(
        name,
        st,
        [symbols[u] for u in inputs],
        f=f,
        B=B,
        A=A,
        b=b,
        domain={
            k: _bounds(v, f"domain.{field_key(k)}", {**_EXACT, **values}, states)
            for k, v in domain.items()
        },
        Q=_numbers(weights.get("Q"), "weights.Q"),
        R=_numbers(weights.get("R"), "weights.R"),
        parameters=values,
        guards=list(dict.fromkeys(guards)),
    )


def _unicode_key_hint(text: str) -> str:
    """A hint for the commonest TOML error of this format: a bare non-ASCII key."""
    for line in text.splitlines():
        key = line.split("=", 1)[0].strip() if "=" in line else ""
        if key and key[0] not in "\"'#[" and not key.isascii():
            return f'; quote non-ASCII keys: "{key}" = ...'
    return ""


def _names_used(text, field: str) -> set[str]:
    """The names an expression's text mentions (its syntax tree read, not run)."""
    if not isinstance(text, str):
        return set()
    tree = _syntax_tree(text, field)
    return {node.id for node in ast.walk(tree) if isinstance(node, ast.Name)}


def _definitions(
    table: Mapping,
    scope: Mapping[str, sp.Expr],
    states: list[str],
    inputs: list[str],
    witnesses_of: dict[str, tuple[sp.Expr, ...]] | None = None,
    shapes: dict | None = None,
) -> dict[str, sp.Expr]:
    """The ``[definitions]`` table, in order, each expanded (earlier names substituted).

    A definition may use states, parameters and earlier definitions; it may not use an
    input, itself or a later definition (so there is no cycle).  The work is linear in
    the table: one scope grows as the definitions are read, the witnesses of each are
    kept once (a definition used twice in each of the next would double them), and the
    size of what a definition stands for is measured on the DAG (``shapes``)."""
    names = list(table)
    position = {name: i for i, name in enumerate(names)}
    out: dict[str, sp.Expr] = {}
    visible = dict(scope)
    if witnesses_of is None:
        witnesses_of = {}
    shapes = {} if shapes is None else shapes
    checked: dict = {}  # walk_checked's memo, shared by the definitions
    for i, key in enumerate(names):
        field = f"definitions.{field_key(key)}"
        check_name(key, field)
        if key in scope:
            raise SDCFileError(field, "is also a state, an input or a parameter")
        text = table[key]
        if isinstance(text, bool) or not isinstance(text, (str, int, Decimal)):
            raise SDCFileError(
                field, f"expected an expression (a string), got {type(text).__name__}"
            )
        used = _names_used(text, field)
        if key in used:
            raise SDCFileError(field, "refers to itself (definitions cannot be recursive)")
        for name in sorted(used):
            if name in inputs:
                raise SDCFileError(
                    field,
                    f"uses the input {name!r} (a definition is a "
                    "function of the states and parameters only)",
                )
            if position.get(name, -1) > i:
                path = _cycle(table, name, key, field)
                raise SDCFileError(
                    field,
                    (
                        f"is part of a cycle: {' -> '.join(path)}"
                        if path
                        else f"uses {name!r}, defined later"
                    )
                    + " (a definition may use only earlier ones)",
                )
        own: list[sp.Expr] = []
        out[key] = visible[key] = parse_expression(text, visible, field, own, witnesses_of, shapes)
        walk_checked(out[key], field, checked)  # what sdc_model refuses, named here
        witnesses_of[key] = tuple(dict.fromkeys(own))
    return out


def _cycle(table: Mapping, start: str, goal: str, field: str) -> list[str] | None:
    """A chain of definitions from ``goal`` through ``start`` back to ``goal``, if any."""
    paths, seen = [[goal, start]], {start}
    while paths:
        path = paths.pop()
        if not isinstance(table.get(path[-1]), str):
            continue
        for name in sorted(_names_used(table[path[-1]], field)):
            if name == goal:
                return [*path, goal]
            if name in table and name not in seen:
                seen.add(name)
                paths.append([*path, name])
    return None


def _constant(value, field: str, names: Mapping[str, sp.Expr], states: list[str]) -> sp.Expr:
    """A number, or an exact constant expression of numbers, pi, e (and, for a bound, the
    parameters): ``"5/7"``, ``"pi/2"``; checked real and finite."""
    if isinstance(value, str):
        used = _names_used(value, field)
        state = sorted(used & set(states))
        if state:
            raise SDCFileError(
                field,
                f"uses the state {state[0]!r}; it must be a constant "
                "(numbers, pi, e and parameters)",
            )
        return check_constant(parse_expression(value, names, field), field)
    return to_rational(value, field)


def _bounds(value, field: str, names: Mapping[str, sp.Expr], states: list[str]):
    if not isinstance(value, list) or len(value) != 2:
        raise SDCFileError(field, "expected [low, high]")
    return [_constant(v, field, names, states) for v in value]


def _nested(field: str):
    raise SDCFileError(field, "expected an expression, got a list")


def _param(value, field: str) -> sp.Rational:
    if isinstance(value, str):
        raise SDCFileError(field, "parameters are numbers only")
    return to_rational(value, field)


def _pair(value, field: str):
    if not isinstance(value, list) or len(value) != 2:
        raise SDCFileError(field, "expected [low, high]")
    return [to_rational(v, field) for v in value]


def _numbers(value, field: str):
    if value is None:
        return None
    if not isinstance(value, list) or not all(isinstance(r, list) for r in value):
        raise SDCFileError(field, "expected a matrix (a list of rows of numbers)")
    return [
        [to_rational(v, f"{field}[{i}][{j}]") for j, v in enumerate(row)]
        for i, row in enumerate(value)
    ]


def load_sdc(path: str | os.PathLike[str]) -> SDCModel:
    """Read and parse a check-sdc TOML file (see :func:`loads_sdc`).

    Parameters
    ----------
    path : str or os.PathLike (e.g. pathlib.Path)
        The file: UTF-8 text of at most 2 000 000 bytes.

    Returns
    -------
    SDCModel
        The validated model; its name defaults to the file's stem.

    Raises
    ------
    SDCFileError
        With the field ``file`` when the file cannot be read, is not a regular file
        (a folder, a FIFO, a device such as ``/dev/zero``: refused at once, never
        read), is larger than 2 000 000 bytes or is not UTF-8, else as
        :func:`loads_sdc`.
    InvalidArgumentType
        When ``path`` is neither a str nor a path.

    Examples
    --------
    >>> from importlib.resources import files
    >>> model = load_sdc(files("vehicle_workbench.analysis.sdc") / "examples" / "pendulum.sdc.toml")
    >>> model.name, model.n, model.m, model.parameters["g"]
    ('pendulum', 2, 1, 981/100)
    """
    if not isinstance(path, (str, os.PathLike)) or isinstance(path, bytes):
        raise InvalidArgumentType("path", f"expected a str or a path, got {type(path).__name__}")
    path = Path(path)
    try:
        real = path.resolve()  # a symbolic link is followed here, never by the read
    except (OSError, RuntimeError, ValueError) as exc:
        raise SDCFileError("file", f"cannot read it: {type(exc).__name__}") from None
    # a regular file only, read with a bound: a FIFO would block, /dev/zero never end
    problem = regular_file_problem(real, _MAX_FILE)
    raw = None if problem else read_regular(real, _MAX_FILE)
    if raw is None:
        if problem is None:
            problem = (
                "permission denied"
                if not os.access(real, os.R_OK)
                else "it changed while being read"
            )
        raise SDCFileError("file", f"cannot read it: {problem}")
    try:
        text = raw.decode("utf-8-sig")  # a byte-order mark, as some editors write, is fine
    except UnicodeDecodeError:
        raise SDCFileError("file", "not UTF-8 text") from None
    stem = path.stem
    return loads_sdc(text, default_name=stem if stem.isprintable() and stem else "sdc")
