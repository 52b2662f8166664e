"""The reliable SMC law (4.24): pseudo-inverse, closed loop, and the Lyapunov decrease
(4.25) as a property of the generated functions over the envelope and every split."""
from __future__ import annotations

from functools import cache

import numpy as np
import pytest
import sympy as sp
from hypothesis import Phase, assume, find, given, settings
from hypothesis import strategies as st

from vehicle_workbench.proofs.yaw.model import ENVELOPE
from vehicle_workbench.proofs.yaw.reldeg import relative_degree
from vehicle_workbench.proofs.yaw.rsmc_law import (
    all_splits,
    law_symbols,
    layer_margin,
    pinv_proof,
    rsmc_law,
    sliding_proof,
)
from vehicle_workbench.sim.yaw.functions import yaw_functions
from vehicle_workbench.sim.yaw.rsmc_control import (
    SlidingCase,
    build_case,
    evaluate_case,
    seed_gains,
)

RHO = 7.0
#: search settings for ``find``: generation only (the first hit is a concrete, replayable
#: counterexample; shrinking a 30-float case would cost seconds for no extra evidence)
SEARCH = settings(max_examples=500, phases=[Phase.generate], database=None)
SPLITS = all_splits()
EPS = seed_gains()["epsilon"]


def test_there_are_fifteen_splits_with_a_healthy_actuator():
    assert len(SPLITS) == 15 and all(1 <= len(h) <= 4 for h in SPLITS)


@pytest.mark.parametrize("healthy", SPLITS, ids=str)
def test_pinv_identity_and_penrose_conditions(healthy):
    proof = pinv_proof(healthy)
    assert proof["identity"] == 0
    assert all(proof[f"penrose_{k}"].is_zero_matrix for k in range(1, 5))
    assert rsmc_law(healthy).closed_loop == 0


@given(g=st.lists(st.floats(-2, 2), min_size=4, max_size=4), split=st.sampled_from(SPLITS))
def test_pinv_matches_numpy(g, split):
    G_H = np.array([g[i - 1] for i in split])[None, :]
    assume(np.abs(G_H).max() > 1e-6)  # rank 0 has no pseudo-inverse formula (see below)
    law = rsmc_law(split)
    s = law_symbols()
    values = {s[f"g_{i}"]: g[i - 1] for i in range(1, 5)}
    X = np.array(law.G_H_pinv.subs(values), dtype=float)
    assert np.allclose(X, np.linalg.pinv(G_H), rtol=1e-9, atol=1e-12)


def test_pinv_is_undefined_at_rank_zero():
    law = rsmc_law((1,))
    s = law_symbols()
    assert law.G_H_pinv.subs(s["g_1"], 0)[0, 0] in (sp.zoo, sp.nan)
    assert pinv_proof((1, 3))["gram"] == s["g_1"] ** 2 + s["g_3"] ** 2


def test_sliding_inequality_is_proved_outside_the_layer():
    proof = sliding_proof()
    assert proof.outside == (0, 0) and proof.sign_law == (0, 0)
    assert proof.outside_nonnegative and proof.inside_bound == (0, 0)
    s = law_symbols()
    assert sp.simplify(proof.ultimate_bound - s["rho"] * s["epsilon"] / (s["rho"] + s["eta"])) == 0
    assert proof.proved


_ANY_SPLIT = st.sampled_from(SPLITS)


def _cases(theta, sigma_rel, splits=_ANY_SPLIT):
    """Strategy of :class:`SlidingCase` over the envelope; Δ = θρ, |σ| = σ_rel ε."""
    env = ENVELOPE
    return st.builds(
        lambda sign, sig, **kw: build_case(yaw_functions(), sigma=sign * sig * EPS, rho=RHO,
                                           **kw),
        sign=st.sampled_from([1.0, -1.0]), sig=sigma_rel,
        V=st.floats(*env.V), beta=st.floats(-env.beta, env.beta),
        gamma=st.floats(-env.gamma, env.gamma),
        slips=st.lists(st.floats(-env.slip, env.slip), min_size=4, max_size=4),
        delta=st.floats(-env.delta, env.delta), delta_dot=st.floats(-env.delta_dot, env.delta_dot),
        healthy=splits, u_hat=st.lists(st.floats(-500, 500), min_size=4, max_size=4),
        theta=theta, d=st.floats(-1.6, 1.6),
        spread=st.lists(st.floats(-300, 300), min_size=4, max_size=4),
        gamma_dd_d=st.floats(-50, 50), e=st.floats(-1, 1))


outside = st.floats(1.0, 100.0)
within_assumption = st.floats(-1.0, 1.0)


@pytest.mark.parametrize("healthy", SPLITS, ids=str)
@given(data=st.data())
def test_lyapunov_decreases_outside_the_layer(healthy, data):
    """V = σ²/2: V̇ = σσ̇ ≤ −η|σ| for |σ| ≥ ε under Assumption 4.1 (sampled evidence)."""
    case = data.draw(_cases(within_assumption, outside, st.just(healthy)))
    ev = evaluate_case(case, yaw_functions())
    assert abs(ev.Delta) <= RHO * (1 + 1e-9)  # the strategy honours Assumption 4.1
    assert ev.margin >= -ev.tolerance


