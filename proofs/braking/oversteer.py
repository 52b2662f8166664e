r"""The critical speed of the braking model's lateral dynamics (bicycle part of §3.3.2).

At straight running (:math:`V_y = \gamma = \delta = 0`) the :math:`(V_y, \gamma)` block of
:math:`A_1` is the linear single-track model, with front cornering stiffness
:math:`C_f` and rear :math:`C_r = C_{rr} + C_{rl}`:

.. math:: \det A_1[1{:}3, 1{:}3] = \frac{C_fC_r(l_1 + l_2)^2 + mV_x^2(C_rl_2 - C_fl_1)}
          {mJ_vV_x^2}.

The seed's vehicle has :math:`C_fl_1 = 5400 > C_rl_2 = 4941` (N m/rad): it oversteers,
and the determinant changes sign at the *critical speed*

.. math:: V_{crit} = (l_1 + l_2)\sqrt{\frac{C_fC_r}{m(C_fl_1 - C_rl_2)}}
          \approx 26.05\ \mathrm{m/s},

above which straight running is unstable (one real eigenvalue of the block crosses 0;
its trace stays negative).  An understeering vehicle (:math:`C_fl_1 < C_rl_2`) has no
critical speed; the name *characteristic speed* belongs to that case (the speed of its
largest steady-state yaw-rate gain), not to this one.

The root is computed here from the model's own :math:`A_1`
(:func:`critical_speed`), and :func:`textbook_identity` proves with sympy that it is
the textbook formula above on the whole oversteer domain.

Examples
--------
>>> round(float(critical_speed().value), 4)
26.0537
>>> textbook_identity()
0
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols

__all__ = ["CriticalSpeed", "critical_speed", "textbook_critical_speed",
           "textbook_identity", "lateral_eigenvalues"]


@dataclass(frozen=True)
class CriticalSpeed:
    r"""The critical speed of the lateral block of :math:`A_1` at straight running.

    Attributes
    ----------
    determinant : sympy.Expr
        :math:`\det A_1[1{:}3, 1{:}3]` at :math:`\delta = 0`, factored (symbolic).
    speed : sympy.Expr
        Its positive root in :math:`V_x` (symbolic in the parameters), or ``oo`` when
        the seed's parameters do not oversteer (the determinant is then positive at
        every speed).
    value : sympy.Expr
        ``speed`` at the seed's parameters, exactly (``oo`` as above).
    oversteer : bool
        Whether :math:`C_fl_1 > C_rl_2` at the seed's parameters (so the root is real).
    """

    determinant: sp.Expr
    speed: sp.Expr
    value: sp.Expr
    oversteer: bool


def _symbols(friction_velocity: str, sdc_force: str):
    model = braking_model(friction_velocity, sdc_force)
    Vx = next(x for x in model.states if x.name == "V_x")
    delta = next(x for x in model.states if x.name == "delta")
    return model, Vx, delta


@cache
def critical_speed(friction_velocity: str = "lambda_v", sdc_force: str = "chord"
                   ) -> CriticalSpeed:
    r"""Solve :math:`\det A_1[1{:}3, 1{:}3] = 0` (:math:`\delta = 0`) for :math:`V_x > 0`.

    Parameters
    ----------
    friction_velocity, sdc_force : str
        The interpretation of the braking model (the lateral block does not depend on
        them, but the block is read from that model's :math:`A_1`).

    Returns
    -------
    CriticalSpeed
        The determinant, its positive root (symbolic and at the seed's parameters) and
        whether the vehicle oversteers.
    """
    model, Vx, delta = _symbols(friction_velocity, sdc_force)
    s = braking_symbols()
    block = model.A1_abstract[1:3, 1:3].subs(delta, 0)
    det = sp.factor(sp.cancel(block.det()))
    roots = [r for r in sp.solve(sp.numer(sp.together(det)), Vx)]
    p = braking_parameters()
    oversteer = bool((s["C_f"] * s["l_1"] - (s["C_rr"] + s["C_rl"]) * s["l_2"]).xreplace(p) > 0)
    positive = [r for r in roots if (r.xreplace(p)).is_positive]
    if not oversteer and not positive:
        return CriticalSpeed(det, sp.oo, sp.oo, oversteer)
    if len(positive) != 1:
        raise ValueError(f"expected one positive root of the lateral determinant, got {roots}")
    root = positive[0]
    return CriticalSpeed(det, sp.simplify(root), root.xreplace(p), oversteer)


def textbook_critical_speed() -> sp.Expr:
    r"""The textbook critical speed in the braking symbols, :math:`C_r = C_{rr} + C_{rl}`.

    .. math:: V_{crit} = (l_1 + l_2)\sqrt{\frac{C_fC_r}{m(C_fl_1 - C_rl_2)}}
    """
    s = braking_symbols()
    Cr = s["C_rr"] + s["C_rl"]
    return (s["l_1"] + s["l_2"]) * sp.sqrt(
        s["C_f"] * Cr / (s["m"] * (s["C_f"] * s["l_1"] - Cr * s["l_2"])))


@cache
def textbook_identity(friction_velocity: str = "lambda_v", sdc_force: str = "chord") -> sp.Expr:
    r"""Model root minus textbook formula on the oversteer domain, simplified: ``0`` proves it.

    The oversteer domain :math:`C_fl_1 > C_rl_2` is parametrised by a positive symbol
    :math:`\kappa = C_fl_1 - C_rl_2`, i.e. :math:`C_f = (C_rl_2 + \kappa)/l_1`, so that the
    square roots of both expressions have positive radicands and ``simplify`` may
    combine them.
    """
    s = braking_symbols()
    kappa = sp.Symbol("kappa", positive=True)
    on_domain = {s["C_f"]: ((s["C_rr"] + s["C_rl"]) * s["l_2"] + kappa) / s["l_1"]}
    model_root = critical_speed(friction_velocity, sdc_force).speed
    return sp.simplify((model_root - textbook_critical_speed()).subs(on_domain))


def lateral_eigenvalues(speed, delta=0, friction_velocity: str = "lambda_v",
                        sdc_force: str = "chord") -> tuple[sp.Expr, ...]:
    r"""Eigenvalues of :math:`A_1[1{:}3, 1{:}3]` at :math:`V_x` = ``speed``, exactly.

    The block is the frozen-speed lateral dynamics :math:`(V_y, \gamma)` at
    :math:`V_y = \gamma = 0` and steering angle ``delta`` (rad), with the seed's
    parameters; the values are sympy expressions (sorted by their numerical value).

    Parameters
    ----------
    speed, delta : number or sympy.Expr
        The longitudinal speed (m/s) and steering angle (rad); taken as exact rationals.
    friction_velocity, sdc_force : str
        The interpretation of the braking model.

    Returns
    -------
    tuple of sympy.Expr
        Both eigenvalues, the smaller first.
    """
    model, Vx, dl = _symbols(friction_velocity, sdc_force)
    block = model.A1_abstract[1:3, 1:3].xreplace(dict(braking_parameters()))
    block = block.subs({Vx: sp.nsimplify(speed), dl: sp.nsimplify(delta)})
    values = [e for e, k in block.eigenvals().items() for _ in range(k)]
    return tuple(sorted(values, key=lambda e: float(sp.re(sp.N(e, 30)))))
