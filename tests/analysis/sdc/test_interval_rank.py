"""The interval-regularity proof of controllability, against an exact oracle.

:func:`proofs.controllability.certify_regular` proves rank K(x) = n on a box without a
minor.  A fuzzer draws small pairs with polynomial entries (so the oracle is exact):
whenever the prover says ``proved``, the exact Kalman determinant (one input) or the
exact Gram determinant det(K K^T) (several) must keep one strict sign on a grid of
rational states of the box, and have no sign change along any grid edge (a sign change
is a rank drop inside the box: a false proof).  Rank drops are planted on purpose in
half of the draws.  The recheck of :mod:`analysis.sdc._recheck` must accept every
proof the prover gives and refuse a tampered tree.
"""
from __future__ import annotations

import itertools
from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.sdc._loader import load_sdc
from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._pair import _from_regularity, _regularity, controllability
from vehicle_workbench.analysis.sdc._recheck import Certificate, certificate_of
from vehicle_workbench.proofs.controllability import certify_regular
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.infra.errors import RecheckFailed

X = sp.symbols("x1 x2 x3", real=True)


def _poly(draw, names, degree=2):
    terms = draw(st.lists(st.tuples(st.integers(-3, 3), st.integers(0, degree),
                                    st.sampled_from(names)), min_size=0, max_size=3))
    constant = draw(st.integers(-3, 3))
    return sp.Integer(constant) + sum((sp.Integer(c) * s ** k for c, k, s in terms),
                                      sp.Integer(0))


@st.composite
def pairs(draw):
    n = draw(st.integers(2, 3))
    m = draw(st.integers(1, 2))
    names = X[:n]
    A = sp.Matrix(n, n, lambda i, j: _poly(draw, names) if draw(st.booleans()) else 0)
    B = sp.Matrix(n, m, lambda i, j: _poly(draw, names, 1))
    if draw(st.booleans()):  # plant a rank drop: an input gain that vanishes in the box
        i = draw(st.integers(0, n - 1))
        B[i, 0] = names[draw(st.integers(0, n - 1))] - sp.Rational(draw(st.integers(-2, 2)), 3)
    return A, B, names


def _oracle(A, B, names, grid=7):
    """The exact sign of det K (or det K K^T) at the rational grid points of [-1, 1]^n;
    None when some grid point or a sign change along a grid edge shows a rank drop."""
    n, m = B.shape
    K = sp.Matrix.hstack(*[A ** k * B for k in range(n)])
    g = K.det() if m == 1 else (K * K.T).det()
    g = sp.Poly(sp.expand(g), *names)
    ticks = [Fraction(-1) + Fraction(2 * i, grid - 1) for i in range(grid)]
    signs = {}
    for point in itertools.product(ticks, repeat=n):
        value = g.eval(dict(zip(names, [sp.Rational(p.numerator, p.denominator)
                                        for p in point])))
        if value == 0:
            return None
        signs[point] = value > 0
    for point, sign in signs.items():
        for k in range(n):
            nxt = list(point)
            i = ticks.index(point[k])
            if i + 1 < grid:
                nxt[k] = ticks[i + 1]
                if signs[tuple(nxt)] != sign and m == 1:
                    return None
    return True


@settings(max_examples=120, deadline=None)
@given(pairs())
def test_a_proof_by_interval_regularity_is_never_contradicted_by_the_exact_oracle(pair):
    A, B, names = pair
    cert = certify_regular(A, B, names, [(-1.0, 1.0)] * len(names),
                           budget=Budget(None, max_boxes=300))
    if cert.status != "proved":
        return
    assert _oracle(A, B, names) is True, (A, B)
    # m > 1: the Gram determinant is >= 0; a zero on the grid is a rank drop (checked
    # above); every grid state must also have the exact full rank
    K = sp.Matrix.hstack(*[A ** k * B for k in range(len(names))])
    for point in itertools.product([-1, 0, 1], repeat=len(names)):
        assert K.subs(dict(zip(names, point))).rank() == len(names), (A, B, point)