@given(case=_cases(within_assumption, st.floats(0.0, 1.0)))
def test_inside_the_layer_only_the_weaker_bound_holds(case):
    ev = evaluate_case(case, yaw_functions())
    eta, sigma = seed_gains()["eta"], abs(case.sigma)
    bound = sigma * (RHO - (RHO + eta) * sigma / EPS)
    assert case.sigma * ev.sigma_dot <= bound + ev.tolerance


def _violates(case: SlidingCase) -> bool:
    ev = evaluate_case(case, yaw_functions())
    return ev.margin < -ev.tolerance


@cache
def _counterexample_without_assumption() -> SlidingCase:
    violated = st.one_of(st.floats(1.05, 3.0), st.floats(-3.0, -1.05))
    return find(_cases(violated, outside), _violates, settings=SEARCH)


def test_property_is_not_vacuous_when_assumption_4_1_fails():
    """With |G_F ΔuF + d| > ρ hypothesis finds a state where the decrease fails; replayed."""
    case = _counterexample_without_assumption()
    ev = evaluate_case(case, yaw_functions())
    assert abs(ev.Delta) > RHO and abs(case.sigma) >= EPS
    assert ev.margin < 0
    # replay in exact arithmetic with sympy: same law and (4.23), no generated code
    assert _exact_margin(case) == pytest.approx(ev.margin, rel=1e-8, abs=1e-9)
    assert _exact_margin(case) < 0


def test_in_layer_counterexample_replays():
    """(4.25) fails inside the layer: σ = ε/2, Δ = ρ gives margin −ε(ρ+η)/4 < 0."""
    eta = seed_gains()["eta"]
    assert layer_margin(0.5, 1.0, RHO, eta, EPS) == pytest.approx(-EPS * (RHO + eta) / 4)
    fns = yaw_functions()
    case = build_case(fns, V=30.0, beta=0.01, gamma=0.3, slips=[0.02, -0.01, 0.05, 0.0],
                      delta=0.03, delta_dot=0.02, healthy=(1, 2, 3), u_hat=[0, 0, 0, 120.0],
                      theta=1.0, d=0.8, spread=[0, 0, 0, 10.0], gamma_dd_d=2.0, e=0.1,
                      sigma=EPS / 2, rho=RHO)
    ev = evaluate_case(case, fns)
    assert ev.Delta == pytest.approx(RHO)
    assert ev.margin == pytest.approx(-EPS * (RHO + eta) / 4, rel=1e-9)
    assert _exact_margin(case) == pytest.approx(ev.margin, rel=1e-9)


def test_strategies_reach_hard_cases():
    """The case strategy reaches driving and braking wheels, k = 1, and both σ signs."""
    strategy = _cases(within_assumption, outside)
    fns = yaw_functions()
    driving = find(strategy, lambda c: fns.slip(c.x).min() < -0.15, settings=SEARCH)
    braking = find(strategy, lambda c: fns.slip(c.x).max() > 0.15, settings=SEARCH)
    single = find(strategy, lambda c: len(c.healthy) == 1 and c.sigma < 0, settings=SEARCH)
    assert fns.slip(driving.x).min() < -0.15 and fns.slip(braking.x).max() > 0.15
    assert len(single.healthy) == 1


@cache
def _exact_parts():
    rd = relative_degree()
    m = rd.model
    return m, m.concrete(rd.phi), m.concrete(list(rd.G))


def _exact_margin(case: SlidingCase) -> float:
    """−η|σ| − σσ̇ with sympy: φ, G from the proofs, law (4.24), σ̇ from (4.23)."""
    m, phi, G = _exact_parts()
    state = {k: sp.Float(v, 40) for k, v in zip(m.x, case.x)}
    state |= {m.delta: sp.Float(case.delta, 40), m.delta_dot: sp.Float(case.delta_dot, 40)}
    phi_v = phi.xreplace(state).evalf(40)
    G_v = [g.xreplace(state).evalf(40) for g in G]
    s = law_symbols()
    gains = seed_gains()
    values = {s["phi"]: phi_v, s["d"]: case.d, s["gamma_dd_d"]: case.gamma_dd_d,
              s["sigma"]: case.sigma, s["rho"]: case.rho, s["eta"]: gains["eta"],
              s["epsilon"]: gains["epsilon"], s["k_2"]: gains["k_2"],
              s["e_dot"]: case.sigma - gains["k_2"] * case.e}
    for i in range(1, 5):
        values |= {s[f"g_{i}"]: G_v[i - 1], s[f"u_hat_{i}"]: case.u_hat[i - 1],
                   s[f"Delta_u_{i}"]: case.Delta_u[i - 1]}
    law = rsmc_law(case.healthy)
    u_H = [sp.N(u.subs(values), 40) for u in law.u_H]
    applied = {law.torques[i - 1]: u_H[law.healthy.index(i)] for i in law.healthy}
    applied |= {law.torques[i - 1]: case.u_hat[i - 1] + case.Delta_u[i - 1] for i in law.faulty}
    sigma_dot = sp.N(law.sigma_dot.subs(values).subs(applied), 40)
    return float(-gains["eta"] * abs(case.sigma) - case.sigma * sigma_dot)
