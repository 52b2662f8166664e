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

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp
from sympy.polys.fields import FracElement
from sympy.polys.matrices import DomainMatrix
from sympy.polys.rings import PolyElement

from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator, float_kalman_gap
from vehicle_workbench.proofs.intervals import constant_sign, readable

__all__ = ["Minor", "KalmanMinors", "subsets_at", "kalman_gram_det", "MAX_MINOR_TERMS"]

#: Most monomials the numerator of one exact minor may have, by the a-priori bound of
#: :meth:`KalmanMinors.minor_cost`, before it is computed: ``DomainMatrix.det`` cannot be
#: interrupted, and its time grows with this size (a 6-state chain of cubic springs,
#: bound 5456, takes a second; an 8-state one, bound 487635, up to a minute).
MAX_MINOR_TERMS = 50_000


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
            return (
                f"det[{', '.join(self.columns)}] = {readable(self.expression)} (a nonzero constant)"
            )
        factors = " · ".join(f"({_short(f)})" for f in self.numerator_factors) or "const"
        den = " · ".join(f"({_short(f)})" for f in self.denominator_factors)
        return f"det[{', '.join(self.columns)}] = const · {factors}" + (
            f" / ({den})" if den else ""
        )


def _short(expr: sp.Expr, width: int = 120) -> str:
    text = readable(expr)
    return text if len(text) <= width else text[: width - 3] + "..."


