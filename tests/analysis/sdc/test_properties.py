"""check-sdc on families with known answers; every refuted property's counterexample replayed.

Oracles: exact sympy ranks for constant linear systems, numpy PBH for their
stabilizability, and hand-built state-dependent systems whose singular sets are known
in closed form.
"""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.sdc._checker import check_sdc, verdict
from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._properties import (
    controllability,
    identity,
    riccati,
    stabilizability,
)
from vehicle_workbench.proofs.controllability._pbh import (
    MatrixAtPoint,
    kalman_gap,
    uncontrollable_modes,
)

x1, x2, x3, u, v = sp.symbols("x1 x2 x3 u v", real=True)
BOX = {x1: (-3, 3), x2: (-2, 2), x3: (-1, 1)}


def _model(states, inputs, A, B, f=None, b=None, Q=None, name="test"):
    X = sp.Matrix(states)
    A = sp.Matrix(A)
    if f is None:
        f = list(A * X + (sp.zeros(len(states), 1) if b is None else sp.Matrix(b)))
    return sdc_model(name, states, inputs, f=f, A=A.tolist(), B=B, b=b,
                     domain={s: BOX[s] for s in states}, Q=Q)


def replay(model, result):
    """Plug the counterexample in and see the property fail there."""
    point = result.exact_counterexample or {k: repr(v) for k, v in
                                            result.counterexample.items()}
    coords = [point[n] for n in model.names]
    for name, (lo, hi) in zip(model.names, model.domain):
        assert lo - 1e-12 <= float(point[name]) <= hi + 1e-12
    if result.name == "identity":
        residual = model.A * sp.Matrix(model.states) + model.b - model.f
        balls = MatrixAtPoint(residual, model.states).balls(coords)
        assert any(not b[0].contains(0) for b in balls)
        return
    A, B = MatrixAtPoint(model.A, model.states)(coords), MatrixAtPoint(
        model.B, model.states)(coords)
    if result.name == "detectability":  # the dual pair (A^T, C^T), ker C = ker Q
        C = sp.Matrix.vstack(*sp.Matrix(model.Q).rowspace())
        A, B = MatrixAtPoint(model.A.T, model.states)(coords), MatrixAtPoint(
            C.T, model.states)(coords)
    if result.name == "controllability":
        assert kalman_gap(A, B) < 1e-12
        return
    modes = uncontrollable_modes(A, B)
    assert any(md.unstable and not md.controllable for md in modes), modes
    if result.name == "riccati":
        from scipy.linalg import solve_continuous_are

        An, Bn = np.array(A.tolist(), float), np.array(B.tolist(), float)
        try:
            P = solve_continuous_are(An, Bn, np.eye(model.n), np.eye(model.m))
        except (np.linalg.LinAlgError, ValueError):
            return
        closed = An - Bn @ Bn.T @ P
        assert np.linalg.eigvals(closed).real.max() > -1e-8


def replay_all(model, report):
    refuted = [p for p in report.properties if p.status == "refuted" and p.name != "equilibrium"]
    for p in refuted:
        replay(model, p)
    return refuted


# -- constant linear systems: exact oracle --------------------------------------------
@st.composite
def linear_systems(draw):
    """(A, B) with integer entries, half of them built uncontrollable on purpose."""
    n = draw(st.integers(2, 3))
    m = draw(st.integers(1, 2))
    entries = st.integers(-3, 3)
    A = sp.Matrix(n, n, lambda i, j: draw(entries))
    B = sp.Matrix(n, m, lambda i, j: draw(entries))
    if draw(st.booleans()):  # Kalman form T [[A11, A12], [0, A22]] T^-1, B = T [B1; 0]
        r = draw(st.integers(1, n - 1))
        for i in range(r, n):
            for j in range(r):
                A[i, j] = 0
            for j in range(m):
                B[i, j] = 0
        T = sp.eye(n)
        T[0, n - 1] = draw(entries)
        T[n - 1, 0] = draw(st.integers(-1, 1)) if T[0, n - 1] == 0 else 0
        A, B = T * A * T.inv(), T * B
    return A, B


def _oracle_stabilizable(A, B) -> bool | None:
    An, Bn = np.array(A.tolist(), float), np.array(B.tolist(), float)
    eig = np.linalg.eigvals(An)
    if np.any(np.abs(eig.real) < 1e-6):
        return None  # marginal: left to the exact tests below
    n = An.shape[0]
    for lam in eig[eig.real >= 0]:
        s = np.linalg.svd(np.hstack([An - lam * np.eye(n), Bn]), compute_uv=False)
        if s[-1] < 1e-8 * max(s[0], 1):
            return False
    return True


@given(linear_systems())
@settings(max_examples=25)
def test_constant_linear_systems_match_the_exact_oracle(pair):
    A, B = pair
    n, m = B.shape
    states = [x1, x2, x3][:n]
    model = _model(states, [u, v][:m], A, B)
    ctrl = controllability(model, max_boxes=500)
    rank = sp.Matrix.hstack(*[A ** k * B for k in range(n)]).rank()
    assert ctrl.status == ("proved" if rank == n else "refuted")
    stab = stabilizability(model, ctrl)
    expected = _oracle_stabilizable(A, B)
    if expected is not None:
        assert stab.status == ("proved" if expected else "refuted")
    for p in (ctrl, stab):
        if p.status == "refuted":
            replay(model, p)


