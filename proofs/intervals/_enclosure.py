"""Rigorous interval evaluation of sympy expressions with python-flint ``arb`` balls.

A *proof* in this workbench is either a symbolic identity or an interval enclosure:
``ArbFunction(expr, symbols)(box)`` returns a ball guaranteed to contain
``expr(x)`` for every ``x`` in ``box`` (the fundamental theorem of interval
arithmetic).  Everything here is rigorous: exact rationals stay exact until they are
rounded *outward* by arb, and no floating-point shortcut is taken.

Why not ``sympy.lambdify(..., modules=flint)``: lambdify prints a ``Rational(1, 10)``
as the Python float division ``1/10`` and a ``Float`` as a decimal literal, so the
generated code would mix inexact binary floats into the enclosure.  It also maps ``x**2``
to ``arb.__pow__``, whose enclosure of ``[-1, 1]**2`` is ``[-1, 1]`` rather than
``[0, 1]``.  The small tree walker below avoids both.

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x")
>>> f = ArbFunction(x**2 - sp.Rational(1, 4), (x,))
>>> enc = f([interval(-1, 1)])
>>> float(enc.lower()) >= -0.2500001 and float(enc.upper()) <= 0.7500001
True
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import flint
import sympy as sp

__all__ = [
    "ArbFunction",
    "interval",
    "hull",
    "bounds",
    "MaxEnclosure",
    "enclose_max_1d",
    "high_precision_value",
]

Arb = flint.arb


def interval(lo, hi) -> Arb:
    """A ball containing the closed interval ``[lo, hi]`` (endpoints taken exactly).

    Endpoints may be ints, floats (their exact binary value), sympy Rationals or arb.
    """
    a, b = _exact_arb(lo), _exact_arb(hi)
    return a.union(b)


def hull(a: Arb, b: Arb) -> Arb:
    """Smallest ball (up to arb's outward rounding) containing both balls."""
    return a.union(b)


def bounds(ball: Arb) -> tuple[float, float]:
    """Outward-rounded float bounds ``(lo, hi)`` of a ball.

    ``lower()``/``upper()`` give exact arb endpoints; converting them to the nearest
    float could round inwards, so one ulp of slack is taken outward.
    """
    import math

    lo = float(ball.lower())
    hi = float(ball.upper())
    return math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)


def _exact_arb(value) -> Arb:
    if isinstance(value, Arb):
        return value
    if isinstance(value, sp.Basic):
        value = sp.Rational(value) if value.is_number and value.is_real else value
        if isinstance(value, sp.Rational):
            return Arb(flint.fmpq(int(value.p), int(value.q)))
        raise TypeError(f"not a real number: {value}")
    if isinstance(value, int):
        return Arb(value)
    if isinstance(value, float):
        p, q = value.as_integer_ratio()
        return Arb(flint.fmpq(p, q))
    raise TypeError(f"cannot make an exact ball from {value!r}")


def _even_power(x: Arb, n: int) -> Arb:
    # arb's pow on a ball containing 0 returns a symmetric ball; the true range is
    # [|x|_min^n, |x|_max^n].
    return hull(x.abs_lower() ** n, x.abs_upper() ** n)


def _odd_power(x: Arb, n: int) -> Arb:
    # x -> x^n is increasing for odd n, so the range is the hull of the endpoint powers;
    # products, not arb's ``**``, which returns NaN for a ball centred exactly at 0
    def power(p: Arb) -> Arb:
        out = p
        for _ in range(n - 1):
            out = out * p
        return out
    return hull(power(x.lower()), power(x.upper()))


def _abs(x: Arb) -> Arb:
    return hull(x.abs_lower(), x.abs_upper())


def _sign(x: Arb) -> Arb:
    if x > 0:
        return Arb(1)
    if x < 0:
        return Arb(-1)
    if x.is_zero():
        return Arb(0)
    return interval(-1, 1)


_UNARY: dict[type, Callable[[Arb], Arb]] = {
    sp.sin: lambda x: x.sin(),
    sp.cos: lambda x: x.cos(),
    sp.tan: lambda x: x.tan(),
    sp.exp: lambda x: x.exp(),
    sp.log: lambda x: x.log(),
    sp.atan: lambda x: x.atan(),
    sp.tanh: lambda x: x.tanh(),
    sp.sinc: lambda x: x.sinc(),
    sp.Abs: _abs,
    sp.sign: _sign,
}


