"""The ledger's falsification claims: C4.falsify.tracking, C4.falsify.beta_bound and
C3.falsify.slip_tracking."""
import dataclasses

import pytest

from vehicle_workbench.analysis.checks import LEDGER
from vehicle_workbench.analysis.checks import falsify as checks


@pytest.fixture
def small(monkeypatch):
    """The checks' campaigns with a smaller budget (the files' own in make reproduce), in
    this process (the suite's own workers fill the cores; the campaign does not depend on
    its workers)."""
    real = checks.requirement_file
    monkeypatch.setattr(checks, "WORKERS", 1)

    def budget(n):
        def doc(name, chapter=4):
            return dataclasses.replace(real(name, chapter),
                                       search={"budget": n, "seed": 0, "batch": 20})
        monkeypatch.setattr(checks, "requirement_file", doc)
        checks.campaign.cache_clear()
    yield budget
    checks.campaign.cache_clear()


@pytest.mark.xdist_group("falsify")
def test_tracking_is_contradicted_by_a_replayed_single_fault(small):
    small(12)     # CMA-ES's first generation holds the counterexample (its 8th run)
    (row,) = LEDGER.run(LEDGER.select(["C4.falsify.tracking"]), LEDGER.context())
    assert row.status == "contradicted", row.detail
    sc = row.value["scenario"]
    assert len(sc["wheels"]) == 1 and 1.0 <= sc[f"onset_T{sc['wheels'][0]}"] <= 8.0
    assert row.value["worst_robustness"] < -1e-3
    assert "replayed" in row.detail and "under the continuous law" in row.detail


@pytest.mark.xdist_group("falsify")
def test_beta_bound_not_falsified_says_what_was_shown(small):
    small(8)
    (row,) = LEDGER.run(LEDGER.select(["C4.falsify.beta_bound"]), LEDGER.context())
    assert row.status == "reproduced" and str(row.evidence) == "sampled"
    assert row.value["scenario"] is None and row.value["runs"] == 16
    assert row.value["violation_probability_bound"] == pytest.approx(1 - 0.05 ** (1 / 8),
                                                                     rel=1e-3)
    assert 0.25 < row.value["worst_abs_beta"] < 0.3678
    assert "Clopper-Pearson" in row.detail and "not a proof" in row.reason


@pytest.mark.xdist_group("falsify")
def test_slip_tracking_is_contradicted_on_a_low_adhesion_road(small):
    small(12)
    (row,) = LEDGER.run(LEDGER.select(["C3.falsify.slip_tracking"]), LEDGER.context())
    assert row.status == "contradicted", row.detail
    sc = row.value["scenario"]
    assert 0.6 <= sc["road_adhesion"] <= 1.0 and 20 <= sc["initial_speed"] <= 35
    assert row.value["worst_robustness"] < -1e-3 and "Radau" in row.method
