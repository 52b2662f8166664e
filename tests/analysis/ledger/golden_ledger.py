"""Golden statuses and printed values of the simulated claims (tested in
``tests/analysis/braking/test_sim_claims.py``).

Every claim whose check simulates is evaluated under the perturbation family
(:mod:`analysis.ledger.perturbation`: finer integration, the other CARE backend, one BLAS
thread) and reported with only the digits all members agree on; so its status and
printed value are the same under another BLAS kernel, which moves a run less than the
family does.  ``golden/simulated.json`` holds them (status and the value as the ledger
prints it, :func:`format_value`), written by running this file as a script::

    .venv/bin/python tests/analysis/ledger/golden_ledger.py

A difference on another machine is a reproducibility bug (the family does not cover
what moved), not a golden file to rewrite.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

GOLDEN = Path(__file__).resolve().parent / "golden" / "simulated.json"


def perturbed_claims() -> list:
    """The claims whose check simulates (registered ``perturbed=True``), in table order."""
    from vehicle_workbench.analysis.checks import LEDGER

    perturbed = LEDGER.perturbed()
    return [c for c in LEDGER.select(["C3.*", "C4.*"]) if c.id in perturbed]


def printed(rows) -> dict[str, dict]:
    """Status and value as the ledger prints it (:func:`format_value`), by claim id."""
    from vehicle_workbench.analysis.ledger import format_value

    return {r.claim.id: {"status": r.status, "value": format_value(r.value)} for r in rows}


def simulated_rows() -> dict[str, dict]:
    """:func:`printed` of every perturbed claim under the default interpretation."""
    from vehicle_workbench.analysis.checks import LEDGER

    return printed(LEDGER.run(perturbed_claims(), LEDGER.context()))


if __name__ == "__main__":
    GOLDEN.parent.mkdir(exist_ok=True)
    GOLDEN.write_text(json.dumps(simulated_rows(), indent=1, ensure_ascii=False) + "\n")
    print(f"written {GOLDEN}")
    sys.exit(0)
