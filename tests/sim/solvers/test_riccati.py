"""The fast SDRE solve: Lyapunov solver, warm-started Newton–Kleinman, verified fallback."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from vehicle_workbench.proofs.braking.friction import v_critical
from vehicle_workbench.proofs.braking.parameters import braking_parameters
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig, sdc_pair, simulate, weights, x0
from vehicle_workbench.sim.braking.loop_functions import loop_functions
from vehicle_workbench.sim.solvers import (
    NewtonKleinmanCare,
    RiccatiFailure,
    care,
    care_residual,
    hurwitz_abscissa,
    lyap,
    newton_kleinman,
)

FINITE = st.floats(-3, 3, allow_nan=False)


@settings(max_examples=40)
@given(M=arrays(float, (7, 7), elements=FINITE), C=arrays(float, (7, 7), elements=FINITE),
       shift=st.floats(0.1, 5))
def test_lyap_matches_scipy(M, C, shift):
    Ac = M - (np.abs(np.linalg.eigvals(M).real).max() + shift) * np.eye(7)   # Hurwitz
    C = C + C.T
    X = lyap(Ac, C)
    ref = scipy.linalg.solve_continuous_lyapunov(Ac.T, -C)
    assert np.allclose(X, X.T)
    assert np.abs(X - ref).max() <= 1e-8 * max(1.0, np.abs(ref).max())
    assert np.abs(Ac.T @ X + X @ Ac + C).max() <= 1e-9 * max(1.0, np.abs(X).max())


def _trajectory_pairs(n=200, bias="cancel"):
    run = simulate("SDRE0", BrakingConfig(t_end=n * 1e-3, bias=bias))
    lf = loop_functions()
    return [sdc_pair(lf, x, t, bias)[:2] for t, x in zip(run.t, run.x)]


@pytest.mark.parametrize("bias", ["cancel", "augment"])
def test_warm_started_nk_matches_scipy_along_a_trajectory(bias):
    Q, R = weights()
    pairs = _trajectory_pairs(150, bias)
    n = pairs[0][0].shape[0]
    Qc = np.zeros((n, n))
    Qc[:7, :7] = Q
    solver = NewtonKleinmanCare(Qc, R)
    for A, B in pairs:
        P = solver.solve(A, B)
        ref = scipy.linalg.solve_continuous_are(A, B, Qc, R)
        assert np.abs(P - ref).max() <= 1e-7 * np.abs(ref).max()
        assert care_residual(A, B, Qc, R, P) <= solver.rtol
        assert hurwitz_abscissa(A - B @ np.linalg.solve(R, B.T @ P)) < 0
    assert solver.stats.full_solves == 1 and solver.stats.fallbacks == 0
    assert solver.stats.nk_solves == len(pairs) - 1
    # warm started from the extrapolated P, Newton needs at most 3 Lyapunov solves per
    # tick even in the initial slip transient
    assert solver.stats.max_iterations <= 3


def test_a_bad_warm_start_falls_back_and_is_counted():
    Q, R = weights()
    (A, B), *_ = _trajectory_pairs(1)
    solver = NewtonKleinmanCare(Q, R)
    solver.P = -1e6 * np.eye(7)            # a destabilizing gain: NK cannot be trusted
    P = solver.solve(A, B)
    assert solver.stats.fallbacks == 1 and solver.stats.full_solves == 1
    step, why = solver.stats.fallback_log[0]
    assert step == 0 and why
    assert care_residual(A, B, Q, R, P) <= solver.rtol


def _singular_state():
    """V_c with every slip at lambda* and delta = gamma = V_y = 0: the chord pair has the
    uncontrollable eigenvalue 0 (issue 3, C3.stabilizable)."""
    vc = float(v_critical().xreplace(braking_parameters()))
    return np.array([vc, 0, 0, 0, 0, 0, 0])


def test_unstabilizable_pair_raises_and_the_run_records_it():
    Q, R = weights()
    A, B, _, _ = sdc_pair(loop_functions(), _singular_state(), 0.0, "cancel")
    with pytest.raises(RiccatiFailure):
        care(A, B, Q, R)
    run = simulate("SDRE0", BrakingConfig(e1_0=tuple(_singular_state()), t_end=0.01))
    assert run.stop.kind == "riccati" and run.stop.t == 0.0
    assert run.stop.state[0] == pytest.approx(_singular_state()[0])
    assert "slycot" in run.stop.message and "scipy" in run.stop.message
    assert len(run.t) == 0 and not run.stop.ok


def test_secant_pair_at_the_same_state_is_solved():
    Q, R = weights()
    A, B, _, _ = sdc_pair(loop_functions("lambda_v", "secant"), _singular_state(), 0.0, "cancel")
    P, _, top = care(A, B, Q, R)
    assert top < 0 and care_residual(A, B, Q, R, P) <= 1e-10


def test_newton_kleinman_reports_non_convergence():
    Q, R = weights()
    A, B, _, _ = sdc_pair(loop_functions(), x0(), 0.0, "cancel")
    P0 = scipy.linalg.solve_continuous_are(A, B, Q, R)
    P, why, it, _ = newton_kleinman(A, B, Q, R, 3 * P0, rtol=1e-30, max_iter=2)
    assert P is None and it == 2 and "no convergence" in why
