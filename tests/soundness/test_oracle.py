"""The exact oracle of the soundness fuzzer, against hand-worked cases and a second route.

The second route is the PBH test on exact roots: for every irreducible factor ``p`` over Q
of ``det(sI - A)`` with a root of nonnegative real part, the rank of ``[A - lambda I, B]``
at a root ``lambda`` of ``p``, computed by sympy over ``Q(lambda)`` (exact; the rank is
the same at every conjugate root since A and B are rational).  The oracle itself goes
through the Kalman matrix, its left null space and Hurwitz determinants, so the two
share nothing but the definitions.
"""
from __future__ import annotations

import sys
from fractions import Fraction
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sympy.polys.matrices import DomainMatrix

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from oracle import (  # noqa: E402
    controllable,
    detectable,
    exact_state_values,
    is_hurwitz,
    rank_deficient,
    row_space_basis,
    stabilizable,
    uncontrollable_polynomial,
)

M = sp.Matrix
S = sp.Symbol("s")
Y = sp.Symbol("y", real=True)


# -- hand-worked cases ---------------------------------------------------------------------------
def test_unstable_mode_not_actuated_is_not_stabilizable():
    A, B = M([[1, 0], [0, -1]]), M([[0], [1]])
    assert not controllable(A, B) and rank_deficient(A, B)
    assert uncontrollable_polynomial(A, B) == [1, -1]
    assert not stabilizable(A, B)


def test_stable_mode_not_actuated_is_stabilizable():
    A, B = M([[-1, 0], [0, 2]]), M([[0], [1]])
    assert not controllable(A, B)
    assert uncontrollable_polynomial(A, B) == [1, 1]
    assert stabilizable(A, B)


def test_lost_mode_at_zero_is_not_stabilizable():
    A, B = M([[0, 0], [0, -1]]), M([[0], [1]])
    assert uncontrollable_polynomial(A, B) == [1, 0]
    assert not stabilizable(A, B)


def test_lost_oscillator_is_not_stabilizable():
    A, B = M([[0, 1, 0], [-1, 0, 0], [0, 0, -1]]), M([[0], [0], [1]])
    assert uncontrollable_polynomial(A, B) == [1, 0, 1]
    assert not stabilizable(A, B)


def test_double_integrator_is_controllable():
    A, B = M([[0, 1], [0, 0]]), M([[0], [1]])
    assert controllable(A, B) and stabilizable(A, B) and not rank_deficient(A, B)
    assert uncontrollable_polynomial(A, B) == [1]
    assert not controllable(A, M([[1], [0]]))     # input on the wrong state


def test_coupled_unstable_state_reached_through_the_chain():
    # x1' = x1 + x2, x2' = u: x1 is reached through x2
    A, B = M([[1, 1], [0, 0]]), M([[0], [1]])
    assert controllable(A, B)


def test_no_inputs_and_zero_inputs():
    A = M([[-1, 1], [0, -2]])
    assert uncontrollable_polynomial(A, sp.zeros(2, 0)) == [1, 3, 2]
    assert stabilizable(A, sp.zeros(2, 0)) and stabilizable(A, sp.zeros(2, 1))
    assert not controllable(A, sp.zeros(2, 1))
    assert not stabilizable(M([[-1, 0], [0, 0]]), sp.zeros(2, 1))


def test_uncontrollable_part_of_a_non_diagonal_pair():
    # x1' = 2 x1 - x2 + u, x2' = x2: the left vector [0, 1] is lost, mode 1
    A, B = M([[2, -1], [0, 1]]), M([[1], [0]])
    assert uncontrollable_polynomial(A, B) == [1, -1]
    # same pair in other coordinates T: (T A T^-1, T B)
    T = M([[1, 1], [1, 2]])
    assert uncontrollable_polynomial(T * A * T.inv(), T * B) == [1, -1]


