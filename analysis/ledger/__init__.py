"""The claims ledger engine: claims, the check registry and runner, tolerances, reports.

The engine knows no project.  A project hands it one :class:`Ledger`: its claims table
(each checkable statement a :class:`Claim`, keyed by a stable id), the package whose
modules hold its checks, its option table, and what its report says about chapters and
notebooks.  A check is a function ``check(ctx) -> Finding`` registered with
``@ledger.check(id)``; :meth:`Ledger.run` runs the checks of the claims
:meth:`Ledger.select` picks and makes one :class:`Result` row each, whose status (one of
:data:`LEDGER_STATUSES`) is computed by the check, never typed in: ``pending`` where no
check exists, ``error`` where it raised.  A printed number is reproduced when the
computed value lies within half a unit of its last printed digit (:func:`half_unit`,
:func:`agrees`).  The thesis's ledger is :data:`analysis.checks.LEDGER`.

Public surface
--------------
:class:`Ledger`, :class:`Claim`, :data:`LEDGER_STATUSES`
    A project's ledger, its claims and the status words.
:class:`Finding`, :class:`Status`, :class:`Evidence`, :data:`EVIDENCE`
    What a check returns: its status, the evidence class it declares, the reason of
    its status as a value, and the detail for people.
:class:`CheckContext`, :class:`Result`
    What a check gets, and a row of the run.
:func:`half_unit`, :func:`agrees`, :func:`deviation`
    The tolerance of "reproduced".
:func:`table`, :func:`summary`, :func:`format_value`, :func:`to_json`,
:func:`write_json`, :func:`write_markdown`
    The terminal table, the JSON document and ``report.md``.
:func:`option_matrix`, :func:`alternatives`, :class:`OptionMatrix`
    The claims re-run under one option switched at a time.
:class:`LedgerError`
    A bad id or an empty selection (a :class:`ValueError`).

Examples
--------
>>> claim = Claim("X.zero", 1, "eq. (1)", "the residual is zero", "0")
>>> demo = Ledger("a demo", {claim.id: claim}, "no.such.package", {})
>>> @demo.check("X.zero")
... def zero(ctx):
...     return Finding(0.0, "reproduced", "exact", "0 = 0", evidence="proved",
...                    reason="The residual is exactly 0.")
>>> rows = demo.run(demo.select(["X.*"]), demo.context())
>>> rows[0].status, agrees(rows[0].value, claim.printed), summary(rows)
('reproduced', True, '1 claims: 1 reproduced')
"""

from __future__ import annotations

from vehicle_workbench.analysis.ledger._claims import Claim as Claim
from vehicle_workbench.analysis.ledger._matrix import OptionMatrix as OptionMatrix
from vehicle_workbench.analysis.ledger._matrix import alternatives as alternatives
from vehicle_workbench.analysis.ledger._matrix import option_matrix as option_matrix
from vehicle_workbench.analysis.ledger._registry import EVIDENCE as EVIDENCE
from vehicle_workbench.analysis.ledger._registry import LEDGER_STATUSES as LEDGER_STATUSES
from vehicle_workbench.analysis.ledger._registry import CheckContext as CheckContext
from vehicle_workbench.analysis.ledger._registry import Evidence as Evidence
from vehicle_workbench.analysis.ledger._registry import Finding as Finding
from vehicle_workbench.analysis.ledger._registry import Ledger as Ledger
from vehicle_workbench.analysis.ledger._registry import LedgerError as LedgerError
from vehicle_workbench.analysis.ledger._registry import Result as Result
from vehicle_workbench.analysis.ledger._registry import Status as Status
from vehicle_workbench.analysis.ledger._report import format_value as format_value
from vehicle_workbench.analysis.ledger._report import summary as summary
from vehicle_workbench.analysis.ledger._report import table as table
from vehicle_workbench.analysis.ledger._report import to_json as to_json
from vehicle_workbench.analysis.ledger._report import write_json as write_json
from vehicle_workbench.analysis.ledger._report import write_markdown as write_markdown
from vehicle_workbench.analysis.ledger._tolerance import agrees as agrees
from vehicle_workbench.analysis.ledger._tolerance import deviation as deviation
from vehicle_workbench.analysis.ledger._tolerance import half_unit as half_unit

__all__ = [
    "Ledger",
    "Claim",
    "LEDGER_STATUSES",
    "EVIDENCE",
    "Status",
    "Evidence",
    "Finding",
    "Result",
    "CheckContext",
    "LedgerError",
    "half_unit",
    "agrees",
    "deviation",
    "format_value",
    "table",
    "summary",
    "to_json",
    "write_json",
    "write_markdown",
    "OptionMatrix",
    "option_matrix",
    "alternatives",
]