def test_the_linear_strategy_reaches_every_case():
    from hypothesis import find

    def rank_deficient(pair):
        A, B = pair
        return sp.Matrix.hstack(*[A ** k * B for k in range(B.shape[0])]).rank() < B.shape[0]
    find(linear_systems(), lambda p: not rank_deficient(p))
    find(linear_systems(), lambda p: rank_deficient(p) and _oracle_stabilizable(*p) is True)
    find(linear_systems(), lambda p: rank_deficient(p) and _oracle_stabilizable(*p) is False)


def test_controllable_or_not_is_reported_but_only_stabilizability_decides():
    A = [[-1, 0, 0], [0, 0, 1], [0, -2, -3]]  # x1: a stable, uncontrollable mode
    report = check_sdc(_model([x1, x2, x3], [u], A, [[0], [0], [1]]), samples=8)
    assert report["controllability"].status == "refuted"
    assert report["stabilizability"].status == "proved"
    assert report.verdict == "pass" and report.exit_code == 0
    replay_all(report.model, report)
    A = [[1, 0, 0], [0, 0, 1], [0, -2, -3]]  # now the uncontrollable mode is unstable
    report = check_sdc(_model([x1, x2, x3], [u], A, [[0], [0], [1]]), samples=8)
    assert report["stabilizability"].status == "refuted"
    assert report["riccati"].status == "refuted"
    assert report.verdict == "fail" and report.exit_code == 1
    assert {p.name for p in replay_all(report.model, report)} >= {"stabilizability", "riccati"}


# -- state-dependent systems with a known singular set ---------------------------------
@given(st.floats(-2.5, 2.5).filter(lambda c: abs(c) > 1e-3))
@settings(max_examples=6)
def test_m1_singular_set_is_refuted_at_the_certified_zero(c):
    c = float(sp.Rational(c).limit_denominator(10**6))
    A = [[0, 1], [-sp.sin(x1) / x1, -1]]
    B = [[0], [x1 - sp.Rational(c)]]  # det K = -(x1 - c)^2: rank 1 exactly at x1 = c
    model = _model([x1, x2], [u], A, B)
    ctrl = controllability(model, max_boxes=3000)
    assert ctrl.status == "refuted"
    assert abs(ctrl.counterexample["x1"] - c) < 1e-9
    assert "intermediate value theorem" in ctrl.detail or "exactly 0" in ctrl.detail
    assert 0.99 < ctrl.certified_fraction < 1
    A0, B0 = (MatrixAtPoint(M, model.states)([repr(ctrl.counterexample[n])
                                             for n in model.names]) for M in (model.A, model.B))
    assert kalman_gap(A0, B0) < 1e-12


@given(st.floats(-2.0, 2.0), st.floats(-1.5, 1.5))
@settings(max_examples=4)
def test_m2_point_singularity_is_found_by_the_covering_and_search(a, b):
    a = float(sp.Rational(a).limit_denominator(1000))
    b = float(sp.Rational(b).limit_denominator(1000))
    A = [[0, 0], [1, 0]]
    B = [[x1 - sp.Rational(a), x2 - sp.Rational(b)], [0, 0]]  # rank 1 only at (a, b)
    model = _model([x1, x2], [u, v], A, B)
    ctrl = controllability(model, max_boxes=3000)
    assert ctrl.status == "refuted"
    assert abs(ctrl.counterexample["x1"] - a) < 1e-9 and abs(ctrl.counterexample["x2"] - b) < 1e-9
    # at a corner or at 0 the vanishing entries point at the state first (no boxes spent)
    at_face = ctrl.boxes == 0 and "the structure points at this state" in ctrl.detail
    assert at_face == (a == 0 and b == 0)  # the corners of the box and 0 are the faces
    assert at_face or ctrl.certified_fraction > 0.9
    replay(model, ctrl)
    stab = stabilizability(model, ctrl)  # the uncontrollable mode is lambda = 0
    assert stab.status == "refuted"
    replay(model, stab)


def test_m2_controllable_everywhere_needs_the_covering():
    A = [[0, 0], [1, 0]]
    B = [[sp.cos(x1), sp.sin(x1)], [0, 0]]  # never both zero: rank 2 everywhere
    ctrl = controllability(_model([x1, x2], [u, v], A, B), max_boxes=6000)
    assert ctrl.status == "proved" and ctrl.certified_fraction == 1.0
    assert "covered by pieces" in ctrl.detail


# -- identity --------------------------------------------------------------------------
@given(st.integers(1, 9))
@settings(max_examples=5)
def test_a_wrong_factorisation_is_refuted_and_replayed(k):
    f = [x2, -sp.sin(x1)]
    A = [[0, 1], [-sp.sinc(x1) + sp.Rational(k, 10) * x2, 0]]  # off by k/10 x1 x2
    model = _model([x1, x2], [u], A, [[0], [1]], f=f)
    result = identity(model, samples=16)
    assert result.status == "refuted" and "row 1" in result.detail
    replay(model, result)


