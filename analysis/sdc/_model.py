r"""The input of ``workbench check-sdc``: a plant, its SDC factorisation and a domain.

The plant is :math:`\dot x = f(x) + B(x)\,u` with states :math:`x \in \mathbb R^n` and
inputs :math:`u \in \mathbb R^m`; the proposed state-dependent-coefficient (SDC)
factorisation is :math:`f(x) = A(x)\,x + b(x)`, with a bias :math:`b(x)` that is zero
unless given.  An :class:`SDCModel` holds all of it as sympy objects with exact rational
numbers, the domain box :math:`X = \prod_i [\underline x_i, \overline x_i]` and the
SDRE weights :math:`Q = Q^\top \succeq 0`, :math:`R = R^\top \succ 0`.

The expressions of :math:`f, A, b, B` depend on the states only (never on an input),
use only ``+ - * / **``, the functions of :data:`FUNCTIONS`, the constants ``pi`` and
``E`` and exact numbers (a float ``0.1`` becomes the rational ``1/10``; integers are
limited to :data:`MAX_BITS` bits and numeric powers to :data:`MAX_EXPONENT`), and every
constant part of them is a real number whose float is finite: the Python API is held
to the same whitelist as a file.  A name (state, input, parameter) is a plain
identifier in Unicode normal form NFKC, without control characters, and not one of
:data:`RESERVED`; the model's name has no control characters.  Numpy arrays are
accepted where a list is (numeric or object arrays, converted entry by entry as
Python numbers or sympy objects are).  :func:`sdc_model` is the Python API (sympy objects in);
:mod:`analysis.sdc._loader` builds the same thing from a TOML file.  Both reject a bad
model with one :class:`~vehicle_workbench.proofs.infra.errors.SDCFileError` naming the
offending field.

Examples
--------
>>> import sympy as sp
>>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
>>> model = sdc_model("pendulum", [x1, x2], [u], f=[x2, -sp.sin(x1)], B=[[0], [1]],
...                   A=[[0, 1], [-sp.sinc(x1), 0]], domain={x1: (-3, 3), x2: (-5, 5)})
>>> model.n, model.m, model.Q
(2, 1, Matrix([
[1, 0],
[0, 1]]))
"""

from __future__ import annotations

import builtins
import keyword
import math
import numbers
import sys
import unicodedata
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction

import sympy as sp

from vehicle_workbench.proofs.infra.errors import SDCFileError
from vehicle_workbench.proofs.infra.growth import MAX_MODEL_NODES, shape, shape_problem
from vehicle_workbench.proofs.intervals import constant_sign

__all__ = [
    "SDCFileError",
    "SDCModel",
    "sdc_model",
    "validated",
    "FUNCTIONS",
    "RESERVED",
    "to_rational",
    "float_box",
    "check_name",
    "check_constant",
    "field_key",
    "walk_checked",
]

#: The functions a factorisation may use, by their name in a model file.
FUNCTIONS: Mapping[str, type] = {
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "exp": sp.exp,
    "log": sp.log,
    "sqrt": sp.sqrt,
    "atan": sp.atan,
    "sinc": sp.sinc,
    "abs": sp.Abs,
    "sign": sp.sign,
    "tanh": sp.tanh,
}
_FUNCTION_CLASSES = (
    sp.sin,
    sp.cos,
    sp.tan,
    sp.exp,
    sp.log,
    sp.atan,
    sp.sinc,
    sp.Abs,
    sp.sign,
    sp.tanh,
)
#: Largest magnitude (bits) of an integer numerator/denominator in a model.
MAX_BITS = 4096
#: Largest |exponent| of a numeric power ``x**k`` (and largest denominator of a rational k).
MAX_EXPONENT = 64
#: Largest magnitude of a number or constant: beyond it a float overflows.
FLOAT_MAX = sys.float_info.max
#: Longest name of a state, input or parameter, and longest model name.
MAX_NAME, MAX_MODEL_NAME = 64, 200
#: Names a state, input or parameter may not take, because they already mean something
#: to a reader of an expression, to Python or to the generated numeric code: the
#: functions of :data:`FUNCTIONS` and their sympy spellings, the constants, the modules
#: and helpers of the numeric code, Python's keywords and builtins.
RESERVED: frozenset[str] = frozenset(
    set(FUNCTIONS)
    | {"Abs", "pi", "e", "E", "I", "oo", "zoo", "nan", "inf", "infinity", "NaN"}
    | {"math", "cmath", "numpy", "np", "mpmath", "mp", "sympy", "sp", "scipy", "flint"}
    | {
        "copysign",
        "fabs",
        "isnan",
        "isinf",
        "isfinite",
        "nextafter",
        "atan2",
        "hypot",
        "Piecewise",
        "Max",
        "Min",
        "Heaviside",
        "Symbol",
        "Dummy",
        "Function",
        "Integer",
        "Rational",
        "Float",
        "Matrix",
        "lambdify",
        "select",
        "where",
    }
    | set(keyword.kwlist)
    | set(keyword.softkwlist)
    | {n for n in dir(builtins) if not n.startswith("_")}
)
_CONSTANT_SYMBOLS = (sp.pi, sp.E)
_FLOAT_MAX_EXACT = sp.Integer(int(FLOAT_MAX))


