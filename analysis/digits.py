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

__all__ = ["agreed", "agreed_digits", "robust_digits", "robust"]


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
        return _significant(values[0], k)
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


#: Relative spreads of a family and the significant digits printed for them: a spread
#: at most 1e-4 prints 3 digits, a larger one (a chaotic trajectory) none.  Measured:
#: the smooth quantities of the braking and yaw runs spread by 1e-9 to 1e-6 over the
#: family (integration error: the finer member's tolerance is 10 times tighter), the
#: chattering ones by 1e-3 to 1.  At 3 digits the resolution is 1000 times the smooth
#: spreads, so another machine, whose runs move as the family's do, prints the same
#: digits; finer classes were tried and moved between machines (a max over ticks
#: spreading by 1e-6 printed 0.23546 on one and 0.235 on another).
SPREAD_CLASSES = ((1e-4, 3),)


def robust_digits(values: Sequence[float]) -> int:
    """The significant digits to print for a family's values (:data:`SPREAD_CLASSES`).

    Parameters
    ----------
    values : sequence of float
        The nominal value first, then its perturbations.

    Returns
    -------
    int
        3, or 0 (chaotic, or not finite).

    Examples
    --------
    >>> robust_digits([24.535408607, 24.535408611]), robust_digits([1747632.0, 1747507.0])
    (3, 3)
    >>> robust_digits([78.9, 79.8, 44.4]), robust_digits([0.0, 0.0])
    (0, 3)
    """
    if not values or not all(math.isfinite(v) for v in values):
        return 0
    size = max(abs(v) for v in values)
    if size == 0:
        return max(d for _, d in SPREAD_CLASSES)
    spread = (max(values) - min(values)) / size
    for limit, digits in SPREAD_CLASSES:
        if spread <= limit:
            return digits
    return 0


def robust(values: Sequence[float]) -> str | None:
    """The nominal value to :func:`robust_digits` digits, or None where it is chaotic.

    Examples
    --------
    >>> robust([2.717369, 2.717312]), robust([583.2, 583.21]), robust([2.717, 2.712])
    ('2.72', '583', None)
    """
    k = robust_digits(values)
    if not k:
        return None
    return _significant(values[0], k)


def _significant(value: float, k: int) -> str:
    """``value`` to ``k`` significant digits; below a million without an exponent (5.8e+02
    reads 580)."""
    text = f"{value:.{k}g}"
    return f"{float(text):.0f}" if "e+" in text and abs(value) < 1e6 else text
