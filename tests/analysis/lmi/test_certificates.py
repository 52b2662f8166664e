"""LMI certificates against known answers (vehicle_workbench.analysis.lmi._certificates)."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.checks.c4_lmi import beta_peak
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.analysis.lmi import _certificates as lmi
from vehicle_workbench.proofs.options import default_interpretation


@settings(max_examples=10)
@given(st.lists(st.lists(st.floats(0.2, 5), min_size=3, max_size=3), min_size=1, max_size=6))
def test_hurwitz_diagonal_family_has_a_common_p(rates):
    mats = [-np.diag(r) for r in rates]
    res = lmi.common_lyapunov(mats)
    assert res.status == "feasible"
    # oracle: P = I gives decay min rate; the best common decay is exactly that
    assert res.alpha == pytest.approx(min(min(r) for r in rates), rel=1e-4, abs=1e-6)
    for A in mats:
        assert np.linalg.eigvalsh(A.T @ res.P + res.P @ A + 2 * res.alpha * res.P).max() <= 1e-6


def test_classic_pair_without_common_quadratic_lyapunov_function():
    A1 = np.array([[-1.0, 10.0], [0.0, -1.0]])
    A2 = A1.T
    # both Hurwitz, yet (A1 + A2)/2 has eigenvalue +4: no common P can exist
    assert np.linalg.eigvals(A1).real.max() < 0 and np.linalg.eigvals(A2).real.max() < 0
    assert np.linalg.eigvals((A1 + A2) / 2).real.max() > 0
    assert lmi.common_lyapunov([A1, A2]).status == "infeasible"
    assert lmi.common_lyapunov([A1]).status == "feasible"


def test_unstable_member_is_infeasible_not_a_crash():
    res = lmi.common_lyapunov([np.eye(2)])
    assert res.status == "infeasible" and "not Hurwitz" in res.detail


@given(st.floats(0.1, 10), st.floats(-10, 10).filter(lambda b: abs(b) > 1e-3),
       st.floats(0.01, 2))
@settings(max_examples=8)
def test_scalar_peak_bound_is_the_closed_form(a, b, w):
    res = lmi.peak_bound(np.array([[-a]]), np.array([[b]]), np.array([[1.0]]), w)
    assert res.bound == pytest.approx(abs(b) * w / a, rel=1e-4)


def test_stabilizability_margin_degrades_gracefully():
    A = np.array([[-0.5, 0.0], [0.0, -2.0]])
    margins = [lmi.stabilizability_margin(A, np.array([[eps], [1.0]])).alpha
               for eps in (0.0, 1e-3, 1e-1, 1.0)]
    # uncontrollable stable mode at -0.5: the margin is its decay rate, then grows
    assert margins[0] == pytest.approx(0.5, abs=1e-4)
    assert margins == sorted(margins) and margins[-1] > margins[0] + 0.1
    unstable = lmi.stabilizability_margin(np.diag([1.0, -2.0]), np.array([[0.0], [1.0]]))
    assert unstable.alpha == pytest.approx(-1.0, abs=1e-4)  # not stabilizable: negative


def test_solver_failure_is_a_status(monkeypatch):
    monkeypatch.setattr(lmi, "_SOLVERS", ("NO_SUCH_SOLVER",))
    res = lmi.common_lyapunov([-np.eye(2)])
    assert res.status == "solver_failed" and "NO_SUCH_SOLVER" in res.detail


def test_beta_peak_claim_is_differs_with_a_replayed_input():
    found = beta_peak(CheckContext(default_interpretation()))
    assert found.status == "differs"
    v = found.value
    assert v["lmi_bound"] == pytest.approx(11.1 * 0.05 / 0.9, rel=1e-5)
    assert v["constant_input_reaches"] > 0.3678  # a concrete input beats the seed's number
    assert v["constant_input_reaches"] <= v["lmi_bound"] + 1e-9  # and never the LMI bound
    assert v["lmi_bound_filtered"] >= v["lmi_bound"] - 1e-6


@given(st.floats(-5, 5), st.floats(-5, 5).filter(lambda b: abs(b) > 1e-2))
@settings(max_examples=10)
def test_scalar_margin_is_the_closed_form(a, b):
    # xdot = a x + b u with p >= 1: 2 (a + alpha) p <= b^2  =>  alpha* = b^2 / 2 - a
    A, B = np.array([[a]]), np.array([[b]])
    assert lmi.riccati_margin(A, B) == pytest.approx(b * b / 2 - a, rel=1e-8, abs=1e-8)
    assert lmi.stabilizability_margin(A, B).alpha == pytest.approx(b * b / 2 - a,
                                                                   rel=1e-4, abs=1e-6)


@st.composite
def _pairs(draw):
    n = draw(st.integers(1, 4))
    m = draw(st.integers(1, 2))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, n)), rng.normal(size=(n, m))


@given(_pairs())
@settings(max_examples=15, deadline=None)
def test_riccati_margin_agrees_with_the_lmi(pair):
    # two formulations of the same alpha*: the LMI's certified value never exceeds the
    # Riccati value, and falls short of it by a fraction of a percent at most
    A, B = pair
    ric = lmi.riccati_margin(A, B)
    res = lmi.stabilizability_margin(A, B)
    assert res.status == "feasible"
    assert res.alpha <= ric + 1e-7 * max(1.0, abs(ric))
    assert res.alpha == pytest.approx(ric, rel=5e-3, abs=1e-5)
    # the certificate itself holds at the reported alpha, with P >= I
    P, Aa = res.P, A + res.alpha * np.eye(len(A))
    assert np.linalg.eigvalsh(P).min() >= 1 - 1e-9
    assert np.linalg.eigvalsh(Aa @ P + P @ Aa.T - B @ B.T).max() <= 1e-9 * np.abs(P).max()


def test_certify_margin_refuses_a_margin_above_the_true_one():
    A, B = np.array([[1.0, 0.0], [0.0, -1.0]]), np.array([[1.0], [1.0]])
    true = lmi.riccati_margin(A, B)
    assert lmi.certify_margin(A, B, true - 1e-3).status == "feasible"
    assert lmi.certify_margin(A, B, true + 1e-2).status == "infeasible"
