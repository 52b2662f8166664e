r"""Certify :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` over a box, or refute it
at a state.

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
   left eigenvector is orthogonal to B (PBH);
   :func:`proofs.controllability._mode_search.find_uncontrollable_mode` solves those
   equations from the undecided pieces, refines the state to 60 digits and confirms the
   rank deficiency at 50 digits (:func:`proofs.controllability._pbh.kalman_gap` below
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
from vehicle_workbench.proofs.controllability._minor_cover import FactorEnclosure, cover
from vehicle_workbench.proofs.controllability._mode_search import (
    find_uncontrollable_mode,
    float_kalman_gap,
    float_matrix_function,
)
from vehicle_workbench.proofs.controllability._pbh import exact_rank, kalman_gap
from vehicle_workbench.proofs.infra.budget import (
    FACTOR_SIGN,
    MIN_SECONDS,
    RANK_BRANCH_AND_BOUND,
    Budget,
)
from vehicle_workbench.proofs.intervals import Box, SignCertificate, certify_sign, readable

__all__ = ["Minor", "RankCounterexample", "RankCertificate", "certify_controllable"]


@dataclass(frozen=True)
class RankCounterexample:
    r"""A state where the rank is < n.

    ``point`` is the state as floats; ``exact`` the state at which the test was made
    (decimal strings, up to 50 digits); ``gap`` the relative singular value there;
    ``certified`` whether it is a proof (exact rank, or a certified sign change of det K)
    rather than a 50-digit numerical confirmation; ``how`` says which.

    Three kinds: the exact rank over :math:`\mathbb{Q}` at a rational state (a proof);
    for ``m = 1``, a zero of :math:`\det K` located by the intermediate value theorem
    between two states of arb-proved opposite sign (a proof that the rank drops at a
    state within about :math:`10^{-50}` of ``exact``); else a PBH mode confirmed at 50
    digits (``certified`` False).

    Attributes
    ----------
    point : dict of str to float
        The state, rounded to floats.
    exact : dict of str to str
        The state at which the test was made (decimal strings, up to 50 digits).
    gap : float
        The 50-digit Kalman gap :math:`\sigma_n/\sigma_1` there (0 for an exact rank).
    certified : bool
        True for a proof, False for a 50-digit numerical confirmation.
    how : str
        How it was found and confirmed, for the report.
    eigenvalue : complex or None
        The uncontrollable mode, when a PBH search found it.

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> A = sp.Matrix([[0, 1], [0, 0]]); B = sp.Matrix([[0], [x1]])
    >>> cex = certify_controllable(A, B, (x1, x2), [(-1, 1), (-1, 1)],
    ...                            max_boxes=200).counterexample
    >>> cex.point, cex.certified
    ({'x1': 0.0, 'x2': 0.0}, True)
    >>> print(cex.how)
    det K is exactly 0 there (arb); Kalman gap at the 50-digit state 0
    """

    point: dict[str, float]
    exact: dict[str, str]
    gap: float
    certified: bool
    how: str
    eigenvalue: complex | None = None


@dataclass(frozen=True)
class RankCertificate:
    r"""Outcome of :func:`certify_controllable` (status ``proved``/``refuted``/``unknown``).

    ``proved``: :math:`\operatorname{rank} K(x) = n` for every :math:`x` of the closed
    box (one minor, or one minor per piece of a cover, has every factor proved nonzero
    with arb).  ``refuted``: ``counterexample`` is a rank-deficient state.
    ``unknown``: neither, within the budget.

    Attributes
    ----------
    status : str
        ``"proved"``, ``"refuted"`` or ``"unknown"``.
    certified_fraction : float
        The share of the box's volume on which the rank is proved to be ``n``.
    minors : tuple of Minor
        The minors used (the proving one, or those of the cover).
    counterexample : RankCounterexample or None
        The rank-deficient state, when ``refuted``.
    boxes : int
        Box evaluations spent.
    seconds : float
        Wall-clock time.
    undecided : int
        The number of pieces left undecided.
    reason : str
        One sentence on how the status was reached.
    poles : tuple of dict
        States where a denominator factor of a minor vanishes (a pole of A or B).
    hard_states : tuple of dict
        The states of smallest Kalman gap among the undecided pieces (starts for a
        further search, e.g. of stabilizability).

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> A = sp.Matrix([[0, 1], [0, 0]]); B = sp.Matrix([[0], [1 + x1**2]])
    >>> cert = certify_controllable(A, B, (x1, x2), [(-1, 1), (-1, 1)], max_boxes=200)
    >>> cert.status, cert.certified_fraction, cert.counterexample, cert.undecided
    ('proved', 1.0, None, 0)
    >>> print(cert.reason)
    the minor det[B[:,0], A B[:,0]] = const · (x1**2 + 1) has every factor of constant
    sign on the domain (arb branch and bound)
    >>> cert.boxes_per_second > 0
    True
    """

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
        """Throughput of the branch and bound (infinite when no time was measured)."""
        return self.boxes / self.seconds if self.seconds > 0 else float("inf")


def certify_controllable(
    A: sp.MatrixBase,
    B: sp.MatrixBase,
    symbols: Sequence[sp.Symbol],
    domain: Sequence[tuple[float, float]],
    *,
    max_boxes: int = 20_000,
    time_limit: float | None = None,
    budget: Budget | None = None,
    max_minors: int = 16,
    on_progress: Callable[[int, float], None] | None = None,
) -> RankCertificate:
    r"""Prove or refute :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on a box.

    The Kalman rank condition: the (frozen) pair :math:`(A(x), B(x))` is controllable
    at :math:`x` iff :math:`K(x) = [B, AB, \dots, A^{n-1}B](x)` has rank :math:`n`, iff
    some :math:`n \times n` minor of :math:`K(x)` is nonzero.  ``proved`` means this
    holds at every state of the closed box: exact minors are factored and each
    factor's sign is proved by arb branch and bound
    (:func:`~vehicle_workbench.proofs.intervals.certify_sign`), on the whole box or,
    for ``m > 1``, on each piece of a cover (:func:`cover`).  ``refuted`` comes with a
    rank-deficient state (:class:`RankCounterexample`): exact, by the intermediate
    value theorem on a factor of :math:`\det K` (``m = 1``), or a PBH mode confirmed at
    50 digits.  A constant rational pair is decided by its exact rank.

    Parameters
    ----------
    A, B : sympy.Matrix
        ``n x n`` and ``n x m`` sympy matrices in ``symbols`` (functions as in
        :mod:`proofs.intervals._enclosure`; removable quotients are regularised here).
    symbols : sequence of sympy.Symbol
        The state variables, in the order of ``domain``.
    domain : sequence of (float, float)
        ``[(low, high), ...]`` per symbol.
    max_boxes : int
        Box evaluations the branch and bound may spend (used only when ``budget`` is
        None).
    time_limit : float or None
        Seconds for everything (None: no limit; used only when ``budget`` is None).
    budget : Budget or None
        The budget itself (:class:`~proofs.infra.budget.Budget`), in place of ``max_boxes`` and
        ``time_limit``: the branch and bound takes the share
        :data:`~proofs.infra.budget.RANK_BRANCH_AND_BOUND` of its time, the search for a
        rank-deficient state the rest.  Its deadline and box pool (and its ancestors')
        bound the call, and every box spent is charged to it.  None: a fresh
        ``Budget(time_limit, max_boxes=max_boxes)``.
    max_minors : int
        How many maximal minors may be computed.
    on_progress : callable or None
        Called with ``(boxes, certified_fraction)`` now and then.

    Returns
    -------
    RankCertificate
        The status (``proved``, ``refuted`` or ``unknown``), the certified fraction of
        the box, the minors used, a counterexample when refuted, and the cost.

    Examples
    --------
    A double integrator whose input gain :math:`1 + x_1^2` never vanishes, and one
    whose gain :math:`x_1 - 1/3` does:

    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> A = sp.Matrix([[0, 1], [0, 0]])
    >>> certify_controllable(A, sp.Matrix([[0], [1 + x1**2]]), (x1, x2),
    ...                      [(-1, 1), (-1, 1)], max_boxes=200).status
    'proved'
    >>> cert = certify_controllable(A, sp.Matrix([[0], [x1 - sp.Rational(1, 3)]]),
    ...                             (x1, x2), [(-1, 1), (-1, 1)],
    ...                             budget=Budget(5.0, max_boxes=200))
    >>> cert.status, cert.counterexample.exact["x1"][:12], cert.counterexample.certified
    ('refuted', '0.3333333333', True)
    >>> cert.reason
    'det K = -(3*x1 - 1)**2/9: its factor 3*x1 - 1 vanishes inside the domain'
    """
    start = time.perf_counter()
    if budget is None:
        budget = Budget(time_limit, max_boxes=max_boxes)
    own = budget.child()  # the caller's deadline and box pool; counts this call's boxes
    search = own.share(RANK_BRANCH_AND_BOUND)  # of the whole call, minors included
    run = _Run(KalmanMinors(A, B, symbols, domain), own, search, start)
    problem = run.problem
    constant = _constant_pair(run)
    if constant is not None:
        return constant
    samples = problem.sample_points(16)
    prefix, subsets = _candidate_subsets(problem, samples)
    signs = _FactorSigns(problem, samples, run.search, run.total)
    # 1. scalar conditions: minors and the sign of each factor over its own variables
    minors, proved = _scalar_conditions(problem, subsets, signs, run.search, max_minors)
    if proved is not None:
        if on_progress is not None:
            on_progress(run.budget.boxes, 1.0)
        return run.done(
            "proved",
            1.0,
            [proved],
            None,
            f"the minor {proved} has every factor of constant sign on the domain "
            "(arb branch and bound)",
        )
    if not minors:
        return _without_minors(run, samples)
    # 2. refutation for m = 1: a certified sign change of a factor of det K
    if problem.m == 1 and problem.n == prefix:
        return _refute_by_sign_change(run, minors[0], signs)
    # 3. covering by pieces, each with one minor proved nonzero on it
    return _cover_and_refute(run, minors, subsets, signs, on_progress, max_minors)


class _Run:
    """One call of :func:`certify_controllable`: the pair on its box, the call's budget,
    the branch and bound's share of it, and the construction of the certificate."""

    def __init__(self, problem: KalmanMinors, budget: Budget, search: Budget, start: float):
        self.problem = problem
        self.budget = budget
        self.search = search
        self.start = start
        self.total = Box(tuple(problem.lows), tuple(problem.highs))
        self.live = [i for i in range(problem.n_symbols) if problem.highs[i] > problem.lows[i]]

    def volume(self, box: Box) -> float:
        """Volume over the states of nonzero width."""
        return math.prod(box.highs[i] - box.lows[i] for i in self.live)

    def done(
        self, status, fraction, minors, cex, reason, undecided=0, poles=(), hard=()
    ) -> RankCertificate:
        hard = tuple(dict(zip(self.problem.names, map(float, x))) for x in hard)
        return RankCertificate(
            status,
            fraction,
            tuple(minors),
            cex,
            self.budget.boxes,
            time.perf_counter() - self.start,
            undecided,
            reason,
            tuple(poles),
            hard,
        )


def _constant_pair(run: _Run) -> RankCertificate | None:
    """The exact rank of a constant pair's Kalman matrix, when it can be computed."""
    problem = run.problem
    if problem.A.free_symbols | problem.B.free_symbols:
        return None
    centre = 0.5 * (problem.lows + problem.highs)
    rank = exact_rank(problem.A, problem.B, problem.symbols, list(centre))
    if rank is None:
        return None
    n = problem.n
    if rank == n:
        return run.done(
            "proved", 1.0, [], None, f"constant pair: the Kalman matrix has exact rank {n}"
        )
    point = dict(zip(problem.names, map(float, centre)))
    cex = RankCounterexample(
        point,
        {k: repr(v) for k, v in point.items()},
        0.0,
        True,
        f"constant pair: exact Kalman rank {rank} < {n} (at every state)",
    )
    return run.done("refuted", 0.0, [], cex, f"the Kalman matrix has exact rank {rank}")


def _candidate_subsets(problem: KalmanMinors, samples) -> tuple[int, list[tuple[int, ...]]]:
    """The shortest prefix ``[B .. A^L B]`` of full numerical rank at the samples (its
    column count) and the column subsets whose minors are tried first: all ``n`` of the
    prefix when there are at most 12, else the pivoted-QR choice at each sample."""
    n, m = problem.n, problem.m
    level = 0
    for level in range(n):
        cols = m * (level + 1)
        if cols >= n and all(
            float_kalman_gap(problem.float_kalman(x)[:, :cols]) > 1e-9
            for x in samples
            if np.all(np.isfinite(problem.float_kalman(x)))
        ):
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
    return prefix, subsets


class _FactorSigns:
    """Sign certificates of factors over the box of their own variables, memoised."""

    #: Box cap of one factor's sign certificate (a search for zeros may take more).
    BOXES = 1500

    def __init__(self, problem: KalmanMinors, samples, budget: Budget, total: Box):
        self.problem = problem
        self.samples = samples
        self.budget = budget
        self.total = total
        self._memo: dict[tuple[sp.Expr, bool], SignCertificate | None] = {}

    def certificate(self, factor: sp.Expr, zeros: bool = False) -> SignCertificate | None:
        """certify_sign on the factor's own variables; None for a constant or (unless
        ``zeros``: then the search for a certified zero is the point) a factor that
        already changes sign between two sample states."""
        key = (factor, zeros)
        if key not in self._memo:
            self._memo[key] = None
            self._memo[key] = self._certify(factor, zeros)
        return self._memo[key]

    def _certify(self, factor: sp.Expr, zeros: bool) -> SignCertificate | None:
        problem = self.problem
        own = [s for s in problem.symbols if s in factor.free_symbols]
        if not own or (not zeros and _changes_sign(problem, factor, self.samples)):
            return None
        sub = [problem.domain[problem.symbols.index(s)] for s in own]
        left = self.budget.boxes_left()
        cap = max(self.BOXES, left // 2) if zeros and left is not None else self.BOXES
        piece = self.budget.share(FACTOR_SIGN, floor=MIN_SECONDS)
        cert = certify_sign(
            factor,
            own,
            sub,
            max_boxes=cap,
            min_width=1e-9 if zeros else 1e-6,
            time_limit=piece.remaining(),
        )
        piece.spend(cert.boxes)
        return cert

    def nonzero(self, factor: sp.Expr) -> bool:
        """Whether the factor is proved nonzero on the whole box."""
        cert = self.certificate(factor)
        if cert is None:
            return not (factor.free_symbols & set(self.problem.symbols)) and FactorEnclosure(
                factor, self.problem.symbols
            ).nonzero(self.total)
        return cert.sign is not None


def _scalar_conditions(
    problem: KalmanMinors, subsets, signs: _FactorSigns, budget: Budget, max_minors: int
) -> tuple[list[Minor], Minor | None]:
    """The nonzero minors of ``subsets`` in turn, until one has every factor proved
    nonzero on the box (returned second), ``max_minors`` or the budget."""
    minors: list[Minor] = []
    for subset in subsets:
        if len(minors) >= max_minors or budget.expired():
            break
        minor = problem.minor(subset)
        if minor is None:
            continue
        minors.append(minor)
        if all(signs.nonzero(f) for f in minor.factors):
            return minors, minor
    return minors, None


def _without_minors(run: _Run, samples) -> RankCertificate:
    """No nonzero minor: refute from the samples of smallest Kalman gap, or unknown."""
    problem = run.problem
    gaps = [float_kalman_gap(problem.float_kalman(x)) for x in samples]
    ranked = [x for _, x in sorted(zip(gaps, samples), key=_first)][:4]
    cex = _refute(problem, ranked, run.budget)
    large = f"no exact minor computed: {problem.too_large[0][1]}" if problem.too_large else ""
    if cex is not None:
        return run.done(
            "refuted",
            0.0,
            [],
            cex,
            large or "every maximal minor of the Kalman matrix is identically zero",
            hard=ranked,
        )
    return run.done(
        "unknown", 0.0, [], None, large or "no nonzero maximal minor found", hard=ranked
    )


def _refute_by_sign_change(run: _Run, minor: Minor, signs: _FactorSigns) -> RankCertificate:
    """m = 1: det K is the only minor; a certified zero of a numerator factor refutes."""
    problem = run.problem
    missing = 0.0
    poles = []
    for factor in minor.factors:
        cert = signs.certificate(factor, zeros=True)
        if cert is None or cert.sign is not None:
            continue
        missing += 1 - cert.certified_fraction
        for zero in cert.zeros:
            point = _full_point(problem, zero.point)
            if factor in minor.denominator_factors:
                poles.append(dict(zip(problem.names, map(float, point))))
                continue
            cex = _confirm_zero(
                problem, point, zero, factor, _multiplicity(minor.expression, factor)
            )
            if cex is not None:
                return _refuted_at(run, minor, cex, factor, "vanishes", missing, poles)
    if not poles:
        for factor in minor.numerator_factors:
            cex = _touching_zero(problem, factor)
            if cex is not None:
                touches = "touches 0 without changing sign"
                return _refuted_at(run, minor, cex, factor, touches, missing, poles)
    reason = (
        "A or B has a pole inside the domain"
        if poles
        else f"det K = {readable(sp.factor(minor.expression))} not proved nonzero "
        "everywhere (budget spent, no certified sign change, no exact touching zero)"
    )
    return run.done("unknown", max(0.0, 1 - missing), [minor], None, reason, 1, poles)


def _refuted_at(run: _Run, minor: Minor, cex, factor, how: str, missing: float, poles):
    """``refuted`` at a zero of ``factor`` of det K (``how`` it vanishes there)."""
    return run.done(
        "refuted",
        max(0.0, 1 - missing),
        [minor],
        cex,
        f"det K = {readable(sp.factor(minor.expression))}: its factor "
        f"{readable(factor)} {how} inside the domain",
        1,
        poles,
    )


#: A factor is solved for its touching zeros when it is a polynomial in at most this many
#: states, of at most this total degree and this many terms (Groebner bases grow fast).
TOUCHING_STATES, TOUCHING_DEGREE, TOUCHING_TERMS = 3, 8, 80


def _touching_zero(problem: KalmanMinors, factor: sp.Expr) -> RankCounterexample | None:
    r"""A zero of ``factor`` where it does not change sign, solved exactly.

    A factor :math:`g \ge 0` that touches 0 (a sum of squares such as
    :math:`81(x_2 - x_1)^2 + (9x_1^2 - 2)^2`, zero at :math:`x_1 = x_2 = \sqrt2/3`) has no
    sign change for the intermediate value theorem to find; there :math:`\nabla g = 0`
    too.  The polynomial system :math:`g = \partial_1 g = \dots = 0` is solved exactly
    (a Groebner basis, :func:`sympy.solve_poly_system`; coefficients may be algebraic or
    transcendental constants); at a real solution in the box where ``g`` simplifies to 0,
    :math:`\det K = 0` exactly, so the rank drops: a proof, at an algebraic state.
    """
    own = [s for s in problem.symbols if s in factor.free_symbols]
    if not own or len(own) > TOUCHING_STATES:
        return None
    # |x_i| of a state: one polynomial piece per orthant, |x_i| = sign * x_i there
    absolutes = sorted({a for a in factor.atoms(sp.Abs) if a.args[0] in own}, key=str)
    if len(absolutes) > 2 or any(a.args[0] not in own for a in factor.atoms(sp.Abs)):
        return None
    index = {s: problem.symbols.index(s) for s in own}
    for signs in itertools.product((1, -1), repeat=len(absolutes)):
        piece = factor.xreplace({a: s * a.args[0] for a, s in zip(absolutes, signs)})
        for values in _critical_zeros(piece, own):
            if not all(s * a.args[0].subs(values) >= 0 for a, s in zip(absolutes, signs)):
                continue  # a zero of the piece outside its orthant
            cex = _at_touching_zero(problem, factor, values, index)
            if cex is not None:
                return cex
    return None


def _critical_zeros(piece: sp.Expr, own: list[sp.Symbol]) -> list[dict]:
    """The real solutions of ``piece = 0`` with its gradient 0, when it is a small
    polynomial in ``own`` (else none)."""
    try:
        poly = sp.Poly(piece, *own)
    except sp.PolynomialError:
        return []
    if (
        poly.total_degree() > TOUCHING_DEGREE
        or len(poly.terms()) > TOUCHING_TERMS
        or poly.free_symbols - set(own)
    ):
        return []
    system = [poly.as_expr()] + [sp.diff(poly.as_expr(), s) for s in own]
    try:
        solutions = sp.solve_poly_system(system, *own) or []
    except (NotImplementedError, sp.PolynomialError, ValueError, TypeError):
        return []
    out = []
    for solution in solutions:
        values = dict(zip(own, solution))
        if all(v.is_real for v in values.values()):
            out.append(values)
    return out


def _at_touching_zero(problem: KalmanMinors, factor, values, index) -> RankCounterexample | None:
    """The counterexample at an exact zero of ``factor`` in the box, or None."""
    if not all(
        sp.Rational(problem.lows[index[s]]) <= v <= sp.Rational(problem.highs[index[s]])
        for s, v in values.items()
    ):
        return None
    if sp.simplify(factor.subs(values)) != 0:
        return None
    exact = {str(s): sp.N(v, 50) for s, v in values.items()}
    point = {
        name: float(exact[name]) if name in exact else float(c)
        for name, c in zip(problem.names, 0.5 * (problem.lows + problem.highs))
    }
    exact_point = {k: (str(exact[k]) if k in exact else repr(v)) for k, v in point.items()}
    coords = [exact_point[n] for n in problem.names]
    A, B = problem.A_at(coords), problem.B_at(coords)
    gap = kalman_gap(A, B, problem.scaling) if A is not None and B is not None else 0.0
    where = ", ".join(f"{s} = {readable(v)}" for s, v in values.items())
    return RankCounterexample(
        point,
        exact_point,
        float(gap),
        True,
        f"det K touches 0 without changing sign at {where}: a real solution of "
        f"{readable(factor)} = 0 with its gradient 0, solved exactly (Groebner "
        f"basis), where the factor is exactly 0; Kalman gap at the 50-digit state "
        f"{float(gap):.2g}",
    )


def _cover_and_refute(
    run: _Run, minors: list[Minor], subsets, signs: _FactorSigns, on_progress, max_minors: int
) -> RankCertificate:
    """m > 1: cover the box by pieces; refute from the largest undecided pieces."""
    problem = run.problem
    done_cover = cover(
        problem,
        minors,
        set(subsets),
        signs.nonzero,
        run.search,
        run.total,
        run.volume,
        on_progress,
        max_minors,
    )
    chosen = done_cover.minors
    leaves = done_cover.leaves
    if not leaves:
        return run.done(
            "proved",
            1.0,
            chosen,
            None,
            f"the domain is covered by pieces, each with one of {len(chosen)} "
            "maximal minors proved nonzero on it (arb branch and bound)",
        )
    starts = sorted(leaves, key=run.volume, reverse=True)[:64]
    ranked = sorted(
        starts,
        key=lambda b: _first((float_kalman_gap(problem.float_kalman(np.array(b.midpoint()))), 0)),
    )
    hard = [np.array(b.midpoint()) for b in ranked[:8]]
    cex = _refute(problem, hard[:4], run.budget)
    if cex is not None:
        return run.done(
            "refuted",
            done_cover.fraction,
            chosen,
            cex,
            f"rank deficient at the state below; {len(leaves)} pieces undecided",
            len(leaves),
            hard=hard,
        )
    return run.done(
        "unknown",
        done_cover.fraction,
        chosen,
        None,
        f"{len(leaves)} pieces undecided (budget spent or minors vanish there) "
        "and no rank-deficient state found",
        len(leaves),
        hard=hard,
    )


def _changes_sign(problem: KalmanMinors, factor: sp.Expr, samples) -> bool:
    fn = float_matrix_function(sp.Matrix([[factor]]), problem.symbols)
    values = [float(fn(x)[0, 0]) for x in samples]
    return any(v > 0 for v in values) and any(v < 0 for v in values)


def _first(pair):
    return pair[0] if math.isfinite(pair[0]) else math.inf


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
    from vehicle_workbench.proofs.intervals import ArbFunction, exact_ball

    names = [str(s) for s in symbols]
    with flint.ctx.workdps(dps + 10):
        fn = ArbFunction(factor, tuple(symbols))
        a = [exact_ball(bracket[0][n]) for n in names]
        b = [exact_ball(bracket[1][n]) for n in names]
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


def _multiplicity(expression: sp.Expr, factor: sp.Expr) -> int | None:
    """How often ``factor`` (up to sign) divides the numerator of ``expression``
    (None: not found among the factors sympy gives)."""
    try:
        _, factors = sp.factor_list(sp.numer(sp.together(expression)))
    except (sp.PolynomialError, ValueError, TypeError, RecursionError):
        return None
    for base, power in factors:
        if sp.expand(base - factor) == 0 or sp.expand(base + factor) == 0:
            return int(power)
    return None


def _confirm_zero(
    problem: KalmanMinors, x: np.ndarray, zero, factor, multiplicity: int | None = None
) -> RankCounterexample | None:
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
    across = (
        "(two states 1 ulp apart with opposite signs proved with arb: a zero lies "
        "between them, intermediate value theorem; bisected to 50 digits)"
    )
    if zero.bracket is None:
        how = "det K is exactly 0 there (arb)"
    elif multiplicity is not None and multiplicity % 2 == 1:
        how = f"det K changes sign across the state {across}"
    elif multiplicity is not None:
        how = (
            f"det K touches 0 at the state without changing sign: its factor "
            f"{readable(factor)}, to the power {multiplicity} in det K, changes sign "
            f"across it {across}"
        )
    else:
        how = f"the factor {readable(factor)} of det K changes sign across the state {across}"
    return RankCounterexample(
        point,
        exact_point,
        float(gap),
        True,
        how + f"; Kalman gap at the 50-digit state {float(gap):.2g}",
    )


def _refute(
    problem: KalmanMinors, starts: Sequence[np.ndarray], budget: Budget
) -> RankCounterexample | None:
    mode = find_uncontrollable_mode(problem, starts, deadline=budget.deadline)
    if mode is None:
        return None
    floats = [mode.point[name] for name in problem.names]
    rank = exact_rank(problem.A, problem.B, problem.symbols, floats)
    if rank is not None and rank < problem.n:  # rational there: an exact certificate
        point = dict(zip(problem.names, floats))
        return RankCounterexample(
            point,
            {k: repr(v) for k, v in point.items()},
            0.0,
            True,
            f"exact Kalman rank {rank} < {problem.n} at this rational state",
            mode.eigenvalue,
        )
    return RankCounterexample(
        mode.point, mode.exact, mode.kalman_gap, False, mode.how, mode.eigenvalue
    )
