"""The chapter-4 closed loop: generated pieces against sympy, the proved identities along
the simulated trajectories, convergence, and the recorded stop reasons."""
from __future__ import annotations

from dataclasses import replace
from functools import cache

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.yaw.sim_beta import drive_linear
from vehicle_workbench.analysis.yaw.sim_runs import REFINEMENT, RunKey, closed_loop_run
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.proofs.yaw.beta_bound import gamma_ss_expr, time_speed_symbols
from vehicle_workbench.proofs.yaw.disturbance import (
    disturbance,
    disturbance_integral,
    disturbance_proof,
    time_symbol,
)
from vehicle_workbench.proofs.yaw.fdd_observer import alarm_delay
from vehicle_workbench.proofs.yaw.model import ENVELOPE, wheel_speed
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.proofs.yaw.reldeg import relative_degree
from vehicle_workbench.sim.yaw.closed_loop import (
    ALARM_THRESHOLD,
    YawConfig,
    initial_state,
    simulate,
    singular_threshold,
)
from vehicle_workbench.sim.yaw.faults import Fault, actual_torques, fault_gains, validate_faults
from vehicle_workbench.sim.yaw.loop_functions import loop_functions
from vehicle_workbench.sim.yaw.reference import reference_signals
from vehicle_workbench.sim.yaw.rsmc_control import seed_gains
from vehicle_workbench.sim.yaw.run import STATE_NAMES
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT, SCENARIOS, YawScenario

P, S = yaw_parameters(), yaw_symbols()
J_W, A_OBS, R_W = float(P[S["J_w"]]), float(P[S["a_obs"]]), float(P[S["R_w"]])
GAINS = seed_gains()


def _run(scenario="one_fault", scheme="RSMC", refine=1.0, **opts):
    interp = default_interpretation()
    for k, v in opts.items():
        interp = interp.with_setting(f"yaw.{k}={v}")
    return closed_loop_run(RunKey.of(interp, scenario, scheme), refine, record=refine == 1.0)


# --- faults and scenarios -------------------------------------------------------------

def test_fault_kinds_and_gains():
    faults = validate_faults([Fault(3, 1.0, 1.5), Fault(4, 2.5), Fault(1, 0.5, 0.6)])
    assert [f.kind for f in faults] == ["degradation", "amplification", "outage"]
    assert fault_gains(faults, 0.9) == [0.6, 1.0, 1.0, 1.0]
    assert actual_torques(faults, 3.0, [10, 10, 10, 10]) == pytest.approx([6, 10, 15, 0])
    for bad in (lambda: Fault(5, 1.0), lambda: Fault(1, -1.0), lambda: Fault(1, 1.0, 1.0),
                lambda: validate_faults([Fault(1, 1.0), Fault(1, 2.0)])):
        with pytest.raises(ValueError):
            bad()


def test_scenarios_are_the_specs():
    times = {name: [(f.wheel, f.time, f.factor) for f in sc.faults]
             for name, sc in SCENARIOS.items()}
    assert times["one_fault"] == [(4, 2.5, 0.0)]
    assert times["two_staggered"] == [(4, 2.5, 0.0), (3, 3.5, 0.0)]
    assert times["three_staggered"] == [(4, 2.5, 0.0), (3, 3.5, 0.0), (2, 4.0, 0.0)]
    assert {w for w, *_ in times["three_simultaneous"]} == {2, 3, 4}
    assert SCENARIOS["three_staggered"].healthy_after == (1,)
    assert set(MULTI_FAULT) == set(SCENARIOS) - {"one_fault"}


# --- generated pieces against sympy ---------------------------------------------------

