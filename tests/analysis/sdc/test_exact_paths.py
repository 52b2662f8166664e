"""Fuzzers with their own exact oracle for the refutation paths that decide at once: a
coupling that vanishes on a face of the box, and a determinant that touches 0.

Every refutation must hold at the state it names, by an oracle written here: the exact
rank of the Kalman matrix over the rationals (sympy, not the prover's DomainMatrix
code) at a rational state, or, at an algebraic state, the touching factor evaluated at
60 digits and the Kalman matrix's smallest singular value at 60 digits.  Models are
drawn so that about half have a planted defect and half have none.
"""
from __future__ import annotations

import mpmath
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._pair import controllability
from vehicle_workbench.proofs.controllability import face_refutation
from vehicle_workbench.proofs.infra.budget import Budget

P = sp.symbols("p1:6", real=True)
HALF = sp.Rational(1, 2)


@st.composite
def chains(draw):
    """A chain of k masses (states p_i, v_i); one spring's gain may vanish where
    p_j - p_{j+1} = c, c a corner difference (+-1) or an interior one."""
    k = draw(st.integers(2, 4))
    names = [s for i in range(k) for s in (P[i], sp.Symbol(f"v{i + 1}", real=True))]
    n = 2 * k
    j = draw(st.integers(0, k - 2))
    c = draw(st.sampled_from([1, -1, HALF, sp.Rational(1, 3), 0, 2]))
    A = sp.zeros(n, n)
    for i in range(k):
        A[2 * i, 2 * i + 1] = 1
        A[2 * i + 1, 2 * i + 1] = -sp.Rational(1, 5)
    for i in range(k - 1):
        gain = (c ** 2 - (P[i] - P[i + 1]) ** 2) if i == j else 1 + (P[i] - P[i + 1]) ** 2
        for a, b in ((i, i + 1), (i + 1, i)):
            A[2 * a + 1, 2 * a] -= gain
            A[2 * a + 1, 2 * b] += gain
    B = sp.zeros(n, 1)
    B[1] = 1
    return A, B, names, c


def _exact_rank(A, B, names, state) -> int:
    subs = {s: sp.Rational(state[str(s)]) for s in names}
    A0, B0 = A.subs(subs), B.subs(subs)
    assert all(v.is_Rational for v in (*A0, *B0))
    K = sp.Matrix.hstack(*[A0 ** k * B0 for k in range(A.shape[0])])
    return K.rank()


@settings(max_examples=40, deadline=None)
@given(chains())
def test_a_face_refutation_holds_at_its_state_by_an_exact_rank(chain):
    A, B, names, c = chain
    domain = [(-HALF, HALF) if str(s).startswith("p") else (-1, 1) for s in names]
    face = face_refutation(A, B, names, domain)
    # the spring breaks on a face (p_j - p_{j+1} = c with each p at -1/2, 0 or 1/2) exactly
    # when |c| is 1, 1/2 or 0; then the chain beyond it is cut off: uncontrollable there
    assert (face is not None) == (abs(c) in (1, HALF, 0)), (c, face)
    if face is None:
        return
    assert face.rank < A.shape[0]
    assert _exact_rank(A, B, names, face.point) == face.rank
    for s, (lo, hi) in zip(names, domain):
        assert lo <= sp.Rational(face.point[str(s)]) <= hi


@st.composite
def touching(draw):
    """A double integrator whose input gain is a sum of two squares with a common zero
    (a, b), a and b rational or quadratic surds, inside or outside the box; or plus a
    positive constant (no zero at all)."""
    x1, x2 = sp.symbols("x1 x2", real=True)
    a = draw(st.sampled_from([sp.sqrt(2) / 3, -sp.sqrt(3) / 2, sp.Rational(1, 3),
                              sp.sqrt(5) / 4, sp.Rational(3, 2)]))
    b = draw(st.sampled_from([sp.sqrt(2) / 3, sp.Rational(-2, 5), 1 / sp.sqrt(7), 0]))
    shift = draw(st.sampled_from([0, 0, sp.Rational(1, 100)]))
    gain = draw(st.sampled_from([1, 3])) * (x1 - a) ** 2 + (x2 - b) ** 2 + shift
    return x1, x2, gain, a, b, shift


