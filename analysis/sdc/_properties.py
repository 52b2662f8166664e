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
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.proofs.budget import OBSERVABILITY_RANK, Budget
from vehicle_workbench.proofs.controllability import (
    DPS,
    LocalPBH,
    MatrixAtPoint,
    PairEvaluator,
    RankCertificate,
    RankFacts,
    StructuralCertificate,
    certify_controllable,
    certify_structurally_controllable,
    local_pbh,
    pbh_cascade,
    uncontrollable_modes,
)
from vehicle_workbench.proofs.errors import WorkbenchError
from vehicle_workbench.proofs.growth import symbolic_cost
from vehicle_workbench.proofs.intervals import (
    is_identically_zero,
    is_pythagorean_zero,
    regularize,
)
from vehicle_workbench.sim.solvers import RiccatiFailure, care

__all__ = [
    "PropertyResult",
    "PROPERTY_STATUSES",
    "PROPERTIES",
    "identity",
    "equilibrium",
    "controllability",
    "stabilizability",
    "detectability",
    "riccati",
    "percent",
    "TIME_LIMIT",
    "not_finished",
]

#: The status words of a property result.
PROPERTY_STATUSES = ("proved", "refuted", "unknown", "sampled")
#: Property names, in report order.
PROPERTIES = (
    "identity",
    "equilibrium",
    "controllability",
    "stabilizability",
    "detectability",
    "riccati",
)
#: ``extra["cause"]`` of a riccati refutation by an unstable uncontrollable mode.
REFUTED_BY_UNCONTROLLABLE_MODE = "uncontrollable mode"
#: The reason a property is ``unknown`` when the run's deadline came first: the start of
#: its detail, so a report reads "unknown ... time limit: what was done".
TIME_LIMIT = "time limit"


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
        if self.counterexample and self.exact_counterexample:
            # one state, two precisions: the floats are those of the state tested
            floats = dict(self.counterexample)
            for k, text in self.exact_counterexample.items():
                value = _float_of(text)
                if k in floats and value is not None:
                    floats[k] = value
            object.__setattr__(self, "counterexample", floats)


def _float_of(text: str) -> float | None:
    """The float nearest a decimal or ``p/q`` string, or None for any other text."""
    try:
        return float(Fraction(str(text).strip()))
    except (ValueError, ZeroDivisionError, OverflowError):
        return None


def _timed(fn):
    def run(*args, **kwargs) -> PropertyResult:
        start = time.perf_counter()
        result = fn(*args, **kwargs)
        return dataclasses.replace(result, seconds=time.perf_counter() - start)

    run.__name__, run.__doc__ = fn.__name__, fn.__doc__
    return run


def not_finished(
    name: str, reason: str, what: str, method: str = "not finished", certified_fraction: float = 0.0
) -> PropertyResult:
    """An ``unknown`` result for a property stopped before it finished.

    Parameters
    ----------
    name : str
        The property.
    reason : str
        Why it stopped, first in the detail: :data:`TIME_LIMIT`, ``"memory limit"``, ...
    what : str
        What had been done by then.
    method : str
        How far it got (the method of the part that ran).
    certified_fraction : float
        Share of the domain certified before it stopped.

    Returns
    -------
    PropertyResult
        Status ``unknown``, detail ``"{reason}: {what}"``.

    Examples
    --------
    >>> not_finished("riccati", TIME_LIMIT, "3 of 65 sample states solved").detail
    'time limit: 3 of 65 sample states solved'
    """
    return PropertyResult(name, "unknown", f"{reason}: {what}", method, None, certified_fraction)


def _out_of_time(budget: Budget | None) -> bool:
    return budget is not None and budget.out_of_time()


def percent(fraction: float, complete: bool = True) -> str:
    """A certified share for a report: never "100%" unless all of it is certified.

    Parameters
    ----------
    fraction : float
        The share of the domain's volume certified, 0..1.
    complete : bool
        False where some piece is undecided or a counterexample was found: the share
        then never reads "100%" (a volume of 1 left out a set of measure zero).

    Returns
    -------
    str
        For example ``"99.5000%"``.

    Examples
    --------
    >>> percent(1.0), percent(1.0, complete=False), percent(0.995)
    ('100%', '99.9999%', '99.5000%')
    """
    if fraction >= 1.0:
        return "100%" if complete else "99.9999%"
    if fraction <= 0.0:
        return "0%"
    text = f"{100 * fraction:.4f}"
    return (text if float(text) < 100 else "99.9999") + "%"


def _fmt_state(point: dict[str, float]) -> str:
    return ", ".join(f"{k}={v:.10g}" for k, v in point.items())


def _state_vector(model: SDCModel) -> sp.Matrix:
    return sp.Matrix(model.states)


