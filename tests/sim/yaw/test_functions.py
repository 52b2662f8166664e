"""φ, G and the dynamics: the relative-degree proof, and the generated functions against
sympy evaluation, finite differences along the flow and a brute-force derivation."""
from __future__ import annotations

from functools import cache

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.proofs.yaw.model import ENVELOPE, wheel_speed, yaw_model
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.proofs.yaw.reldeg import gain_zero_set, relative_degree
from vehicle_workbench.sim.yaw.functions import YawInputs, lane_change_inputs, yaw_functions

OPTIONS = [("percent_degree", "physical"), ("percent_degree", "printed"),
           ("ratio_radian", "physical")]
R_W = float(yaw_parameters()[yaw_symbols()["R_w"]])

slips = st.floats(-ENVELOPE.slip, ENVELOPE.slip)
states = st.builds(
    lambda V, beta, gamma, lam: [V, beta, gamma] + [float(wheel_speed(V, s, R_W)) for s in lam],
    st.floats(*ENVELOPE.V), st.floats(-ENVELOPE.beta, ENVELOPE.beta),
    st.floats(-ENVELOPE.gamma, ENVELOPE.gamma), st.lists(slips, min_size=4, max_size=4))
steering = st.floats(-ENVELOPE.delta, ENVELOPE.delta)
steering_rate = st.floats(-ENVELOPE.delta_dot, ENVELOPE.delta_dot)
torques = st.lists(st.floats(-800, 800), min_size=4, max_size=4)


@pytest.mark.parametrize("options", OPTIONS, ids="/".join)
def test_relative_degree_two_is_proved(options):
    rd = relative_degree(*options)
    assert rd.residuals["gamma_dot_u"] == (0, 0, 0, 0)
    assert set(rd.residuals["affine"]) == {0} and len(rd.residuals["affine"]) == 16
    assert rd.residuals["G_closed"] == (0, 0, 0, 0)
    assert not rd.gamma_dot.has(*rd.model.u) and rd.gamma_ddot.has(*rd.model.u)
    assert rd.proved


@cache
def _sympy_oracle(options):
    """Concrete φ, G, ẋ (Magic Formula and parameters substituted) for xreplace+evalf."""
    rd = relative_degree(*options)
    m = rd.model
    return m, m.concrete(rd.phi), m.concrete(list(rd.G)), m.concrete(list(m.rhs))


def _point(m, x, u, delta, delta_dot):
    values = dict(zip(m.x, x)) | dict(zip(m.u, u)) | {m.delta: delta, m.delta_dot: delta_dot}
    return {k: sp.Float(v, 30) for k, v in values.items()}


@pytest.mark.parametrize("options", OPTIONS, ids="/".join)
@settings(max_examples=12)
@given(x=states, u=torques, delta=steering, delta_dot=steering_rate)
def test_generated_functions_match_sympy(options, x, u, delta, delta_dot):
    m, phi, G, rhs = _sympy_oracle(options)
    fns = yaw_functions(*options)
    point = _point(m, x, u, delta, delta_dot)
    # xreplace + evalf is sympy's evaluation of the same tree (subs + evalf: see below)
    ref = lambda e: float(e.xreplace(point).evalf(20))  # noqa: E731
    assert fns.phi(x, delta, delta_dot) == pytest.approx(ref(phi), rel=1e-9, abs=1e-9)
    assert np.allclose(fns.G(x, delta), [ref(g) for g in G], rtol=1e-9, atol=1e-12)
    assert np.allclose(fns.dynamics(x, u, delta), [ref(r) for r in rhs], rtol=1e-9, atol=1e-9)


def test_generated_phi_matches_subs_evalf_at_the_seed_state():
    options = OPTIONS[0]
    m, phi, G, _ = _sympy_oracle(options)
    x, delta, delta_dot = [30.0, 0.02, 0.5, 102.0, 101.0, 99.5, 98.0], 0.03, 0.05
    point = dict(zip(m.x, x)) | {m.delta: delta, m.delta_dot: delta_dot}
    fns = yaw_functions(*options)
    assert fns.phi(x, delta, delta_dot) == pytest.approx(float(phi.subs(point).evalf()), rel=1e-10)
    assert np.allclose(fns.G(x, delta), [float(g.subs(point).evalf()) for g in G], rtol=1e-10)


@pytest.mark.parametrize("options", OPTIONS, ids="/".join)
@given(x=states, u=torques, delta=steering, delta_dot=steering_rate)
def test_gamma_ddot_is_the_derivative_of_gamma_dot_along_the_flow(options, x, u, delta,
                                                                  delta_dot):
    """Independent of the chain rule: central differences of the generated γ̇ along ẋ."""
    fns = yaw_functions(*options)
    x = np.asarray(x)
    flow = fns.dynamics(x, u, delta)
    h = 1e-6 / max(1.0, float(np.abs(flow).max()) / 100)
    ahead = fns.dynamics(x + h * flow, u, delta + h * delta_dot)[2]
    behind = fns.dynamics(x - h * flow, u, delta - h * delta_dot)[2]
    numeric = (ahead - behind) / (2 * h)
    exact = fns.phi(x, delta, delta_dot) + float(fns.G(x, delta) @ np.asarray(u))
    assert numeric == pytest.approx(exact, rel=1e-4, abs=1e-4)


