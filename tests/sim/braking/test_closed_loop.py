"""The chapter-3 closed loop: generated loop functions, the integrator, the held
controller, stop reasons, the cost, and convergence in the integration step."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols
from vehicle_workbench.sim.braking.closed_loop import (
    BRAKE_CAPACITY,
    BrakingConfig,
    actuator_limits,
    simulate,
    weights,
    x0,
)
from vehicle_workbench.sim.braking.functions import braking_functions
from vehicle_workbench.sim.braking.loop_functions import G1_ENTRIES, loop_functions
from vehicle_workbench.sim.braking.run import STATE_NAMES
from vehicle_workbench.sim.braking.scenarios import CASES
from vehicle_workbench.sim.solvers._dopri5 import IntegrationFailure, hold

OPTIONS = [(f, s) for f in ("lambda_v", "v") for s in ("chord", "secant")]


@st.composite
def states(draw):
    """Envelope states, including slips within 1e-9 of lambda* (chord's removable point)."""
    slips = [draw(st.floats(0, 1)) - 0.15 for _ in range(3)]
    if draw(st.booleans()):
        slips[draw(st.integers(0, 2))] = draw(st.floats(-1e-9, 1e-9))
    return np.array([draw(st.floats(0.5, 35)), draw(st.floats(-2, 2)), draw(st.floats(-1, 1)),
                     draw(st.floats(-0.2, 0.2)), *slips])


@pytest.mark.parametrize("friction, force", OPTIONS)
@settings(max_examples=25)
@given(x=states())
def test_loop_functions_match_the_generated_model(friction, force, x):
    lf, fn = loop_functions(friction, force), braking_functions(friction, force)
    f1, g = lf.plant(x)
    A1, b, g2 = lf.pair(x)
    G1 = np.zeros((7, 4))
    for (r, c), v in zip(G1_ENTRIES, g):
        G1[r, c] = v
    assert np.allclose(f1, fn.f1(x), rtol=1e-12, atol=1e-12)
    assert np.allclose(G1, fn.G1(x), rtol=1e-14, atol=0) and np.array_equal(g, g2)
    assert np.allclose(A1, fn.A1(x), rtol=1e-11, atol=1e-9)
    assert np.allclose(b, fn.b(x), rtol=1e-12, atol=1e-9)


@settings(max_examples=5)
@given(x=states())
def test_loop_functions_match_sympy(x):
    lf, model = loop_functions(), braking_model()
    sub = {**braking_parameters(), **dict(zip(model.states, (sp.Float(v, 30) for v in x)))}
    f1 = np.array(model.f1.xreplace(sub).evalf(20).tolist(), dtype=float).ravel()
    assert np.allclose(lf.plant(x)[0], f1, rtol=1e-11, atol=1e-10)


def test_dopri5_is_accurate_and_fails_loudly_when_too_stiff():
    f = lambda t, y: np.array([y[1], -y[0]])          # noqa: E731  (harmonic oscillator)
    y, _ = hold(f, 0.0, 2.0, np.array([1.0, 0.0]), 0.5, rtol=1e-11, atol=1e-13)
    assert np.allclose(y, [math.cos(2.0), -math.sin(2.0)], atol=1e-9)
    with pytest.raises(IntegrationFailure):
        hold(lambda t, y: -1e15 * (y - math.cos(t)), 0.0, 1e-3, np.array([2.0]), 1e-3,
             min_step=1e-12)


def test_nominal_sliding_variable_stays_zero_and_costs_agree():
    """On the nominal plant e1_dot = f1 + G1 u0, so sigma = Ds[e1 - e1(0) - int(f1 + G1
    u0)] is identically 0: a check of the integral and of the plant integration."""
    run = simulate("SDRE0", BrakingConfig(t_end=0.5))
    assert np.abs(run.sigma).max() < 1e-9
    assert run.J_cmd == run.J_act
    Q, R = weights()
    xq = np.einsum("ij,jk,ik->i", run.x, Q, run.x)
    uq = np.einsum("ij,jk,ik->i", run.u, R, run.u)
    approx = 1e-3 * (xq[:-1] + xq[1:]).sum() / 2 + 1e-3 * uq.sum()
    assert run.J_cmd == pytest.approx(approx, rel=2e-3)      # the last hold is not in approx


def test_uncertain_plant_receives_the_degraded_torque():
    run = simulate("SDRE1", BrakingConfig(t_end=0.05))
    assert np.allclose(run.u_actual[:, :3], run.u[:, :3])
    assert np.allclose(run.u_actual[:, 3], 0.6 * run.u[:, 3])
    assert np.isnan(run.rho).all() and not run.u1.any()


def test_saturated_actuators_deliver_one_signed_bounded_torques_and_steering():
    """The ideal SDRE+ISMC run commands drive torques (T < 0) and |delta_S| > 0.2 rad;
    with saturated actuators every delivered command is inside the limits, the law's
    demand is recorded beside it, and the plant receives (I + Delta G) of the delivered u."""
    lo, hi = actuator_limits()
    assert lo.tolist() == [-0.2, 0.0, 0.0, 0.0]
    p, s = braking_parameters(), braking_symbols()
    road = float((s["c_1"] * s["F_zrl"] * s["R_w"]).xreplace(p))
    assert hi[3] == pytest.approx(BRAKE_CAPACITY * road)
    ideal = simulate("SDRE+ISMC", BrakingConfig())
    assert np.array_equal(ideal.u, ideal.u_demand) and not ideal.saturated_share.any()
    assert ideal.u[:, 1:].min() < 0 and np.abs(ideal.u[:, 0]).max() > 0.2
    run = simulate("SDRE+ISMC", BrakingConfig(actuators="saturated"))
    assert run.stop.ok
    assert (run.u[:, 1:] >= 0).all() and (run.u[:, 1:] <= hi[1:]).all()
    assert (np.abs(run.u[:, 0]) <= 0.2).all()
    assert np.array_equal(run.u, np.clip(run.u_demand, lo, hi))
    assert run.saturated_share[3] > 0 and (run.u_demand != run.u).any()
    assert np.allclose(run.u_actual[:, 3], 0.6 * run.u[:, 3])
    assert np.allclose(run.u_demand, run.u0 + run.u1)      # the law computes as before
    with pytest.raises(ValueError, match="actuators"):
        simulate("SDRE0", BrakingConfig(actuators="limp", t_end=0.01))


@pytest.mark.parametrize("e1_0, kind", [
    ((30, float("nan"), 0, 0, 0, 0, 0), "non_finite"),
    ((30, 60.0, 0, 0, 0, 0, 0), "blown_up"),
])
def test_a_failing_run_stops_with_its_reason(e1_0, kind):
    run = simulate("SDRE+ISMC", BrakingConfig(e1_0=e1_0, t_end=0.05))
    assert run.stop.kind == kind and not run.stop.ok
    assert run.stop.t <= 1e-3 and len(run.stop.state) == 7
    assert kind in run.stop.describe()


def test_a_scenario_and_its_name_give_the_same_run():
    config = BrakingConfig(t_end=0.02)
    by_name, by_object = simulate("SDRE1", config), simulate(CASES["SDRE1"], config)
    assert by_name.scenario == by_object.scenario == CASES["SDRE1"]
    assert np.array_equal(by_name.x, by_object.x) and by_name.J_cmd == by_object.J_cmd
    assert by_name.stop.kind == "horizon" and by_name.stop.t == by_name.t_stop
    assert by_name.stop.names == STATE_NAMES and by_name.stop.state == tuple(by_name.x_end)


def test_default_run_ends_below_the_stop_speed():
    run = simulate("SDRE0", BrakingConfig())
    assert run.stop.kind == "v_stop" and run.stop.ok
    assert run.x[-1, 0] >= 0.5 > run.x_end[0]
    assert run.t[-1] <= run.t_stop <= run.t[-1] + 1e-3
    assert run.care.full_solves == 1 and run.care.fallbacks == 0
    assert np.all(run.abscissa < 0)


@pytest.mark.slow
def test_halving_the_integration_step_changes_no_ledger_status():
    """Convergence in the integration inside the hold (rtol / 100, max step / 2): every
    claim keeps its status; SDRE0 and SDRE1 values agree to 1e-6; SDRE+ISMC agrees to 1e-6
    until its held boundary-layer map turns unstable (radius > 1, C3.sim.in_layer): from
    there on the 1 kHz loop amplifies any difference, so the chattering tail is only
    reproducible statistically (its numbers move by a few %, its statuses do not)."""
    from vehicle_workbench.analysis.braking.sim_claims import SIM_CLAIMS
    from vehicle_workbench.analysis.braking.sim_runs import (
        braking_run,
        first_exit,
        layer_radius,
        refined,
    )

    base = BrakingConfig()
    fine = refined(base)
    # a claim that measures the chattering tail (a value the ledger's perturbation
    # family finds chaotic, in its golden file) may change status with one trajectory:
    # seen, C3.sim.trl_actual reproduced under one BLAS kernel and differs under the
    # refined run; the ledger reports such a claim as the family's combination
    golden = json.loads((Path(__file__).resolve().parents[2] / "analysis" / "ledger"
                         / "golden" / "simulated.json").read_text())
    for claim_id, claim in SIM_CLAIMS.items():
        if "chaotic" in golden[claim_id]["value"]:
            continue
        kwargs = {"convergence": False} if claim_id == "C3.sim.vx_to_zero" else {}
        assert claim(base, **kwargs).status == claim(fine, **kwargs).status, claim_id
    for case in ("SDRE0", "SDRE1"):
        a, b = braking_run(case, base), braking_run(case, fine)
        assert len(a.t) == len(b.t)
        assert a.J_cmd == pytest.approx(b.J_cmd, rel=1e-6)
        assert a.t_stop == pytest.approx(b.t_stop, rel=1e-6)
        assert np.abs(a.x - b.x).max() <= 1e-6 * np.abs(a.x).max()
    a, b = braking_run("SDRE+ISMC", base), braking_run("SDRE+ISMC", fine)
    # the first tick outside the layer, within 3: seen 2500 against 2502 on another
    # machine's BLAS kernels, and 2 apart here under load; the statuses above are equal
    assert abs(first_exit(a) - first_exit(b)) <= 3
    k = int(np.argmax(layer_radius(a) > 1))
    assert 0 < k < first_exit(a)
    scale = np.abs(a.x[:k]).max(axis=0)
    assert (np.abs(a.x[:k] - b.x[:k]).max(axis=0) <= 1e-6 * scale).all()
    assert np.abs(a.u[:k] - b.u[:k]).max() <= 1e-6 * np.abs(a.u[:k]).max()


def test_x0_is_the_seeds():
    assert x0().tolist() == [30, 0, 0, 1e-4, -0.1, -0.1, -0.1]
