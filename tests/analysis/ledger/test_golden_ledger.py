"""The simulated claims give the same statuses and printed values on every machine.

Every claim whose check simulates is evaluated under the perturbation family
(:mod:`analysis.ledger._family`: finer integration, the other CARE backend, one BLAS
thread) and reported with only the digits all members agree on; so its status and
printed value are the same under another BLAS kernel, which moves a run less than the
family does.  ``golden/simulated.json`` holds them (status and the value as the ledger
prints it, :func:`format_value`), written by running this file as a script::

    .venv/bin/python tests/analysis/ledger/test_golden_ledger.py

A difference on another machine is a reproducibility bug (the family does not cover
what moved), not a golden file to rewrite.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

GOLDEN = Path(__file__).resolve().parent / "golden" / "simulated.json"


def simulated_rows() -> dict[str, dict]:
    """Status and printed value of every perturbed claim under the default interpretation."""
    from vehicle_workbench.analysis.ledger._registry import (
        _PERTURBED,
        CheckContext,
        discover,
        run_claims,
        select,
    )
    from vehicle_workbench.analysis.ledger._report import format_value
    from vehicle_workbench.proofs.options import default_interpretation

    discover()
    claims = [c for c in select(["C3.*", "C4.*"]) if c.id in _PERTURBED]
    rows = run_claims(claims, CheckContext(default_interpretation()))
    return {r.claim.id: {"status": r.status, "value": format_value(r.value)} for r in rows}


def test_every_perturbed_claim_is_in_the_golden_file():
    from vehicle_workbench.analysis.ledger._registry import _PERTURBED, discover

    discover()
    assert _PERTURBED and set(json.loads(GOLDEN.read_text())) == _PERTURBED


@pytest.mark.slow
def test_statuses_and_printed_values_are_the_golden_ones():
    golden = json.loads(GOLDEN.read_text())
    got = simulated_rows()
    wrong = {k: (golden.get(k), v) for k, v in got.items() if golden.get(k) != v}
    assert not wrong, "\n".join(f"{k}: golden {a} != {b}" for k, (a, b) in wrong.items())


if __name__ == "__main__":
    GOLDEN.parent.mkdir(exist_ok=True)
    GOLDEN.write_text(json.dumps(simulated_rows(), indent=1, ensure_ascii=False) + "\n")
    print(f"written {GOLDEN}")
    sys.exit(0)
