r"""The report of a check: the verdict rule, the implications between properties, and the
one builder of an :class:`SDCReport`.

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

Every report, whether the pipeline finished in this process or a child process sent
part of it before it was stopped, is made by :func:`build_report`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from vehicle_workbench.analysis.sdc._properties import (
    PROPERTIES,
    REFUTED_BY_UNCONTROLLABLE_MODE,
    PropertyResult,
    not_finished,
)

__all__ = [
    "SDCReport",
    "build_report",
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
    >>> from vehicle_workbench.analysis.sdc._checker import check_sdc
    >>> report = check_sdc(model, samples=4, max_boxes=50)
    >>> report.verdict, report.exit_code, report["controllability"].status
    ('pass', 0, 'proved')
    >>> print(str(report).splitlines()[-1].split(";")[0])
    verdict: pass (identity, stabilizability and detectability proved, riccati sampled)
    >>> report.as_dict()["verdict"], report.to_markdown().startswith("#")
    ('pass', True)
    """

    model: Any  # an SDCModel (a stand-in with the name only when the file did not load)
    properties: tuple[PropertyResult, ...]
    verdict: str
    seconds: float
    time_limit: float | None

    @property
    def exit_code(self) -> int:
        """The CLI exit code of the verdict (:data:`EXIT_CODES`: 0 pass, 1 fail, 3 unknown)."""
        return EXIT_CODES[self.verdict]

    def __getitem__(self, name: str) -> PropertyResult:
        """The property called ``name`` (:data:`~analysis.sdc._result.PROPERTIES`)."""
        for p in self.properties:
            if p.name == name:
                return p
        raise KeyError(name)

    # The renderers live in analysis.sdc._output, which imports this module: imported
    # when called.
    def __str__(self) -> str:
        """The report as ``workbench check-sdc`` prints it (one line per property)."""
        from vehicle_workbench.analysis.sdc._output import text

        return text(self)

    def __repr__(self) -> str:
        statuses = ", ".join(f"{p.name} {p.status}" for p in self.properties)
        return f"SDCReport({self.model.name!r}: {self.verdict}; {statuses})"

    def to_markdown(self) -> str:
        """The report as Markdown, as ``workbench check-sdc --markdown`` writes it."""
        from vehicle_workbench.analysis.sdc._output import markdown

        return markdown(self)

    def to_json(self) -> str:
        """The report as JSON text, as ``workbench check-sdc --json`` writes it."""
        from vehicle_workbench.analysis.sdc._output import json_text

        return json_text(self)

    def as_dict(self) -> dict[str, Any]:
        """The report as the JSON document's object (numbers, strings, lists, dicts)."""
        from vehicle_workbench.analysis.sdc._output import as_json

        return as_json(self)


def build_report(
    model: Any,
    results: Iterable[PropertyResult],
    *,
    lmi: bool,
    seconds: float,
    time_limit: float | None,
    reason: str = "internal error",
    what: str = "not computed",
) -> SDCReport:
    """The report of a check from the properties it finished; the rest are ``unknown``.

    Parameters
    ----------
    model : SDCModel
        The model checked (a stand-in when the file did not finish loading).
    results : iterable of PropertyResult
        The finished properties, in any order.
    lmi : bool
        Whether the ``lmi`` evidence was asked for (it is then the last property).
    seconds : float
        Wall time of the whole check.
    time_limit : float or None
        The limit the check ran under.
    reason, what : str
        The reason and detail of each property that is missing
        (:func:`~analysis.sdc._properties.not_finished`): ``time limit``, ``memory
        limit``, a crash.

    Returns
    -------
    SDCReport
        The properties in report order and the verdict of :func:`verdict` (``lmi``
        never enters it).

    Examples
    --------
    >>> done = [PropertyResult("identity", "refuted", "no", "exact", {"x": 0.0})]
    >>> report = build_report(None, done, lmi=False, seconds=1.0, time_limit=1.0,
    ...                       reason="time limit", what="stopped")
    >>> report.verdict, [p.status for p in report.properties][:2]
    ('fail', ['refuted', 'unknown'])
    """
    names = PROPERTIES + (("lmi",) if lmi else ())
    have = {r.name: r for r in results}
    ordered = tuple(
        have[n] if n in have else not_finished(n, reason, what, "not finished") for n in names
    )
    decided = verdict({r.name: r.status for r in ordered if r.name in PROPERTIES})
    return SDCReport(model, ordered, decided, seconds, time_limit)
