"""Exact Kalman minors (vehicle_workbench.proofs.controllability._kalman_minors) against
sympy's own ``Matrix.det`` and ``Matrix.rank`` of ``K = [B, AB, ..., A^{n-1}B]``.
"""
from __future__ import annotations

import itertools

import numpy as np
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors, subsets_at

x = sp.Symbol("x", real=True)
rationals = st.fractions(min_value=-3, max_value=3, max_denominator=4).map(sp.Rational)


def kalman(A: sp.Matrix, B: sp.Matrix) -> sp.Matrix:
    blocks, block = [], B
    for _ in range(A.shape[0]):
        blocks.append(block)
        block = A * block
    return sp.Matrix.hstack(*blocks)


@st.composite
def pairs(draw, state_dependent=False):
    n = draw(st.integers(2, 3))
    m = draw(st.integers(1, 2))
    # sparse entries, so that rank-deficient pairs (zero minors) come up too
    entry = st.one_of(st.just(sp.Integer(0)), rationals)
    A = sp.Matrix(n, n, lambda i, j: draw(entry))
    B = sp.Matrix(n, m, lambda i, j: draw(entry))
    if state_dependent:
        i, j = draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1))
        A[i, j] += draw(rationals) * x
    return A, B


@settings(max_examples=25)
@given(pairs())
def test_minors_are_sympys_determinants_and_find_the_rank(pair):
    A, B = pair
    n = A.shape[0]
    problem = KalmanMinors(A, B, (x,), [(-1, 1)])
    K = kalman(A, B)
    nonzero = 0
    for cols in itertools.combinations(range(K.shape[1]), n):
        det = K[:, list(cols)].det()
        minor = problem.minor(cols)
        if det == 0:
            assert minor is None
        else:
            nonzero += 1
            assert sp.simplify(minor.expression - det) == 0
            assert minor.factors == ()  # a constant pair: a nonzero constant minor
    assert (nonzero > 0) == (K.rank() == n)


@settings(max_examples=15)
@given(pairs(state_dependent=True))
def test_state_dependent_minors_are_the_determinant_with_its_distinct_factors(pair):
    A, B = pair
    n = A.shape[0]
    problem = KalmanMinors(A, B, (x,), [(-1, 1)])
    K = kalman(A, B)
    for cols in itertools.combinations(range(K.shape[1]), n):
        det = sp.cancel(K[:, list(cols)].det())
        minor = problem.minor(cols)
        if det == 0:
            assert minor is None
            continue
        assert sp.cancel(minor.expression - det) == 0
        # the distinct factors of det (a polynomial in x here), without multiplicity
        expected = {sp.Poly(f, x).monic() for f, _ in sp.factor_list(det)[1]}
        assert {sp.Poly(f, x).monic() for f in minor.numerator_factors} == expected
        assert minor.denominator_factors == ()


def test_columns_are_labelled_by_their_power_of_a():
    problem = KalmanMinors(sp.zeros(3, 3), sp.ones(3, 2), (x,), [(-1, 1)])
    assert [problem.label(c) for c in (0, 1, 2, 5)] == [
        "B[:,0]", "B[:,1]", "A B[:,0]", "A^2 B[:,1]"]


def test_transcendental_atoms_become_symbols_and_come_back():
    A = sp.Matrix([[0, 1], [-1, 0]])
    B = sp.Matrix([[0], [sp.cos(x) * sp.sqrt(x + 2)]])
    minor = KalmanMinors(A, B, (x,), [(-1, 1)]).minor((0, 1))
    assert sp.simplify(minor.expression - kalman(A, B).det()) == 0
    assert set(minor.numerator_factors) == {sp.cos(x), sp.sqrt(x + 2)}


def test_subsets_at_picks_independent_columns():
    A = sp.Matrix([[0, 0], [1, 0]])
    B = sp.Matrix([[sp.cos(x), sp.sin(x)], [0, 0]])
    problem = KalmanMinors(A, B, (x,), [(-3, 3)])
    for point in (0.0, 1.5707963, 0.7):
        cols = subsets_at(problem, np.array([point]), None)
        K = np.array(kalman(A, B).subs(x, point).evalf(), dtype=float)
        assert len(cols) == 2 and abs(np.linalg.det(K[:, list(cols)])) > 1e-6
    # a pair of rank 1 everywhere has no independent pair of columns
    flat = KalmanMinors(sp.zeros(2, 2), sp.Matrix([[1], [1]]), (x,), [(-1, 1)])
    assert subsets_at(flat, np.array([0.0]), None) is None
