"""C4.beta_bound.assumptions: the linear range of the tyres, facts, verdict and detail."""
from __future__ import annotations

import dataclasses
import math

import pytest
import sympy as sp

from vehicle_workbench.analysis.checks import c4_assumptions as c4a
from vehicle_workbench.analysis.yaw import sim_claims
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.proofs.yaw.magic_formula import numeric_tyre_curves


@pytest.fixture(scope="module")
def facts():
    return c4a.assumption_facts(default_interpretation())


@pytest.mark.parametrize("units", ["percent_degree", "ratio_radian"])
def test_linear_limit_is_where_the_force_falls_10_percent_below_its_slope(units):
    alpha = c4a.linear_limit(units)
    curves = numeric_tyre_curves(units)
    slope = float(curves.fy_slope(0))
    ratio = float(curves.fy(sp.Float(alpha, 30)).evalf(20)) / (slope * alpha)
    if alpha < math.pi / 2:
        assert ratio == pytest.approx(1 - c4a.LINEAR_TOLERANCE, abs=1e-9)
        inside = float(curves.fy(sp.Float(alpha / 2, 30)).evalf(20)) / (slope * alpha / 2)
        assert inside > 1 - c4a.LINEAR_TOLERANCE
    else:  # the whole range is linear within the tolerance
        assert ratio >= 1 - c4a.LINEAR_TOLERANCE
    assert c4a.linear_limit("percent_degree") == pytest.approx(0.03314, abs=1e-5)


def test_the_lane_change_leaves_the_small_angle_linear_tyre_range(facts):
    value = facts.value
    assert 0.3 < value["share_of_time_outside"] < 0.5
    assert value["max_abs_slip_angle_rad"] > 5 * value["linear_limit_rad"]
    assert value["max_abs_beta_rad"] == pytest.approx(0.2946, abs=1e-3)
    assert facts.share_beta <= facts.share_outside and facts.share_alpha <= facts.share_outside
    assert facts.share_manoeuvre > facts.share_outside
    assert facts.tan_error == pytest.approx(math.tan(0.1) / 0.1 - 1)
    assert c4a.assumption_status(facts) == "gap"
    detail = c4a.assumption_detail(facts)
    assert "material" in detail and "alpha_lin = 0.03314 rad" in detail


def test_the_verdict_follows_the_share(facts):
    small = dataclasses.replace(facts, share_outside=c4a.MATERIAL_SHARE / 2)
    assert c4a.assumption_status(small) == "reproduced"
    assert "immaterial" in c4a.assumption_detail(small)
    edge = dataclasses.replace(facts, share_outside=c4a.MATERIAL_SHARE)
    assert c4a.assumption_status(edge) == "gap"


def test_time_share_weighs_the_sample_intervals():
    import numpy as np
    t = np.array([0.0, 1.0, 1.0, 2.0, 4.0])   # a repeated stamp weighs nothing
    flags = np.array([False, True, False, False, True])
    assert c4a._share(t, flags) == pytest.approx((0.5 + 1.0) / 4)


def test_beta_within_points_to_the_assumptions_check():
    found = sim_claims.beta_within(default_interpretation())
    assert "C4.beta_bound.assumptions" in found.detail
