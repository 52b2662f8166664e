"""The ledger's falsification claims: C4.falsify.tracking and C4.falsify.beta_bound."""
import dataclasses

import pytest

from vehicle_workbench.analysis.checks import LEDGER, c4_falsify


@pytest.fixture
def small(monkeypatch):
    """The checks' campaigns with a smaller budget (the files' own in make reproduce)."""
    real = c4_falsify.requirement_file

    def budget(n):
        def doc(name):
            return dataclasses.replace(real(name), search={"budget": n, "seed": 0, "batch": 20})
        monkeypatch.setattr(c4_falsify, "requirement_file", doc)
        c4_falsify.campaign.cache_clear()
    yield budget
    c4_falsify.campaign.cache_clear()


@pytest.mark.xdist_group("c4_falsify")
def test_tracking_is_contradicted_by_a_replayed_single_fault(small):
    small(30)
    (row,) = LEDGER.run(LEDGER.select(["C4.falsify.tracking"]), LEDGER.context())
    assert row.status == "contradicted", row.detail
    sc = row.value["scenario"]
    assert len(sc["wheels"]) == 1 and 1.0 <= sc[f"onset_T{sc['wheels'][0]}"] <= 8.0
    assert row.value["worst_robustness"] < -1e-3
    assert "replayed" in row.detail and "under the continuous law" in row.detail


@pytest.mark.xdist_group("c4_falsify")
def test_beta_bound_not_falsified_says_what_was_shown(small):
    small(20)
    (row,) = LEDGER.run(LEDGER.select(["C4.falsify.beta_bound"]), LEDGER.context())
    assert row.status == "reproduced" and str(row.evidence) == "sampled"
    assert row.value["scenario"] is None and row.value["runs"] == 40
    assert row.value["violation_probability_bound"] == pytest.approx(1 - 0.05 ** (1 / 20),
                                                                     rel=1e-3)
    assert 0.25 < row.value["worst_abs_beta"] < 0.3678
    assert "Clopper-Pearson" in row.detail and "not a proof" in row.reason