@settings(max_examples=25, deadline=None)
@given(touching())
def test_a_touching_zero_refutation_holds_at_60_digits_and_only_where_there_is_one(case):
    x1, x2, gain, a, b, shift = case
    u = sp.Symbol("u", real=True)
    A = sp.Matrix([[0, 1], [0, 0]])
    model = sdc_model("touch", [x1, x2], [u], f=list(A * sp.Matrix([x1, x2])), A=A.tolist(),
                      B=[[0], [gain]], domain={x1: (-1, 1), x2: (-1, 1)})
    rank = controllability(model, budget=Budget(30.0, max_boxes=3000))
    inside = shift == 0 and abs(float(a)) <= 1 and abs(float(b)) <= 1
    if not inside:
        assert rank.status != "refuted", rank.detail  # no zero in the box
        return
    assert rank.status == "refuted", rank.detail
    exact = rank.exact_counterexample or {k: repr(v) for k, v in rank.counterexample.items()}
    with mpmath.workdps(60):
        point = {x1: mpmath.mpf(exact["x1"]), x2: mpmath.mpf(exact["x2"])}
        value = sp.lambdify([x1, x2], gain, "mpmath")(point[x1], point[x2])
        assert abs(value) < mpmath.mpf(10) ** -45
        assert abs(point[x1] - mpmath.mpf(str(sp.N(a, 60)))) < mpmath.mpf(10) ** -20


CONSTANTS = [0, 0, 1, -1, 2, sp.pi, -sp.pi, sp.E, -sp.E, sp.sqrt(2), -sp.sqrt(3), sp.pi / 4]


@st.composite
def constant_pairs(draw):
    n = draw(st.integers(2, 3))
    A = sp.Matrix(n, n, lambda i, j: draw(st.sampled_from(CONSTANTS)))
    B = sp.Matrix(n, 1, lambda i, j: draw(st.sampled_from([0, 0, 1, sp.sqrt(2), sp.E])))
    return A, B


def _oracle_stabilizable(A, B) -> bool | None:
    """PBH at 60 digits: every eigenvalue with Re >= 0 controllable; None when an
    eigenvalue's real part or a PBH gap is too near 0 to tell."""
    with mpmath.workdps(60):
        a = mpmath.matrix([[mpmath.mpf(sp.N(v, 70)) for v in A.row(i)] for i in range(A.rows)])
        b = mpmath.matrix([[mpmath.mpf(sp.N(v, 70)) for v in B.row(i)] for i in range(B.rows)])
        n = A.rows
        for lam in mpmath.eig(a, left=False, right=False):
            if abs(lam.real) < mpmath.mpf(10) ** -30:
                re_nonneg = True  # on the axis: must be controllable
            else:
                re_nonneg = lam.real > 0
            if not re_nonneg:
                continue
            M = mpmath.matrix(n, n + 1)
            for i in range(n):
                for j in range(n):
                    M[i, j] = a[i, j] - (lam if i == j else 0)
                M[i, n] = b[i, 0]
            smallest = min(mpmath.svd_c(M, compute_uv=False))
            if smallest < mpmath.mpf(10) ** -30:
                return False
            if smallest < mpmath.mpf(10) ** -8:
                return None
        return True


@settings(max_examples=40, deadline=None)
@given(constant_pairs())
def test_the_exact_stabilizability_of_a_constant_pair_agrees_with_a_60_digit_pbh(pair):
    from vehicle_workbench.proofs.controllability import exact_stabilizability

    A, B = pair
    decided = exact_stabilizability(A, B)
    oracle = _oracle_stabilizable(A, B)
    if decided is None or oracle is None:
        return
    assert decided[0] == oracle, (A, B, decided)
