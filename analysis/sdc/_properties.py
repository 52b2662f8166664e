r"""The six properties of ``workbench check-sdc``.

Each function takes an :class:`~analysis.sdc._model.SDCModel` and returns a
:class:`PropertyResult` whose status (one of :data:`PROPERTY_STATUSES`: ``proved``
symbolically or by rigorous interval arithmetic over the whole domain, ``refuted`` at a
concrete state, ``unknown`` with the reason, ``sampled`` when it held at every sample)
is computed, never typed in:

``identity``
    :math:`A(x)x + b(x) \equiv f(x)`: ``proved`` only symbolically; otherwise the
    residual is evaluated with 50-digit arb at Sobol states of the domain and a ball
    excluding 0 ``refutes`` it at that state; all balls containing 0 leave it ``unknown``.
``equilibrium`` (information, not in the verdict)
    the origin is an equilibrium, :math:`f(0) = 0`, and :math:`A(0) = Df(0)`.
``controllability``
    :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on the domain
    (:func:`proofs.controllability._rank_certificate.certify_controllable`: minors, their factors'
    signs by arb branch and bound, a covering for m > 1, refutation at a state).
``stabilizability``
    PBH: every eigenvalue with :math:`\operatorname{Re}\lambda \ge 0` controllable.
    ``proved`` when controllability is proved; ``refuted`` at a state where an unstable
    (or marginal) mode is uncontrollable at 50 digits; else ``unknown``.
``detectability``
    :math:`(A, Q^{1/2})` by the dual test (``Q \succ 0`` gives observability at once).
``riccati``
    at a deterministic Sobol sample the CARE
    :math:`A^\top P + PA - PBR^{-1}B^\top P + Q = 0` has a solution :math:`P \succ 0`
    with :math:`A - BR^{-1}B^\top P` Hurwitz (the verified
    :func:`vehicle_workbench.sim.solvers.care` of the simulators, then the checks here):
    ``sampled`` at best, never ``proved``.
"""
from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.proofs.budget import OBSERVABILITY_RANK, Budget
from vehicle_workbench.proofs.controllability._mode_search import (
    PairEvaluator,
    find_uncontrollable_mode,
)
from vehicle_workbench.proofs.controllability._pbh import (
    DPS,
    MatrixAtPoint,
    exact_stabilizability,
    uncontrollable_modes,
)
from vehicle_workbench.proofs.controllability._rank_certificate import (
    RankCertificate,
    certify_controllable,
)
from vehicle_workbench.proofs.intervals._removable import is_identically_zero, regularize
from vehicle_workbench.sim.solvers import RiccatiFailure, care

__all__ = ["PropertyResult", "PROPERTY_STATUSES", "PROPERTIES", "identity", "equilibrium",
           "controllability", "stabilizability", "detectability", "riccati", "percent"]

#: The status words of a property result.
PROPERTY_STATUSES = ("proved", "refuted", "unknown", "sampled")
#: Property names, in report order.
PROPERTIES = ("identity", "equilibrium", "controllability", "stabilizability",
              "detectability", "riccati")


@dataclass(frozen=True)
class PropertyResult:
    """One property's outcome.

    The constructor enforces the meaning of the statuses: a ``refuted`` result has a
    counterexample, a ``proved`` one is certified on the whole domain.

    Attributes
    ----------
    name : str
        The property (one of :data:`PROPERTIES`, or ``lmi``).
    status : str
        One of :data:`PROPERTY_STATUSES`.
    detail : str
        Why the status is what it is, with numbers.
    method : str
        How the status was established (symbolic / arb branch and bound / 50-digit
        numerics / sampled).
    counterexample : dict of str to float or None
        A concrete state for ``refuted``, else None.
    certified_fraction : float
        Share of the domain's volume on which the property is proved (1 for ``proved``).
    seconds : float
        Time the property took.
    exact_counterexample : dict of str to str or None
        The state as tested (up to 50-digit decimal strings) when it is not exactly
        the floats of ``counterexample``.
    boxes : int
        Boxes of the branch and bound (0 where there was none).
    extra : dict
        Property-specific numbers (e.g. ``worst_margin`` of ``riccati``).

    Examples
    --------
    >>> PropertyResult("identity", "proved", "simplifies to 0", "symbolic", None, 1.0).status
    'proved'
    >>> PropertyResult("identity", "refuted", "residual 1", "sampled")
    Traceback (most recent call last):
    ...
    ValueError: a refuted property needs a counterexample
    """

    name: str
    status: str
    detail: str
    method: str
    counterexample: dict[str, float] | None = None
    certified_fraction: float = 0.0
    seconds: float = 0.0
    exact_counterexample: dict[str, str] | None = None
    boxes: int = 0
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        if self.status not in PROPERTY_STATUSES:
            raise ValueError(f"bad status {self.status!r}")
        if self.status == "refuted" and self.counterexample is None:
            raise ValueError("a refuted property needs a counterexample")
        if self.status == "proved" and self.certified_fraction < 1.0:
            raise ValueError("proved means certified on the whole domain")


