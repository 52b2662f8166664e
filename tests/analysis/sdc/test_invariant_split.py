"""Stabilizability from a constant uncontrollable subspace (the ``invariant-split`` path)
against the exact oracle of the soundness fuzzer.

The fuzzer hides a block triangular pair [[A11, A12], [0, A22]], [B1; 0] (entries
polynomial in the first state) behind a random rational change of basis P; the checker
must find the split itself.  Every ``proved`` stabilizability is judged by the oracle at
rational states of the box, every ``refuted`` one at its exact state; the deterministic
cases show both answers occur, and the recheck refuses a forged basis and a lost part
that is not Hurwitz.
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.sdc import sdc_model
from vehicle_workbench.analysis.sdc._pair import controllability, stabilizability
from vehicle_workbench.analysis.sdc._recheck import Certificate, certificate_of, gate
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.infra.errors import RecheckFailed

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "soundness"))
from oracle import stabilizable  # noqa: E402

x1, x2, x3, x4 = X = sp.symbols("x1 x2 x3 x4", real=True)
u1, u2 = sp.symbols("u1 u2", real=True)
GRID = [sp.Rational(k, 4) for k in range(-4, 5)]


def model_of(A: sp.Matrix, B: sp.Matrix, name: str = "split"):
    n = A.rows
    states = list(X[:n])
    return sdc_model(name, states, [u1, u2][: B.cols], f=list(A * sp.Matrix(states)), B=B, A=A,
                     domain={s: (-1, 1) for s in states})


def stabilizability_of(model):
    """The property as check-sdc reports it: proved, then rechecked and cross-checked
    exactly (``gate``), without the other properties."""
    rank = controllability(model, budget=Budget(20.0, max_boxes=2000))
    result = stabilizability(model, rank, budget=Budget(20.0))
    return gate(result, model, {})


def judge(model, result) -> None:
    """The oracle on a proved (every grid value of x1) or refuted (its state) result."""
    A, B = sp.Matrix(model.A), sp.Matrix(model.B)
    if result.status == "proved":
        for v in GRID:
            at = {x1: v, **{s: 0 for s in model.states[1:]}}
            assert stabilizable(A.subs(at), B.subs(at)), (A, B, v, result.detail)
    elif result.status == "refuted":
        state = result.exact_counterexample or {k: str(v) for k, v in result.counterexample.items()}
        at = {s: sp.Rational(state[str(s)]) for s in model.states}
        if stabilizable(A.subs(at), B.subs(at)):
            # a state polished to 50 digits at an irrational root of the rank condition:
            # judged at the root itself (exact algebraic number, PBH at 100 digits here)
            assert "polished" in result.detail, (A, B, state, result.detail)
            assert _lost_unstable_mode_at_root(A, B, at), (A, B, state, result.detail)


def _lost_unstable_mode_at_root(A: sp.Matrix, B: sp.Matrix, at: dict) -> bool:
    """At the real root of the Kalman minors' gcd in x1 nearest the decimal x1 (the other
    states as given), a mode with Re >= 0 that PBH loses, at 100 digits (mpmath)."""
    import mpmath

    others = {s: v for s, v in at.items() if s != x1}
    Ax, Bx = A.subs(others), B.subs(others)
    n = A.rows
    K = sp.Matrix.hstack(*[Ax**k * Bx for k in range(n)]).applyfunc(sp.expand)
    r = K.rank(simplify=True)  # the generic rank, over Q(x1)
    g = sp.Integer(0)
    for rows in itertools.combinations(range(n), r):
        for cols in itertools.combinations(range(K.cols), r):
            g = sp.gcd(g, sp.expand(K.extract(list(rows), list(cols)).det(method="berkowitz")))
    if g == 0 or not g.free_symbols:
        return False
    roots = sp.Poly(g, x1).real_roots()
    root = min(roots, key=lambda r: abs(sp.N(r, 60) - at[x1]))
    if abs(sp.N(root, 60) - at[x1]) > sp.Rational(1, 10**30):
        return False
    with mpmath.workdps(100):
        value = mpmath.mpf(str(sp.N(root, 110)))
        a = mpmath.matrix([[mpmath.mpf(str(sp.N(e.subs(x1, value), 110))) for e in Ax.row(i)]
                           for i in range(n)])
        b = mpmath.matrix([[mpmath.mpf(str(sp.N(e.subs(x1, value), 110))) for e in Bx.row(i)]
                           for i in range(n)])
        for lam in mpmath.eig(a)[0]:
            if mpmath.re(lam) < -mpmath.mpf(10) ** -40:
                continue
            pbh = mpmath.matrix(n, n + b.cols)
            for i in range(n):
                for j in range(n):
                    pbh[i, j] = a[i, j] - (lam if i == j else 0)
                for j in range(b.cols):
                    pbh[i, n + j] = b[i, j]
            if min(mpmath.svd_c(pbh, compute_uv=False)) < mpmath.mpf(10) ** -40:
                return True
    return False


ENTRY = [0, 0, 1, -1, 2, x1, 1 + x1, x1**2]
LOST = [-1, -2, -1 - x1**2, x1 - sp.Rational(1, 2), x1, 0, 1, -3 + x1]


@st.composite
def hidden_splits(draw):
    r = draw(st.integers(1, 2))  # reachable part
    k = draw(st.integers(1, 2))  # lost part
    m = draw(st.integers(1, 2))
    A11 = sp.Matrix(r, r, lambda i, j: draw(st.sampled_from(ENTRY)))
    B1 = sp.Matrix(r, m, lambda i, j: draw(st.sampled_from([1, 2, 1 + x1**2, 0])))
    B1[0, 0] = 1
    if r == 2:
        A11[1, 0] = draw(st.sampled_from([1, -1, 2 + x1]))  # a chain from the input
    A12 = sp.Matrix(r, k, lambda i, j: draw(st.sampled_from(ENTRY)))
    A22 = sp.Matrix(k, k, lambda i, j: draw(st.sampled_from(LOST)) if i == j else 0)
    if k == 2:
        A22[0, 1] = draw(st.sampled_from([0, 1, x1]))
    n = r + k
    P = sp.eye(n)
    for i in range(n):
        for j in range(n):
            if i != j:
                P[i, j] = draw(st.sampled_from([0, 0, 1, -1, sp.Rational(1, 2)]))
    if P.det() == 0:
        P = sp.eye(n)
    T = sp.Matrix(sp.BlockMatrix([[A11, A12], [sp.zeros(k, r), A22]]))
    A = (P * T * P.inv()).applyfunc(sp.expand)
    B = (P * sp.Matrix.vstack(B1, sp.zeros(k, m))).applyfunc(sp.expand)
    return A, B


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hidden_splits())
def test_a_hidden_split_never_gives_a_wrong_stabilizability(pair):
    A, B = pair
    model = model_of(A, B)
    judge(model, stabilizability_of(model))


def test_both_answers_by_the_split_and_what_the_detail_says():
    A = sp.Matrix([[0, 1, 0], [sp.sin(x1), 0, x3], [0, 0, -1 - x1**2]])
    B = sp.Matrix([0, 1, 0])
    proved = stabilizability_of(model_of(A, B))
    assert proved.status == "proved" and proved.extra["path"] == "invariant-split"
    assert "W B ≡ 0" in proved.detail and "A22 is Hurwitz on the whole domain" in proved.detail
    assert "replayed" in proved.extra["certificate_json"]["rechecked"] or (
        "rechecked" in proved.extra["certificate_json"]["rechecked"]
    )
    A[2, 2] = x1 - sp.Rational(1, 2)
    refuted = stabilizability_of(model_of(A, B))
    assert refuted.status == "refuted"
    # the lost mode x1 - 1/2 is >= 0 there (the oracle needs rational entries: sin(x1))
    assert sp.Rational(refuted.exact_counterexample["x1"]) >= sp.Rational(1, 2)
    # a mixed basis: the lost mode lambda = -1 of [[0, 1], [1, 0]] along (1, -1)
    A = sp.Matrix([[-1 - x2**2, 0, 0], [x1, 0, 1], [x1, 1, 0]])
    mixed = stabilizability_of(model_of(A, sp.Matrix([0, 1, 1])))
    assert mixed.status == "proved" and mixed.extra["path"] == "invariant-split"
    for model, result in ((model_of(A, sp.Matrix([0, 1, 1])), mixed),):
        judge(model, result)


@st.composite
def rationally_hidden_splits(draw):
    """As :func:`hidden_splits`, behind P(x) = (I + x1 E)(I + c E') (det 1): the left
    null space of the Kalman matrix then depends on the state."""
    A, B = draw(hidden_splits())
    n = A.rows
    P = sp.eye(n)
    for coeff in (x1, draw(st.sampled_from([1, -1, sp.Rational(1, 2)]))):
        i, j = draw(st.sampled_from([(i, j) for i in range(n) for j in range(n) if i != j]))
        E = sp.eye(n)
        E[i, j] = coeff
        P = P * E
    return (P * A * P.inv()).applyfunc(sp.expand), (P * B).applyfunc(sp.expand)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rationally_hidden_splits())
def test_a_split_behind_a_state_dependent_basis_never_gives_a_wrong_stabilizability(pair):
    A, B = pair
    model = model_of(A, B)
    judge(model, stabilizability_of(model))


def test_a_left_null_basis_rational_in_the_state_decides_both_ways():
    A = sp.Matrix([[-1 - x2**2, 0], [0, -1 - x2**2]])
    B = sp.Matrix([1, 2 + x1])                     # the lost direction (2 + x1, -1)
    proved = stabilizability_of(model_of(A, B))
    assert proved.status == "proved" and proved.extra["path"] == "left-null"
    assert "annihilate every Kalman column" in proved.detail
    assert "Hurwitz determinant(s) of (N A)[:, J] positive" in (
        proved.extra["certificate_json"]["rechecked"])
    refuted = stabilizability_of(model_of(sp.Matrix([[x2, 0], [0, x2]]), B))
    assert refuted.status == "refuted"
    judge(model_of(sp.Matrix([[x2, 0], [0, x2]]), B), refuted)
    # the recheck refuses rows whose block is singular somewhere (det M = x1 on [-1, 1])
    model = model_of(A, sp.Matrix([x1, 1]))
    cert = Certificate("stabilizability", "left-null", "", {"columns": ["B[:,0]"], "rows": [0]})
    with pytest.raises(RecheckFailed, match="not shown nonzero"):
        cert.recheck(model, {})


def test_a_slice_whose_pair_still_depends_on_the_state_is_decided_by_its_left_null_basis():
    """det K = +-x2: controllable off x2 = 0; on the slice the pair depends on x1 and
    loses the mode -1 - x1^2 (stable), found by the slice's left null basis."""
    A = sp.Matrix([[0, 1, 0], [sp.sin(x1), 0, 0], [x2, 0, -1 - x1**2]])
    B = sp.Matrix([0, 1, 0])
    model = model_of(A, B)
    proved = stabilizability_of(model)
    assert proved.status == "proved" and proved.extra["path"] == "slices"
    assert "by a left null basis of its Kalman matrix" in proved.detail
    cert = certificate_of(proved, model)
    assert "by their left null basis checked again" in cert.recheck(model, {}).rechecked
    forged = {k: {**v, "rows": [2]} for k, v in cert.data["slice_splits"].items()}
    with pytest.raises(RecheckFailed):
        Certificate(cert.property, cert.path, cert.theorem,
                    {**cert.data, "slice_splits": forged}).recheck(model, {})
    # the lost mode 1 - x1^2 >= 0 on the slice: never proved, refuted at the slice
    A[2, 2] = 1 - x1**2
    unstable = model_of(A, B)
    result = stabilizability_of(unstable)
    assert result.status == "refuted"
    judge(unstable, result)


def _proved_split():
    A = sp.Matrix([[0, 1, 0], [sp.sin(x1), 0, x3], [0, 0, -1 - x1**2]])
    model = model_of(A, sp.Matrix([0, 1, 0]))
    result = stabilizability_of(model)
    return model, result, certificate_of(result, model)


def test_the_recheck_refuses_a_forged_basis_and_a_lost_part_that_is_not_hurwitz():
    model, result, cert = _proved_split()
    assert "Hurwitz determinant(s) of A22 positive" in cert.recheck(model, {}).rechecked
    forged = Certificate(cert.property, cert.path, cert.theorem,
                         {**cert.data, "T": [["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]],
                          "rank": 1})
    with pytest.raises(RecheckFailed, match="block triangular"):
        forged.recheck(model, {})
    # the same certificate on a model whose lost part is x1 - 1/2: not Hurwitz
    A = sp.Matrix([[0, 1, 0], [sp.sin(x1), 0, x3], [0, 0, x1 - sp.Rational(1, 2)]])
    other = model_of(A, sp.Matrix([0, 1, 0]))
    with pytest.raises(RecheckFailed, match="Hurwitz determinant 1"):
        cert.recheck(other, {})
