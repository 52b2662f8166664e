"""When does a computed number reproduce a printed one?

The ledger's rule (``shared/spec/claims.md``): a printed number is reproduced when the
workbench's value lies within half a unit of the seed's last printed digit.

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
    """Half a unit of the last printed digit of a decimal literal."""
    exponent = Decimal(printed.strip()).as_tuple().exponent
    if not isinstance(exponent, int):
        raise ValueError(f"not a finite decimal: {printed!r}")
    return float(Decimal(5).scaleb(exponent - 1))


def agrees(value: float, printed: str, units: float = 0.5) -> bool:
    """``|value - printed| <= units`` units of the last printed digit (default 1/2)."""
    return abs(value - float(printed)) <= half_unit(printed) * 2 * units


def deviation(value: float, printed: str) -> str:
    """Human-readable difference, e.g. ``'+4.3% (+0.0157)'``."""
    ref = float(printed)
    diff = value - ref
    rel = f"{100 * diff / ref:+.2f}% " if ref != 0 else ""
    return f"{rel}({diff:+.4g})"
