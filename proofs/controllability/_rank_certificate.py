r"""Certify :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` over a box, or refute it at a state.

For a state-dependent pair :math:`(A(x), B(x))` on a box :math:`X`
(``shared/spec/sdc-checker.md``, property 3), :func:`certify_controllable` works in
three steps.

1. **Scalar conditions.**  Maximal minors of a prefix :math:`[B, \dots, A^LB]` of the
   Kalman matrix (the shortest prefix of full rank at sample states) are computed
   exactly -- transcendental atoms (``sin δ``, a chord slope ...) become symbols, so the
   determinant is a rational function computed in a polynomial domain -- and factored.
   A minor is nonzero where every factor is; each factor's sign is proved over the box
   of *its own* variables by :func:`proofs.intervals._sign.certify_sign` (arb branch and
   bound).  One minor with every factor of constant sign proves the property on all of X.
2. **Covering** (m > 1).  Otherwise X is split until each piece has *some* minor whose
   factors are all proved nonzero on it (new minors are chosen at hard pieces by a
   pivoted QR of the Kalman matrix there); the volume of the proved pieces is the
   certified fraction.
3. **Refutation.**  For m = 1 the determinant is the only minor: a certified sign
   change of a numerator factor (intermediate value theorem, both signs proved with
   arb) is a rank-deficient state.  For m > 1 rank deficiency means a mode of A whose
   left eigenvector is orthogonal to B (PBH); :func:`proofs.controllability._mode_search.find_uncontrollable_mode`
   solves those equations from the undecided pieces, refines the state to 60 digits and
   confirms the rank deficiency at 50 digits (:func:`proofs.controllability._pbh.kalman_gap` below
   :data:`proofs.controllability._pbh.RANK_TOL`).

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

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import flint
import numpy as np
import sympy as sp

from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors, Minor, subsets_at
from vehicle_workbench.proofs.controllability._minor_cover import Budget, FactorEnclosure, cover
from vehicle_workbench.proofs.controllability._mode_search import (
    find_uncontrollable_mode,
    float_kalman_gap,
    float_matrix_function,
)
from vehicle_workbench.proofs.controllability._pbh import exact_rank, kalman_gap
from vehicle_workbench.proofs.intervals._sign import Box, certify_sign

__all__ = ["Minor", "RankCounterexample", "RankCertificate", "certify_controllable"]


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
        :mod:`proofs.intervals._enclosure`; removable quotients are regularised here).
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
    budget = Budget(max_boxes, None if time_limit is None else start + 0.8 * time_limit,
                     None if time_limit is None else start + time_limit)
    problem = KalmanMinors(A, B, symbols, domain)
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
            s = subsets_at(problem, x, prefix)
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
                    and FactorEnclosure(factor, problem.symbols).nonzero(total))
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
                cex = _confirm_zero(problem, point, zero, factor)
                if cex is not None:
                    return done("refuted", max(0.0, 1 - missing), minors, cex,
                                f"det K = {sp.factor(minor.expression)}: its factor "
                                f"{factor} vanishes inside the domain", 1, poles)
        reason = ("A or B has a pole inside the domain" if poles else
                  f"det K = {sp.factor(minor.expression)} not proved nonzero everywhere "
                  "(budget spent, no certified sign change)")
        return done("unknown", max(0.0, 1 - missing), minors, None, reason, 1, poles)
    # 3. covering by pieces, each with one minor proved nonzero on it
    done_cover = cover(problem, minors, set(subsets), globally_nonzero, budget, total, volume,
                       on_progress, max_minors)
    chosen = done_cover.minors
    leaves = done_cover.leaves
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
        return done("refuted", done_cover.fraction, chosen, cex,
                    f"rank deficient at the state below; {len(leaves)} pieces undecided",
                    len(leaves), hard=hard)
    return done("unknown", done_cover.fraction, chosen, None,
                f"{len(leaves)} pieces undecided (budget spent or minors vanish there) and no "
                "rank-deficient state found", len(leaves), hard=hard)


def _changes_sign(problem: KalmanMinors, factor: sp.Expr, samples) -> bool:
    fn = float_matrix_function(sp.Matrix([[factor]]), problem.symbols)
    values = [float(fn(x)[0, 0]) for x in samples]
    return any(v > 0 for v in values) and any(v < 0 for v in values)


def _first(pair):
    return (pair[0] if math.isfinite(pair[0]) else math.inf)


def _full_point(problem: KalmanMinors, partial: dict[str, float]) -> np.ndarray:
    """A zero of a factor in its own variables, completed with the domain centre."""
    x = 0.5 * (problem.lows + problem.highs)
    for i, name in enumerate(problem.names):
        if name in partial:
            x[i] = partial[name]
    return x


def _refine_bracket(factor: sp.Expr, symbols, bracket, dps: int = 60) -> list | None:
    """Bisect the segment between two states where ``factor`` has certified opposite
    signs, in arb at ``dps`` digits, down to a ``dps``-digit state (the zero the
    intermediate value theorem puts there lies within 10**-dps of it)."""
    from vehicle_workbench.proofs.controllability._pbh import exact
    from vehicle_workbench.proofs.intervals._enclosure import ArbFunction

    names = [str(s) for s in symbols]
    with flint.ctx.workdps(dps + 10):
        fn = ArbFunction(factor, tuple(symbols))
        a = [exact(bracket[0][n]) for n in names]
        b = [exact(bracket[1][n]) for n in names]
        fa = fn(a)
        if not (fa > 0 or fa < 0):
            return None
        positive = fa > 0
        for _ in range(4 * dps):
            mid = [(p + q) / 2 for p, q in zip(a, b)]
            fm = fn(mid)
            if fm.is_zero():
                return mid
            if not (fm > 0 or fm < 0):
                return mid  # the enclosure reached 0 at this precision: close enough
            if (fm > 0) == positive:
                a = mid
            else:
                b = mid
        return [(p + q) / 2 for p, q in zip(a, b)]


def _confirm_zero(problem: KalmanMinors, x: np.ndarray, zero, factor) -> RankCounterexample | None:
    point = {name: float(v) for name, v in zip(problem.names, x)}
    exact_point = {k: repr(v) for k, v in point.items()}
    if zero.bracket is not None:
        own = [s for s in problem.symbols if s in factor.free_symbols]
        refined = _refine_bracket(factor, own, zero.bracket)
        if refined is not None:
            for s, ball in zip(own, refined):
                exact_point[str(s)] = ball.mid().str(50, radius=False)
    coords = [exact_point[n] for n in problem.names]
    A, B = problem.A_at(coords), problem.B_at(coords)
    if A is None or B is None:
        return None
    gap = kalman_gap(A, B, problem.scaling)
    how = ("det K changes sign across the state (two states 1 ulp apart with opposite signs "
           "proved with arb: a zero lies between them, intermediate value theorem; bisected "
           "to 50 digits)" if zero.bracket is not None else "det K is exactly 0 there (arb)")
    return RankCounterexample(point, exact_point, float(gap), True,
                              how + f"; Kalman gap at the 50-digit state {float(gap):.2g}")


def _refute(problem: KalmanMinors, starts: Sequence[np.ndarray], budget: Budget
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
