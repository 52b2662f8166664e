"""The arb interval evaluator and the 1-D branch and bound
(vehicle_workbench.proofs.intervals._enclosure)."""
from __future__ import annotations

import math

import flint
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.proofs.intervals._enclosure import (
    ArbFunction,
    bounds,
    enclose_max_1d,
    high_precision_value,
    interval,
)

x, y = sp.symbols("x y", real=True)
EXPRS = [x**2 - 3 * x * y + sp.Rational(1, 7), sp.sin(x) * sp.exp(-y**2) + sp.atan(x * y),
         sp.cos(x + y) / (2 + x**2), sp.sinc(x) * y**3, sp.tanh(x) - sp.Abs(y) ** 3]
finite = st.floats(-4, 4, allow_nan=False)


@given(st.sampled_from(EXPRS), finite, finite, st.floats(0, 0.5), st.floats(0, 0.5))
def test_enclosure_contains_every_point_value(expr, a, b, ra, rb):
    f = ArbFunction(expr, (x, y))
    box = f([interval(a - ra, a + ra), interval(b - rb, b + rb)])
    point = float(expr.subs({x: a, y: b}).evalf(30))
    lo, hi = bounds(box)
    assert lo <= point <= hi


def test_even_powers_are_tight():
    lo, _ = bounds(ArbFunction(x**2, (x,))([interval(-1, 1)]))
    assert lo >= -1e-8  # arb's own pow would give -1
    # radius kept to 30 bits
    assert bounds(ArbFunction(1 + x**4, (x,))([interval(-2, 1)]))[0] >= 1 - 1e-6


def test_rationals_are_exact_not_floats():
    third = ArbFunction(sp.Rational(1, 3) * 3 - 1, ())([])
    assert third.contains(0) and bounds(third)[1] < 1e-15


def test_unsupported_function_is_refused():
    import pytest
    with pytest.raises(NotImplementedError, match="gamma"):
        ArbFunction(sp.gamma(x), (x,))


def test_branch_and_bound_finds_known_maximum():
    f = sp.sin(x) + sp.Rational(1, 10) * sp.sin(10 * x)
    enc = enclose_max_1d(ArbFunction(f, (x,)), ArbFunction(sp.diff(f, x), (x,)), 0, 3, tol=1e-11)
    # oracle: a dense float search refined by scipy
    from scipy.optimize import minimize_scalar
    best = max((minimize_scalar(lambda v: -(math.sin(v) + 0.1 * math.sin(10 * v)),
                                bounds=(c - 0.2, c + 0.2), method="bounded",
                                options={"xatol": 1e-12}) for c in (1.2, 1.5, 1.9)),
               key=lambda r: -r.fun)
    assert enc.lower <= -best.fun <= enc.upper
    assert enc.width <= 1e-11
    assert enc.argmax[0] <= best.x <= enc.argmax[1]


def test_high_precision_value():
    val = high_precision_value(sp.exp(x) - 1, {x: sp.Rational(1, 10**20)}, dps=50)
    assert abs(float(val) - 1e-20) < 1e-35
    assert val.rad() < flint.arb("1e-45")  # ~30 digits survive the cancellation


def test_odd_power_of_a_ball_centred_at_zero_is_a_real_enclosure():
    # python-flint's ``**`` gives NaN for arb(0, r)**3; found by the property test above
    lo, hi = bounds(ArbFunction(y**3 * sp.sinc(x), (x, y))([interval(0, 0), interval(-0.5, 0.5)]))
    assert -0.125 - 1e-6 <= lo <= -0.125 and 0.125 <= hi <= 0.125 + 1e-6  # 30-bit radii
    lo, hi = bounds(ArbFunction(x**-3, (x,))([interval(1, 2)]))
    assert 0.125 - 1e-6 <= lo <= 0.125 and 1 <= hi <= 1 + 1e-6
