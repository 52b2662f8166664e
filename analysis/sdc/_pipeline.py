r"""The check itself: the six properties of a factorisation in order, each gated.

:func:`pipeline` is the one sequence every runner executes (this process, or the child
of :mod:`analysis.sdc._isolated`): identity, equilibrium, then, where A(x) and B(x) are
defined on the whole domain, controllability, stabilizability, detectability and the
Riccati sample (and the ``lmi`` evidence if asked).  Each property is handed to
:func:`~analysis.sdc._recheck.gate` as soon as it is found (no ``proved`` leaves
unrechecked) and then to :func:`~analysis.sdc._report.respect_implications`; one
:class:`~vehicle_workbench.proofs.infra.budget.Budget` is shared out over the steps.  The
report is made by :func:`~analysis.sdc._report.build_report`.
"""

from __future__ import annotations

from collections.abc import Callable

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.analysis.sdc._properties import (
    PROPERTIES,
    TIME_LIMIT,
    PropertyResult,
    controllability,
    detectability,
    equilibrium,
    identity,
    not_finished,
    riccati,
    stabilizability,
)
from vehicle_workbench.analysis.sdc._recheck import gate
from vehicle_workbench.analysis.sdc._report import SDCReport, build_report, respect_implications
from vehicle_workbench.analysis.sdc._request import CheckRequest
from vehicle_workbench.proofs.infra import parallel
from vehicle_workbench.proofs.infra.budget import (
    CHECK_CONTROLLABILITY,
    CHECK_DEFINEDNESS,
    CHECK_DETECTABILITY,
    CHECK_IDENTITY,
    CHECK_RICCATI,
    CHECK_STABILIZABILITY,
    MIN_SECONDS,
    Budget,
)
from vehicle_workbench.proofs.intervals import undefined_conditions

__all__ = ["pipeline"]


def pipeline(
    model: SDCModel,
    request: CheckRequest,
    on_progress: Callable[[str, int, float], None] | None = None,
    on_result: Callable[[PropertyResult], None] | None = None,
) -> SDCReport:
    """Run the properties of ``model`` in this process under ``request`` (module docstring).

    Parameters
    ----------
    model : SDCModel
        A validated model (:func:`~analysis.sdc._model.validated`).
    request : CheckRequest
        The options; ``isolate`` and ``memory_limit`` are the runner's and not read
        here.  The branch and bound runs on ``request.workers`` local processes or on
        ``request.scheduler``'s cluster.
    on_progress : callable or None
        ``on_progress(property, boxes, certified_fraction)`` during long branch and
        bound runs.
    on_result : callable or None
        Called with each finished property, in report order.

    Returns
    -------
    SDCReport
        The six properties (seven with ``lmi``) and the verdict.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
    >>> pipeline(model, CheckRequest(samples=4, max_boxes=50)).verdict
    'pass'
    """
    with parallel.using(parallel.local(request.workers, request.scheduler), close=True):
        return _pipeline(model, request, on_progress, on_result)


def _pipeline(model, request, on_progress, on_result) -> SDCReport:
    budget = Budget(request.time_limit)  # the whole check; each step below takes a share of it
    results: list[PropertyResult] = []

    certificates: dict = {}

    def done(found: PropertyResult) -> PropertyResult:
        # no proved leaves unrechecked: certificate, recheck apart from the prover, exact
        # cross-check at rational states (a contradiction refutes; a failed recheck
        # raises); a refutation moves to an exact state where one is found
        left = budget.remaining()
        result = gate(
            found,
            model,
            certificates,
            seconds=5.0 if left is None else max(0.0, min(5.0, 0.5 * left)),
            recheck_seconds=None if left is None else max(1.0, left),
        )
        result = respect_implications(result, results)
        results.append(result)
        if on_result is not None:
            on_result(result)
        # the next prover starts from the search's own (float) states
        return result if result.status != found.status or result.status != "refuted" else found

    def progress(name):
        if on_progress is None:
            return None
        return lambda boxes, fraction: on_progress(name, boxes, fraction)

    done(
        identity(
            model, samples=request.samples, budget=budget.share(CHECK_IDENTITY, floor=MIN_SECONDS)
        )
    )
    done(equilibrium(model, budget=budget))
    defined = budget.share(CHECK_DEFINEDNESS, floor=MIN_SECONDS)
    # the entries, and the partial parts of the model as written that folding may have
    # erased from them (``0*log(x - 5)``): the pair exists only where all are defined
    undefined = undefined_conditions(
        list(model.A) + list(model.B) + list(model.guards),
        model.states,
        model.float_domain(),
        budget=defined,
    )
    if undefined:  # the pair does not exist at some states: nothing about it is proved
        conditions = "; ".join(c.describe() for c in undefined[:3])
        why = "A(x) or B(x) is not real and finite on the whole domain: " + conditions
        # without a certified zero, a condition the deadline cut short is not a failure
        stopped = defined.out_of_time() and all(c.point is None for c in undefined)
        for name in PROPERTIES[2:]:
            done(
                not_finished(
                    name,
                    TIME_LIMIT,
                    "the definedness of A(x) and B(x) on the "
                    f"domain was not settled before the deadline ({conditions})",
                    "arb branch and bound on the definedness conditions",
                )
                if stopped
                else PropertyResult(
                    name, "unknown", why, "arb branch and bound on the definedness conditions"
                )
            )
    else:
        ctrl = done(
            controllability(
                model,
                budget=budget.share(
                    CHECK_CONTROLLABILITY, floor=MIN_SECONDS, max_boxes=request.max_boxes
                ),
                on_progress=progress("controllability"),
            )
        )
        done(
            stabilizability(
                model, ctrl, budget=budget.share(CHECK_STABILIZABILITY, floor=MIN_SECONDS)
            )
        )
        done(
            detectability(
                model,
                budget=budget.share(
                    CHECK_DETECTABILITY, floor=MIN_SECONDS, max_boxes=request.max_boxes
                ),
                on_progress=progress("detectability"),
            )
        )
        done(
            riccati(
                model,
                samples=request.samples,
                budget=budget.share(CHECK_RICCATI, floor=MIN_SECONDS) if request.lmi else budget,
            )
        )
    assert tuple(r.name for r in results) == PROPERTIES
    if request.lmi:
        # imported only when asked for: it brings in cvxpy, the slowest import of all
        from vehicle_workbench.analysis.sdc._lmi import lmi_evidence

        done(lmi_evidence(model, samples=request.samples, budget=budget))
    return build_report(
        model,
        results,
        lmi=request.lmi,
        seconds=budget.elapsed(),
        time_limit=request.time_limit,
    )