@_timed
def identity(model: SDCModel, samples: int = 64, budget: Budget | None = None) -> PropertyResult:
    r""":math:`A(x)x + b(x) - f(x) \equiv 0`: symbolically, else by 50-digit sampling.

    The symbolic test is sympy's rewriting, then, for a residual polynomial in sines and
    cosines, its reduction modulo :math:`\sin^2 a + \cos^2 a - 1`
    (:func:`~vehicle_workbench.proofs.intervals._removable.is_pythagorean_zero`).
    Refuted at a sample state where the residual's ball excludes 0, else unknown.  A
    row whose residual would grow past the bounds of
    :func:`~vehicle_workbench.proofs.growth.symbolic_cost` is not rewritten
    symbolically (it goes straight to the sampling); the rows and the sample states are
    taken one at a time while ``budget`` has time, and what the deadline leaves
    untested makes the result ``unknown`` with reason :data:`TIME_LIMIT` (a refutation
    found before it stands).
    """
    residual = model.A * _state_vector(model) + model.b - model.f
    # sinc(a) -> sin(a)/a: equal off a = 0, so an identity of the rewritten (continuous)
    # residual holds everywhere by continuity
    sincs = {s: sp.sin(s.args[0]) / s.args[0] for s in residual.atoms(sp.sinc)}
    open_rows, too_large, untested, pythagorean = [], [], 0, []
    for i in range(model.n):
        row = residual[i].xreplace(sincs)
        if _out_of_time(budget):
            open_rows.append(i)
            untested += 1
            continue
        cost = symbolic_cost(row)
        if cost is not None:
            too_large.append(f"row {i}: {cost}")
            open_rows.append(i)
        elif not is_identically_zero(row):
            if is_pythagorean_zero(row):
                pythagorean.append(i)
            else:
                open_rows.append(i)
    skipped = "" if not too_large else f" (not rewritten symbolically, {'; '.join(too_large)})"
    if not open_rows:
        return PropertyResult(
            "identity",
            "proved",
            "A(x) x + b(x) - f(x) simplifies to 0 in every row",
            "symbolic identity (sympy)"
            + (
                f"; rows {pythagorean} by Groebner reduction modulo sin^2 + cos^2 = 1"
                if pythagorean
                else ""
            ),
            None,
            1.0,
        )
    if _out_of_time(budget):
        return not_finished(
            "identity",
            TIME_LIMIT,
            f"rows {open_rows} not shown to "
            f"simplify to 0{skipped}, and the sampling did not start before "
            "the deadline",
            "symbolic test (stopped at the deadline)",
        )
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain(), model.domain)
    at = MatrixAtPoint(sp.Matrix([residual[i] for i in open_rows]), model.states)
    worst, points, evaluated = None, pair.sample_points(samples), 0
    for x in points:
        if _out_of_time(budget):
            break
        evaluated += 1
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
            "identity",
            "refuted",
            f"row {row} ({model.names[row]}): A x + b - f = {ball.mid().str(15, radius=False)}"
            f" ± {float(ball.rad()):.1e} (50-digit arb, excludes 0) at {_fmt_state(point)}",
            "symbolic test inconclusive; 50-digit arb at Sobol states",
            point,
            0.0,
            extra={"row": row, "residual": float(ball.mid())},
        )
    if untested or evaluated < len(points):
        return not_finished(
            "identity",
            TIME_LIMIT,
            f"rows {open_rows} not shown to simplify to 0{skipped}"
            + (f", {untested} of them not tested symbolically" if untested else "")
            + f"; the residual is 0 within 50-digit arb at the {evaluated} of "
            f"{len(points)} sample states evaluated before the deadline",
            "symbolic test + 50-digit arb at Sobol states (stopped at the deadline)",
        )
    return PropertyResult(
        "identity",
        "unknown",
        f"rows {open_rows} do not simplify to 0 symbolically{skipped}, but the residual is "
        f"0 within 50-digit arb at all {len(points)} sample states",
        "symbolic test inconclusive; 50-digit arb at Sobol states (evidence only)",
        None,
        0.0,
    )


class _Undecided(WorkbenchError):
    """A symbolic step not started: its expression is too large, or the deadline came."""


def _zero(expr: sp.Expr, budget: Budget | None) -> bool:
    """:func:`is_identically_zero`, within the growth bounds and the budget's deadline."""
    _affordable(expr, budget)
    return is_identically_zero(expr)


def _affordable(expr: sp.Expr, budget: Budget | None, expand: bool = True) -> None:
    if _out_of_time(budget):
        raise _Undecided(TIME_LIMIT)
    cost = symbolic_cost(expr, expand=expand)
    if cost is not None:
        raise _Undecided(f"an expression is too large for the symbolic test ({cost})")