def test_detectability():
    A = M([[0, 1], [0, 0]])
    assert detectable(A, M([[1, 0], [0, 0]]))        # position measured: observable
    assert not detectable(A, M([[0, 0], [0, 1]]))    # velocity only: position lost at 0
    assert detectable(M([[-1, 0], [0, -2]]), sp.zeros(2))
    assert not detectable(M([[-1, 0], [0, 0]]), sp.zeros(2))
    assert detectable(M([[1, 0], [0, -1]]), M([[1, 0], [0, 0]]))
    assert not detectable(M([[1, 0], [0, -1]]), M([[0, 0], [0, 1]]))
    # a singular, non-diagonal weight: ker Q = span [1, -1]
    Q = M([[1, 1], [1, 1]])
    assert row_space_basis(Q) == M([[1, 1]])
    assert not detectable(M([[1, 0], [0, 1]]), Q)
    assert detectable(M([[-1, 0], [0, -1]]), Q)


@pytest.mark.parametrize("coeffs, expected", [
    ([1], True), ([5], True), ([-2], True),
    ([1, 1], True), ([1, 0], False), ([1, -1], False), ([-1, -2], True),
    ([1, 3, 2], True), ([1, 0, 1], False), ([1, 1, 0], False), ([1, -1, 2], False),
    ([1, 3, 3, 1], True), ([1, 1, 1, 1], False), ([1, 2, 2, 1], True),
    ([1, 0, 0, 0], False), ([0, 0, 1, 1], True),
    ([1, 4, 6, 4, 1], True), ([1, 1, 2, 1, 1], False),
])
def test_hurwitz_by_hand(coeffs, expected):
    assert is_hurwitz([Fraction(c) for c in coeffs]) is expected
    assert is_hurwitz(sp.Poly(coeffs[next((i for i, c in enumerate(coeffs) if c), 0):], S)) \
        is expected


def test_exact_state_values():
    x1, x2 = sp.symbols("x1 x2", real=True)
    A = M([[sp.sin(x1), x1 * x2], [1 - sp.cos(x1), 0]])
    B = M([[x2], [1 + x2**2]])
    A0, B0 = exact_state_values(A, B, [x1, x2], {x1: sp.pi / 2, x2: 0})
    assert A0 == M([[1, 0], [1, 0]]) and B0 == M([[0], [1]])
    # x1 x2 = pi/6 is not rational
    assert exact_state_values(A, B, [x1, x2], {x1: sp.pi / 2, x2: sp.Rational(1, 3)}) is None
    assert exact_state_values(A, B, [x1, x2], {x1: sp.pi, x2: 0}) is not None
    assert exact_state_values(A, B, [x1, x2], {x1: sp.Rational(1, 3), x2: 0}) is None
    assert exact_state_values(A, B, [x1, x2], {"x1": 0, "x2": "1/2"}) == (
        M([[0, 0], [0, 0]]), M([[sp.Rational(1, 2)], [sp.Rational(5, 4)]]))


# -- the second route -----------------------------------------------------------------------------
def _has_root_in_closed_right_half(p: sp.Poly) -> bool:
    if p.degree() <= 2:
        return any(bool(sp.re(r) >= 0) for r in sp.roots(p, multiple=True))
    # an irreducible p of degree 3 has no root with Re = 0 (a root i b would bring -i b,
    # leaving a rational third root), so 50 digits decide the sign
    assert p.degree() == 3
    return any(sp.re(r) > -sp.Float("1e-30") for r in p.nroots(n=50))


def _pbh_rank(A: sp.Matrix, B: sp.Matrix, p: sp.Poly) -> int:
    """rank [A - lambda I, B] at a root lambda of the irreducible p, over Q(lambda)."""
    n = A.rows
    if p.degree() == 1:
        lam = -p.all_coeffs()[1] / p.all_coeffs()[0]
        return (A - lam * sp.eye(n)).row_join(B).rank()
    alpha = sp.CRootOf(p, 0)
    K = sp.QQ.algebraic_field(alpha)
    a = K.from_sympy(alpha)
    rows = [[K.from_sympy(A[i, j]) - (a if i == j else K.zero) for j in range(n)]
            + [K.from_sympy(B[i, j]) for j in range(B.cols)] for i in range(n)]
    return DomainMatrix(rows, (n, n + B.cols), K).rank()


