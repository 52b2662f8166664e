r"""Block forcing: colour change where a square block of entries, proved nonsingular on the
box by interval arithmetic, forces several rows at once.

The colour change of :mod:`~vehicle_workbench.proofs.controllability._structural` needs
one column with a single white nonzero entry.  A fully actuated arm has
:math:`B = [0;\ M(q)^{-1}]`: every input column has two or more nonzero entries, the
colour change cannot start, yet the :math:`2 \times 2` block :math:`M(q)^{-1}` is
nonsingular at every state.  The rule below uses the *values* of such a block on the box,
not only its zero pattern.

**Lemma** (block forcing).  Let :math:`M(x)` be the :math:`n \times q` matrix
:math:`[A(x) - \lambda I,\ B(x)]`, some rows black and the others white.  Suppose a set
:math:`R` of :math:`k` white rows and a set :math:`J` of :math:`k` columns satisfy

1. :math:`M_{ij} \equiv 0` (symbolically) for every white row :math:`i \notin R` and
   :math:`j \in J`;
2. the block :math:`M[R, J](x)` is nonsingular at every :math:`x` of the box.

Then every :math:`\eta` with :math:`\eta^\top M(x) = 0` and :math:`\eta_i = 0` on the black
rows also has :math:`\eta_R = 0`, and the rows :math:`R` may be coloured black.
*Proof.*  Column :math:`j \in J` of :math:`\eta^\top M = 0` reads
:math:`\sum_i \eta_i M_{ij} = 0`; the black rows have :math:`\eta_i = 0` and the white
rows outside :math:`R` have :math:`M_{ij} = 0`, so :math:`\eta_R^\top M[R, J](x) = 0`,
and :math:`M[R, J](x)` is invertible.  :math:`\square`
For :math:`k = 1` this is the colour change itself (a ``*`` entry is a nonsingular
:math:`1 \times 1` block).  When the steps blacken every row, :math:`\eta = 0` is the only
left null vector: :math:`M(x)` has full row rank.

**Theorem.**  If block forcing blackens every row of :math:`[A(x),\ B(x)]` (the PBH
matrix at :math:`\lambda = 0`) and of :math:`[A(x) - \lambda I,\ B(x)]` for every
:math:`\lambda \ne 0`, the pair is controllable at every state of the box (PBH).
For :math:`\lambda \ne 0` the zero test 1 is read on the pattern
:math:`[P_A^\times\ P_B]` (a diagonal entry :math:`A_{jj} - \lambda` is never known to be
0), and a block may not contain a diagonal position :math:`(j, j)` of :math:`A`, so that
it does not depend on :math:`\lambda`; the block's nonsingularity is then the same
statement for every :math:`\lambda`.

The block's nonsingularity on the box is
:func:`~vehicle_workbench.proofs.controllability.certify_regular` applied to the pair
:math:`(0_k, M[R, J])`: its Kalman columns are the block's columns, and its certificate
is a tree of boxes on each of which the interval block is regular (Rump's test or
interval Gaussian elimination).  The blocks are tried smallest first, among the supports
of one column or the union of two, up to :data:`MAX_BLOCK` rows; each costs a bounded
number of boxes (:data:`BLOCK_BOXES`), counted, never timed, so the steps found are the
same on every machine.  The answer is "controllable" or "not decided", never
"uncontrollable": a stalled colour change proves nothing about a state-dependent pair.

Examples
--------
A fully actuated two-link arm: :math:`q'' = M(q)^{-1} u` with the inertia of the second
link depending on :math:`\cos q_2`.

>>> import sympy as sp
>>> q1, q2, w1, w2 = sp.symbols("q1 q2 w1 w2", real=True)
>>> Minv = sp.Matrix([[3 + 2 * sp.cos(q2), 1 + sp.cos(q2)], [1 + sp.cos(q2), 1]]).inv()
>>> A = sp.Matrix([[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]])
>>> B = sp.zeros(2, 2).col_join(sp.simplify(Minv))
>>> cert = certify_block_forcing(A, B, (q1, q2, w1, w2), [(-1, 1)] * 4)
>>> cert.status, [s.rows for s in cert.at_zero.steps if len(s.rows) > 1]
('controllable', [(2, 3)])
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Sequence
from dataclasses import dataclass

import flint
import sympy as sp

from vehicle_workbench.proofs.controllability._interval_rank import (
    RegularityCertificate,
    certify_regular,
    regular,
)
from vehicle_workbench.proofs.controllability._structural import (
    CONTROLLABLE,
    NONZERO,
    NOT_DECIDED,
    ZERO,
    ThreeValuedPattern,
    _relaxed,
    three_valued_pattern,
)
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.intervals import ArbFunction, Box, regularize

__all__ = [
    "BlockStep",
    "BlockForcing",
    "BlockForcingCertificate",
    "certify_block_forcing",
    "MAX_BLOCK",
    "BLOCK_BOXES",
]

#: The largest block tried (rows = columns).
MAX_BLOCK = 4

#: Boxes the interval regularity of one block may use.
BLOCK_BOXES = 64

#: Blocks whose regularity is attempted in one forcing run (the rest are not tried).
MAX_ATTEMPTS = 48


@dataclass(frozen=True)
class BlockStep:
    r"""One force: the white rows ``rows`` blackened by the columns ``cols``.

    Attributes
    ----------
    rows, cols : tuple of int
        :math:`R` and :math:`J` of the lemma (``cols`` index :math:`[A\ B]`, inputs from
        ``n``); one row and one column for an ordinary force by a ``*`` entry.
    regularity : RegularityCertificate or None
        The interval proof that the block is nonsingular on the box (None for a single
        ``*`` entry, whose sign the pattern proved).

    Examples
    --------
    >>> BlockStep((1,), (2,), None).rows
    (1,)
    """

    rows: tuple[int, ...]
    cols: tuple[int, ...]
    regularity: RegularityCertificate | None


@dataclass(frozen=True)
class BlockForcing:
    r"""One block-forcing run on :math:`[A\ B]` (``"[A B]"``) or on
    :math:`[A - \lambda I\ B]`, :math:`\lambda \ne 0` (``"[A-lI B]"``).

    Attributes
    ----------
    name : str
        The matrix of the run.
    steps : tuple of BlockStep
        The forces in order.
    unforced : tuple of int
        The rows left white (empty: full row rank at every state of the box).

    Examples
    --------
    >>> BlockForcing("[A B]", (), (0,)).complete
    False
    """

    name: str
    steps: tuple[BlockStep, ...]
    unforced: tuple[int, ...]

    @property
    def complete(self) -> bool:
        """Whether every row was forced."""
        return not self.unforced

    @property
    def blocks(self) -> int:
        """The forces by a block of two or more rows."""
        return sum(len(s.rows) > 1 for s in self.steps)


@dataclass(frozen=True)
class BlockForcingCertificate:
    r"""Controllability of :math:`(A(x), B(x))` on a box by block forcing.

    Attributes
    ----------
    status : str
        ``"controllable"`` (both runs blacken every row) or ``"not decided"``.
    pattern : ThreeValuedPattern
        The zero pattern the runs read (zeros symbolic, ``*`` proved nonzero on the box).
    at_zero, at_nonzero : BlockForcing
        The runs at :math:`\lambda = 0` and :math:`\lambda \ne 0`.
    boxes : int
        Boxes the blocks' regularity proofs evaluated.
    seconds : float
        Wall time (reported, never used to decide).

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> B = sp.Matrix([[2 + x, 1], [1, 2 - x]])        # det = 3 - x**2 > 0 on [-1, 1]
    >>> cert = certify_block_forcing(sp.zeros(2, 2), B, (x,), [(-1, 1)])
    >>> cert.status, cert.at_zero.blocks, cert.at_nonzero.blocks   # -λ forces for λ ≠ 0
    ('controllable', 1, 0)
    """

    status: str
    pattern: ThreeValuedPattern
    at_zero: BlockForcing
    at_nonzero: BlockForcing
    boxes: int
    seconds: float

    @property
    def detail(self) -> str:
        """One sentence on the runs."""
        n = len(self.pattern.a)
        if self.status == CONTROLLABLE:
            sizes = sorted(
                {len(s.rows) for run in (self.at_zero, self.at_nonzero) for s in run.steps} - {1}
            )
            return (
                f"block forcing blackens all {n} rows of [A B] and of [A - λI B] (λ ≠ 0), "
                f"with {self.at_zero.blocks} and {self.at_nonzero.blocks} block(s) of "
                f"{'/'.join(map(str, sizes))} rows proved nonsingular on the domain by "
                f"interval arithmetic ({self.boxes} boxes)"
            )
        failed = self.at_zero if not self.at_zero.complete else self.at_nonzero
        return f"block forcing on {failed.name} leaves rows {list(failed.unforced)} white"


def _supports(pattern: Sequence[str], white: set[int]) -> list[frozenset[int]]:
    """For each column, its white rows with an entry not known to be 0."""
    q = len(pattern[0]) if pattern else 0
    return [frozenset(i for i in white if pattern[i][j] != ZERO) for j in range(q)]


def _candidates(supports: list[frozenset[int]]) -> list[frozenset[int]]:
    """Row sets to try as :math:`R`, smallest first: supports of one column, unions of
    two, of 2 to :data:`MAX_BLOCK` rows (sorted, so the order is reproducible)."""
    found = {s for s in supports if 2 <= len(s) <= MAX_BLOCK}
    nonempty = sorted({s for s in supports if 0 < len(s) <= MAX_BLOCK}, key=sorted)
    for s, t in itertools.combinations(nonempty, 2):
        union = s | t
        if len(union) <= MAX_BLOCK and s & t:
            found.add(union)
    return sorted(found, key=lambda r: (len(r), sorted(r)))


def _regular_at_centre(block: sp.Matrix, states, box) -> bool:
    """Whether the block is regular (as an interval matrix) at the box's centre: a cheap
    filter before the branch and bound, never a proof."""
    centre = [flint.arb((lo + hi) / 2) for lo, hi in box]  # a float is an exact ball
    try:
        columns = [
            [
                ArbFunction(regularize(sp.sympify(block[i, j])), tuple(states))(centre)
                for i in range(block.rows)
            ]
            for j in range(block.cols)
        ]
    except (TypeError, ValueError, ZeroDivisionError, NotImplementedError):
        return True  # no value at the centre: let the interval proof decide
    return regular(columns) is not None


class _Run:
    """Block forcing on one matrix ``M`` (sympy) with pattern ``pattern``."""

    def __init__(self, name, matrix, pattern, n, lam_free, states, box, budget):
        self.name, self.M, self.pattern, self.n = name, matrix, pattern, n
        self.lam_free, self.states, self.box, self.budget = lam_free, states, box, budget
        self.boxes = 0
        self.attempts = 0
        self.tried: set[tuple[tuple[int, ...], tuple[int, ...]]] = set()

    def run(self) -> BlockForcing:
        white = set(range(self.n))
        steps: list[BlockStep] = []
        while white:
            step = self._single(white) or self._block(white)
            if step is None:
                break
            steps.append(step)
            white -= set(step.rows)
        return BlockForcing(self.name, tuple(steps), tuple(sorted(white)))

    def _single(self, white: set[int]) -> BlockStep | None:
        for j, rows in enumerate(_supports(self.pattern, white)):
            if len(rows) == 1:
                (i,) = rows
                if self.pattern[i][j] == NONZERO:
                    return BlockStep((i,), (j,), None)
        return None

    def _allowed(self, j: int, rows: frozenset[int]) -> bool:
        # for lambda != 0 a block holds no diagonal entry A_jj - lambda
        return self.lam_free or j >= self.n or j not in rows

    def _block(self, white: set[int]) -> BlockStep | None:
        supports = _supports(self.pattern, white)
        for rows in _candidates(supports):
            cols = [j for j, s in enumerate(supports) if s and s <= rows and self._allowed(j, rows)]
            k = len(rows)
            for chosen in itertools.combinations(cols, k):
                R = tuple(sorted(rows))
                if (R, chosen) in self.tried:
                    continue
                self.tried.add((R, chosen))
                if self.attempts >= MAX_ATTEMPTS or self.budget.expired():
                    return None
                self.attempts += 1
                cert = self._regular(R, chosen)
                if cert is not None:
                    return BlockStep(R, chosen, cert)
        return None

    def _regular(self, rows, cols) -> RegularityCertificate | None:
        block = sp.Matrix([[self.M[i, j] for j in cols] for i in rows])
        k = len(rows)
        if not _regular_at_centre(block, self.states, self.box):
            return None  # singular at the centre: no box budget spent on it
        child = self.budget.child(max_boxes=BLOCK_BOXES)
        cert = certify_regular(sp.zeros(k, k), block, self.states, self.box, budget=child)
        self.boxes += cert.boxes
        return cert if cert.status == "proved" else None


def certify_block_forcing(
    a_matrix: sp.MatrixBase,
    b_matrix: sp.MatrixBase,
    states: Sequence[sp.Symbol],
    box: Sequence[tuple[float, float]] | Box,
    *,
    pattern: ThreeValuedPattern | None = None,
    budget: Budget | None = None,
) -> BlockForcingCertificate:
    r"""Prove :math:`(A(x), B(x))` controllable on a box by block forcing (the lemma above).

    Parameters
    ----------
    a_matrix : sympy.Matrix
        :math:`A(x)`, ``n x n``.
    b_matrix : sympy.Matrix
        :math:`B(x)`, ``n x m``.
    states : sequence of sympy.Symbol
        The states, in the order of ``box``.
    box : sequence of (float, float) or Box
        One interval per state.
    pattern : ThreeValuedPattern or None
        The pair's three-valued pattern on the box, when already read
        (:func:`~vehicle_workbench.proofs.controllability._structural.three_valued_pattern`).
    budget : Budget or None
        Charged with the boxes of the blocks' regularity proofs; its deadline stops the
        search for blocks (then "not decided").

    Returns
    -------
    BlockForcingCertificate
        The status, both runs and their blocks' certificates.

    Examples
    --------
    Two masses whose inputs are mixed by a state-dependent matrix: no input column has a
    single nonzero entry.

    >>> import sympy as sp
    >>> p1, p2, v1, v2 = sp.symbols("p1 p2 v1 v2", real=True)
    >>> A = sp.Matrix([[0, 0, 1, 0], [0, 0, 0, 1], [-2, 1, 0, 0], [1, -2, 0, 0]])
    >>> B = sp.Matrix([[0, 0], [0, 0], [1, p1], [p2, 1]])
    >>> certify_block_forcing(A, B, (p1, p2, v1, v2), [(-0.5, 0.5)] * 4).status
    'controllable'
    >>> certify_block_forcing(A, B, (p1, p2, v1, v2), [(-2, 2)] * 4).status  # 1 - p1 p2 = 0
    'not decided'
    """
    start = time.perf_counter()
    if budget is None:
        budget = Budget(None)
    states = tuple(states)
    if isinstance(box, Box):
        box = list(zip(box.lows, box.highs, strict=True))
    box = [(float(lo), float(hi)) for lo, hi in box]
    A, B = sp.Matrix(a_matrix), sp.Matrix(b_matrix)
    n = A.shape[0]
    if pattern is None:
        pattern = three_valued_pattern(A, B, states, box)
    M = A.row_join(B)
    rows = tuple(ra + rb for ra, rb in zip(pattern.a, pattern.b, strict=True))
    relaxed = tuple(ra + rb for ra, rb in zip(_relaxed(pattern.a), pattern.b, strict=True))
    zero = _Run("[A B]", M, rows, n, True, states, box, budget)
    at_zero = zero.run()
    nonzero = _Run("[A-lI B]", M, relaxed, n, False, states, box, budget)
    skipped = BlockForcing("[A-lI B]", (), tuple(range(n)))
    at_nonzero = nonzero.run() if at_zero.complete else skipped
    status = CONTROLLABLE if at_zero.complete and at_nonzero.complete else NOT_DECIDED
    return BlockForcingCertificate(
        status,
        pattern,
        at_zero,
        at_nonzero,
        zero.boxes + nonzero.boxes,
        time.perf_counter() - start,
    )
