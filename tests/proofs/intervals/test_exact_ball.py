"""The one number-to-ball conversion and the one mean-value form of
vehicle_workbench.proofs.intervals (used by the enclosures, the sign certificates and
the pointwise PBH tests alike)."""
from __future__ import annotations

from decimal import Decimal
from fractions import Fraction

import flint
import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.proofs.controllability import MatrixAtPoint
from vehicle_workbench.proofs.intervals import (
    ArbFunction,
    Box,
    Enclosure,
    bounds,
    exact_ball,
    interval,
    mean_value_form,
)

x, y = sp.symbols("x y", real=True)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_a_float_is_its_exact_binary_value(v):
    ball = exact_ball(v)
    assert ball.is_exact()
    p, q = v.as_integer_ratio()
    assert ball == flint.arb(flint.fmpq(p, q)) and ball.mid() == flint.arb(v).mid()


@pytest.mark.parametrize(("value", "rational"), [
    (3, flint.fmpq(3)), (np.int64(-7), flint.fmpq(-7)), (Fraction(1, 3), flint.fmpq(1, 3)),
    ("1/10", flint.fmpq(1, 10)), ("0.35", flint.fmpq(7, 20)), ("-1e-5", flint.fmpq(-1, 10**5)),
    (Decimal("0.1"), flint.fmpq(1, 10)), (sp.Rational(-2, 7), flint.fmpq(-2, 7)),
    (sp.Float("0.5"), flint.fmpq(1, 2)), (np.float32(0.25), flint.fmpq(1, 4)),
])
def test_every_kind_of_number_is_enclosed(value, rational):
    ball = exact_ball(value)
    assert ball.contains(rational)
    if rational.q == 1 or rational.q & (rational.q - 1) == 0:     # integer or dyadic
        assert ball.is_exact()


def test_decimal_strings_are_tight_at_the_working_precision():
    with flint.ctx.workdps(50):
        ball = exact_ball("0.123456789012345678901234567890123456789")
        assert ball.rad() < flint.arb("1e-50")


def test_mpmath_numbers_are_taken_as_their_dyadic_value():
    with mpmath.workdps(50):
        v = mpmath.mpf(1) / 3
        with flint.ctx.workdps(60):
            ball = exact_ball(v)
            assert ball.is_exact()
            assert ball.mid().man_exp() == tuple(int(k) for k in v.man_exp)
    with pytest.raises(ValueError):
        exact_ball(mpmath.inf)


@pytest.mark.parametrize("value", [sp.pi, sp.Symbol("z"), sp.I, sp.oo, object(), None])
def test_non_rational_values_are_refused(value):
    with pytest.raises(TypeError):
        exact_ball(value)


def test_an_arb_ball_is_returned_as_it_is():
    ball = interval(1, 2)
    assert exact_ball(ball) is ball


def test_the_pointwise_pbh_evaluator_uses_the_same_conversion():
    at = MatrixAtPoint(sp.Matrix([[x, x**2]]), (x,))
    third = at.balls(["1/3"], dps=30)[0][0]
    with flint.ctx.workdps(30):
        assert third.mid() == exact_ball("1/3").mid() and third.rad() == exact_ball("1/3").rad()
    assert at.balls([0.5])[0][1] == flint.arb(flint.fmpq(1, 4))


EXPRS = [x**2 * y - x, sp.sin(x) * sp.exp(y), x * y / (3 + x**2)]


@given(st.sampled_from(EXPRS), st.floats(-2, 2), st.floats(-2, 2), st.floats(1e-3, 0.3),
       st.floats(0, 1), st.floats(0, 1))
def test_the_mean_value_form_encloses_the_range(expr, a, b, r, u, v):
    f = ArbFunction(expr, (x, y))
    grad = [ArbFunction(sp.diff(expr, s), (x, y)) for s in (x, y)]
    balls = [interval(a - r, a + r), interval(b - r, b + r)]
    at_m, enc = mean_value_form(f, grad, balls, (a, b))
    direct = f([exact_ball(a), exact_ball(b)])
    assert (at_m.mid(), at_m.rad()) == (direct.mid(), direct.rad())
    px, py = a - r + 2 * r * u, b - r + 2 * r * v          # a point of the box
    value = float(expr.subs({x: px, y: py}).evalf(30))
    lo, hi = bounds(enc)
    assert lo - 1e-12 <= value <= hi + 1e-12


def test_the_mean_value_form_is_quadratically_tight():
    f, df = ArbFunction(x**3, (x,)), ArbFunction(3 * x**2, (x,))
    widths = []
    for r in (1e-2, 1e-3):
        _, enc = mean_value_form(f, [df], [interval(1 - r, 1 + r)], [1.0])
        lo, hi = bounds(enc)
        widths.append(hi - lo - 6 * r)                   # overestimation beyond f'(1) 2r
    assert widths[1] < widths[0] / 50


def test_enclosure_is_the_natural_extension_intersected_with_the_mean_value_form():
    expr = x * y - x
    box = Box((0.9, 0.9), (1.1, 1.1))
    natural = bounds(ArbFunction(expr, (x, y))(box.balls()))
    enc = Enclosure(expr, (x, y), mean_value=True)
    _, mv = mean_value_form(enc.f, enc.grad, box.balls(), box.midpoint())
    assert enc.box(box) == (max(natural[0], bounds(mv)[0]), min(natural[1], bounds(mv)[1]))
    assert Enclosure(expr, (x, y), mean_value=False).box(box) == natural
    assert Enclosure(sp.Abs(x) - y, (x, y), mean_value=True).grad is None   # not smooth
