"""Strong structural controllability (vehicle_workbench.proofs.controllability._structural)
against exact Kalman ranks of realisations computed by sympy.

* mass-spring chains of 4..50 states are decided controllable from the pattern alone;
* random patterns over {0, *, ?}: a "controllable" verdict survives random (and
  deliberately cancelling) realisations, an "uncontrollable" one comes with a witness
  realisation whose Kalman rank is exactly deficient;
* the three-valued reading of a symbolic pair over a box.
"""
from __future__ import annotations

import time

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.proofs.controllability._structural import (
    Forcing,
    certify_structurally_controllable,
    strong_structural_controllability,
    three_valued_pattern,
)


def kalman_rank(A: sp.Matrix, B: sp.Matrix) -> int:
    blocks, block = [], B
    for _ in range(A.shape[0]):
        blocks.append(block)
        block = A * block
    return sp.Matrix.hstack(*blocks).rank()


def conforms(M: sp.Matrix, pattern) -> bool:
    return all((c == "0") == (M[i, j] == 0) or c == "?"
               for i, row in enumerate(pattern) for j, c in enumerate(row))


def chain(k: int, *, coupling="*", self_stiffness="*", damping="*", force_on=0):
    """Pattern of k masses in a row: p_i' = v_i, v_i' = sum of springs - c v_i."""
    n = 2 * k
    A = [["0"] * n for _ in range(n)]
    for i in range(k):
        p, v = 2 * i, 2 * i + 1
        A[p][v] = "*"
        A[v][v] = damping
        A[v][p] = self_stiffness
        for j in (i - 1, i + 1):
            if 0 <= j < k:
                A[v][2 * j] = coupling
    B = [["0"] for _ in range(n)]
    B[2 * force_on + 1][0] = "*"
    return ["".join(r) for r in A], ["".join(r) for r in B]


# --------------------------------------------------------------------------- chains


@pytest.mark.parametrize("variant", [{}, {"self_stiffness": "?"}, {"damping": "?"},
                                     {"self_stiffness": "?", "damping": "?"}])
def test_mass_spring_chains_of_4_to_50_states_are_strongly_controllable(variant):
    for k in range(2, 26):
        a, b = chain(k, **variant)
        verdict = strong_structural_controllability(a, b)
        assert verdict.status == "controllable", (k, verdict.detail)
        assert verdict.at_zero.replay() and verdict.at_nonzero.replay()
        assert verdict.witness is None


def test_the_chain_of_50_states_decides_well_under_a_second():
    a, b = chain(25)
    start = time.perf_counter()
    verdict = strong_structural_controllability(a, b)
    assert time.perf_counter() - start < 0.5
    assert verdict.status == "controllable"
    assert len(verdict.at_zero.steps) == len(verdict.at_nonzero.steps) == 50


@pytest.mark.parametrize("k", [2, 3])
def test_small_chains_agree_with_exact_kalman_ranks(k):
    a, b = chain(k)
    rng_values = [1, -1, 2, sp.Rational(1, 3), -3]
    for shift in range(5):
        A = sp.Matrix(2 * k, 2 * k, [0 if a[i][j] == "0" else rng_values[(i + 2 * j + shift) % 5]
                                     for i in range(2 * k) for j in range(2 * k)])
        B = sp.Matrix(2 * k, 1, lambda i, j: 0 if b[i][j] == "0" else 1)
        assert kalman_rank(A, B) == 2 * k


def test_forcing_the_middle_mass_of_three_is_not_strongly_controllable():
    a, b = chain(3, force_on=1)
    verdict = strong_structural_controllability(a, b)
    assert verdict.status == "uncontrollable"
    assert verdict.at_zero.complete and not verdict.at_nonzero.complete
    w = verdict.witness
    assert w.check() and w.eigenvalue == 1
    assert conforms(w.a, a) and conforms(w.b, b)
    assert kalman_rank(w.a, w.b) < 6


# --------------------------------------------------------------------------- explicit patterns


def expect_uncontrollable(a, b):
    verdict = strong_structural_controllability(a, b)
    assert verdict.status == "uncontrollable", verdict.detail
    w = verdict.witness
    assert w.check() and conforms(w.a, a) and conforms(w.b, b)
    assert kalman_rank(w.a, w.b) < len(a)
    return verdict


def test_a_node_the_input_does_not_reach():
    # x0 drives x1, the input drives x1: x0 is never reached
    verdict = expect_uncontrollable(["?0", "*?"], ["0", "*"])
    assert verdict.at_zero.unforced == (0,)


def test_two_nodes_driven_alike_are_forced_symmetric():
    # x0 -> x1, x0 -> x2, same structure: a realisation makes them indistinguishable
    verdict = expect_uncontrollable(["?00", "*?0", "*0?"], ["*", "0", "0"])
    assert set(verdict.at_zero.unforced) == {1, 2}


