"""Chains of masses with hardening springs: controllability by the zero pattern."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.benchmarks.chain import chain_toml  # noqa: E402
from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._loader import loads_sdc
from vehicle_workbench.analysis.sdc._properties import controllability
from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors
from vehicle_workbench.proofs.infra.budget import Budget


@pytest.mark.parametrize("n", [10, 20, 50])
def test_the_chain_passes_with_controllability_proved_by_its_pattern(n):
    report = check_sdc(loads_sdc(chain_toml(n)), samples=16)
    status = {name: report[name].status for name in
              ("identity", "controllability", "detectability", "riccati")}
    assert status == {"identity": "proved", "controllability": "proved",
                      "detectability": "proved", "riccati": "sampled"}
    assert report.verdict == "pass"
    rank = report["controllability"]
    assert rank.method.startswith("strong structural controllability (colour change)")
    assert rank.extra["path"] == "structural"


def test_the_exact_minor_of_a_long_chain_is_refused_before_it_is_computed():
    model = loads_sdc(chain_toml(10))
    km = KalmanMinors(model.A, model.B, model.states, model.float_domain())
    assert km.minor_cost(tuple(range(10))) is not None
    assert km.minor(tuple(range(10))) is None and km.too_large
    small = loads_sdc(chain_toml(6))
    km = KalmanMinors(small.A, small.B, small.states, small.float_domain())
    assert km.minor_cost(tuple(range(6))) is None


def test_a_gain_with_a_zero_falls_back_from_the_pattern_to_the_minors():
    # an input gain proved positive by arb keeps the pattern; one with a zero in the box
    # leaves it '?', and the exact minors refute at the zero
    text = chain_toml(4).replace('B = [["0"], ["1"], ["0"], ["0"]]',
                                 'B = [["0"], ["2 + p1*p2"], ["0"], ["0"]]')
    rank = controllability(loads_sdc(text), budget=Budget(60.0, max_boxes=2000))
    assert rank.status == "proved"
    text = chain_toml(4).replace('B = [["0"], ["1"], ["0"], ["0"]]',
                                 'B = [["0"], ["p1 - 1/4"], ["0"], ["0"]]')
    rank = controllability(loads_sdc(text), budget=Budget(60.0, max_boxes=2000))
    assert rank.status == "refuted"
    assert "zero pattern" not in rank.detail  # what matters first: where the rank drops
