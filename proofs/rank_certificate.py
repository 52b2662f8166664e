r"""Certify :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` over a box, or refute it at a state.

For a state-dependent pair :math:`(A(x), B(x))` on a box :math:`X`
(``shared/spec/sdc-checker.md``, property 3), :func:`certify_controllable` works in
three steps.

1. **Scalar conditions.**  Maximal minors of a prefix :math:`[B, \dots, A^LB]` of the
   Kalman matrix (the shortest prefix of full rank at sample states) are computed
   exactly -- transcendental atoms (``sin δ``, a chord slope ...) become symbols, so the
   determinant is a rational function computed in a polynomial domain -- and factored.
   A minor is nonzero where every factor is; each factor's sign is proved over the box
   of *its own* variables by :func:`proofs.branch_and_bound.certify_sign` (arb branch and
   bound).  One minor with every factor of constant sign proves the property on all of X.
2. **Covering** (m > 1).  Otherwise X is split until each piece has *some* minor whose
   factors are all proved nonzero on it (new minors are chosen at hard pieces by a
   pivoted QR of the Kalman matrix there); the volume of the proved pieces is the
   certified fraction.
3. **Refutation.**  For m = 1 the determinant is the only minor: a certified sign
   change of a numerator factor (intermediate value theorem, both signs proved with
   arb) is a rank-deficient state.  For m > 1 rank deficiency means a mode of A whose
   left eigenvector is orthogonal to B (PBH); :func:`proofs.mode_search.find_uncontrollable_mode`
   solves those equations from the undecided pieces, refines the state to 60 digits and
   confirms the rank deficiency at 50 digits (:func:`proofs.pbh.kalman_gap` below
   :data:`proofs.pbh.RANK_TOL`).

A state that is neither proved nor refuted stays *unknown*.

Examples
--------
>>> import sympy as sp
>>> x1, x2 = sp.symbols("x1 x2", real=True)
>>> A = sp.Matrix([[0, 1], [-sp.sinc(x1), 0]]); B = sp.Matrix([[0], [1]])
>>> certify_controllable(A, B, (x1, x2), [(-3, 3), (-5, 5)]).status
'proved'
>>> B = sp.Matrix([[0], [x1 - sp.Rational(1, 3)]])
>>> cert = certify_controllable(A, B, (x1, x2), [(-3, 3), (-5, 5)])
>>> cert.status, round(cert.counterexample.point["x1"], 12)
('refuted', 0.333333333333)
"""
from __future__ import annotations

import heapq
import itertools
import math
import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from proofs.branch_and_bound import Box, Enclosure, certify_sign
from proofs.mode_search import (PairEvaluator, find_uncontrollable_mode, float_kalman_gap,
                                float_matrix_function)
from proofs.pbh import exact_rank, kalman_gap

__all__ = ["Minor", "RankCounterexample", "RankCertificate", "certify_controllable"]


@dataclass(frozen=True)
class Minor:
    """A maximal minor of the Kalman matrix: its columns, value and distinct factors."""

    columns: tuple[str, ...]
    expression: sp.Expr
    numerator_factors: tuple[sp.Expr, ...]
    denominator_factors: tuple[sp.Expr, ...]

    @property
    def factors(self) -> tuple[sp.Expr, ...]:
        return self.numerator_factors + self.denominator_factors

    def __str__(self) -> str:
        factors = " · ".join(f"({_short(f)})" for f in self.numerator_factors) or "const"
        den = " · ".join(f"({_short(f)})" for f in self.denominator_factors)
        return f"det[{', '.join(self.columns)}] = const · {factors}" + (
            f" / ({den})" if den else "")


def _short(expr: sp.Expr, width: int = 120) -> str:
    text = str(expr)
    return text if len(text) <= width else text[:width - 3] + "..."


@dataclass(frozen=True)
class RankCounterexample:
    """A state where the rank is < n.

    ``point`` is the state as floats; ``exact`` the state at which the test was made
    (decimal strings, up to 50 digits); ``gap`` the relative singular value there;
    ``certified`` whether it is a proof (exact rank, or a certified sign change of det K)
    rather than a 50-digit numerical confirmation; ``how`` says which.
    """

    point: dict[str, float]
    exact: dict[str, str]
    gap: float
    certified: bool
    how: str
    eigenvalue: complex | None = None