def test_the_three_node_path_of_monshizadeh_zhang_camlibel():
    # undirected path 0 - 1 - 2, free diagonal: an end leader is a zero forcing set,
    # the middle one is not (two white neighbours)
    path = ["?*0", "*?*", "0*?"]
    assert strong_structural_controllability(path, ["*", "0", "0"]).status == "controllable"
    verdict = expect_uncontrollable(path, ["0", "*", "0"])
    assert set(verdict.at_zero.unforced) == {0, 2}
    # the free diagonal makes both tests one
    assert verdict.at_zero.pattern == verdict.at_nonzero.pattern


def test_a_nonzero_loop_decides_what_a_free_one_cannot():
    # x1' = a x0, x2' = b x0 + c x2: controllable iff c != 0
    a_loop = ["000", "*00", "*0*"]
    assert strong_structural_controllability(a_loop, ["*", "0", "0"]).status == "controllable"
    verdict = expect_uncontrollable(["000", "*00", "*0?"], ["*", "0", "0"])
    assert verdict.witness.a[2, 2] == 0


def test_integrators_in_series_and_a_lone_loop():
    assert strong_structural_controllability(["0*", "00"], ["0", "*"]).status == "controllable"
    # x' = a x + b u with b possibly 0
    expect_uncontrollable(["*"], ["?"])
    assert strong_structural_controllability(["?"], ["*"]).status == "controllable"
    # no input at all
    expect_uncontrollable(["0*", "*0"], [])


def test_the_nonzero_eigenvalue_test_catches_two_equal_loops():
    # x0' = a x0 + b0 u, x1' = a1 x1 + b1 u, all nonzero: full rank at lambda = 0, but
    # uncontrollable when a0 = a1 (one eigenvalue, two decoupled modes)
    verdict = strong_structural_controllability(["*0", "0*"], ["*", "*"])
    assert verdict.status == "uncontrollable"
    assert verdict.at_zero.complete and not verdict.at_nonzero.complete
    w = verdict.witness
    assert w.a[0, 0] == w.a[1, 1] and kalman_rank(w.a, w.b) < 2


def test_replay_rejects_a_forged_forcing_sequence():
    run = Forcing.run("[A B]", ("**0", "***", "0**"))
    assert not run.complete
    forged = Forcing("[A B]", run.pattern, ((1, 0), (0, 1), (2, 2)), ())
    assert not forged.replay()
    good = Forcing.run("[A B]", ("0*0", "00*"))
    assert good.replay()
    assert not Forcing("[A B]", good.pattern, good.steps[:1], ()).replay()


def test_malformed_patterns_are_refused():
    with pytest.raises(ValueError):
        strong_structural_controllability(["0*", "0"], ["0", "*"])
    with pytest.raises(ValueError):
        strong_structural_controllability(["0x", "00"], ["0", "*"])
    with pytest.raises(ValueError):
        strong_structural_controllability(["0*", "00"], ["0"])


# --------------------------------------------------------------------------- random patterns

NONZERO_VALUES = [1, -1, 2, -2, 3, sp.Rational(1, 2), sp.Rational(-3, 2)]
ANY_VALUES = [0, 0, 1, -1, 2, sp.Rational(-1, 2)]


def with_spine(a, b, order):
    """Input -> order[0] -> order[1] -> ... as '*' entries: controllable ones come up often."""
    b[order[0]][0] = "*"
    for u, v in zip(order, order[1:], strict=False):
        a[v][u] = "*"


@st.composite
def patterns(draw, cells="0*?"):
    n = draw(st.integers(1, 4))
    m = draw(st.integers(1, 2))
    cell = st.sampled_from(cells)
    a = [[draw(cell) for _ in range(n)] for _ in range(n)]
    b = [[draw(cell) for _ in range(m)] for _ in range(n)]
    if draw(st.booleans()):
        with_spine(a, b, draw(st.permutations(range(n))))
    return ["".join(r) for r in a], ["".join(r) for r in b]


def realise(draw, pattern) -> sp.Matrix:
    rows, cols = len(pattern), len(pattern[0])

    def value(c):
        if c == "0":
            return sp.Integer(0)
        return sp.sympify(draw(st.sampled_from(NONZERO_VALUES if c == "*" else ANY_VALUES)))

    return sp.Matrix(rows, cols, [value(c) for row in pattern for c in row])


def check_pattern(data, a, b):
    verdict = strong_structural_controllability(a, b)
    assert verdict.status in ("controllable", "uncontrollable"), verdict.detail
    n = len(a)
    if verdict.status == "controllable":
        assert verdict.at_zero.replay() and verdict.at_nonzero.replay()
        for _ in range(6):
            A, B = realise(data.draw, a), realise(data.draw, b)
            assert kalman_rank(A, B) == n, (a, b, A, B)
    else:
        w = verdict.witness
        assert w.check() and conforms(w.a, a) and conforms(w.b, b)
        assert kalman_rank(w.a, w.b) < n, (a, b, w.a, w.b)