def _timed(fn):
    def run(*args, **kwargs) -> PropertyResult:
        start = time.perf_counter()
        result = fn(*args, **kwargs)
        return dataclasses.replace(result, seconds=time.perf_counter() - start)
    run.__name__, run.__doc__ = fn.__name__, fn.__doc__
    return run


def percent(fraction: float) -> str:
    """A certified share for a report: never "100%" unless all of it is certified."""
    if fraction >= 1.0:
        return "100%"
    if fraction <= 0.0:
        return "0%"
    text = f"{100 * fraction:.4f}"
    return (text if float(text) < 100 else "99.9999") + "%"


def _fmt_state(point: dict[str, float]) -> str:
    return ", ".join(f"{k}={v:.10g}" for k, v in point.items())


def _state_vector(model: SDCModel) -> sp.Matrix:
    return sp.Matrix(model.states)


@_timed
def identity(model: SDCModel, samples: int = 64) -> PropertyResult:
    r""":math:`A(x)x + b(x) - f(x) \equiv 0`, symbolically, else refuted/unknown by 50-digit sampling."""
    residual = model.A * _state_vector(model) + model.b - model.f
    # sinc(a) -> sin(a)/a: equal off a = 0, so an identity of the rewritten (continuous)
    # residual holds everywhere by continuity
    sincs = {s: sp.sin(s.args[0]) / s.args[0] for s in residual.atoms(sp.sinc)}
    open_rows = [i for i in range(model.n)
                 if not is_identically_zero(residual[i].xreplace(sincs))]
    if not open_rows:
        return PropertyResult("identity", "proved", "A(x) x + b(x) - f(x) simplifies to 0 "
                              "in every row", "symbolic identity (sympy)", None, 1.0)
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain())
    at = MatrixAtPoint(sp.Matrix([residual[i] for i in open_rows]), model.states)
    worst = None
    for x in pair.sample_points(samples):
        balls = at.balls([float(v) for v in x])
        for row, ball in zip(open_rows, (r[0] for r in balls)):
            if ball.is_finite() and not ball.contains(0):
                size = float(ball.abs_lower())
                if worst is None or size > worst[0]:
                    worst = (size, row, x, ball)
    if worst is not None:
        size, row, x, ball = worst
        point = dict(zip(model.names, map(float, x)))
        return PropertyResult(
            "identity", "refuted",
            f"row {row} ({model.names[row]}): A x + b - f = {ball.mid().str(15, radius=False)}"
            f" ± {float(ball.rad()):.1e} (50-digit arb, excludes 0) at {_fmt_state(point)}",
            "symbolic test inconclusive; 50-digit arb at Sobol states", point, 0.0,
            extra={"row": row, "residual": float(ball.mid())})
    return PropertyResult(
        "identity", "unknown",
        f"rows {open_rows} do not simplify to 0 symbolically, but the residual is 0 within "
        f"50-digit arb at all {samples + 1} sample states", "symbolic test inconclusive; "
        "50-digit arb at Sobol states (evidence only)", None, 0.0)