def test_disturbance_proof_and_bounds():
    proof = disturbance_proof()
    assert proof.residuals == (0, 0)
    t = time_symbol()
    times = np.linspace(0, float(proof.period), 20001)
    d = sp.lambdify(t, disturbance(), "numpy")(times)
    D = sp.lambdify(t, disturbance_integral(), "numpy")(times)
    assert proof.sup_d[0] <= proof.sup_d[1] < float(proof.triangle_d)
    assert np.abs(d).max() <= proof.sup_d[1] and np.abs(d).max() >= proof.sup_d[0] - 1e-6
    assert np.abs(D).max() <= proof.sup_D[1]
    # the triangle bound of D is attained (at t = 0 every cosine is 1): inside the enclosure
    assert proof.sup_D[0] <= float(proof.triangle_D) <= proof.sup_D[1]
    sig = reference_signals()
    assert sig.d(0.3) == pytest.approx(float(disturbance().subs(t, 0.3)), rel=1e-14)
    assert sig.D(0.3) == pytest.approx(float(disturbance_integral().subs(t, 0.3)), rel=1e-14)


@settings(max_examples=20)
@given(V=st.floats(5, 40), V_dot=st.floats(-10, 10), delta=st.floats(-0.05, 0.05),
       delta_dot=st.floats(-0.08, 0.08), gamma_d=st.floats(-1, 1))
def test_filter_rates_are_the_derivatives_of_4_8(V, V_dot, delta, delta_dot, gamma_d):
    V_sym = time_speed_symbols()[1]
    gss = gamma_ss_expr().subs(P)
    rate = (gss * delta - gamma_d) / P[S["tau"]]
    # d/dt of the rate along V(t), delta(t), gamma_d(t), evaluated by sympy
    accel = (sp.diff(gss, V_sym) * V_dot * delta + gss * delta_dot - rate) / P[S["tau"]]
    got = reference_signals().filter_rates(V=V, V_dot=V_dot, delta=delta, delta_dot=delta_dot,
                                           gamma_d=gamma_d)
    assert got[0] == pytest.approx(float(rate.subs(V_sym, V)), rel=1e-12, abs=1e-9)
    assert got[1] == pytest.approx(float(accel.subs(V_sym, V)), rel=1e-12, abs=1e-6)


states = st.builds(
    lambda V, beta, gamma, lam: [V, beta, gamma] + [float(wheel_speed(V, s, R_W)) for s in lam],
    st.floats(*ENVELOPE.V), st.floats(-ENVELOPE.beta, ENVELOPE.beta),
    st.floats(-ENVELOPE.gamma, ENVELOPE.gamma),
    st.lists(st.floats(-ENVELOPE.slip, ENVELOPE.slip), min_size=4, max_size=4))


@cache
def _oracle(options):
    rd = relative_degree(*options)
    m = rd.model
    free = list(m.rhs.subs({T: 0 for T in m.u}))
    return m, m.concrete(free + [rd.phi] + list(rd.G) + [rd.yaw_damping])


@pytest.mark.parametrize("options", [("percent_degree", "physical"), ("percent_degree", "printed")],
                         ids="/".join)
@settings(max_examples=4)
@given(x=states, delta=st.floats(-0.05, 0.05), delta_dot=st.floats(-0.08, 0.08),
       T=st.lists(st.floats(-500, 500), min_size=4, max_size=4))
def test_fused_loop_function_matches_sympy(options, x, delta, delta_dot, T):
    m, exprs = _oracle(options)
    point = {k: sp.Float(v, 30) for k, v in
             (dict(zip(m.x, x)) | {m.delta: delta, m.delta_dot: delta_dot}).items()}
    ref = [float(e.xreplace(point).evalf(20)) for e in exprs]
    fns = loop_functions(*options)
    free, phi, G, damping = fns.evaluate(x, delta, delta_dot)
    assert np.allclose(free + [phi] + G + [damping], ref, rtol=1e-9, atol=1e-9)
    # two lambdified evaluations of one expression (fused cse vs separate): they agree to
    # rounding, a few dozen ulps where G's terms cancel, not bit for bit
    assert np.allclose(fns.G(x, delta), G, rtol=1e-12, atol=0)
    # the torques enter as -T_i/J_w (checked symbolically by loop_functions), here numerically
    full = m.concrete(list(m.rhs))
    point |= {u: sp.Float(v, 30) for u, v in zip(m.u, T)}
    assert np.allclose(fns.with_torques(free, T),
                       [float(e.xreplace(point).evalf(20)) for e in full],
                       rtol=1e-9, atol=1e-9)


# --- the proved identities along the simulated runs -----------------------------------