def test_a_planted_zero_is_never_proved_however_many_boxes():
    x1, x2 = X[:2]
    A = sp.Matrix([[0, 1], [-1 - x2 ** 2, x1]])
    for zero in (sp.Rational(1, 3), sp.sqrt(2) / 3, sp.Rational(-1, 7)):
        B = sp.Matrix([[0], [(x1 - zero) * (2 + sp.cos(x2))]])
        cert = certify_regular(A, B, (x1, x2), [(-1.0, 1.0), (-1.0, 1.0)],
                               budget=Budget(None, max_boxes=3000))
        assert cert.status == "unknown" and 0.9 < cert.certified_fraction < 1


EXAMPLES = ["cart_pole", "two_link_arm", "planar_quadrotor", "pendulum", "attitude",
            "cart_pole_textbook", "two_link_arm_coriolis", "quadrotor_hover"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_recheck_replays_every_interval_proof_and_refuses_a_tampered_tree(name):
    from importlib.resources import files

    model = load_sdc(files("vehicle_workbench.analysis.sdc") / "examples" / f"{name}.sdc.toml")
    result = _from_regularity(_regularity(model, Budget(60.0, max_boxes=1000)))
    assert result.status == "proved" and result.extra["path"] == "interval"
    cert = certificate_of(result, model)
    assert "regular" in cert.recheck(model, {}).rechecked
    # a leaf given columns that are dependent (B's first column twice) must fail
    tree = cert.data["_tree"]
    leaf = tree
    while leaf[0] == "split":
        leaf = leaf[3]
    bad_leaf = ("leaf", (0,) * len(leaf[1]), "preconditioned", ())
    bad = bad_leaf if tree[0] == "leaf" else (*tree[:3], bad_leaf, tree[4])
    forged = Certificate(cert.property, cert.path, cert.theorem, {**cert.data, "_tree": bad})
    with pytest.raises(RecheckFailed):
        forged.recheck(model, {})
    # a cover with an open piece, or a split outside its box, is no proof either
    for tampered in (("open",), ("split", 0, 1e9, tree, tree)):
        forged = Certificate(cert.property, cert.path, cert.theorem,
                             {**cert.data, "_tree": tampered})
        with pytest.raises(RecheckFailed):
            forged.recheck(model, {})


def test_the_dense_plants_the_minors_cannot_expand_are_decided_by_intervals():
    """The textbook cart-pole (m l thdot^2 sin th in the thdot column): no exact minor
    fits, the intervals prove it without one."""
    th, thd, x, xd = sp.symbols("th thdot x xdot", real=True)
    u = sp.Symbol("u", real=True)
    M, m_, length, g = 1, sp.Rational(1, 10), sp.Rational(1, 2), sp.Rational(981, 100)
    D = M + m_ * sp.sin(th) ** 2
    s, c = sp.sinc(th), sp.cos(th)
    A = sp.Matrix([[0, 1, 0, 0], [0, 0, -m_ * g * c * s / D, m_ * length * thd * sp.sin(th) / D],
                   [0, 0, 0, 1],
                   [0, 0, (M + m_) * g * s / (length * D), -m_ * thd * sp.sin(th) * c / D]])
    B = sp.Matrix([0, 1 / D, 0, -c / (length * D)])
    states = [x, xd, th, thd]
    model = sdc_model("cart_pole_textbook", states, [u], f=A * sp.Matrix(states), B=B, A=A,
                      domain={x: (-1, 1), xd: (-1, 1), th: (-0.5, 0.5), thd: (-1, 1)})
    # the interval path alone (check-sdc reaches block forcing first on this plant)
    result = _from_regularity(_regularity(model, Budget(60.0)))
    assert result.status == "proved" and result.extra["path"] == "interval"
    assert "interval Gaussian elimination" in result.detail
    assert controllability(model, budget=Budget(60.0)).status == "proved"