@settings(max_examples=150, deadline=None)
@given(patterns(), st.data())
def test_random_three_valued_patterns_agree_with_exact_kalman_ranks(pattern, data):
    check_pattern(data, *pattern)


@settings(max_examples=150, deadline=None)
@given(patterns("00**"), st.data())
def test_random_zero_nonzero_patterns_agree_with_exact_kalman_ranks(pattern, data):
    check_pattern(data, *pattern)


@settings(max_examples=100, deadline=None)
@given(patterns("0**?"), st.data())
def test_random_dense_patterns_agree_with_exact_kalman_ranks(pattern, data):
    check_pattern(data, *pattern)


def test_random_patterns_are_often_controllable():
    """The Hypothesis tests are not vacuous: both verdicts occur in their distribution."""
    import random

    rnd = random.Random(7)
    seen = {"controllable": 0, "uncontrollable": 0}
    for _ in range(400):
        n, m = rnd.randint(1, 4), rnd.randint(1, 2)
        a = [[rnd.choice("0*?") for _ in range(n)] for _ in range(n)]
        b = [[rnd.choice("0*?") for _ in range(m)] for _ in range(n)]
        with_spine(a, b, rnd.sample(range(n), n))
        status = strong_structural_controllability(["".join(r) for r in a],
                                                   ["".join(r) for r in b]).status
        seen[status] += 1
    assert min(seen.values()) > 100, seen


# --------------------------------------------------------------------------- a symbolic pair


x1, x2, k = sp.symbols("x1 x2 k", real=True)


def test_three_valued_reading_of_a_symbolic_pair():
    A = sp.Matrix([[x1, 0, (x1 + 1)**2 - x1**2 - 2 * x1 - 1],
                   [1 + x1**2, x1 - x1, sp.sin(x2)**2 + sp.cos(x2)**2 - 1],
                   [k * x1, sp.sqrt(2) - 1, x2]])
    B = sp.Matrix([0, 1, 0])
    box = [(1, 2), (-1, 1)]
    p = three_valued_pattern(A, B, (x1, x2), box)
    assert p.a == ("*00", "*00", "?*?") and p.b == ("0", "*", "0")
    how = {(e.matrix, e.row, e.col): e.how for e in p.entries}
    assert how[("A", 0, 0)] == "sign" and how[("A", 1, 0)] == "sign"
    assert how[("A", 0, 2)] == how[("A", 1, 2)] == how[("A", 1, 1)] == "zero"
    assert how[("A", 2, 0)] == "foreign" and how[("A", 2, 1)] == "constant"
    assert how[("A", 2, 2)] == "undecided" and how[("B", 1, 0)] == "constant"
    assert "x2 vanishes" in p.detail()
    # x1 on [-1, 1] may vanish; 1 + x1**2 may not
    q = three_valued_pattern(A, B, (x1, x2), [(-1, 1), (-1, 1)])
    assert q.a[0][0] == "?" and q.a[1][0] == "*"


def test_certificate_of_a_symbolic_pair_over_a_box():
    A = sp.Matrix([[0, x1], [1 + x1**2, 0]])
    B = sp.Matrix([0, 1])
    cert = certify_structurally_controllable(A, B, (x1,), [(1, 2)])
    assert cert.status == "controllable" and "every state" in cert.detail
    # x1 = 0 is in the box and the pair is uncontrollable there: never "uncontrollable"
    cert = certify_structurally_controllable(A, B, (x1,), [(-1, 1)])
    assert cert.status == "not decided"
    assert cert.verdict.status == "uncontrollable"
    assert kalman_rank(A.subs(x1, 0), B) < 2


def test_certificate_of_a_hardening_spring_chain():
    """Three masses, springs kl + kc (p_i - p_j)**2, force on the first: every entry is
    read off the box by sign proofs, and the pattern decides."""
    kl, kc, c = 1, sp.Rational(1, 2), sp.Rational(1, 5)
    p = sp.symbols("p0:3", real=True)
    n = 6
    A = sp.zeros(n, n)
    for i in range(3):
        A[2 * i, 2 * i + 1] = 1
        A[2 * i + 1, 2 * i + 1] = -c
        for j in (i - 1, i + 1):
            if 0 <= j < 3:
                s = kl + kc * (p[i] - p[j])**2
                A[2 * i + 1, 2 * j] += s
                A[2 * i + 1, 2 * i] -= s
    B = sp.zeros(n, 1)
    B[1, 0] = 1
    cert = certify_structurally_controllable(A, B, p, [(-1, 1)] * 3)
    assert cert.status == "controllable", cert.detail
