"""Removable singularities stay removable: enclosures, derivatives, floats, canonical atoms."""
from __future__ import annotations

import functools
import math

import mpmath
import pytest
import sympy as sp
from hypothesis import example, given
from hypothesis import strategies as st

from vehicle_workbench.proofs.intervals._enclosure import ArbFunction, bounds, interval
from vehicle_workbench.proofs.intervals._removable import (
    RemovableQuotient,
    regularize,
    removable_quotient,
)

x, y, e = sp.symbols("x y e", real=True)
# a friction-like curve and its chord slope about 3/20 (braking-model.md)
MU = (sp.Rational(12801, 10000) * (1 - sp.exp(-sp.Rational(2399, 100) * x))
      - sp.Rational(13, 25) * x) * sp.exp(-x * y / 50)
CHORD = (MU.subs(x, sp.Rational(3, 20) + e) - MU.subs(x, sp.Rational(3, 20))) / e
SECANT = MU.subs(x, sp.Rational(3, 20) + e) / (sp.Rational(3, 20) + e)
ARRHENIUS = (sp.exp(20 * x / (20 + x)) - 1) / x  # the CSTR's phi, removable at x = 0


@functools.cache
def _compiled(expr: sp.Expr, symbols: tuple):
    """(regularised expression, its arb function, its float function)."""
    reg = regularize(expr)
    return reg, ArbFunction(reg, symbols), sp.lambdify(symbols, reg, modules="math")


def _mp_value(expr, point: dict, singular: dict | None = None):
    """Oracle: mpmath at 40 digits, with the limit taken where the quotient is 0/0."""
    f = sp.lambdify(list(point), expr, modules="mpmath")
    with mpmath.workdps(40):
        args = [mpmath.mpf(point[s]) for s in point]
        try:
            return f(*args)
        except ZeroDivisionError:
            k = list(point).index(next(iter(singular)))
            shifted = list(args)
            shifted[k] += mpmath.mpf("1e-25")
            return f(*shifted)


@pytest.mark.parametrize("expr, singular", [
    (sp.sin(x) / x, {x: 0}),
    ((1 - sp.cos(x)) / x ** 2, {x: 0}),
    ((sp.exp(x) - 1 - x) / x ** 2, {x: 0}),
    (CHORD, {e: 0}),
    (SECANT, {e: sp.Rational(-3, 20)}),
    (sp.sin(2 * x - 1) / (4 * x - 2), {x: sp.Rational(1, 2)}),
])
def test_regularize_finds_the_quotient_and_subs_gives_the_limit(expr, singular):
    reg = regularize(expr)
    assert reg.has(RemovableQuotient)
    (s, r), = singular.items()
    limit = sp.limit(expr, s, r)
    assert sp.simplify(reg.subs(s, r) - limit) == 0 or abs(
        float(reg.subs(s, r).subs(y, 1)) - float(limit.subs(y, 1))) < 1e-12


@given(st.floats(-2, 2), st.floats(1e-9, 1.0), st.floats(0.5, 35))
def test_enclosures_contain_the_true_values(centre, half, speed):
    for expr, var, root in ((sp.sin(x) / x, x, 0.0), (CHORD, e, 0.0),
                            (SECANT, e, -0.15), (ARRHENIUS, x, 0.0)):
        _, arb, _ = _compiled(expr, (var, y))
        lo, hi = centre * 0.1 + root - half, centre * 0.1 + root + half
        enc = arb([interval(lo, hi), interval(speed, speed)])
        elo, ehi = bounds(enc)
        assert math.isfinite(elo) and math.isfinite(ehi)
        for t in (lo, (lo + hi) / 2, hi, root):
            if not lo <= t <= hi:
                continue
            value = _mp_value(expr, {var: t, y: speed}, {var: root})
            assert elo - 1e-9 <= float(value) <= ehi + 1e-9


def test_a_box_containing_the_root_has_a_finite_tight_enclosure():
    enc = ArbFunction(regularize(CHORD), (e, y))([interval(-1e-6, 1e-6), interval(30, 30)])
    lo, hi = bounds(enc)
    assert hi - lo < 1e-3
    plain = ArbFunction(CHORD, (e, y))([interval(-1e-6, 1e-6), interval(30, 30)])
    assert not plain.is_finite() or bounds(plain)[1] - bounds(plain)[0] > 1


