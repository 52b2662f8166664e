r"""Exact Routh–Hurwitz tests, of a polynomial and of a numeric matrix.

A real polynomial :math:`p(s) = a_0 s^n + a_1 s^{n-1} + \dots + a_n` with
:math:`a_0 > 0` has every root in the open left half-plane iff every leading principal
minor :math:`\Delta_k` (:math:`k = 1, \dots, n`) of its Hurwitz matrix
:math:`H_{ij} = a_{2j-i}` (1-based, :math:`a_k = 0` outside :math:`0..n`) is positive
(Hurwitz 1895).  The minors are computed in exact rational arithmetic
(:func:`hurwitz_determinants`), so the test has no rounding: a non-positive minor
*proves* a root with :math:`\operatorname{Re} s \ge 0`.

Two entry points share that one implementation: :func:`is_hurwitz_polynomial` for a
polynomial, and :func:`is_hurwitz` for a numeric matrix, whose float entries are taken
as the exact rationals they are and whose characteristic polynomial
:math:`\det(sI - M)` is computed exactly (Berkowitz, :func:`characteristic_coefficients`).
The float counterpart, the largest real part of the eigenvalues, is
:func:`vehicle_workbench.sim.solvers.hurwitz_abscissa`.

Examples
--------
>>> hurwitz_minors([[-1.0, 10.0], [0.0, -1.0]])
(2, 2)
>>> is_hurwitz([[-1.0, 5.0], [5.0, -1.0]])
False
>>> import sympy as sp
>>> s = sp.Symbol("s")
>>> is_hurwitz_polynomial(sp.Poly(s**3 + 2*s**2 + 3*s + 1, s))
True
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import sympy as sp

__all__ = [
    "characteristic_coefficients",
    "hurwitz_determinants",
    "hurwitz_minors",
    "is_hurwitz",
    "is_hurwitz_polynomial",
]


def characteristic_coefficients(matrix: Sequence[Sequence[float]]) -> list[sp.Rational]:
    r"""Exact coefficients of :math:`\det(sI - M)` for the matrix's exact entries.

    Parameters
    ----------
    matrix : sequence of sequences of float
        The square matrix :math:`M` (a numpy array will do); each entry is taken as the
        rational it is.

    Returns
    -------
    list of sympy.Rational
        ``[1, a_1, ..., a_n]``, highest degree first.

    Examples
    --------
    >>> characteristic_coefficients([[0.0, 1.0], [-2.0, -0.5]])
    [1, 1/2, 2]
    """
    M = sp.Matrix(
        [[sp.Rational(*Fraction(float(v)).as_integer_ratio()) for v in row] for row in matrix]
    )
    return list(M.charpoly().all_coeffs())


def hurwitz_determinants(coefficients: Sequence) -> tuple[sp.Rational, ...]:
    r"""The Hurwitz determinants :math:`\Delta_1, \dots, \Delta_n` of a polynomial.

    For :math:`p(s) = a_0 s^n + \dots + a_n`, :math:`\Delta_k` is the leading
    :math:`k \times k` principal minor of the Hurwitz matrix
    :math:`H_{ij} = a_{2j-i}` (1-based indices; :math:`a_k = 0` for :math:`k < 0` or
    :math:`k > n`), computed exactly (fraction-free Bareiss elimination).

    Parameters
    ----------
    coefficients : sequence of rationals
        ``[a_0, a_1, ..., a_n]``, highest degree first (ints, Fractions or sympy
        Rationals; exact).

    Returns
    -------
    tuple of sympy.Rational
        ``(Δ_1, ..., Δ_n)`` (empty for a constant).

    Examples
    --------
    >>> hurwitz_determinants([1, 2, 3, 1])            # s^3 + 2 s^2 + 3 s + 1
    (2, 5, 5)
    """
    a = [sp.Rational(c) for c in coefficients]
    n = len(a) - 1

    def coeff(k: int):
        return a[k] if 0 <= k <= n else 0

    H = sp.Matrix(n, n, lambda i, j: coeff(2 * j - i + 1))
    return tuple(H[:k, :k].det(method="bareiss") for k in range(1, n + 1))


def hurwitz_minors(matrix: Sequence[Sequence[float]]) -> tuple[sp.Rational, ...]:
    r"""The Hurwitz determinants of a matrix's characteristic polynomial (exact).

    Parameters
    ----------
    matrix : sequence of sequences of float
        The square matrix, its entries taken exactly.

    Returns
    -------
    tuple of sympy.Rational
        :func:`hurwitz_determinants` of :func:`characteristic_coefficients`.

    Examples
    --------
    >>> hurwitz_minors([[-1.0, 10.0], [0.0, -1.0]])   # (s + 1)^2
    (2, 2)
    """
    return hurwitz_determinants(characteristic_coefficients(matrix))


def is_hurwitz_polynomial(poly: sp.Poly | Sequence) -> bool:
    r"""Whether every root of a real polynomial has :math:`\operatorname{Re} s < 0` (exact).

    The Hurwitz criterion on :math:`p` normalised to :math:`a_0 > 0`: every
    :math:`\Delta_k > 0` (:func:`hurwitz_determinants`).  A constant has no roots and
    is Hurwitz.

    Parameters
    ----------
    poly : sympy.Poly or sequence of rationals
        The polynomial (nonzero leading coefficient), or its coefficients highest
        degree first; exact rational coefficients.

    Returns
    -------
    bool
        True iff every root lies in the open left half-plane.

    Examples
    --------
    >>> import sympy as sp
    >>> s = sp.Symbol("s")
    >>> is_hurwitz_polynomial(sp.Poly(-s**2 - 3*s - 2, s)), is_hurwitz_polynomial([1, 0, 1])
    (True, False)
    """
    coeffs = [sp.Rational(c) for c in (poly.all_coeffs() if isinstance(poly, sp.Poly) else poly)]
    if coeffs[0] < 0:
        coeffs = [-c for c in coeffs]
    return all(d > 0 for d in hurwitz_determinants(coeffs))


def is_hurwitz(matrix: Sequence[Sequence[float]]) -> bool:
    r"""Whether every eigenvalue of a numeric matrix has negative real part (exact).

    :func:`is_hurwitz_polynomial` of :math:`\det(sI - M)` for the matrix's exact
    entries: no rounding, so ``False`` proves an eigenvalue with
    :math:`\operatorname{Re}\lambda \ge 0` of the matrix as given.

    Parameters
    ----------
    matrix : sequence of sequences of float
        The square matrix (a numpy array will do).

    Returns
    -------
    bool
        True iff the matrix is Hurwitz.

    Examples
    --------
    >>> is_hurwitz([[-1.0, 5.0], [5.0, -1.0]]), is_hurwitz([[-1.0, 5.0], [-5.0, -1.0]])
    (False, True)
    """
    return is_hurwitz_polynomial(characteristic_coefficients(matrix))