@_timed
def equilibrium(model: SDCModel, budget: Budget | None = None) -> PropertyResult:
    """Information: f(0) = 0 and A(0) = Df(0) (b ≡ 0 makes the origin an equilibrium).

    Each symbolic test starts only while ``budget`` has time and its expression is
    within the bounds of :func:`~vehicle_workbench.proofs.growth.symbolic_cost`;
    otherwise the result is ``unknown`` with that reason (:data:`TIME_LIMIT` for the
    deadline).
    """
    try:
        return _equilibrium(model, budget)
    except _Undecided as why:
        reason = str(why)
        return (
            not_finished(
                "equilibrium",
                reason,
                "f(0) = 0 and A(0) = Df(0) were not decided before the deadline",
                "symbolic (sympy)",
            )
            if reason == TIME_LIMIT
            else PropertyResult(
                "equilibrium", "unknown", f"not decided: {reason}", "symbolic (sympy)"
            )
        )


def _equilibrium(model: SDCModel, budget: Budget | None) -> PropertyResult:
    origin = {s: 0 for s in model.states}
    zero_point = dict(zip(model.names, [0.0] * model.n))
    inside = all(lo <= 0 <= hi for lo, hi in model.domain)
    b_zero = all(_zero(v, budget) for v in model.b)
    note = "b ≡ 0" if b_zero else "b ≢ 0, a bias: f(0) = b(0)"

    def value(e: sp.Expr) -> sp.Expr:
        _affordable(e, budget, expand=False)  # sympy's is_finite may evaluate the value
        v = e.subs(origin)
        if v.is_finite:
            return v
        _affordable(e, budget)
        return regularize(e).subs(origin)  # sin(x)/x at 0, ...

    def at_origin(M: sp.MatrixBase) -> sp.Matrix | None:
        values = sp.Matrix(M).applyfunc(value)
        return values if all(v.is_finite for v in values) else None

    f0 = at_origin(model.f)
    if f0 is None:
        return PropertyResult(
            "equilibrium", "unknown", f"f is not defined at the origin ({note})", "symbolic (sympy)"
        )
    derivative = model.f.jacobian(model.states)
    if derivative.has(sp.sign, sp.DiracDelta, sp.Heaviside, sp.Derivative, sp.Subs):
        # abs and sign are not differentiable where their argument vanishes: sympy's
        # d|x|/dx = sign(x) would read 0 at the origin, a derivative that does not exist
        return PropertyResult(
            "equilibrium",
            "unknown",
            f"f uses abs or sign, so Df(0) may not exist; not compared with A(0) ({note})",
            "symbolic (sympy)",
        )
    jac = at_origin(derivative)
    A0 = at_origin(model.A)
    where = "" if inside else " (the origin is outside the domain)"
    if any(not _zero(v, budget) for v in f0):
        return PropertyResult(
            "equilibrium",
            "refuted",
            f"f(0) = {list(f0)} ≠ 0: the origin is not an equilibrium; {note}{where}",
            "symbolic (sympy)",
            zero_point,
        )
    if jac is None or A0 is None:
        return PropertyResult(
            "equilibrium",
            "unknown",
            f"f(0) = 0 but A(0) or Df(0) is not defined; {note}{where}",
            "symbolic (sympy)",
        )
    diff = [
        (i, j)
        for i in range(model.n)
        for j in range(model.n)
        if not _zero(A0[i, j] - jac[i, j], budget)
    ]
    if diff:
        i, j = diff[0]
        return PropertyResult(
            "equilibrium",
            "refuted",
            f"f(0) = 0 but A(0) ≠ Df(0) in {len(diff)} entries, e.g. [{i},{j}]: A = "
            f"{A0[i, j]}, Df = {jac[i, j]}; {note}{where}",
            "symbolic (sympy)",
            zero_point,
        )
    return PropertyResult(
        "equilibrium",
        "proved",
        f"f(0) = 0 and A(0) = Df(0); {note}{where}",
        "symbolic (sympy)",
        None,
        1.0,
    )


