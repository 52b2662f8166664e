r"""When does a computed number reproduce a printed one?

The ledger's rule: a printed number is reproduced when the workbench's value lies
within half a unit of the seed's last printed digit,
:math:`|v - p| \le \tfrac12 \cdot 10^{e}` for a printed :math:`p` whose last digit
has the place value :math:`10^{e}`.

Examples
--------
>>> half_unit("0.3678")
5e-05
>>> half_unit("9.2539e5")
5.0
>>> agrees(0.36782, "0.3678"), agrees(0.3835, "0.3678")
(True, False)
"""

from __future__ import annotations

from decimal import Decimal

__all__ = ["half_unit", "agrees", "deviation"]


def half_unit(printed: str) -> float:
    """Half a unit of the last printed digit of a decimal literal: :math:`10^{e}/2`.

    Parameters
    ----------
    printed : str
        A finite decimal literal as printed, e.g. ``"0.3678"`` or ``"9.2539e5"``.

    Returns
    -------
    float
        Half the place value of its last digit.

    Raises
    ------
    ValueError
        If ``printed`` is not a finite decimal.

    Examples
    --------
    >>> half_unit("12"), half_unit("1.50")
    (0.5, 0.005)
    """
    exponent = Decimal(printed.strip()).as_tuple().exponent
    if not isinstance(exponent, int):
        raise ValueError(f"not a finite decimal: {printed!r}")
    return float(Decimal(5).scaleb(exponent - 1))


def agrees(value: float, printed: str, units: float = 0.5) -> bool:
    """``|value - printed| <= units`` units of the last printed digit (default 1/2).

    Parameters
    ----------
    value : float
        The workbench's value.
    printed : str
        The printed decimal literal.
    units : float
        The tolerance in units of the last printed digit.

    Returns
    -------
    bool
        Whether ``value`` reproduces ``printed``.

    Examples
    --------
    >>> agrees(0.36782, "0.3678"), agrees(0.3680, "0.3678"), agrees(0.3680, "0.3678", units=2)
    (True, False, True)
    """
    return abs(value - float(printed)) <= half_unit(printed) * 2 * units


def deviation(value: float, printed: str) -> str:
    """Human-readable difference of ``value`` from ``printed``: relative, then absolute.

    Parameters
    ----------
    value : float
        The workbench's value.
    printed : str
        The printed decimal literal (no relative part when it is 0).

    Returns
    -------
    str
        E.g. ``'+4.27% (+0.0157)'``.

    Examples
    --------
    >>> deviation(0.3835, "0.3678"), deviation(0.5, "0")
    ('+4.27% (+0.0157)', '(+0.5)')
    """
    ref = float(printed)
    diff = value - ref
    rel = f"{100 * diff / ref:+.2f}% " if ref != 0 else ""
    return f"{rel}({diff:+.4g})"
