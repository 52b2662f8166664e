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
>>> done = cover(problem, minors, set(), lambda f: False, Budget(4000, None, None), total,
...              Box.volume, None, 4)
>>> done.fraction, done.leaves
(1.0, ())
"""
from __future__ import annotations

import heapq
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors, Minor, subsets_at
from vehicle_workbench.proofs.intervals._sign import Box, Enclosure

__all__ = ["Budget", "FactorEnclosure", "Cover", "cover"]


@dataclass
class Budget:
    """Boxes and seconds: ``deadline`` for the branch and bound, ``final`` for everything."""

    max_boxes: int
    deadline: float | None
    final: float | None
    boxes: int = 0

    def left(self) -> float | None:
        return None if self.deadline is None else self.deadline - time.perf_counter()

    def out(self) -> bool:
        left = self.left()
        return self.boxes >= self.max_boxes or (left is not None and left <= 0)


class FactorEnclosure:
    """Enclosure of one factor on boxes of the full state space (its own variables only)."""

    def __init__(self, factor: sp.Expr, symbols: tuple[sp.Symbol, ...]):
        self.factor = factor
        own = [s for s in symbols if s in factor.free_symbols]
        self.index = [symbols.index(s) for s in own]
        self.enc = Enclosure(factor, tuple(own), mean_value=True) if own else None
        self._cache: dict = {}
        self._smear: dict = {}
        self.constant = None
        if not own:
            from vehicle_workbench.proofs.intervals._enclosure import ArbFunction, bounds
            self.constant = bounds(ArbFunction(factor, ())([]))

    def bounds(self, box: Box) -> tuple[float, float]:
        if self.enc is None:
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
    """Certified share of the box, the minors that proved pieces, the undecided pieces."""

    fraction: float
    minors: tuple[Minor, ...]
    leaves: tuple[Box, ...]


def cover(problem: KalmanMinors, minors: Sequence[Minor], subsets, globally_nonzero,
          budget: Budget, total: Box, volume, on_progress, max_minors: int) -> Cover:
    """Split ``total`` until each piece has a minor whose open factors are proved nonzero
    on it (arb enclosures), or the budget is spent.  New minors come from a pivoted QR
    of the Kalman matrix at pieces that stay hard."""
    n_sym = problem.n_symbols
    symbols = problem.symbols
    encs: dict[sp.Expr, FactorEnclosure] = {}

    def open_factors(minor: Minor) -> list[FactorEnclosure]:
        out = []
        for f in minor.factors:
            if f not in encs:
                encs[f] = FactorEnclosure(f, symbols)
            if not globally_nonzero(f):
                out.append(encs[f])
        return out
    conditions = [(mn, open_factors(mn)) for mn in minors]
    used: set[int] = set()
    total_volume = volume(total) or 1.0
    heap = [(-volume(total), 0, 0, total)]
    counter = 1
    proved = 0.0
    leaves: list[Box] = []
    min_width = 1e-7
    tried_subsets = set(subsets)
    while heap:
        if budget.out():
            leaves.extend(b for _, _, _, b in heap)
            break
        _, _, depth, box = heapq.heappop(heap)
        budget.boxes += 1
        best_score, best_fail = math.inf, None
        for k, (mn, factors) in enumerate(conditions):
            # a failing factor whose enclosure barely reaches 0 is nearly proved; one
            # with 0 in the middle probably vanishes in the box: split for the minor
            # whose failing factors are nearest to being proved
            score, failing = 0.0, []
            for f in factors:
                lo, hi = f.bounds(box)
                if lo > 0 or hi < 0:
                    continue
                failing.append(f)
                width = hi - lo
                score += min(-lo, hi) / width if math.isfinite(width) and width > 0 else 1.0
            if not failing:
                proved += volume(box)
                used.add(k)
                break
            if score < best_score:
                best_score, best_fail = score, failing
        else:
            if all(box.highs[i] - box.lows[i] <= min_width * problem.scale[i]
                   for i in range(n_sym)):
                leaves.append(box)
            else:
                if depth % 6 == 5 and len(conditions) < max_minors:
                    subset = subsets_at(problem, np.array(box.midpoint()), None)
                    if subset is not None and subset not in tried_subsets:
                        tried_subsets.add(subset)
                        minor = problem.minor(subset)
                        if minor is not None:
                            conditions.append((minor, open_factors(minor)))
                            heapq.heappush(heap, (-volume(box), counter, depth + 1, box))
                            counter += 1
                            continue
                smear = [0.0] * n_sym
                for f in best_fail:
                    for i, v in enumerate(f.smear(box, n_sym)):
                        smear[i] += v
                if max(smear) <= 0:
                    smear = [(box.highs[i] - box.lows[i]) / problem.scale[i]
                             for i in range(n_sym)]
                scale = [(box.highs[i] - box.lows[i]) / smear[i] if smear[i] > 0 else math.inf
                         for i in range(n_sym)]
                scale = [s if math.isfinite(s) and s > 0 else 1e300 for s in scale]
                for child in box.split(scale):
                    heapq.heappush(heap, (-volume(child), counter, depth + 1, child))
                    counter += 1
        if on_progress is not None and budget.boxes % 200 == 0:
            on_progress(budget.boxes, proved / total_volume)
    chosen = tuple(conditions[k][0] for k in sorted(used))
    return Cover(min(1.0, proved / total_volume), chosen, tuple(leaves))
