"""Checks, the claims ledger, reports and the ``workbench`` command.

``analysis`` is the top layer: it imports ``proofs`` and ``sim``, never the reverse.
"""
from __future__ import annotations

from analysis.claims_table import CLAIMS as CLAIMS
from analysis.ledger import Finding as Finding
from analysis.ledger import check as check
from analysis.ledger import run_claims as run_claims

__all__ = ["CLAIMS", "Finding", "check", "run_claims"]
