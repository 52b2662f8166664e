"""The rigorous sign certifier (vehicle_workbench.proofs.intervals._sign) on families with
known answers."""
from __future__ import annotations

import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.proofs.intervals._enclosure import high_precision_value
from vehicle_workbench.proofs.intervals._sign import certify_sign

x, y = sp.symbols("x y", real=True)


@given(st.floats(0.1, 5), st.floats(-2, 2), st.floats(-2, 2))
def test_positive_definite_quadratics_are_proved(c, a, b):
    cert = certify_sign((x - a) ** 2 + (y - b) ** 2 + c, (x, y), [(-3, 3), (-3, 3)])
    assert cert.sign == 1 and cert.certified_fraction == 1.0 and not cert.zeros


@given(st.floats(-0.9, 0.9), st.floats(-0.9, 0.9))
def test_a_plane_through_the_box_is_refuted_with_a_replayable_zero(a, b):
    expr = x - a + (y - b) / 3
    cert = certify_sign(expr, (x, y), [(-1, 1), (-1, 1)], max_boxes=3000)
    assert cert.sign is None and 0.9 < cert.certified_fraction < 1
    assert cert.zeros
    for zero in cert.zeros:  # replay: the point is a zero, or sits between two signs
        pt = {x: sp.Rational(zero.point["x"]), y: sp.Rational(zero.point["y"])}
        val = high_precision_value(expr, pt)
        assert abs(float(val)) < 1e-12
        if zero.bracket is not None:
            p, q = ({x: sp.Rational(b["x"]), y: sp.Rational(b["y"])} for b in zero.bracket)
            assert float(expr.subs(p)) * float(expr.subs(q)) < 0


def test_degenerate_dimension_and_exact_zero():
    d = sp.Symbol("d", real=True)
    cert = certify_sign(sp.sin(d) * (2 + x), (d, x), [(0.0, 0.0), (0, 1)], max_boxes=500)
    assert cert.sign is None and cert.certified_fraction == 0.0
    assert cert.zeros and cert.zeros[0].point["d"] == 0.0 and cert.zeros[0].value == "0"


def test_budget_is_reported_as_incomplete():
    cert = certify_sign(x * y, (x, y), [(-1, 1), (-1, 1)], max_boxes=50)
    assert not cert.complete and cert.boxes == 50 and cert.sign is None


def test_sign_changes_of_discontinuous_functions_are_not_called_zeros():
    cert = certify_sign(sp.sign(x) + y / 10, (x, y), [(-1, 1), (-1, 1)], max_boxes=400)
    assert all(z.bracket is None for z in cert.zeros)