def _show(value, limit: int = 60) -> str:
    """``repr(value)`` cut to ``limit`` characters (a message never carries a huge value)."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a hostile __repr__
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def field_key(key) -> str:
    """A key of a user's table as part of a field name: as it is if it is plain, else quoted.

    A key with control characters (a newline could forge a line of the output) or a
    very long one is shown by its (cut) ``repr``.

    Parameters
    ----------
    key : object
        The key, usually a string from the file.

    Returns
    -------
    str
        ``key`` itself, or its escaped and shortened ``repr``.

    Examples
    --------
    >>> field_key("x3"), field_key("a\\nverdict: pass")
    ('x3', "'a\\\\nverdict: pass'")
    """
    if isinstance(key, str) and key.isprintable() and 0 < len(key) <= MAX_NAME and "'" not in key:
        return key
    return _show(str(key) if isinstance(key, str) else key)


def check_name(name, field: str) -> str:
    """``name`` if it may name a state, input or parameter, else :class:`SDCFileError`.

    A name is a string of at most :data:`MAX_NAME` characters that is a plain Python
    identifier not starting with ``_``, equal to its Unicode NFKC normal form (Python's
    parser reads the fullwidth ``ｘ1`` as ``x1``, so two names differing only so would
    be one name in an expression), without control or invisible characters, and not
    one of :data:`RESERVED`.

    Parameters
    ----------
    name : object
        The name to check.
    field : str
        Where it comes from, for the message (``states[1]``).

    Returns
    -------
    str
        The name, unchanged.

    Raises
    ------
    SDCFileError
        Naming ``field`` and the name.

    Examples
    --------
    >>> check_name("x1", "states[0]")
    'x1'
    >>> check_name("copysign", "states[1]")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCFileError: states[1]: 'copysign' is reserved ...
    >>> check_name("\uff581", "states[1]")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCFileError: states[1]: '\uff581' is not in ... 'x1'
    """
    if not isinstance(name, str):
        raise SDCFileError(
            field, f"expected a name (a string), got {type(name).__name__} {_show(name)}"
        )
    if not name:
        raise SDCFileError(field, "empty name")
    if not name.isprintable():
        raise SDCFileError(field, f"{_show(name)} contains a control or invisible character")
    if len(name) > MAX_NAME:
        raise SDCFileError(field, f"{_show(name)} is longer than {MAX_NAME} characters")
    normal = unicodedata.normalize("NFKC", name)
    if normal != name:
        raise SDCFileError(
            field,
            f"{_show(name)} is not in Unicode normal form NFKC "
            f"(Python reads it as {_show(normal)}); write {_show(normal)}",
        )
    if not name.isidentifier() or name.startswith("_"):
        raise SDCFileError(
            field,
            f"{_show(name)} is not a valid name (letters, digits and _, "
            "not starting with a digit or _)",
        )
    if name in RESERVED:
        meaning = _MEANING.get(name)
        raise SDCFileError(
            field,
            f"{_show(name)} is reserved "
            + (
                f"(in the expressions it is {meaning})"
                if meaning
                else "(a function, constant, keyword or builtin of the expressions, of Python "
                "or of the numeric code)"
            )
            + f"; rename it (e.g. {_show(name + '_')})",
        )
    return name


#: What a reserved one-letter or constant name already means in an expression (a hint
#: for the users who declare ``E`` for a modulus or ``I`` for an inertia).
_MEANING = {
    "E": "Euler's number e = 2.718..., also written exp(1)",
    "I": "the imaginary unit",
    "pi": "the constant 3.14159...",
    "e": "Euler's number",
    "oo": "infinity",
}


def check_constant(value: sp.Expr, field: str) -> sp.Expr:
    """``value``, a constant (no free symbols), if it is real with a finite float.

    Exact numbers are checked exactly; any other constant (``(-8)**(1/3)``,
    ``exp(1000)``, ``log(2) - 1``) is evaluated to 30 digits.

    Parameters
    ----------
    value : sympy.Expr
        A constant subexpression of a model.
    field : str
        Where it comes from, for the message.

    Returns
    -------
    sympy.Expr
        ``value``, unchanged.

    Raises
    ------
    SDCFileError
        When ``value`` is not finite (``log(0)``, ``1/0``), not real (``sqrt(-1)``,
        ``(-8)**(1/3)``) or larger in magnitude than a float can hold.

    Examples
    --------
    >>> import sympy as sp
    >>> check_constant(sp.sqrt(2) / 2, "model.A[0][0]")
    sqrt(2)/2
    >>> check_constant(sp.Integer(-8) ** sp.Rational(1, 3), "model.A[0][0]")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCFileError: model.A[0][0]: the constant 2*(-1)...
    """
    if value.is_Rational:
        if max(int(value.p).bit_length(), int(value.q).bit_length()) > MAX_BITS:
            raise SDCFileError(
                field,
                f"number {_number_text(value)} has too many digits (a "
                f"numerator or denominator over {MAX_BITS} bits)",
            )
        if abs(value) > _FLOAT_MAX_EXACT:
            raise SDCFileError(
                field, f"number {_number_text(value)} overflows a float (largest {FLOAT_MAX:.4g})"
            )
        return value
    if value.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise SDCFileError(
            field, f"the constant {_show(value)} is not finite (division by zero, log(0), ...)"
        )
    if value.has(sp.I) or value.is_extended_real is False:
        raise SDCFileError(
            field,
            f"the constant {_show(value)} is not real (e.g. sqrt or "
            "log of a negative number, or a fractional power of one)",
        )
    try:
        approx = sp.N(value, 30)
    except Exception as exc:  # noqa: BLE001 - sympy's evaluation of a hostile constant
        raise SDCFileError(
            field, f"the constant {_show(value)} cannot be evaluated ({type(exc).__name__})"
        ) from None
    if approx.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise SDCFileError(field, f"the constant {_show(value)} is not finite")
    if approx.has(sp.I) or approx.is_extended_real is False:
        raise SDCFileError(field, f"the constant {_show(value)} = {_show(approx)} is not real")
    if approx.is_Number and abs(approx) > _FLOAT_MAX_EXACT:
        raise SDCFileError(
            field,
            f"the constant {_show(value)} {_number_text(approx)} "
            f"overflows a float (largest {FLOAT_MAX:.4g})",
        )
    return value


def _number_text(value: sp.Expr) -> str:
    """A number for a message: exact if short, else ``≈`` five digits (never a huge text)."""
    if value.is_Rational and max(int(value.p).bit_length(), int(value.q).bit_length()) <= 96:
        return str(value)
    try:
        text = "≈ " + str(sp.N(value, 5))
    except Exception:  # noqa: BLE001 - a magnitude beyond what can be printed
        text = ""
    return text if 0 < len(text) <= 40 else "(a number too large to print)"


def _plain(value, field: str):
    """A numpy array as nested Python lists (numeric or object dtype); others unchanged."""
    np = sys.modules.get("numpy")
    if np is not None and isinstance(value, np.ndarray):
        if value.dtype.kind not in "iufO":
            raise SDCFileError(
                field,
                f"a numpy array of dtype {value.dtype} is not accepted "
                "(use integers, floats or sympy objects)",
            )
        return value.tolist()
    return value


def to_rational(value, field: str) -> sp.Rational:
    """An exact, finite rational from an int, float, Decimal, Fraction or sympy number.

    Numpy scalars count as the Python numbers they stand for; a float (Python, numpy
    or sympy) is taken by its shortest decimal form.  The magnitude must fit a float.
    """
    if isinstance(value, bool) or value is None:
        raise SDCFileError(field, f"expected a number, got {value!r}")
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise SDCFileError(field, f"{value} is not a finite number")
        if len(value.as_tuple().digits) > 100:
            raise SDCFileError(field, f"{_show(str(value))} has more than 100 significant digits")
        if value.adjusted() > 300:
            raise SDCFileError(
                field, f"{value} is too large (the magnitude must fit a float: at most about 1e300)"
            )
        if value and value.adjusted() < -300:
            raise SDCFileError(
                field,
                f"{value} is too small (a non-zero magnitude "
                "must be at least about 1e-300, a float's normal "
                "range; write 0 for zero)",
            )
        return sp.Rational(str(value))
    if not isinstance(value, (int, float, Fraction, sp.Basic)):
        if isinstance(value, numbers.Integral):
            value = int(value)  # a numpy integer
        elif isinstance(value, numbers.Real):
            value = float(value)  # a numpy float
    if isinstance(value, float):
        if not math.isfinite(value):
            raise SDCFileError(field, f"{value} is not a finite number")
        return sp.Rational(repr(float(value)))
    if isinstance(value, (int, Fraction)):
        r = sp.Rational(value)
    elif isinstance(value, sp.Basic) and value.is_Number:
        if not (value.is_finite and value.is_real):
            raise SDCFileError(field, f"{_show(value)} is not a finite real number")
        r = sp.Rational(str(value)) if value.is_Float else sp.Rational(value)
    else:
        raise SDCFileError(field, f"expected a number, got {type(value).__name__} {_show(value)}")
    return check_constant(r, field)


def to_constant(value, field: str) -> sp.Expr:
    """An exact, real, finite constant: a number (:func:`to_rational`) or a sympy constant
    expression such as ``pi/2`` or ``sqrt(2)`` (no free symbols), kept exact.

    Parameters
    ----------
    value : int, float, Decimal, Fraction or sympy.Expr
        The constant.
    field : str
        Where it comes from, for the message.

    Returns
    -------
    sympy.Expr
        A :class:`sympy.Rational` for a number, else the exact expression.

    Raises
    ------
    SDCFileError
        Naming ``field``: not a number or constant, not real, not finite, too large.

    Examples
    --------
    >>> import sympy as sp
    >>> to_constant(0.5, "domain.x"), to_constant(-sp.pi, "domain.x")
    (1/2, -pi)
    """
    if isinstance(value, sp.Basic) and not value.is_Number:
        if not isinstance(value, sp.Expr) or value.free_symbols:
            raise SDCFileError(field, f"expected a constant, got {_show(value)}")
        return check_constant(value, field)
    return to_rational(value, field)


def float_box(domain: Sequence[tuple[sp.Rational, sp.Rational]]) -> list[tuple[float, float]]:
    """Floats enclosing each exact interval (rounded outward), for the interval engine."""
    out = []
    for lo, hi in domain:
        flo, fhi = float(lo), float(hi)
        if sp.Rational(flo) > lo:
            flo = math.nextafter(flo, -math.inf)
        if sp.Rational(fhi) < hi:
            fhi = math.nextafter(fhi, math.inf)
        out.append((flo, fhi))
    return out


@dataclass(frozen=True)
class SDCModel:
    r"""A plant :math:`\dot x = f(x) + B(x)u`, a factorisation :math:`f = A(x)x + b(x)`.

    Built (and validated) by :func:`sdc_model` or by the TOML loader; the checker
    reads it and never changes it.

    Attributes
    ----------
    name : str
        The model's name (for reports).
    states, inputs : tuple of sympy.Symbol
        The real symbols :math:`x_1..x_n`, :math:`u_1..u_m`.
    f, b : sympy.ImmutableMatrix
        :math:`n\times 1` (parameters substituted, exact rationals).
    A, B : sympy.ImmutableMatrix
        :math:`n\times n` and :math:`n\times m`.
    domain : tuple of (sympy.Rational, sympy.Rational)
        ``((low, high), ...)`` exact rationals, one per state: the box
        :math:`X = \prod_i [\underline x_i, \overline x_i]`.
    Q, R : sympy.ImmutableMatrix
        Constant rational weights, :math:`Q = Q^\top \succeq 0`, :math:`R = R^\top \succ 0`.
    parameters : Mapping[str, sympy.Rational]
        The numbers substituted for the parameter names (for the report).
    guards : tuple of sympy.Expr
        Partial sub-expressions of the model as written (quotients, fractional powers,
        ``log``, ``sqrt``, ``tan``) that sympy's folding may have erased from the entries
        (``0*log(x - 5)`` is 0): the checker proves them real and finite on the domain,
        with the entries of A and B, before it proves anything about the pair.
    _validated : bool
        Whether :func:`sdc_model` built it (not an argument: a model built directly,
        or changed with :func:`dataclasses.replace`, is ``False`` and is validated
        again by :func:`validated` before a check).

    Examples
    --------
    >>> import sympy as sp
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 2)})
    >>> model.n, model.m, model.names, model.domain
    (1, 1, ('x',), ((-1, 2),))
    >>> model.float_domain()
    [(-1.0, 2.0)]
    """

    name: str
    states: tuple[sp.Symbol, ...]
    inputs: tuple[sp.Symbol, ...]
    f: sp.ImmutableMatrix
    B: sp.ImmutableMatrix
    A: sp.ImmutableMatrix
    b: sp.ImmutableMatrix
    domain: tuple[tuple[sp.Rational, sp.Rational], ...]
    Q: sp.ImmutableMatrix
    R: sp.ImmutableMatrix
    parameters: Mapping[str, sp.Rational]
    guards: tuple[sp.Expr, ...] = ()
    #: Set by :func:`sdc_model` only: a model built directly (``SDCModel(...)``,
    #: ``dataclasses.replace``) is validated again by :func:`validated` before a check.
    _validated: bool = field(default=False, init=False, repr=False, compare=False)

    @property
    def n(self) -> int:
        """The number of states :math:`n`."""
        return len(self.states)

    @property
    def m(self) -> int:
        """The number of inputs :math:`m`."""
        return len(self.inputs)

    @property
    def names(self) -> tuple[str, ...]:
        """The state names, in order (the keys of a counterexample)."""
        return tuple(str(s) for s in self.states)

    def float_domain(self) -> list[tuple[float, float]]:
        """The domain as float intervals containing the exact ones (rounded outward)."""
        return float_box(self.domain)


def _as_expr(value, field: str) -> sp.Expr:
    if isinstance(value, sp.Expr):
        floats = {fl: to_rational(fl, field) for fl in value.atoms(sp.Float)}
        return value.xreplace(floats) if floats else value
    if isinstance(value, sp.Basic):
        raise SDCFileError(
            field, f"expected an expression, got {type(value).__name__} {_show(value)}"
        )
    if isinstance(value, str):
        raise SDCFileError(
            field,
            f"expected a sympy expression or a number, got the string "
            f"{_show(value)} (text is for loads_sdc; the Python API "
            "takes sympy objects)",
        )
    return to_rational(value, field)


def _node_problem(node: sp.Basic) -> str | None:
    """Why ``node`` may not appear in a model's expression (the whitelist), or None."""
    if isinstance(node, (sp.Symbol, sp.Number, sp.Add, sp.Mul, sp.Pow)) or any(
        node is c for c in _CONSTANT_SYMBOLS
    ):
        return None
    if isinstance(node, _FUNCTION_CLASSES):
        return None if len(node.args) == 1 else f"{type(node).__name__} takes one argument"
    if isinstance(node, sp.Function):
        return f"function {type(node).__name__} is not allowed; use " + " ".join(FUNCTIONS)
    return (
        f"{type(node).__name__} is not allowed (expressions use numbers, pi, E, the "
        "states, + - * / ** and the functions " + " ".join(FUNCTIONS) + ")"
    )


