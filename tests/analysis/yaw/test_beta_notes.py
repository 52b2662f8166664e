"""The closing notes of the beta_bound notebook agree with the ledger's rows."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.checks import LEDGER
from vehicle_workbench.analysis.yaw.beta_notes import beta_notes, render
from vehicle_workbench.proofs.options import default_interpretation

pytestmark = pytest.mark.xdist_group("yaw_runs")


@pytest.fixture(scope="module")
def rows():
    ids = ["C4.beta_coeffs", "C4.beta_bound", "C4.lmi.beta_peak", "C4.beta_bound.assumptions"]
    return {r.claim.id: r for r in LEDGER.run([LEDGER.claims[i] for i in ids], LEDGER.context())}


def test_the_notes_numbers_and_verdicts_are_the_ledgers(rows):
    notes = beta_notes(default_interpretation())
    text = render(notes)
    assert notes.delta_derived == rows["C4.beta_coeffs"].value["delta_coeff_physical"]
    assert notes.bound_printed == rows["C4.beta_bound"].value["max_abs_beta"]
    # the LMI's verdict decides whether the notes call the bound one for every input
    lmi_reproduced = rows["C4.lmi.beta_peak"].status == "reproduced"
    assert notes.lmi_holds == lmi_reproduced
    assert ("not a bound on the side slip of every steering input" in text) \
        == (not lmi_reproduced)
    assert f"{notes.lmi_bound:.4f} rad" in text
    assert f"`C4.beta_bound.assumptions`: {rows['C4.beta_bound.assumptions'].status}" in text \
        or rows["C4.beta_bound.assumptions"].status == "reproduced"
