r"""Prove :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on a box without expanding
a minor: enclosures of Kalman columns and an interval regularity certificate.

For small dense plants (a cart-pole with the centripetal term in the :math:`\dot\theta`
column, an arm with Coriolis terms in A, a quadrotor at hover) the exact maximal minors
of the Kalman matrix have too many terms to compute, yet the matrix itself is well
conditioned.  This path never forms a minor.

**Enclosure.**  On a box :math:`X` every entry of :math:`A(x)` and :math:`B(x)` is
enclosed by its arb interval extension (:class:`~vehicle_workbench.proofs.intervals.ArbFunction`
of the unexpanded, regularised expression), and the Kalman columns by interval
matrix-vector products, :math:`\mathbf v_{k+1} = \mathbf A\,\mathbf v_k`: each interval
column contains :math:`A(x)^k b_j(x)` for every :math:`x \in X` (inclusion isotonicity).

**Regularity (Rump).**  Let :math:`\mathbf S` be the interval matrix of ``n`` chosen
columns and :math:`C` any real matrix (in practice :math:`C \approx \operatorname{mid}
(\mathbf S)^{-1}`).  If

.. math:: \bigl\| I - C\,\mathbf S \bigr\|_\infty < 1

(the row sums of the magnitudes of the interval matrix :math:`I - C\mathbf S`, computed
with arb and compared certainly), then every :math:`S \in \mathbf S` is nonsingular:
:math:`\|I - CS\| < 1` makes :math:`CS` invertible (Neumann series), hence :math:`S`.
This is the norm form of Rump's criterion :math:`\rho(|I - C\mathbf S|) < 1`
(S. M. Rump, *Verification methods for dense and sparse systems of equations*, 1994;
A. Neumaier, *Interval Methods for Systems of Equations*, 1990, §4.1).  So
:math:`\operatorname{rank} K(x) = n` on all of :math:`X`.

**Columns.**  For one input all ``n`` columns.  For ``m > 1`` the columns are chosen at
the box's centre in Kalman order, :math:`[B, AB, \dots]`: a column is kept when it is
independent of those kept (Gram-Schmidt, relative tolerance :data:`INDEPENDENT`).  The
centre's matrix is evaluated with arb and the choice made in Python floats, so it is the
same on every machine (no BLAS kernel takes part).

**Branch and bound.**  A box that fails the test is halved along the variable, among
those the entries depend on, that is widest relative to the domain; the boxes are
counted against the budget (:class:`~vehicle_workbench.proofs.infra.budget.Budget`),
never timed into the answer.  The result is ``proved`` when every leaf passes, with the
tree of splits and each leaf's columns as the certificate an independent recheck
replays; else ``unknown`` with the certified share of the volume (this path never
refutes).

Examples
--------
>>> import sympy as sp
>>> x1, x2 = sp.symbols("x1 x2", real=True)
>>> A = sp.Matrix([[0, 1], [-sp.cos(x1), -x2 * sp.sin(x1)]]); B = sp.Matrix([[0], [1]])
>>> cert = certify_regular(A, B, (x1, x2), [(-1, 1), (-1, 1)], max_boxes=200)
>>> cert.status, cert.certified_fraction, cert.leaves
('proved', 1.0, 1)
>>> B = sp.Matrix([[0], [x1]])                      # the input gain vanishes at x1 = 0
>>> cert = certify_regular(A, B, (x1, x2), [(-1, 1), (-1, 1)], max_boxes=60)
>>> cert.status, cert.certified_fraction < 1
('unknown', True)
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import flint
import sympy as sp

from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.intervals import ArbFunction, Box, exact_ball, regularize

__all__ = ["RegularityCertificate", "certify_regular", "kalman_label", "INDEPENDENT"]

#: Relative size of the residual below which a centre column counts as dependent on the
#: columns already chosen (Gram-Schmidt in floats).
INDEPENDENT = 1e-8

#: A box narrower than this (relative to the domain, in every dependent variable) is not
#: split further: the criterion cannot pass there (a rank drop, or a hard wrapping).
MIN_RELATIVE_WIDTH = 2.0**-30


def kalman_label(index: int, m: int) -> str:
    """The name of Kalman column ``index`` (``A^k B[:,j]`` with ``index = k m + j``).

    Parameters
    ----------
    index : int
        The column of the Kalman matrix [B, AB, ...], from 0.
    m : int
        The number of inputs.

    Returns
    -------
    str
        ``"B[:,j]"``, ``"A B[:,j]"`` or ``"A^k B[:,j]"``.

    Examples
    --------
    >>> [kalman_label(i, 2) for i in range(5)]
    ['B[:,0]', 'B[:,1]', 'A B[:,0]', 'A B[:,1]', 'A^2 B[:,0]']
    """
    power, j = divmod(index, m)
    return ("" if power == 0 else "A " if power == 1 else f"A^{power} ") + f"B[:,{j}]"


@dataclass(frozen=True)
class RegularityCertificate:
    r"""Outcome of :func:`certify_regular`.

    Attributes
    ----------
    status : str
        ``"proved"`` (every leaf of the tree passes the criterion) or ``"unknown"``.
    certified_fraction : float
        The share of the box's volume (over the states of nonzero width) whose leaves
        pass.
    boxes : int
        Boxes evaluated (each one enclosure of the chosen Kalman columns).
    leaves : int
        Leaves of the tree that pass.
    tree : object
        The certificate a recheck replays from the domain: ``("leaf", columns)`` for a
        box that passes (``columns`` the Kalman column indices, :func:`kalman_label`),
        ``("split", k, mid, left, right)`` for one halved at ``x_k = mid`` (a float,
        exact), ``("open",)`` for one not decided.
    depends : tuple of int
        The variables the entries of A and B depend on (the only ones ever split).
    reason : str
        One sentence on how the status was reached.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> cert = certify_regular(sp.Matrix([[0, 1], [-1, x]]), sp.Matrix([[0], [2 + x]]),
    ...                        (x,), [(-1, 1)])
    >>> cert.status, cert.tree[0], cert.columns_used()
    ('proved', 'leaf', [(0, 1)])
    """

    status: str
    certified_fraction: float
    boxes: int
    leaves: int
    tree: Any = field(repr=False)
    depends: tuple[int, ...] = ()
    reason: str = ""

    def columns_used(self) -> list[tuple[int, ...]]:
        """The distinct column sets of the passing leaves, in first-use order."""
        seen: list[tuple[int, ...]] = []
        stack = [self.tree]
        while stack:
            node = stack.pop()
            if node[0] == "leaf" and tuple(node[1]) not in seen:
                seen.append(tuple(node[1]))
            elif node[0] == "split":
                stack += [node[4], node[3]]
        return seen


#: Operation count up to which an entry is brought to one cancelled fraction.
TIGHT_OPS = 400


def _forms(expr: sp.Expr) -> list[sp.Expr]:
    r"""``expr``, and the same function as one cancelled fraction (functions such as
    ``cos q`` as generators) when that is small: the entry's enclosure is the
    intersection of both.  The cancelled form has fewer repeated occurrences of a
    variable where terms cancel (the ``2 b d cos q2`` of :math:`M_{11}M_{22} - M_{12}^2`
    in an arm's :math:`M(q)^{-1}`), the given one keeps a product such as
    :math:`(x_1 - 1/3)(2 + \cos x_2)` factored."""
    forms = [regularize(expr)]
    if not expr.free_symbols or sp.count_ops(expr) > TIGHT_OPS:
        return forms
    try:
        cancelled = sp.cancel(sp.together(expr))
    except (sp.PolynomialError, NotImplementedError, TypeError, ValueError):
        return forms
    if cancelled != expr and sp.count_ops(cancelled) <= 4 * sp.count_ops(expr):
        forms.append(regularize(cancelled))
    return forms


def _compact(expr: sp.Expr) -> sp.Expr:
    """The smaller of ``expr`` and its cancelled fraction (the one differentiated)."""
    forms = _forms(expr)
    return (
        min(forms[1:], key=sp.count_ops, default=expr)
        if len(forms) > 1 and sp.count_ops(forms[1]) < sp.count_ops(expr)
        else expr
    )


class _Entry:
    """One entry's enclosure over a box: the intersection of its forms' arb extensions."""

    def __init__(self, forms: Sequence[sp.Expr], symbols):
        self.functions = [ArbFunction(f, symbols) for f in forms]

    def __call__(self, balls):
        value = None
        for fn in self.functions:
            v = fn(balls)
            if not v.is_finite():
                continue
            value = v if value is None else value.intersection(v)
        return value if value is not None else self.functions[0](balls)


class _Pair:
    r"""The pair's entries as arb interval extensions, and its Kalman columns on a box.

    A column's enclosure is the intersection of two: the natural one (interval
    matrix-vector products) and the centred (mean-value) form

    .. math:: v_p(X) \subseteq v_p(c) + \sum_k \partial_k v_p(X)\,(X_k - c_k),

    with :math:`\partial_k v_{p+1} = (\partial_k A) v_p + A\,\partial_k v_p` enclosed
    over the box (forward differentiation in interval arithmetic; the derivatives of the
    entries are sympy's, regularised).  The mean value theorem holds along the segment
    from :math:`c` to :math:`x`, inside the box.  The centred form shrinks linearly with
    the box where the natural one does not (a denominator such as
    :math:`M_{11}M_{22} - M_{12}^2` of :math:`M(q)^{-1}`, whose terms cancel).
    """

    def __init__(self, A: sp.MatrixBase, B: sp.MatrixBase, symbols: Sequence[sp.Symbol]):
        self.n, self.m = B.shape
        self.symbols = tuple(symbols)
        A, B = sp.Matrix(A).applyfunc(_compact), sp.Matrix(B).applyfunc(_compact)
        index = {s: k for k, s in enumerate(self.symbols)}
        depends: set[int] = set()
        self.A = self._compile(A, index, depends)
        self.B = self._compile(B, index, depends)
        self.depends = tuple(sorted(depends))
        self.dA: dict[int, list[list]] = {}
        self.dB: dict[int, list[list]] = {}
        try:
            for k in self.depends:
                s = self.symbols[k]
                self.dA[k] = self._compile(A.diff(s), index, set())
                self.dB[k] = self._compile(B.diff(s), index, set())
        except (NotImplementedError, ValueError, TypeError):
            self.dA, self.dB = {}, {}  # an entry without a derivative rule: natural form only

    def _compile(self, M: sp.MatrixBase, index, depends: set[int]) -> list[list]:
        rows = []
        for i in range(M.rows):
            row: list[Any] = []
            for j in range(M.cols):
                expr = M[i, j]
                if not expr.free_symbols and (expr.is_Rational or expr.is_Float):
                    row.append(exact_ball(expr))
                else:
                    depends.update(index[s] for s in expr.free_symbols)
                    row.append(_Entry(_forms(expr), self.symbols))
            rows.append(row)
        return rows

    @staticmethod
    def _value(M: list[list], balls) -> list[list]:
        return [[e(balls) if isinstance(e, _Entry) else e for e in row] for row in M]

    def _times(self, M: list[list], v: list) -> list:
        return [sum((M[i][k] * v[k] for k in range(self.n)), flint.arb(0)) for i in range(self.n)]

    def columns(self, balls, wanted: Sequence[int]) -> list[list]:
        """The interval Kalman columns ``wanted`` over the box (index ``k m + j``)."""
        return [c for c, _ in self._columns(balls, wanted)]

    def _columns(self, balls, wanted: Sequence[int]) -> list[tuple[list, dict[int, list]]]:
        """Each wanted column's enclosure and its derivative enclosures by variable."""
        top = max(wanted) // self.m
        A, B = self._value(self.A, balls), self._value(self.B, balls)
        centre = [flint.arb(b.mid()) for b in balls]
        Ac, Bc = self._value(self.A, centre), self._value(self.B, centre)
        dA = {k: self._value(M, balls) for k, M in self.dA.items()}
        dB = {k: self._value(M, balls) for k, M in self.dB.items()}
        out: dict[int, tuple[list, dict[int, list]]] = {}
        level = [[B[i][j] for i in range(self.n)] for j in range(self.m)]
        at_c = [[Bc[i][j] for i in range(self.n)] for j in range(self.m)]
        slopes = [{k: [dB[k][i][j] for i in range(self.n)] for k in dB} for j in range(self.m)]
        for power in range(top + 1):
            for j in range(self.m):
                enclosure = level[j]
                if slopes[j]:
                    centred = [
                        at_c[j][i]
                        + sum(
                            (slopes[j][k][i] * (balls[k] - centre[k]) for k in slopes[j]),
                            flint.arb(0),
                        )
                        for i in range(self.n)
                    ]
                    enclosure = [
                        a.intersection(b)
                        if a.is_finite() and b.is_finite()
                        else (b if b.is_finite() else a)
                        for a, b in zip(enclosure, centred)
                    ]
                    level[j] = enclosure
                out[power * self.m + j] = (enclosure, slopes[j])
            if power < top:
                slopes = [
                    {
                        k: [
                            a + b
                            for a, b in zip(
                                self._times(dA[k], level[j]), self._times(A, slopes[j][k])
                            )
                        ]
                        for k in slopes[j]
                    }
                    for j in range(self.m)
                ]
                level = [self._times(A, v) for v in level]
                at_c = [self._times(Ac, v) for v in at_c]
        return [out[c] for c in wanted]


def _choose(pair: _Pair, box: Box) -> tuple[int, ...] | None:
    """``n`` independent Kalman columns at the box's centre, in Kalman order (None: the
    centre's Kalman matrix is numerically rank deficient)."""
    n, m = pair.n, pair.m
    centre = [flint.arb(c) for c in box.midpoint()]  # floats are exact balls
    every = list(range(n * m))
    cols = pair.columns(centre, every)
    basis: list[list[float]] = []
    chosen: list[int] = []
    for index, col in zip(every, cols):
        v = [float(e.mid()) for e in col]
        if not all(math.isfinite(x) for x in v):
            return None
        norm = math.sqrt(sum(x * x for x in v))
        if norm == 0.0:
            continue
        r = list(v)
        for q in basis:  # modified Gram-Schmidt, twice for stability
            for _ in range(2):
                dot = sum(a * b for a, b in zip(q, r))
                r = [a - dot * b for a, b in zip(r, q)]
        rest = math.sqrt(sum(x * x for x in r))
        if rest > INDEPENDENT * norm:
            basis.append([x / rest for x in r])
            chosen.append(index)
            if len(chosen) == n:
                return tuple(chosen)
    return None


def regular(columns: list[list]) -> tuple[str, tuple] | None:
    r"""Whether every matrix of the interval matrix with these columns is nonsingular.

    Three sufficient tests in turn: Rump's :math:`\|I - C\mathbf S\|_\infty < 1` with
    :math:`C` the float inverse of the midpoint (``"preconditioned"``), then interval
    Gaussian elimination with sparse (Markowitz) and with complete pivoting
    (``"elimination"``, with its pivot sequence).

    Parameters
    ----------
    columns : list of list of flint.arb
        The ``n`` interval columns of :math:`\mathbf S`.

    Returns
    -------
    (str, tuple) or None
        The test that passed and its data (the ``(row, column)`` pivots of an
        elimination, ``()`` for the preconditioned test); None when none passes (no
        conclusion).

    Examples
    --------
    >>> import flint
    >>> regular([[flint.arb(2, 0.1), flint.arb(0)], [flint.arb(1), flint.arb(3, 0.1)]])
    ('preconditioned', ())
    >>> regular([[flint.arb(1, 1.5), flint.arb(0)], [flint.arb(0), flint.arb(1)]]) is None
    True
    """
    if _preconditioned(columns):
        return "preconditioned", ()
    for sparse in (True, False):
        done, pivots = _elimination(columns, sparse)
        if done >= len(columns):
            return "elimination", pivots
    return None


def _pivot(M, rows, cols, sparse: bool) -> tuple[int, int] | None:
    """The next pivot of the elimination: an entry excluding 0 that creates the least
    fill-in (Markowitz cost: the other entries not exactly 0 in its row times those in its
    column), then the largest mignitude; with ``sparse`` False the largest mignitude alone
    (complete pivoting).  None when every entry left contains 0."""

    def count(line):
        return sum(1 for e in line if e != 0)

    best, at = None, None
    for i in rows:
        row_count = count(M[i][j] for j in cols) - 1
        for j in cols:
            mig = _mignitude(M[i][j])
            if mig <= 0:
                continue
            cost = row_count * (count(M[r][j] for r in rows) - 1) if sparse else 0
            key = (cost, -mig)
            if best is None or key < best:
                best, at = key, (i, j)
    return at


def _preconditioned(columns: list[list]) -> bool:
    r"""Rump's test in norm form, :math:`\|I - C\mathbf S\|_\infty < 1`."""
    n = len(columns)
    S = flint.arb_mat([[columns[j][i] for j in range(n)] for i in range(n)])
    if not all(S[i, j].is_finite() for i in range(n) for j in range(n)):
        return False
    try:
        inverse = S.mid().inv()
    except ZeroDivisionError:
        return False
    C = flint.arb_mat([[float(inverse[i, j].mid()) for j in range(n)] for i in range(n)])
    E = flint.arb_mat([[1 if i == j else 0 for j in range(n)] for i in range(n)]) - C * S
    for i in range(n):
        row = sum((abs(E[i, j]) for j in range(n)), flint.arb(0))
        if not row < 1:
            return False
    return True


def _mignitude(x) -> float:
    r"""A lower bound of :math:`\min |x|` over the ball (0 when it contains 0)."""
    if not x.is_finite() or x.contains(0):
        return 0.0
    return float(abs(x).lower().mid()) * (1 - 2.0**-40)


def quality(columns: list[list]) -> float:
    """How near the box is to passing: the pivots the sparse elimination completes, plus,
    at the step where it stops, the best relative margin ``(|mid| - rad) / (|mid| + rad)``
    of an entry left (in (-1, 1)); ``n`` when it passes."""
    return _elimination(columns, True)[0]


def _elimination(columns: list[list], sparse: bool) -> tuple[float, tuple]:
    r"""Interval Gaussian elimination: how far it gets (``n`` when every pivot excludes
    0, see :func:`quality`) and its pivot sequence.

    For each real :math:`S \in \mathbf S`, elimination with the same pivot sequence
    gives pivots inside the interval pivots (inclusion isotonicity), so
    :math:`\det S = \pm\prod` pivots :math:`\ne 0` (Neumaier 1990, §4.5).  Unlike the
    preconditioned test it keeps exact zeros: a block triangular Kalman matrix
    :math:`[[0, N], [N, YN]]` (a fully actuated arm) needs only :math:`N` nonsingular,
    however much :math:`YN` varies over the box.  Pivots are chosen by the largest
    mignitude, ties by the first position: the same on every machine.
    """
    n = len(columns)
    M = [[columns[j][i] for j in range(n)] for i in range(n)]
    if not all(e.is_finite() for row in M for e in row):
        return -1.0, ()
    rows, cols = list(range(n)), list(range(n))
    pivots: list[tuple[int, int]] = []
    for step in range(n):
        at = _pivot(M, rows, cols, sparse)
        if at is None:
            return step + max(_margin(M[i][j]) for i in rows for j in cols), tuple(pivots)
        pivots.append(at)
        p, q = at
        rows.remove(p)
        cols.remove(q)
        for i in rows:
            if M[i][q] == 0:  # an exact zero: nothing to eliminate
                continue
            factor = M[i][q] / M[p][q]
            for j in cols:
                M[i][j] = M[i][j] - factor * M[p][j]
            M[i][q] = flint.arb(0)
    return float(n), tuple(pivots)


def _margin(x) -> float:
    """``(|mid| - rad) / (|mid| + rad)`` of a ball, -1 when it is not finite."""
    if not x.is_finite():
        return -1.0
    mid, rad = abs(float(x.mid())), float(x.rad())
    return (mid - rad) / (mid + rad) if mid + rad > 0 else -1.0


def certify_regular(
    A: sp.MatrixBase,
    B: sp.MatrixBase,
    symbols: Sequence[sp.Symbol],
    domain: Sequence[tuple[float, float]],
    *,
    max_boxes: int = 2_000,
    budget: Budget | None = None,
) -> RegularityCertificate:
    r"""Prove :math:`\operatorname{rank} K(x) = n` on the box by interval regularity.

    Parameters
    ----------
    A, B : sympy.Matrix
        ``n x n`` and ``n x m`` matrices in ``symbols`` (functions with an arb rule,
        :class:`~vehicle_workbench.proofs.intervals.ArbFunction`; removable quotients are
        regularised here).
    symbols : sequence of sympy.Symbol
        The state variables, in the order of ``domain``.
    domain : sequence of (float, float)
        ``[(low, high), ...]`` per symbol.
    max_boxes : int
        Boxes the branch and bound may evaluate (when ``budget`` is None).
    budget : Budget or None
        The budget charged one box per evaluation; its deadline and box pool stop the
        search (then ``unknown``).

    Returns
    -------
    RegularityCertificate
        ``proved`` with the tree of splits and columns, or ``unknown``.

    Examples
    --------
    A pendulum's pair with the centripetal-like term :math:`x_2\sin x_1` in A (regular on
    one box), and an input gain with a zero in the box (never proved, however many boxes):

    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> A = sp.Matrix([[0, 1], [-sp.cos(x1), -x2 * sp.sin(x1)]])
    >>> certify_regular(A, sp.Matrix([[0], [1]]), (x1, x2), [(-1, 1), (-1, 1)]).status
    'proved'
    >>> certify_regular(A, sp.Matrix([[0], [x1]]), (x1, x2), [(-1, 1), (-1, 1)],
    ...                 max_boxes=100).status
    'unknown'
    """
    if budget is None:
        budget = Budget(None, max_boxes=max_boxes)
    pair = _Pair(A, B, symbols)
    lows = tuple(float(lo) for lo, _ in domain)
    highs = tuple(float(hi) for _, hi in domain)
    widths = [hi - lo for lo, hi in zip(lows, highs)]
    live = [i for i, w in enumerate(widths) if w > 0]
    total = math.prod(widths[i] for i in live)
    scale = tuple(
        widths[i] if i in pair.depends and widths[i] > 0 else 0.0 for i in range(len(widths))
    )
    boxes = leaves = 0
    passed = 0.0
    tests: dict[str, int] = {}
    root: list = [None]
    # largest box first (ties in order of creation): the budget certifies volume broadly
    # instead of digging at one hard spot, and the tree is the same on every run
    order = itertools.count()
    heap: list[tuple[float, int, Box, list, int]] = [(-1.0, next(order), Box(lows, highs), root, 0)]
    while heap:
        _, _, box, slot, at = heapq.heappop(heap)
        if budget.expired():
            slot[at] = ("open",)
            continue
        budget.spend(1)
        boxes += 1
        balls = box.balls()
        chosen = _choose(pair, box)
        test = None if chosen is None else regular(pair.columns(balls, chosen))
        if test is not None:
            slot[at] = ("leaf", chosen, *test)
            tests[test[0]] = tests.get(test[0], 0) + 1
            leaves += 1
            passed += math.prod(box.highs[i] - box.lows[i] for i in live)
            continue
        splittable = [
            i
            for i in pair.depends
            if widths[i] > 0 and box.highs[i] - box.lows[i] > MIN_RELATIVE_WIDTH * widths[i]
        ]
        if not splittable:
            slot[at] = ("open",)
            continue
        k = _split_variable(pair, chosen, splittable, box, scale, budget)
        mid = (box.lows[k] + box.highs[k]) / 2
        left = Box(box.lows, box.highs[:k] + (mid,) + box.highs[k + 1 :])
        right = Box(box.lows[:k] + (mid,) + box.lows[k + 1 :], box.highs)
        node = ["split", k, mid, None, None]
        slot[at] = node
        size = -_relative_volume(left, widths, live)
        heapq.heappush(heap, (size, next(order), left, node, 3))
        heapq.heappush(heap, (size, next(order), right, node, 4))

    def freeze(node):
        if node[0] == "split":
            return ("split", node[1], node[2], freeze(node[3]), freeze(node[4]))
        return node

    tree = freeze(root[0])
    fraction = 1.0 if total == 0 else min(passed / total, 1.0)
    proved = leaves > 0 and _complete(tree)
    if proved:
        sets = RegularityCertificate("proved", 1.0, boxes, leaves, tree).columns_used()
        how = " and ".join(f"{_TESTS[name]} on {count}" for name, count in sorted(tests.items()))
        reason = (
            f"the interval Kalman columns {', '.join(kalman_label(c, pair.m) for c in sets[0])}"
            + (f" (and {len(sets) - 1} other choice(s) of columns)" if len(sets) > 1 else "")
            + f" are nonsingular on all of the domain: {leaves} box(es), {how} "
            "(arb enclosures of the unexpanded entries)"
        )
        return RegularityCertificate("proved", 1.0, boxes, leaves, tree, pair.depends, reason)
    reason = (
        f"the interval regularity test passed on {leaves} of the boxes after {boxes} "
        "evaluations, not on all of the domain"
    )
    return RegularityCertificate("unknown", fraction, boxes, leaves, tree, pair.depends, reason)


#: The regularity tests, for the reason.
_TESTS = {
    "preconditioned": "Rump's test ||I - C S|| < 1",
    "elimination": "interval Gaussian elimination",
}


def _split_variable(pair: _Pair, chosen, splittable, box: Box, scale, budget: Budget) -> int:
    """The variable to halve: the one with the most halves that pass, then the largest
    sum of the halves' :func:`quality`, then the widest relative to the domain.  One trial
    evaluation per half and variable: for a Kalman matrix that is regular by structure
    (an arm's ``[[0, N], [N, YN]]``) the variables of ``N`` matter and those of ``YN`` do
    not, which no width or derivative tells."""

    def relative(i):
        return (box.highs[i] - box.lows[i]) / scale[i]

    if chosen is None or len(splittable) == 1 or budget.expired():
        return max(splittable, key=relative)
    best, pick = None, splittable[0]
    for k in splittable:
        mid = (box.lows[k] + box.highs[k]) / 2
        halves = (
            Box(box.lows, box.highs[:k] + (mid,) + box.highs[k + 1 :]),
            Box(box.lows[:k] + (mid,) + box.lows[k + 1 :], box.highs),
        )
        budget.spend(2)  # the trials are box evaluations too
        scores = [quality(pair.columns(h.balls(), chosen)) for h in halves]
        key = (sum(s >= len(chosen) for s in scores), sum(scores), relative(k))
        if best is None or key > best:
            best, pick = key, k
    return pick


def _relative_volume(box: Box, widths, live) -> float:
    return math.prod((box.highs[i] - box.lows[i]) / widths[i] for i in live)


def _complete(tree) -> bool:
    """Whether every leaf of ``tree`` passed (no ``open`` node)."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if node is None or node[0] == "open":
            return False
        if node[0] == "split":
            stack += [node[3], node[4]]
    return True