@_timed
def controllability(
    model: SDCModel,
    *,
    max_boxes: int = 20_000,
    time_limit: float | None = None,
    budget: Budget | None = None,
    on_progress: Callable[[int, float], None] | None = None,
) -> PropertyResult:
    r""":math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on the whole domain.

    The Kalman rank test at every state of the box, by
    :func:`~vehicle_workbench.proofs.controllability.certify_controllable`: ``proved``
    by exact minors whose factors' signs are proved with arb, ``refuted`` at a
    rank-deficient state, else ``unknown`` with the certified fraction.

    Parameters
    ----------
    model : SDCModel
        The plant and its factorisation; its ``A``, ``B``, ``states`` and domain are
        used.
    max_boxes : int
        Box evaluations of the branch and bound (used only when ``budget`` is None).
    time_limit : float or None
        Seconds for the whole test (None: no limit; used only when ``budget`` is None).
    budget : Budget or None
        The :class:`~vehicle_workbench.proofs.budget.Budget` to draw on, in place of
        ``max_boxes`` and ``time_limit``: its deadline and box pool (and those of its
        ancestors) bound the test, and every box spent is charged to it, so one budget
        made at the top of ``check-sdc`` bounds all the properties.  Inside, the
        branch and bound gets the share
        :data:`~vehicle_workbench.proofs.budget.RANK_BRANCH_AND_BOUND` of the time
        left, the search for a rank-deficient state the rest.  None: a fresh
        ``Budget(time_limit, max_boxes=max_boxes)``.
    on_progress : callable or None
        Called with ``(boxes, certified_fraction)`` now and then.

    Returns
    -------
    PropertyResult
        Named ``controllability``; ``extra["certificate"]`` holds the
        :class:`~vehicle_workbench.proofs.controllability.RankCertificate` (its hard
        states seed :func:`stabilizability`).

    Examples
    --------
    An oscillator whose input gain :math:`x_1` vanishes at :math:`x_1 = 0`:

    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc import sdc_model
    >>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
    >>> model = sdc_model("osc", [x1, x2], [u], f=[x2, -x1], B=[[0], [x1]],
    ...                   A=[[0, 1], [-1, 0]], domain={x1: (-1, 1), x2: (-1, 1)})
    >>> budget = Budget(10.0, max_boxes=500)
    >>> rank = controllability(model, budget=budget)
    >>> rank.status, rank.counterexample, budget.boxes == rank.boxes
    ('refuted', {'x1': 0.0, 'x2': 0.0}, True)
    """
    structural = _structural(
        model, budget if budget is not None else Budget(time_limit, max_boxes=max_boxes)
    )
    if structural is not None and structural.status == "controllable":
        return _from_structure(structural)
    cert = certify_controllable(
        model.A,
        model.B,
        model.states,
        model.float_domain(),
        max_boxes=max_boxes,
        time_limit=time_limit,
        budget=budget,
        on_progress=on_progress,
    )
    result = _from_certificate("controllability", cert)
    if structural is not None:
        result = dataclasses.replace(
            result,
            detail=f"{result.detail}; the zero pattern does not decide it "
            f"({structural.verdict.detail})",
            extra={**result.extra, "structural": structural},
        )
    if result.status == "unknown" and _out_of_time(budget):
        result = dataclasses.replace(result, detail=f"{TIME_LIMIT}: {result.detail}")
    return result


#: Seconds (at most, and at most this share of the time left) for the sign of one entry
#: of the three-valued pattern.
_ENTRY_SECONDS, _ENTRY_SHARE = 2.0, 0.05


def _structural(model: SDCModel, budget: Budget) -> StructuralCertificate | None:
    """The strong structural certificate of the pair over the domain (None: no time)."""
    left = budget.remaining()
    if left is not None and left <= 0:
        return None
    seconds = _ENTRY_SECONDS if left is None else min(_ENTRY_SECONDS, _ENTRY_SHARE * left)
    cert = certify_structurally_controllable(
        model.A, model.B, model.states, model.float_domain(), max_boxes=500, time_limit=seconds
    )
    # the pattern's sign proofs are bounded by their own time limit, not the box pool
    return cert


def _pattern_boxes(cert: StructuralCertificate) -> int:
    """Boxes the sign proofs of the pattern's entries took (read from their notes)."""
    found = (re.search(r"\((\d+) boxes\)", e.note) for e in cert.pattern.entries if e.how == "sign")
    return sum(int(m.group(1)) for m in found if m)


def _from_structure(cert: StructuralCertificate) -> PropertyResult:
    """``proved`` from a strongly structurally controllable pattern."""
    signs = sum(e.how == "sign" for e in cert.pattern.entries)
    boxes = _pattern_boxes(cert)
    n = len(cert.pattern.a)
    detail = (
        f"every pair with the zero pattern of (A(x), B(x)) on the domain is "
        f"controllable: colour change blackens all {n} rows of [A B] and of "
        f"[A - λI B] (λ ≠ 0); {signs} entries proved nonzero by arb branch and bound "
        f"({boxes} boxes), the others zero or nonzero constants"
    )
    return PropertyResult(
        "controllability",
        "proved",
        detail,
        f"strong structural controllability (colour change) + arb sign of {signs} entries",
        None,
        1.0,
        boxes=boxes,
        extra={
            "boxes": boxes,
            "boxes_per_second": 0.0,
            "undecided": 0,
            "certificate": None,
            "structural": cert,
            "path": "structural",
        },
    )


