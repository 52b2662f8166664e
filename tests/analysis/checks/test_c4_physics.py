"""C4.scenario.adhesion: facts, verdict and detail text, separately."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import sympy as sp

from vehicle_workbench.analysis.checks import c4_physics
from vehicle_workbench.proofs.yaw.beta_bound import steering_response, time_speed_symbols
from vehicle_workbench.proofs.yaw.magic_formula import numeric_tyre_curves


@pytest.fixture(scope="module")
def facts():
    return c4_physics.adhesion_facts()


def test_demand_is_enclosed_near_the_steady_state_18(facts):
    assert facts.steady_demand == 18 and facts.gamma_ss == 12
    assert facts.demand_lo <= 17.99997779335 <= facts.demand_hi
    assert facts.demand_hi - facts.demand_lo < 1e-9
    assert facts.demand_hi < 18
    # the same maximum by the route of C4.lt_ratio
    assert facts.ratio_demand_hi == pytest.approx(facts.demand_hi, abs=1e-9)
    assert facts.demand_sign == 1 and facts.demand_time[0] <= 2.000997 <= facts.demand_time[1]


def test_demand_replays_on_the_closed_form(facts):
    t = time_speed_symbols()[0]
    gamma_d = sp.lambdify(t, steering_response("printed", 30).gamma_d_on, "numpy")
    grid = np.linspace(1, 5, 40001)
    sampled = np.max(np.abs(30 * gamma_d(grid)))
    assert facts.demand_lo - 1e-6 <= sampled <= facts.demand_hi


def test_adhesion_limit_is_the_lateral_peak_times_g(facts):
    assert facts.peak_identity == sp.Rational("3152.9") == facts.d_y
    assert facts.varpi1_slope.is_positive
    assert facts.mu_peak == sp.Rational("3152.9") / 3188
    assert float(facts.adhesion_limit) == pytest.approx(9.70199153, abs=1e-8)
    assert float(facts.force_limit) == pytest.approx(4 * 3152.9 / 1300)
    assert round(float(facts.load_check)) == facts.f_z == 3188
    # the enclosed peak slip angle is where the seed's lateral curve is largest
    lo, hi = facts.peak_angle
    assert hi - lo < 1e-12 and lo == pytest.approx(math.radians(11.2075), abs=1e-5)
    fy = sp.lambdify(sp.Symbol("a"), numeric_tyre_curves("percent_degree").fy(sp.Symbol("a")))
    angles = np.linspace(0.0, 0.5, 50001)
    assert abs(angles[np.argmax([fy(a) for a in angles])] - lo) < 2e-5
    assert fy((lo + hi) / 2) == pytest.approx(3152.9, abs=1e-6)


def test_value_and_status_gap(facts):
    value = facts.value
    assert value["max_lateral_accel_demand"] == pytest.approx(17.99997779, abs=1e-7)
    assert value["adhesion_limit"] == pytest.approx(9.702, abs=1e-3)
    assert facts.exceeds and not facts.within
    assert c4_physics.adhesion_status(facts) == "gap"
    assert facts.time_above == pytest.approx(2.5504, abs=1e-3)


def test_detail_says_what_it_means(facts):
    text = c4_physics.adhesion_detail(facts)
    assert "[17.9999777933, 17.9999777934] m/s^2 (certified" in text
    assert "mu_peak g = 9.702 m/s^2" in text and "1.86 times the limit" in text
    assert "side-slipping" in text and "2.55 s of the 4 s" in text


def test_the_verdict_follows_the_facts_not_the_text(facts):
    gentle = dataclasses.replace(facts, demand_lo=5.0, demand_hi=5.1)
    assert c4_physics.adhesion_status(gentle) == "reproduced"
    borderline = dataclasses.replace(facts, demand_lo=9.6, demand_hi=9.8)
    assert c4_physics.adhesion_status(borderline) == "not-checkable"


def test_ledger_row():
    from vehicle_workbench.analysis.checks import LEDGER

    (row,) = LEDGER.run(LEDGER.select(["C4.scenario.adhesion"]), LEDGER.context())
    assert row.status == "gap"
    assert row.value["adhesion_limit"] < row.value["max_lateral_accel_demand"]