class KalmanMinors(PairEvaluator):
    r"""The pair on its box (:class:`~proofs.controllability._mode_search.PairEvaluator`),
    plus its Kalman columns computed exactly, lazily, and the minors of any ``n`` of them.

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
                if (
                    isinstance(node, sp.Function) or (node.is_Pow and not node.exp.is_Integer)
                ) and node not in atoms:
                    atoms[node] = sp.Dummy(f"g{len(atoms)}")
        self.atoms = atoms
        self.back = {d: a for a, d in atoms.items()}
        joint = DomainMatrix.from_Matrix(self.A.row_join(self.B).xreplace(atoms)).to_field()
        rows = list(range(self.n))
        self.dA = joint.extract(rows, list(range(self.n)))
        self.dB = joint.extract(rows, list(range(self.n, self.n + self.m)))
        self.levels = [self.dB]
        self.labels = [f"B[:,{j}]" for j in range(self.m)]
        self._degrees: tuple[int, int, tuple[int, ...]] | None = None
        #: Column subsets whose minor was not computed because of :meth:`minor_cost`.
        self.too_large: list[tuple[tuple[int, ...], str]] = []

    # -- a-priori size of a minor -------------------------------------------
    def _degree_bounds(self) -> tuple[int, int, tuple[int, ...]]:
        r"""``(generators, degree added per power of A, numerator degree of each B column)``.

        With :math:`A = N/L` over one common denominator (:math:`\deg L` at most the sum
        of the distinct denominators' degrees), :math:`A^k b_j` has numerator degree at
        most :math:`k(\deg N) + \deg b_j`."""
        if self._degrees is None:

            def degrees(matrix: DomainMatrix) -> tuple[list[list[int]], int]:
                nums, dens = [], {}
                for row in matrix.to_list():
                    out = []
                    for e in row:
                        if not isinstance(e, FracElement):  # a constant domain
                            out.append(0)
                            continue
                        numer = e.numer
                        out.append(max((sum(mo) for mo in numer.monoms()), default=0))
                        den = e.denom
                        d = max((sum(mo) for mo in den.monoms()), default=0)
                        if d > 0:
                            dens[den] = d
                    nums.append(out)
                return nums, sum(dens.values())

            a_num, a_den = degrees(self.dA)
            b_num, b_den = degrees(self.dB)
            step = max((max(r, default=0) for r in a_num), default=0) + 2 * a_den
            cols = tuple(
                max((b_num[i][j] for i in range(self.n)), default=0) + 2 * b_den
                for j in range(self.m)
            )
            gens = len(getattr(self.dA.domain, "gens", ()))
            self._degrees = (gens, step, cols)
        return self._degrees

    def minor_cost(self, columns: Sequence[int]) -> str | None:
        r"""Why the exact minor of ``columns`` is too large to compute, or None.

        An a-priori bound from the degrees of :math:`A` and :math:`B` alone (no Kalman
        column is formed): the numerator of the minor has total degree at most
        :math:`D = \sum_j \deg(A^{k_j} b_{i_j})` in :math:`v` generators, so at most
        :math:`\binom{D + v}{v}` monomials; above :data:`MAX_MINOR_TERMS` it is not
        computed.

        Parameters
        ----------
        columns : sequence of int
            ``n`` column indices.

        Returns
        -------
        str or None
            The reason, or None when the minor is affordable.

        Examples
        --------
        >>> import sympy as sp
        >>> x = sp.Symbol("x", real=True)
        >>> km = KalmanMinors(sp.Matrix([[0, 1], [-x**2, 0]]), sp.Matrix([[0], [1]]),
        ...                   (x,), [(-1, 1)])
        >>> km.minor_cost((0, 1)) is None
        True
        """
        gens, step, cols = self._degree_bounds()
        total = sum(step * (c // self.m) + cols[c % self.m] for c in columns)
        if gens == 0 or total == 0:
            return None
        by_degree = math.comb(total + gens, gens)
        if by_degree <= MAX_MINOR_TERMS:
            return None
        # the expansion of the determinant has at most prod_j (terms of column j) terms
        product = 1
        for c in sorted(set(columns), key=lambda c: c // self.m):
            terms = self._column_terms(c)
            product *= terms if terms is not None else MAX_MINOR_TERMS + 1
            if product > MAX_MINOR_TERMS:
                return (
                    f"the exact minor of {len(columns)} Kalman columns could have more "
                    f"than {MAX_MINOR_TERMS} terms (degree {total} in {gens} variables, "
                    f"and the columns' terms multiply past it)"
                )
        return None

    def _column_terms(self, index: int) -> int | None:
        """Terms of Kalman column ``index`` over one denominator, or None when a power of
        :math:`A` below it already has more than :data:`MAX_MINOR_TERMS` (it is then not
        formed)."""
        level, j = divmod(index, self.m)
        while len(self.levels) <= level:
            if _level_terms(self.levels[-1]) > MAX_MINOR_TERMS:
                return None
            self.levels.append(self.dA.matmul(self.levels[-1]))
        column = [row[j] for row in self.levels[level].to_list()]
        return _vector_terms(column)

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
            determinant is identically zero or too large to compute
            (:meth:`minor_cost`; the subset is then listed in :attr:`too_large`).
        """
        cost = self.minor_cost(columns)
        if cost is not None:
            self.too_large.append((tuple(columns), cost))
            return None
        M = DomainMatrix.hstack(*[self.column(c) for c in columns])
        det = M.det()
        if det == M.domain.zero:
            return None
        expr = sp.cancel(M.domain.to_sympy(det))
        num, den = sp.fraction(expr)
        parts = []
        for part in (num, den):
            constant, pieces = sp.factor_list(part)
            kept = []
            # the atoms stood for independent symbols: a piece (or the content) that is
            # a number once they are put back (log 6 - log 2 - log 3) is decided, never
            # assumed nonzero; one not proved nonzero stays a factor, whose enclosure
            # then proves nothing
            for piece in [constant, *(p for p, _mult in pieces)]:
                piece = _tidy(sp.sympify(piece).xreplace(self.back))
                if not piece.is_number:
                    kept.append(piece)
                    continue
                sign = constant_sign(piece)
                if sign == 0:
                    if part is den:
                        return None  # not a determinant at all: a pole everywhere
                    return None  # the determinant is exactly 0
                if sign is None:
                    kept.append(piece)
            parts.append(tuple(kept))
        return Minor(tuple(self.label(c) for c in columns), (num / den).xreplace(self.back), *parts)

    @property
    def n_symbols(self) -> int:
        """The number of state variables (dimensions of the box)."""
        return len(self.symbols)


def _element_terms(e) -> tuple[int, PolyElement | None]:
    """``(terms of the numerator, the denominator or None)`` of a field element."""
    if not isinstance(e, FracElement):
        return (0 if not e else 1), None
    numer, den = e.numer, e.denom
    return len(numer.terms()) if numer else 0, (
        den if len(den.terms()) > 1 or any(den.monoms()[0]) else None
    )


def _vector_terms(entries) -> int:
    """Terms of a vector over one common denominator: the numerators' terms times the
    product of the distinct denominators' terms (an upper bound)."""
    total, dens = 0, {}
    for e in entries:
        t, den = _element_terms(e)
        total += t
        if den is not None:
            dens[den] = len(den.terms())
    return total * math.prod(dens.values())


def _level_terms(level: DomainMatrix) -> int:
    return max((_vector_terms(col) for col in zip(*level.to_list())), default=0)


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
    return tuple(sorted(int(p) for p in piv[: problem.n]))


def kalman_gram_det(A: sp.MatrixBase, B: sp.MatrixBase) -> sp.Expr:
    r""":math:`\det K` (one input) or :math:`\det KK^\top` of the Kalman matrix, exactly.

    Computed in a polynomial fraction field (``DomainMatrix``), every transcendental atom
    (``sin(x1)``, ``sqrt(x2)``) a generator of its own: the determinant is a polynomial
    in the matrix entries, so this is the same function as sympy's expression
    determinant, which expands with ``dotprodsimp`` and takes minutes where this takes
    milliseconds.  The atoms are put back in the result.

    Parameters
    ----------
    A, B : sympy.Matrix
        ``n x n`` and ``n x m``.

    Returns
    -------
    sympy.Expr
        The determinant as a quotient of polynomials in the states and atoms.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> kalman_gram_det(sp.Matrix([[0, 1], [0, 0]]), sp.Matrix([[0], [sp.cos(x)]]))
    -cos(x)**2
    """
    atoms: dict[sp.Expr, sp.Dummy] = {}
    for expr in list(A) + list(B):
        for node in sp.preorder_traversal(expr):
            if (
                isinstance(node, sp.Function) or (node.is_Pow and not node.exp.is_Integer)
            ) and node not in atoms:
                atoms[node] = sp.Dummy(f"g{len(atoms)}")
    n, m = B.shape
    # a polynomial ring where the entries are polynomials (fraction-free Bareiss), the
    # fraction field only where they are not: gcds in the field cost more than Bareiss
    joint = DomainMatrix.from_Matrix(sp.Matrix(A).row_join(sp.Matrix(B)).xreplace(atoms))
    dA = joint.extract(list(range(n)), list(range(n)))
    blocks = [joint.extract(list(range(n)), list(range(n, n + m)))]
    for _ in range(n - 1):
        blocks.append(dA * blocks[-1])
    K = DomainMatrix.hstack(*blocks)
    gram = K if m == 1 else K * K.transpose()
    det = gram.domain.to_sympy(gram.det())
    return det.xreplace({d: a for a, d in atoms.items()})
