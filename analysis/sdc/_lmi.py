r"""``workbench check-sdc --lmi``: LMI evidence at the Riccati sample.

Two semidefinite programs (:mod:`analysis.lmi._certificates`, cvxpy) on the same Sobol states as
the ``riccati`` property:

* the **stabilizability margin** :math:`\alpha^*(A(x), B(x))` at every state (its
  minimum is reported, with where);
* a **common quadratic Lyapunov function** for the sampled closed loops
  :math:`A(x) - B(x)R^{-1}B(x)^\top P(x)`, with the largest common decay rate; if the LMI
  is infeasible, an unstable convex combination of two loops (proved with exact
  Routh–Hurwitz minors) refutes it with two concrete states.

Being sampled, the best status is ``sampled``; it never reads ``proved``, and it does
not enter the verdict (the contract's six properties decide it).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from vehicle_workbench.analysis.lmi import (
    common_lyapunov,
    convex_combination_witness,
    stabilizability_margin,
)
from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.analysis.sdc._result import (
    TIME_LIMIT,
    PropertyResult,
    fmt_state,
    not_finished,
)
from vehicle_workbench.proofs.controllability import PairEvaluator, is_hurwitz
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.sim.solvers import RiccatiFailure, care, hurwitz_abscissa

__all__ = ["lmi_evidence"]


def lmi_evidence(
    model: SDCModel, samples: int = 64, budget: Budget | None = None
) -> PropertyResult:
    """The ``lmi`` property of ``check-sdc --lmi`` (see the module docstring).

    The sample states are taken one at a time, and the common-Lyapunov LMI started,
    only while ``budget`` has time; otherwise ``unknown`` with reason ``time limit``.
    """
    start = time.perf_counter()

    def out_of_time() -> bool:
        return budget is not None and budget.out_of_time()

    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain(), model.domain)
    Q = np.array(model.Q.tolist(), dtype=float)
    R = np.array(model.R.tolist(), dtype=float)
    Rinv = np.linalg.inv(R)
    points, loops, margins = [], [], []
    sample = pair.sample_points(samples)
    for k, x in enumerate(sample):
        if out_of_time():
            return dataclasses.replace(
                not_finished(
                    "lmi",
                    TIME_LIMIT,
                    f"{k} of {len(sample)} sample states done before the deadline",
                    "sampled (stopped at the deadline)",
                ),
                seconds=time.perf_counter() - start,
            )
        A, B = pair.fA(x), pair.fB(x)
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
            continue
        margins.append((stabilizability_margin(A, B, iters=15).alpha, x))
        try:
            P = care(A, B, Q, R).P
        except RiccatiFailure:
            continue
        acl = A - B @ Rinv @ B.T @ (0.5 * (P + P.T))
        if hurwitz_abscissa(acl) < 0:
            loops.append(acl)
            points.append(x)
    method = (
        f"sampled: {samples} Sobol states; stabilizability-margin and "
        "common-Lyapunov LMIs (cvxpy/Clarabel, numerical)"
    )
    state = lambda x: dict(zip(model.names, map(float, x)))  # noqa: E731
    where_text = lambda x: fmt_state(state(x))  # noqa: E731
    known = [(a, x) for a, x in margins if a is not None]
    worst_margin, where = min(known, key=lambda m: m[0]) if known else (None, None)
    extra: dict[str, object] = {
        "min_stabilizability_margin": worst_margin,
        "samples": samples,
        "closed_loops": len(loops),
    }
    text_margin = (
        "no margin could be computed"
        if worst_margin is None
        else f"smallest stabilizability margin {worst_margin:.4g} at {where_text(where)}"
    )
    if not loops:
        return PropertyResult(
            "lmi",
            "unknown",
            f"no stabilizing CARE solution at the sample; {text_margin}",
            method,
            seconds=time.perf_counter() - start,
            extra=extra,
        )
    if out_of_time():
        return dataclasses.replace(
            not_finished(
                "lmi",
                TIME_LIMIT,
                f"the common-Lyapunov LMI did not start before the deadline; {text_margin}",
                method,
            ),
            seconds=time.perf_counter() - start,
            extra=extra,
        )
    res = common_lyapunov(loops, iters=20)
    extra["common_lyapunov"] = res.status
    extra["alpha"] = res.alpha
    if res.status == "feasible":
        ok = worst_margin is not None and worst_margin > 0
        return PropertyResult(
            "lmi",
            "sampled" if ok else "unknown",
            f"a common P ≻ 0 for the {len(loops)} sampled closed loops, decay rate "
            f"{res.alpha:.4g} (cond P {res.condition:.3g}); {text_margin}",
            method,
            seconds=time.perf_counter() - start,
            extra=extra,
        )
    worst, i, j, theta = convex_combination_witness(loops)
    combo = theta * loops[i] + (1 - theta) * loops[j]
    if worst > 0 and not is_hurwitz(combo) and is_hurwitz(loops[i]) and is_hurwitz(loops[j]):
        extra["second_state"] = state(points[j])
        extra["theta"] = theta
        return PropertyResult(
            "lmi",
            "refuted",
            f"no common quadratic Lyapunov function: the loops at {where_text(points[i])} and "
            f"{where_text(points[j])} are Hurwitz but {theta:.2f}·first + {1 - theta:.2f}·second "
            f"is not (exact Routh–Hurwitz; max Re λ {worst:.3g}); {text_margin}",
            method + " + exact Routh–Hurwitz",
            state(points[i]),
            seconds=time.perf_counter() - start,
            extra=extra,
        )
    return PropertyResult(
        "lmi",
        "unknown",
        f"the common-Lyapunov LMI is {res.status} "
        f"({res.detail}) and no unstable convex combination was found; "
        f"{text_margin}",
        method,
        seconds=time.perf_counter() - start,
        extra=extra,
    )
