r"""The input of ``workbench check-sdc``: a plant, its SDC factorisation and a domain.

The plant is :math:`\dot x = f(x) + B(x)\,u` with states :math:`x \in \mathbb R^n` and
inputs :math:`u \in \mathbb R^m`; the proposed state-dependent-coefficient (SDC)
factorisation is :math:`f(x) = A(x)\,x + b(x)`, with a bias :math:`b(x)` that is zero
unless given.  An :class:`SDCModel` holds all of it as sympy objects with exact rational
numbers, the domain box :math:`X = \prod_i [\underline x_i, \overline x_i]` and the
SDRE weights :math:`Q = Q^\top \succeq 0`, :math:`R = R^\top \succ 0`.

The expressions of :math:`f, A, b, B` depend on the states only (never on an input),
use only the functions of :data:`FUNCTIONS` and exact numbers (a float ``0.1`` becomes
the rational ``1/10``; integers are limited to :data:`MAX_BITS` bits and numeric powers
to :data:`MAX_EXPONENT`).  :func:`sdc_model` is the Python API (sympy objects in);
:mod:`analysis.sdc._loader` builds the same thing from a TOML file.  Both reject a bad
model with one :class:`~vehicle_workbench.proofs.errors.SDCFileError` naming the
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

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction

import sympy as sp

from vehicle_workbench.proofs.errors import SDCFileError

__all__ = ["SDCFileError", "SDCModel", "sdc_model", "FUNCTIONS", "to_rational",
           "float_box"]

#: The functions a factorisation may use, by their name in a model file.
FUNCTIONS: Mapping[str, type] = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "exp": sp.exp, "log": sp.log,
    "sqrt": sp.sqrt, "atan": sp.atan, "sinc": sp.sinc, "abs": sp.Abs, "sign": sp.sign,
    "tanh": sp.tanh,
}
_FUNCTION_CLASSES = (sp.sin, sp.cos, sp.tan, sp.exp, sp.log, sp.atan, sp.sinc, sp.Abs,
                     sp.sign, sp.tanh)
#: Largest magnitude (bits) of an integer numerator/denominator in a model.
MAX_BITS = 4096
#: Largest |exponent| of a numeric power ``x**k``.
MAX_EXPONENT = 64


def to_rational(value, field: str) -> sp.Rational:
    """An exact, finite rational from an int, float, Decimal, Fraction or sympy number."""
    if isinstance(value, bool) or value is None:
        raise SDCFileError(field, f"expected a number, got {value!r}")
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise SDCFileError(field, f"{value} is not a finite number")
        if abs(value.adjusted()) > 300 or len(value.as_tuple().digits) > 100:
            raise SDCFileError(field, f"{value} is too large or too long a number")
        return sp.Rational(str(value))
    if isinstance(value, float):
        if not math.isfinite(value):
            raise SDCFileError(field, f"{value} is not a finite number")
        return sp.Rational(repr(value))
    if isinstance(value, (int, Fraction)):
        r = sp.Rational(value)
    elif isinstance(value, sp.Basic) and value.is_Number:
        if not (value.is_finite and value.is_real):
            raise SDCFileError(field, f"{value} is not a finite real number")
        r = sp.Rational(value)
    else:
        raise SDCFileError(field, f"expected a number, got {type(value).__name__} {value!r}")
    if max(int(r.p).bit_length(), int(r.q).bit_length()) > MAX_BITS:
        raise SDCFileError(field, "number too large")
    return r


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
        floats = {fl: to_rational(sp.Rational(str(fl)), field) for fl in value.atoms(sp.Float)}
        return value.xreplace(floats) if floats else value
    if isinstance(value, sp.Basic):
        raise SDCFileError(field, f"expected an expression, got {type(value).__name__}")
    return to_rational(value, field)


def _check_expr(expr: sp.Expr, field: str, allowed: set[sp.Symbol],
                inputs: set[sp.Symbol]) -> sp.Expr:
    if expr.has(sp.I, sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise SDCFileError(field, f"{expr} is not a finite real expression")
    used_inputs = expr.free_symbols & inputs
    if used_inputs:
        raise SDCFileError(field, f"uses the input {sorted(map(str, used_inputs))[0]}; f, A, b "
                                  "and B depend on the states only")
    unknown = expr.free_symbols - allowed
    if unknown:
        raise SDCFileError(field, f"undeclared name {sorted(map(str, unknown))[0]}")
    for node in sp.preorder_traversal(expr):
        if isinstance(node, (sp.Derivative, sp.Integral, sp.Piecewise)):
            raise SDCFileError(field, f"{type(node).__name__} is not allowed")
        if isinstance(node, sp.Function) and not isinstance(node, _FUNCTION_CLASSES):
            raise SDCFileError(field, f"function {type(node).__name__} is not allowed; use "
                                      + " ".join(FUNCTIONS))
        if node.is_Rational and max(int(node.p).bit_length(),
                                    int(node.q).bit_length()) > MAX_BITS:
            raise SDCFileError(field, "number too large")
        if node.is_Pow and node.exp.is_Number and abs(node.exp) > MAX_EXPONENT:
            raise SDCFileError(field, f"exponent {node.exp} is larger than {MAX_EXPONENT}")
    return expr


def _matrix(rows, shape: tuple[int, int], field: str, check) -> sp.ImmutableMatrix:
    if isinstance(rows, sp.MatrixBase):
        rows = rows.tolist()
    if not isinstance(rows, (list, tuple)) or len(rows) != shape[0]:
        raise SDCFileError(field, f"expected {shape[0]} rows, got "
                                  f"{len(rows) if isinstance(rows, (list, tuple)) else rows!r}")
    out = []
    for i, row in enumerate(rows):
        if not isinstance(row, (list, tuple)) or len(row) != shape[1]:
            got = len(row) if isinstance(row, (list, tuple)) else "a scalar"
            raise SDCFileError(f"{field}[{i}]", f"expected {shape[1]} entries, got {got}")
        out.append([check(v, f"{field}[{i}][{j}]") for j, v in enumerate(row)])
    return sp.ImmutableMatrix(out)


def _vector(values, n: int, field: str, check) -> sp.ImmutableMatrix:
    if isinstance(values, sp.MatrixBase):
        values = list(values)
    if not isinstance(values, (list, tuple)) or len(values) != n:
        got = len(values) if isinstance(values, (list, tuple)) else "a scalar"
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


def sdc_model(name: str, states: Sequence[sp.Symbol], inputs: Sequence[sp.Symbol], *,
              f, B, A, domain: Mapping, b=None, Q=None, R=None,
              parameters: Mapping | None = None) -> SDCModel:
    r"""Validate a factorisation given as sympy objects (the Python API of ``check-sdc``).

    The plant is :math:`\dot x = f(x) + B(x)u` and the factorisation
    :math:`f(x) = A(x)x + b(x)`; whether that identity holds is for the checker to
    decide, not for this function.  Every number is made an exact rational (a float by
    its shortest decimal form) and every parameter is substituted exactly.

    Parameters
    ----------
    name : str
        A non-empty name, for the report.
    states, inputs : sequence of sympy.Symbol
        Distinct symbols :math:`x_1..x_n` and :math:`u_1..u_m` (made real if they are
        not); at least one of each.
    f, b : sequence of sympy.Expr or number
        Drift and bias, ``n`` expressions each (``b`` defaults to zeros).
    A, B : nested sequence or sympy.Matrix
        ``n x n`` and ``n x m`` expressions (rows of entries).
    domain : Mapping
        ``{state (symbol or name): (low, high)}`` for every state, finite numbers,
        ``low <= high``.
    Q, R : nested sequence of numbers, optional
        Constant weights, :math:`Q = Q^\top \succeq 0` and :math:`R = R^\top \succ 0`
        (default identities).
    parameters : Mapping, optional
        ``{symbol or name: number}`` substituted (exactly) into every expression.

    Returns
    -------
    SDCModel
        The validated model.

    Raises
    ------
    SDCFileError
        Naming the field: wrong shapes, undeclared names, inputs inside f/A/b/B, a
        function outside :data:`FUNCTIONS`, a non-finite number, a bad domain or
        weights.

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
    vehicle_workbench.proofs.errors.SDCFileError: model.f[0]: uses the input u; ...
    """
    if not isinstance(name, str) or not name:
        raise SDCFileError("name", "must be a non-empty string")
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
            raise SDCFileError("parameters", f"bad parameter key {key!r}")
        if key_name in by_name:
            raise SDCFileError(f"parameters.{key_name}", "is also a state or an input")
        values[key_name] = to_rational(value, f"parameters.{key_name}")
    allowed, input_set = set(sym_states), set(sym_inputs)

    def check(v, field):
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
        interval = domain[s.name]
        if not isinstance(interval, (list, tuple)) or len(interval) != 2:
            raise SDCFileError(f"domain.{s.name}", "expected [low, high]")
        lo = to_rational(interval[0], f"domain.{s.name}")
        hi = to_rational(interval[1], f"domain.{s.name}")
        if lo > hi:
            raise SDCFileError(f"domain.{s.name}", f"low {lo} > high {hi}")
        box.append((lo, hi))
    extra = set(domain) - {s.name for s in sym_states}
    if extra:
        raise SDCFileError(f"domain.{sorted(map(str, extra))[0]}", "not a state")
    Q_m, R_m = _weights(Q, R, n, m)
    return SDCModel(name, sym_states, sym_inputs, sp.ImmutableMatrix(f_m),
                    sp.ImmutableMatrix(B_m), sp.ImmutableMatrix(A_m), sp.ImmutableMatrix(b_m),
                    tuple(box), Q_m, R_m, values)


def _symbols(items, field: str) -> tuple[sp.Symbol, ...]:
    if isinstance(items, (str, bytes)) or not isinstance(items, Sequence):
        raise SDCFileError(field, "expected a list of symbols")
    out = []
    for i, s in enumerate(items):
        if not isinstance(s, sp.Symbol):
            raise SDCFileError(f"{field}[{i}]", f"expected a sympy Symbol, got {s!r}")
        out.append(sp.Symbol(s.name, real=True))
    if len(set(out)) != len(out):
        raise SDCFileError(field, "names must be distinct")
    if field == "states" and not out:
        raise SDCFileError(field, "at least one state is needed")
    return tuple(out)
