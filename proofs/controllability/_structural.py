r"""Strong structural controllability: a proof from the zero pattern of (A(x), B(x)) alone.

A chain of masses and springs is controllable for *every* nonzero value of its
couplings; its Kalman matrix is hopelessly ill conditioned and its exact minors stop
finishing at 8-10 states, but its zero pattern settles the question in linear time.

Three-valued patterns
---------------------
A *pattern* is a matrix :math:`P` over :math:`\{0, *, ?\}`.  A *realisation* of
:math:`P` is a matrix :math:`M` of the same shape with :math:`M_{ij} = 0` where
:math:`P_{ij} = 0`, :math:`M_{ij} \ne 0` where :math:`P_{ij} = *`, and :math:`M_{ij}`
arbitrary (zero included) where :math:`P_{ij} = ?`; the entries are independent, and
diagonal entries of :math:`A` (loops) are entries like the others.  The pair of
patterns :math:`(P_A, P_B)` is *strongly structurally controllable* (SSC) when every
realisation :math:`(A, B)` is controllable.

:func:`three_valued_pattern` reads the pattern of a state-dependent pair off a box
:math:`X`: an entry is ``0`` when it is symbolically 0 (expand, one denominator, a
simplify bounded in size:
:func:`~vehicle_workbench.proofs.intervals._removable.is_identically_zero`), ``*``
when it is a nonzero constant (an arb ball excluding 0) or when
:func:`~vehicle_workbench.proofs.intervals._sign.certify_sign` proves its sign on the
box of its own variables, and ``?`` otherwise.  At every :math:`x \in X` the pair
:math:`(A(x), B(x))` is then a realisation, so SSC of the pattern proves controllability
at every state of the box (:func:`certify_structurally_controllable`).

The criterion
-------------
*Colour change.*  Colour the rows of an :math:`n \times q` pattern :math:`P` white.  A
column :math:`j` *forces* row :math:`i` when :math:`P_{ij} = *`, row :math:`i` is white,
and every other white row :math:`k` has :math:`P_{kj} = 0`; forced rows turn black.  The
final black set does not depend on the order of the forces.

**Lemma** (full row rank of every realisation; Hershkowitz and Schneider 1993,
"Ranks of zero patterns and sign patterns", for the zero/nonzero case).  Every complex
realisation of :math:`P` has rank :math:`n` iff the colour change blackens every row.
*Proof.*  If :math:`\eta^T M = 0`, column :math:`j` gives :math:`\eta_i M_{ij} = 0` for
the one white row it forces, so :math:`\eta` vanishes on the black rows by induction.
Conversely, if the rows :math:`W \neq \emptyset` stay white, every column has among its
nonzero entries in :math:`W` either none, or exactly one and it is ``?``, or at least two;
values making :math:`\sum_{i \in W} M_{ij} = 0` exist in each case, and
:math:`\mathbf 1_W^T M = 0` for that real realisation.

**Theorem** (Jarczyk, Svaricek and Alt 2011, "Strong structural controllability of
linear systems revisited", CDC-ECC; in graph form, zero forcing sets of a directed graph
allowing loops, Trefois and Delvenne 2015, Linear Algebra Appl. 484; for a free diagonal
and :math:`B` made of distinct unit columns it is Monshizadeh, Zhang and Camlibel 2014,
IEEE TAC 59(9): the input nodes form a zero forcing set; the problem is Mayeda and
Yamada's 1979).  Let :math:`P_A^\times` be :math:`P_A` with its diagonal changed by
:math:`0 \to *`, :math:`* \to ?`, :math:`? \to ?`.  Then :math:`(P_A, P_B)` is SSC iff
colour change blackens every row of **both** :math:`[P_A\ P_B]` and
:math:`[P_A^\times\ P_B]`.
*Proof.*  By the PBH test, :math:`(A, B)` is controllable iff
:math:`\operatorname{rank}[A - \lambda I, B] = n` for all :math:`\lambda \in \mathbb C`.
For :math:`\lambda = 0` this matrix is a realisation of :math:`[P_A\ P_B]`; for
:math:`\lambda \neq 0` it is a complex realisation of :math:`[P_A^\times\ P_B]`
(:math:`0 - \lambda \ne 0`; :math:`A_{jj} - \lambda` may vanish), and the lemma gives
sufficiency.  Necessity is constructive: when a test stalls with white rows :math:`W`,
:func:`strong_structural_controllability` builds a rational realisation with left
eigenvector :math:`\eta = \mathbf 1_W`, :math:`\eta^T A = \lambda\eta^T`,
:math:`\eta^T B = 0`, at :math:`\lambda = 0` or :math:`\lambda = 1` (where the diagonal
entries of :math:`A - I` are :math:`-1` for a ``0``, anything but :math:`-1` for a ``*``),
and checks it exactly (:meth:`PatternWitness.check`) before answering "uncontrollable".

The inputs are extra columns of :math:`[P_A\ P_B]`: an input column is an extra node,
black from the start, that forces its one white neighbour.  ``?`` entries are exactly
what they say (any real value, independently), so for the pattern the answer is exact:
"controllable" (with a replayable forcing sequence, :meth:`Forcing.replay`) or
"uncontrollable" (with a checked witness), and "not decided" only if a witness failed its
own exact check.  For a state-dependent pair the entries are correlated functions of
:math:`x`, so a pattern that is not SSC proves nothing about the pair: there the answer
is "controllable" or "not decided", never "uncontrollable".

Examples
--------
>>> v = strong_structural_controllability(["0*", "0*"], ["0", "*"])
>>> v.status                     # x1' = a x2, x2' = b x2 + c u
'controllable'
>>> strong_structural_controllability(["?0", "*?"], ["0", "*"]).status
'uncontrollable'
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import sympy as sp

from vehicle_workbench.proofs.intervals import (
    ArbFunction,
    Box,
    certify_sign,
    is_identically_zero,
    readable,
    regularize,
)

__all__ = [
    "EntryClass",
    "ThreeValuedPattern",
    "three_valued_pattern",
    "Forcing",
    "PatternWitness",
    "StrongStructuralVerdict",
    "strong_structural_controllability",
    "StructuralCertificate",
    "certify_structurally_controllable",
]

ZERO, NONZERO, ANY = "0", "*", "?"
_SYMBOLS = (ZERO, NONZERO, ANY)

CONTROLLABLE = "controllable"
UNCONTROLLABLE = "uncontrollable"
NOT_DECIDED = "not decided"


# --------------------------------------------------------------------------- patterns


@dataclass(frozen=True)
class EntryClass:
    """How one entry of :math:`A(x)` or :math:`B(x)` was classified over the box.

    Attributes
    ----------
    matrix : str
        ``"A"`` or ``"B"``.
    row, col : int
        The entry's position.
    value : str
        ``"0"`` (symbolically zero), ``"*"`` (proved nonzero on the box) or ``"?"``.
    how : str
        ``"zero"``, ``"constant"``, ``"sign"`` (a branch and bound proof),
        ``"undecided"`` (no proof of a sign) or ``"foreign"`` (it depends on symbols
        that are not states, which the box does not bound).
    note : str
        One line for a detail text.

    Examples
    --------
    >>> EntryClass("A", 0, 1, "*", "constant", "1 is a nonzero constant").value
    '*'
    """

    matrix: str
    row: int
    col: int
    value: str
    how: str
    note: str


@dataclass(frozen=True)
class ThreeValuedPattern:
    """The three-valued pattern of :math:`(A(x), B(x))` over a box.

    Attributes
    ----------
    a, b : tuple of str
        The rows of the patterns of :math:`A` and :math:`B`, one character per entry
        (``"0"``, ``"*"``, ``"?"``).
    entries : tuple of EntryClass
        How each entry was classified, row by row, :math:`A` first.
    states : tuple of str
        The names of the states.
    box : tuple of (float, float)
        The box, one interval per state.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> A, B = sp.Matrix([[0, x], [1, 0]]), sp.Matrix([[0], [1]])
    >>> p = three_valued_pattern(A, B, (x,), [(1, 2)])
    >>> p.a, p.b
    (('0*', '*0'), ('0', '*'))
    """

    a: tuple[str, ...]
    b: tuple[str, ...]
    entries: tuple[EntryClass, ...]
    states: tuple[str, ...]
    box: tuple[tuple[float, float], ...]

    def detail(self) -> str:
        """A few lines: the patterns and how the entries that are not constants were read.

        Returns
        -------
        str
            The text.
        """
        lines = [f"pattern of A: {' '.join(self.a)}", f"pattern of B: {' '.join(self.b)}"]
        lines += [
            f"  {e.matrix}[{e.row},{e.col}] = {e.value}: {e.note}"
            for e in self.entries
            if e.how in ("sign", "undecided", "foreign")
        ]
        return "\n".join(lines)


def _normalise(rows, name: str, n: int | None = None) -> tuple[str, ...]:
    """Rows of a pattern as strings over ``0*?`` (accepts strings or sequences)."""
    out = []
    for row in rows:
        chars = [c for c in row if c != " "] if isinstance(row, str) else list(row)
        text = []
        for c in chars:
            c = "0" if c == 0 else str(c)
            if c not in _SYMBOLS:
                raise ValueError(f"{name}: pattern entries are '0', '*' or '?', not {c!r}")
            text.append(c)
        out.append("".join(text))
    if n is not None and len(out) != n:
        raise ValueError(f"{name} has {len(out)} rows, expected {n}")
    if len({len(r) for r in out}) > 1:
        raise ValueError(f"{name}: rows of different lengths")
    return tuple(out)


def _classify_entry(
    expr: sp.Expr,
    states: tuple[sp.Symbol, ...],
    box: Sequence[tuple[float, float]],
    max_boxes: int,
    time_limit: float | None,
) -> tuple[str, str, str]:
    """``(value, how, note)`` of one entry."""
    expr = sp.sympify(expr)
    if expr == 0 or is_identically_zero(expr):
        return ZERO, "zero", "symbolically zero"
    free = expr.free_symbols
    foreign = free - set(states)
    if foreign:
        names = ", ".join(sorted(str(s) for s in foreign))
        return ANY, "foreign", f"depends on {names}, which the box does not bound"
    if not free:
        if expr.is_Rational:
            return NONZERO, "constant", f"{readable(expr)} is a nonzero constant"
        ball = ArbFunction(regularize(expr), ())([])
        if ball.is_finite() and (ball > 0 or ball < 0):
            return (
                NONZERO,
                "constant",
                (f"{readable(expr)} is a nonzero constant (arb {ball.str(5)})"),
            )
        return ANY, "undecided", f"constant {readable(expr)} not proved nonzero"
    own = [s for s in states if s in free]
    sub = [box[states.index(s)] for s in own]
    cert = certify_sign(
        regularize(expr),
        own,
        sub,
        max_boxes=max_boxes,
        min_width=1e-6,
        time_limit=time_limit,
        max_zeros=1,
    )
    if cert.sign is not None:
        word = "positive" if cert.sign > 0 else "negative"
        return NONZERO, "sign", f"{readable(expr)} proved {word} on the box ({cert.boxes} boxes)"
    if cert.zeros:
        return ANY, "undecided", f"{readable(expr)} vanishes at {cert.zeros[0].point}"
    return (
        ANY,
        "undecided",
        (
            f"{readable(expr)}: sign not proved "
            f"({cert.certified_fraction:.1%} of the box in {cert.boxes} boxes)"
        ),
    )


def three_valued_pattern(
    a_matrix: sp.Matrix,
    b_matrix: sp.Matrix,
    states: Sequence[sp.Symbol],
    box: Sequence[tuple[float, float]] | Box,
    *,
    max_boxes: int = 2000,
    time_limit: float | None = 5.0,
) -> ThreeValuedPattern:
    r"""The pattern over :math:`\{0, *, ?\}` of a state-dependent pair over a box.

    Entry :math:`e(x)` becomes ``0`` when :math:`e \equiv 0` symbolically, ``*`` when
    :math:`e(x) \ne 0` for every :math:`x` in the box (a nonzero constant, or a sign
    proved by arb branch and bound on the box of the entry's own variables), and ``?``
    otherwise.  Every :math:`(A(x), B(x))`, :math:`x \in X`, is then a realisation.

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
    max_boxes : int
        Branch and bound budget of one entry's sign.
    time_limit : float or None
        Seconds for one entry's sign (None: no limit).

    Returns
    -------
    ThreeValuedPattern
        The patterns and, per entry, how it was classified.

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> A = sp.Matrix([[0, 1 + x1**2], [x2, -3]])
    >>> p = three_valued_pattern(A, sp.Matrix([[0], [1]]), (x1, x2), [(-1, 1), (-1, 1)])
    >>> p.a, p.b
    (('0*', '?*'), ('0', '*'))
    """
    states = tuple(states)
    if isinstance(box, Box):
        box = list(zip(box.lows, box.highs, strict=True))
    box = tuple((float(lo), float(hi)) for lo, hi in box)
    if len(box) != len(states):
        raise ValueError(f"{len(states)} states but {len(box)} intervals")
    a_matrix, b_matrix = sp.Matrix(a_matrix), sp.Matrix(b_matrix)
    n = a_matrix.shape[0]
    if a_matrix.shape != (n, n) or b_matrix.shape[0] != n:
        raise ValueError(f"A is {a_matrix.shape} and B is {b_matrix.shape}")
    memo: dict[sp.Expr, tuple[str, str, str]] = {}
    entries: list[EntryClass] = []
    rows: dict[str, list[str]] = {"A": [], "B": []}
    for name, matrix in (("A", a_matrix), ("B", b_matrix)):
        for i in range(n):
            text = []
            for j in range(matrix.shape[1]):
                expr = sp.sympify(matrix[i, j])
                if expr not in memo:
                    memo[expr] = _classify_entry(expr, states, box, max_boxes, time_limit)
                value, how, note = memo[expr]
                entries.append(EntryClass(name, i, j, value, how, note))
                text.append(value)
            rows[name].append("".join(text))
    return ThreeValuedPattern(
        tuple(rows["A"]), tuple(rows["B"]), tuple(entries), tuple(str(s) for s in states), box
    )


# --------------------------------------------------------------------------- forcing


def _relaxed(a: tuple[str, ...]) -> tuple[str, ...]:
    r""":math:`P_A^\times`: the diagonal of :math:`P_A - \lambda I`, :math:`\lambda \ne 0`."""
    swap = {ZERO: NONZERO, NONZERO: ANY, ANY: ANY}
    return tuple(row[:i] + swap[row[i]] + row[i + 1 :] for i, row in enumerate(a))


def _colour_change(pattern: tuple[str, ...]) -> tuple[tuple[tuple[int, int], ...], tuple[int, ...]]:
    """Forces ``(column, row)`` in order, and the rows left white; O(nonzeros)."""
    n = len(pattern)
    q = len(pattern[0]) if n else 0
    col_rows = [[i for i in range(n) if pattern[i][j] != ZERO] for j in range(q)]
    row_cols = [[j for j in range(q) if pattern[i][j] != ZERO] for i in range(n)]
    stars = [sum(pattern[i][j] == NONZERO for i in col_rows[j]) for j in range(q)]
    anys = [len(col_rows[j]) - stars[j] for j in range(q)]
    black = [False] * n
    ready = [j for j in range(q) if stars[j] == 1 and anys[j] == 0]
    steps = []
    while ready:
        j = ready.pop()
        if not (stars[j] == 1 and anys[j] == 0):
            continue
        i = next(r for r in col_rows[j] if not black[r])
        black[i] = True
        steps.append((j, i))
        for c in row_cols[i]:
            if pattern[i][c] == NONZERO:
                stars[c] -= 1
            else:
                anys[c] -= 1
            if stars[c] == 1 and anys[c] == 0:
                ready.append(c)
    return tuple(steps), tuple(i for i in range(n) if not black[i])


@dataclass(frozen=True)
class Forcing:
    r"""One colour-change run on an ``n x (n + m)`` pattern (a certificate when complete).

    Attributes
    ----------
    name : str
        ``"[A B]"`` (the test at :math:`\lambda = 0`) or ``"[A-lI B]"`` (at
        :math:`\lambda \ne 0`, on :math:`[P_A^\times\ P_B]`).
    pattern : tuple of str
        The rows of the pattern coloured; columns ``n..n+m-1`` are the inputs.
    steps : tuple of (int, int)
        The forces ``(column, row)`` in order.
    unforced : tuple of int
        The rows left white (empty: every realisation has full row rank).

    Examples
    --------
    >>> f = Forcing.run("[A B]", ("0*0", "00*"))
    >>> f.steps, f.complete, f.replay()
    (((2, 1), (1, 0)), True, True)
    """

    name: str
    pattern: tuple[str, ...]
    steps: tuple[tuple[int, int], ...]
    unforced: tuple[int, ...]

    @classmethod
    def run(cls, name: str, pattern: Sequence[str]) -> Forcing:
        """Colour change on ``pattern`` until no column can force.

        Parameters
        ----------
        name : str
            The label of the run.
        pattern : sequence of str
            The rows, over ``0*?``.

        Returns
        -------
        Forcing
            The forces and the rows left white.
        """
        pattern = tuple(pattern)
        steps, unforced = _colour_change(pattern)
        return cls(name, pattern, steps, unforced)

    @property
    def complete(self) -> bool:
        """Whether every row was forced."""
        return not self.unforced

    def replay(self) -> bool:
        """Check the forcing sequence independently: each force legal, every row black.

        Returns
        -------
        bool
            True iff the steps are a valid colour change that blackens every row.
        """
        black: set[int] = set()
        for col, row in self.steps:
            if row in black or self.pattern[row][col] != NONZERO:
                return False
            others = [
                k
                for k in range(len(self.pattern))
                if k != row and k not in black and self.pattern[k][col] != ZERO
            ]
            if others:
                return False
            black.add(row)
        return len(black) == len(self.pattern)


# --------------------------------------------------------------------------- witnesses


@dataclass(frozen=True)
class PatternWitness:
    r"""A rational realisation of a pattern with an uncontrollable mode (PBH).

    Attributes
    ----------
    a_pattern, b_pattern : tuple of str
        The patterns it realises.
    a, b : sympy.Matrix
        The realisation, rational.
    eigenvalue : sympy.Rational
        :math:`\lambda` (0 or 1).
    left_vector : tuple of int
        :math:`\eta \ne 0` with :math:`\eta^T A = \lambda \eta^T` and :math:`\eta^T B = 0`.

    Examples
    --------
    >>> v = strong_structural_controllability(["?0", "*?"], ["0", "*"])
    >>> v.witness.eigenvalue, v.witness.left_vector, v.witness.check()
    (0, (1, 0), True)
    """

    a_pattern: tuple[str, ...]
    b_pattern: tuple[str, ...]
    a: sp.Matrix
    b: sp.Matrix
    eigenvalue: sp.Rational
    left_vector: tuple[int, ...]

    def check(self) -> bool:
        """Exactly: the matrices realise the patterns and the PBH equations hold.

        Returns
        -------
        bool
            True iff :math:`(A, B)` realises the patterns and is uncontrollable.
        """
        for matrix, pattern in ((self.a, self.a_pattern), (self.b, self.b_pattern)):
            if matrix.shape != (len(pattern), len(pattern[0]) if pattern else 0):
                return False
            for i, row in enumerate(pattern):
                for j, c in enumerate(row):
                    entry = sp.Rational(matrix[i, j])
                    if (c == ZERO and entry != 0) or (c == NONZERO and entry == 0):
                        return False
        eta = sp.Matrix([self.left_vector])
        if all(v == 0 for v in self.left_vector):
            return False
        return eta * self.a == self.eigenvalue * eta and (
            self.b.shape[1] == 0 or eta * self.b == sp.zeros(1, self.b.shape[1])
        )


_FIXED, _FREE_NONZERO, _FREE_ANY, _NOT_MINUS_ONE = "fixed", "nonzero", "any", "not -1"


def _solve_column(kinds: list[str]) -> list[Fraction] | None:
    """Values with sum 0 for the white entries of a stalled column (None: impossible).

    ``kinds``: ``fixed`` is :math:`-1`, ``nonzero`` any value but 0, ``not -1`` any
    value but :math:`-1`, ``any`` anything.
    """
    ok = {
        _FREE_NONZERO: lambda v: v != 0,
        _NOT_MINUS_ONE: lambda v: v != -1,
        _FREE_ANY: lambda v: True,
    }
    fixed = sum((Fraction(-1) for k in kinds if k == _FIXED), Fraction(0))
    free = [k for k in kinds if k != _FIXED]
    if not free:
        return [Fraction(-1)] * len(kinds) if fixed == 0 else None
    for t in range(1, len(free) + 4):
        values = [Fraction(t)] * (len(free) - 1)
        values.append(-(fixed + sum(values, Fraction(0))))
        if all(ok[k](v) for k, v in zip(free, values, strict=True)):
            it = iter(values)
            return [Fraction(-1) if k == _FIXED else next(it) for k in kinds]
    return None


def _witness(
    a: tuple[str, ...], b: tuple[str, ...], white: tuple[int, ...], eigenvalue: int
) -> PatternWitness | None:
    r"""A realisation with :math:`\mathbf 1_W^T [A - \lambda I, B] = 0` (see the module)."""
    n = len(a)
    m = len(b[0]) if b else 0
    white_set = set(white)
    # black rows: '*' -> 1, '?' -> 0; they meet eta = 0 and are free
    va = [[Fraction(1) if c == NONZERO else Fraction(0) for c in row] for row in a]
    vb = [[Fraction(1) if c == NONZERO else Fraction(0) for c in row] for row in b]
    for j in range(n + m):
        cells, kinds = [], []
        for i in white:
            c = a[i][j] if j < n else b[i][j - n]
            if c == ZERO and not (j == i and eigenvalue != 0):
                continue
            if j == i and eigenvalue != 0:  # the entry A_jj - 1
                kind = {ZERO: _FIXED, NONZERO: _NOT_MINUS_ONE, ANY: _FREE_ANY}[c]
            else:
                kind = _FREE_NONZERO if c == NONZERO else _FREE_ANY
            cells.append(i)
            kinds.append(kind)
        if not cells:
            continue
        values = _solve_column(kinds)
        if values is None:
            return None
        for i, v in zip(cells, values, strict=True):
            if j >= n:
                vb[i][j - n] = v
            else:
                va[i][j] = v + eigenvalue if i == j else v
    eta = tuple(1 if i in white_set else 0 for i in range(n))
    return PatternWitness(
        a,
        b,
        sp.Matrix(n, n, lambda i, j: sp.Rational(va[i][j])),
        sp.Matrix(n, m, lambda i, j: sp.Rational(vb[i][j])),
        sp.Integer(eigenvalue),
        eta,
    )


# --------------------------------------------------------------------------- the verdict


@dataclass(frozen=True)
class StrongStructuralVerdict:
    r"""Whether every realisation of :math:`(P_A, P_B)` is controllable.

    Attributes
    ----------
    status : str
        ``"controllable"`` (both colour changes complete), ``"uncontrollable"`` (with a
        checked :attr:`witness`) or ``"not decided"`` (a witness failed its check).
    a, b : tuple of str
        The patterns.
    at_zero : Forcing
        Colour change on :math:`[P_A\ P_B]` (the PBH test at :math:`\lambda = 0`).
    at_nonzero : Forcing
        Colour change on :math:`[P_A^\times\ P_B]` (all :math:`\lambda \ne 0`).
    witness : PatternWitness or None
        An uncontrollable realisation when the status is ``"uncontrollable"``.

    Examples
    --------
    >>> v = strong_structural_controllability(["0*", "*0"], ["*", "0"])
    >>> v.status, v.at_zero.replay(), v.at_nonzero.replay()
    ('controllable', True, True)
    """

    status: str
    a: tuple[str, ...]
    b: tuple[str, ...]
    at_zero: Forcing
    at_nonzero: Forcing
    witness: PatternWitness | None

    @property
    def detail(self) -> str:
        """One paragraph for a report."""
        n = len(self.a)
        if self.status == CONTROLLABLE:
            return (
                f"strongly structurally controllable: colour change blackens all {n} "
                f"rows of [A B] and of [A-lI B] (l != 0); every realisation of the "
                f"pattern is controllable"
            )
        failed = self.at_zero if not self.at_zero.complete else self.at_nonzero
        text = f"colour change on {failed.name} leaves rows {list(failed.unforced)} white"
        if self.witness is not None and self.status == UNCONTROLLABLE:
            text += (
                f"; the rational realisation in the witness has eigenvalue "
                f"{self.witness.eigenvalue} with left eigenvector "
                f"{list(self.witness.left_vector)} orthogonal to B: not strongly "
                f"structurally controllable"
            )
        return text


def strong_structural_controllability(
    a_pattern: Sequence[str] | Sequence[Sequence[str]],
    b_pattern: Sequence[str] | Sequence[Sequence[str]],
) -> StrongStructuralVerdict:
    r"""Decide whether every realisation of the pattern :math:`(P_A, P_B)` is controllable.

    The theorem of the module: SSC iff colour change blackens every row of
    :math:`[P_A\ P_B]` and of :math:`[P_A^\times\ P_B]`, where :math:`P_A^\times` has
    the diagonal of :math:`P_A - \lambda I`, :math:`\lambda \ne 0`
    (:math:`0 \to *`, :math:`* \to ?`).  Time and memory are linear in the number of
    nonzero entries, plus :math:`O(n(n+m))` to read the pattern.

    Parameters
    ----------
    a_pattern : sequence of str or of sequences of str
        The ``n`` rows of :math:`P_A`, each a string over ``0*?`` (spaces ignored) or a
        sequence of ``"0"``, ``"*"``, ``"?"``.
    b_pattern : sequence of str or of sequences of str
        The ``n`` rows of :math:`P_B` (an empty sequence: no inputs).

    Returns
    -------
    StrongStructuralVerdict
        The status, both forcing runs and, when not SSC, a checked witness.

    Examples
    --------
    >>> strong_structural_controllability(["0*0", "00*", "000"], ["0", "0", "*"]).status
    'controllable'
    >>> v = strong_structural_controllability(["?00", "*?0", "*0?"], ["*", "0", "0"])
    >>> v.status, v.at_zero.unforced                    # node 0 drives 1 and 2 alike
    ('uncontrollable', (1, 2))
    """
    a = _normalise(a_pattern, "A")
    n = len(a)
    if n == 0 or any(len(row) != n for row in a):
        raise ValueError(f"A must be a nonempty square pattern, got {n} rows {a}")
    b = _normalise(b_pattern, "B", None) if len(b_pattern) else ("",) * n
    if len(b) != n:
        raise ValueError(f"B has {len(b)} rows, expected {n}")
    at_zero = Forcing.run("[A B]", tuple(ra + rb for ra, rb in zip(a, b, strict=True)))
    at_nonzero = Forcing.run(
        "[A-lI B]", tuple(ra + rb for ra, rb in zip(_relaxed(a), b, strict=True))
    )
    if at_zero.complete and at_nonzero.complete:
        return StrongStructuralVerdict(CONTROLLABLE, a, b, at_zero, at_nonzero, None)
    if not at_zero.complete:
        witness = _witness(a, b, at_zero.unforced, 0)
    else:
        witness = _witness(a, b, at_nonzero.unforced, 1)
    status = UNCONTROLLABLE if witness is not None and witness.check() else NOT_DECIDED
    return StrongStructuralVerdict(
        status, a, b, at_zero, at_nonzero, witness if status == UNCONTROLLABLE else None
    )


# --------------------------------------------------------------------------- a pair over a box


@dataclass(frozen=True)
class StructuralCertificate:
    r"""Controllability of :math:`(A(x), B(x))` at every state of a box, from its pattern.

    Attributes
    ----------
    status : str
        ``"controllable"`` (proved at every state of the box) or ``"not decided"``
        (the pattern is not SSC; the pair itself may still be controllable).
    pattern : ThreeValuedPattern
        The pattern over the box and how each entry was read.
    verdict : StrongStructuralVerdict
        The decision on the pattern (its witness realises the *pattern*, not the pair).
    seconds : float
        Wall time.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> A, B = sp.Matrix([[0, x], [0, 0]]), sp.Matrix([[0], [1]])
    >>> certify_structurally_controllable(A, B, (x,), [(1, 2)]).status
    'controllable'
    >>> certify_structurally_controllable(A, B, (x,), [(-1, 1)]).status
    'not decided'
    """

    status: str
    pattern: ThreeValuedPattern
    verdict: StrongStructuralVerdict
    seconds: float

    @property
    def detail(self) -> str:
        """The patterns, the entries proved by branch and bound, and the verdict."""
        head = (
            "controllable at every state of the box: "
            if self.status == CONTROLLABLE
            else "not decided by the pattern: "
        )
        return head + self.verdict.detail + "\n" + self.pattern.detail()


def certify_structurally_controllable(
    a_matrix: sp.Matrix,
    b_matrix: sp.Matrix,
    states: Sequence[sp.Symbol],
    box: Sequence[tuple[float, float]] | Box,
    *,
    max_boxes: int = 2000,
    time_limit: float | None = 5.0,
) -> StructuralCertificate:
    r"""Prove :math:`(A(x), B(x))` controllable on a box by strong structural controllability.

    :func:`three_valued_pattern` reads the pattern over the box, then
    :func:`strong_structural_controllability` decides it.  "controllable" is a proof at
    every :math:`x` of the box (each :math:`(A(x), B(x))` is a realisation); otherwise
    the answer is "not decided", since entries of a real pair are correlated and an
    uncontrollable realisation of the pattern need not be one of them.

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
    max_boxes : int
        Branch and bound budget of one entry's sign.
    time_limit : float or None
        Seconds for one entry's sign (None: no limit).

    Returns
    -------
    StructuralCertificate
        The status, the pattern and the verdict on it.

    Examples
    --------
    >>> import sympy as sp
    >>> p1, p2 = sp.symbols("p1 p2", real=True)
    >>> k = 1 + (p1 - p2)**2                         # a hardening spring, two masses
    >>> A = sp.Matrix([[0, 1, 0, 0], [-k, -1, k, 0], [0, 0, 0, 1], [k, 0, -k, -1]])
    >>> B = sp.Matrix([0, 1, 0, 0])
    >>> certify_structurally_controllable(A, B, (p1, p2), [(-1, 1), (-1, 1)]).status
    'controllable'
    """
    start = time.perf_counter()
    pattern = three_valued_pattern(
        a_matrix, b_matrix, states, box, max_boxes=max_boxes, time_limit=time_limit
    )
    verdict = strong_structural_controllability(pattern.a, pattern.b)
    status = CONTROLLABLE if verdict.status == CONTROLLABLE else NOT_DECIDED
    return StructuralCertificate(status, pattern, verdict, time.perf_counter() - start)
