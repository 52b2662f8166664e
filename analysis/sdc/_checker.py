r"""``check_sdc``: run the six properties on a factorisation and decide the verdict.

Verdict: ``fail`` if identity, stabilizability, detectability or riccati is refuted;
``pass`` if identity, stabilizability and detectability are proved and riccati is
``sampled``; ``unknown`` otherwise.  Where A(x) or B(x) is not defined on the whole
domain (a pole, ``sqrt``/``log`` of a possibly negative argument;
:mod:`proofs.intervals._definedness`) the pair's four properties are ``unknown`` with
that reason.  A refuted controllability with a proved stabilizability is reported, not
a failure; a refutation that contradicts proved properties implying the contrary is
withdrawn, ``unknown`` (:func:`respect_implications`); the equilibrium property is
information only.  Exit codes of the CLI: 0 pass, 1 fail,
2 bad input, 3 unknown (:data:`EXIT_CODES`).

Python API: :func:`check_sdc` takes an :class:`~analysis.sdc._model.SDCModel`, built
from sympy objects with :func:`~analysis.sdc._model.sdc_model` or from a file with
:func:`~analysis.sdc._loader.load_sdc`.

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.analysis.sdc._model import sdc_model
>>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
>>> model = sdc_model("pendulum", [x1, x2], [u], f=[x2, -sp.sin(x1)], B=[[0], [1]],
...                   A=[[0, 1], [-sp.sin(x1) / x1, 0]], domain={x1: (-3, 3), x2: (-5, 5)})
>>> report = check_sdc(model, samples=8)
>>> report.verdict, [p.status for p in report.properties]
('pass', ['proved', 'proved', 'proved', 'proved', 'proved', 'sampled'])
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from vehicle_workbench.analysis.sdc._arguments import MAX_WORKERS, check_arguments, check_count
from vehicle_workbench.analysis.sdc._model import SDCModel, validated
from vehicle_workbench.analysis.sdc._properties import (
    PROPERTIES,
    REFUTED_BY_UNCONTROLLABLE_MODE,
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
from vehicle_workbench.proofs import parallel
from vehicle_workbench.proofs.budget import (
    CHECK_CONTROLLABILITY,
    CHECK_DEFINEDNESS,
    CHECK_DETECTABILITY,
    CHECK_IDENTITY,
    CHECK_RICCATI,
    CHECK_STABILIZABILITY,
    MIN_SECONDS,
    Budget,
)
from vehicle_workbench.proofs.errors import InvalidArgument
from vehicle_workbench.proofs.intervals import undefined_conditions

__all__ = [
    "SDCReport",
    "check_sdc",
    "verdict",
    "respect_implications",
    "EXIT_CODES",
    "IMPLICATIONS",
]

#: CLI exit code per verdict (2 is a bad input file, before any verdict).
EXIT_CODES = {"pass": 0, "fail": 1, "unknown": 3}
_DECISIVE = ("identity", "stabilizability", "detectability", "riccati")
#: ``(property, premises, cause, why)``: where every premise is proved, ``property``
#: cannot be refuted (for that ``extra["cause"]`` only, unless it is None), because
#: ``why`` (:func:`respect_implications`).
IMPLICATIONS = (
    (
        "stabilizability",
        ("controllability",),
        None,
        "controllability is proved on the whole domain, which implies stabilizability",
    ),
    (
        "riccati",
        ("stabilizability", "detectability"),
        None,
        "stabilizability and detectability are proved on the whole domain, so at every "
        "state the CARE has a unique stabilizing solution",
    ),
    (
        "riccati",
        ("stabilizability",),
        REFUTED_BY_UNCONTROLLABLE_MODE,
        "stabilizability is proved on the whole domain: no state has an unstable "
        "uncontrollable mode",
    ),
)


def verdict(results: dict[str, str]) -> str:
    """The verdict from ``{property: status}`` (the rule of the module docstring).

    Parameters
    ----------
    results : dict of str to str
        Status per property name; a missing property counts as not proved.

    Returns
    -------
    str
        ``"fail"``, ``"pass"`` or ``"unknown"``.

    Examples
    --------
    >>> verdict({"identity": "proved", "stabilizability": "proved",
    ...          "detectability": "proved", "riccati": "sampled"})
    'pass'
    >>> verdict({"identity": "proved", "riccati": "refuted"})
    'fail'
    """
    if any(results.get(k) == "refuted" for k in _DECISIVE):
        return "fail"
    if (
        all(results.get(k) == "proved" for k in ("identity", "stabilizability", "detectability"))
        and results.get("riccati") == "sampled"
    ):
        return "pass"
    return "unknown"


def respect_implications(
    result: PropertyResult, earlier: Sequence[PropertyResult]
) -> PropertyResult:
    r"""Withdraw a refutation that properties proved before it rule out (:data:`IMPLICATIONS`).

    The rule: no property is refuted where the checker has proved properties that imply
    it.  Controllability at every state implies stabilizability there; stabilizability
    and detectability of :math:`(A(x), Q^{1/2})` at every state give the CARE a unique
    stabilizing solution at every state, so ``riccati`` cannot be refuted (for lack of
    one); and a ``riccati`` refutation *by an unstable uncontrollable mode*
    (``extra["cause"]``) cannot stand where stabilizability is proved.  Such a
    refutation is numerical trouble (the solver, or a PBH test at the box's scale): it
    becomes ``unknown`` with the reason, its counterexample dropped and its old detail
    kept in ``extra["withdrawn"]``.  Applied to each property as it is finished, so the
    premises come before it in report order.

    Parameters
    ----------
    result : PropertyResult
        The property just computed.
    earlier : sequence of PropertyResult
        The properties computed before it.

    Returns
    -------
    PropertyResult
        ``result`` itself, or its withdrawn (``unknown``) form.

    Examples
    --------
    >>> proved = [PropertyResult(n, "proved", "", "", None, 1.0)
    ...           for n in ("controllability", "stabilizability", "detectability")]
    >>> care = PropertyResult("riccati", "refuted", "no stabilizing solution can exist at "
    ...                       "x=0: ...; solver: did not converge", "sampled", {"x": 0.0},
    ...                       extra={"solver": "did not converge"})
    >>> withdrawn = respect_implications(care, proved)
    >>> withdrawn.status, withdrawn.counterexample, withdrawn.detail[:40]
    ('unknown', None, 'solver trouble at x=0: did not converge;')
    >>> respect_implications(care, proved[2:]) is care          # nothing proved implies it
    True
    """
    if result.status != "refuted":
        return result
    proved = {r.name for r in earlier if r.status == "proved"}
    for name, premises, cause, why in IMPLICATIONS:
        if (
            name != result.name
            or not proved.issuperset(premises)
            or (cause is not None and result.extra.get("cause") != cause)
        ):
            continue
        assert result.counterexample is not None  # refuted: PropertyResult requires one
        where = ", ".join(f"{k}={v:.10g}" for k, v in result.counterexample.items())
        claim = result.detail.split("; solver: ")[0]
        solver = result.extra.get("solver")
        detail = (
            f"solver trouble at {where}: {solver}; no uncontrollable mode confirmed: "
            f"{why}, so the refutation found ({claim}) is numerical trouble, not a "
            "failure"
            if solver is not None
            else f"{why}, so the refutation found at {where} ({claim}) is numerical "
            "trouble, not a failure"
        )
        return dataclasses.replace(
            result,
            status="unknown",
            detail=detail,
            counterexample=None,
            exact_counterexample=None,
            method=result.method + "; withdrawn: contradicts properties proved",
            extra={**result.extra, "withdrawn": result.detail},
        )
    return result


@dataclass(frozen=True)
class SDCReport:
    """The model checked, one :class:`PropertyResult` per property, and the verdict.

    Returned by :func:`check_sdc`; ``report["riccati"]`` is the property of that name.

    Attributes
    ----------
    model : SDCModel
        The model checked.
    properties : tuple of PropertyResult
        The six properties in the order of :data:`~analysis.sdc._properties.PROPERTIES`,
        then ``lmi`` if it was asked for.
    verdict : str
        ``"pass"``, ``"fail"`` or ``"unknown"`` (module docstring; ``lmi`` never enters
        it).
    seconds : float
        Wall time of the whole check.
    time_limit : float or None
        The time limit the check ran under (``None``: none).

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("unstable", [x], [u], f=[x], B=[[1]], A=[[1]], domain={x: (-1, 1)})
    >>> report = check_sdc(model, samples=4, max_boxes=50)
    >>> report.verdict, report.exit_code, report["controllability"].status
    ('pass', 0, 'proved')
    """

    model: SDCModel
    properties: tuple[PropertyResult, ...]
    verdict: str
    seconds: float
    time_limit: float | None

    @property
    def exit_code(self) -> int:
        """The CLI exit code of the verdict (:data:`EXIT_CODES`: 0 pass, 1 fail, 3 unknown)."""
        return EXIT_CODES[self.verdict]

    def __getitem__(self, name: str) -> PropertyResult:
        for p in self.properties:
            if p.name == name:
                return p
        raise KeyError(name)


def check_sdc(
    model: SDCModel,
    *,
    time_limit: float | None = None,
    samples: int = 64,
    max_boxes: int = 20_000,
    lmi: bool = False,
    on_progress: Callable[[str, int, float], None] | None = None,
    on_result: Callable[[PropertyResult], None] | None = None,
    isolate: bool = False,
    memory_limit: float | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> SDCReport:
    r"""Check a factorisation :math:`f = A(x)x + b(x)` of :math:`\dot x = f + B(x)u` on its domain.

    The properties, in order: identity :math:`A(x)x + b(x) \equiv f(x)`, equilibrium
    (information), controllability :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n`
    on the domain, stabilizability (PBH), detectability of :math:`(A, Q^{1/2})` and the
    Riccati equation at a Sobol sample; the verdict follows the rule of the module
    docstring.

    Parameters
    ----------
    model : SDCModel
        From :func:`~analysis.sdc._model.sdc_model` or :func:`~analysis.sdc._loader.load_sdc`.
    time_limit : float or None
        Seconds for the whole check: one :class:`~vehicle_workbench.proofs.budget.Budget`
        is handed down every step (identity, equilibrium, definedness, the rank
        certificates and PBH searches, the Riccati sampling, ``lmi``), each of which
        checks its deadline between units of work; a property whose budget runs out is
        ``unknown`` with reason ``time limit``.  ``None``: no limit (the box budget
        bounds the work).  The check is cooperative: a single step that does not return
        (a large solve) can overrun it, unless ``isolate``.
    samples : int
        Sobol states for the Riccati property (and the identity's fallback).
    max_boxes : int
        Box budget of each branch and bound.
    lmi : bool
        Also report the ``lmi`` evidence of :mod:`analysis.sdc._lmi` (sampled; it does
        not enter the verdict).
    on_progress : callable or None
        Called as ``on_progress(property, boxes, certified_fraction)`` during long
        branch-and-bound runs.
    on_result : callable or None
        Called with each :class:`PropertyResult` as soon as it is finished, in report
        order.
    isolate : bool
        Run the check in a child process (:func:`~analysis.sdc._isolated.run_isolated`)
        that is stopped at ``time_limit`` plus a grace of
        :data:`~analysis.sdc._isolated.GRACE_SECONDS` and runs under ``memory_limit``:
        what did not finish is ``unknown (time limit)`` or ``unknown (memory limit)``,
        whatever the model does.
    memory_limit : float or None
        With ``isolate``: megabytes of address space for the child (``None``:
        :func:`~analysis.sdc._isolated.default_memory_limit`).  Ignored otherwise.
    workers : int or None
        Local worker processes for the branch and bound, 1..:data:`MAX_WORKERS`
        (:func:`~vehicle_workbench.proofs.parallel.local`); ``None``: one per core
        (:func:`os.cpu_count`); 1: in this process.  The report is the same for any
        number (but for the seconds, and how far a search got under ``time_limit``); a
        search with fewer than :data:`~vehicle_workbench.proofs.parallel.MIN_PARALLEL_ITEMS`
        boxes ahead runs in process, and no process is started for a small problem.
    scheduler : str or None
        The address of a Dask scheduler, ``scheme://host:port``: the branch and bound
        sends its batches of boxes to that cluster's workers instead (``workers`` is
        then ignored).  A malformed address, or one where no scheduler with workers
        answers within :data:`~vehicle_workbench.proofs.parallel.CONNECT_SECONDS`, is
        an :class:`InvalidArgument` before any work.

    Returns
    -------
    SDCReport
        The six properties (seven with ``lmi``), the verdict and the time taken.

    Raises
    ------
    InvalidArgument
        Before any work, naming the argument and its value: ``model`` not an
        :class:`SDCModel`, ``time_limit`` (or ``memory_limit``) not ``None`` or a
        positive finite number, ``samples`` not an integer in 1..100000, ``max_boxes``
        not one in 1..10**7 (:mod:`analysis.sdc._arguments`); an
        :class:`InvalidArgumentType` (also a :class:`TypeError`) for a wrong type.
    SDCFileError
        For a model that :func:`~analysis.sdc._model.sdc_model` did not build and would
        not accept (built directly from the dataclass, or changed with
        :func:`dataclasses.replace`; :func:`~analysis.sdc._model.validated`).

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
    >>> report = check_sdc(model, samples=4, max_boxes=50)
    >>> report.verdict, [(p.name, p.status) for p in report.properties][:3]
    ('pass', [('identity', 'proved'), ('equilibrium', 'proved'), ('controllability', 'proved')])
    >>> wrong = sdc_model("wrong", [x], [u], f=[-x], B=[[1]], A=[[-2]], domain={x: (-1, 1)})
    >>> check_sdc(wrong, samples=4, max_boxes=50)["identity"].status
    'refuted'
    """
    check_arguments(
        model,
        time_limit=time_limit,
        samples=samples,
        max_boxes=max_boxes,
        lmi=lmi,
        on_progress=on_progress,
        on_result=on_result,
        memory_limit=memory_limit,
    )
    model = validated(model)  # a model not from sdc_model is validated as one would be
    if workers is not None:
        workers = check_count(workers, "workers", MAX_WORKERS)
    if scheduler is not None and (problem := parallel.address_problem(scheduler)):
        raise InvalidArgument("scheduler", problem)
    if isolate:
        from vehicle_workbench.analysis.sdc._isolated import run_isolated

        return run_isolated(
            model,
            time_limit=time_limit,
            memory_limit=memory_limit,
            samples=samples,
            max_boxes=max_boxes,
            lmi=lmi,
            on_progress=on_progress,
            on_result=on_result,
            workers=workers,
            scheduler=scheduler,
        ).report
    with parallel.using(parallel.local(workers, scheduler), close=True):
        return _check(model, time_limit, samples, max_boxes, lmi, on_progress, on_result)


def _check(model, time_limit, samples, max_boxes, lmi, on_progress, on_result) -> SDCReport:
    """The body of :func:`check_sdc`, its arguments checked, under the executor."""
    budget = Budget(time_limit)  # the whole check; each step below takes a share of it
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

    done(identity(model, samples=samples, budget=budget.share(CHECK_IDENTITY, floor=MIN_SECONDS)))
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
                budget=budget.share(CHECK_CONTROLLABILITY, floor=MIN_SECONDS, max_boxes=max_boxes),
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
                budget=budget.share(CHECK_DETECTABILITY, floor=MIN_SECONDS, max_boxes=max_boxes),
                on_progress=progress("detectability"),
            )
        )
        done(
            riccati(
                model,
                samples=samples,
                budget=budget.share(CHECK_RICCATI, floor=MIN_SECONDS) if lmi else budget,
            )
        )
    assert tuple(r.name for r in results) == PROPERTIES
    decided = verdict({r.name: r.status for r in results})
    if lmi:
        from vehicle_workbench.analysis.sdc._lmi import lmi_evidence

        done(lmi_evidence(model, samples=samples, budget=budget))
    return SDCReport(model, tuple(results), decided, budget.elapsed(), time_limit)