def pbh_stabilizable(A: sp.Matrix, B: sp.Matrix) -> bool:
    """PBH: every eigenvalue with Re >= 0 has rank [A - lambda I, B] = n."""
    for p, _ in sp.factor_list(A.charpoly(S).as_expr(), S)[1]:
        p = sp.Poly(p, S)
        if _has_root_in_closed_right_half(p) and _pbh_rank(A, B, p) < A.rows:
            return False
    return True


ENTRIES = st.sampled_from([0, 0, 0, 1, -1, 2, -2, 3])


@st.composite
def pairs(draw):
    n = draw(st.integers(1, 3))
    m = draw(st.integers(0, 2))
    A = M(n, n, [draw(ENTRIES) for _ in range(n * n)])
    B = M(n, m, [draw(ENTRIES) for _ in range(n * m)])
    return A, B


SETTINGS = settings(max_examples=300, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(pairs())
def test_stabilizable_agrees_with_pbh(pair):
    A, B = pair
    assert stabilizable(A, B) == pbh_stabilizable(A, B), (A, B)


@SETTINGS
@given(pairs())
def test_uncontrollable_polynomial_holds_the_pbh_modes(pair):
    A, B = pair
    n = A.rows
    K = M.hstack(*[A**k * B for k in range(n)]) if B.cols else sp.zeros(n, 0)
    unc = sp.Poly([sp.Rational(c.numerator, c.denominator)
                   for c in uncontrollable_polynomial(A, B)], S)
    assert unc.degree() == n - K.rank()
    assert controllable(A, B) == (K.rank() == n)
    assert sp.rem(A.charpoly(S), unc).is_zero          # the lost modes are modes of A
    for p, _ in sp.factor_list(A.charpoly(S).as_expr(), S)[1]:
        p = sp.Poly(p, S)
        lost = _pbh_rank(A, B, p) < n
        assert lost == sp.rem(unc, p).is_zero, (A, B, p)


@st.composite
def weights(draw, n):
    G = M(n, n, [draw(st.sampled_from([0, 0, 1, -1, 2])) for _ in range(n * n)])
    return G.T * G


@SETTINGS
@given(st.data())
def test_detectable_agrees_with_pbh_on_the_weight(data):
    A, _ = data.draw(pairs())
    Q = data.draw(weights(A.rows))
    # PBH on observability, with Q itself: ker [A - lambda I; Q] = ker [A - lambda I; Q^1/2]
    expected = pbh_stabilizable(A.T, Q.T)
    assert detectable(A, Q) == expected, (A, Q)


def hurwitz_by_roots(coeffs: list[int]) -> bool:
    p = sp.Poly(coeffs, S)
    if p.degree() == 0:
        return True
    on_axis = sp.expand(p.as_expr().subs(S, sp.I * Y))
    g = sp.gcd(sp.Poly(sp.re(on_axis), Y), sp.Poly(sp.im(on_axis), Y))
    if g.degree() > 0 and g.count_roots() > 0:
        return False                                    # a root on the imaginary axis
    return all(sp.re(r) < 0 for r in p.sqf_part().nroots(n=50))  # off the axis: 50 digits


@settings(max_examples=400, deadline=None, derandomize=True)
@given(st.lists(st.integers(-4, 4), min_size=1, max_size=6).filter(lambda c: c[0] != 0))
def test_hurwitz_agrees_with_the_roots(coeffs):
    assert is_hurwitz([Fraction(c) for c in coeffs]) == hurwitz_by_roots(coeffs), coeffs


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.lists(st.sampled_from([-3, -2, -1, -1, -Fraction(1, 2), 1, 2]),
                min_size=1, max_size=5),
       st.lists(st.tuples(st.integers(-2, 2), st.integers(1, 3)), max_size=2))
def test_hurwitz_on_polynomials_built_from_their_roots(reals, pairs_):
    s = sp.Symbol("s")
    poly = sp.prod([s - sp.sympify(r) for r in reals])
    for a, b in pairs_:
        poly *= (s - a) ** 2 + b**2                    # roots a +- i b
    expected = all(r < 0 for r in reals) and all(a < 0 for a, _ in pairs_)
    assert is_hurwitz(sp.Poly(sp.expand(poly), s)) is expected
