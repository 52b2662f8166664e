r"""Cover a box by pieces, each with one maximal minor of the Kalman matrix proved nonzero.

For m > 1 inputs no single minor need be nonzero everywhere (the braking chord
factorisation's minors each contain two of the three slopes).  :func:`cover` splits
the box; a piece is proved when *some* minor has all its factors proved nonzero on it
by arb enclosures (natural extension ∩ mean-value form,
:class:`proofs.intervals._sign.Enclosure`, each factor on its own variables, memoised
per projection of the piece).  Pieces are split along the state with the largest
:math:`|\partial f/\partial x_i|\,w_i` of the failing factors of the minor nearest to
being proved there.

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors
>>> x1, x2 = sp.symbols("x1 x2", real=True)
>>> problem = KalmanMinors(sp.Matrix([[0, 0], [1, 0]]),
...                        sp.Matrix([[sp.cos(x1), sp.sin(x1)], [0, 0]]), (x1, x2),
...                        [(-1, 1), (-1, 1)])
>>> minors = [problem.minor(c) for c in [(0, 2), (1, 3)]]
>>> total = Box((-1.0, -1.0), (1.0, 1.0))
>>> done = cover(problem, minors, set(), lambda f: False, Budget(max_boxes=4000), total,
...              Box.volume, None, 4)
>>> done.fraction, done.leaves
(1.0, ())
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors, Minor, subsets_at
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.intervals import Box, Enclosure

# Budget: the type of cover's budget, re-exported (the package imports it from here)
__all__ = ["Budget", "FactorEnclosure", "Cover", "cover"]

#: Pieces narrower than this fraction of the state scale in every direction are not split.
MIN_WIDTH = 1e-7
#: Every this many levels of splitting, a piece that is still hard gets a new minor.
NEW_MINOR_EVERY = 6


class FactorEnclosure:
    """Enclosure of one factor on boxes of the full state space (its own variables only)."""

    def __init__(self, factor: sp.Expr, symbols: tuple[sp.Symbol, ...]):
        self.factor = factor
        own = [s for s in symbols if s in factor.free_symbols]
        self.index = [symbols.index(s) for s in own]
        self.enc = Enclosure(factor, tuple(own), mean_value=True) if own else None
        self._cache: dict = {}
        self._smear: dict = {}
        self.constant: tuple[float, float] | None = None
        if not own:
            from vehicle_workbench.proofs.intervals import ArbFunction, bounds

            self.constant = bounds(ArbFunction(factor, ())([]))

    def bounds(self, box: Box) -> tuple[float, float]:
        if self.enc is None:
            assert self.constant is not None  # no variables of its own: set in __init__
            return self.constant
        key = (tuple(box.lows[i] for i in self.index), tuple(box.highs[i] for i in self.index))
        if key not in self._cache:  # boxes split along other states share this projection
            self._cache[key] = self.enc.box(Box(*key))
        return self._cache[key]

    def nonzero(self, box: Box) -> bool:
        lo, hi = self.bounds(box)
        return lo > 0 or hi < 0

    def smear(self, box: Box, n: int) -> list[float]:
        """|df/dx_i(box)| * width_i per state (0 for states it does not use)."""
        out = [0.0] * n
        if self.enc is None or self.enc.grad is None:
            for i in self.index:
                out[i] = box.highs[i] - box.lows[i]
            return out
        key = (tuple(box.lows[i] for i in self.index), tuple(box.highs[i] for i in self.index))
        if key not in self._smear:
            balls = Box(*key).balls()
            self._smear[key] = [float(g(balls).abs_upper()) for g in self.enc.grad]
        for mag, i in zip(self._smear[key], self.index):
            out[i] = (mag if math.isfinite(mag) else 1e300) * (box.highs[i] - box.lows[i])
        return out


@dataclass(frozen=True)
class Cover:
    r"""Certified share of the box, the minors that proved pieces, the undecided pieces.

    On every proved piece :math:`P` some minor in ``minors`` has all its factors
    proved nonzero by arb enclosures, so :math:`\operatorname{rank} K(x) = n` for every
    :math:`x \in P`; the proved pieces cover the share ``fraction`` of the box's
    volume.  ``fraction == 1`` with no ``leaves`` is a proof on the whole box.

    Attributes
    ----------
    fraction : float
        Proved volume / box volume, in ``[0, 1]``.
    minors : tuple of Minor
        The minors that proved at least one piece.
    leaves : tuple of Box
        The pieces left undecided (too small to split, or left when the budget
        expired).

    Examples
    --------
    >>> from vehicle_workbench.proofs.intervals import Box
    >>> done = Cover(0.75, (), (Box((0.5,), (1.0,)),))
    >>> done.fraction, len(done.leaves)
    (0.75, 1)
    """

    fraction: float
    minors: tuple[Minor, ...]
    leaves: tuple[Box, ...]


def cover(
    problem: KalmanMinors,
    minors: Sequence[Minor],
    subsets,
    globally_nonzero,
    budget: Budget,
    total: Box,
    volume,
    on_progress,
    max_minors: int,
) -> Cover:
    r"""Split ``total`` until each piece has a minor whose open factors are proved nonzero
    on it (arb enclosures), or the budget is spent.  New minors come from a pivoted QR
    of the Kalman matrix at pieces that stay hard.

    ``globally_nonzero(factor)`` says a factor is proved nonzero on the whole box (it is
    then not tested per piece); ``budget`` is charged one box per piece examined and
    stops the search when it expires (the pieces left are undecided leaves).

    This is step 2 of :func:`certify_controllable` for ``m > 1`` inputs, where no single
    minor need be nonzero on the whole box: the box is a union of pieces, each with its
    own nonvanishing minor, so the rank is ``n`` on the union.  A piece is split along
    the state with the largest :math:`|\partial f/\partial x_i|\,w_i` over the failing
    factors :math:`f`; every few levels a piece that stays hard gets a new minor, of
    the most independent Kalman columns at its midpoint (pivoted QR).

    Parameters
    ----------
    problem : KalmanMinors
        The pair on its box.
    minors : sequence of Minor
        The minors to start with.
    subsets : iterable of tuple of int
        Column subsets already tried (their minors are not computed again).
    globally_nonzero : callable
        ``factor -> bool``: True when the factor is already proved nonzero on the
        whole box.
    budget : Budget
        The box and time budget, charged one box per piece examined.
    total : Box
        The box to cover.
    volume : callable
        ``Box -> float``, the volume measure (e.g. over the non-degenerate states).
    on_progress : callable or None
        Called with ``(boxes, certified_fraction)`` every 200 boxes.
    max_minors : int
        The most minors that may be used, the starting ones included.

    Returns
    -------
    Cover
        The proved fraction, the minors used and the undecided leaves.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.proofs.intervals import Box
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> km = KalmanMinors(sp.Matrix([[0, 1], [0, 0]]), sp.Matrix([[0], [1 + x1**2]]),
    ...                   (x1, x2), [(-1, 1), (-1, 1)])
    >>> done = cover(km, [km.minor((0, 1))], set(), lambda f: False,
    ...              Budget(max_boxes=100), Box((-1.0, -1.0), (1.0, 1.0)), Box.volume,
    ...              None, 4)
    >>> done.fraction, done.leaves, [str(m) for m in done.minors]
    (1.0, (), ['det[B[:,0], A B[:,0]] = const · (x1**2 + 1)'])
    """
    pieces = _Pieces(problem, globally_nonzero, volume, set(subsets), max_minors)
    for minor in minors:
        pieces.add_minor(minor)
    return pieces.run(budget, total, on_progress)


class _Pieces:
    """The state of :func:`cover`: minors with their open factors, the heap of pieces
    (largest first), the proved volume and the undecided leaves."""

    def __init__(
        self,
        problem: KalmanMinors,
        globally_nonzero: Callable[[sp.Expr], bool],
        volume: Callable[[Box], float],
        tried_subsets: set,
        max_minors: int,
    ):
        self.problem = problem
        self.globally_nonzero = globally_nonzero
        self.volume = volume
        self.tried_subsets = tried_subsets
        self.max_minors = max_minors
        self.encs: dict[sp.Expr, FactorEnclosure] = {}
        self.conditions: list[tuple[Minor, list[FactorEnclosure]]] = []
        self.used: set[int] = set()
        self.heap: list = []
        self.counter = 0
        self.proved = 0.0
        self.leaves: list[Box] = []

    def add_minor(self, minor: Minor) -> None:
        """Add a minor with those of its factors not proved nonzero on the whole box."""
        open_factors = []
        for f in minor.factors:
            if f not in self.encs:
                self.encs[f] = FactorEnclosure(f, self.problem.symbols)
            if not self.globally_nonzero(f):
                open_factors.append(self.encs[f])
        self.conditions.append((minor, open_factors))

    def push(self, box: Box, depth: int) -> None:
        heapq.heappush(self.heap, (-self.volume(box), self.counter, depth, box))
        self.counter += 1

    def run(self, budget: Budget, total: Box, on_progress) -> Cover:
        total_volume = self.volume(total) or 1.0
        self.push(total, 0)
        while self.heap:
            if budget.expired():
                self.leaves.extend(b for _, _, _, b in self.heap)
                break
            _, _, depth, box = heapq.heappop(self.heap)
            budget.spend(1)
            if self.examine(box, depth) and on_progress is not None and budget.boxes % 200 == 0:
                on_progress(budget.boxes, self.proved / total_volume)
        chosen = tuple(self.conditions[k][0] for k in sorted(self.used))
        return Cover(min(1.0, self.proved / total_volume), chosen, tuple(self.leaves))

    def examine(self, box: Box, depth: int) -> bool:
        """Prove the piece, keep it as a leaf, or split it (False: requeued for a new minor)."""
        k, failing = self.proving_minor(box)
        if k is not None:
            self.proved += self.volume(box)
            self.used.add(k)
        elif all(
            box.highs[i] - box.lows[i] <= MIN_WIDTH * self.problem.scale[i]
            for i in range(self.problem.n_symbols)
        ):
            self.leaves.append(box)
        elif depth % NEW_MINOR_EVERY == NEW_MINOR_EVERY - 1 and self.new_minor_at(box):
            self.push(box, depth + 1)
            return False
        else:
            # failing is None only while there is no minor yet (cover() given none):
            # then split by the widths relative to the state scale
            scales = _split_scale(self.problem, box, () if failing is None else failing)
            for child in box.split(scales):
                self.push(child, depth + 1)
        return True

    def proving_minor(self, box: Box) -> tuple[int | None, list[FactorEnclosure] | None]:
        """The index of the first minor proved on ``box``, else ``None`` and the failing
        factors of the minor nearest to being proved there."""
        best_score, best_fail = math.inf, None
        for k, (_, factors) in enumerate(self.conditions):
            score, failing = _failing_factors(factors, box)
            if not failing:
                return k, None
            if score < best_score:
                best_score, best_fail = score, failing
        return None, best_fail

    def new_minor_at(self, box: Box) -> bool:
        """Add the minor of the most independent Kalman columns at the piece's midpoint,
        if it is new and nonzero."""
        if len(self.conditions) >= self.max_minors:
            return False
        subset = subsets_at(self.problem, np.array(box.midpoint()), None)
        if subset is None or subset in self.tried_subsets:
            return False
        self.tried_subsets.add(subset)
        minor = self.problem.minor(subset)
        if minor is None:
            return False
        self.add_minor(minor)
        return True


def _failing_factors(
    factors: Sequence[FactorEnclosure], box: Box
) -> tuple[float, list[FactorEnclosure]]:
    r"""The factors whose enclosure on ``box`` contains 0, and a score of the minor.

    A failing factor with enclosure :math:`[l, h] \ni 0` adds :math:`\min(-l, h)/(h - l)`
    (1 when the width is not finite): one that barely reaches 0 is nearly proved, one
    with 0 in the middle probably vanishes in the box; the lowest score is split for.
    """
    score, failing = 0.0, []
    for f in factors:
        lo, hi = f.bounds(box)
        if lo > 0 or hi < 0:
            continue
        failing.append(f)
        width = hi - lo
        score += min(-lo, hi) / width if math.isfinite(width) and width > 0 else 1.0
    return score, failing


def _split_scale(
    problem: KalmanMinors, box: Box, failing: Sequence[FactorEnclosure]
) -> list[float]:
    r"""Scales for :meth:`Box.split`: it halves the state with the largest
    :math:`\sum_f |\partial f/\partial x_i|\,w_i` over the failing factors (the widths
    relative to the state scale when no factor depends on the piece)."""
    n_sym = problem.n_symbols
    smear = [0.0] * n_sym
    for f in failing:
        for i, v in enumerate(f.smear(box, n_sym)):
            smear[i] += v
    if max(smear) <= 0:
        smear = [(box.highs[i] - box.lows[i]) / problem.scale[i] for i in range(n_sym)]
    scale = [
        (box.highs[i] - box.lows[i]) / smear[i] if smear[i] > 0 else math.inf for i in range(n_sym)
    ]
    return [s if math.isfinite(s) and s > 0 else 1e300 for s in scale]
