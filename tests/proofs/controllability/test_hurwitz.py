"""The one exact Routh–Hurwitz module (vehicle_workbench.proofs.controllability._hurwitz):
its polynomial and matrix entry points, and exact stabilizability built on it."""
from __future__ import annotations

import numpy as np
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.proofs.controllability import (
    characteristic_coefficients,
    exact_stabilizability,
    hurwitz_determinants,
    hurwitz_minors,
    is_hurwitz,
    is_hurwitz_polynomial,
)

s = sp.Symbol("s")
ROOT = st.integers(-4, 4)


@given(st.lists(st.tuples(ROOT, ROOT), min_size=1, max_size=4), st.integers(-3, 3))
def test_polynomial_test_agrees_with_its_roots(pairs, lead):
    """p with known roots a ± b i (a conjugate pair, or a real root when b = 0)."""
    lead = lead or 1
    factors = [(s - a) if b == 0 else ((s - a) ** 2 + b ** 2) for a, b in pairs]
    p = sp.Poly(lead * sp.prod(factors), s)
    stable = all(a < 0 for a, _ in pairs)
    assert is_hurwitz_polynomial(p) == stable
    assert is_hurwitz_polynomial(p.all_coeffs()) == stable


def test_degenerate_polynomials():
    assert is_hurwitz_polynomial(sp.Poly(3, s))                     # no roots
    assert not is_hurwitz_polynomial([1, 0, 1])                     # ±i
    assert not is_hurwitz_polynomial([1, 1, 0])                     # a root at 0
    assert not is_hurwitz_polynomial([1, 0, 2, 1])                  # a zero a_1
    assert is_hurwitz_polynomial([-2, -3, -1])                      # sign normalised
    assert hurwitz_determinants([1, 2, 3, 1]) == (2, 5, 5)
    assert hurwitz_determinants([sp.Rational(1, 2), 1]) == (1,)


@given(st.integers(1, 4), st.integers(0, 10_000))
def test_the_matrix_entry_point_is_the_polynomial_one(n, seed):
    M = np.random.default_rng(seed).integers(-3, 4, (n, n)) / 2.0
    coeffs = characteristic_coefficients(M)
    assert coeffs == list(sp.Matrix(M.tolist()).applyfunc(sp.nsimplify).charpoly().all_coeffs())
    assert is_hurwitz(M) == is_hurwitz_polynomial(coeffs)
    assert hurwitz_minors(M) == hurwitz_determinants(coeffs)


def test_float_entries_are_taken_exactly():
    # 0.1 is not 1/10: -0.1 + 0.1 cancels exactly, and a tiny positive entry is seen
    assert is_hurwitz([[-0.1, 0.0], [0.0, -1e-300]])
    assert not is_hurwitz([[1e-300, 0.0], [0.0, -1.0]])


def test_exact_stabilizability_uses_the_polynomial_test():
    A = sp.Matrix([[1, 0, 0], [0, -2, 1], [0, 0, -3]])
    ok, p = exact_stabilizability(A, sp.Matrix([[1], [0], [0]]))
    assert ok and sp.expand(p.as_expr() - (s + 2) * (s + 3)) == 0
    ok, p = exact_stabilizability(A, sp.Matrix([[0], [0], [1]]))
    assert not ok and is_hurwitz_polynomial(p) is False
    assert exact_stabilizability(A, sp.Matrix([[1], [1], [1]])) == (True, sp.Poly(1, s))
    # exact constants: every sign decided by arb (the lost mode sqrt(2) > 0, -pi < 0)
    ok, p = exact_stabilizability(sp.Matrix([[sp.sqrt(2)]]), sp.Matrix([[0]]))
    assert not ok and sp.expand(p.as_expr() - (s - sp.sqrt(2))) == 0
    assert exact_stabilizability(sp.Matrix([[-sp.pi]]), sp.Matrix([[0]]))[0] is True
    x = sp.Symbol("x", real=True)
    assert exact_stabilizability(sp.Matrix([[x]]), sp.Matrix([[0]])) is None  # not constant