def walk_checked(expr: sp.Expr, field: str, memo: dict | None = None) -> None:
    """Every node of ``expr``, children first: the whitelist, exponents, constants.

    ``memo`` (the nodes already checked, each with whether it is constant) may be shared
    across the expressions of one model: the loader checks each definition as it is
    read, so that a problem is named by the definition, not by the entry using it."""
    constant: dict[sp.Basic, bool] = {} if memo is None else memo
    stack: list[tuple[sp.Basic, bool]] = [(expr, False)]
    while stack:
        node, ready = stack.pop()
        if node in constant:
            continue
        if not ready:
            problem = _node_problem(node)
            if problem:
                raise SDCFileError(field, problem)
            stack.append((node, True))
            stack.extend((a, False) for a in node.args if a not in constant)
            continue
        is_constant = not isinstance(node, sp.Symbol) and all(constant[a] for a in node.args)
        constant[node] = is_constant
        if node.is_Pow:
            base, exp = node.args
            if exp.is_Number and abs(exp) > MAX_EXPONENT:
                raise SDCFileError(field, f"exponent {exp} is larger than {MAX_EXPONENT}")
            if exp.is_Rational and exp.q > MAX_EXPONENT:
                raise SDCFileError(
                    field, f"exponent {exp} has a denominator larger than {MAX_EXPONENT}"
                )
            if constant[base] and not constant[exp] and not base.is_positive:
                raise SDCFileError(
                    field,
                    f"a variable power of {_show(base)}, which is not "
                    "a positive number, is not real",
                )
        if is_constant and not isinstance(node, sp.NumberSymbol):
            check_constant(node, field)