def _from_certificate(name: str, cert: RankCertificate) -> PropertyResult:
    # the rate (boxes/s) is a timing: in extra and the benchmarks, never in the detail
    rate = f" ({cert.boxes} boxes)" if cert.boxes else ""
    share = percent(cert.certified_fraction, complete=cert.status == "proved")
    detail = f"{cert.reason}; certified on {share}{rate}"
    if cert.minors and cert.status != "proved":
        detail += f"; minors used: {len(cert.minors)}"
    extra = {
        "boxes": cert.boxes,
        "boxes_per_second": cert.boxes_per_second,
        "undecided": cert.undecided,
        "certificate": cert,
    }
    cex = cert.counterexample
    if cert.status == "refuted":
        assert cex is not None  # a refuted rank certificate always carries its state
        detail += f". {cex.how}"
        method = "arb branch and bound + " + (
            "certified zero (intermediate value theorem)"
            if cex.certified
            else f"{DPS}-digit rank test at the state"
        )
        exact = cex.exact if any(repr(v) != cex.exact[k] for k, v in cex.point.items()) else None
        return PropertyResult(
            name,
            "refuted",
            detail,
            method,
            cex.point,
            cert.certified_fraction,
            boxes=cert.boxes,
            exact_counterexample=exact,
            extra=extra,
        )
    if cert.status == "proved":
        extra["path"] = "minors"
    return PropertyResult(
        name,
        cert.status,
        detail,
        "symbolic minors + arb branch and bound",
        None,
        cert.certified_fraction if cert.status != "proved" else 1.0,
        boxes=cert.boxes,
        extra=extra,
    )


def _pbh_property(
    name: str, rank: PropertyResult, pair: PairEvaluator, dual: bool, budget: Budget
) -> PropertyResult:
    """Stabilizability (or, with ``dual``, detectability) from the rank property's result;
    where the rank is not proved, the PBH cascade of
    :func:`~vehicle_workbench.proofs.controllability.pbh_cascade`, which stops at
    ``budget``'s deadline."""
    word = "observability" if dual else "controllability"
    mode_word = "unobservable" if dual else "uncontrollable"
    if rank.status == "proved":
        # the rank certificate itself is the proof: controllability implies
        # stabilizability; for the dual pair, observability is its controllability
        path = ("dual-" + rank.extra.get("path", "minors")) if dual else "implication"
        return PropertyResult(
            name,
            "proved",
            f"{word} is proved on the whole domain, which implies it",
            rank.method,
            None,
            1.0,
            extra={
                "path": path,
                **(
                    {"certificate": rank.extra["certificate"]}
                    if dual and "certificate" in rank.extra
                    else {}
                ),
            },
        )
    if budget.out_of_time():
        return not_finished(
            name,
            TIME_LIMIT,
            f"{word} is {rank.status} and the PBH test did not start before the deadline",
            "PBH (not started)",
            rank.certified_fraction,
        )
    cert: RankCertificate | None = rank.extra.get("certificate")
    facts = RankFacts(
        rank.status,
        rank.certified_fraction,
        rank.counterexample,
        rank.exact_counterexample,
        tuple(cert.hard_states) if cert is not None else (),
    )
    decision, notes = pbh_cascade(pair, facts, budget, dual=dual)
    if decision is not None:
        return PropertyResult(
            name,
            decision.status,
            decision.detail,
            decision.method,
            decision.counterexample,
            decision.certified_fraction,
            exact_counterexample=decision.exact_counterexample,
            extra=dict(decision.extra),
        )
    notes.append(
        f"{word} is certified on {percent(rank.certified_fraction, False)} of the "
        "domain (which implies it there); no state with an unstable "
        f"{mode_word} mode was found elsewhere"
    )
    if budget.out_of_time():
        notes.insert(0, f"{TIME_LIMIT}: the PBH search stopped at the deadline")
    return PropertyResult(
        name,
        "unknown",
        "; ".join(notes),
        f"from {word} + PBH search at {DPS} digits",
        None,
        rank.certified_fraction,
    )


def _local_how(local: LocalPBH | None) -> str:
    return "A or B is not finite there" if local is None else local.how


