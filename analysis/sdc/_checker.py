r"""``check_sdc``: run the six properties on a factorisation and decide the verdict.

Verdict: ``fail`` if identity, stabilizability, detectability or riccati is refuted;
``pass`` if identity, stabilizability and detectability are proved and riccati is
``sampled``; ``unknown`` otherwise.  Where A(x) or B(x) is not defined on the whole
domain (a pole, ``sqrt``/``log`` of a possibly negative argument;
:mod:`proofs.intervals._definedness`) the pair's four properties are ``unknown`` with
that reason.  A refuted controllability with a proved stabilizability is reported, not
a failure; the equilibrium property is information only.  Exit codes of the CLI: 0 pass, 1 fail,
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

from collections.abc import Callable
from dataclasses import dataclass

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.analysis.sdc._properties import (
    PROPERTIES,
    PropertyResult,
    controllability,
    detectability,
    equilibrium,
    identity,
    riccati,
    stabilizability,
)
from vehicle_workbench.proofs.budget import (
    CHECK_CONTROLLABILITY,
    CHECK_DETECTABILITY,
    CHECK_STABILIZABILITY,
    MIN_SECONDS,
    Budget,
)
from vehicle_workbench.proofs.intervals._definedness import undefined_conditions

__all__ = ["SDCReport", "check_sdc", "verdict", "EXIT_CODES"]

#: CLI exit code per verdict (2 is a bad input file, before any verdict).
EXIT_CODES = {"pass": 0, "fail": 1, "unknown": 3}
_DECISIVE = ("identity", "stabilizability", "detectability", "riccati")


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
    if all(results.get(k) == "proved" for k in ("identity", "stabilizability",
                                                  "detectability")) \
            and results.get("riccati") == "sampled":
        return "pass"
    return "unknown"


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


def check_sdc(model: SDCModel, *, time_limit: float | None = None, samples: int = 64,
              max_boxes: int = 20_000, lmi: bool = False,
              on_progress: Callable[[str, int, float], None] | None = None) -> SDCReport:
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
        Seconds for the whole check (branch and bound and searches share it); a property
        whose budget runs out is ``unknown`` with that reason.  ``None``: no limit (the
        box budget bounds the work).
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

    Returns
    -------
    SDCReport
        The six properties (seven with ``lmi``), the verdict and the time taken.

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
    budget = Budget(time_limit)  # the whole check; each step below takes a share of it

    def progress(name):
        if on_progress is None:
            return None
        return lambda boxes, fraction: on_progress(name, boxes, fraction)
    results = [identity(model, samples=samples), equilibrium(model)]
    undefined = undefined_conditions(list(model.A) + list(model.B), model.states,
                                     model.float_domain())
    if undefined:  # the pair does not exist at some states: nothing about it is proved
        why = ("A(x) or B(x) is not real and finite on the whole domain: "
               + "; ".join(c.describe() for c in undefined[:3]))
        results += [PropertyResult(name, "unknown", why, "arb branch and bound on the "
                                   "definedness conditions") for name in PROPERTIES[2:]]
    else:
        ctrl = controllability(model, budget=budget.share(
            CHECK_CONTROLLABILITY, floor=MIN_SECONDS, max_boxes=max_boxes),
            on_progress=progress("controllability"))
        results.append(ctrl)
        results.append(stabilizability(model, ctrl, budget=budget.share(
            CHECK_STABILIZABILITY, floor=MIN_SECONDS)))
        results.append(detectability(model, budget=budget.share(
            CHECK_DETECTABILITY, floor=MIN_SECONDS, max_boxes=max_boxes),
            on_progress=progress("detectability")))
        results.append(riccati(model, samples=samples))
    assert tuple(r.name for r in results) == PROPERTIES
    decided = verdict({r.name: r.status for r in results})
    if lmi:
        from vehicle_workbench.analysis.sdc._lmi import lmi_evidence

        results.append(lmi_evidence(model, samples=samples))
    return SDCReport(model, tuple(results), decided, budget.elapsed(), time_limit)
