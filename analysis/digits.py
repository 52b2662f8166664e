"""The digits of a computed number that a perturbation of the computation leaves alone.

A float computed through LAPACK (a Riccati solve, an eigenvalue) changes in its last
bits with the BLAS kernel, the thread count or the backend; a chattering simulation
changes in far more.  A result is printed with only the significant digits on which a
*family* of computations of it agrees (the nominal one and its perturbations, measured
in the same run): the printed text is then the same on every machine unless a
perturbation of the machine moves the value further than the family did.

Examples
--------
>>> agreed([0.5248031234, 0.5248031198])
'0.524803'
>>> agreed([1747632.0, 1747507.0])
'1.748e+06'
>>> agreed([0.0194, 0.0060]), agreed([583.2, 578.9])
('[0.006, 0.0194]', '580')
"""
from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["agreed", "agreed_digits"]


def agreed_digits(values: Sequence[float], max_digits: int = 6) -> int:
    """The most significant digits (at most ``max_digits``) at which all values print alike.

    Parameters
    ----------
    values : sequence of float
        The nominal value first, then its perturbations.
    max_digits : int
        The most digits ever printed.

    Returns
    -------
    int
        ``k`` in ``1 .. max_digits`` with ``f"{v:.{k}g}"`` equal for every value, or 0
        when not even the first digit agrees (or a value is not finite).

    Examples
    --------
    >>> agreed_digits([2.0, 2.0]), agreed_digits([1.2345, 1.2349]), agreed_digits([1, 9])
    (6, 3, 0)
    """
    if not values or not all(math.isfinite(v) for v in values):
        return 0
    for k in range(max_digits, 0, -1):
        if len({f"{v:.{k}g}" for v in values}) == 1:
            return k
    return 0


def agreed(values: Sequence[float], max_digits: int = 6) -> str:
    """The nominal value printed with the digits the family agrees on, else its range.

    Parameters
    ----------
    values : sequence of float
        The nominal value first, then its perturbations.
    max_digits : int
        The most digits ever printed.

    Returns
    -------
    str
        ``f"{values[0]:.{k}g}"`` with ``k = agreed_digits(values)``; where no digit
        agrees, ``"[low, high]"`` over the family (3 digits each, rounded outward).

    Examples
    --------
    >>> agreed([3.0]), agreed([float("nan"), 1.0])
    ('3', '[nan, nan]')
    """
    k = agreed_digits(values, max_digits)
    if k:
        text = f"{values[0]:.{k}g}"
        if "e+" in text and abs(values[0]) < 1e6:   # 5.8e+02 reads 580
            text = f"{float(text):.0f}"
        return text
    if not all(math.isfinite(v) for v in values):
        return "[nan, nan]"
    lo, hi = min(values), max(values)
    return f"[{_outward(lo, -1)}, {_outward(hi, +1)}]"


def _outward(value: float, direction: int) -> str:
    """``value`` to 3 significant digits, rounded down (-1) or up (+1)."""
    if value == 0:
        return "0"
    exponent = math.floor(math.log10(abs(value))) - 2
    step = 10.0 ** exponent
    rounded = (math.floor if direction < 0 else math.ceil)(value / step) * step
    return f"{rounded:.3g}"
