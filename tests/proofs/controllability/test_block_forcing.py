"""Block forcing (vehicle_workbench.proofs.controllability._block_forcing) against an
exact oracle of its own.

The oracle decides controllability of a pair polynomial in one state x on [lo, hi]
completely: with K(x) the Kalman matrix, the pair is controllable at every x of the
interval iff the gcd g of all maximal minors of K is not the zero polynomial and has no
real root in [lo, hi] (Sturm counting, exact).  Every "controllable" of the prover is
judged by it; the tests also show that the random families do reach blocks (the property
is not vacuous), that a block may not hold a diagonal entry of A at lambda != 0, and that
the recheck rejects forged steps.
"""

from __future__ import annotations

import itertools
import random

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sympy.polys.matrices import DomainMatrix

from vehicle_workbench.analysis.sdc import sdc_model
from vehicle_workbench.analysis.sdc._recheck import Certificate, RecheckFailed
from vehicle_workbench.proofs.controllability import certify_block_forcing, certify_regular

x = sp.Symbol("x", real=True)
y = sp.Symbol("y", real=True)


def controllable_on(A: sp.Matrix, B: sp.Matrix, lo, hi) -> bool:
    """Exact: rank K(x) = n at every x in [lo, hi] (A, B polynomial in x), over QQ[x]."""
    n, m = B.shape
    ring = sp.QQ[x]
    dA = DomainMatrix.from_Matrix(A).convert_to(ring)
    block = DomainMatrix.from_Matrix(B).convert_to(ring)
    blocks = []
    for _ in range(n):
        blocks.append(block)
        block = dA * block
    K = blocks[0].hstack(*blocks[1:])
    g = ring.zero
    for cols in itertools.combinations(range(n * m), n):
        g = ring.gcd(g, K.extract(list(range(n)), list(cols)).det())
        if g != ring.zero and ring.to_sympy(g).is_number:
            return True
    if g == ring.zero:
        return False
    return sp.Poly(ring.to_sympy(g), x).count_roots(sp.Rational(lo), sp.Rational(hi)) == 0


ENTRY = [
    sp.Integer(1),
    sp.Integer(-2),
    sp.Rational(1, 2),
    x,
    1 + x,
    2 - x,
    1 + x**2,
    x**2 - sp.Rational(1, 4),
    3 + x - x**2,
]


@st.composite
def pairs(draw):
    """A sparse A with a spine of couplings and a B whose columns share rows (blocks)."""
    n = draw(st.integers(2, 5))
    m = draw(st.integers(1, 3))
    entry = st.sampled_from(ENTRY)
    A = sp.zeros(n, n)
    B = sp.zeros(n, m)
    for i in range(n):
        for j in range(n):
            if draw(st.integers(0, 9)) < 2:
                A[i, j] = draw(entry)
    order = draw(st.permutations(range(n)))
    k = draw(st.integers(1, min(m, n)))  # the rows the inputs reach, densely
    heads = order[:k]
    for i in heads:
        for j in range(m):
            if draw(st.integers(0, 3)) > 0:
                B[i, j] = draw(entry)
    for u, v in zip(order[k - 1 :], order[k:], strict=False):
        if draw(st.integers(0, 5)) > 0:
            A[v, u] = draw(entry)
    lo, hi = draw(st.sampled_from([(-1, 1), (0, 1), (1, 2), (-2, -1), (-1, 0)]))
    return A, B, lo, hi


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(pairs())
def test_every_block_forcing_proof_holds_by_the_exact_oracle(pair):
    A, B, lo, hi = pair
    cert = certify_block_forcing(A, B, (x,), [(lo, hi)])
    if cert.status == "controllable":
        assert controllable_on(A, B, lo, hi), (A, B, lo, hi, cert.at_zero, cert.at_nonzero)


def test_the_random_family_reaches_blocks_and_both_answers():
    """The property above is not vacuous: blocks prove pairs, and pairs stay undecided."""
    rnd = random.Random(11)
    counts = {"block proof": 0, "not decided": 0, "oracle says controllable": 0}
    for _ in range(90):
        n, m = rnd.randint(2, 4), rnd.randint(2, 3)
        A, B = sp.zeros(n, n), sp.zeros(n, m)
        rows = rnd.sample(range(n), min(m, n))
        for i in rows:
            for j in range(m):
                B[i, j] = rnd.choice(ENTRY)
        for i in range(n):
            for j in range(n):
                if rnd.random() < 0.35:
                    A[i, j] = rnd.choice(ENTRY)
        cert = certify_block_forcing(A, B, (x,), [(-1, 1)])
        if cert.status == "controllable":
            assert controllable_on(A, B, -1, 1)
            if cert.at_zero.blocks + cert.at_nonzero.blocks:
                counts["block proof"] += 1
        else:
            counts["not decided"] += 1
            counts["oracle says controllable"] += controllable_on(A, B, -1, 1)
    assert counts["block proof"] >= 20, counts
    assert counts["not decided"] >= 20, counts


