r"""The properties of the factorisation itself: ``identity`` and ``equilibrium``.

``identity``
    :math:`A(x)x + b(x) \equiv f(x)`: ``proved`` only symbolically; otherwise the
    residual is evaluated with 50-digit arb at Sobol states of the domain and a ball
    excluding 0 ``refutes`` it at that state; all balls containing 0 leave it ``unknown``.
``equilibrium`` (information, not in the verdict)
    the origin is an equilibrium, :math:`f(0) = 0`, and :math:`A(0) = Df(0)`.
"""

from __future__ import annotations

import sympy as sp

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.analysis.sdc._result import (
    TIME_LIMIT,
    PropertyResult,
    fmt_state,
    not_finished,
    out_of_time,
    timed,
)
from vehicle_workbench.proofs.controllability import (
    MatrixAtPoint,
    PairEvaluator,
)
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.infra.errors import WorkbenchError
from vehicle_workbench.proofs.infra.growth import symbolic_cost
from vehicle_workbench.proofs.intervals import (
    is_identically_zero,
    is_pythagorean_zero,
    regularize,
)

__all__ = ["identity", "equilibrium"]


def _state_vector(model: SDCModel) -> sp.Matrix:
    return sp.Matrix(model.states)


@timed
def identity(model: SDCModel, samples: int = 64, budget: Budget | None = None) -> PropertyResult:
    r""":math:`A(x)x + b(x) - f(x) \equiv 0`: symbolically, else by 50-digit sampling.

    The symbolic test is sympy's rewriting, then, for a residual polynomial in sines and
    cosines, its reduction modulo :math:`\sin^2 a + \cos^2 a - 1`
    (:func:`~vehicle_workbench.proofs.intervals._removable.is_pythagorean_zero`).
    Refuted at a sample state where the residual's ball excludes 0, else unknown.  A
    row whose residual would grow past the bounds of
    :func:`~vehicle_workbench.proofs.infra.growth.symbolic_cost` is not rewritten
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
        if out_of_time(budget):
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
    if out_of_time(budget):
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
        if out_of_time(budget):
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
            f" ± {float(ball.rad()):.1e} (50-digit arb, excludes 0) at {fmt_state(point)}",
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
    if out_of_time(budget):
        raise _Undecided(TIME_LIMIT)
    cost = symbolic_cost(expr, expand=expand)
    if cost is not None:
        raise _Undecided(f"an expression is too large for the symbolic test ({cost})")


@timed
def equilibrium(model: SDCModel, budget: Budget | None = None) -> PropertyResult:
    """Information: f(0) = 0 and A(0) = Df(0) (b ≡ 0 makes the origin an equilibrium).

    Each symbolic test starts only while ``budget`` has time and its expression is
    within the bounds of :func:`~vehicle_workbench.proofs.infra.growth.symbolic_cost`;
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