def test_removable_singularities_are_not_failures():
    A = [[0, 1], [-sp.sin(x1) / x1, -(1 - sp.cos(x2)) / x2 ** 2]]
    f = [x2, -sp.sin(x1) - (1 - sp.cos(x2)) / x2]
    report = check_sdc(_model([x1, x2], [u], A, [[0], [1]], f=f), samples=8)
    assert [p.status for p in report.properties] == ["proved"] * 5 + ["sampled"]
    assert report.verdict == "pass"


def test_identity_that_sympy_cannot_decide_is_unknown_not_proved():
    # |x1| = x1 on x1 >= 0 only: the residual vanishes on the domain, not identically
    model = sdc_model("abs", [x1], [u], f=[sp.Abs(x1) * x1], A=[[x1]], B=[[1]],
                      domain={x1: (0, 2)})
    result = identity(model, samples=16)
    assert result.status == "unknown" and "evidence" in result.method


# -- detectability ------------------------------------------------------------------
def test_detectability_with_a_singular_Q():
    A = [[0, 1], [-sp.sinc(x1), 0]]
    seen = _model([x1, x2], [u], A, [[0], [1]], f=[x2, -sp.sin(x1)], Q=[[1, 0], [0, 0]])
    assert check_sdc(seen, samples=4, max_boxes=2000)["detectability"].status == "proved"
    hidden = _model([x1, x2], [u], [[1, 0], [0, -1]], [[1], [1]], Q=[[0, 0], [0, 1]])
    report = check_sdc(hidden, samples=4)
    assert report["detectability"].status == "refuted" and report.verdict == "fail"
    assert "detectability" in {p.name for p in replay_all(hidden, report)}


# -- riccati and the verdict -----------------------------------------------------------
def test_riccati_is_sampled_at_best_and_reports_the_worst_margin():
    model = _model([x1, x2], [u], [[0, 1], [-sp.sinc(x1), 0]], [[0], [1]],
                   f=[x2, -sp.sin(x1)])
    result = riccati(model, samples=16)
    assert result.status == "sampled" and result.certified_fraction == 0.0
    assert result.extra["worst_margin"] > 0 and "worst closed-loop margin" in result.detail


@pytest.mark.parametrize("statuses, expected", [
    (("proved", "proved", "proved", "sampled"), "pass"),
    (("proved", "proved", "proved", "unknown"), "unknown"),
    (("proved", "unknown", "proved", "sampled"), "unknown"),
    (("unknown", "proved", "proved", "sampled"), "unknown"),
    (("refuted", "proved", "proved", "sampled"), "fail"),
    (("proved", "refuted", "proved", "sampled"), "fail"),
    (("proved", "proved", "refuted", "sampled"), "fail"),
    (("proved", "proved", "proved", "refuted"), "fail"),
    (("unknown", "unknown", "refuted", "unknown"), "fail"),
])
def test_verdict_rule(statuses, expected):
    names = ("identity", "stabilizability", "detectability", "riccati")
    for ctrl in ("proved", "refuted", "unknown"):
        results = dict(zip(names, statuses)) | {"controllability": ctrl,
                                                "equilibrium": "refuted"}
        assert verdict(results) == expected


def test_time_limit_makes_unproved_unknown_not_proved():
    A = [[0, 0], [1, 0]]
    B = [[x1 - sp.Rational(1, 7), x2 - sp.Rational(1, 9)], [0, 0]]
    model = _model([x1, x2], [u, v], A, B)
    ctrl = controllability(model, max_boxes=10**7, time_limit=0.5)
    assert ctrl.status in ("unknown", "refuted") and ctrl.certified_fraction < 1
    if ctrl.status == "refuted":
        replay(model, ctrl)


# -- where the pair is not defined ----------------------------------------------------
@pytest.mark.parametrize("entry, low, defined", [
    (1 / x1, -1, False),          # a true pole inside the domain
    (1 / x1, sp.Rational(1, 2), True),  # the pole is outside
    (sp.sqrt(x1), -1, False),     # complex on part of the domain
    (sp.log(x1 + 2), -1, True),
    (sp.sin(x1) / x1, -1, True),  # removable: regularised, not a pole
])
def test_a_pair_undefined_somewhere_is_unknown_with_the_reason(entry, low, defined):
    model = sdc_model("d", [x1, x2], [u], f=[x2, entry * x1], A=[[0, 1], [entry, 0]],
                      B=[[0], [1]], domain={x1: (low, 2), x2: (-1, 1)})
    report = check_sdc(model, samples=4)
    pair = [report[name].status for name in ("controllability", "stabilizability",
                                              "detectability", "riccati")]
    if defined:
        assert pair == ["proved", "proved", "proved", "sampled"]
    else:
        assert pair == ["unknown"] * 4 and "not real and finite" in report["riccati"].detail
        assert report.verdict == "unknown"
