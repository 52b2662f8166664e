"""The claims ledger: the claims table, the check registry and runner, tolerances, reports.
"""
from __future__ import annotations

from vehicle_workbench.analysis.ledger._claims import CLAIMS as CLAIMS
from vehicle_workbench.analysis.ledger._claims import Claim as Claim
from vehicle_workbench.analysis.ledger._registry import STATUSES as STATUSES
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
    "STATUSES",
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
