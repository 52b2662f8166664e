"""The claims ledger: the claims table, the check registry and runner, tolerances, reports.

Each checkable statement of the seed is a :class:`Claim` of :data:`CLAIMS`, keyed by a
stable id.  A check is a function ``check(ctx) -> Finding`` registered with
``@check(id)``; :func:`run_claims` runs the checks of the claims :func:`select` picks and
makes one :class:`Result` row each, whose status (one of :data:`LEDGER_STATUSES`) is
computed by the check, never typed in: ``pending`` where no check exists, ``error``
where it raised.  A printed number is reproduced when the computed value lies within
half a unit of its last printed digit (:func:`half_unit`, :func:`agrees`).

Public surface
--------------
:class:`Claim`, :data:`CLAIMS`, :data:`LEDGER_STATUSES`
    The table and the status words.
:func:`check`, :func:`discover`, :func:`registered`, :class:`Finding`
    Registering checks and what they return.
:func:`select`, :func:`run_claims`, :class:`CheckContext`, :class:`Result`
    Running them.
:func:`half_unit`, :func:`agrees`, :func:`deviation`
    The tolerance of "reproduced".
:func:`table`, :func:`summary`, :func:`format_value`, :func:`to_json`,
:func:`write_json`, :func:`write_markdown`
    The terminal table, the JSON document and ``report.md``.
:class:`LedgerError`
    A bad id or an empty selection (a :class:`ValueError`).

Examples
--------
>>> claims = select(["C4.reldeg"])
>>> claims[0].statement, agrees(0.0, claims[0].printed)
('y = gamma has relative degree 2', True)
>>> summary([Result(claims[0], 0, "reproduced", "symbolic", "", 0.1)])
'1 claims: 1 reproduced'
"""
from __future__ import annotations

from vehicle_workbench.analysis.ledger._claims import CLAIMS as CLAIMS
from vehicle_workbench.analysis.ledger._claims import Claim as Claim
from vehicle_workbench.analysis.ledger._registry import LEDGER_STATUSES as LEDGER_STATUSES
from vehicle_workbench.analysis.ledger._registry import CheckContext as CheckContext
from vehicle_workbench.analysis.ledger._registry import Finding as Finding
from vehicle_workbench.analysis.ledger._registry import LedgerError as LedgerError
from vehicle_workbench.analysis.ledger._registry import Result as Result
from vehicle_workbench.analysis.ledger._registry import check as check
from vehicle_workbench.analysis.ledger._registry import discover as discover
from vehicle_workbench.analysis.ledger._registry import registered as registered
from vehicle_workbench.analysis.ledger._registry import run_claims as run_claims
from vehicle_workbench.analysis.ledger._registry import select as select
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
    "Claim",
    "CLAIMS",
    "LEDGER_STATUSES",
    "Finding",
    "Result",
    "CheckContext",
    "check",
    "registered",
    "discover",
    "select",
    "run_claims",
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
]