@pytest.mark.parametrize("scheme", ["RSMC", "SMC"])
def test_residuals_follow_the_proved_ode(scheme):
    """r_i(t) = (1/J_w) ∫ e^{-a(t-s)} (T_cmd - T_act) ds
    (vehicle_workbench.proofs.yaw.fdd_observer), on a 0.5 ms grid (the quadrature takes the
    torques linear between samples)."""
    run = simulate("one_fault", YawConfig(scheme=scheme, t_end=3.0, dt_record=5e-4))
    T_cmd, T_act, r = run.wheels("T_cmd"), run.wheels("T_act"), run.wheels("r")
    for i in range(4):
        predicted = drive_linear(-A_OBS, (T_cmd[:, i] - T_act[:, i]) / J_W, run.t)
        assert np.abs(predicted - r[:, i]).max() < 1e-3 * max(1.0, np.abs(r[:, i]).max())
    assert np.abs(r[:, :3]).max() < 1e-6  # healthy wheels: no residual, no false alarm
    assert set(run.alarms) == {4}
    # the alarm is an event: |r4| = 1 at the alarm time, and the delay is that of the
    # proved formula for a constant fault between the torques commanded over the delay
    k = np.flatnonzero(run.t == run.alarms[4])[0]
    assert abs(r[k, 3]) == pytest.approx(ALARM_THRESHOLD, abs=1e-6)
    window = (run.t >= 2.5) & (run.t < run.alarms[4])
    lo, hi = np.abs(T_cmd[window, 3]).min(), np.abs(T_cmd[window, 3]).max()
    assert float(alarm_delay(hi)) <= run.alarms[4] - 2.5 <= float(alarm_delay(lo))


def test_rsmc_stops_commanding_the_alarmed_wheel_and_smc_does_not():
    R, S_ = _run(), _run(scheme="SMC")
    after_R, after_S = R.t > R.alarms[4], S_.t > S_.alarms[4]
    assert np.all(R.signals["T_cmd_4"][after_R] == 0) and np.all(R.k[after_R] == 3)
    assert np.abs(S_.signals["T_cmd_4"][after_S]).max() > 1 and np.all(S_.k == 4)
    assert np.all(S_.signals["T_act_4"][S_.t > 2.5] == 0)
    # the diagnosis uses the commanded (zero) torque: u_hat = -a J_w r
    assert np.allclose(R.signals["u_hat_4"][after_R], -A_OBS * J_W * R.signals["r_4"][after_R])


@pytest.mark.parametrize("scenario, scheme", [("one_fault", "RSMC"), ("one_fault", "SMC"),
                                              ("three_staggered", "RSMC")])
def test_closed_loop_sigma_dot_is_the_proved_one(scenario, scheme):
    r"""σ̇ = Δ − (ρ+η) sat(σ/ε) (rsmc_law's closed loop) with Δ the actual mismatch
    d + kD + Σ_H g (T_act − T_cmd) + Σ_F g (T_act − û), and σ̇ is the derivative of σ."""
    run = _run(scenario, scheme)
    s = run.signals
    G, T_cmd, T_act, u_hat = (run.wheels("G"), run.wheels("T_cmd"), run.wheels("T_act"),
                              run.wheels("u_hat"))
    used = np.where(run.commanded, T_cmd, u_hat)  # what the law counted on
    mismatch = s["d"] + s["damping"] * s["D"] + (G * (T_act - used)).sum(axis=1)
    sat = np.clip(s["sigma"] / GAINS["epsilon"], -1, 1)
    rho = run.config.rho
    scale = 1 + np.abs(s["phi"]) + np.abs(G * T_act).sum(axis=1)
    assert np.abs(s["Delta"] - mismatch).max() < 1e-9 * scale.max()
    assert np.allclose(s["sigma_dot"], mismatch - (rho + GAINS["eta"]) * sat,
                       atol=1e-9 * scale.max())
    # sigma_dot is the time derivative of the recorded sigma (central differences on the
    # uniform grid, away from the corners where sigma_dot jumps)
    dt = run.config.dt_record
    k = np.flatnonzero((np.diff(run.t, prepend=-1) > dt / 2) & (np.diff(run.t, append=99) > dt / 2))
    k = k[(k > 0) & (k < run.t.size - 1)]
    smooth = k[np.isclose(run.t[k + 1] - run.t[k - 1], 2 * dt)]
    fd = (s["sigma"][smooth + 1] - s["sigma"][smooth - 1]) / (2 * dt)
    err = np.abs(fd - s["sigma_dot"][smooth])
    assert np.median(err) < 0.05 * np.abs(s["sigma_dot"][smooth]).max()


