"""C3.reaching: the symbolic proof, the seed's premises, and the margin at drawn states
with the generated model; a gain below the formula fails at a state hypothesis finds."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import find, given, reject, settings
from hypothesis import strategies as st

from vehicle_workbench.proofs.braking.ismc_reaching import (
    gain_expr,
    ismc_parameters,
    ismc_symbols,
    reaching_proof,
    seed_premises,
)
from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import braking_parameters
from vehicle_workbench.sim.braking.closed_loop import sdre_u0
from vehicle_workbench.sim.braking.functions import braking_functions
from vehicle_workbench.sim.braking.ismc import (
    ismc_law,
    reaching_margin,
    sigma_dot,
    worst_case_uncertainty,
)
from vehicle_workbench.sim.solvers._riccati import RiccatiFailure

UNIT = st.floats(-1, 1)


def test_the_proof_is_complete():
    proof = reaching_proof()
    assert proof.proved
    assert proof.sigma_dot_residual.is_zero_matrix
    assert sp.simplify(proof.det_DsG1.subs(ismc_symbols()["c"], 0)) != 0


def test_the_seeds_premises_hold_decoupled_and_fail_coupled():
    assert seed_premises(0).holds
    coupled = seed_premises(sp.Rational(1, 2))
    assert coupled.p1 and coupled.p2 and not coupled.p3
    assert coupled.max_Ds_d == sp.sqrt(6) / 4


@st.composite
def reaching_points(draw, c: float = 0.0, adversarial: bool | None = None):
    """(e1, sigma, u0, dG, d) inside the premises: e1 in the envelope, u0 = the SDRE's
    control there, ||w|| > eps, ||dG|| <= kappa, ||Ds d|| <= rho_d; with ``adversarial``
    (drawn when None) w along -u0 and dG, d at their worst case (where the bound is tight)."""
    law = ismc_law(c)
    x = np.array([draw(st.floats(0.5, 35)), draw(st.floats(-2, 2)), draw(st.floats(-1, 1)),
                  draw(st.floats(-0.2, 0.2)), *(draw(st.floats(0, 1)) - 0.15 for _ in range(3))])
    try:
        u0 = sdre_u0(x)
    except RiccatiFailure:  # no verified stabilizing SDRE at this state
        reject()
    G1s = braking_functions().G1(x)[3:7]
    M = law.DsG1(G1s)
    adversarial = draw(st.booleans()) if adversarial is None else adversarial
    w = -u0 if adversarial else np.array([draw(UNIT) for _ in range(4)])
    if np.linalg.norm(w) < 1e-6:
        w = np.ones(4)
    w = w / np.linalg.norm(w) * 5e-3 * draw(st.floats(1.001, 100))
    sigma = np.linalg.solve(M.T, w)
    if adversarial:
        dG, d = worst_case_uncertainty(w, u0, G1s, law)
    else:
        dG = np.array([[draw(UNIT) for _ in range(4)] for _ in range(4)])
        dG *= law.kappa * draw(st.floats(0, 1)) / max(np.linalg.norm(dG, 2), 1e-300)
        d = np.array([draw(UNIT) for _ in range(7)])
        d *= law.rho_d * draw(st.floats(0, 1)) / max(np.linalg.norm(law.Ds @ d), 1e-300)
    return x, sigma, u0, dG, d


def _premises_hold(law, dG, d) -> bool:
    return (np.linalg.norm(dG, 2) <= law.kappa * (1 + 1e-12)
            and np.linalg.norm(law.Ds @ d) <= law.rho_d * (1 + 1e-12))


@settings(max_examples=40)
@given(point=reaching_points())
def test_reaching_condition_holds_at_drawn_states(point):
    x, sigma, u0, dG, d = point
    law = ismc_law(0.0)
    assert _premises_hold(law, dG, d)
    margin, nw = reaching_margin(braking_functions(), x, sigma, u0, dG, d, law)
    rho = law.gain(u0, braking_functions().G1(x)[3:7])
    assert margin >= -1e-9 * rho * nw


@settings(max_examples=10)
@given(point=reaching_points(adversarial=True))
def test_strategy_reaches_the_tight_case(point):
    """At the adversarial draws the margin is at most rho_d N ||w||: the worst-case terms
    of the proof are attained (the strategy does reach the hard cases)."""
    x, sigma, u0, dG, d = point
    law = ismc_law(0.0)
    G1s = braking_functions().G1(x)[3:7]
    N = np.linalg.norm(np.linalg.inv(law.DsG1(G1s)), 2)
    margin, nw = reaching_margin(braking_functions(), x, sigma, u0, dG, d, law)
    assert -1e-9 <= margin / nw <= law.rho_d * N * (1 + 1e-9)


def _low_gain_margin(point) -> float:
    """The margin with rho lowered by rho_g/(1 - kappa) (the formula without its reaching
    term), per unit ||w||."""
    x, sigma, u0, dG, d = point
    law = ismc_law(0.0)
    rho = law.gain(u0, braking_functions().G1(x)[3:7]) - law.rho_g / (1 - law.kappa)
    margin, nw = reaching_margin(braking_functions(), x, sigma, u0, dG, d, law, rho=rho)
    return margin / nw


def test_a_gain_below_the_formula_fails_and_the_state_replays():
    point = find(reaching_points(), lambda p: _low_gain_margin(p) < -1.0,
                 settings=settings(max_examples=200, database=None, derandomize=True))
    x, sigma, u0, dG, d = point
    law = ismc_law(0.0)
    assert _premises_hold(law, dG, d)
    # replay: the same concrete state fails the reduced gain and passes the formula's
    assert _low_gain_margin((x.copy(), sigma.copy(), u0, dG.copy(), d.copy())) < -1.0
    margin, nw = reaching_margin(braking_functions(), x, sigma, u0, dG, d, law)
    assert margin >= -1e-9 * nw * law.gain(u0, braking_functions().G1(x)[3:7])


@settings(max_examples=8)
@given(point=reaching_points())
def test_numeric_sigma_dot_is_the_proved_one(point):
    """vehicle_workbench.sim.braking.ismc.sigma_dot (generated f1, G1) equals the derived sympy
    expression."""
    x, sigma, u0, dG, d = point
    law = ismc_law(0.0)
    u1 = law.u1(law.DsG1(braking_functions().G1(x)[3:7]).T @ sigma, 100.0, 5e-3)
    numeric = sigma_dot(braking_functions(), x, u0, u1, dG, d, law)
    proof = reaching_proof()
    model = braking_model()
    names = {str(s): s for s in proof.sigma_dot.free_symbols}
    sub = {**braking_parameters(), ismc_symbols()["c"]: 0,
           **dict(zip(model.states, map(sp.Float, x)))}
    for i in range(4):
        sub[names[f"u0_{i + 1}"]], sub[names[f"u1_{i + 1}"]] = u0[i], u1[i]
        for j in range(4):
            if f"dG_{i + 1}{j + 1}" in names:
                sub[names[f"dG_{i + 1}{j + 1}"]] = dG[i, j]
    for k in range(7):
        if f"d_{k + 1}" in names:
            sub[names[f"d_{k + 1}"]] = d[k]
    symbolic = np.array([float(e.xreplace(sub)) for e in proof.sigma_dot])
    assert np.allclose(numeric, symbolic, rtol=1e-10, atol=1e-12)


def test_generated_gain_is_the_proved_formula():
    s = ismc_symbols()
    law = ismc_law(0.0)
    expr = gain_expr().xreplace(ismc_parameters())
    for nu0, N in [(0.0, 30.0), (651.5, 81.0), (1e4, 300.0)]:
        u0 = np.array([nu0, 0, 0, 0])
        value = float(expr.subs({s["norm_u0"]: nu0, s["N"]: N}))
        assert law.gain(u0, None, N) == pytest.approx(value, rel=1e-14)