@_timed
def stabilizability(
    model: SDCModel,
    rank: PropertyResult,
    time_limit: float | None = None,
    budget: Budget | None = None,
) -> PropertyResult:
    r"""PBH stabilizability of (A(x), B(x)) over the domain, given the controllability result.

    Stabilizable at :math:`x` iff every eigenvalue :math:`\lambda` of :math:`A(x)` with
    :math:`\operatorname{Re}\lambda \ge 0` has :math:`\operatorname{rank}[A - \lambda I,\
    B] = n` (PBH).  ``proved`` when controllability is proved (it implies it) or, for a
    constant pair, exactly (Kalman decomposition, Routh-Hurwitz); ``refuted`` at a state
    with an unstable (or marginal) uncontrollable mode confirmed at 50 digits; else
    ``unknown``.

    Parameters
    ----------
    model : SDCModel
        The plant and its factorisation.
    rank : PropertyResult
        The result of :func:`controllability` for the same model: its counterexample
        and hard states are where the PBH search starts.
    time_limit : float or None
        Seconds for the PBH search (None: no limit; used only when ``budget`` is None).
    budget : Budget or None
        The :class:`~vehicle_workbench.proofs.budget.Budget` to draw on, in place of
        ``time_limit``: the PBH search from the hard states stops at its deadline
        (no boxes are spent here).  None: a fresh ``Budget(time_limit)``.

    Returns
    -------
    PropertyResult
        Named ``stabilizability``.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc import sdc_model
    >>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
    >>> model = sdc_model("osc", [x1, x2], [u], f=[x2, -x1], B=[[0], [x1]],
    ...                   A=[[0, 1], [-1, 0]], domain={x1: (-1, 1), x2: (-1, 1)})
    >>> rank = controllability(model, max_boxes=500)
    >>> result = stabilizability(model, rank, budget=Budget(10.0))
    >>> result.status          # at x1 = 0 the modes +-1j (Re = 0) are uncontrollable
    'refuted'
    """
    if budget is None:
        budget = Budget(time_limit)
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain(), model.domain)
    return _pbh_property("stabilizability", rank, pair, False, budget)


def _output_matrix(Q: sp.MatrixBase) -> sp.Matrix:
    """C with ker C = ker Q^{1/2} = ker Q (rows: a basis of Q's row space, exact)."""
    rows = sp.Matrix(Q).rowspace()
    return sp.Matrix.vstack(*rows) if rows else sp.zeros(1, Q.shape[0])


@_timed
def detectability(
    model: SDCModel,
    *,
    max_boxes: int = 20_000,
    time_limit: float | None = None,
    budget: Budget | None = None,
    on_progress: Callable[[int, float], None] | None = None,
) -> PropertyResult:
    r"""Detectability of :math:`(A(x), Q^{1/2})` (dual PBH), observability first.

    :math:`(A, C)` is detectable iff :math:`(A^\top, C^\top)` is stabilizable, with
    :math:`C` a rational basis of the row space of :math:`Q` (:math:`\ker C = \ker
    Q^{1/2}`).  :math:`Q \succ 0` proves it at once; otherwise observability is
    certified as the controllability of the dual pair, then the dual PBH search looks
    for an unobservable mode with :math:`\operatorname{Re}\lambda \ge 0`.

    Parameters
    ----------
    model : SDCModel
        The plant, its factorisation and its weight ``Q``.
    max_boxes : int
        Box evaluations of the observability branch and bound (used only when
        ``budget`` is None).
    time_limit : float or None
        Seconds for the whole test (None: no limit; used only when ``budget`` is None).
    budget : Budget or None
        The :class:`~vehicle_workbench.proofs.budget.Budget` to draw on, in place of
        ``max_boxes`` and ``time_limit``.  The observability rank certificate gets the
        share :data:`~vehicle_workbench.proofs.budget.OBSERVABILITY_RANK` of the time
        left (and the budget's box pool); the dual PBH search stops at the budget's
        own deadline.  None: a fresh ``Budget(time_limit, max_boxes=max_boxes)``.
    on_progress : callable or None
        Called with ``(boxes, certified_fraction)`` by the observability certificate.

    Returns
    -------
    PropertyResult
        Named ``detectability``.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc import sdc_model
    >>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
    >>> model = sdc_model("osc", [x1, x2], [u], f=[x2, -x1], B=[[0], [x1]],
    ...                   A=[[0, 1], [-1, 0]], domain={x1: (-1, 1), x2: (-1, 1)})
    >>> result = detectability(model, budget=Budget(10.0))     # Q = I by default
    >>> result.status, result.method
    ('proved', 'exact rank of Q')
    """
    C = _output_matrix(model.Q)
    if C.rank() == model.n:
        return PropertyResult(
            "detectability",
            "proved",
            "Q ≻ 0, so Q^½ is invertible and (A, Q^½) is observable at every state",
            "exact rank of Q",
            None,
            1.0,
            extra={"path": "positive-definite-Q"},
        )
    if budget is None:
        budget = Budget(time_limit, max_boxes=max_boxes)
    if budget.out_of_time():
        return not_finished(
            "detectability",
            TIME_LIMIT,
            "Q is singular and the observability test did not start before the deadline",
        )
    cert = certify_controllable(
        model.A.T,
        C.T,
        model.states,
        model.float_domain(),
        budget=budget.share(OBSERVABILITY_RANK),
        on_progress=on_progress,
    )
    rank = _from_certificate("observability", cert)
    pair = PairEvaluator(model.A.T, C.T, model.states, model.float_domain(), model.domain)
    result = _pbh_property("detectability", rank, pair, True, budget)
    if rank.status != "proved":
        result = dataclasses.replace(
            result,
            detail=f"Q is singular (rank {C.rank()}); observability of (A, Q^½) "
            "(O = [Q^½; Q^½A; …] of rank n, tested as controllability of "
            f"the dual pair (Aᵀ, Q^½)): {rank.status}, "
            f"{dual_words(rank.detail)}. {dual_words(result.detail)}",
            method=dual_words(result.method),
        )
    return result


