r"""A constant uncontrollable subspace of a state-dependent pair, and stabilizability from it.

Many plants that are not controllable have an uncontrollable part that does not depend
on the state: a decoupled subsystem that no input reaches, a conserved quantity, a mode
of the kinematics.  Its left eigenvectors are then explicit and the same at every state,
and stabilizability is decided by that part alone, with no search.

**Decomposition.**  Write every entry as a sum of terms, a rational coefficient times a
function of the state, and collect the coefficients of each function:
:math:`A(x) = \sum_k A_k\,\varphi_k(x)`, :math:`B(x) = \sum_l B_l\,\psi_l(x)` with
constant rational :math:`A_k, B_l` (the :math:`\varphi_k` need not be independent: the
conditions below are then only sufficient, which is all that is used).  Let :math:`V` be
the smallest subspace of :math:`\mathbb Q^n` that contains the columns of every
:math:`B_l` and is invariant under every :math:`A_k` (a Krylov space of the family,
computed exactly).  Then :math:`B(x)` has its columns in :math:`V` and
:math:`A(x)V \subseteq V` at every state.

**Lemma.**  With :math:`T = [V_b\ \ W_c]` (a basis of :math:`V`, completed by unit
vectors) and :math:`r = \dim V`,

.. math:: T^{-1} A(x) T = \begin{bmatrix} A_{11}(x) & A_{12}(x) \\ 0 & A_{22}(x)
          \end{bmatrix}, \qquad T^{-1} B(x) = \begin{bmatrix} B_1(x) \\ 0 \end{bmatrix}

at every state, and :math:`(A(x), B(x))` is stabilizable iff :math:`A_{22}(x)` is
Hurwitz and :math:`(A_{11}(x), B_1(x))` is stabilizable.  *Proof.*  PBH in the new
coordinates: for :math:`\operatorname{Re}\lambda \ge 0`,
:math:`[T^{-1}AT - \lambda I,\ T^{-1}B]` has full row rank iff :math:`\lambda` is not an
eigenvalue of :math:`A_{22}` (the last :math:`n - r` rows are
:math:`[0,\ A_{22} - \lambda I,\ 0]`) and :math:`[A_{11} - \lambda I,\ B_1]` has full
row rank.  :math:`\square`  Each eigenvalue of :math:`A_{22}(x)` is an uncontrollable
mode at :math:`x`, with the left eigenvector :math:`\eta^\top W` (:math:`W` the last rows
of :math:`T^{-1}`), :math:`\eta^\top W B(x) = 0`.

**Hurwitz on the box.**  :math:`A_{22}(x)` is Hurwitz iff the Hurwitz determinants
:math:`\Delta_1, \dots, \Delta_{n-r}` of :math:`\det(sI - A_{22}(x))` are all positive
(Routh-Hurwitz); each is proved positive on the box by
:func:`~vehicle_workbench.proofs.intervals.certify_sign`, and a box proved to make one
of them negative, or a certified zero, is a state where a lost mode has
:math:`\operatorname{Re}\lambda \ge 0`: not stabilizable there.

Examples
--------
A decoupled third state that no input reaches, with a state-dependent rate:

>>> import sympy as sp
>>> x1, x2, x3 = sp.symbols("x1 x2 x3", real=True)
>>> A = sp.Matrix([[0, 1, 0], [sp.sin(x1), 0, x3], [0, 0, -1 - x1**2]])
>>> B = sp.Matrix([0, 1, 0])
>>> split = constant_invariant_split(A, B)
>>> split.rank, split.A22
(2, Matrix([[-x1**2 - 1]]))
>>> certify_hurwitz(split.A22, (x1, x2, x3), [(-1, 1)] * 3).status
'proved'
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from vehicle_workbench.proofs.infra.growth import symbolic_cost
from vehicle_workbench.proofs.intervals import certify_sign, constant_sign

__all__ = [
    "InvariantSplit",
    "constant_invariant_split",
    "hurwitz_conditions",
    "HurwitzOnBox",
    "certify_hurwitz",
    "LeftNullSplit",
    "left_null_split",
]

#: Operation count of an entry up to which it is expanded into terms (a larger entry is
#: kept whole as one term, which is still sound).
EXPAND_OPS = 400


@dataclass(frozen=True)
class InvariantSplit:
    r"""The block triangular form of the pair by a constant rational change of basis.

    Attributes
    ----------
    T : sympy.Matrix
        The exact rational basis :math:`[V_b\ W_c]`; :math:`r` first columns span
        :math:`V`.
    rank : int
        :math:`r = \dim V` (the states the inputs can reach, at most).
    A11, A12, A22, B1 : sympy.Matrix
        The blocks of :math:`T^{-1}AT` and :math:`T^{-1}B`, functions of the state.
    terms : int
        The functions :math:`\varphi_k, \psi_l` of the decomposition.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> s = constant_invariant_split(sp.Matrix([[x, 0], [0, 2]]), sp.Matrix([1, 0]))
    >>> s.rank, s.A22, s.B1
    (1, Matrix([[2]]), Matrix([[1]]))
    """

    T: sp.Matrix
    rank: int
    A11: sp.Matrix
    A12: sp.Matrix
    A22: sp.Matrix
    B1: sp.Matrix
    terms: int


def _coefficients(M: sp.MatrixBase) -> dict[sp.Expr, sp.Matrix]:
    r""":math:`M(x) = \sum_k M_k \varphi_k(x)`: the rational coefficient matrix of each
    function (``1`` for the constant part)."""
    out: dict[sp.Expr, sp.Matrix] = {}
    for i in range(M.rows):
        for j in range(M.cols):
            e = sp.sympify(M[i, j])
            if e == 0:
                continue
            if sp.count_ops(e) <= EXPAND_OPS:
                e = sp.expand(e)
            for term in sp.Add.make_args(e):
                coeff, rest = term.as_coeff_Mul()
                if not coeff.is_Rational:
                    coeff, rest = sp.Integer(1), term
                key = sp.Integer(1) if rest == 1 else rest
                if key not in out:
                    out[key] = sp.zeros(M.rows, M.cols)
                out[key][i, j] += coeff
    return {k: v for k, v in out.items() if any(c != 0 for c in v)}


def _span(vectors: list[sp.Matrix], n: int) -> list[sp.Matrix]:
    """A basis (exact, reduced) of the span of the vectors."""
    if not vectors:
        return []
    M = sp.Matrix.hstack(*vectors)
    return M.columnspace()


def constant_invariant_split(A: sp.MatrixBase, B: sp.MatrixBase) -> InvariantSplit | None:
    r"""The split of the lemma, when the family's Krylov space :math:`V` is not everything.

    Parameters
    ----------
    A, B : sympy.Matrix
        :math:`A(x)` (``n x n``) and :math:`B(x)` (``n x m``).

    Returns
    -------
    InvariantSplit or None
        None when :math:`V = \mathbb Q^n` (no constant uncontrollable subspace) or an
        entry has a coefficient that is not rational.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> constant_invariant_split(sp.Matrix([[0, 1], [x, 0]]), sp.Matrix([0, 1])) is None
    True
    """
    A, B = sp.Matrix(A), sp.Matrix(B)
    n = A.rows
    a_terms, b_terms = _coefficients(A), _coefficients(B)
    basis = _span([M[:, j] for M in b_terms.values() for j in range(M.cols)], n)
    while True:
        grown = _span(basis + [Ak * v for Ak in a_terms.values() for v in basis], n)
        if len(grown) == len(basis):
            break
        basis = grown
    r = len(basis)
    if r == n:
        return None
    columns = list(basis)
    for i in range(n):
        e = sp.zeros(n, 1)
        e[i] = 1
        if len(_span(columns + [e], n)) > len(columns):
            columns.append(e)
    T = sp.Matrix.hstack(*columns)
    Ti = T.inv()
    At = sp.zeros(n, n)
    for key, Ak in a_terms.items():
        At += (Ti * Ak * T) * key
    Bt = sp.zeros(n, B.cols)
    for key, Bl in b_terms.items():
        Bt += (Ti * Bl) * key
    if any(e != 0 for e in At[r:, :r]) or any(e != 0 for e in Bt[r:, :]):
        return None  # cannot happen for an invariant V; never report a wrong split
    return InvariantSplit(
        T, r, At[:r, :r], At[:r, r:], At[r:, r:], Bt[:r, :], len(a_terms) + len(b_terms)
    )


def hurwitz_conditions(M: sp.MatrixBase) -> list[sp.Expr]:
    r"""The Hurwitz determinants :math:`\Delta_1, \dots, \Delta_k` of
    :math:`\det(sI - M)`: all positive iff :math:`M` is Hurwitz.

    Parameters
    ----------
    M : sympy.Matrix
        A square matrix, possibly of symbols.

    Returns
    -------
    list of sympy.Expr
        The determinants, symbolic.

    Examples
    --------
    >>> import sympy as sp
    >>> a = sp.Symbol("a")
    >>> hurwitz_conditions(sp.Matrix([[0, 1], [-2, a]]))
    [-a, -2*a]
    """
    M = sp.Matrix(M)
    k = M.rows
    # det(sI - M) by Berkowitz: sympy's charpoly sorts factors of symbolic entries
    # (TypeError on "-cos(x1) < 0")
    s = sp.Dummy("s")
    coeffs = sp.Poly(sp.expand((s * sp.eye(k) - M).det(method="berkowitz")), s).all_coeffs()

    def c(i: int):
        return coeffs[i] if 0 <= i <= k else 0

    H = sp.Matrix(k, k, lambda i, j: c(2 * j - i + 1))
    return [sp.expand(H[:d, :d].det(method="berkowitz")) for d in range(1, k + 1)]


@dataclass(frozen=True)
class HurwitzOnBox:
    r"""Whether a matrix function is Hurwitz at every state of a box.

    Attributes
    ----------
    status : str
        ``"proved"`` (every Hurwitz determinant proved positive), ``"refuted"`` (one is
        proved :math:`\le 0` at ``point``) or ``"unknown"``.
    conditions : tuple of sympy.Expr
        The Hurwitz determinants.
    point : dict of str to float or None
        A state where the matrix is not Hurwitz (``refuted``).
    why : str
        One sentence.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> certify_hurwitz(sp.Matrix([[x]]), (x,), [(-1, 1)]).status
    'refuted'
    """

    status: str
    conditions: tuple[sp.Expr, ...]
    point: dict[str, float] | None
    why: str


def certify_hurwitz(
    M: sp.MatrixBase,
    states: Sequence[sp.Symbol],
    box: Sequence[tuple[float, float]],
    *,
    max_boxes: int = 2000,
    time_limit: float | None = 5.0,
) -> HurwitzOnBox:
    r"""Prove :math:`M(x)` Hurwitz on the box, or find a state where it is not.

    Parameters
    ----------
    M : sympy.Matrix
        The square matrix function.
    states : sequence of sympy.Symbol
        The states, in the order of ``box``.
    box : sequence of (float, float)
        One interval per state.
    max_boxes : int
        Branch and bound budget of each determinant's sign.
    time_limit : float or None
        Seconds for each determinant's sign.

    Returns
    -------
    HurwitzOnBox
        The status, the conditions and, when refuted, the state.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> certify_hurwitz(sp.Matrix([[-1, x], [0, -2 - x**2]]), (x,), [(-1, 1)]).status
    'proved'
    """
    states = tuple(states)
    names = tuple(str(s) for s in states)
    try:
        conditions = tuple(hurwitz_conditions(M))
    except (TypeError, ValueError, NotImplementedError, sp.PolynomialError) as error:
        return HurwitzOnBox("unknown", (), None, f"no Hurwitz determinants ({error})")
    centre = {n: (lo + hi) / 2 for n, (lo, hi) in zip(names, box, strict=True)}
    for k, delta in enumerate(conditions, start=1):
        own = [s for s in states if s in delta.free_symbols]
        if not own:
            value = sp.sympify(delta)
            sign = constant_sign(value)  # exact: arb, and 0 only when proved 0
            if sign == 1:
                continue
            if sign in (0, -1):
                return HurwitzOnBox(
                    "refuted",
                    conditions,
                    centre,
                    f"the Hurwitz determinant Δ{k} = {value} is not positive (at every state)",
                )
            return HurwitzOnBox("unknown", conditions, None, f"the sign of Δ{k} is not decided")
        sub = [box[states.index(s)] for s in own]
        cert = certify_sign(delta, own, sub, max_boxes=max_boxes, time_limit=time_limit)
        if cert.sign == 1:
            continue
        # a state where the determinant is <= 0 for certain: inside a box proved
        # negative, or a zero where its value is the exact ball 0 (a bracketed zero's
        # midpoint is only near the zero, where the sign may still be positive)
        point = None
        negative = [b for b, sign in cert.proved_boxes if sign == -1]
        exact_zeros = [z for z in cert.zeros if z.bracket is None]
        if negative:
            point = dict(zip(cert.names, negative[0].midpoint(), strict=True))
        elif exact_zeros:
            point = dict(exact_zeros[0].point)
        if point is not None:
            state = {**centre, **{k_: float(v) for k_, v in point.items()}}
            return HurwitzOnBox(
                "refuted",
                conditions,
                state,
                f"the Hurwitz determinant Δ{k} = {delta} is ≤ 0 there "
                "(arb branch and bound: a box where it is negative, or a certified zero)",
            )
        return HurwitzOnBox(
            "unknown", conditions, None, f"the sign of Δ{k} = {delta} is not decided on the box"
        )
    return HurwitzOnBox(
        "proved",
        conditions,
        None,
        f"its {len(conditions)} Hurwitz determinant(s) are positive on the box "
        "(arb branch and bound)",
    )


# ---------------------------------------------------------------- rational left null space


@dataclass(frozen=True)
class LeftNullSplit:
    r"""The uncontrollable part of a pair whose Kalman matrix has the same rank :math:`r < n`
    at every state, from a left null basis rational in the state.

    With :math:`K_r` the Kalman columns ``columns`` and :math:`M = K_r[I, :]` the
    :math:`r \times r` block of rows ``rows`` (:math:`J` the other rows), the rows of
    :math:`N = [-K_r[J, :]\,M^{-1} \mid I]` (columns ordered as the states) are a basis of
    the left null space of :math:`K(x)` wherever :math:`\det M \ne 0`, when
    :math:`N K \equiv 0`.  That space is invariant (:math:`\eta^\top K = 0 \Rightarrow
    \eta^\top A K = 0`, Cayley-Hamilton), so :math:`N A = \bar A N`, and since
    :math:`N[:, J] = I`, :math:`\bar A(x) = (N A)[:, J]`: its eigenvalues are the
    uncontrollable modes at :math:`x`, all of them (the rank is exactly :math:`r`).

    Attributes
    ----------
    columns : tuple of int
        The Kalman column indices of :math:`K_r` (``k m + j`` is :math:`A^k b_j`).
    rows : tuple of int
        :math:`I`.
    det : sympy.Expr
        :math:`\det M`, to be nonzero on the box.
    lost : sympy.Matrix
        :math:`\bar A(x)`, :math:`(n - r) \times (n - r)`.

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> s = left_null_split(-sp.eye(2), sp.Matrix([1, x1]), (x1, x2), [(1, 2), (-1, 1)])
    >>> s.columns, s.lost                       # left null vector (x1, -1) up to scale
    ((0,), Matrix([[-1]]))
    """

    columns: tuple[int, ...]
    rows: tuple[int, ...]
    det: sp.Expr
    lost: sp.Matrix


#: Most states (and most operations of an entry of A or B) for the symbolic Kalman matrix,
#: and most operations of an entry of N K proved 0.
LEFT_NULL_STATES, LEFT_NULL_OPS, NULL_CHECK_OPS = 6, 200, 4000


def _pivots_at(K: sp.Matrix, point: dict, n_cols: int) -> tuple[list[int], list[int]]:
    """Columns (Kalman order) and rows of a maximal nonsingular block of ``K`` at the
    point, by Gaussian elimination at 50 digits (mpmath: no BLAS, the same everywhere)."""
    import mpmath

    with mpmath.workdps(50):
        values = [
            [mpmath.mpf(sp.N(K[i, j].xreplace(point), 50)) for j in range(n_cols)]
            for i in range(K.rows)
        ]
        cols: list[int] = []
        rows: list[int] = []
        basis: list[list] = []  # reduced columns
        for j in range(n_cols):
            v = [values[i][j] for i in range(K.rows)]
            for piv_row, b in zip(rows, basis, strict=True):
                factor = v[piv_row] / b[piv_row]
                v = [a - factor * c for a, c in zip(v, b, strict=True)]
            scale = max((abs(values[i][j]) for i in range(K.rows)), default=0)
            best = max(range(K.rows), key=lambda i: abs(v[i]))
            if scale > 0 and abs(v[best]) > mpmath.mpf(10) ** -30 * scale:
                cols.append(j)
                rows.append(best)
                basis.append(v)
    return cols, rows


def left_null_split(
    A: sp.MatrixBase,
    B: sp.MatrixBase,
    states: Sequence[sp.Symbol],
    box: Sequence[tuple[float, float]],
) -> LeftNullSplit | None:
    r"""The :class:`LeftNullSplit` of a pair whose Kalman rank is generically :math:`r < n`.

    The rank and the block are chosen at a fixed interior state (50-digit elimination);
    what makes it a split is symbolic: :math:`N K \equiv 0` (every entry proved the zero
    function).  Whether :math:`\det M \ne 0` and :math:`\bar A` is Hurwitz on the box is
    for the caller to prove.

    Parameters
    ----------
    A, B : sympy.Matrix
        :math:`A(x)` and :math:`B(x)`.
    states : sequence of sympy.Symbol
        The states, in the order of ``box``.
    box : sequence of (float, float)
        One interval per state.

    Returns
    -------
    LeftNullSplit or None
        None when the pair is generically controllable, too large for the symbolic
        Kalman matrix (:data:`LEFT_NULL_STATES`, :data:`LEFT_NULL_OPS`), or the rows of
        :math:`N` are not proved to annihilate :math:`K`.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> left_null_split(sp.Matrix([[0, 1], [x, 0]]), sp.Matrix([0, 1]), (x,), [(1, 2)]) is None
    True
    """
    from vehicle_workbench.proofs.intervals import is_identically_zero

    A, B = sp.Matrix(A), sp.Matrix(B)
    n, m = B.shape
    if n > LEFT_NULL_STATES or any(sp.count_ops(e) > LEFT_NULL_OPS for e in list(A) + list(B)):
        return None
    blocks, block = [B], B
    for _ in range(n - 1):
        block = A * block
        blocks.append(block)
    K = sp.Matrix.hstack(*blocks)
    if symbolic_cost(K) is not None:
        return None  # sympy's steps below cannot be interrupted: only small Kalman matrices
    # an interior state away from the box's symmetric points (where ranks drop by accident)
    point = {
        s: sp.Rational(lo + (hi - lo) * w).limit_denominator(10**6)
        for s, (lo, hi), w in zip(states, box, _WEIGHTS * len(states), strict=False)
    }
    cols, rows = _pivots_at(K, point, n * m)
    r = len(cols)
    if r == n or r == 0:
        return None
    Kr = K[:, cols]
    M = Kr[rows, :]
    J = [i for i in range(n) if i not in rows]
    det = sp.factor(sp.cancel(M.det(method="berkowitz")))
    if det == 0:
        return None
    X = -Kr[J, :] * M.adjugate() / det
    N = sp.zeros(len(J), n)
    for a, i in enumerate(rows):
        for b in range(len(J)):
            N[b, i] = X[b, a]
    for b, j in enumerate(J):
        N[b, j] = 1
    for e in N * K:
        if sp.count_ops(e) > NULL_CHECK_OPS or not is_identically_zero(sp.cancel(sp.together(e))):
            return None
    lost = (N * A)[:, J].applyfunc(lambda e: sp.factor(sp.cancel(sp.together(e))))
    return LeftNullSplit(tuple(cols), tuple(rows), det, lost)


#: Relative positions of the state where the rank and the block are chosen.
_WEIGHTS = (0.5 + 0.1234, 0.5 - 0.2718, 0.5 + 0.3141, 0.5 - 0.1414, 0.5 + 0.0577, 0.5 - 0.4142)
