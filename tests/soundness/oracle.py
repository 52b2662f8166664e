"""An exact oracle for controllability, stabilizability and detectability.

Written apart from the checker: it imports nothing of the project, only sympy (for the
substitution of an exact state) and :mod:`fractions` (for all the linear algebra, which is
Gaussian elimination over the rationals, so every answer is exact).

Matrices are accepted as sympy matrices with rational entries or as nested sequences of
ints / Fractions; a matrix with no columns (an empty ``B``, a ``C`` of no rows transposed)
is a sympy matrix of shape ``(n, 0)``.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction

import sympy as sp

Mat = list[list[Fraction]]


# -- conversions ------------------------------------------------------------------------------
def _fraction(entry) -> Fraction:
    if isinstance(entry, Fraction | int):
        return Fraction(entry)
    entry = sp.sympify(entry)
    if not entry.is_Rational:
        raise ValueError(f"not a rational number: {entry}")
    return Fraction(int(entry.p), int(entry.q))


def _shape_and_rows(M) -> tuple[int, int, Mat]:
    """``(rows, cols, entries)`` of a matrix given as sympy or as nested sequences."""
    if isinstance(M, sp.MatrixBase):
        rows, cols = M.shape
        return rows, cols, [[_fraction(M[i, j]) for j in range(cols)] for i in range(rows)]
    data = [[_fraction(e) for e in row] for row in M]
    cols = len(data[0]) if data else 0
    if any(len(row) != cols for row in data):
        raise ValueError("ragged matrix")
    return len(data), cols, data


def _square(M) -> Mat:
    rows, cols, data = _shape_and_rows(M)
    if rows != cols:
        raise ValueError(f"A must be square, got {rows}x{cols}")
    return data


def _transpose(M: Mat, cols: int) -> Mat:
    return [[M[i][j] for i in range(len(M))] for j in range(cols)]


def _matmul(X: Mat, Y: Mat, ycols: int) -> Mat:
    return [[sum((X[i][k] * Y[k][j] for k in range(len(Y))), Fraction(0))
             for j in range(ycols)] for i in range(len(X))]


def _identity(n: int) -> Mat:
    return [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]


# -- Gaussian elimination over Q ----------------------------------------------------------------
def _rref(M: Mat, cols: int) -> tuple[Mat, list[int]]:
    """Reduced row echelon form (Gauss-Jordan, exact) and the pivot columns."""
    R = [row[:] for row in M]
    pivots: list[int] = []
    r = 0
    for c in range(cols):
        p = next((i for i in range(r, len(R)) if R[i][c] != 0), None)
        if p is None:
            continue
        R[r], R[p] = R[p], R[r]
        lead = R[r][c]
        R[r] = [e / lead for e in R[r]]
        for i in range(len(R)):
            if i != r and R[i][c] != 0:
                factor = R[i][c]
                R[i] = [a - factor * b for a, b in zip(R[i], R[r])]
        pivots.append(c)
        r += 1
        if r == len(R):
            break
    return R, pivots


def _rank(M: Mat, cols: int) -> int:
    return len(_rref(M, cols)[1])


def _nullspace(M: Mat, cols: int) -> Mat:
    """A basis (as rows) of ``{v : M v = 0}``, from the free columns of the rref."""
    R, pivots = _rref(M, cols)
    basis = []
    for free in (c for c in range(cols) if c not in pivots):
        v = [Fraction(0)] * cols
        v[free] = Fraction(1)
        for row, p in zip(R, pivots):
            v[p] = -row[free]
        basis.append(v)
    return basis


def _det(M: Mat) -> Fraction:
    """Determinant by elimination (exact)."""
    R = [row[:] for row in M]
    n = len(R)
    det = Fraction(1)
    for c in range(n):
        p = next((i for i in range(c, n) if R[i][c] != 0), None)
        if p is None:
            return Fraction(0)
        if p != c:
            R[c], R[p] = R[p], R[c]
            det = -det
        det *= R[c][c]
        for i in range(c + 1, n):
            if R[i][c] != 0:
                factor = R[i][c] / R[c][c]
                R[i] = [a - factor * b for a, b in zip(R[i], R[c])]
    return det


def _kalman(A: Mat, B: Mat, m: int) -> tuple[Mat, int]:
    """``K = [B, AB, ..., A^{n-1} B]`` (n x n*m) and its number of columns."""
    n = len(A)
    blocks = [B]
    for _ in range(n - 1):
        blocks.append(_matmul(A, blocks[-1], m))
    K = [[e for block in blocks for e in block[i]] for i in range(n)]
    return K, n * m


def _charpoly(A: Mat) -> list[Fraction]:
    """Coefficients of ``det(s I - A)``, highest degree first (Faddeev-LeVerrier)."""
    n = len(A)
    coeffs = [Fraction(1)]
    M = [[Fraction(0)] * n for _ in range(n)]
    for k in range(1, n + 1):
        # M_k = A M_{k-1} + c_{n-k+1} I;  c_{n-k} = -tr(A M_k) / k
        AM = _matmul(A, M, n)
        M = [[AM[i][j] + (coeffs[-1] if i == j else 0) for j in range(n)] for i in range(n)]
        AM = _matmul(A, M, n)
        coeffs.append(-sum((AM[i][i] for i in range(n)), Fraction(0)) / k)
    return coeffs


# -- public API ----------------------------------------------------------------------------------
def exact_state_values(model_A, model_B, states: Sequence[sp.Symbol],
                       point: Mapping) -> tuple[sp.Matrix, sp.Matrix] | None:
    """``(A(x), B(x))`` at an exact state, or None where an entry is not rational.

    Parameters
    ----------
    model_A, model_B : sympy.Matrix
        The state-dependent matrices.
    states : sequence of sympy.Symbol
        The state symbols.
    point : mapping
        State symbol (or its name) to an exact value (a Rational, ``pi/2``, ...).

    Returns
    -------
    tuple of sympy.Matrix or None
        The matrices with rational entries, or None if some entry does not evaluate to a
        rational number (``sin(1/3)``, ``pi**2``): the oracle then cannot judge exactly.
    """
    by_name = {s.name: s for s in states}
    sub = {}
    for key, value in point.items():
        symbol = by_name[key] if isinstance(key, str) else key
        sub[symbol] = sp.sympify(value, rational=True)
    out = []
    for M in (model_A, model_B):
        M = sp.Matrix(M)
        entries = []
        for entry in M:
            value = sp.sympify(entry).xreplace(sub)
            if not value.is_Rational:
                value = sp.expand(value)
            if not value.is_Rational:
                return None
            entries.append(value)
        out.append(sp.Matrix(M.rows, M.cols, entries))
    return out[0], out[1]


def controllable(A, B) -> bool:
    """Kalman rank test: rank ``[B, AB, ..., A^{n-1} B] = n``, exactly over Q.

    Parameters
    ----------
    A : matrix
        n x n rational matrix.
    B : matrix
        n x m rational matrix (m may be 0).

    Returns
    -------
    bool
        True iff (A, B) is controllable (Kalman's rank condition).
    """
    Af = _square(A)
    rows, m, Bf = _shape_and_rows(B)
    if rows != len(Af):
        raise ValueError("A and B have different numbers of rows")
    K, cols = _kalman(Af, Bf, m)
    return _rank(K, cols) == len(Af)


def rank_deficient(A, B) -> bool:
    """The Kalman matrix of (A, B) has rank < n.

    Parameters
    ----------
    A, B : matrix
        Rational matrices, n x n and n x m.

    Returns
    -------
    bool
        ``not controllable(A, B)``.
    """
    return not controllable(A, B)


def uncontrollable_polynomial(A, B) -> list[Fraction]:
    """Characteristic polynomial of the uncontrollable part of (A, B).

    The rows ``w`` with ``w K = 0`` (``K`` the Kalman matrix) form an A-invariant left
    subspace: ``w A K = w [AB, ..., A^n B] = 0`` by Cayley-Hamilton.  With ``L`` a basis of
    it (full row rank, d = n - rank K rows) there is a unique ``Abar`` with
    ``L A = Abar L``; its eigenvalues are exactly the uncontrollable modes (those
    ``lambda`` with a left eigenvector ``w (A - lambda I) = 0, w B = 0``, the PBH test).

    Parameters
    ----------
    A, B : matrix
        Rational matrices, n x n and n x m (m may be 0).

    Returns
    -------
    list of Fraction
        ``det(s I - Abar)``, monic, highest degree first; ``[1]`` when controllable.
    """
    Af = _square(A)
    n = len(Af)
    rows, m, Bf = _shape_and_rows(B)
    if rows != n:
        raise ValueError("A and B have different numbers of rows")
    K, cols = _kalman(Af, Bf, m)
    L = _nullspace(_transpose(K, cols), n)          # rows w with w K = 0
    d = len(L)
    if d == 0:
        return [Fraction(1)]
    LA = _matmul(L, Af, n)
    # Abar L = LA: L has full row rank; on its pivot columns P, L_P is invertible.
    _, pivots = _rref(L, n)
    LP = [[L[i][p] for p in pivots] for i in range(d)]
    LAP = [[LA[i][p] for p in pivots] for i in range(d)]
    # Abar = LAP LP^{-1}: solve LP^T Abar^T = LAP^T column by column via Gauss-Jordan.
    aug = [[LP[j][i] for j in range(d)] + [LAP[r][i] for r in range(d)] for i in range(d)]
    R, piv = _rref(aug, 2 * d)
    if piv[:d] != list(range(d)):
        raise AssertionError("left null basis is not of full row rank")
    Abar_T = [row[d:] for row in R[:d]]             # row j of Abar^T = column j of Abar
    Abar = _transpose(Abar_T, d)
    if _matmul(Abar, L, n) != LA:
        raise AssertionError("the left null space of K is not A-invariant")
    return _charpoly(Abar)


def is_hurwitz(poly) -> bool:
    """Strict Hurwitz stability (every root has Re < 0), by Hurwitz's criterion.

    For ``a0 s^d + a1 s^{d-1} + ... + ad`` with ``a0 > 0``, every root has negative real
    part iff the leading principal minors of the Hurwitz matrix ``H[i, j] = a_{2j - i}``
    (1-based, ``a_k = 0`` outside ``0..d``) are all positive (Hurwitz, 1895).  A root at
    0 or on the imaginary axis makes a minor vanish, so such a polynomial is not Hurwitz.

    Parameters
    ----------
    poly : list of Fraction or sympy.Poly
        Coefficients, highest degree first (leading zeros are dropped).

    Returns
    -------
    bool
        True iff every root lies in the open left half-plane; True for a nonzero constant.
    """
    if isinstance(poly, sp.Poly):
        coeffs = [_fraction(c) for c in poly.all_coeffs()]
    else:
        coeffs = [_fraction(c) for c in poly]
    while coeffs and coeffs[0] == 0:
        coeffs.pop(0)
    if not coeffs:
        raise ValueError("the zero polynomial")
    if coeffs[0] < 0:
        coeffs = [-c for c in coeffs]
    d = len(coeffs) - 1

    def a(k: int) -> Fraction:
        return coeffs[k] if 0 <= k <= d else Fraction(0)

    H = [[a(2 * (j + 1) - (i + 1)) for j in range(d)] for i in range(d)]
    return all(_det([row[:k] for row in H[:k]]) > 0 for k in range(1, d + 1))


def stabilizable(A, B) -> bool:
    """(A, B) is stabilizable: every uncontrollable mode has Re < 0.

    Parameters
    ----------
    A, B : matrix
        Rational matrices, n x n and n x m (m may be 0).

    Returns
    -------
    bool
        ``is_hurwitz(uncontrollable_polynomial(A, B))``.
    """
    return is_hurwitz(uncontrollable_polynomial(A, B))


def row_space_basis(Q) -> sp.Matrix:
    """A rational basis (rows) ``C`` of the row space of ``Q``, so ``ker C = ker Q``.

    Parameters
    ----------
    Q : matrix
        A rational matrix with n columns.

    Returns
    -------
    sympy.Matrix
        r x n, r = rank Q (shape ``(0, n)`` when Q = 0).
    """
    _, n, Qf = _shape_and_rows(Q)
    R, pivots = _rref(Qf, n)
    rows = R[:len(pivots)]
    return sp.Matrix(len(rows), n, [sp.Rational(e.numerator, e.denominator)
                                    for row in rows for e in row])


def detectable(A, Q) -> bool:
    """(A, Q^{1/2}) is detectable: every unobservable mode has Re < 0.

    For Q symmetric positive semidefinite, ``ker Q^{1/2} = ker Q = ker C`` with ``C`` a
    basis of the row space of Q, and the unobservable modes (PBH: ``A v = lambda v``,
    ``C v = 0``) depend only on that kernel.  By duality, (A, C) is detectable iff
    (A^T, C^T) is stabilizable.  Q = 0 gives C with no rows: detectable iff A is Hurwitz.

    Parameters
    ----------
    A : matrix
        n x n rational matrix.
    Q : matrix
        n x n rational symmetric positive semidefinite weight.

    Returns
    -------
    bool
        True iff (A, Q^{1/2}) is detectable.
    """
    Af = _square(A)
    n = len(Af)
    C = row_space_basis(Q)
    if C.cols != n:
        raise ValueError("Q and A have different sizes")
    At = sp.Matrix(n, n, [sp.Rational(Af[j][i].numerator, Af[j][i].denominator)
                          for i in range(n) for j in range(n)])
    return stabilizable(At, C.T)
