r"""Exact Routh–Hurwitz test of a numeric matrix.

The matrix's float entries are taken as the exact rationals they are; its
characteristic polynomial :math:`p(s) = s^n + a_1 s^{n-1} + \dots + a_n` is computed
exactly (Berkowitz), and the Hurwitz criterion — every leading principal minor
:math:`\Delta_k` of the Hurwitz matrix positive — decides with no rounding whether every
eigenvalue has negative real part.  A non-positive minor *proves* that some
eigenvalue has :math:`\mathrm{Re}\,\lambda \ge 0`.

Examples
--------
>>> hurwitz_minors([[-1.0, 10.0], [0.0, -1.0]])
(2, 2)
>>> is_hurwitz([[-1.0, 5.0], [5.0, -1.0]])
False
"""
from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import sympy as sp

__all__ = ["characteristic_coefficients", "hurwitz_minors", "is_hurwitz"]


def characteristic_coefficients(matrix: Sequence[Sequence[float]]) -> list[sp.Rational]:
    """Exact ``[1, a_1, ..., a_n]`` of det(sI - M) for the matrix's exact entries."""
    M = sp.Matrix([[sp.Rational(*Fraction(float(v)).as_integer_ratio()) for v in row]
                   for row in matrix])
    return list(M.charpoly().all_coeffs())


def hurwitz_minors(matrix: Sequence[Sequence[float]]) -> tuple[sp.Rational, ...]:
    """The Hurwitz determinants Δ_1 … Δ_n of the characteristic polynomial (exact)."""
    a = characteristic_coefficients(matrix)
    n = len(a) - 1

    def coeff(k: int):
        return a[k] if 0 <= k <= n else 0
    H = sp.Matrix(n, n, lambda i, j: coeff(2 * j - i + 1))
    return tuple(H[:k, :k].det(method="bareiss") for k in range(1, n + 1))


def is_hurwitz(matrix: Sequence[Sequence[float]]) -> bool:
    """True iff every eigenvalue has negative real part (exact, for the given entries)."""
    return all(d > 0 for d in hurwitz_minors(matrix))