_DUAL_WORDS = (
    (r"\buncontrollable\b", "unobservable"),
    (r"\bcontrollability\b", "observability"),
    (r"\bcontrollable\b", "observable"),
    (r"\bdet K\b", "det O"),
    (r"\bKalman matrix\b", "observability matrix O"),
    (r"\bKalman gap\b", "observability gap"),
    (r"\bσ_min\(K\)", "σ_min(O)"),
)


def dual_words(text: str) -> str:
    r"""A controllability message about the dual pair :math:`(A^\top, Q^{1/2})`, told as
    observability of :math:`(A, Q^{1/2})`: its Kalman matrix is their observability
    matrix transposed, an uncontrollable mode of the one an unobservable mode of the other.

    Parameters
    ----------
    text : str
        A detail or method written for controllability.

    Returns
    -------
    str
        The same text in the words of observability.

    Examples
    --------
    >>> dual_words("det K = x1: the mode 0 is uncontrollable (Kalman gap 0)")
    'det O = x1: the mode 0 is unobservable (observability gap 0)'
    """
    for pattern, word in _DUAL_WORDS:
        text = re.sub(pattern, word, text)
    return text


@_timed
def riccati(model: SDCModel, samples: int = 64, budget: Budget | None = None) -> PropertyResult:
    r"""CARE at Sobol states: :math:`P \succ 0`, :math:`A - BR^{-1}B^\top P` Hurwitz (sampled).

    The states are solved one at a time while ``budget`` has time; the deadline ends the
    sampling (``unknown`` with reason :data:`TIME_LIMIT`, unless a state already failed,
    which is then examined by PBH as long as time is left).
    """
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain(), model.domain)
    Q = np.array(model.Q.tolist(), dtype=float)
    R = np.array(model.R.tolist(), dtype=float)
    Rinv = np.linalg.inv(R)
    worst: tuple[float, dict[str, float], float] | None = None  # margin, state, min eig P
    failures: list[tuple[dict[str, float], str]] = []
    solved = 0
    points = pair.sample_points(samples)
    for x in points:
        if _out_of_time(budget):
            break
        solved += 1
        A, B = pair.fA(x), pair.fB(x)
        point = dict(zip(model.names, map(float, x)))
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
            failures.append((point, "A or B is not finite there"))
            continue
        try:
            P = care(A, B, Q, R).P
        except RiccatiFailure as exc:
            failures.append((point, "no solution: " + " ".join(str(exc).split())))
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
        elif worst is None or margin < worst[0] * (1 - 1e-6):
            # the first of the sample states within 1e-6 of the least margin: a near
            # tie between two states never picks another one on another machine
            worst = (margin, point, pmin)
    n_ok = len(points) - len(failures)
    method = (
        f"sampled: verified CARE (python-control/slycot, else scipy) at {len(points)} Sobol states"
    )
    if failures:
        return _riccati_failed(model, pair, failures, len(points), method, budget=budget)
    if solved < len(points):
        done = (
            ""
            if worst is None
            else f"; worst closed-loop margin so far {worst[0]:.6g} at {_fmt_state(worst[1])}"
        )
        return not_finished(
            "riccati",
            TIME_LIMIT,
            f"the CARE held at the {solved} of "
            f"{len(points)} sample states solved before the deadline{done}",
            method + " (stopped at the deadline)",
        )
    # every state (the centre at least) was solved and none failed: each set or kept worst
    assert worst is not None
    margin, point, pmin = worst
    return PropertyResult(
        "riccati",
        "sampled",
        f"held at all {n_ok} sample states (P ≻ 0, A - BR⁻¹BᵀP Hurwitz); worst closed-loop "
        f"margin -max Re λ = {_margin_text(pair, point, margin, Q, R)} at "
        f"{_fmt_state(point)}",
        method,
        None,
        0.0,
        extra={"worst_margin": margin, "where": point, "min_eig_P": pmin, "samples": len(points)},
    )