def _compile(expr: sp.Expr, index: dict[sp.Symbol, int]) -> Callable[[Sequence[Arb]], Arb]:
    """Turn ``expr`` into a nested closure evaluating it on a tuple of balls."""
    if expr.is_Symbol:
        if expr not in index:
            raise ValueError(f"free symbol {expr} is not an argument")
        k = index[expr]
        return lambda xs: xs[k]
    if expr.is_Rational:
        const = _exact_arb(expr)
        return lambda xs: const
    if expr.is_Float:
        const = _exact_arb(sp.Rational(expr))
        return lambda xs: const
    if expr is sp.pi:
        return lambda xs: Arb.pi()
    if expr is sp.E:
        return lambda xs: Arb(1).exp()
    if expr.is_Add:
        parts = [_compile(a, index) for a in expr.args]

        def add(xs):
            total = parts[0](xs)
            for p in parts[1:]:
                total = total + p(xs)
            return total
        return add
    if expr.is_Mul:
        parts = [_compile(a, index) for a in expr.args]

        def mul(xs):
            total = parts[0](xs)
            for p in parts[1:]:
                total = total * p(xs)
            return total
        return mul
    if expr.is_Pow:
        base = _compile(expr.base, index)
        e = expr.exp
        if e.is_Integer:
            n = int(e)
            if n == 0:
                return lambda xs: Arb(1)
            if n > 0 and n % 2 == 0:
                return lambda xs: _even_power(base(xs), n)
            if n > 0:
                return lambda xs: _odd_power(base(xs), n)
            if n % 2 == 0:
                return lambda xs: 1 / _even_power(base(xs), -n)
            return lambda xs: 1 / _odd_power(base(xs), -n)
        if e == sp.Rational(1, 2):
            return lambda xs: base(xs).sqrt()
        if e == sp.Rational(-1, 2):
            return lambda xs: base(xs).rsqrt()
        exponent = _compile(e, index)
        return lambda xs: (exponent(xs) * base(xs).log()).exp()
    rule = getattr(expr, "_arb_compile", None)
    if rule is not None:  # an expression class bringing its own rigorous rule
        return rule(_compile, index)
    func = type(expr)
    if func in _UNARY and len(expr.args) == 1:
        inner = _compile(expr.args[0], index)
        op = _UNARY[func]
        return lambda xs: op(inner(xs))
    raise NotImplementedError(f"no rigorous interval rule for {func.__name__}")


@dataclass(frozen=True)
class ArbFunction:
    """Rigorous interval extension of a sympy expression.

    Parameters
    ----------
    expr :
        A real sympy expression built from + - * / ** and sin cos tan exp log atan
        tanh sinc Abs sign, and any expression class with a method
        ``_arb_compile(compile_, index)`` returning a closure ``balls -> ball`` that
        encloses its range (the one extension protocol: :class:`proofs.braking.friction.exp_moment`,
        :class:`proofs.intervals._removable.RemovableQuotient`).
    symbols :
        The argument order.

    Calling it on a sequence of balls returns a ball containing every value of
    ``expr`` over the box (arb raises nothing on a division by a ball containing 0:
    the result is an infinite/NaN ball, which no certificate can accept).
    """

    expr: sp.Expr
    symbols: tuple[sp.Symbol, ...]
    _fn: Callable[[Sequence[Arb]], Arb] = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        index = {s: k for k, s in enumerate(self.symbols)}
        object.__setattr__(self, "_fn", _compile(sp.sympify(self.expr), index))

    def __call__(self, balls: Sequence[Arb]) -> Arb:
        return self._fn(balls)


def high_precision_value(expr: sp.Expr, point: dict[sp.Symbol, object], dps: int = 50) -> Arb:
    """Ball for ``expr`` at an exact point, evaluated at ``dps`` decimal digits."""
    symbols = tuple(point)
    with flint.ctx.workdps(dps):
        fn = ArbFunction(expr, symbols)
        return fn([_exact_arb(point[s]) for s in symbols])


@dataclass(frozen=True)
class MaxEnclosure:
    """Certified enclosure of ``max_{t in [a, b]} f(t)``.

    ``lower <= max f <= upper`` rigorously; ``argmax`` is a sub-interval of ``[a, b]``
    outside which the maximum provably is not attained; ``boxes`` counts the
    interval evaluations made.
    """

    lower: float
    upper: float
    argmax: tuple[float, float]
    boxes: int

    @property
    def width(self) -> float:
        return self.upper - self.lower


def enclose_max_1d(f: ArbFunction, df: ArbFunction, a, b, tol: float = 1e-10,
                   max_boxes: int = 200_000) -> MaxEnclosure:
    """Branch and bound for the global maximum of a scalar function on ``[a, b]``.

    Each sub-interval ``T`` with midpoint ``m`` is bounded by the intersection of the
    natural extension ``f(T)`` and the mean-value form ``f(m) + f'(T)(T - m)``; the
    latter is quadratically tight near an interior maximum, where ``f'`` vanishes.
    A sub-interval is discarded when its upper bound is below the best rigorous
    lower bound (the value at a point).  Stops when the enclosure is narrower than
    ``tol`` or ``max_boxes`` evaluations were made.

    Parameters
    ----------
    f, df :
        The function and its derivative, both of one argument.
    a, b :
        The interval (exact endpoints).
    """
    best_lower = -float("inf")
    candidates: list[tuple[float, float, float]] = [(float(a), float(b), float("inf"))]
    boxes = 0
    while True:
        # Bound every candidate, keep the ones that can still hold the maximum.
        bounded = []
        for lo, hi, _ in candidates:
            ball_t = interval(lo, hi)
            mid = (lo + hi) / 2
            f_mid = f([_exact_arb(mid)])
            best_lower = max(best_lower, bounds(f_mid)[0])
            mv = f_mid + df([ball_t]) * (ball_t - _exact_arb(mid))
            natural = f([ball_t])
            boxes += 3
            upper = min(bounds(mv)[1], bounds(natural)[1])
            bounded.append((lo, hi, upper))
        candidates = [c for c in bounded if c[2] >= best_lower]
        best_upper = max(c[2] for c in candidates)
        if best_upper - best_lower <= tol or boxes >= max_boxes:
            break
        split = []
        for lo, hi, up in candidates:
            if up - best_lower > tol / 2:
                mid = (lo + hi) / 2
                split += [(lo, mid, up), (mid, hi, up)]
            else:
                split.append((lo, hi, up))
        candidates = split
    arg_lo = min(c[0] for c in candidates)
    arg_hi = max(c[1] for c in candidates)
    return MaxEnclosure(best_lower, best_upper, (arg_lo, arg_hi), boxes)
