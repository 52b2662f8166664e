r"""The sampled property: ``riccati``.

At a deterministic Sobol sample the CARE
:math:`A^\top P + PA - PBR^{-1}B^\top P + Q = 0` has a solution :math:`P \succ 0`
with :math:`A - BR^{-1}B^\top P` Hurwitz (the verified
:func:`vehicle_workbench.sim.solvers.care` of the simulators, then the checks here):
``sampled`` at best, never ``proved``.
"""

from __future__ import annotations

import numpy as np

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.analysis.sdc._pair import local_how
from vehicle_workbench.analysis.sdc._result import (
    REFUTED_BY_UNCONTROLLABLE_MODE,
    TIME_LIMIT,
    PropertyResult,
    fmt_state,
    not_finished,
    out_of_time,
    timed,
)
from vehicle_workbench.proofs.controllability import (
    DPS,
    PairEvaluator,
    local_pbh,
    uncontrollable_modes,
)
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.sim.solvers import RiccatiFailure, care

__all__ = ["riccati"]


@timed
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
        if out_of_time(budget):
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
            else f"; worst closed-loop margin so far {worst[0]:.6g} at {fmt_state(worst[1])}"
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
        f"{fmt_state(point)}",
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
        if out_of_time(budget):
            point, why = failures[0]
            return not_finished(
                "riccati",
                TIME_LIMIT,
                f"the CARE failed at {len(failures)} of the states "
                f"solved (of {n_points}), e.g. {fmt_state(point)}: {why}; the PBH test of "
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
                f"{fmt_state(point)}: {bad[0].describe()} ({how}); solver: {why}",
                method + f" + PBH at {DPS} digits",
                point,
                0.0,
                extra={"cause": REFUTED_BY_UNCONTROLLABLE_MODE, "solver": why},
            )
        unconfirmed.append(
            f"at {fmt_state(point)} the box-scaled PBH test flags "
            f"{bad[0].describe()}, but the local test does not confirm it "
            f"({local_how(local)})"
        )
    point, why = failures[0]
    return PropertyResult(
        "riccati",
        "unknown",
        f"solver trouble at {len(failures)} of {n_points} states, "
        f"e.g. at {fmt_state(point)}: {why}; no unstable uncontrollable mode confirmed "
        f"there (PBH at {DPS} digits, exact or balanced at the state"
        + "".join(f"; {note}" for note in unconfirmed[:1])
        + "): numerical trouble, not a proof of failure",
        method,
        None,
        0.0,
        extra={"failures": len(failures)},
    )
