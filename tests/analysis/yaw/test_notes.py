"""The closing notes of the yaw_sim notebook agree with the ledger's rows."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.checks import LEDGER
from vehicle_workbench.analysis.yaw import sim_claims
from vehicle_workbench.analysis.yaw.notes import render, yaw_notes
from vehicle_workbench.proofs.options import default_interpretation

pytestmark = pytest.mark.xdist_group("yaw_runs")  # the runs are cached per process


@pytest.fixture(scope="module")
def notes():
    return yaw_notes(default_interpretation())


def test_the_tracking_note_names_exactly_the_cases_the_ledger_finds_not_tracking(notes):
    found = sim_claims.multi_fault(default_interpretation(), brief=True)
    lost = {c.case for c in notes.cases if not c.tracks}
    named_in_reason = {c for c in found.value if f"{c} max|e|" in found.reason}
    assert lost == (named_in_reason if found.status != "reproduced" else set())
    assert {c.case: c.e_rsmc for c in notes.cases} == found.value
    text = render(notes)
    for case in lost:
        assert f"in {case} its error after the last fault" in text
    assert (f"in all {len(notes.cases)} multi-fault cases" in text) == (not lost)


def test_the_numbers_of_the_notes_are_the_ledgers(notes):
    ctx = LEDGER.context()
    adhesion = LEDGER.registered()["C4.scenario.adhesion"](ctx).value
    ratio = adhesion["max_lateral_accel_demand"] / adhesion["adhesion_limit"]
    assert notes.adhesion_ratio == pytest.approx(ratio, rel=1e-9)
    assert f"{ratio:.2f} times the adhesion limit" in render(notes)
    alarm = sim_claims.detect(default_interpretation(), brief=True).value
    assert notes.alarm_delay_ms == pytest.approx(1e3 * (alarm - 2.5), abs=1e-9)


def test_each_case_is_reported_as_its_facts_say(notes):
    text = render(notes)
    for c in notes.cases:
        lost = f"in {c.case} its error after the last fault, {c.e_rsmc:.4f} rad/s" in text
        assert lost == (not c.tracks)
        if not c.tracks and c.e_rsmc > c.limit:
            assert f"{c.e_rsmc:.4f} rad/s, exceeds the tracking limit {c.limit:.4f}" in text
