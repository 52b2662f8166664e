"""The sign of an exact constant: proved, or undecided; never an exception."""
from __future__ import annotations

import sympy as sp

from vehicle_workbench.proofs.intervals import constant_sign


def test_constants_arb_cannot_separate_from_zero_are_undecided_not_errors():
    # atan 2 + atan 3 = 3 pi/4 exactly, and tanh(3000) - 1 = -2e-2606 or so: arb cannot
    # tell either from 0, and sympy's minimal polynomial gives up on pi, atan and tanh
    # (NotAlgebraic): the answer is "undecided", which every caller handles
    for value in (sp.atan(2) + sp.atan(3) - 3 * sp.pi / 4, sp.tanh(3000) - 1,
                  sp.atan(sp.Rational(1, 2)) + sp.atan(sp.Rational(1, 3)) - sp.pi / 4):
        assert constant_sign(value) in (None, 0)
    assert constant_sign(sp.pi - sp.Rational(355, 113)) == -1
    assert constant_sign(sp.sqrt(2) * sp.sqrt(2) - 2) == 0
