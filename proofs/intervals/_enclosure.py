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

import numbers
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import flint
import mpmath
import sympy as sp

from vehicle_workbench.proofs.infra.expressions import as_expression

__all__ = [
    "ArbFunction",
    "exact_ball",
    "mean_value_form",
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

    Parameters
    ----------
    lo, hi : number
        The endpoints, anything :func:`exact_ball` takes: ints, floats (their exact
        binary value), decimal strings, sympy Rationals or arb balls.

    Returns
    -------
    flint.arb
        The union of the two endpoint balls (arb rounds its radius outward).

    Examples
    --------
    >>> ball = interval(-1, 0.5)
    >>> ball.contains(-1) and ball.contains(0.5) and not ball.contains(2)
    True
    """
    a, b = exact_ball(lo), exact_ball(hi)
    return a.union(b)


def hull(a: Arb, b: Arb) -> Arb:
    """Smallest ball (up to arb's outward rounding) containing both balls.

    The convex hull :math:`\\operatorname{hull}(a \\cup b)`; also of disjoint balls, so
    the hull of two endpoint balls encloses the whole interval between them.

    Parameters
    ----------
    a, b : flint.arb
        The balls.

    Returns
    -------
    flint.arb
        A ball containing every point of ``a`` and of ``b`` (its radius rounded
        outward, so it may be slightly wider than the exact hull).

    Examples
    --------
    >>> h = hull(exact_ball(1), exact_ball(3))
    >>> h.contains(1) and h.contains(2) and h.contains(3), h.contains(4)
    (True, False)
    """
    return a.union(b)


def bounds(ball: Arb) -> tuple[float, float]:
    """Outward-rounded float bounds ``(lo, hi)`` of a ball.

    ``lower()``/``upper()`` give exact arb endpoints; converting them to the nearest
    float could round inwards, so one ulp of slack is taken outward.  The result
    satisfies ``lo <= x <= hi`` for every real ``x`` in the ball: comparing these
    floats with 0 is as rigorous as comparing the ball.

    Parameters
    ----------
    ball : flint.arb
        The ball (an infinite or NaN ball gives infinite or NaN bounds).

    Returns
    -------
    tuple of float
        ``(lo, hi)``, the ball's endpoints rounded outward to floats.

    Examples
    --------
    >>> bounds(exact_ball("1/3"))       # 1/3 is not a float: bracketed by two
    (0.3333333333333332, 0.3333333333333334)
    >>> lo, hi = bounds(exact_ball(2))
    >>> lo < 2 < hi
    True
    """
    import math

    lo = float(ball.lower())
    hi = float(ball.upper())
    return math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)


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
        const = exact_ball(expr)
        return lambda xs: const
    if expr.is_Float:
        const = exact_ball(sp.Rational(expr))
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
    r"""Rigorous interval extension of a sympy expression.

    For a box :math:`X = X_1 \times \dots \times X_n` of arb balls, ``F(X)`` is a ball
    with :math:`\{f(x) : x \in X\} \subseteq F(X)` (the fundamental theorem of interval
    arithmetic: every operation is replaced by its outward-rounded ball counterpart).
    This is the *natural* extension; it overestimates the range (each occurrence of a
    variable is treated as independent, :math:`x - x` on :math:`[0, 1]` gives
    :math:`[-1, 1]`), but never underestimates it.  Even powers are enclosed by
    :math:`[\min|x|^n, \max|x|^n]`, so :math:`[-1, 1]^2 = [0, 1]`.

    Parameters
    ----------
    expr : sympy.Expr
        A real sympy expression built from + - * / ** and sin cos tan exp log atan
        tanh sinc Abs sign, and any expression class with a method
        ``_arb_compile(compile_, index)`` returning a closure ``balls -> ball`` that
        encloses its range (the one extension protocol: :class:`proofs.braking.friction.exp_moment`,
        :class:`proofs.intervals._removable.RemovableQuotient`).  Rationals and
        ``Float`` constants are taken exactly (never as binary floats).
    symbols : tuple of sympy.Symbol
        The argument order: ball ``k`` of a call is the value of ``symbols[k]``.

    Attributes
    ----------
    _fn : callable
        The compiled closure ``balls -> ball`` (private; built on construction).

    Raises
    ------
    ValueError
        If ``expr`` has a free symbol that is not in ``symbols``.
    NotImplementedError
        For a function with no rigorous interval rule.

    Notes
    -----
    Calling it on a sequence of balls returns a ball containing every value of
    ``expr`` over the box (arb raises nothing on a division by a ball containing 0:
    the result is an infinite/NaN ball, which no certificate can accept).  A quotient
    with a removable singularity, such as ``sin(x)/x``, should be passed through
    :func:`regularize` first.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> f = ArbFunction(x**2 - 1, (x,))
    >>> f([interval(2, 2)])                       # a point: exact
    3.00000000000000
    >>> lo, hi = bounds(f([interval(-1, 1)]))     # x**2 - 1 over [-1, 1] is [-1, 0]
    >>> -1.001 < lo <= -1 and 0 <= hi < 0.001
    True
    >>> ArbFunction(1 / x, (x,))([interval(-1, 1)]).is_finite()   # a pole in the box
    False
    """

    expr: sp.Expr
    symbols: tuple[sp.Symbol, ...]
    _fn: Callable[[Sequence[Arb]], Arb] = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        index = {s: k for k, s in enumerate(self.symbols)}
        object.__setattr__(self, "_fn", _compile(as_expression(self.expr), index))

    def __call__(self, balls: Sequence[Arb]) -> Arb:
        """A ball enclosing ``expr`` over the box ``balls`` (one ball per symbol)."""
        return self._fn(balls)


def exact_ball(value) -> Arb:
    r"""The arb ball of a number: exact where arb can hold it, else a tight enclosure.

    A float is taken as the binary rational it is (``0.1`` is
    :math:`3602879701896397/2^{55}`, not :math:`1/10`); an ``mpmath.mpf`` as its dyadic
    value :math:`(-1)^s\,m\,2^e`; a decimal string, a ``Fraction``, a ``Decimal``, a
    sympy ``Rational`` or ``Float`` as the rational it denotes.  The ball is that
    rational :math:`p/q`, exact when it is an integer or a dyadic number within the
    working precision, else rounded *outward* by arb at the current precision
    (``flint.ctx``).  An ``arb`` is returned as it is.

    Parameters
    ----------
    value : int, float, str, Fraction, Decimal, mpmath.mpf, sympy.Rational or flint.arb
        The number.

    Returns
    -------
    flint.arb
        A ball containing ``value`` (of radius 0 when it is exact).

    Raises
    ------
    TypeError
        For something that is not a real rational number (a symbol, ``pi``, ``I``).
    ValueError
        For a non-finite ``mpmath.mpf``.

    Examples
    --------
    >>> exact_ball(0.5), exact_ball("1/4"), exact_ball(3)
    (0.500000000000000, 0.250000000000000, 3.00000000000000)
    >>> exact_ball(0.1).is_exact(), exact_ball("1/10").is_exact()
    (True, False)
    >>> exact_ball("1/10").contains(flint.fmpq(1, 10))
    True
    """
    if isinstance(value, Arb):
        return value
    if isinstance(value, (flint.fmpz, flint.fmpq)):
        return Arb(value)
    if isinstance(value, int):
        return Arb(value)
    if isinstance(value, float):
        p, q = value.as_integer_ratio()
        return Arb(flint.fmpq(p, q))
    if isinstance(value, mpmath.mpf):
        if not mpmath.isfinite(value):
            raise ValueError(f"not a finite number: {value}")
        sign, man, exp, _ = value._mpf_  # value = (-1)**sign * man * 2**exp
        man = -int(man) if sign else int(man)
        return Arb(flint.fmpq(man * 2 ** max(int(exp), 0), 2 ** max(-int(exp), 0)))
    if isinstance(value, (sp.Basic, str)):
        return _rational_ball(value)
    if isinstance(value, numbers.Rational):  # Fraction, numpy integers
        return Arb(flint.fmpq(int(value.numerator), int(value.denominator)))
    ratio = getattr(value, "as_integer_ratio", None)  # Decimal, numpy floats
    if ratio is not None:
        p, q = ratio()
        return Arb(flint.fmpq(int(p), int(q)))
    raise TypeError(f"cannot make an exact ball from {value!r}")


def _rational_ball(value: sp.Basic | str) -> Arb:
    """The ball of a sympy number or of a decimal/fraction string, via ``sympy.Rational``."""
    try:
        rational = sp.Rational(value)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"not a real rational number: {value}") from exc
    if not isinstance(rational, sp.Rational):  # sp.Rational(oo) is oo
        raise TypeError(f"not a real rational number: {value}")
    return Arb(flint.fmpq(int(rational.p), int(rational.q)))


def mean_value_form(
    f: ArbFunction, gradient: Sequence[ArbFunction], balls: Sequence[Arb], midpoint: Sequence
) -> tuple[Arb, Arb]:
    r"""The mean-value form of ``f`` on a box: :math:`f(m) + \nabla f(X)\cdot(X - m)`.

    For :math:`f` continuously differentiable on the box :math:`X` and :math:`m \in X`,
    the mean value theorem gives, for every :math:`x \in X`, a :math:`\xi \in X` with
    :math:`f(x) = f(m) + \nabla f(\xi)\cdot(x - m)`; so

    .. math:: f(X) \subseteq f(m) + \sum_i \partial_i f(X)\,(X_i - m_i),

    an enclosure whose overestimation shrinks quadratically with the width of
    :math:`X` (the natural extension's only linearly).  It is valid only where
    :math:`f` is differentiable on all of :math:`X` (no ``Abs``, no ``sign`` on a kink).

    Parameters
    ----------
    f : ArbFunction
        The function, of ``len(balls)`` arguments.
    gradient : sequence of ArbFunction
        Its partial derivatives :math:`\partial_i f`, in the order of the arguments.
    balls : sequence of flint.arb
        The box :math:`X`, one ball per argument.
    midpoint : sequence of numbers
        The point :math:`m` (inside the box), each taken by :func:`exact_ball`.

    Returns
    -------
    tuple of flint.arb
        ``(f(m), enclosure)``: the ball of :math:`f` at the point :math:`m` (itself a
        rigorous enclosure of one value) and the mean-value enclosure of
        :math:`f(X)`.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> f, df = ArbFunction(x**2, (x,)), ArbFunction(2 * x, (x,))
    >>> at_m, enc = mean_value_form(f, [df], [interval(0.9, 1.1)], [1.0])
    >>> at_m, bounds(enc)[0] < 0.8 and bounds(enc)[1] > 1.2, bounds(enc)[1] < 1.2201
    (1.00000000000000, True, True)
    """
    centre = [exact_ball(v) for v in midpoint]
    at_midpoint = f(centre)
    value = at_midpoint
    for g, ball, c in zip(gradient, balls, centre, strict=True):
        value = value + g(balls) * (ball - c)
    return at_midpoint, value


def high_precision_value(expr: sp.Expr, point: dict[sp.Symbol, object], dps: int = 50) -> Arb:
    """Ball for ``expr`` at an exact point, evaluated at ``dps`` decimal digits.

    Parameters
    ----------
    expr : sympy.Expr
        The expression (functions as in :class:`ArbFunction`).
    point : dict
        ``{symbol: value}``, each value taken by :func:`exact_ball`.
    dps : int
        Working precision, decimal digits.

    Returns
    -------
    flint.arb
        A ball containing ``expr`` at the point.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> high_precision_value(sp.sin(x) - x, {x: "1/1000"}, dps=30).str(5, radius=False)
    '-1.6667e-10'
    """
    symbols = tuple(point)
    with flint.ctx.workdps(dps):
        fn = ArbFunction(expr, symbols)
        return fn([exact_ball(point[s]) for s in symbols])


@dataclass(frozen=True)
class MaxEnclosure:
    r"""Certified enclosure of :math:`\max_{t \in [a, b]} f(t)`, from :func:`enclose_max_1d`.

    ``lower <= max f <= upper`` rigorously; ``argmax`` is a sub-interval of ``[a, b]``
    outside which the maximum provably is not attained; ``boxes`` counts the
    interval evaluations made.

    Attributes
    ----------
    lower : float
        A rigorous lower bound: the outward-rounded value of :math:`f` at a point.
    upper : float
        A rigorous upper bound: the largest enclosure of :math:`f` over the
        sub-intervals not yet discarded.
    argmax : tuple of float
        ``(lo, hi)``: every maximiser of :math:`f` on ``[a, b]`` lies in it.
    boxes : int
        The number of interval evaluations spent.

    Examples
    --------
    >>> m = MaxEnclosure(lower=0.2499, upper=0.2501, argmax=(0.49, 0.51), boxes=30)
    >>> round(m.width, 6)
    0.0002
    """

    lower: float
    upper: float
    argmax: tuple[float, float]
    boxes: int

    @property
    def width(self) -> float:
        """``upper - lower``, the remaining uncertainty about the maximum."""
        return self.upper - self.lower


def enclose_max_1d(
    f: ArbFunction, df: ArbFunction, a, b, tol: float = 1e-10, max_boxes: int = 200_000
) -> MaxEnclosure:
    """Branch and bound for the global maximum of a scalar function on ``[a, b]``.

    Each sub-interval ``T`` with midpoint ``m`` is bounded by the intersection of the
    natural extension ``f(T)`` and the mean-value form ``f(m) + f'(T)(T - m)``; the
    latter is quadratically tight near an interior maximum, where ``f'`` vanishes.
    A sub-interval is discarded when its upper bound is below the best rigorous
    lower bound (the value at a point).  Stops when the enclosure is narrower than
    ``tol`` or ``max_boxes`` evaluations were made.

    Parameters
    ----------
    f, df : ArbFunction
        The function and its derivative, both of one argument.
    a, b : float
        The interval (exact endpoints).
    tol : float
        Stop when ``upper - lower`` is at most this.
    max_boxes : int
        Budget of interval evaluations.

    Returns
    -------
    MaxEnclosure
        The certified bounds of the maximum and where it can be attained.

    Examples
    --------
    >>> import sympy as sp
    >>> t = sp.Symbol("t")
    >>> f = t * (1 - t)
    >>> enc = enclose_max_1d(ArbFunction(f, (t,)), ArbFunction(sp.diff(f, t), (t,)), 0, 1)
    >>> enc.lower <= 0.25 <= enc.upper and enc.width <= 1e-10
    True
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
            f_mid, mv = mean_value_form(f, (df,), (ball_t,), (mid,))
            best_lower = max(best_lower, bounds(f_mid)[0])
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