@_timed
def equilibrium(model: SDCModel) -> PropertyResult:
    """Information: f(0) = 0 and A(0) = Df(0) (b ≡ 0 makes the origin an equilibrium)."""
    origin = {s: 0 for s in model.states}
    zero_point = dict(zip(model.names, [0.0] * model.n))
    inside = all(lo <= 0 <= hi for lo, hi in model.domain)
    b_zero = all(is_identically_zero(v) for v in model.b)
    note = "b ≡ 0" if b_zero else "b ≢ 0, a bias: f(0) = b(0)"

    def value(e: sp.Expr) -> sp.Expr:
        v = e.subs(origin)
        return v if v.is_finite else regularize(e).subs(origin)  # sin(x)/x at 0, ...

    def at_origin(M: sp.MatrixBase) -> sp.Matrix | None:
        values = sp.Matrix(M).applyfunc(value)
        return values if all(v.is_finite for v in values) else None
    f0 = at_origin(model.f)
    if f0 is None:
        return PropertyResult("equilibrium", "unknown", f"f is not defined at the origin ({note})",
                              "symbolic (sympy)")
    jac = at_origin(model.f.jacobian(model.states))
    A0 = at_origin(model.A)
    where = "" if inside else " (the origin is outside the domain)"
    if any(not is_identically_zero(v) for v in f0):
        return PropertyResult("equilibrium", "refuted",
                              f"f(0) = {list(f0)} ≠ 0: the origin is not an equilibrium; "
                              f"{note}{where}", "symbolic (sympy)", zero_point)
    if jac is None or A0 is None:
        return PropertyResult("equilibrium", "unknown", f"f(0) = 0 but A(0) or Df(0) is not "
                              f"defined; {note}{where}", "symbolic (sympy)")
    diff = [(i, j) for i in range(model.n) for j in range(model.n)
            if not is_identically_zero(A0[i, j] - jac[i, j])]
    if diff:
        i, j = diff[0]
        return PropertyResult(
            "equilibrium", "refuted",
            f"f(0) = 0 but A(0) ≠ Df(0) in {len(diff)} entries, e.g. [{i},{j}]: A = "
            f"{A0[i, j]}, Df = {jac[i, j]}; {note}{where}", "symbolic (sympy)", zero_point)
    return PropertyResult("equilibrium", "proved", f"f(0) = 0 and A(0) = Df(0); {note}{where}",
                          "symbolic (sympy)", None, 1.0)


@_timed
def controllability(model: SDCModel, *, max_boxes: int = 20_000,
                    time_limit: float | None = None, budget: Budget | None = None,
                    on_progress: Callable[[int, float], None] | None = None) -> PropertyResult:
    r""":math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on the whole domain."""
    cert = certify_controllable(model.A, model.B, model.states, model.float_domain(),
                                max_boxes=max_boxes, time_limit=time_limit, budget=budget,
                                on_progress=on_progress)
    return _from_certificate("controllability", cert)


def _from_certificate(name: str, cert: RankCertificate) -> PropertyResult:
    rate = f" ({cert.boxes} boxes, {cert.boxes_per_second:.0f} boxes/s)" if cert.boxes else ""
    detail = f"{cert.reason}; certified on {percent(cert.certified_fraction)}{rate}"
    if cert.minors and cert.status != "proved":
        detail += f"; minors used: {len(cert.minors)}"
    extra = {"boxes": cert.boxes, "boxes_per_second": cert.boxes_per_second,
             "undecided": cert.undecided, "certificate": cert}
    cex = cert.counterexample
    if cert.status == "refuted":
        detail += f". {cex.how}"
        method = ("arb branch and bound + " + ("certified zero (intermediate value theorem)"
                                               if cex.certified else
                                               f"{DPS}-digit rank test at the state"))
        exact = cex.exact if any(repr(v) != cex.exact[k] for k, v in cex.point.items()) \
            else None
        return PropertyResult(name, "refuted", detail, method, cex.point,
                              cert.certified_fraction, boxes=cert.boxes,
                              exact_counterexample=exact, extra=extra)
    return PropertyResult(name, cert.status, detail,
                          "symbolic minors + arb branch and bound", None,
                          cert.certified_fraction if cert.status != "proved" else 1.0,
                          boxes=cert.boxes, extra=extra)


def _pbh_property(name: str, rank: PropertyResult, pair: PairEvaluator, dual: bool,
                  budget: Budget) -> PropertyResult:
    """Stabilizability (or, with ``dual``, detectability) from the rank property's result;
    the PBH search from the hard states stops at ``budget``'s deadline."""
    word = "observability" if dual else "controllability"
    mode_word = "unobservable" if dual else "uncontrollable"
    if rank.status == "proved":
        return PropertyResult(name, "proved", f"{word} is proved on the whole domain, which "
                              "implies it", rank.method, None, 1.0)
    constant = _constant_pair_pbh(name, pair, mode_word)
    if constant is not None:
        return constant
    starts, notes = [], []
    if rank.status == "refuted":
        refuted, note, point = _pbh_at_rank_counterexample(name, rank, pair, word, mode_word)
        if refuted is not None:
            return refuted
        notes.append(note)
        starts.append(point)
    cert: RankCertificate | None = rank.extra.get("certificate")
    if cert is not None:
        starts += [[s[n] for n in pair.names] for s in cert.hard_states]
    mode = find_uncontrollable_mode(pair, [[float(v) for v in s] for s in starts],
                                    min_real=0.0, deadline=budget.deadline) if starts else None
    if mode is not None:
        return PropertyResult(
            name, "refuted", f"an unstable {mode_word} mode: {mode.how}",
            f"PBH at {DPS} digits (search from the undecided pieces)", mode.point,
            rank.certified_fraction, exact_counterexample=mode.exact,
            extra={"eigenvalue": mode.eigenvalue})
    notes.append(f"{word} is certified on {percent(rank.certified_fraction)} of the "
                 "domain (which implies it there); no state with an unstable "
                 f"{mode_word} mode was found elsewhere")
    return PropertyResult(name, "unknown", "; ".join(notes),
                          f"from {word} + PBH search at {DPS} digits", None,
                          rank.certified_fraction)


