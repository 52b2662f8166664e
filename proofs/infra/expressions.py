"""A sympy expression from a value, by its type: nothing is ever parsed.

``sympy.sympify`` accepts a string and evaluates it, so the engines that a loader of a
user's file reaches (the constant-sign decision, the interval compiler) do not call it:
:func:`as_expression` passes a sympy object through, converts a Python number by type,
and refuses anything else.

Examples
--------
>>> import sympy as sp
>>> as_expression(sp.pi), as_expression(3), as_expression(0.5)
(pi, 3, 0.500000000000000)
>>> as_expression("x + 1")
Traceback (most recent call last):
...
TypeError: a sympy expression or a number, got str (a string is never parsed here)
"""

from __future__ import annotations

from fractions import Fraction

import sympy as sp

__all__ = ["as_expression"]


def as_expression(value) -> sp.Basic:
    """``value`` as a sympy object: itself, an Integer, a Rational or a Float."""
    if isinstance(value, sp.Basic):
        return value
    if isinstance(value, bool):
        return sp.Integer(int(value))
    if isinstance(value, int):
        return sp.Integer(value)
    if isinstance(value, Fraction):
        return sp.Rational(value.numerator, value.denominator)
    if isinstance(value, float):
        return sp.Float(value)
    raise TypeError(
        f"a sympy expression or a number, got {type(value).__name__}"
        + (" (a string is never parsed here)" if isinstance(value, str) else "")
    )
