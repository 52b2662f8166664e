"""The side-slip slice: (4.26), its closed form, the certified maximum (C4.beta_*)."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.analysis.checks import c4_beta
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.proofs.yaw.beta_bound import (
    beta_bound,
    beta_coefficients,
    beta_equation_physical,
    gamma_ss_at,
    lt_ratio_max,
    steering_response,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_symbols
from vehicle_workbench.sim.yaw.side_slip import beta_closed_form, simulate_side_slip

WHICH = ["printed", "physical"]


@pytest.fixture(scope="module", params=WHICH)
def run(request):
    return request.param, simulate_side_slip(request.param, t_eval=np.linspace(0, 10, 20001))


def test_physical_coefficients_match_the_textbook_single_track():
    s = yaw_symbols()
    m, Cf, Cr, lf, lr = (s[k] for k in ("m", "C_f", "C_r", "l_f", "l_r"))
    V = sp.Symbol("V", real=True)
    expected = (-2 * (Cf + Cr) / (m * V), 2 * (lr * Cr - lf * Cf) / (m * V**2) - 1,
                2 * Cf / (m * V))
    assert all(sp.simplify(a - b) == 0 for a, b in zip(beta_equation_physical(), expected))
    c = beta_coefficients("physical")
    assert c.a_beta == sp.Rational(-2 * 2 * 8741, 1300 * 30)
    assert c.a_delta == c.a_beta / -2  # the printed 0.90 is the beta coefficient twice over


@pytest.mark.parametrize("which", WHICH)
def test_closed_form_is_proved_by_substitution(which):
    assert steering_response(which).residuals == (0, 0, 0, 0)


@given(times=st.lists(st.floats(0, 10), min_size=1, max_size=20))
def test_closed_form_agrees_with_the_ode(run, times):
    which, sol = run
    times = np.array(times)
    numeric = np.interp(times, sol.t, sol.beta)
    # linear interpolation on a 0.5 ms grid: error <= h^2/8 max|beta''| ~ 1e-7
    assert np.allclose(beta_closed_form(which)(times), numeric, atol=2e-7, rtol=0)


@pytest.mark.parametrize("which", WHICH)
def test_arb_enclosure_contains_the_float_maximum(which):
    bound = beta_bound(which)
    lo, hi = bound.enclosure
    assert hi - lo < 1e-11
    dense = np.linspace(0, 10, 400_001)
    sampled = np.abs(beta_closed_form(which)(dense)).max()
    assert sampled <= hi  # no sample beats the certified upper bound
    assert sampled >= lo - 1e-9  # and the grid nearly reaches it
    t_star = np.mean(bound.t_peak)
    assert abs(abs(beta_closed_form(which)(np.array([t_star]))[0]) - bound.value) < 1e-10
    assert bound.tail_bound < lo


def test_printed_and_physical_readings_differ():
    assert beta_bound("printed").value == pytest.approx(0.367821, abs=1e-6)
    assert beta_bound("physical").value == pytest.approx(0.383525, abs=1e-6)


def test_gamma_ss_and_lt_ratio():
    assert gamma_ss_at(30) == 12  # V / (lf + lr) for a neutral-steer car
    lo, hi = lt_ratio_max()
    assert 0.0159 < lo <= hi < 0.0160  # the filter lags 0.8 * 12 * 0.05 / 30 = 0.016


def _finding(name, **opts):
    interp = default_interpretation()
    for k, v in opts.items():
        interp = interp.with_setting(f"yaw.{k}={v}")
    return getattr(c4_beta, name)(CheckContext(interp))


def test_ledger_statuses_follow_the_computation():
    assert _finding("beta_bound_claim").status == "reproduced"
    physical = _finding("beta_bound_claim", beta_coeffs="physical")
    assert physical.status == "differs"
    assert physical.value["max_abs_beta"] == pytest.approx(0.38352, abs=1e-5)
    coeffs = _finding("beta_coeffs")
    assert coeffs.status == "differs"
    assert coeffs.value["delta_coeff_physical"] == pytest.approx(0.4483, abs=1e-4)
    assert _finding("lt_ratio").status == "reproduced"
    assert _finding("gamma_ss").status == "reproduced"


def test_report_figure_is_written(tmp_path):
    found = c4_beta.beta_bound_claim(CheckContext(default_interpretation(), tmp_path))
    path, caption = found.figures[0]
    assert caption and (tmp_path / path).stat().st_size > 10_000