def test_filter_state_obeys_4_8_along_the_run():
    run = _run()
    sig = reference_signals()
    gss = np.array([sig.gamma_ss(v) for v in run.V])
    assert np.allclose(run.signals["gamma_d_dot"], (gss * run.signals["delta"] - run.gamma_d)
                       / sig.tau, atol=1e-9)
    assert np.abs(run.gamma_d[run.t < 1]).max() < 1e-20  # no steering before 1 s


# --- convergence --------------------------------------------------------------------

@pytest.mark.parametrize("scheme", ["RSMC", "SMC"])
def test_tolerances_divided_by_100_change_nothing_the_ledger_reports(scheme):
    run, fine = _run(scheme=scheme), _run(scheme=scheme, refine=REFINEMENT)
    assert fine.config.rtol == run.config.rtol / REFINEMENT
    assert abs(fine.final("V") - run.final("V")) < 5e-4  # the ledger prints 4 decimals
    assert abs(fine.alarms[4] - run.alarms[4]) < 5e-7   # ... and 6 for the alarm
    assert abs(fine.final("omega_1") - run.final("omega_1")) < 1e-3
    assert abs(fine.final("zeta_4") - run.final("zeta_4")) < 1e-4


def test_recording_grid_halved_changes_the_sampled_values_within_the_grid():
    coarse = _run()
    fine = simulate(SCENARIOS["one_fault"], YawConfig(dt_record=2.5e-3))
    assert np.abs(fine.beta).max() == pytest.approx(np.abs(coarse.beta).max(), abs=1e-5)
    eps = GAINS["epsilon"]
    share = [np.mean(np.abs(r.signals["sigma"][r.window(5)]) <= eps) for r in (coarse, fine)]
    assert share[0] == pytest.approx(share[1], abs=0.01)
    assert fine.final("V") == coarse.final("V")  # same steps: recording does not steer


# --- the run record and stop reasons ----------------------------------------------------

def test_run_arrays_are_time_first_and_a_full_run_ends_at_the_horizon():
    run = _run()
    n = run.t.size
    assert run.z.shape == (n, 12) and run.omega.shape == (n, 4) and run.commanded.shape == (n, 4)
    assert np.array_equal(run.wheels("T_cmd")[:, 3], run.signals["T_cmd_4"])
    assert np.array_equal(run.state("omega_2"), run.omega[:, 1])
    assert np.array_equal(run.state("gamma_d"), run.gamma_d)
    assert np.array_equal(run.k, run.commanded.sum(axis=1))
    assert run.stop.kind == "horizon" and run.stop.ok and run.stop.t == run.config.t_end
    assert run.stop.state == tuple(run.z[-1]) and run.scenario == SCENARIOS["one_fault"]


def test_non_finite_state_stops_with_a_reason():
    z0 = list(initial_state())
    z0[0] = float("nan")
    run = simulate(YawScenario("nan_speed", z0=z0), YawConfig(t_end=1.0))
    assert run.stop.kind == "non_finite" and "non-finite" in run.stop.message
    assert not run.stop.ok and run.stop.t == 0.0 and np.isnan(run.stop.state[0])


def test_speed_to_zero_stops_with_a_reason():
    z0 = [1.5, 0, 0, 1, 1, 1, 1, 0, 1, 1, 1, 1]  # locked-ish wheels at walking speed
    run = simulate(YawScenario("walking_speed", z0=z0), YawConfig(t_end=1.0))
    assert run.stop.kind == "V_to_zero" and run.V[-1] == pytest.approx(1.0)
    assert run.stop.state == tuple(run.z[-1]) and run.stop.names == STATE_NAMES
    assert run.stop.t < 0.2


