"""M, M21, det(M12), the δ = 0 construction, the PBH families, and the numeric oracles
(numpy rank of M, python-control's ctrb) at sampled states, including near the slope
zeros."""
from __future__ import annotations

import functools

import control
import numpy as np
import pytest
import sympy as sp
from hypothesis import find, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from vehicle_workbench.proofs.braking.chord_slope import slip_symbol, slope_function
from vehicle_workbench.proofs.braking.controllability import (
    chapter3_symbolic,
    m_structure,
    seed_bracket_delta0,
    uncontrollable_families,
)
from vehicle_workbench.proofs.braking.friction import NUMPY_FUNCTIONS
from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols
from vehicle_workbench.sim.braking.functions import braking_functions

S = braking_symbols()
LAM_STAR = 0.15


@functools.cache
def _slope(friction: str):
    return sp.lambdify((slip_symbol(), braking_model().states[0]), slope_function(friction),
                       [NUMPY_FUNCTIONS, "numpy"])


def lambda_zero(friction: str, speed: float) -> float:
    """Float zero of the chord slope (the oracle side: no arb)."""
    f = _slope(friction)
    return brentq(lambda lam: float(f(lam, speed)), 0.0, 1.0, xtol=1e-15)


@st.composite
def near_slope_zero(draw, friction: str = "lambda_v"):
    """A state with one, two or three wheels within 10^-k (k in [3, 10]) of the chord
    slope's zero lambda_0(V_x), the others anywhere in [0, 1]."""
    vx = draw(st.floats(0.5, 35))
    lam0 = lambda_zero(friction, vx)
    wheels = draw(st.sets(st.integers(0, 2), min_size=1))
    slips = [draw(st.floats(0, 1)) for _ in range(3)]
    for k in wheels:
        offset = draw(st.sampled_from([-1, 1])) * 10.0 ** -draw(st.integers(3, 10))
        slips[k] = lam0 + offset
    delta = draw(steering())
    return np.array([vx, draw(st.floats(-2, 2)), draw(st.floats(-1, 1)), delta,
                     *(s - LAM_STAR for s in slips)])


def steering():
    """delta exactly 0 (where the seed's det vanishes) or at least 1e-6 from it (so a
    float rank can resolve sin(delta))."""
    away = st.floats(1e-6, 0.2).flatmap(lambda d: st.sampled_from([d, -d]))
    return st.one_of(st.just(0.0), away)


@st.composite
def envelope_states(draw):
    vx, delta = draw(st.floats(0.5, 35)), draw(steering())
    slips = [draw(st.floats(0, 1)) - LAM_STAR for _ in range(3)]
    return np.array([vx, draw(st.floats(-2, 2)), draw(st.floats(-1, 1)), delta, *slips])


def test_strategy_reaches_the_slope_zeros():
    fn = braking_functions("lambda_v", "chord")

    def min_rel_slope(x):
        loads = np.array([float(braking_parameters()[S[f"F_z{w}"]]) for w in ("f", "rr", "rl")])
        return np.abs(fn.slopes(x) / loads).min()
    hit = find(near_slope_zero(), lambda x: min_rel_slope(x) < 1e-9,
               settings=settings(database=None, max_examples=200))
    assert min_rel_slope(hit) < 1e-9
    two = find(near_slope_zero(), lambda x: np.sort(np.abs(fn.slopes(x)))[1] < 1e-3,
               settings=settings(database=None, max_examples=300))
    assert np.sort(np.abs(fn.slopes(two)))[1] < 1e-3


def test_zero_block_m21_and_the_seed_det():
    st_ = m_structure("lambda_v", "chord")
    model = braking_model()
    Vx, delta = model.states[0], model.states[3]
    assert st_.zero_block.is_zero_matrix
    k = S["R_w"] / (S["J_w"] * Vx)
    assert st_.M21 == sp.diag(1 / S["tau"], k, k, k)
    seed = (-2 * sp.Mul(*model.E) * S["R_w"] ** 3 * S["l_3"] * sp.sin(delta)
            / (S["J_w"] ** 3 * S["J_v"] * S["m"] ** 2 * Vx ** 3))
    assert sp.cancel(st_.det_M12 - seed) == 0


def test_delta0_construction_is_not_the_seeds_bracket():
    d0 = chapter3_symbolic("lambda_v", "chord").delta0
    model = braking_model()
    E1, E2, E3 = model.E
    assert d0.slopes == (E2, E3) and not d0.det_at_zero.has(E1)
    assert not d0.det_at_zero.has(*model.states[4:])
    bracket = seed_bracket_delta0()
    assert sp.cancel(d0.det_at_zero / bracket).has(E1)  # not proportional
    locked = {e: 1 - S["lambda_star"] for e in model.states[4:]}
    assert sp.simplify(bracket.xreplace(locked)) == 0  # the seed's bracket at all-locked
    speed = sp.lambdify(model.states[0], d0.speed_factor.xreplace(braking_parameters()))
    assert min(speed(v) for v in np.linspace(0.5, 35, 200)) > 0


def test_four_constructions_factor_into_slopes_and_delta():
    dets = chapter3_symbolic("lambda_v", "chord").determinants
    E1, E2, E3 = braking_model().E
    delta = braking_model().states[3]
    assert dets["delta_S"].has(E1, E2, E3, sp.sin(delta))
    assert dets["T_f"].has(E2, E3, sp.cos(delta)) and not dets["T_f"].has(E1)
    assert not dets["T_rr"].has(E2, delta) and not dets["T_rl"].has(E3, delta)