@dataclass(frozen=True)
class RankCertificate:
    """Outcome of :func:`certify_controllable` (status ``proved``/``refuted``/``unknown``)."""

    status: str
    certified_fraction: float
    minors: tuple[Minor, ...]
    counterexample: RankCounterexample | None
    boxes: int
    seconds: float
    undecided: int
    reason: str
    poles: tuple[dict[str, float], ...] = field(default=())
    hard_states: tuple[dict[str, float], ...] = field(default=(), repr=False)

    @property
    def boxes_per_second(self) -> float:
        return self.boxes / self.seconds if self.seconds > 0 else float("inf")


class _Problem(PairEvaluator):
    """The pair, plus its Kalman columns computed exactly (minors)."""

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
        level, j = divmod(index, self.m)
        while len(self.levels) <= level:
            self.levels.append(self.dA.matmul(self.levels[-1]))
        return self.levels[level].extract(list(range(self.n)), [j])

    def label(self, index: int) -> str:
        level, j = divmod(index, self.m)
        power = "" if level == 0 else ("A " if level == 1 else f"A^{level} ")
        return f"{power}B[:,{j}]"

    def minor(self, columns: Sequence[int]) -> Minor | None:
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
        return len(self.symbols)


def _tidy(factor: sp.Expr) -> sp.Expr:
    """sin^2 + cos^2 -> 1 and the like, for small trigonometric factors."""
    if factor.has(sp.sin, sp.cos) and sp.count_ops(factor) <= 40:
        return sp.trigsimp(factor)
    return factor


def _subsets_at(problem: _Problem, x, columns: int | None) -> tuple[int, ...] | None:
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


class _FactorEnclosure:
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
            from proofs.rigorous import ArbFunction, bounds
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


@dataclass
class _Budget:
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


