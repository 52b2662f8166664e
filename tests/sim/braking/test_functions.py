"""The generated numeric f1, G1, A1, b agree with each other and with sympy."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import braking_parameters
from vehicle_workbench.sim.braking.functions import (
    PARAMETER_NAMES,
    braking_functions,
    seed_parameters,
)

OPTIONS = [(f, s) for f in ("lambda_v", "v") for s in ("chord", "secant")]


@st.composite
def states(draw, near_zero_slip: bool = False):
    """States of the envelope (|V_y| <= 2, |gamma| <= 1); optionally a slip error within
    1e-9 of 0 (the removable singularity of the chord slope) or lambda near 0."""
    vx = draw(st.floats(0.5, 35))
    vy, gamma = draw(st.floats(-2, 2)), draw(st.floats(-1, 1))
    delta = draw(st.floats(-0.2, 0.2))
    slips = [draw(st.floats(0, 1)) - 0.15 for _ in range(3)]
    if near_zero_slip:
        k = draw(st.integers(0, 2))
        slips[k] = draw(st.sampled_from([0.0, -0.15])) + draw(st.floats(-1e-9, 1e-9))
        slips[k] = max(slips[k], -0.15)
    return np.array([vx, vy, gamma, delta, *slips])


def _sympy_value(matrix: sp.Matrix, model, state) -> np.ndarray:
    sub = dict(zip(model.states, (sp.Float(v, 30) for v in state)))
    out = matrix.xreplace(dict(braking_parameters())).xreplace(sub).evalf(20)
    return np.array(out.tolist(), dtype=float)


@pytest.mark.parametrize("friction, force", OPTIONS)
@settings(max_examples=15)
@given(x=st.one_of(states(), states(near_zero_slip=True)))
def test_generated_functions_match_sympy(friction, force, x):
    fn, model = braking_functions(friction, force), braking_model(friction, force)
    for name in ("f1", "A1", "b", "G1"):
        numeric = getattr(fn, name)(x)
        reference = _sympy_value(getattr(model, name), model, x).reshape(numeric.shape)
        assert np.allclose(numeric, reference, rtol=1e-10, atol=1e-9), name


@pytest.mark.parametrize("friction, force", OPTIONS)
@given(x=st.one_of(states(), states(near_zero_slip=True)))
def test_generated_factorisation_reproduces_the_drift(friction, force, x):
    fn = braking_functions(friction, force)
    with np.errstate(divide="raise", invalid="raise", over="raise"):
        A1, b, f1 = fn.A1(x), fn.b(x), fn.f1(x)
    scale = np.abs(A1).max() * np.abs(x).max() + np.abs(b).max()
    assert np.abs(A1 @ x + b - f1).max() <= 1e-13 * scale
    u = np.array([0.01, 100.0, 200.0, 50.0])
    assert np.allclose(fn.rhs(0.0, x, u), f1 + fn.G1(x) @ u, rtol=1e-14, atol=0)
    A, B = fn.pair(np.r_[x, 0.7], "augment")
    assert np.allclose(A @ np.r_[x, 0.7], np.r_[f1, -1e-3 * 0.7], rtol=1e-12, atol=1e-9)
    assert np.array_equal(B[:7], fn.G1(x)) and not B[7].any()


def test_removable_singularity_is_continuous():
    fn = braking_functions("lambda_v", "chord")
    base = np.array([20.0, 0.1, 0.05, 0.01, 0.0, 0.0, 0.0])
    A0 = fn.A1(base)
    assert np.isfinite(A0).all()
    for eps in (1e-12, -1e-12, 1e-7):
        shifted = base.copy()
        shifted[4:] = eps
        assert np.allclose(fn.A1(shifted), A0, rtol=1e-5, atol=1e-6)


def test_parameters_are_keyed_and_a_missing_one_raises():
    fn = braking_functions()
    values = seed_parameters()
    assert tuple(values) == PARAMETER_NAMES and np.array_equal(fn.pack(values), fn.default)
    heavier = dict(values, m=2 * values["m"])
    x = np.array([30, 0, 0, 0, 0, 0, 0.0])
    # the loads are computed from m, so straight-line braking decelerates at mu g
    # whatever the mass: a parameter really flows through the derived loads
    assert fn.f1(x, fn.pack(heavier))[0] == pytest.approx(fn.f1(x)[0], rel=1e-12)
    with pytest.raises(KeyError, match="missing"):
        fn.pack({k: v for k, v in values.items() if k != "J_w"})
    with pytest.raises(KeyError, match="unknown"):
        fn.pack(dict(values, mass=1.0))
    with pytest.raises(ValueError):
        fn.f1(x, np.ones(3))