def _constant_pair_pbh(name: str, pair: PairEvaluator, mode_word: str
                       ) -> PropertyResult | None:
    """A constant pair: its uncontrollable part's characteristic polynomial, exactly."""
    if pair.A.free_symbols | pair.B.free_symbols:
        return None
    decided = exact_stabilizability(pair.A, pair.B)
    if decided is None:
        return None
    ok, poly = decided
    method = "exact Kalman decomposition + Routh-Hurwitz (constant pair)"
    text = (f"the pair is constant; its {mode_word} part has characteristic "
            f"polynomial {poly.as_expr()}")
    if ok:
        return PropertyResult(name, "proved", text + ", which is Hurwitz", method, None, 1.0)
    centre = dict(zip(pair.names, (0.5 * (lo + hi) for lo, hi in pair.domain)))
    return PropertyResult(name, "refuted", text + ", which has a root with Re ≥ 0 "
                          "(at every state)", method, centre, 0.0)


def _pbh_at_rank_counterexample(name: str, rank: PropertyResult, pair: PairEvaluator,
                                word: str, mode_word: str
                                ) -> tuple[PropertyResult | None, str, list[str]]:
    """PBH at the state where the rank fails: refuted if an unstable mode is lost there;
    else a note on the modes lost and the state (as tested) to start the search from."""
    exact = rank.exact_counterexample or {k: repr(v) for k, v in rank.counterexample.items()}
    point = [exact[n] for n in pair.names]
    A, B = pair.A_at(point), pair.B_at(point)
    modes = uncontrollable_modes(A, B, scaling=pair.scaling)
    bad = [md for md in modes if md.unstable and not md.controllable]
    if bad:
        return PropertyResult(
            name, "refuted",
            f"at the state where {word} fails, the mode {bad[0].describe()} (PBH at "
            f"{DPS} digits: every mode with Re λ ≥ 0 must be controllable)",
            f"PBH at {DPS} digits", rank.counterexample, rank.certified_fraction,
            exact_counterexample=rank.exact_counterexample,
            extra={"eigenvalue": bad[0].eigenvalue}), "", point
    lost = [md.describe() for md in modes if not md.controllable]
    note = (f"where {word} fails ({_fmt_state(rank.counterexample)}) "
            + (f"the {mode_word} modes are stable: {'; '.join(lost)}" if lost else
               f"PBH at {DPS} digits finds no {mode_word} mode"))
    return None, note, point


@_timed
def stabilizability(model: SDCModel, rank: PropertyResult,
                    time_limit: float | None = None, budget: Budget | None = None
                    ) -> PropertyResult:
    """PBH stabilizability of (A(x), B(x)) over the domain, given the controllability result."""
    if budget is None:
        budget = Budget(time_limit)
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain())
    return _pbh_property("stabilizability", rank, pair, False, budget)


def _output_matrix(Q: sp.MatrixBase) -> sp.Matrix:
    """C with ker C = ker Q^{1/2} = ker Q (rows: a basis of Q's row space, exact)."""
    rows = sp.Matrix(Q).rowspace()
    return sp.Matrix.vstack(*rows) if rows else sp.zeros(1, Q.shape[0])