def _closed_loop_margin(A, B, P, R) -> float:
    return float(-np.linalg.eigvals(A - B @ np.linalg.solve(R, B.T @ P)).real.max())


def _margin_text(
    pair: PairEvaluator, point: dict[str, float], margin: float, Q: np.ndarray, R: np.ndarray
) -> str:
    """The margin with the digits that survive the other CARE algorithm (scipy's QZ for
    slycot's Schur) and single-threaded BLAS at the same state
    (:func:`~vehicle_workbench.analysis.digits.robust`): the digits another machine
    prints too."""
    from threadpoolctl import threadpool_limits

    from vehicle_workbench.analysis.digits import agreed, robust

    x = [point[name] for name in pair.names]
    A, B = pair.fA(x), pair.fB(x)
    family = [margin]
    for order in (("scipy", "slycot"), ("slycot", "scipy")):
        try:
            with threadpool_limits(limits=1, user_api="blas"):
                family.append(_closed_loop_margin(A, B, care(A, B, Q, R, backends=order).P, R))
        except RiccatiFailure:
            continue
    # 6 digits where the solves agree to 1e-7, 3 to 1e-4, else the range of the three
    return robust(family) or agreed(family)


def _riccati_failed(
    model: SDCModel,
    pair: PairEvaluator,
    failures: list[tuple[dict[str, float], str]],
    n_points: int,
    method: str,
    budget: Budget | None = None,
) -> PropertyResult:
    """The CARE failed at some states: refuted where PBH at 50 digits finds an unstable
    uncontrollable mode (no stabilizing solution can exist there), else unknown; the
    PBH tests stop at ``budget``'s deadline.

    A mode flagged against the box's scaling must be confirmed by the local,
    scale-invariant test at its own state
    (:func:`~vehicle_workbench.proofs.controllability._local_pbh.local_pbh`: exact where
    the entries there are rational, as for a constant pair, else balanced at 50
    digits); otherwise the failure is solver trouble and the result ``unknown``.  A
    refutation carries ``extra["cause"] = REFUTED_BY_UNCONTROLLABLE_MODE``, which the
    checker's implication rule reads."""
    unconfirmed: list[str] = []
    for point, why in failures:
        if _out_of_time(budget):
            point, why = failures[0]
            return not_finished(
                "riccati",
                TIME_LIMIT,
                f"the CARE failed at {len(failures)} of the states "
                f"solved (of {n_points}), e.g. {_fmt_state(point)}: {why}; the PBH test of "
                "those states did not finish before the deadline",
                method,
            )
        exact = [repr(point[k]) for k in model.names]
        A, B = pair.A_at(exact), pair.B_at(exact)
        modes = [] if A is None or B is None else uncontrollable_modes(A, B, scaling=pair.scaling)
        bad = [md for md in modes if md.unstable and not md.controllable]
        if not bad:
            continue
        # flagged against the box's scale: confirmed only by the local, scale-invariant
        # test at the state (exact where the entries there are rational)
        local = local_pbh(pair, exact, exact_point=True)
        if local is not None and local.refutes(unstable_only=True):
            how = (
                local.how
                if local.exact
                else f"PBH at {DPS} digits, confirmed by the balanced test at the state"
            )
            return PropertyResult(
                "riccati",
                "refuted",
                f"no stabilizing solution can exist at "
                f"{_fmt_state(point)}: {bad[0].describe()} ({how}); solver: {why}",
                method + f" + PBH at {DPS} digits",
                point,
                0.0,
                extra={"cause": REFUTED_BY_UNCONTROLLABLE_MODE, "solver": why},
            )
        unconfirmed.append(
            f"at {_fmt_state(point)} the box-scaled PBH test flags "
            f"{bad[0].describe()}, but the local test does not confirm it "
            f"({_local_how(local)})"
        )
    point, why = failures[0]
    return PropertyResult(
        "riccati",
        "unknown",
        f"solver trouble at {len(failures)} of {n_points} states, "
        f"e.g. at {_fmt_state(point)}: {why}; no unstable uncontrollable mode confirmed "
        f"there (PBH at {DPS} digits, exact or balanced at the state"
        + "".join(f"; {note}" for note in unconfirmed[:1])
        + "): numerical trouble, not a proof of failure",
        method,
        None,
        0.0,
        extra={"failures": len(failures)},
    )