@cache
def _brute_force(options):
    """φ, G by differentiating the concrete γ̇ (Magic Formula inside), no structure used."""
    m = yaw_model(*options)
    gamma_dot, rhs = m.concrete(m.rhs[2]), m.concrete(m.rhs)
    gdd = (sum(sp.diff(gamma_dot, xk) * rhs[k] for k, xk in enumerate(m.x))
           + sp.diff(gamma_dot, m.delta) * m.delta_dot)
    G = [sp.diff(gdd, T) for T in m.u]
    phi = gdd.subs({T: 0 for T in m.u})
    args = [list(m.x), m.delta, m.delta_dot]
    return (sp.lambdify(args, phi, "math", cse=True),
            sp.lambdify(args, G, "math", cse=True))


@settings(max_examples=25)
@given(x=states, delta=steering, delta_dot=steering_rate)
def test_structured_derivation_matches_brute_force(x, delta, delta_dot):
    options = OPTIONS[0]
    phi_b, G_b = _brute_force(options)
    fns = yaw_functions(*options)
    assert fns.phi(x, delta, delta_dot) == pytest.approx(phi_b(x, delta, delta_dot),
                                                         rel=1e-10, abs=1e-10)
    assert np.allclose(fns.G(x, delta), G_b(x, delta, delta_dot), rtol=1e-10, atol=1e-14)


def test_gain_vanishes_at_peak_slip_and_nowhere_else_on_a_slip_grid():
    zeros = gain_zero_set("percent_degree", "physical")
    assert zeros.in_envelope and zeros.zero_proved and zeros.sensitivity_negative
    assert min(zeros.lever_lower_bound) > 0.7
    fns = yaw_functions("percent_degree", "physical")
    lam = zeros.peak.value
    # replay the witness: every wheel at peak slip, G(x) = 0 to rounding
    for sign in (1, -1):
        x = [30.0, 0.0, 0.0] + [float(wheel_speed(30.0, sign * lam, R_W))] * 4
        assert np.abs(fns.G(x, 0.0)).max() < 1e-9
        assert np.abs(fns.G([30.0, 0.0, 0.0] + [float(wheel_speed(30.0, 0.0, R_W))] * 4,
                            0.0)).min() > 0.1
    # on a grid of slips, |g_1| is small only next to +/- lambda*
    grid = np.linspace(-0.2, 0.2, 801)
    g1 = np.array([fns.G([30.0, 0.0, 0.0, float(wheel_speed(30.0, s, R_W)), 100, 100, 100],
                         0.0)[0] for s in grid])
    near = np.minimum(np.abs(grid - lam), np.abs(grid + lam)) < 0.002
    assert np.abs(g1[~near]).min() > 5e-4
    left, mid, right = (np.sign(g1[m]) for m in (grid < -lam, np.abs(grid) < lam, grid > lam))
    assert len(set(left)) == len(set(mid)) == len(set(right)) == 1
    assert left[0] == right[0] == -mid[0]  # the sign flips exactly at +/- lambda*


def test_ratio_radian_gain_never_vanishes_in_the_envelope():
    zeros = gain_zero_set("ratio_radian", "physical")
    assert not zeros.in_envelope and zeros.peak.value > 1


def test_inputs_and_f_signature():
    fns = yaw_functions()
    inputs = lane_change_inputs()
    x0 = [30.0, 0.0, 0.5, 102.0, 102.0, 102.0, 102.0]
    assert inputs.delta(0.5) == 0.0 and inputs.delta(2.0) == pytest.approx(0.05, rel=1e-8)
    assert inputs.delta_dot(1.5) == pytest.approx(0.05 * 1.5708 * np.cos(1.5708 * 0.5))
    u = [10.0, -20.0, 30.0, 5.0]
    assert np.array_equal(fns.f(2.0, x0, u, inputs), fns.dynamics(x0, u, inputs.delta(2.0)))
    shifted = YawInputs(inputs.delta, inputs.delta_dot, lambda t: 0.25)
    diff = fns.f(2.0, x0, u, shifted) - fns.f(2.0, x0, u, inputs)
    assert np.array_equal(diff, [0, 0, 0.25, 0, 0, 0, 0])
    # with a yaw input D(t) = 0.25 + 0.5 (t - 2), i.e. d = 0.5, gamma_ddot must be the
    # derivative of gamma_dot along f: central differences in time
    ramp = YawInputs(inputs.delta, inputs.delta_dot, lambda t: 0.25 + 0.5 * (t - 2.0))
    x0 = np.asarray(x0)
    flow = fns.f(2.0, x0, u, ramp)
    h = 1e-7
    numeric = (fns.f(2.0 + h, x0 + h * flow, u, ramp)[2]
               - fns.f(2.0 - h, x0 - h * flow, u, ramp)[2]) / (2 * h)
    assert fns.gamma_ddot(2.0, x0, u, ramp, d=0.5) == pytest.approx(numeric, rel=1e-5)
    assert fns.yaw_damping(x0, 0.05) < 0  # the tyres damp the yaw rate
    assert fns.slip(x0) == pytest.approx([(30 - 30.6) / 30.6] * 4)