@_timed
def detectability(model: SDCModel, *, max_boxes: int = 20_000,
                  time_limit: float | None = None, budget: Budget | None = None,
                  on_progress: Callable[[int, float], None] | None = None) -> PropertyResult:
    r"""Detectability of :math:`(A(x), Q^{1/2})` (dual PBH), observability first."""
    C = _output_matrix(model.Q)
    if C.rank() == model.n:
        return PropertyResult("detectability", "proved", "Q ≻ 0, so Q^½ is invertible and "
                              "(A, Q^½) is observable at every state", "exact rank of Q",
                              None, 1.0)
    if budget is None:
        budget = Budget(time_limit, max_boxes=max_boxes)
    cert = certify_controllable(model.A.T, C.T, model.states, model.float_domain(),
                                budget=budget.share(OBSERVABILITY_RANK),
                                on_progress=on_progress)
    rank = _from_certificate("observability", cert)
    pair = PairEvaluator(model.A.T, C.T, model.states, model.float_domain())
    result = _pbh_property("detectability", rank, pair, True, budget)
    if rank.status != "proved":
        result = dataclasses.replace(
            result, detail=f"Q is singular (rank {C.rank()}); observability of (A, Q^½): "
                           f"{rank.status}, {rank.detail}. {result.detail}")
    return result


@_timed
def riccati(model: SDCModel, samples: int = 64) -> PropertyResult:
    r"""CARE at Sobol states: :math:`P \succ 0`, :math:`A - BR^{-1}B^\top P` Hurwitz (sampled)."""
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain())
    Q = np.array(model.Q.tolist(), dtype=float)
    R = np.array(model.R.tolist(), dtype=float)
    Rinv = np.linalg.inv(R)
    worst, failures = None, []
    points = pair.sample_points(samples)
    for x in points:
        A, B = pair.fA(x), pair.fB(x)
        point = dict(zip(model.names, map(float, x)))
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
            failures.append((point, "A or B is not finite there"))
            continue
        try:
            P = care(A, B, Q, R).P
        except RiccatiFailure as exc:
            failures.append((point, f"no solution: {exc}"))
            continue
        P = 0.5 * (P + P.T)
        residual = A.T @ P + P @ A - P @ B @ Rinv @ B.T @ P + Q
        scale = max(np.abs(Q).max(), np.abs(P @ B @ Rinv @ B.T @ P).max(), 1e-300)
        pmin = float(np.linalg.eigvalsh(P).min())
        margin = float(-np.linalg.eigvals(A - B @ Rinv @ B.T @ P).real.max())
        bad = []
        if not np.abs(residual).max() <= 1e-6 * scale:
            bad.append(f"residual {np.abs(residual).max():.2g}")
        if not pmin > 0:
            bad.append(f"P not ≻ 0 (min eigenvalue {pmin:.3g})")
        if not margin > 0:
            bad.append(f"closed loop not Hurwitz (max Re λ = {-margin:.3g})")
        if bad:
            failures.append((point, "; ".join(bad)))
        elif worst is None or margin < worst[0]:
            worst = (margin, point, pmin)
    n_ok = len(points) - len(failures)
    method = (f"sampled: verified CARE (python-control/slycot, else scipy) at {len(points)} "
              "Sobol states")
    if failures:
        return _riccati_failed(model, pair, failures, len(points), method)
    margin, point, pmin = worst
    return PropertyResult(
        "riccati", "sampled",
        f"held at all {n_ok} sample states (P ≻ 0, A - BR⁻¹BᵀP Hurwitz); worst closed-loop "
        f"margin -max Re λ = {margin:.6g} at {_fmt_state(point)}", method, None, 0.0,
        extra={"worst_margin": margin, "where": point, "min_eig_P": pmin,
               "samples": len(points)})


def _riccati_failed(model: SDCModel, pair: PairEvaluator,
                    failures: list[tuple[dict[str, float], str]], n_points: int, method: str
                    ) -> PropertyResult:
    """The CARE failed at some states: refuted where PBH at 50 digits finds an unstable
    uncontrollable mode (no stabilizing solution can exist there), else unknown."""
    for point, why in failures:
        exact = [repr(point[k]) for k in model.names]
        A, B = pair.A_at(exact), pair.B_at(exact)
        modes = ([] if A is None or B is None
                 else uncontrollable_modes(A, B, scaling=pair.scaling))
        bad = [md for md in modes if md.unstable and not md.controllable]
        if bad:
            return PropertyResult(
                "riccati", "refuted", f"no stabilizing solution can exist at "
                f"{_fmt_state(point)}: {bad[0].describe()} (PBH at {DPS} digits); "
                f"solver: {why}", method + f" + PBH at {DPS} digits", point, 0.0)
    point, why = failures[0]
    return PropertyResult(
        "riccati", "unknown", f"failed at {len(failures)} of {n_points} states, e.g. "
        f"{_fmt_state(point)}: {why}; PBH at {DPS} digits finds no unstable "
        "uncontrollable mode there (numerical trouble, not a proof of failure)", method,
        None, 0.0, extra={"failures": len(failures)})
