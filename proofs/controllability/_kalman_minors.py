r"""Maximal minors of the Kalman matrix :math:`[B, AB, \dots, A^{n-1}B]`, exactly.

Transcendental atoms of :math:`A(x), B(x)` (``sin δ``, ``exp``, a removable quotient such
as a chord slope, ...) become symbols, so every Kalman column is a vector of rational
functions computed in a polynomial fraction field (``DomainMatrix``); a chosen set of
``n`` columns gives a determinant that is factored there and mapped back.  The factors
are what :mod:`proofs.controllability._rank_certificate` proves nonzero by branch and bound.

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x", real=True)
>>> minors = KalmanMinors(sp.Matrix([[0, 1], [-1, 0]]), sp.Matrix([[0], [sp.cos(x)]]),
...                       (x,), [(-1, 1)])
>>> minors.minor((0, 1)).numerator_factors
(cos(x),)
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator, float_kalman_gap

__all__ = ["Minor", "KalmanMinors", "subsets_at"]


@dataclass(frozen=True)
class Minor:
    r"""A maximal minor of the Kalman matrix: its columns, value and distinct factors.

    For ``n`` chosen columns :math:`k_{j_1}, \dots, k_{j_n}` of
    :math:`K(x) = [B, AB, \dots, A^{n-1}B]`, the determinant
    :math:`\det[k_{j_1}, \dots, k_{j_n}](x)` as a rational function, with its
    irreducible non-constant factors (multiplicities dropped).  Wherever every factor
    is nonzero (and finite) the minor is nonzero, so :math:`\operatorname{rank} K(x) = n`
    there: each factor's sign is what the branch and bound proves.

    Attributes
    ----------
    columns : tuple of str
        The labels of the columns, e.g. ``('B[:,0]', 'A B[:,0]')``.
    expression : sympy.Expr
        The determinant, in the original symbols.
    numerator_factors : tuple of sympy.Expr
        The distinct non-constant factors of its numerator.
    denominator_factors : tuple of sympy.Expr
        Those of its denominator (a pole of :math:`A(x)` or :math:`B(x)`).

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> minor = Minor(("B[:,0]", "A B[:,0]"), -(1 + x**2)**2, (x**2 + 1,), ())
    >>> minor.factors
    (x**2 + 1,)
    >>> print(minor)
    det[B[:,0], A B[:,0]] = const · (x**2 + 1)
    """

    columns: tuple[str, ...]
    expression: sp.Expr
    numerator_factors: tuple[sp.Expr, ...]
    denominator_factors: tuple[sp.Expr, ...]

    @property
    def factors(self) -> tuple[sp.Expr, ...]:
        """Numerator then denominator factors: the minor is nonzero where all are."""
        return self.numerator_factors + self.denominator_factors

    def __str__(self) -> str:
        if not self.factors:
            return f"det[{', '.join(self.columns)}] = {self.expression} (a nonzero constant)"
        factors = " · ".join(f"({_short(f)})" for f in self.numerator_factors) or "const"
        den = " · ".join(f"({_short(f)})" for f in self.denominator_factors)
        return f"det[{', '.join(self.columns)}] = const · {factors}" + (
            f" / ({den})" if den else "")


def _short(expr: sp.Expr, width: int = 120) -> str:
    text = str(expr)
    return text if len(text) <= width else text[:width - 3] + "..."


class KalmanMinors(PairEvaluator):
    r"""The pair on its box (:class:`~proofs.controllability._mode_search.PairEvaluator`), plus its Kalman
    columns computed exactly, lazily, and the minors of any ``n`` of them.

    Column ``index = level * m + j`` is :math:`A^{\text{level}} b_j`.  Every
    transcendental atom of :math:`A, B` (``sin x``, ``exp``, a fractional power, a
    :class:`~vehicle_workbench.proofs.intervals.RemovableQuotient`) is replaced by a
    dummy symbol, so the columns live in a field of rational functions and the
    determinants are exact; the atoms are put back in the factors.

    Parameters
    ----------
    A : sympy.Matrix
        The ``n x n`` state matrix :math:`A(x)`.
    B : sympy.Matrix
        The ``n x m`` input matrix :math:`B(x)`.
    symbols : sequence of sympy.Symbol
        The state variables, in the order of ``domain``.
    domain : sequence of (float, float)
        The box, ``[(low, high), ...]`` per symbol.

    Attributes
    ----------
    atoms : dict
        ``{transcendental atom: dummy symbol}``.
    back : dict
        The inverse map.

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> km = KalmanMinors(sp.Matrix([[0, 1], [0, 0]]), sp.Matrix([[0], [1 + x1**2]]),
    ...                   (x1, x2), [(-1, 1), (-1, 1)])
    >>> km.label(0), km.label(1), km.n_symbols
    ('B[:,0]', 'A B[:,0]', 2)
    >>> km.column(1).to_Matrix().T
    Matrix([[x1**2 + 1, 0]])
    >>> minor = km.minor((0, 1))
    >>> minor.expression, minor.numerator_factors
    (-x1**4 - 2*x1**2 - 1, (x1**2 + 1,))
    >>> km.minor((0, 0)) is None                    # a zero determinant
    True
    """

    def __init__(self, A, B, symbols, domain):
        super().__init__(A, B, symbols, domain)
        # transcendental atoms -> symbols, so minors are rational functions
        atoms: dict[sp.Expr, sp.Dummy] = {}
        for expr in list(self.A) + list(self.B):
            for node in sp.preorder_traversal(expr):
                if (isinstance(node, sp.Function) or (node.is_Pow and not node.exp.is_Integer)) \
                        and node not in atoms:
                    atoms[node] = sp.Dummy(f"g{len(atoms)}")
        self.atoms = atoms
        self.back = {d: a for a, d in atoms.items()}
        joint = DomainMatrix.from_Matrix(self.A.row_join(self.B).xreplace(atoms)).to_field()
        rows = list(range(self.n))
        self.dA = joint.extract(rows, list(range(self.n)))
        self.dB = joint.extract(rows, list(range(self.n, self.n + self.m)))
        self.levels = [self.dB]
        self.labels = [f"B[:,{j}]" for j in range(self.m)]

    # -- the Kalman matrix -------------------------------------------------
    def column(self, index: int) -> DomainMatrix:
        r"""Kalman column ``index``, :math:`A^{\lfloor index/m \rfloor} b_{index \bmod m}`.

        Parameters
        ----------
        index : int
            The column of :math:`[B, AB, \dots]`, from 0.

        Returns
        -------
        DomainMatrix
            An ``n x 1`` column over the rational-function field (atoms as dummies).
        """
        level, j = divmod(index, self.m)
        while len(self.levels) <= level:
            self.levels.append(self.dA.matmul(self.levels[-1]))
        return self.levels[level].extract(list(range(self.n)), [j])

    def label(self, index: int) -> str:
        """The name of Kalman column ``index``, such as ``'A^2 B[:,1]'``.

        Parameters
        ----------
        index : int
            The column, from 0.

        Returns
        -------
        str
            The label.
        """
        level, j = divmod(index, self.m)
        power = "" if level == 0 else ("A " if level == 1 else f"A^{level} ")
        return f"{power}B[:,{j}]"

    def minor(self, columns: Sequence[int]) -> Minor | None:
        """The exact determinant of ``n`` Kalman columns, factored.

        Parameters
        ----------
        columns : sequence of int
            ``n`` column indices.

        Returns
        -------
        Minor or None
            The minor with its distinct non-constant factors, or None when the
            determinant is identically zero.
        """
        M = DomainMatrix.hstack(*[self.column(c) for c in columns])
        det = M.det()
        if det == M.domain.zero:
            return None
        expr = sp.cancel(M.domain.to_sympy(det))
        num, den = sp.fraction(expr)
        parts = []
        for part in (num, den):
            _, pieces = sp.factor_list(part)
            kept = []
            for piece, _mult in pieces:
                piece = _tidy(piece.xreplace(self.back))
                if not piece.is_number:
                    kept.append(piece)
            parts.append(tuple(kept))
        return Minor(tuple(self.label(c) for c in columns),
                     (num / den).xreplace(self.back), *parts)

    @property
    def n_symbols(self) -> int:
        """The number of state variables (dimensions of the box)."""
        return len(self.symbols)


def _tidy(factor: sp.Expr) -> sp.Expr:
    """sin^2 + cos^2 -> 1 and the like, for small trigonometric factors."""
    if factor.has(sp.sin, sp.cos) and sp.count_ops(factor) <= 40:
        return sp.trigsimp(factor)
    return factor


def subsets_at(problem: KalmanMinors, x, columns: int | None) -> tuple[int, ...] | None:
    """The n most independent of the first ``columns`` Kalman columns at x (pivoted QR);
    ``None`` columns: the shortest prefix of full rank there."""
    from scipy.linalg import qr

    K = problem.float_kalman(x)
    if not np.all(np.isfinite(K)):
        return None
    if columns is None:
        columns = K.shape[1]
        for level in range(problem.n):
            cols = problem.m * (level + 1)
            if cols >= problem.n and float_kalman_gap(K[:, :cols]) > 1e-9:
                columns = cols
                break
    K = K[:, :columns]
    _, R, piv = qr(K, pivoting=True, mode="economic")
    if abs(R[problem.n - 1, problem.n - 1]) <= 1e-10 * abs(R[0, 0]):
        return None
    return tuple(sorted(int(p) for p in piv[:problem.n]))
