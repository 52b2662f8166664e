"""The claim × option matrix: which statuses change under which interpretation option.

:func:`option_matrix` re-runs claims under every alternative value of the options of
their chapter's section (the ledger's ``section_chapter``: for the thesis ``braking``
options for the chapter-3 claims, ``yaw`` options for the chapter-4 claims), one option
switched at a time away from the run's interpretation, and records each status.
``workbench verify --option-matrix`` calls it after the ledger run and writes the matrix
into ``report.md``.

Which claims are re-run (the cost rule): a claim whose check took at most
``max_seconds`` (5 s by default) in the run being reported.  The slow ones (long
simulations with convergence studies, large symbolic determinants) are left out and
listed as such.  Claims that read a simulation cached by an earlier claim count with
their own (short) time, so under an alternative the first of them pays for the whole
fresh simulation; so that no option value takes minutes, each has a time budget
(``budget``, 60 s by default): the claims are re-run in ledger order and, once the
budget is spent, the rest of that option value's claims are left out (shown as not
re-run).  ``pending`` claims (no check) and ``error`` claims are not re-run.  With
the defaults the whole ledger's matrix takes a few minutes (the braking option values
under a minute each, the yaw ones seconds), which is why it is off by default.

Alternative values: every other choice of a choice option; for a numeric option the
values of the ledger's ``numeric_alternatives`` (the option's default where the run
already uses that value).  A numeric option without an entry there is not varied.

Examples
--------
>>> from vehicle_workbench.analysis.ledger import Ledger
>>> from vehicle_workbench.proofs.infra.interpretation import Option
>>> table = {"loop": {"form": Option("a", ("a", "b"), None, "a or b", "the form"),
...                   "gain": Option(1.0, None, float, "a number", "the gain")}}
>>> demo = Ledger("a demo", {}, "no.such.package", table, section_chapter={"loop": 1},
...               numeric_alternatives={"loop.gain": (2.0,)})
>>> alternatives(demo, demo.default_interpretation())
['loop.form=b', 'loop.gain=2']
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from vehicle_workbench.analysis.ledger._claims import Claim
from vehicle_workbench.analysis.ledger._registry import CheckContext, Ledger, Result
from vehicle_workbench.proofs.infra.interpretation import Interpretation

__all__ = ["DEFAULT_MAX_SECONDS", "DEFAULT_BUDGET", "OptionMatrix", "alternatives", "option_matrix"]

#: Claims whose check took longer than this (seconds) in the reported run are not re-run.
DEFAULT_MAX_SECONDS = 5.0

#: Seconds one option value may spend re-running claims before its remaining ones are cut.
DEFAULT_BUDGET = 60.0


@dataclass
class OptionMatrix:
    """The statuses of claims re-run with one option switched at a time.

    Attributes
    ----------
    settings : dict of int to list of str
        Chapter -> the ``section.option=value`` settings its claims were re-run under.
    baseline : dict of str to str
        Claim id -> its status in the reported run.
    statuses : dict of str to dict of str to str
        Claim id -> setting -> status under that setting (only re-run claims).
    skipped : dict of str to str
        Claim id -> why it was not re-run.
    seconds : dict of str to float
        Setting -> time spent re-running under it.
    max_seconds : float
        The cost rule's limit.
    cut : dict of str to list of str
        Setting -> the claims left out under it once its time budget was spent.
    budget : float
        The time budget of one setting, in seconds.

    Examples
    --------
    >>> m = OptionMatrix({4: ["yaw.rho=2"]}, {"C4.x": "gap"}, {"C4.x": {"yaw.rho=2": "gap"}})
    >>> m.changes()
    []
    """

    settings: dict[int, list[str]]
    baseline: dict[str, str]
    statuses: dict[str, dict[str, str]]
    skipped: dict[str, str] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)
    max_seconds: float = DEFAULT_MAX_SECONDS
    cut: dict[str, list[str]] = field(default_factory=dict)
    budget: float = DEFAULT_BUDGET

    def changes(self) -> list[tuple[str, str, str, str]]:
        """``(claim id, setting, status as run, status under the setting)`` where they differ.

        Returns
        -------
        list of tuple of str
            In claim order, then setting order.
        """
        return [
            (cid, setting, self.baseline[cid], status)
            for cid, row in self.statuses.items()
            for setting, status in row.items()
            if status != self.baseline[cid]
        ]


def alternatives(ledger: Ledger, interpretation: Interpretation) -> list[str]:
    """Every one-option-away setting of ``interpretation``, as ``section.option=value``.

    Parameters
    ----------
    ledger : Ledger
        The ledger (its ``numeric_alternatives``).
    interpretation : Interpretation
        The interpretation of the reported run.

    Returns
    -------
    list of str
        In the order of the option table; numeric options without an entry in the
        ledger's ``numeric_alternatives`` are left out.

    Examples
    --------
    >>> from vehicle_workbench.analysis.ledger import Ledger
    >>> from vehicle_workbench.proofs.infra.interpretation import Option
    >>> table = {"loop": {"gain": Option(1.0, None, float, "a number", "the gain")}}
    >>> demo = Ledger("a demo", {}, "no.such.package", table,
    ...               numeric_alternatives={"loop.gain": (1.0, 2.0)})
    >>> alternatives(demo, demo.default_interpretation().with_setting("loop.gain=2"))
    ['loop.gain=1']
    """
    out = []
    for section, options in interpretation.table.items():
        for name, opt in options.items():
            current = interpretation[section][name]
            key = f"{section}.{name}"
            if opt.choices is not None:
                values = [c for c in opt.choices if c != current]
            else:
                values = [
                    v if v != current else opt.default
                    for v in ledger.numeric_alternatives.get(key, ())
                ]
                values = [v for v in values if v != current]
            values = list(dict.fromkeys(values))  # the default may stand in twice
            out += [f"{key}={v:g}" if isinstance(v, float) else f"{key}={v}" for v in values]
    return out


def option_matrix(
    ledger: Ledger,
    results: Iterable[Result],
    interpretation: Interpretation,
    max_seconds: float = DEFAULT_MAX_SECONDS,
    run: Callable[[list[Claim], Interpretation], list[Result]] | None = None,
    on_setting: Callable[[str, float], None] | None = None,
    budget: float = DEFAULT_BUDGET,
) -> OptionMatrix:
    """Re-run the quick claims of ``results`` under each alternative option value.

    Parameters
    ----------
    ledger : Ledger
        The ledger whose claims are re-run (its ``section_chapter`` and checks).
    results : iterable of Result
        The reported run (its statuses are the baseline, its seconds the cost rule's).
    interpretation : Interpretation
        The interpretation of that run; one option at a time is switched away from it.
    max_seconds : float
        Claims whose check took longer in ``results`` are not re-run.
    run : callable or None
        ``run(claims, interpretation) -> list of Result``; ``None`` runs the checks
        (without a report directory, so no figures are written).
    on_setting : callable or None
        Called with each setting and the seconds it took, as it finishes.
    budget : float
        Seconds one setting may spend; its claims still to run after that are cut.

    Returns
    -------
    OptionMatrix
        The statuses, the skipped and cut claims, the time per setting.

    Examples
    --------
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> from vehicle_workbench.proofs.infra.interpretation import Option
    >>> claim = Claim("C4.demo", 4, "§0", "a statement")
    >>> table = {"yaw": {"rho": Option(7.0, None, float, "a number", "the gain")}}
    >>> demo = Ledger("a demo", {claim.id: claim}, "no.such.package", table,
    ...               section_chapter={"yaw": 4}, numeric_alternatives={"yaw.rho": (2.0,)})
    >>> def fake(claims, interp):
    ...     status = "differs" if interp["yaw"]["rho"] == 2 else "reproduced"
    ...     return [Result(c, 1, status, "", "", 0.0) for c in claims]
    >>> m = option_matrix(demo, [Result(claim, 1, "reproduced", "", "", 0.1)],
    ...                   demo.default_interpretation(), run=fake)
    >>> m.changes()
    [('C4.demo', 'yaw.rho=2', 'reproduced', 'differs')]
    """
    results = list(results)
    if run is None:

        def run(claims: list[Claim], interpretation: Interpretation) -> list[Result]:
            return ledger.run(claims, CheckContext(interpretation))

    matrix = OptionMatrix(
        {}, {r.claim.id: r.status for r in results}, {}, max_seconds=max_seconds, budget=budget
    )
    chosen: dict[int, list[Claim]] = {}
    for r in results:
        if r.status in ("pending", "error"):
            matrix.skipped[r.claim.id] = (
                "no check to re-run" if r.status == "pending" else "its check raised in this run"
            )
        elif r.seconds > max_seconds:
            matrix.skipped[r.claim.id] = f"took {r.seconds:.1f} s > {max_seconds:g} s"
        else:
            chosen.setdefault(r.claim.chapter, []).append(r.claim)
    section_chapter = ledger.section_chapter
    for setting in alternatives(ledger, interpretation):
        section = setting.split(".", 1)[0]
        claims = chosen.get(section_chapter.get(section, -1), [])
        if not claims:
            continue
        matrix.settings.setdefault(section_chapter[section], []).append(setting)
        alternative = interpretation.with_setting(setting)
        start = time.perf_counter()
        for claim in claims:
            if time.perf_counter() - start > budget:
                matrix.cut.setdefault(setting, []).append(claim.id)
                continue
            for row in run([claim], alternative):
                matrix.statuses.setdefault(row.claim.id, {})[setting] = row.status
        matrix.seconds[setting] = time.perf_counter() - start
        if on_setting is not None:
            on_setting(setting, matrix.seconds[setting])
    order = [r.claim.id for r in results]
    matrix.statuses = {cid: matrix.statuses[cid] for cid in order if cid in matrix.statuses}
    return matrix
