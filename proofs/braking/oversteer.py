r"""The characteristic speed of the braking model's lateral dynamics (bicycle part of §3.3.2).

At straight running (:math:`V_y = \gamma = \delta = 0`) the :math:`(V_y, \gamma)` block of
:math:`A_1` is the linear single-track model, with front cornering stiffness
:math:`C_f` and rear :math:`C_r = C_{rr} + C_{rl}`:

.. math:: \det A_1[1{:}3, 1{:}3] = \frac{C_fC_r(l_1 + l_2)^2 + mV_x^2(C_rl_2 - C_fl_1)}
          {mJ_vV_x^2}.

The seed's vehicle has :math:`C_fl_1 = 5400 > C_rl_2 = 4941` (N m/rad): it oversteers,
and the determinant changes sign at

.. math:: V_{ch} = (l_1 + l_2)\sqrt{\frac{C_fC_r}{m(C_fl_1 - C_rl_2)}} \approx 26.05\ \mathrm{m/s},

above which straight running is unstable (one real eigenvalue crosses 0).  Both are
computed here from the model's own :math:`A_1`, not from a textbook formula.

Examples
--------
>>> round(float(characteristic_speed().value), 4)
26.0537
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols

__all__ = ["CharacteristicSpeed", "characteristic_speed"]


@dataclass(frozen=True)
class CharacteristicSpeed:
    """``determinant``: det of the lateral block at straight running; ``speed``: its
    positive root in V_x (symbolic); ``value``: that root at the seed's parameters;
    ``oversteer``: whether C_f l_1 > C_r l_2 (so the root is real)."""

    determinant: sp.Expr
    speed: sp.Expr
    value: sp.Expr
    oversteer: bool


@cache
def characteristic_speed(friction_velocity: str = "lambda_v", sdc_force: str = "chord"
                         ) -> CharacteristicSpeed:
    """Solve det A1[1:3, 1:3] = 0 (δ = 0) for V_x > 0 with sympy."""
    model = braking_model(friction_velocity, sdc_force)
    s = braking_symbols()
    Vx = next(x for x in model.states if x.name == "V_x")
    delta = next(x for x in model.states if x.name == "delta")
    block = model.A1_abstract[1:3, 1:3].subs(delta, 0)
    det = sp.factor(sp.cancel(block.det()))
    roots = [r for r in sp.solve(sp.numer(sp.together(det)), Vx)]
    p = braking_parameters()
    positive = [r for r in roots if (r.xreplace(p)).is_positive]
    if len(positive) != 1:
        raise ValueError(f"expected one positive root of the lateral determinant, got {roots}")
    root = positive[0]
    oversteer = bool((s["C_f"] * s["l_1"] - (s["C_rr"] + s["C_rl"]) * s["l_2"]).xreplace(p) > 0)
    return CharacteristicSpeed(det, sp.simplify(root), root.xreplace(p), oversteer)
