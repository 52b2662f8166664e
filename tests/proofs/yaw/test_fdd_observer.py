"""The fault observer (4.27)-(4.28): residual ODE, diagnosis error, alarm delay."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from vehicle_workbench.proofs.yaw.fdd_observer import alarm_delay, residual_derivation
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

J_W = float(yaw_parameters()[yaw_symbols()["J_w"]])


def test_residual_ode_and_its_solution_are_proved():
    der = residual_derivation()
    assert der.proved, dict(der.residuals)
    sym = der.symbols
    r, t, a = sym["r"], sym["t"], sym["a"]
    expected = (sym["T_cmd"](t) - sym["T_act"](t)) / sym["J_w"] - a * r(t)
    assert sp.simplify(der.ode.rhs - expected) == 0


def _observer(t_span, omega0, torque_cmd, torque_act, a=1.0, fx=lambda t: 2000.0):
    """Integrate the wheel (4.2) and the observer (4.27) side by side (no residual ODE)."""
    R_w = float(yaw_parameters()[yaw_symbols()["R_w"]])

    def rhs(t, y):
        omega, zeta = y
        return [(R_w * fx(t) - torque_act(t)) / J_W,
                (R_w * fx(t) - torque_cmd(t)) / J_W + a * (omega - zeta)]
    return solve_ivp(rhs, t_span, [omega0, omega0], rtol=1e-11, atol=1e-11, dense_output=True,
                     max_step=0.01)


@given(delta_T=st.floats(-400, 400), a=st.floats(0.5, 5.0), t=st.floats(0.01, 5.0))
def test_step_fault_matches_the_closed_form(delta_T, a, t):
    """An outage-like constant ΔT: r = ΔT/(a Jw)(1 − e^{−at}) and e_u = ΔT e^{−at}."""
    sol = _observer((0, t), 100.0, lambda s: 300.0 + delta_T, lambda s: 300.0, a=a)
    omega, zeta = sol.y[:, -1]
    r = omega - zeta
    assert r == pytest.approx(delta_T / (a * J_W) * (1 - np.exp(-a * t)), abs=1e-7)
    u_hat = 300.0 + delta_T - a * J_W * r
    assert u_hat - 300.0 == pytest.approx(delta_T * np.exp(-a * t), abs=1e-6)


def test_time_varying_fault_error_does_not_vanish():
    """ΔT = T0 sin(Ωt): |e_u| tends to T0 Ω/√(a² + Ω²), the gap of C4.fdd, replayed."""
    T0, W, a = 50.0, 2.0, 1.0
    amp = residual_derivation().sinusoid_amplitude
    sym = residual_derivation().symbols
    expected = float(amp.subs({sym["T_0"]: T0, sym["Omega"]: W, sym["a"]: a}))
    assert expected == pytest.approx(T0 * W / np.hypot(a, W))
    sol = _observer((0, 30), 100.0, lambda s: 100.0 + T0 * np.sin(W * s), lambda s: 100.0)
    times = np.linspace(20, 30, 2001)
    omega, zeta = sol.sol(times)
    e_u = (100.0 + T0 * np.sin(W * times) - a * J_W * (omega - zeta)) - 100.0
    assert np.abs(e_u).max() == pytest.approx(expected, rel=1e-4)


def test_alarm_delay():
    """r(t) = ΔT/(a Jw)(1 − e^{−at}) reaches the alarm threshold 1 exactly at the delay."""
    delays = [float(alarm_delay(dT)) for dT in (1000, 100, 10)]
    for dT, tau in zip((1000, 100, 10), delays):
        assert dT / J_W * (1 - np.exp(-tau)) == pytest.approx(1.0, rel=1e-12)
    assert delays == sorted(delays)  # a smaller torque mismatch is detected later
    assert delays[1] == pytest.approx(0.006018, abs=1e-6)  # ~ the seed's 2.506 - 2.5
    assert alarm_delay(sp.Rational(3, 5)) is sp.oo  # |ΔT| <= a Jw: r never exceeds 1
