r"""``assert_sdc``: the checker inside a test a user writes, and the replay of a refutation.

A controller repository keeps its factorisations under test like any other code::

    from vehicle_workbench.analysis.sdc import assert_sdc

    def test_arm_factorisation():
        assert_sdc("models/arm.sdc.toml", time_limit=120)

:func:`assert_sdc` runs :func:`~analysis.sdc._checker.check_sdc` (in a child process,
loading included, under a time limit) and raises
:class:`~vehicle_workbench.proofs.infra.errors.SDCAssertionError` (an ``AssertionError``) when a
property the verdict needs is not established, with every refuting state and its
:func:`replay`: the pair re-evaluated at that state with 50-digit arithmetic, so that the
reader sees the failure without trusting the checker's search.

Which properties must hold (the verdict's rule): ``identity``, ``stabilizability`` and
``detectability`` proved, ``riccati`` sampled (it can never be proved).
``controllability`` is needed only where stabilizability is not proved (a refuted
controllability with a proved stabilizability is reported, not a failure), and
``equilibrium`` is information only.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from pathlib import Path

import mpmath
import sympy as sp

from vehicle_workbench.analysis.sdc._model import SDCModel, validated
from vehicle_workbench.analysis.sdc._properties import PROPERTIES, PropertyResult
from vehicle_workbench.analysis.sdc._report import SDCReport
from vehicle_workbench.analysis.sdc._request import CheckRequest, shown_value
from vehicle_workbench.analysis.sdc._runner import run_check
from vehicle_workbench.proofs.controllability import uncontrollable_modes
from vehicle_workbench.proofs.infra.errors import (
    InvalidArgument,
    InvalidArgumentType,
    SDCAssertionError,
    SDCFileError,
)

__all__ = ["assert_sdc", "property_problem", "replay", "DEFAULT_TIME_LIMIT"]

#: Seconds of an ``assert_sdc`` (and of each file under the pytest plugin) when none is
#: given: loading and checking are always bounded.
DEFAULT_TIME_LIMIT = 300.0

#: the best status of each property the verdict needs (None: never required)
REQUIRED = {
    "identity": "proved",
    "equilibrium": None,
    "controllability": "proved",
    "stabilizability": "proved",
    "detectability": "proved",
    "riccati": "sampled",
}
DPS = 50


def _at(expr: sp.Expr, model: SDCModel, state: Mapping[str, str | float]) -> mpmath.mpf:
    point = {s: sp.Float(str(state[s.name]), DPS) for s in model.states}
    return expr.xreplace(point).evalf(DPS)


def replay(model: SDCModel, result: PropertyResult) -> str:
    """What fails at a refuting state, recomputed there at 50 digits.

    ``identity``: the residual :math:`A(x)x + b(x) - f(x)`; the other properties: the
    eigenvalues :math:`\\lambda` of :math:`A(x)`, each with its PBH gap
    (:func:`~proofs.controllability.uncontrollable_modes`; near 0: :math:`\\lambda` is
    uncontrollable there).

    Parameters
    ----------
    model : SDCModel
        The model the result belongs to.
    result : PropertyResult
        A property result; only a ``refuted`` one has a state to replay.

    Returns
    -------
    str
        One line per quantity, or ``""`` when there is nothing to replay.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> m = sdc_model("bad", [x], [u], f=[x], B=[[x]], A=[[2]], domain={x: (-1, 1)})
    >>> r = PropertyResult("identity", "refuted", "residual", "sampled", {"x": 0.5})
    >>> print(replay(m, r))
    at x = 0.5: residual of A x + b - f = [0.5]
    """
    if result.status != "refuted" or not result.counterexample:
        return ""
    # the floats, each replaced by its exact (decimal string) form where there is one
    state: dict[str, str | float] = dict(result.counterexample)
    if result.exact_counterexample:
        state.update(result.exact_counterexample)
    where = ", ".join(f"{k} = {state[k]}" for k in state)
    if result.name == "identity":
        residual = [
            _at(e, model, state) for e in (model.A * sp.Matrix(model.states) + model.b - model.f)
        ]
        return (
            f"at {where}: residual of A x + b - f = ["
            + ", ".join(mpmath.nstr(mpmath.mpf(str(r)), 12) for r in residual)
            + "]"
        )
    with mpmath.workdps(DPS):
        A = mpmath.matrix(
            [[mpmath.mpf(str(_at(e, model, state))) for e in row] for row in model.A.tolist()]
        )
        B = mpmath.matrix(
            [[mpmath.mpf(str(_at(e, model, state))) for e in row] for row in model.B.tolist()]
        )
        lines = [mode.describe() for mode in uncontrollable_modes(A, B, dps=DPS)]
    return f"at {where} (50 digits): " + "; ".join(lines)


def property_problem(report: SDCReport, name: str) -> str | None:
    """Why property ``name`` of ``report`` falls short of what the verdict needs, or None.

    Parameters
    ----------
    report : SDCReport
        A finished check.
    name : str
        One of the six properties.

    Returns
    -------
    str or None
        The status and the detail (with the replay of a refutation), or ``None`` when
        the property is as good as the verdict needs it to be.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> m = sdc_model("ok", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
    >>> from vehicle_workbench.analysis.sdc._checker import check_sdc
    >>> property_problem(check_sdc(m, samples=4, max_boxes=50), "riccati") is None
    True
    """
    result = report[name]
    need = REQUIRED[name]
    if need is None or result.status == need:
        return None
    if name == "controllability" and report["stabilizability"].status == "proved":
        return None  # not needed: stabilizability is proved on the whole domain
    # what matters first (the -ra summary shows this line): the status and why
    text = f"{name}: {result.status}: {result.detail} (method: {result.method})"
    again = replay(report.model, result)
    if again:
        text += f"\n  replay {again}"
    if result.counterexample:
        text += "\n  counterexample: " + ", ".join(
            f"{k} = {v!r}" for k, v in result.counterexample.items()
        )
    return text


def assert_sdc(
    model_or_path: SDCModel | str | os.PathLike,
    *,
    properties: Iterable[str] | None = None,
    time_limit: float | None = DEFAULT_TIME_LIMIT,
    samples: int = 64,
    max_boxes: int = 20_000,
) -> SDCReport:
    """Check a factorisation and raise with the counterexamples unless it passes.

    The file is loaded, and the model checked, in a child process
    (:func:`~analysis.sdc._runner.run_check`, isolated): loading counts against
    ``time_limit``, and neither a file that would take forever to load nor a check that
    overruns can hold the test up past it.

    Parameters
    ----------
    model_or_path : SDCModel or str or os.PathLike
        A model from :func:`~analysis.sdc._model.sdc_model`, or a ``.toml`` file.
    properties : iterable of str, optional
        The properties that must hold (default: all that the verdict needs), among
        :data:`~analysis.sdc._properties.PROPERTIES`.
    time_limit : float or None
        Seconds for the whole check, loading included (the child is killed at the
        limit); default :data:`DEFAULT_TIME_LIMIT`; ``None`` for no limit.
    samples : int
        Sobol states of the Riccati property.
    max_boxes : int
        Box budget of each branch and bound.

    Returns
    -------
    SDCReport
        The report, when every requested property is established.

    Raises
    ------
    SDCAssertionError
        Listing each property that is not, with its detail, counterexample and replay.
    SDCFileError
        For a file that cannot be loaded (its message names the field).
    InvalidArgument
        For an argument the check cannot run with (``properties`` naming no property,
        a non-positive ``time_limit``, ...), before any work; an
        :class:`~vehicle_workbench.proofs.infra.errors.InvalidArgumentType` (also a
        :class:`TypeError`) for a wrong type.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> m = sdc_model("ok", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
    >>> assert_sdc(m, samples=4, max_boxes=50).verdict
    'pass'
    >>> bad = sdc_model("typo", [x], [u], f=[-x], B=[[1]], A=[[-2]], domain={x: (-1, 1)})
    >>> assert_sdc(bad, properties=["identity"], samples=4, max_boxes=50)
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCAssertionError: typo: identity: refuted: ...
    """
    __tracebackhide__ = True  # a failing test shows the properties, not this function
    names = _property_names(properties)
    source: Path | SDCModel
    if isinstance(model_or_path, (str, os.PathLike)) and not isinstance(model_or_path, bytes):
        source = Path(model_or_path)
    elif isinstance(model_or_path, SDCModel):
        source = model_or_path
    else:
        raise InvalidArgumentType(
            "model_or_path",
            "expected an SDCModel or the path of a "
            f"model file, got {type(model_or_path).__name__} "
            f"{shown_value(model_or_path)}",
        )
    request = CheckRequest(
        time_limit=time_limit, samples=samples, max_boxes=max_boxes, isolate=True
    )
    if isinstance(source, SDCModel):
        source = validated(source)
    outcome = run_check(source, request)
    if outcome.bad_input is not None:
        raise (
            outcome.error if outcome.error is not None else SDCFileError("file", outcome.bad_input)
        )
    if outcome.internal_error is not None:
        raise RuntimeError(
            f"internal error of the checker: {outcome.internal_error} (please report)"
        )
    report = outcome.report
    problems = [p for p in (property_problem(report, n) for n in names) if p]
    if problems:
        raise SDCAssertionError(f"{report.model.name}: " + "\n".join(problems))
    return report


def _property_names(properties) -> list[str]:
    """The property names of ``assert_sdc``'s argument, checked (None: all)."""
    if properties is None:
        return list(PROPERTIES)
    if isinstance(properties, str) or not isinstance(properties, Iterable):
        raise InvalidArgumentType(
            "properties",
            f"expected a list of property names among "
            f"{', '.join(PROPERTIES)}, got "
            f"{type(properties).__name__} {shown_value(properties)}",
        )
    names = list(properties)
    unknown = [n for n in names if not isinstance(n, str) or n not in PROPERTIES]
    if unknown or not names:
        raise InvalidArgument(
            "properties",
            (f"{shown_value(unknown[0])} is not a property" if unknown else "no property named")
            + f" (the properties: {', '.join(PROPERTIES)})",
        )
    return names
