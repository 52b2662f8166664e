"""The symbolic 7-DOF model: Magic Formula, slip ratio branches, slip angles, options."""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.proofs.yaw.magic_formula import (
    cornering_stiffness,
    magic_formula,
    numeric_tyre_curves,
    peak_slip,
    slope_identity,
    tyre_coefficients,
    varpi,
)
from vehicle_workbench.proofs.yaw.model import (
    ENVELOPE,
    slip_switch_smoothness,
    wheel_speed,
    yaw_model,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

UNITS = ["percent_degree", "ratio_radian"]


def test_slope_closed_form_is_the_derivative():
    assert slope_identity() == 0


@pytest.mark.parametrize("units", UNITS)
def test_peak_slip_is_where_the_float_slope_changes_sign(units):
    peak = peak_slip(units)
    lo, hi = peak.enclosure
    assert 0 < hi - lo < 1e-12
    slope = sp.lambdify("s", numeric_tyre_curves(units).fx_slope(sp.Symbol("s")), "math")
    h = 1e-6 * max(1.0, lo)
    assert slope(lo - h) > 0 > slope(hi + h)  # the force peaks at lambda*
    assert slope(-lo + h) > 0 > slope(-hi - h)  # and the curve is odd
    # the units only rescale the argument: 100 lambda* (percent) = lambda* (ratio)
    assert peak_slip("percent_degree").value * 100 == pytest.approx(
        peak_slip("ratio_radian").value, rel=1e-12)


def test_peak_slip_satisfies_varpi1_equals_tan_pi_over_2c():
    p = yaw_parameters()
    B, C, D, E = (p[c] for c in tyre_coefficients("x"))
    w1 = varpi(sp.Float(100 * peak_slip().value, 30), B, C, D, E)[0]
    assert float(w1) == pytest.approx(math.tan(math.pi / (2 * float(C))), rel=1e-12)


def test_cornering_stiffness_is_bcd_in_the_argument_units():
    p = yaw_parameters()
    B, C, D, _ = (float(p[c]) for c in tyre_coefficients("y"))
    assert float(cornering_stiffness("ratio_radian")) == pytest.approx(B * C * D, rel=1e-15)
    assert float(cornering_stiffness("percent_degree")) == pytest.approx(
        B * C * D * 180 / math.pi, rel=1e-15)
    # a numeric derivative of the force curve agrees
    fy = sp.lambdify("a", numeric_tyre_curves("percent_degree").fy(sp.Symbol("a")), "math")
    h = 1e-7
    assert (fy(h) - fy(-h)) / (2 * h) == pytest.approx(
        float(cornering_stiffness("percent_degree")), rel=1e-6)


def test_slip_ratio_is_c1_but_not_c2_across_the_switch():
    jumps = slip_switch_smoothness()
    assert jumps["lambda"] == jumps["d/dV"] == jumps["d/domega"] == 0
    assert all(jumps[k] != 0 for k in ("d2/domega2", "d2/dVdomega", "d2/dV2"))
    V, omega = sp.symbols("V omega", positive=True)
    R_w = yaw_symbols()["R_w"]
    assert sp.simplify(jumps["branch_difference"] - (V - R_w * omega) ** 2 / (V * R_w * omega)) == 0


@given(V=st.floats(*ENVELOPE.V), slip=st.floats(-ENVELOPE.slip, ENVELOPE.slip))
def test_wheel_speed_inverts_the_slip_ratio(V, slip):
    model = yaw_model()
    omega = float(wheel_speed(V, slip))
    lam = model.concrete(model.slip[0]).subs({model.V: V, model.omega[0]: omega})
    assert float(lam) == pytest.approx(slip, abs=1e-12)
    if abs(slip) > 1e-12:  # away from the switch, the branch is the sign of the slip
        braking = V >= float(yaw_parameters()[yaw_symbols()["R_w"]]) * omega
        assert braking == (slip > 0)


def test_model_structure_and_mz_forms():
    phys, printed = yaw_model("percent_degree", "physical"), yaw_model("percent_degree", "printed")
    # rear wheels (delta_i = 0) have identical yaw moments under both forms
    assert [sp.simplify(a - b)
            for a, b in zip(phys.yaw_moment[2:], printed.yaw_moment[2:])] == [0, 0]
    # front wheels: the two cross terms l_x f_y sin(delta) and l_y f_x sin(delta) flip sign
    s = yaw_symbols()
    for i in (0, 1):
        diff = sp.expand(phys.yaw_moment[i] - printed.yaw_moment[i])
        expected = sp.expand(-2 * s["l_f"] * phys.fx[i] * sp.sin(phys.delta)
                             + 2 * phys.lx[i] * phys.fy[i] * sp.sin(phys.delta))
        assert sp.simplify(diff - expected) == 0
    # the wheel equation (4.2) and the sign convention f_x > 0 under braking
    J_w, R_w = s["J_w"], s["R_w"]
    assert sp.simplify(phys.rhs[3] - (R_w * phys.fx[0] - phys.u[0]) / J_w) == 0
    fx = numeric_tyre_curves("percent_degree").fx
    assert float(fx(sp.Rational(1, 20))) > 0 > float(fx(-sp.Rational(1, 20)))


def test_parameters_come_from_the_seed_table():
    model = yaw_model()
    concrete = model.concrete(model.rhs[2])
    assert concrete.free_symbols <= set(model.x) | {model.delta}
    with pytest.raises(KeyError):
        yaw_parameters()[sp.Symbol("not_a_parameter")]


def test_magic_formula_is_odd_and_peaks_at_d():
    p = yaw_parameters()
    coeffs = [p[c] for c in tyre_coefficients("x")]
    s = sp.Symbol("s", real=True)
    mf = magic_formula(s, *coeffs)
    assert sp.simplify(mf + mf.subs(s, -s)) == 0
    peak = float(mf.subs(s, 100 * peak_slip().value))
    assert peak == pytest.approx(float(coeffs[2]), rel=1e-12)
    grid = np.linspace(-100, 100, 2001)
    values = np.array([float(mf.subs(s, v)) for v in grid[::50]])
    assert np.abs(values).max() <= float(coeffs[2]) * (1 + 1e-12)