def test_losing_every_actuator_stops_the_rsmc():
    run = simulate(YawScenario("all_four", tuple(Fault(i, 2.5) for i in (1, 2, 3, 4))),
                   YawConfig(t_end=4.0))
    assert run.stop.kind == "no_healthy" and set(run.alarms) == {1, 2, 3, 4}


def test_one_healthy_wheel_at_peak_slip_is_a_recorded_singular_stop():
    """ratio_radian tyres: the last healthy wheel spins up to its peak slip, G_H -> 0."""
    run = _run("three_staggered", tyre_units="ratio_radian")
    assert run.stop.kind == "singular_G_H"
    threshold = singular_threshold("ratio_radian", "physical")
    assert run.signals["G_H_norm"][-1] == pytest.approx(threshold, rel=1e-6)
    assert run.signals["G_H_norm"][:-1].min() > threshold * (1 - 1e-6)
    assert "H = {1}" in run.stop.message and run.stop.t > 4.0


# --- the held (1 kHz) controller ------------------------------------------------------

@pytest.fixture(scope="module")
def held_pair():
    """One-fault RSMC runs to 3 s with the held and the continuous law, on a 0.25 ms grid."""
    config = YawConfig(t_end=3.0, dt_record=2.5e-4)
    return (simulate("one_fault", replace(config, controller="held")),
            simulate("one_fault", config))


def test_held_control_is_piecewise_constant_over_each_hold(held_pair):
    held, cont = held_pair
    h = held.config.hold
    T = held.wheels("T_cmd")
    # samples at t_k carry the new hold's value, the last one (t_end) the last hold's
    k = np.floor(held.t / h + 1e-6).astype(int)
    k[-1] -= 1
    for name, run, constant in (("held", held, True), ("continuous", cont, False)):
        Tr = run.wheels("T_cmd")
        kr = np.floor(run.t / h + 1e-6).astype(int)
        spread = max(np.ptp(Tr[kr == j], axis=0).max() for j in np.unique(kr[:-1]))
        assert (spread == 0) == constant, (name, spread)
    # four samples per hold (a fifth: the alarm's, and t_end in the last hold), all with
    # the torque the law computed at the hold's tick
    counts = np.bincount(k)
    assert set(np.flatnonzero(counts != 4)) == {int(held.alarms[4] // h), k.max()}
    assert counts.max() == 5
    ticks = np.flatnonzero(np.isclose(held.t, k * h, atol=1e-12))
    first = {j: T[i] for i, j in zip(ticks, k[ticks])}
    assert all(np.array_equal(T[i], first[k[i]]) for i in range(held.t.size))


def test_held_alarm_is_located_inside_its_hold_and_the_switch_waits_for_the_next_tick(held_pair):
    held, cont = held_pair
    h = held.config.hold
    t_alarm = held.alarms[4]
    i = np.flatnonzero(held.t == t_alarm)[0]
    assert abs(held.signals["r_4"][i]) == pytest.approx(ALARM_THRESHOLD, abs=1e-9)
    t_switch, healthy = held.switches[0]
    assert healthy == (1, 2, 3) and t_switch == pytest.approx(np.ceil(t_alarm / h) * h)
    between = (held.t > 2.5) & (held.t < t_switch)
    assert np.abs(held.signals["T_cmd_4"][between]).min() > 1      # still commanded
    assert np.all(held.signals["T_cmd_4"][held.t >= t_switch] == 0)
    # the hold shifts the alarm by about a millisecond and V(3 s) by less than 0.5 %
    assert abs(t_alarm - cont.alarms[4]) < 2e-3
    assert abs(held.final("V") - cont.final("V")) < 5e-3 * cont.final("V")
    with pytest.raises(ValueError, match="controller"):
        YawConfig(controller="sampled")


def test_the_controller_option_reaches_the_run():
    interp = default_interpretation().with_setting("yaw.controller=held")
    key = RunKey.of(interp, "one_fault", "RSMC")
    assert key.config.controller == "held" and key.run_config().controller == "held"
    assert RunKey.of(default_interpretation(), "one_fault", "RSMC").config.controller == \
        "continuous"