@pytest.mark.parametrize("friction", ["lambda_v", "v"])
def test_pbh_families_are_exact(friction):
    fams = uncontrollable_families(friction, "chord")
    assert {f.name for f in fams} == {"E1=E2=0", "E1=E3=0", "E2=E3=0", "E1=E2=E3=0"}
    for fam in fams:
        assert fam.residual.is_zero_matrix
        assert fam.w[0, 3:].is_zero_matrix  # w^T G1 = 0 needs support on V_x, V_y, gamma
    stable = {f.name: f.stabilizable for f in fams}
    assert stable == {"E1=E2=0": False, "E1=E3=0": False, "E2=E3=0": True, "E1=E2=E3=0": False}


def _numeric_M(fn, x):
    A, G = fn.pair(x)
    return np.hstack([G, (A @ G)[:, 1:4]])


def _scaled_ctrb(A, B):
    """ctrb with every block A^k B scaled to unit norm (the rank is unchanged)."""
    C = control.ctrb(A, B)
    m = B.shape[1]
    return np.hstack([C[:, k:k + m] / np.linalg.norm(C[:, k:k + m])
                      for k in range(0, C.shape[1], m)])


def ctrb_rank_of(A, B, rtol=1e-8) -> int:
    s = np.linalg.svd(_scaled_ctrb(A, B), compute_uv=False)
    return int((s > rtol * s[0]).sum())


def ctrb_rank(fn, x, rtol=1e-8) -> int:
    return ctrb_rank_of(*fn.pair(x), rtol=rtol)


@pytest.fixture(scope="module")
def det_closed_form():
    """The symbolic verdict: det(M) = det(M12) det(M21), generated from the proof."""
    model = braking_model("lambda_v", "chord")
    st_ = m_structure("lambda_v", "chord")
    expr = model.explicit(st_.det_M12 * st_.M21.det()).xreplace(braking_parameters())
    return sp.lambdify([model.states], expr, [NUMPY_FUNCTIONS, "numpy"])


@settings(max_examples=40)
@given(x=st.one_of(envelope_states(), near_slope_zero()))
def test_numeric_rank_of_M_and_ctrb_agree_with_the_symbolic_verdict(det_closed_form, x):
    fn = braking_functions("lambda_v", "chord")
    M = _numeric_M(fn, x)
    symbolic = float(det_closed_form(x))
    hadamard = np.prod(np.linalg.norm(M, axis=0))
    assert np.linalg.det(M) == pytest.approx(symbolic, rel=1e-6, abs=1e-13 * hadamard)
    # the symbolic verdict of the seed's M: singular iff det(M12) = 0 (delta = 0 or a
    # slope exactly at its zero)
    assert (np.linalg.matrix_rank(M) == 7) == (symbolic != 0)
    # PBH: controllable wherever two slopes are nonzero, whatever det(M12) says.  A
    # float rank resolves that only when the second-smallest slope is not tiny: with two
    # or three slopes below 1e-4 (relative) the state is within 1e-4 of the
    # uncontrollable families, and rank(tol) says nothing either way.
    loads = np.array([float(braking_parameters()[S[f"F_z{w}"]]) for w in ("f", "rr", "rl")])
    second = np.sort(np.abs(fn.slopes(x)) / loads)[1]
    assert second > 0
    if second > 1e-4:
        assert ctrb_rank(fn, x) == 7


def test_controllable_where_the_seeds_det_vanishes():
    """delta = 0, or one slope at its zero: det(M12) = 0 but (A1, G1) is controllable."""
    fn = braking_functions("lambda_v", "chord")
    lam0 = lambda_zero("lambda_v", 30.0)
    for x in ([30, 0, 0, 0.0, 0, 0, 0], [30, 0, 0, 0.1, lam0 - LAM_STAR, 0, 0]):
        x = np.array(x, dtype=float)
        s = np.linalg.svd(_numeric_M(fn, x), compute_uv=False)
        assert s[-1] < 1e-12 * s[0]  # M is singular ...
        assert ctrb_rank(fn, x) == 7  # ... the pair is not


def test_uncontrollable_at_the_target_slip_at_v_critical():
    """Every wheel at lambda*, straight, at V_c: ctrb loses rank, CARE has no
    stabilizing solution (the uncontrollable mode is at 0)."""
    from vehicle_workbench.proofs.braking.friction import v_critical
    from vehicle_workbench.proofs.braking.parameters import seed_weights

    vc = float(v_critical().xreplace(braking_parameters()))
    fn = braking_functions("lambda_v", "chord")
    x = np.array([vc, 0, 0, 0, 0, 0, 0.0])
    assert ctrb_rank(fn, x) == 6
    # bias = augment: e8 is never controllable (its B row is 0, its mode -k1 is stable);
    # here the V_x mode is lost as well
    assert ctrb_rank_of(*fn.pair(np.r_[x, 1.0], "augment")) == 6
    A, B = fn.pair(x)
    assert np.abs(A[0]).max() < 1e-12 * np.abs(A).max()  # the V_x row vanishes
    Q, R = (np.array(m, dtype=float) for m in seed_weights())
    # sampled evidence: the Riccati solver has no stabilizing solution to give.  Which
    # way it says so depends on the BLAS kernels (seen: a blown-up P on one machine,
    # SlycotArithmeticError on another); both mean the same
    try:
        P, poles, _ = control.care(A, B, Q, R)
    except ArithmeticError:  # slycot's SlycotArithmeticError is one
        pass
    else:
        assert max(poles.real) > -1e-12 and np.linalg.eigvalsh(P).max() > 1e12  # blows up
    secant = braking_functions("lambda_v", "secant")
    assert ctrb_rank(secant, x) == 7
    assert ctrb_rank_of(*secant.pair(np.r_[x, 1.0], "augment")) == 7
    P, poles, _ = control.care(*secant.pair(x), Q, R)
    assert max(poles.real) < -1e-5 and 0 < np.linalg.eigvalsh((P + P.T) / 2).min()
