"""Definedness of A(x), B(x) on a box (vehicle_workbench.proofs.intervals._definedness):
poles, square roots, logarithms and tangents with known answers."""
from __future__ import annotations

import pytest
import sympy as sp

from vehicle_workbench.proofs.intervals._definedness import _conditions, undefined_conditions

x1, x2 = sp.symbols("x1 x2", real=True)
BOX = [(-1, 1), (-1, 1)]


def kinds(exprs, domain=BOX):
    return [c.kind for c in undefined_conditions(exprs, (x1, x2), domain)]


def test_sqrt_of_x1_on_minus_one_to_one_is_flagged():
    (cond,) = undefined_conditions([sp.sqrt(x1)], (x1, x2), BOX)
    assert cond.kind == "sqrt" and cond.expr == x1
    assert cond.point is not None and cond.point["x1"] == 0.0
    assert "> 0 not proved" in cond.describe()


def test_a_pole_at_one_half_is_flagged_with_its_certified_zero():
    (cond,) = undefined_conditions([1 / (x1 - 0.5)], (x1, x2), BOX)
    assert cond.kind == "denominator" and cond.point is not None
    assert abs(cond.point["x1"] - 0.5) < 1e-12
    assert "≠ 0" in cond.describe() and "x1=0.5" in cond.describe()


@pytest.mark.parametrize("expr", [
    sp.sqrt(x1**2 + 1),
    sp.log(x1 + 2),
    sp.sin(x1) / x1,            # removable, regularised first
    1 / (x1 - 2),               # the pole is outside the box
    sp.tan(x1),                 # cos x1 > 0 on [-1, 1]
    (x2 + 3) ** sp.Rational(1, 3),
    x1**2 + sp.exp(x2),         # nothing to check
])
def test_expressions_defined_on_the_whole_box_are_accepted(expr):
    assert kinds([expr]) == []


@pytest.mark.parametrize("expr, domain, kind", [
    (sp.log(x1), BOX, "log"),
    (sp.tan(x1), [(-2, 2), (-1, 1)], "tan"),
    (x1 ** sp.Rational(1, 3), BOX, "power"),
    (1 / (x1 * x2), BOX, "denominator"),
])
def test_expressions_undefined_somewhere_are_flagged(expr, domain, kind):
    assert kind in kinds([expr], domain)


def test_each_factor_of_a_denominator_is_its_own_condition():
    half = sp.Rational(1, 2)
    conds = undefined_conditions([1 / ((x1 - half) * (x2 + 3))], (x1, x2), BOX)
    assert [c.expr for c in conds] == [2 * x1 - 1]  # x2 + 3 > 0 is proved


def test_conditions_are_read_off_the_expression_tree():
    found = _conditions(sp.sqrt(x1) + sp.log(x2) + 1 / (x1 + x2) + sp.tan(x1))
    assert set(found) == {("sqrt", x1), ("log", x2), ("denominator", x1 + x2),
                          ("tan", sp.cos(x1))}
