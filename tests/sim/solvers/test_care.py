"""The one CARE of the workbench (vehicle_workbench.sim.solvers.care): verified, with a
fallback backend, and the float Hurwitz test beside the exact one."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from vehicle_workbench.proofs.controllability import is_hurwitz
from vehicle_workbench.sim.solvers import (
    CareSolution,
    RiccatiFailure,
    _riccati,
    care,
    care_residual,
    hurwitz_abscissa,
)

A2 = np.array([[0.0, 1.0], [0.0, 0.0]])
B2 = np.array([[0.0], [1.0]])
Q2, R2 = np.eye(2), np.eye(1)


def _verified(sol: CareSolution, A, B, Q, R) -> bool:
    P = sol.P
    closed = A - B @ np.linalg.solve(R, B.T @ P)
    return (care_residual(A, B, Q, R, P) <= 1e-10 and np.array_equal(P, P.T)
            and np.linalg.eigvalsh(P).min() >= 0 and hurwitz_abscissa(closed) < 0
            and sol.abscissa == hurwitz_abscissa(closed))


def test_care_solves_the_riccati_equation_with_the_first_backend():
    sol = care(A2, B2, Q2, R2)
    assert isinstance(sol, CareSolution) and sol.solver == "slycot"
    assert _verified(sol, A2, B2, Q2, R2)
    # A'P + PA - P B R^-1 B' P + Q = 0 for the known solution of the double integrator
    assert np.allclose(sol.P, [[3 ** 0.5, 1.0], [1.0, 3 ** 0.5]], atol=1e-12)


def test_a_raising_first_backend_falls_back_to_scipy(monkeypatch):
    def broken(A, B, Q, R):
        raise np.linalg.LinAlgError("planted failure")
    monkeypatch.setitem(_riccati._BACKENDS, "slycot", broken)
    sol = care(A2, B2, Q2, R2)
    assert sol.solver == "scipy" and _verified(sol, A2, B2, Q2, R2)


def test_a_wrong_answer_of_the_first_backend_is_rejected(monkeypatch):
    """The anti-stabilizing solution solves the CARE exactly (Newton cannot polish it
    away: it is a fixed point) but its closed loop is anti-Hurwitz: verification rejects
    it and scipy answers."""
    A = np.array([[1.0, 2.0], [0.0, -1.0]])
    B = np.array([[0.0], [1.0]])
    anti = -scipy.linalg.solve_continuous_are(-A, B, Q2, R2)   # P(A) = -P_stab(-A)
    assert care_residual(A, B, Q2, R2, anti) < 1e-12
    monkeypatch.setitem(_riccati._BACKENDS, "slycot", lambda A, B, Q, R: anti)
    sol = care(A, B, Q2, R2)
    assert sol.solver == "scipy" and _verified(sol, A, B, Q2, R2)
    assert not np.allclose(sol.P, anti)


def test_a_wrongly_shaped_answer_is_a_reason_to_try_the_next(monkeypatch):
    monkeypatch.setitem(_riccati._BACKENDS, "slycot", lambda A, B, Q, R: np.eye(3))
    assert care(A2, B2, Q2, R2).solver == "scipy"


def test_no_verified_answer_raises_with_both_reasons(monkeypatch):
    # (A, B) with an uncontrollable unstable mode: no stabilizing solution exists
    A, B = np.diag([1.0, -1.0]), np.array([[0.0], [1.0]])
    with pytest.raises(RiccatiFailure) as info:
        care(A, B, Q2, R2)
    assert "slycot" in str(info.value) and "scipy" in str(info.value)
    monkeypatch.setitem(_riccati._BACKENDS, "scipy", lambda A, B, Q, R: -np.eye(2))
    with pytest.raises(RiccatiFailure, match="scipy .*polished"):
        care(A, B, Q2, R2)


def test_semidefiniteness_check():
    assert _riccati._not_semidefinite(np.diag([2.0, 1e-12])) == ""
    assert _riccati._not_semidefinite(np.zeros((2, 2))) == ""
    assert "semidefinite" in _riccati._not_semidefinite(np.diag([2.0, -1e-3]))
    assert "symmetric" in _riccati._not_semidefinite(np.array([[1.0, 0.5], [0.0, 1.0]]))


def test_hurwitz_abscissa_is_the_largest_real_part():
    assert hurwitz_abscissa(np.diag([-1.0, -3.0])) == -1.0
    assert hurwitz_abscissa(np.array([[-2.0, 1.0], [-1.0, -2.0]])) == pytest.approx(-2.0)
    assert np.isnan(hurwitz_abscissa(np.array([[np.nan, 0.0], [0.0, -1.0]])))
    assert hurwitz_abscissa(np.zeros((0, 0))) == -np.inf


ENTRIES = st.floats(-4, 4, allow_nan=False).map(lambda v: round(v, 2))


@given(M=arrays(float, st.integers(1, 5).map(lambda n: (n, n)), elements=ENTRIES),
       shift=st.floats(-2, 2).map(lambda v: round(v, 2)))
def test_the_exact_and_the_float_hurwitz_tests_agree(M, shift):
    """Exact Routh-Hurwitz on the float entries and the float abscissa agree wherever
    the abscissa is not within rounding of 0."""
    M = M - shift * np.eye(len(M))
    alpha = hurwitz_abscissa(M)
    scale = max(1.0, float(np.abs(M).max()))
    if abs(alpha) > 1e-6 * scale:
        assert is_hurwitz(M) == (alpha < 0)


@given(st.lists(st.floats(-5, -0.1).map(lambda v: round(v, 1)), min_size=1, max_size=5),
       st.integers(0, 1000))
def test_a_matrix_with_known_negative_spectrum_is_hurwitz_both_ways(eigs, seed):
    rng = np.random.default_rng(seed)
    T = np.triu(rng.integers(-3, 4, (len(eigs), len(eigs))).astype(float), 1)
    M = np.diag(eigs) + T                     # triangular: the eigenvalues are eigs
    assert hurwitz_abscissa(M) < 0 and is_hurwitz(M)
    M[-1, -1] = 0.0                           # an eigenvalue at 0 exactly
    assert not is_hurwitz(M) and not hurwitz_abscissa(M) < 0