def certify_controllable(A: sp.MatrixBase, B: sp.MatrixBase, symbols: Sequence[sp.Symbol],
                         domain: Sequence[tuple[float, float]], *, max_boxes: int = 20_000,
                         time_limit: float | None = None, max_minors: int = 16,
                         on_progress: Callable[[int, float], None] | None = None
                         ) -> RankCertificate:
    r"""Prove or refute :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on a box.

    Parameters
    ----------
    A, B :
        ``n x n`` and ``n x m`` sympy matrices in ``symbols`` (functions as in
        :mod:`proofs.rigorous`; removable quotients are regularised here).
    domain :
        ``[(low, high), ...]`` per symbol.
    max_boxes, time_limit :
        Budget of the branch and bound (box evaluations; seconds for everything).
    max_minors :
        How many maximal minors may be computed.
    on_progress :
        Called with ``(boxes, certified_fraction)`` now and then.
    """
    start = time.perf_counter()
    budget = _Budget(max_boxes, None if time_limit is None else start + 0.8 * time_limit,
                     None if time_limit is None else start + time_limit)
    problem = _Problem(A, B, symbols, domain)
    n, m = problem.n, problem.m
    total = Box(tuple(problem.lows), tuple(problem.highs))
    live = [i for i in range(problem.n_symbols) if problem.highs[i] > problem.lows[i]]

    def volume(box: Box) -> float:
        return math.prod(box.highs[i] - box.lows[i] for i in live)

    def done(status, fraction, minors, cex, reason, undecided=0, poles=(), hard=()):
        hard = tuple(dict(zip(problem.names, map(float, x))) for x in hard)
        return RankCertificate(status, fraction, tuple(minors), cex, budget.boxes,
                               time.perf_counter() - start, undecided, reason, tuple(poles),
                               hard)

    centre = 0.5 * (problem.lows + problem.highs)
    if not (problem.A.free_symbols | problem.B.free_symbols):  # a constant pair
        rank = exact_rank(problem.A, problem.B, problem.symbols, list(centre))
        if rank is not None:
            point = dict(zip(problem.names, map(float, centre)))
            if rank == n:
                return done("proved", 1.0, [], None, "constant pair: the Kalman matrix has "
                            f"exact rank {n}")
            cex = RankCounterexample(point, {k: repr(v) for k, v in point.items()}, 0.0, True,
                                     f"constant pair: exact Kalman rank {rank} < {n} (at "
                                     "every state)")
            return done("refuted", 0.0, [], cex, f"the Kalman matrix has exact rank {rank}")
    samples = problem.sample_points(16)
    gaps = [float_kalman_gap(problem.float_kalman(x)) for x in samples]
    # the shortest prefix [B .. A^L B] of full numerical rank at the samples
    level = 0
    for level in range(n):
        cols = m * (level + 1)
        if cols >= n and all(
                float_kalman_gap(problem.float_kalman(x)[:, :cols]) > 1e-9 for x in samples
                if np.all(np.isfinite(problem.float_kalman(x)))):
            break
    prefix = m * (level + 1)
    subsets: list[tuple[int, ...]] = []
    if math.comb(prefix, n) <= 12:
        subsets = [tuple(c) for c in itertools.combinations(range(prefix), n)]
    else:
        for x in samples:
            s = _subsets_at(problem, x, prefix)
            if s is not None and s not in subsets:
                subsets.append(s)
    # 1. scalar conditions: minors and the sign of each factor over its own variables
    minors: list[Minor] = []
    signs: dict[sp.Expr, object] = {}

    def factor_certificate(factor: sp.Expr, zeros: bool = False):
        """certify_sign on the factor's own variables; None for a constant or (unless
        ``zeros``: then the search for a certified zero is the point) a factor that
        already changes sign between two sample states."""
        key = (factor, zeros)
        if key not in signs:
            own = [s for s in problem.symbols if s in factor.free_symbols]
            signs[key] = None
            if own and (zeros or not _changes_sign(problem, factor, samples)):
                sub = [problem.domain[problem.symbols.index(s)] for s in own]
                left = budget.left()
                cap = max(1500, (budget.max_boxes - budget.boxes) // 2) if zeros else 1500
                cert = certify_sign(factor, own, sub, max_boxes=cap,
                                    min_width=1e-9 if zeros else 1e-6,
                                    time_limit=None if left is None else max(left / 4, 0.05))
                budget.boxes += cert.boxes
                signs[key] = cert
        return signs[key]

    def globally_nonzero(factor: sp.Expr) -> bool:
        cert = factor_certificate(factor)
        if cert is None:
            return (not (factor.free_symbols & set(problem.symbols))
                    and _FactorEnclosure(factor, problem.symbols).nonzero(total))
        return cert.sign is not None

    for subset in subsets:
        if len(minors) >= max_minors or budget.out():
            break
        minor = problem.minor(subset)
        if minor is None:
            continue
        minors.append(minor)
        if all(globally_nonzero(f) for f in minor.factors):
            if on_progress is not None:
                on_progress(budget.boxes, 1.0)
            return done("proved", 1.0, [minor], None,
                        f"the minor {minor} has every factor of constant sign on the domain "
                        "(arb branch and bound)")
    if not minors:
        ranked = [x for _, x in sorted(zip(gaps, samples), key=_first)][:4]
        cex = _refute(problem, ranked, budget)
        if cex is not None:
            return done("refuted", 0.0, [], cex, "every maximal minor of the Kalman matrix "
                        "is identically zero", hard=ranked)
        return done("unknown", 0.0, [], None, "no nonzero maximal minor found", hard=ranked)
    # 2. refutation for m = 1: a certified sign change of a factor of det K
    if m == 1 and n == prefix:
        minor = minors[0]
        missing = 0.0
        poles = []
        for factor in minor.factors:
            cert = factor_certificate(factor, zeros=True)
            if cert is None or cert.sign is not None:
                continue
            missing += 1 - cert.certified_fraction
            for zero in cert.zeros:
                point = _full_point(problem, zero.point)
                if factor in minor.denominator_factors:
                    poles.append(dict(zip(problem.names, map(float, point))))
                    continue
                cex = _confirm_zero(problem, point, zero)
                if cex is not None:
                    return done("refuted", max(0.0, 1 - missing), minors, cex,
                                f"det K = {sp.factor(minor.expression)}: its factor "
                                f"{factor} vanishes inside the domain", 1, poles)
        reason = ("A or B has a pole inside the domain" if poles else
                  f"det K = {sp.factor(minor.expression)} not proved nonzero everywhere "
                  "(budget spent, no certified sign change)")
        return done("unknown", max(0.0, 1 - missing), minors, None, reason, 1, poles)
    # 3. covering by pieces, each with one minor proved nonzero on it
    return _cover(problem, minors, subsets, globally_nonzero, budget, total, volume,
                  on_progress, done, max_minors)


def _changes_sign(problem: _Problem, factor: sp.Expr, samples) -> bool:
    fn = float_matrix_function(sp.Matrix([[factor]]), problem.symbols)
    values = [float(fn(x)[0, 0]) for x in samples]
    return any(v > 0 for v in values) and any(v < 0 for v in values)


def _first(pair):
    return (pair[0] if math.isfinite(pair[0]) else math.inf)


def _full_point(problem: _Problem, partial: dict[str, float]) -> np.ndarray:
    """A zero of a factor in its own variables, completed with the domain centre."""
    x = 0.5 * (problem.lows + problem.highs)
    for i, name in enumerate(problem.names):
        if name in partial:
            x[i] = partial[name]
    return x


def _confirm_zero(problem: _Problem, x: np.ndarray, zero) -> RankCounterexample | None:
    A, B = problem.A_at(list(x)), problem.B_at(list(x))
    if A is None or B is None:
        return None
    gap = kalman_gap(A, B, problem.scaling)
    point = {name: float(v) for name, v in zip(problem.names, x)}
    how = ("det K changes sign across the state (two states 1 ulp apart with opposite signs "
           "proved with arb: a zero lies between them, intermediate value theorem)"
           if zero.bracket is not None else "det K is exactly 0 there (arb)")
    return RankCounterexample(point, {k: repr(v) for k, v in point.items()}, float(gap),
                              True, how + f"; Kalman gap at 50 digits {float(gap):.2g}")


def _cover(problem, minors, subsets, globally_nonzero, budget, total, volume, on_progress,
           done, max_minors):
    n_sym = problem.n_symbols
    symbols = problem.symbols
    encs: dict[sp.Expr, _FactorEnclosure] = {}

    def open_factors(minor: Minor) -> list[_FactorEnclosure]:
        out = []
        for f in minor.factors:
            if f not in encs:
                encs[f] = _FactorEnclosure(f, symbols)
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
                    subset = _subsets_at(problem, np.array(box.midpoint()), None)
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
    fraction = min(1.0, proved / total_volume)
    chosen = [conditions[k][0] for k in sorted(used)]
    if not leaves:
        return done("proved", 1.0, chosen, None,
                    f"the domain is covered by pieces, each with one of {len(chosen)} maximal "
                    "minors proved nonzero on it (arb branch and bound)")
    starts = sorted(leaves, key=volume, reverse=True)[:64]
    ranked = sorted(starts, key=lambda b: _first((float_kalman_gap(problem.float_kalman(
        np.array(b.midpoint()))), 0)))
    hard = [np.array(b.midpoint()) for b in ranked[:8]]
    cex = _refute(problem, hard[:4], budget)
    if cex is not None:
        return done("refuted", fraction, chosen, cex,
                    f"rank deficient at the state below; {len(leaves)} pieces undecided",
                    len(leaves), hard=hard)
    return done("unknown", fraction, chosen, None,
                f"{len(leaves)} pieces undecided (budget spent or minors vanish there) and no "
                "rank-deficient state found", len(leaves), hard=hard)




def _refute(problem: _Problem, starts: Sequence[np.ndarray], budget: _Budget
            ) -> RankCounterexample | None:
    mode = find_uncontrollable_mode(problem, starts, deadline=budget.final)
    if mode is None:
        return None
    floats = [mode.point[name] for name in problem.names]
    rank = exact_rank(problem.A, problem.B, problem.symbols, floats)
    if rank is not None and rank < problem.n:  # rational there: an exact certificate
        point = dict(zip(problem.names, floats))
        return RankCounterexample(point, {k: repr(v) for k, v in point.items()}, 0.0, True,
                                  f"exact Kalman rank {rank} < {problem.n} at this rational "
                                  "state", mode.eigenvalue)
    return RankCounterexample(mode.point, mode.exact, mode.kalman_gap, False, mode.how,
                              mode.eigenvalue)