def test_a_numerator_with_a_quotient_inside_is_regularised_where_its_pole_is_far():
    reg = regularize(ARRHENIUS)
    assert reg.has(RemovableQuotient) and reg.subs(x, 0) == 1
    lo, hi = bounds(ArbFunction(reg, (x,))([interval(-2, 4)]))
    for t in (-2, -1, -1e-9, 0, 1e-9, 1, 4):
        value = 1.0 if t == 0 else float(_mp_value(ARRHENIUS, {x: t}))
        assert lo - 1e-9 <= value <= hi + 1e-9
    assert math.isfinite(lo) and math.isfinite(hi)
    near = bounds(ArbFunction(reg, (x,))([interval(-0.01, 0.01)]))
    assert 0.9 < near[0] <= 1 <= near[1] < 1.1


def test_a_pole_of_the_numerator_on_the_hull_never_gives_a_value():
    """exp(1/(x + 1)) has a pole at x = -1: on [-2, 1] (hull with the root 0) the Taylor
    form's coefficient is NaN, and so is the plain quotient: no finite enclosure."""
    reg = regularize((sp.exp(x / (x + 1)) - 1) / x)
    assert reg.has(RemovableQuotient)
    assert not ArbFunction(reg, (x,))([interval(-2, 1)]).is_finite()
    assert ArbFunction(reg, (x,))([interval(-0.5, 1)]).is_finite()


def test_true_poles_are_not_rewritten():
    for expr in ((sp.sin(x) + 1) / x, 1 / x, sp.cos(x) / x ** 2, sp.Abs(x) / x):
        assert not regularize(expr).has(RemovableQuotient)


@functools.cache
def _derivative(var):
    return sp.diff(regularize(CHORD), var)


@given(st.floats(-0.14, 0.8), st.floats(1, 30))
def test_derivatives_follow_the_quotient(ev, speed):
    reg, _, f = _compiled(CHORD, (e, y))
    h = 1e-6
    for var, k in ((e, 0), (y, 1)):
        d = _derivative(var)
        assert d.has(RemovableQuotient)
        val = float(_compiled(d, (e, y))[1]([interval(ev, ev), interval(speed, speed)]).mid())
        p = [ev, speed]
        q = list(p)
        q[k] += h
        p[k] -= h
        fd = (f(*q) - f(*p)) / (2 * h)
        assert abs(val - fd) <= 1e-4 * max(1.0, abs(fd))


def _exact_value(expr, ev: float, speed: float) -> float:
    """Oracle: the quotient at the rational point, by sympy's adaptive-precision evalf
    (it raises the working precision until 30 digits are right, whatever cancels); at
    the chord's root, its limit, the slope of MU there."""
    point = {e: sp.Rational(ev), y: sp.Rational(speed)}
    if expr is CHORD and ev == 0:
        return float(sp.diff(MU, x).subs({x: sp.Rational(3, 20), y: point[y]}).evalf(30))
    return float(expr.xreplace(point).evalf(30, maxn=4000))


@given(st.floats(-0.149, 0.85), st.floats(0.5, 35))
@example(1.0340780925685874e-206, 1.0)
@example(1.1634464903845456e-11, 1.0)  # arb's ball is ±1e-5 wide there: its midpoint is
@example(0.0, 1.0)                     # no oracle, the 40-digit limit is
def test_float_code_agrees_with_arb(ev, speed):
    for expr in (CHORD, SECANT):
        _, arb, f = _compiled(expr, (e, y))
        exact = _exact_value(expr, ev, speed)
        got = f(ev, speed)
        assert abs(got - exact) <= 1e-6 * max(1.0, abs(exact))
        # and arb's rigorous enclosure holds the value (its width is not the error)
        lo, hi = bounds(arb([interval(ev, ev), interval(speed, speed)]))
        assert lo <= exact <= hi
    assert _compiled(CHORD, (e, y))[2](0.0, 1.0) == pytest.approx(
        float(sp.diff(MU, x).subs({x: sp.Rational(3, 20), y: 1})), rel=1e-9)


def test_the_same_quotient_written_twice_is_one_atom():
    n = MU.subs(x, sp.Rational(3, 20) + e) - MU.subs(x, sp.Rational(3, 20))
    a = removable_quotient(-2 * n, e, 0, 1)
    b = removable_quotient(n, e, 0, 1)
    assert a.atoms(RemovableQuotient) == b.atoms(RemovableQuotient)
    assert sp.simplify(a + 2 * b) == 0