def test_a_block_whose_determinant_vanishes_inside_the_box_proves_nothing():
    # B = [[1, x], [x, 1]] on two integrators: det = 1 - x^2 = 0 at x = +-1
    A = sp.zeros(2, 2)
    B = sp.Matrix([[1, x], [x, 1]])
    assert certify_block_forcing(A, B, (x,), [(-sp.Rational(1, 2), sp.Rational(1, 2))]).status == (
        "controllable"
    )
    assert certify_block_forcing(A, B, (x,), [(0, 1)]).status == "not decided"
    assert not controllable_on(A, B, 0, 1)


def test_a_diagonal_entry_of_a_never_enters_a_block_at_nonzero_lambda():
    """A = I, B = [1, 1]^T: the block [[1, 0], [0, 1]] of A's diagonal is nonsingular,
    but A - I is not, and the pair is uncontrollable (eta = (1, -1))."""
    A, B = sp.eye(2), sp.Matrix([1, 1])
    cert = certify_block_forcing(A, B, (x,), [(0, 1)])
    assert cert.at_zero.complete
    assert cert.status == "not decided" and cert.at_nonzero.unforced == (0, 1)
    assert not controllable_on(A, B, 0, 1)


def test_a_fully_actuated_arm_in_two_states_is_forced_by_its_inertia_block():
    q2 = y
    M = sp.Matrix([[3 + 2 * sp.cos(q2), 1 + sp.cos(q2)], [1 + sp.cos(q2), 1]])
    A = sp.Matrix([[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]])
    B = sp.zeros(2, 2).col_join(M.inv())
    cert = certify_block_forcing(A, B, (x, y, sp.Symbol("w1"), sp.Symbol("w2")), [(-3, 3)] * 4)
    assert cert.status == "controllable"
    assert [s.rows for s in cert.at_zero.steps if len(s.rows) > 1] == [(2, 3)]


# --------------------------------------------------------------------------- the recheck


def _model(A, B):
    n = A.shape[0]
    states = sp.symbols(f"s0:{n}", real=True)
    A = A.subs(x, states[0])
    B = B.subs(x, states[0])
    inputs = sp.symbols(f"u0:{B.shape[1]}", real=True)
    f = list(A * sp.Matrix(states))
    return sdc_model(
        "forged", list(states), list(inputs), f=f, B=B, A=A,
        domain={s: (0, 1) for s in states},
    ), A, B


def _certificate(runs):
    return Certificate("controllability", "block-forcing", "", {"_runs": runs})


def _tree(block, states):
    k = block.shape[0]
    cert = certify_regular(sp.zeros(k, k), block, states, [(0, 1)] * len(states))
    assert cert.status == "proved"
    return cert.tree


def test_the_recheck_rejects_a_diagonal_block_at_nonzero_lambda():
    model, A, B = _model(sp.eye(2), sp.Matrix([1, 1]))
    tree = _tree(sp.eye(2), model.states)
    runs = [
        ("[A B]", [((0,), (0,), None), ((1,), (1,), None)]),
        ("[A-lI B]", [((0, 1), (0, 1), tree)]),
    ]
    with pytest.raises(RecheckFailed, match="diagonal"):
        _certificate(runs).recheck(model, {})


def test_the_recheck_rejects_a_block_with_another_white_row_in_its_columns():
    # three integrators, x1' = u1 + u2, x2' = u1 - u2, x3' = u1: rows {0, 1} are not a
    # block of columns {u1, u2} while row 2 is white and u1 reaches it
    A = sp.zeros(3, 3)
    B = sp.Matrix([[1, 1], [1, -1], [1, 0]])
    model, A, B = _model(A, B)
    tree = _tree(sp.Matrix([[1, 1], [1, -1]]), model.states)
    forged = [((0, 1), (3, 4), tree), ((2,), (3,), None)]
    with pytest.raises(RecheckFailed, match="white row 2"):
        _certificate([("[A B]", forged), ("[A-lI B]", forged)]).recheck(model, {})


def test_the_recheck_rejects_a_tree_of_another_block():
    # B = [[1, s0], [s0, 1]] on [0, 1]: singular at s0 = 1; a tree proved for the
    # identity block does not replay on it
    model, A, B = _model(sp.zeros(2, 2), sp.Matrix([[1, x], [x, 1]]))
    tree = _tree(sp.eye(2), model.states)
    runs = [("[A B]", [((0, 1), (2, 3), tree)]), ("[A-lI B]", [((0,), (0,), None)])]
    with pytest.raises(RecheckFailed):
        _certificate(runs).recheck(model, {})


def test_the_recheck_accepts_the_provers_own_runs():
    model, A, B = _model(sp.zeros(2, 2), sp.Matrix([[2 + x, 1], [1, 2 - x]]))
    cert = certify_block_forcing(model.A, model.B, model.states, model.float_domain())
    assert cert.status == "controllable"
    runs = [
        (r.name, [(s.rows, s.cols, s.regularity and s.regularity.tree) for s in r.steps])
        for r in (cert.at_zero, cert.at_nonzero)
    ]
    assert "1 block(s) shown regular" in _certificate(runs).recheck(model, {}).rechecked
