r"""The sign of a constant expression, decided, never assumed.

A constant such as :math:`\log 6 - \log 2 - \log 3` or
:math:`\cos\frac{2\pi}{7} + \cos\frac{4\pi}{7} + \cos\frac{6\pi}{7} + \frac12` is exactly
0, but sympy keeps it as a sum of atoms, and a factorisation over those atoms treats
them as independent.  :func:`constant_sign` decides such a number:

* **nonzero** when an arb ball of it, computed at increasing precision (to
  :data:`MAX_BITS` bits), excludes 0: a rigorous enclosure (the fundamental theorem of
  interval arithmetic);
* **zero** when an exact rewriting shows it: ``expand_log(force=True)`` (valid for the
  logarithms of positive numbers, which is all a real constant here can hold), sympy's
  ``simplify``, or, for an algebraic number, its minimal polynomial being :math:`t`;
* **undecided** otherwise (``None``): the caller may not treat it as either.

Examples
--------
>>> import sympy as sp
>>> constant_sign(sp.log(6) - sp.log(2) - sp.log(3))
0
>>> constant_sign(sp.cos(2 * sp.pi / 7) + sp.cos(4 * sp.pi / 7) + sp.cos(6 * sp.pi / 7)
...               + sp.Rational(1, 2))
0
>>> constant_sign(sp.pi - sp.Rational(355, 113)), constant_sign(sp.sqrt(2) - 1)
(-1, 1)
"""

from __future__ import annotations

import math

import flint
import sympy as sp
from sympy.polys.polyerrors import BasePolynomialError

from vehicle_workbench.proofs.infra.expressions import as_expression

__all__ = ["constant_sign", "inward_rational", "MAX_BITS"]

#: The highest arb precision (bits) tried before a constant is called undecided.
MAX_BITS = 1024


def _ball(expr: sp.Expr, bits: int):
    from vehicle_workbench.proofs.intervals._enclosure import ArbFunction

    old = flint.ctx.prec
    flint.ctx.prec = bits
    try:
        return ArbFunction(expr, ())([])
    except (ValueError, TypeError, ZeroDivisionError, OverflowError, NotImplementedError):
        return None  # no interval rule (a CRootOf, say): the sign stays undecided
    finally:
        flint.ctx.prec = old


def _exactly_zero(expr: sp.Expr) -> bool:
    for rewrite in (lambda e: sp.expand_log(e, force=True), sp.simplify):
        try:
            if rewrite(expr) == 0:
                return True
        except (TypeError, ValueError, NotImplementedError, RecursionError, BasePolynomialError):
            pass
    if expr.has(sp.log, sp.exp, sp.E):  # transcendental: no minimal polynomial
        return False
    try:
        t = sp.Dummy("t")
        return sp.minimal_polynomial(expr, t) == t
    except (NotImplementedError, ValueError, TypeError, RecursionError, BasePolynomialError):
        # NotAlgebraic for pi, atan, tanh: not shown 0 (undecided, never an error)
        return False


def constant_sign(expr) -> int | None:
    r"""The sign of a real constant: 1, -1 or 0 when proved, None when undecided.

    Parameters
    ----------
    expr : sympy.Expr or number
        A real expression free of symbols (``pi``, ``E``, ``log 2``, ``sqrt 3``,
        ``cos(2 pi/7)``, ...).

    Returns
    -------
    int or None
        ``1`` or ``-1`` when an arb ball of the value excludes 0 (at most
        :data:`MAX_BITS` bits); ``0`` when an exact rewriting (module docstring) gives
        0; ``None`` otherwise.

    Raises
    ------
    ValueError
        If ``expr`` has free symbols.

    Examples
    --------
    >>> import sympy as sp
    >>> constant_sign(sp.Integer(-3)), constant_sign(sp.E - sp.exp(1))
    (-1, 0)
    """
    expr = as_expression(expr)
    if expr.free_symbols:
        raise ValueError(f"{expr} is not a constant")
    if expr.is_Rational:
        return int(sp.sign(expr))
    bits = 64
    while bits <= MAX_BITS:
        ball = _ball(expr, bits)
        if ball is None:
            break
        if ball.is_finite() and (ball > 0 or ball < 0):
            return 1 if ball > 0 else -1
        bits *= 4
    return 0 if _exactly_zero(expr) else None


def inward_rational(bound, direction: int, digits: int = 50) -> sp.Rational:
    r"""``bound`` rounded into a box: a decimal of at most ``digits`` significant digits.

    Parameters
    ----------
    bound : sympy.Expr or float or int
        An exact real bound (``-pi``, ``5/7``) or a float (taken at its exact value).
    direction : int
        +1 for a lower bound (rounded up), -1 for an upper bound (rounded down).
    digits : int
        Significant digits (the 50-digit states of a refutation print exactly).

    Returns
    -------
    sympy.Rational
        ``p / 10^k`` on the inner side of ``bound`` (``bound`` itself when it is such a
        decimal already).

    Examples
    --------
    >>> import sympy as sp
    >>> lo = inward_rational(-sp.pi, +1, 10); lo, bool(lo > -sp.pi)
    (-3141592653/1000000000, True)
    >>> inward_rational(-2, +1), inward_rational(sp.Rational(5, 2), -1)
    (-2, 5/2)
    """
    value = sp.Rational(bound) if isinstance(bound, (float, int)) else sp.sympify(bound)
    size = abs(float(value))
    magnitude = math.floor(math.log10(size)) + 1 if size > 0 else 1
    places = max(digits - max(magnitude, 1), 0)
    scaled = value * sp.Integer(10) ** places
    step = sp.ceiling(scaled) if direction > 0 else sp.floor(scaled)
    return sp.Rational(step, sp.Integer(10) ** places)
