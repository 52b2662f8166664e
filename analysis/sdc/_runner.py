"""Where a check runs, chosen in one place: :func:`run_check`.

A request with ``isolate`` runs in a child process under a hard deadline and a memory
limit (:func:`~analysis.sdc._isolated.run_isolated`: a file is loaded there too); one
without runs in this process under the cooperative budget only.  Where no child process
can be started (inside a daemon process), the isolated request runs in process as well.
Either way the same :func:`~analysis.sdc._pipeline.pipeline` runs, and the outcome is
one :class:`~analysis.sdc._isolated.CheckRun`: the report, or why there is none.

The checker is imported only on the in-process path: the parent of a child imports
nothing heavy before the child starts (:mod:`analysis.sdc._isolated`).

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.analysis.sdc._model import sdc_model
>>> x, u = sp.symbols("x u", real=True)
>>> model = sdc_model("wrong", [x], [u], f=[-x], B=[[1]], A=[[-2]], domain={x: (-1, 1)})
>>> run = run_check(model, CheckRequest(samples=4, max_boxes=50))
>>> run.exit_code, run.report["identity"].status
(1, 'refuted')
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Callable
from typing import Any

from vehicle_workbench.analysis.sdc._isolated import (
    CheckRun,
    run_isolated,
    time_left,
)
from vehicle_workbench.analysis.sdc._request import CheckRequest

__all__ = ["run_check"]


def run_check(
    source: Any,
    request: CheckRequest,
    *,
    on_progress: Callable[[str, int, float], None] | None = None,
    on_result: Callable[[Any], None] | None = None,
    start: float | None = None,
) -> CheckRun:
    """Load (for a path) and check ``source`` where ``request`` says (module docstring).

    Parameters
    ----------
    source : str, os.PathLike or SDCModel
        A model file, loaded by the runner (inside the child's limits when isolated), or
        a validated model.
    request : CheckRequest
        The options, validated.
    on_progress, on_result : callable or None
        As for :func:`~analysis.sdc._pipeline.pipeline` (called in this process).
    start : float or None
        The :func:`time.monotonic` reading the time limit counts from; ``None``: now.

    Returns
    -------
    CheckRun
        The report, or the bad-input message (exit code 2), or the internal error
        (exit code 4).
    """
    start = time.monotonic() if start is None else start
    if request.isolate:
        run = run_isolated(
            source, request, on_progress=on_progress, on_result=on_result, start=start
        )
        if run is not None:
            return run
        # no child process can be started here: the cooperative budget is all there is
    return _in_process(source, request, on_progress, on_result, start)


def _in_process(source, request: CheckRequest, on_progress, on_result, start) -> CheckRun:
    from vehicle_workbench.analysis.sdc._loader import load_sdc
    from vehicle_workbench.analysis.sdc._pipeline import pipeline
    from vehicle_workbench.proofs.infra.errors import InvalidArgument, SDCFileError

    if isinstance(source, (str, os.PathLike)):
        try:
            source = load_sdc(source)
        except (SDCFileError, InvalidArgument) as exc:
            return CheckRun(None, str(exc), None, None, error=exc)
    report = pipeline(
        source,
        request.in_process().with_time_limit(time_left(request.time_limit, start)),
        on_progress,
        on_result,
    )
    # the report states the limit asked for, not what was left of it after loading
    return CheckRun(dataclasses.replace(report, time_limit=request.time_limit), None, None, None)