def _check_expr(
    expr: sp.Expr, field: str, allowed: set[sp.Symbol], inputs: set[sp.Symbol]
) -> sp.Expr:
    if expr.has(sp.I, sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise SDCFileError(field, f"{_show(expr)} is not a finite real expression")
    used_inputs = expr.free_symbols & inputs
    if used_inputs:
        raise SDCFileError(
            field,
            f"uses the input {sorted(map(str, used_inputs))[0]}; f, A, b "
            "and B depend on the states only",
        )
    walk_checked(expr, field)
    unknown = expr.free_symbols - allowed
    if unknown:
        raise SDCFileError(field, f"undeclared name {_show(sorted(map(str, unknown))[0])}")
    return _zero_constants(expr)


def _zero_constants(expr: sp.Expr) -> sp.Expr:
    r"""``expr`` with each constant sub-expression that is exactly 0 replaced by 0.

    sympy keeps :math:`\log 6 - \log 2 - \log 3` as a sum of three atoms, which later
    steps (a factorisation over the atoms) would treat as independent; a constant is
    zero or not by :func:`~vehicle_workbench.proofs.intervals.constant_sign` (arb, or
    an exact rewriting), never by assumption.  Undecided constants stay as they are.
    """
    zeros = {}
    for node in sp.preorder_traversal(expr):
        if (
            isinstance(node, sp.Expr)
            and node.is_number
            and not node.is_Rational
            and not isinstance(node, sp.NumberSymbol)
            and node not in zeros
        ):
            if constant_sign(node) == 0:
                zeros[node] = sp.Integer(0)
    return expr.xreplace(zeros) if zeros else expr


def _matrix(rows, shape: tuple[int, int], field: str, check) -> sp.ImmutableMatrix:
    rows = _plain(rows, field)
    if isinstance(rows, sp.MatrixBase):
        rows = rows.tolist()
    if not isinstance(rows, (list, tuple)):
        raise SDCFileError(
            field,
            f"expected a {shape[0]} x {shape[1]} matrix (a list of "
            f"rows, a sympy Matrix or a numpy array), got "
            f"{type(rows).__name__} {_show(rows)}",
        )
    if len(rows) != shape[0]:
        raise SDCFileError(field, f"expected {shape[0]} rows, got {len(rows)}")
    out = []
    for i, row in enumerate(rows):
        if not isinstance(row, (list, tuple)) or len(row) != shape[1]:
            got = (
                len(row) if isinstance(row, (list, tuple)) else f"{type(row).__name__} {_show(row)}"
            )
            raise SDCFileError(f"{field}[{i}]", f"expected {shape[1]} entries, got {got}")
        out.append([check(v, f"{field}[{i}][{j}]") for j, v in enumerate(row)])
    return sp.ImmutableMatrix(out)


def _vector(values, n: int, field: str, check) -> sp.ImmutableMatrix:
    values = _plain(values, field)
    if isinstance(values, sp.MatrixBase):
        values = list(values)
    if not isinstance(values, (list, tuple)) or len(values) != n:
        got = (
            len(values)
            if isinstance(values, (list, tuple))
            else f"{type(values).__name__} {_show(values)}"
        )
        raise SDCFileError(field, f"expected {n} entries (one per state), got {got}")
    return sp.ImmutableMatrix([check(v, f"{field}[{i}]") for i, v in enumerate(values)])


def _weights(Q, R, n: int, m: int) -> tuple[sp.ImmutableMatrix, sp.ImmutableMatrix]:
    Q = sp.eye(n) if Q is None else _matrix(Q, (n, n), "weights.Q", to_rational)
    R = sp.eye(m) if R is None else _matrix(R, (m, m), "weights.R", to_rational)
    if Q != Q.T:
        raise SDCFileError("weights.Q", "must be symmetric")
    if not sp.Matrix(Q).is_positive_semidefinite:
        raise SDCFileError("weights.Q", "must be positive semidefinite")
    if R != R.T:
        raise SDCFileError("weights.R", "must be symmetric")
    if not sp.Matrix(R).is_positive_definite:
        raise SDCFileError("weights.R", "must be positive definite")
    return sp.ImmutableMatrix(Q), sp.ImmutableMatrix(R)


def sdc_model(
    name: str,
    states: Sequence[sp.Symbol],
    inputs: Sequence[sp.Symbol],
    *,
    f,
    B,
    A,
    domain: Mapping,
    b=None,
    Q=None,
    R=None,
    parameters: Mapping | None = None,
    guards=None,
) -> SDCModel:
    r"""Validate a factorisation given as sympy objects (the Python API of ``check-sdc``).

    The plant is :math:`\dot x = f(x) + B(x)u` and the factorisation
    :math:`f(x) = A(x)x + b(x)`; whether that identity holds is for the checker to
    decide, not for this function.  Every number is made an exact rational (a float by
    its shortest decimal form) and every parameter is substituted exactly.

    Parameters
    ----------
    name : str
        A non-empty name, for the report (printable: no control characters).
    states, inputs : sequence of sympy.Symbol
        Distinct symbols :math:`x_1..x_n` and :math:`u_1..u_m` (made real if they are
        not); at least one of each; names as :func:`check_name` accepts.
    f, b : sequence of sympy.Expr or number
        Drift and bias, ``n`` expressions each (``b`` defaults to zeros); a sympy
        column or a numpy array does too.
    A, B : nested sequence, sympy.Matrix or numpy.ndarray
        ``n x n`` and ``n x m`` expressions (rows of entries).  A numpy array of
        integers or floats is converted entry by entry (a float by its shortest
        decimal form, as a Python float is); an object array holds sympy expressions or
        numbers.
    domain : Mapping
        ``{state (symbol or name): (low, high)}`` for every state, finite numbers,
        ``low <= high``.
    Q, R : nested sequence of numbers, optional
        Constant weights, :math:`Q = Q^\top \succeq 0` and :math:`R = R^\top \succ 0`
        (default identities).
    parameters : Mapping, optional
        ``{symbol or name: number}`` substituted (exactly) into every expression.
    guards : sequence of sympy.Expr, optional
        Expressions that must be real and finite on the domain besides the entries
        (:attr:`SDCModel.guards`; the loader passes the partial parts of the text).

    Returns
    -------
    SDCModel
        The validated model.

    Raises
    ------
    SDCFileError
        Naming the field and the value: wrong types or shapes, undeclared or reserved
        names, inputs inside f/A/b/B, anything outside the whitelist (a function not in
        :data:`FUNCTIONS`, ``Max``, ``Piecewise``, ...), a constant that is not real or
        whose float overflows, a bad domain or weights.

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2, u, g = sp.symbols("x1 x2 u g", real=True)
    >>> model = sdc_model("pendulum", [x1, x2], [u], f=[x2, -g * sp.sin(x1)],
    ...                   B=[[0], [1]], A=[[0, 1], [-g * sp.sinc(x1), 0]],
    ...                   domain={x1: (-3, 3), x2: (-5, 5)}, parameters={g: 9.81})
    >>> model.A
    Matrix([
    [               0, 1],
    [-981*sinc(x1)/100, 0]])
    >>> sdc_model("bad", [x1], [u], f=[u], B=[[1]], A=[[0]], domain={x1: (0, 1)})
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCFileError: model.f[0]: uses the input u; ...
    """
    if not isinstance(name, str) or not name:
        raise SDCFileError("name", f"must be a non-empty string, got {_show(name)}")
    if not name.isprintable() or len(name) > MAX_MODEL_NAME:
        raise SDCFileError(
            "name",
            f"{_show(name)} must be printable text (no control or "
            f"invisible characters) of at most {MAX_MODEL_NAME} "
            "characters",
        )
    if parameters is not None and not isinstance(parameters, Mapping):
        raise SDCFileError(
            "parameters",
            f"expected a mapping {{name: number}}, got "
            f"{type(parameters).__name__} {_show(parameters)}",
        )
    if not isinstance(domain, Mapping):
        raise SDCFileError(
            "domain",
            f"expected a mapping {{state: (low, high)}}, got "
            f"{type(domain).__name__} {_show(domain)}",
        )
    parameters = dict(parameters or {})
    sym_states = _symbols(states, "states")
    sym_inputs = _symbols(inputs, "inputs")
    if not sym_inputs:
        raise SDCFileError("inputs", "at least one input is needed")
    if set(sym_states) & set(sym_inputs):
        raise SDCFileError("inputs", "a name is both a state and an input")
    by_name = {s.name: s for s in (*sym_states, *sym_inputs)}
    values: dict[str, sp.Rational] = {}
    for key, value in parameters.items():
        key_name = key if isinstance(key, str) else getattr(key, "name", None)
        if not isinstance(key_name, str):
            raise SDCFileError(
                "parameters", f"bad parameter key {_show(key)} (a name or a sympy Symbol)"
            )
        check_name(key_name, f"parameters.{field_key(key_name)}")
        if key_name in by_name:
            raise SDCFileError(f"parameters.{key_name}", "is also a state or an input")
        values[key_name] = to_constant(value, f"parameters.{key_name}")
    allowed, input_set = set(sym_states), set(sym_inputs)
    shapes: dict = {}  # one DAG measure for the whole model
    total = [0]

    def check(v, field):
        if isinstance(v, sp.Basic):  # bounded before any tree walk (proofs.infra.growth)
            measured = shape(v, shapes)
            problem = shape_problem(measured)
            total[0] += measured.nodes
            if problem is None and total[0] > MAX_MODEL_NODES:
                problem = (
                    f"the model's expressions have more than {MAX_MODEL_NODES} "
                    "parts in all (as trees)"
                )
            if problem:
                raise SDCFileError(field, f"too large for the checker's symbolic steps: {problem}")
        v = _as_expr(v, field)
        renamed = {s: values.get(s.name, by_name.get(s.name, s)) for s in v.free_symbols}
        return _check_expr(v.xreplace(renamed), field, allowed, input_set)

    n, m = len(sym_states), len(sym_inputs)
    f_m = _vector(f, n, "model.f", check)
    b_m = sp.zeros(n, 1) if b is None else _vector(b, n, "model.b", check)
    A_m = _matrix(A, (n, n), "model.A", check)
    B_m = _matrix(B, (n, m), "model.B", check)
    box = []
    domain = {(k if isinstance(k, str) else getattr(k, "name", k)): v for k, v in domain.items()}
    for s in sym_states:
        if s.name not in domain:
            raise SDCFileError(f"domain.{s.name}", "missing: every state needs [low, high]")
        interval = _plain(domain[s.name], f"domain.{s.name}")
        if not isinstance(interval, (list, tuple)) or len(interval) != 2:
            raise SDCFileError(f"domain.{s.name}", f"expected [low, high], got {_show(interval)}")
        lo = to_constant(interval[0], f"domain.{s.name}")
        hi = to_constant(interval[1], f"domain.{s.name}")
        if lo > hi:
            raise SDCFileError(f"domain.{s.name}", f"low {lo} > high {hi}")
        box.append((lo, hi))
    extra = set(domain) - {s.name for s in sym_states}
    if extra:
        raise SDCFileError(f"domain.{field_key(sorted(map(str, extra))[0])}", "not a state")
    Q_m, R_m = _weights(Q, R, n, m)
    kept = tuple(dict.fromkeys(check(g, "guards") for g in (guards or ())))
    model = SDCModel(
        name,
        sym_states,
        sym_inputs,
        sp.ImmutableMatrix(f_m),
        sp.ImmutableMatrix(B_m),
        sp.ImmutableMatrix(A_m),
        sp.ImmutableMatrix(b_m),
        tuple(box),
        Q_m,
        R_m,
        values,
        kept,
    )
    object.__setattr__(model, "_validated", True)
    return model


def validated(model: SDCModel) -> SDCModel:
    r"""``model`` if :func:`sdc_model` built it, else the model :func:`sdc_model` builds
    from its fields (or the error that says why it is not one).

    The checker's verdicts rest on the validation (a domain with ``low <= high``,
    :math:`R \succ 0`, the whitelist of functions, bounded size); a model built
    directly from the dataclass, or changed with :func:`dataclasses.replace`, has not
    had it.

    Parameters
    ----------
    model : SDCModel
        The model.

    Returns
    -------
    SDCModel
        A validated model with the same content.

    Raises
    ------
    SDCFileError
        As :func:`sdc_model`, naming the field.

    Examples
    --------
    >>> import dataclasses, sympy as sp
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("m", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
    >>> validated(model) is model
    True
    >>> validated(dataclasses.replace(model, domain=((1, -1),)))
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCFileError: domain.x: low 1 > high -1
    """
    if getattr(model, "_validated", False):
        return model
    try:
        domain = {s: tuple(bounds) for s, bounds in zip(model.states, model.domain, strict=True)}
    except (TypeError, ValueError):
        raise SDCFileError("domain", "expected one [low, high] per state") from None
    return sdc_model(
        model.name,
        model.states,
        model.inputs,
        f=model.f,
        B=model.B,
        A=model.A,
        b=model.b,
        domain=domain,
        Q=model.Q,
        R=model.R,
        parameters=model.parameters,
        guards=model.guards,
    )


def _symbols(items, field: str) -> tuple[sp.Symbol, ...]:
    items = _plain(items, field)
    if isinstance(items, (str, bytes)) or not isinstance(items, Sequence):
        raise SDCFileError(
            field, f"expected a list of sympy Symbols, got {type(items).__name__} {_show(items)}"
        )
    out = []
    for i, s in enumerate(items):
        if not isinstance(s, sp.Symbol):
            raise SDCFileError(
                f"{field}[{i}]", f"expected a sympy Symbol, got {type(s).__name__} {_show(s)}"
            )
        out.append(sp.Symbol(check_name(s.name, f"{field}[{i}]"), real=True))
    if len(set(out)) != len(out):
        raise SDCFileError(field, "names must be distinct")
    if field == "states" and not out:
        raise SDCFileError(field, "at least one state is needed")
    return tuple(out)
