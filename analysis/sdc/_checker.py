r"""``check_sdc``: run the six properties on a factorisation and decide the verdict.

The verdict (``pass``, ``fail``, ``unknown``), the implications between properties and
the CLI exit codes are :mod:`analysis.sdc._report`'s; the options are one
:class:`~analysis.sdc._request.CheckRequest`, and the runner (this process or a child)
is chosen by :func:`~analysis.sdc._runner.run_check`.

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

from collections.abc import Callable

from vehicle_workbench.analysis.sdc._arguments import check_arguments
from vehicle_workbench.analysis.sdc._model import SDCModel, validated
from vehicle_workbench.analysis.sdc._properties import PropertyResult
from vehicle_workbench.analysis.sdc._report import (
    EXIT_CODES,
    IMPLICATIONS,
    SDCReport,
    respect_implications,
    verdict,
)
from vehicle_workbench.analysis.sdc._request import CheckRequest
from vehicle_workbench.analysis.sdc._runner import run_check

__all__ = [
    "SDCReport",
    "check_sdc",
    "verdict",
    "respect_implications",
    "EXIT_CODES",
    "IMPLICATIONS",
]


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
        Seconds for the whole check: one :class:`~vehicle_workbench.proofs.infra.budget.Budget`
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
        (:func:`~vehicle_workbench.proofs.infra.parallel.local`); ``None``: one per core
        (:func:`os.cpu_count`); 1: in this process.  The report is the same for any
        number (but for the seconds, and how far a search got under ``time_limit``); a
        search with fewer than :data:`~vehicle_workbench.proofs.infra.parallel.MIN_PARALLEL_ITEMS`
        boxes ahead runs in process, and no process is started for a small problem.
    scheduler : str or None
        The address of a Dask scheduler, ``scheme://host:port``: the branch and bound
        sends its batches of boxes to that cluster's workers instead (``workers`` is
        then ignored).  A malformed address, or one where no scheduler with workers
        answers within :data:`~vehicle_workbench.proofs.infra.parallel.CONNECT_SECONDS`, is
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
        not one in 1..10**7 (:class:`~analysis.sdc._request.CheckRequest`); an
        :class:`InvalidArgumentType` (also a :class:`TypeError`) for a wrong type.
    SDCFileError
        For a model that :func:`~analysis.sdc._model.sdc_model` did not build and would
        not accept (built directly from the dataclass, or changed with
        :func:`dataclasses.replace`; :func:`~analysis.sdc._model.validated`).
    RuntimeError
        With ``isolate``, for an unexpected exception in the child (a bug of the
        checker; in process the exception itself propagates).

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
    check_arguments(model, on_progress=on_progress, on_result=on_result)
    request = CheckRequest(
        time_limit=time_limit,
        samples=samples,
        max_boxes=max_boxes,
        lmi=lmi,
        isolate=isolate,
        memory_limit=memory_limit,
        workers=workers,
        scheduler=scheduler,
    )
    model = validated(model)  # a model not from sdc_model is validated as one would be
    run = run_check(model, request, on_progress=on_progress, on_result=on_result)
    if run.internal_error is not None:  # only from a child: in process it has raised
        raise RuntimeError(f"internal error of the checker: {run.internal_error} (please report)")
    return run.report
