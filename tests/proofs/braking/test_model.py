"""Chapter-3 model: parameters, the friction slopes, the SDC identity (3.4)."""
from __future__ import annotations

import flint
import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.proofs.braking.controllability import chapter3_symbolic
from vehicle_workbench.proofs.braking.friction import (
    NUMPY_FUNCTIONS,
    exp_moment,
    lambda_peak_v,
    mu,
    slope_identity_residual,
    v_critical,
    zero_test,
)
from vehicle_workbench.proofs.braking.model import braking_model, sdc_identity
from vehicle_workbench.proofs.braking.parameters import (
    braking_parameters,
    braking_symbols,
    substitute,
)
from vehicle_workbench.proofs.intervals._enclosure import ArbFunction, interval

OPTIONS = [(f, s) for f in ("lambda_v", "v") for s in ("chord", "secant")]
x = sp.Symbol("x", real=True)


def _phi(n, value):
    """phi_n by quadrature (an independent oracle), 40 digits."""
    with mpmath.workdps(40):
        return mpmath.quad(lambda s: s**n * mpmath.exp(value * s), [0, 1])


def _inside(ball, exact, slack=1e-14):
    """``exact`` (a 40-digit mpf) lies in ``ball`` up to float rounding of the bounds."""
    v = float(exact)
    assert float(ball.lower()) - slack * abs(v) <= v <= float(ball.upper()) + slack * abs(v)


@given(st.integers(0, 3), st.floats(-30, 30))
def test_exp_moment_arb_and_numpy_agree_with_quadrature(n, value):
    exact = _phi(n, mpmath.mpf(value))
    ball = ArbFunction(exp_moment(n, x), (x,))([flint.arb(value)])
    _inside(ball, exact)
    assert float(ball.rad()) < 1e-12 * abs(float(exact))
    assert float(NUMPY_FUNCTIONS["exp_moment"](n, value)) == pytest.approx(float(exact),
                                                                            rel=1e-12)
    assert float(exp_moment(n, sp.Float(value, 30)).evalf(30)) == pytest.approx(
        float(exact), rel=1e-14)


@given(st.integers(0, 2), st.floats(-5, 5), st.floats(0, 3))
def test_exp_moment_interval_contains_the_range(n, lo, width):
    ball = ArbFunction(exp_moment(n, x), (x,))([interval(lo, lo + width)])
    for t in np.linspace(lo, lo + width, 7):
        _inside(ball, _phi(n, mpmath.mpf(t)))


def test_exp_moment_closed_form_and_derivative():
    assert exp_moment(0, 0) == 1 and exp_moment(2, 0) == sp.Rational(1, 3)
    assert sp.diff(exp_moment(0, x), x) == exp_moment(1, x)
    assert sp.simplify(exp_moment(1, x).rewrite(sp.exp)
                       - (x * sp.exp(x) - sp.exp(x) + 1) / x**2) == 0
    with pytest.raises(ValueError):
        exp_moment(-1, x)


@pytest.mark.parametrize("friction, force", OPTIONS)
def test_slope_identities_are_proved(friction, force):
    assert slope_identity_residual(friction, force) == 0


def test_zero_test_is_not_a_rubber_stamp():
    e, V = sp.symbols("e V", real=True)
    assert zero_test(exp_moment(0, e) * e - sp.exp(e) + 1) == 0
    assert zero_test(exp_moment(0, e) * e - sp.exp(e)) != 0


def test_parameters_and_derived_loads():
    s, p = braking_symbols(), braking_parameters()
    m, g, l1, l2 = (p[s[k]] for k in ("m", "g", "l_1", "l_2"))
    assert p[s["F_zf"]] == m * g * l2 / (l1 + l2)
    assert p[s["F_zrr"]] == p[s["F_zrl"]] == m * g * l1 / (2 * (l1 + l2))
    assert p[s["F_zf"]] + 2 * p[s["F_zrr"]] == m * g  # the loads carry the weight
    with pytest.raises(KeyError, match="m"):
        substitute(s["m"] * s["g"], {s["g"]: 1})
    assert substitute(s["m"] * s["g"]) == m * g


def test_friction_peak_is_not_lambda_star():
    p = braking_parameters()
    peak = float(lambda_peak_v().xreplace(p))
    lam = sp.Symbol("lambda", positive=True)
    grid = np.linspace(0, 1, 100_001)
    curve = sp.lambdify(lam, mu(lam, 0, "v").xreplace(p), "numpy")(grid)
    assert abs(grid[np.argmax(curve)] - peak) < 2e-5 and abs(peak - 0.15) > 0.019
    vc = float(v_critical().xreplace(p))
    V = sp.Symbol("V", positive=True)
    slope = sp.diff(mu(lam, V, "lambda_v"), lam).xreplace(p)
    ls = p[braking_symbols()["lambda_star"]]
    assert abs(float(slope.subs({lam: ls, V: vc}))) < 1e-12
    assert float(slope.subs({lam: ls, V: vc - 1})) > 0 > float(slope.subs({lam: ls, V: vc + 1}))


@pytest.mark.parametrize("friction, force", OPTIONS)
def test_sdc_identity_is_proved(friction, force):
    proof = sdc_identity(friction, force)
    assert proof.residual == 0
    assert proof.structural.is_zero_matrix and proof.augmented.is_zero_matrix
    assert chapter3_symbolic(friction, force).identity.residual == 0


def test_identity_check_would_catch_a_wrong_entry():
    model = braking_model("lambda_v", "chord")
    wrong = model.A1_abstract.copy()
    wrong[1, 3] *= 2  # the C_f cos(delta)/m entry of the V_y row
    e1 = sp.Matrix(model.states)
    split = {model.F_x[a]: model.F0[a] + model.E[a] * model.states[4 + a] for a in range(3)}
    residual = (wrong * e1 + model.b_abstract - model.f1_forces.xreplace(split))
    assert not residual.applyfunc(lambda r: sp.cancel(sp.expand(r))).is_zero_matrix


def test_factorisation_structure():
    model = braking_model("lambda_v", "chord")
    A = model.A1_abstract
    assert A[:, 0].is_zero_matrix  # no V_x column: the speed enters through coefficients
    lam_star = braking_symbols()["lambda_star"]
    for a in range(3):  # slip rows: (1 - e - lambda*)/V_x times the V_x row, + diagonal
        row = A[4 + a, :] - (1 - model.states[4 + a] - lam_star) / model.states[0] * A[0, :]
        off = [sp.cancel(row[j]) for j in range(7) if j != 4 + a]
        assert off == [0] * 6
        assert sp.cancel(row[4 + a] + braking_symbols()["R_w"] ** 2 * model.E[a]
                         / (braking_symbols()["J_w"] * model.states[0])) == 0
    assert model.G1[3, 0] == 1 / braking_symbols()["tau"]
    with pytest.raises(ValueError):
        model.pair("neither")
