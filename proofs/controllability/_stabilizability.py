r"""Stabilizability over a box where the rank test did not prove it: the PBH cascade.

A pair :math:`(A(x), B(x))` is stabilizable at :math:`x` iff every eigenvalue
:math:`\lambda` of :math:`A(x)` with :math:`\operatorname{Re}\lambda \ge 0` has
:math:`\operatorname{rank}[A - \lambda I,\ B] = n` (PBH).  Controllability proved on the
whole box implies it; where the rank test (:func:`certify_controllable`) did not prove
it, :func:`pbh_cascade` tries, cheapest first, each way that settles it exactly:

1. a constant pair: the characteristic polynomial of its uncontrollable part (exact
   Kalman decomposition, Routh-Hurwitz);
2. the Kalman determinant nonsingular off slices of one state, the pair constant and
   exactly stabilizable on each slice (``proved``);
3. an exact root of a factor of the Kalman determinant where the pair is constant and a
   lost mode has :math:`\operatorname{Re}\lambda \ge 0` (``refuted``);
4. PBH at the state where the rank test failed, confirmed by the local,
   scale-invariant test (``refuted``);
5. a PBH search from the rank test's undecided pieces, then a local minimisation of
   the Kalman matrix's smallest singular value (``refuted`` only on an exact verdict).

What none settles is left to the caller with the notes of what was tried.  Given the
dual pair :math:`(A^\top, C^\top)` the same cascade decides detectability.

Examples
--------
>>> import sympy as sp
>>> x1, x2 = sp.symbols("x1 x2", real=True)
>>> pair = PairEvaluator(sp.Matrix([[1, 0], [0, -1]]), sp.Matrix([[0], [1]]), (x1, x2),
...                      ((-1.0, 1.0), (-1.0, 1.0)))
>>> decision, notes = pbh_cascade(pair, RankFacts("unknown", 0.0), Budget(10.0))
>>> decision.status, decision.extra
('refuted', {})
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.controllability._invariant import (
    LeftNullSplit,
    certify_hurwitz,
    left_null_split,
)
from vehicle_workbench.proofs.controllability._kalman_minors import kalman_gram_det
from vehicle_workbench.proofs.controllability._local_pbh import LocalPBH, local_pbh
from vehicle_workbench.proofs.controllability._mode_search import (
    PairEvaluator,
    find_uncontrollable_mode,
)
from vehicle_workbench.proofs.controllability._pbh import (
    DPS,
    exact_stabilizability,
    uncontrollable_modes,
)
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.infra.growth import expanded_terms, symbolic_cost
from vehicle_workbench.proofs.intervals import (
    RemovableQuotient,
    certify_sign,
    constant_sign,
    is_identically_zero,
    readable,
)

__all__ = ["RankFacts", "PBHDecision", "pbh_cascade"]


@dataclass(frozen=True)
class RankFacts:
    """What the rank test established: the cascade's starting points.

    Attributes
    ----------
    status : str
        ``"refuted"`` or ``"unknown"`` (a proved rank needs no cascade).
    certified_fraction : float
        Share of the box's volume where the rank is proved full.
    counterexample : dict of str to float or None
        The state where the rank fails (``refuted``).
    exact_counterexample : dict of str to str or None
        That state as tested (decimal strings) when it is not exactly the floats.
    hard_states : tuple of dict of str to float
        States of the pieces the rank test left undecided (the search starts there).

    Examples
    --------
    >>> RankFacts("refuted", 0.75, {"x1": 0.0}).counterexample
    {'x1': 0.0}
    """

    status: str
    certified_fraction: float
    counterexample: dict[str, float] | None = None
    exact_counterexample: dict[str, str] | None = None
    hard_states: tuple[dict[str, float], ...] = ()


@dataclass(frozen=True)
class PBHDecision:
    """A stabilizability decided by the cascade: ``proved`` on the box, or ``refuted``
    at a concrete state.

    Attributes
    ----------
    status : str
        ``"proved"`` or ``"refuted"``.
    detail : str
        Why, with the numbers (written for controllability of the pair given).
    method : str
        Which step of the cascade decided it.
    counterexample : dict of str to float or None
        The refuting state (``refuted``).
    certified_fraction : float
        1 for ``proved``; for ``refuted``, the rank test's certified share.
    exact_counterexample : dict of str to str or None
        The refuting state as tested, when it is not exactly the floats.
    extra : dict
        ``path`` of a proof, ``eigenvalue`` of a refuting mode.

    Examples
    --------
    >>> PBHDecision("proved", "constant, Hurwitz", "exact", None, 1.0).status
    'proved'
    """

    status: str
    detail: str
    method: str
    counterexample: dict[str, float] | None = None
    certified_fraction: float = 0.0
    exact_counterexample: dict[str, str] | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def pbh_cascade(
    pair: PairEvaluator, rank: RankFacts, budget: Budget, dual: bool = False
) -> tuple[PBHDecision | None, list[str]]:
    r"""Decide stabilizability of ``pair`` over its box where the rank was not proved.

    Parameters
    ----------
    pair : PairEvaluator
        The pair over the box (for detectability, the dual pair).
    rank : RankFacts
        What the rank test of the same pair found.
    budget : Budget
        The searches stop at its deadline (no boxes are drawn from it).
    dual : bool
        The pair is the dual one: the notes speak of observability.

    Returns
    -------
    (PBHDecision or None, list of str)
        The decision, or None when no step settles it, with notes of what was tried
        and found on the way (for the caller's ``unknown``).

    Examples
    --------
    A constant pair whose lost mode :math:`\lambda = 1` is unstable:

    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> pair = PairEvaluator(sp.Matrix([[1, 0], [0, -1]]), sp.Matrix([[0], [1]]),
    ...                      (x1, x2), ((-1.0, 1.0), (-1.0, 1.0)))
    >>> decision, notes = pbh_cascade(pair, RankFacts("refuted", 0.0, {"x1": 0.0,
    ...                                                               "x2": 0.0}),
    ...                               Budget(10.0))
    >>> decision.status, decision.method
    ('refuted', 'exact Kalman decomposition + Routh-Hurwitz (constant pair)')
    """
    word = "observability" if dual else "controllability"
    mode_word = "unobservable" if dual else "uncontrollable"
    constant = _constant_pair_pbh(pair, mode_word)
    if constant is not None:
        return constant, []
    sliced = _root_slices_pbh(pair, mode_word, budget)
    if sliced is not None:
        return sliced, []
    exact_root = _exact_slice_refutation(pair, mode_word, budget)
    if exact_root is not None:
        return exact_root, []
    # the rank counterexample as tested (decimal strings), then the hard states (floats)
    starts: list[list[str] | list[float]] = []
    notes: list[str] = []
    if rank.status == "refuted":
        refuted, note, tested = _pbh_at_rank_counterexample(rank, pair, word, mode_word)
        if refuted is not None:
            return refuted, []
        notes.append(note)
        starts.append(tested)
    starts += [[s[n] for n in pair.names] for s in rank.hard_states]
    mode = (
        find_uncontrollable_mode(
            pair, [[float(v) for v in s] for s in starts], min_real=0.0, deadline=budget.deadline
        )
        if starts
        else None
    )
    if mode is not None:
        return PBHDecision(
            "refuted",
            f"an unstable {mode_word} mode: {mode.how}",
            f"PBH at {DPS} digits (search from the undecided pieces)",
            mode.point,
            rank.certified_fraction,
            exact_counterexample=mode.exact,
            extra={"eigenvalue": mode.eigenvalue},
        ), notes
    if not budget.out_of_time():
        found = _minimised_gap(
            pair,
            [[float(v) for v in s] for s in starts]
            + [list(map(float, x)) for x in pair.sample_points(8)],
            budget,
        )
        if found is not None:
            point, exact, local = found
            return PBHDecision(
                "refuted",
                f"an unstable {mode_word} mode at the state where the "
                f"Kalman matrix is least independent (local minimum of its smallest singular "
                f"value): {local.how}",
                f"local minimisation of σ_min(K) + PBH at {DPS} digits at the state",
                point,
                rank.certified_fraction,
                exact_counterexample=exact,
            ), notes
    return None, notes


def _fmt_state(point: dict[str, float]) -> str:
    return ", ".join(f"{k}={v:.10g}" for k, v in point.items())


def _minimised_gap(
    pair: PairEvaluator, starts: list[list[float]], budget: Budget
) -> tuple[dict[str, float], dict[str, str], LocalPBH] | None:
    """A state with an unstable lost mode where the Kalman gap has a local minimum 0.

    From each start (at most 12), a bounded local minimisation of the scaled Kalman gap
    (its smallest singular value); at a minimum near 0, the state rounded to a short
    rational and the float state itself are tested by the local PBH test; only its exact
    verdict (rational entries at the state) confirms."""
    from scipy.optimize import minimize

    bounds = list(pair.domain)
    for x0 in starts[:12]:
        if budget.out_of_time():
            return None
        with np.errstate(all="ignore"):
            res = minimize(
                lambda x: pair.gap(np.clip(x, *np.array(bounds).T)),
                x0,
                method="Nelder-Mead",
                options={"xatol": 1e-13, "fatol": 1e-16, "maxiter": 4000},
            )
        x = np.clip(res.x, *np.array(bounds).T)
        if not np.isfinite(res.fun) or res.fun > 1e-6:
            continue
        snapped = [sp.nsimplify(float(v), tolerance=1e-7, rational=True) for v in x]
        for point in (
            [str(sp.Float(v, DPS)) if not v.is_Integer else str(v) for v in snapped],
            [repr(float(v)) for v in x],
        ):
            local = local_pbh(pair, point, exact_point=True)
            if local is not None and local.exact and local.refutes(unstable_only=True):
                return (
                    dict(zip(pair.names, (float(sp.Float(v)) for v in point), strict=True)),
                    dict(zip(pair.names, point, strict=True)),
                    local,
                )
    return None


def _constant_pair_pbh(pair: PairEvaluator, mode_word: str) -> PBHDecision | None:
    """A constant pair: its uncontrollable part's characteristic polynomial, exactly."""
    if pair.A.free_symbols | pair.B.free_symbols:
        return None
    decided = exact_stabilizability(pair.A, pair.B)
    if decided is None:
        return None
    ok, poly = decided
    method = "exact Kalman decomposition + Routh-Hurwitz (constant pair)"
    text = (
        f"the pair is constant; its {mode_word} part has characteristic polynomial {poly.as_expr()}"
    )
    if ok:
        return PBHDecision(
            "proved",
            text + ", which is Hurwitz",
            method,
            None,
            1.0,
            extra={"path": "constant-pair"},
        )
    centre = dict(zip(pair.names, (0.5 * (lo + hi) for lo, hi in pair.domain)))
    return PBHDecision(
        "refuted", text + ", which has a root with Re ≥ 0 (at every state)", method, centre, 0.0
    )


#: Seconds (at most) for the sign of one factor of the Kalman determinant in
#: :func:`_root_slices_pbh`, and the most states of a pair it takes on.
_FACTOR_SECONDS, _SLICE_MAX_STATES = 2.0, 4


#: Most terms the expanded Kalman determinant may have, by the bound of
#: :func:`determinant_terms`, before its exact computation (which cannot be interrupted)
#: is tried.  The textbook cart-pole's bound is 405600 (computed in well under a second);
#: a 4-state, 2-input pair with a trigonometric column bounded by 8e14 ran for minutes
#: past any deadline.
MAX_DETERMINANT_TERMS = 10**6


def determinant_terms(M: sp.MatrixBase) -> int:
    r"""An upper bound on the terms of :math:`\det M` expanded: :math:`n!` times the
    product over the rows of the row's largest entry (its expanded terms, by
    :func:`~vehicle_workbench.proofs.infra.growth.expanded_terms`); cheap, never expands.

    Parameters
    ----------
    M : sympy.Matrix
        A square matrix.

    Returns
    -------
    int
        The bound (counting stops once it passes :data:`MAX_DETERMINANT_TERMS`).

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y", real=True)
    >>> determinant_terms(sp.Matrix([[x + 1, y], [0, x - y + 2]]))  # 2! * 2 * 3
    12
    """
    bound = math.factorial(M.rows)
    for i in range(M.rows):
        bound *= max(expanded_terms(M[i, j], cap=MAX_DETERMINANT_TERMS) for j in range(M.cols))
        if bound > MAX_DETERMINANT_TERMS:
            break
    return bound


def _kalman_factors(pair: PairEvaluator, budget: Budget) -> tuple[sp.Expr, sp.Expr, list] | None:
    r"""Numerator, denominator and factors of :math:`g = \det K` (one input) or
    :math:`\det KK^T`, for pairs of at most :data:`_SLICE_MAX_STATES` states; None when
    that is too large for the budget or sympy cannot factor it."""
    A, B = pair.A, pair.B
    n, m = B.shape
    if n > _SLICE_MAX_STATES or budget.out_of_time():
        return None
    blocks = [B]
    for _ in range(n - 1):
        blocks.append(A * blocks[-1])
    K = sp.Matrix.hstack(*blocks)
    if symbolic_cost(K) is not None or budget.out_of_time():
        return None
    if determinant_terms(K if m == 1 else K * K.T) > MAX_DETERMINANT_TERMS:
        return None  # the exact determinant could not be bounded in time once started
    try:
        num, den = sp.fraction(sp.together(kalman_gram_det(A, B)))
        if symbolic_cost(num) is not None or budget.out_of_time():
            return None
        _, factors = sp.factor_list(sp.expand(num))
    except (sp.PolynomialError, RecursionError, ValueError, TypeError):
        return None
    return num, den, [f for f, _ in factors]


#: the most exact roots of one factor that :func:`_exact_slice_refutation` substitutes
_SLICE_MAX_ROOTS = 16


#: the largest factor (sympy operation count) handed to ``solveset``, whose run time
#: cannot be bounded once started
_SOLVE_MAX_OPS = 40


def _solvable_exactly(target: sp.Expr, x: sp.Symbol) -> bool:
    """Whether ``solveset`` may be tried on ``target``: small, and a polynomial in ``x`` or
    in sin/cos/tan of arguments linear in ``x`` (whose roots sympy finds in closed form
    quickly); anything else (``exp``, nested functions) is not tried."""
    if sp.count_ops(target) > _SOLVE_MAX_OPS:
        return False
    for fn in target.atoms(sp.Function):
        if not isinstance(fn, (sp.sin, sp.cos, sp.tan)):
            return False
        arg = fn.args[0]
        if not (arg.is_polynomial(x) and sp.Poly(arg, x).degree() <= 1):
            return False
    return True


def _exact_slice_refutation(
    pair: PairEvaluator, mode_word: str, budget: Budget
) -> PBHDecision | None:
    r"""Refute at an exact state where :math:`\det K = 0` and a lost mode is unstable.

    For a factor of the Kalman determinant's numerator in a single state :math:`x_j`,
    sympy's ``solveset`` gives its exact roots in the box (e.g. :math:`x_2 = \pm 2\pi`
    for :math:`1 - \cos x_2`, a zero without a sign change that no branch and bound can
    certify).  At a root where the denominator does not vanish, the pair with
    :math:`x_j` substituted must be constant; then its exact Kalman decomposition
    (:func:`exact_stabilizability`) decides: an uncontrollable mode with
    :math:`\operatorname{Re}\lambda \ge 0` refutes the property at that exact state
    (any value of the other states; the box's point nearest 0 is reported).  None when
    no such root is found.
    """
    kalman = _kalman_factors(pair, budget)
    if kalman is None:
        return None
    _, den, factors = kalman
    A, B = pair.A, pair.B
    for factor in factors:
        free = factor.free_symbols & set(pair.symbols)
        if len(free) != 1 or budget.out_of_time():
            continue
        (x,) = free
        j = pair.symbols.index(x)
        lo, hi = (sp.Rational(v) for v in pair.domain[j])
        # a removable quotient N/(x - r)^k vanishes where N does, but for x = r (where
        # it is the Taylor coefficient): solve N = 0, then test every candidate on the
        # factor itself
        target = factor.args[0] if isinstance(factor, RemovableQuotient) else factor
        if not _solvable_exactly(target, x):
            continue
        try:
            roots = sp.solveset(target, x, sp.Interval(lo, hi))
        except (NotImplementedError, ValueError, TypeError, RecursionError):
            continue
        if not isinstance(roots, sp.FiniteSet) or len(roots) > _SLICE_MAX_ROOTS:
            continue
        for r in sorted(roots, key=lambda v: float(abs(v))):
            if (
                not r.is_real
                or sp.simplify(factor.subs(x, r)) != 0
                or sp.simplify(den.subs(x, r)) == 0
            ):
                continue
            A_r, B_r = sp.simplify(A.subs(x, r)), sp.simplify(B.subs(x, r))
            if A_r.free_symbols | B_r.free_symbols:
                continue
            decided = exact_stabilizability(A_r, B_r)
            if decided is None or decided[0]:
                continue
            state = {}
            for k, (l_k, h_k) in enumerate(pair.domain):
                value = r if k == j else sp.Rational(min(max(0.0, l_k), h_k))
                state[pair.names[k]] = value
            return PBHDecision(
                "refuted",
                f"det K = 0 at the exact state {x} = {r} (a root of "
                f"{readable(factor)} in the box), where the pair is constant and its {mode_word} "
                f"part has characteristic polynomial {decided[1].as_expr()}, not Hurwitz: "
                f"a lost mode with Re λ ≥ 0 (exact Kalman decomposition)",
                "exact roots of a factor of det K (sympy solveset) + exact Kalman "
                "decomposition + Routh-Hurwitz at the root",
                {k: float(v) for k, v in state.items()},
                0.0,
                exact_counterexample={k: str(sp.N(v, DPS)) for k, v in state.items()},
            )
    return None


def _root_slices_pbh(pair: PairEvaluator, mode_word: str, budget: Budget) -> PBHDecision | None:
    r"""Stabilizability proved where the Kalman matrix is singular only on slices of one state.

    With :math:`K = [B, AB, \dots, A^{n-1}B]` and :math:`g = \det K` (one input) or
    :math:`\det KK^T` (several; by Cauchy-Binet the sum of the squared maximal minors),
    the pair is controllable, hence stabilizable, wherever :math:`g \ne 0`.  The
    numerator of :math:`g` is factored; when every factor is either proved of one sign
    on the box (arb, :func:`~vehicle_workbench.proofs.intervals.certify_sign`) or a
    polynomial in a single state :math:`x_j` whose real roots in the box are all
    rational, the set where the rank can fail lies in the slices :math:`x_j = r`.  On
    each slice the substituted pair must be constant (free of the other states) and
    exactly stabilizable (:func:`exact_stabilizability`: Kalman decomposition,
    Routh-Hurwitz); then the pair is stabilizable at every state of the box.  None
    when any step does not apply (a denominator depending on the states, another
    factor, an irrational root, a slice that still depends on states, an unstable
    lost mode on a slice: the search decides that), or the deadline comes.
    """
    A, B = pair.A, pair.B
    kalman = _kalman_factors(pair, budget)
    if kalman is None or kalman[1].free_symbols & set(pair.symbols):
        return None
    num, den, factors = kalman
    # premise: g is not identically 0 (else there are no slices: the rank fails
    # everywhere, and the zero set is the whole box).  An exact nonzero numerator has
    # a nonzero content; one with constant atoms (log 2, ...) is decided by arb.
    if num == 0 or is_identically_zero(num) or constant_sign(den) == 0:
        return None
    content = sp.factor_list(sp.expand(num))[0]
    if constant_sign(content) not in (1, -1):
        return None
    slices: list[tuple[sp.Symbol, sp.Rational]] = []
    for factor in factors:
        free = factor.free_symbols & set(pair.symbols)
        if not free:
            if constant_sign(factor) not in (1, -1):
                return None  # a constant factor not proved nonzero
            continue
        if len(free) == 1 and factor.is_polynomial(*free):
            (x,) = free
            j = pair.symbols.index(x)
            lo, hi = (sp.Rational(v) for v in pair.domain[j])
            roots = [r for r in sp.Poly(factor, x).real_roots() if lo <= r <= hi]
            if not all(r.is_Rational for r in roots):
                return None
            slices += [(x, r) for r in roots]
            continue
        left = budget.remaining()
        seconds = _FACTOR_SECONDS if left is None else min(_FACTOR_SECONDS, 0.1 * left)
        if seconds <= 0:
            return None
        sign = certify_sign(
            factor, pair.symbols, pair.domain, max_boxes=2_000, time_limit=seconds
        ).sign
        if sign not in (1, -1):
            return None
    done = []
    by_left_null: dict[tuple[str, str], LeftNullSplit] = {}
    for x, r in slices:
        A_r, B_r = A.subs(x, r), B.subs(x, r)
        if A_r.free_symbols | B_r.free_symbols:
            # the pair still depends on the other states there: its uncontrollable part
            # by a left null basis of the slice's Kalman matrix, Hurwitz on the slice
            split = _stable_left_null_on_slice(pair, A_r, B_r, x, r, budget)
            if split is None:
                return None
            by_left_null[(str(x), str(r))] = split
            done.append(
                f"{x} = {r} (the {mode_word} part {readable(split.lost.tolist())} is "
                "Hurwitz on the slice, by a left null basis of its Kalman matrix)"
            )
            continue
        decided = exact_stabilizability(A_r, B_r)
        if decided is None or not decided[0]:
            return None
        done.append(
            f"{x} = {r} (the {mode_word} part has characteristic polynomial "
            f"{decided[1].as_expr()}, Hurwitz)"
        )
    where = ("; singular only on the slices " + "; ".join(done)) if done else ""
    return PBHDecision(
        "proved",
        "the Kalman matrix is nonsingular off slices of one state, where the pair is "
        f"{'stabilizable' if by_left_null else 'constant and exactly stabilizable'}{where}",
        "factored Kalman determinant (arb signs of its factors) + exact Kalman "
        "decomposition + Routh-Hurwitz on each slice",
        None,
        1.0,
        extra={"path": "slices", "slice_splits": by_left_null},
    )


def _stable_left_null_on_slice(
    pair: PairEvaluator, A_r, B_r, x: sp.Symbol, r, budget: Budget
) -> LeftNullSplit | None:
    """The slice's :class:`LeftNullSplit` when its block is nonsingular and its lost part
    Hurwitz on the slice (the box with ``x = r``); None otherwise."""
    j = pair.symbols.index(x)
    box = [(float(r), float(r)) if k == j else iv for k, iv in enumerate(pair.domain)]
    split = left_null_split(A_r, B_r, pair.symbols, box)
    if split is None:
        return None
    left = budget.remaining()
    seconds = _FACTOR_SECONDS if left is None else min(_FACTOR_SECONDS, 0.1 * left)
    own = [s for s in pair.symbols if s in split.det.free_symbols]
    if own:
        sub = [box[pair.symbols.index(s)] for s in own]
        if certify_sign(split.det, own, sub, max_boxes=2_000, time_limit=seconds).sign not in (
            1,
            -1,
        ):
            return None
    elif constant_sign(split.det) not in (1, -1):
        return None
    hurwitz = certify_hurwitz(split.lost, pair.symbols, box, time_limit=seconds)
    return split if hurwitz.status == "proved" else None


def _pbh_at_rank_counterexample(
    rank: RankFacts, pair: PairEvaluator, word: str, mode_word: str
) -> tuple[PBHDecision | None, str, list[str]]:
    """PBH at the state where the rank fails: refuted if an unstable mode is lost there;
    else a note on the modes lost and the state (as tested) to start the search from."""
    assert rank.counterexample is not None  # rank is refuted: it has its state
    exact = rank.exact_counterexample or {k: repr(v) for k, v in rank.counterexample.items()}
    point = [exact[n] for n in pair.names]
    A, B = pair.A_at(point), pair.B_at(point)
    modes = uncontrollable_modes(A, B, scaling=pair.scaling)
    bad = [md for md in modes if md.unstable and not md.controllable]
    # the box-scaled test flags; the local, scale-invariant test at the state confirms
    local = local_pbh(pair, point, exact_point=rank.exact_counterexample is None) if bad else None
    if bad and local is not None and local.refutes(unstable_only=True):
        return (
            PBHDecision(
                "refuted",
                f"at the state where {word} fails, the mode {bad[0].describe()} (PBH at "
                f"{DPS} digits: every mode with Re λ ≥ 0 must be controllable)",
                f"PBH at {DPS} digits",
                rank.counterexample,
                rank.certified_fraction,
                exact_counterexample=rank.exact_counterexample,
                extra={"eigenvalue": bad[0].eigenvalue},
            ),
            "",
            point,
        )
    lost = [md.describe() for md in modes if not md.controllable]
    note = f"where {word} fails ({_fmt_state(rank.counterexample)}) " + (
        f"the {mode_word} modes are stable: {'; '.join(lost)}"
        if lost and not bad
        else f"PBH at {DPS} digits finds no {mode_word} mode"
        if not bad
        else f"the box-scaled PBH test flags {bad[0].describe()}, but the local test "
        f"at the state does not confirm it ({_local_how(local)}): solver trouble, "
        f"no unstable {mode_word} mode confirmed"
    )
    return None, note, point


def _local_how(local: LocalPBH | None) -> str:
    return "A or B is not finite there" if local is None else local.how
