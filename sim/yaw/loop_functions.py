r"""One fused generated function for the closed loop's hot path: ẋ(u = 0), φ, G, ∂F_γ/∂γ.

The closed loop needs, at every right-hand-side call, the torque-free dynamics (for
V̇ and γ̇, which have no u), φ and G of (4.10).  :mod:`sim.yaw.functions` generates
them separately; lambdifying the same proved expressions *together* lets ``cse`` share
the slips, slip angles and Magic Formula terms, about twice as fast.  The torques then
enter through the wheel equations (4.2) only,

.. math:: \dot x(u) = \dot x(0) - \frac{1}{J_w}\,[0, 0, 0, T_1, T_2, T_3, T_4],

which :func:`loop_functions` checks symbolically on the model (∂ẋ/∂u is that constant
matrix) before it generates anything.

Examples
--------
>>> fns = loop_functions("percent_degree", "physical")
>>> free, phi, G, damping = fns.evaluate([30.0, 0.0, 0.5, 102.0, 102.0, 102.0, 102.0], 0.0, 0.0)
>>> len(free), round(G[3], 3)
(7, 0.467)
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache

import sympy as sp

from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.proofs.yaw.reldeg import relative_degree

__all__ = ["LoopFunctions", "loop_functions", "road_plant", "road_symbol",
           "road_expressions"]


@dataclass(frozen=True)
class LoopFunctions:
    """Generated functions of one model (floats in, lists of floats out).

    ``evaluate(x, delta, delta_dot) -> (x_dot_free (7,), phi, G (4,), damping)``, with
    damping = ∂F_γ/∂γ, the gain of the yaw input D in γ̈; ``G(x, delta)`` alone (for
    the singularity event); ``J_w``.
    """

    tyre_units: str
    mz_form: str
    J_w: float
    _fn: Callable
    _G: Callable

    def evaluate(self, x: Sequence[float], delta: float, delta_dot: float
                 ) -> tuple[list[float], float, list[float], float]:
        out = self._fn(x, delta, delta_dot)
        return out[:7], out[7], out[8:12], out[12]

    def G(self, x: Sequence[float], delta: float) -> list[float]:
        return self._G(x, delta)

    def with_torques(self, free: Sequence[float], T: Sequence[float]) -> list[float]:
        """ẋ at the torques T (4,) from the torque-free ẋ (the proved affine form)."""
        return list(free[:3]) + [w - Tk / self.J_w for w, Tk in zip(free[3:], T)]


@cache
def loop_functions(tyre_units: str = "percent_degree", mz_form: str = "physical") -> LoopFunctions:
    """Generate (and cache) the fused function of one model; checks the affine torque form."""
    rd = relative_degree(tyre_units, mz_form)
    model = rd.model
    J_w = yaw_symbols()["J_w"]
    expected = sp.zeros(7, 4)
    for i in range(4):
        expected[3 + i, i] = -1 / J_w
    if (model.rhs.jacobian(list(model.u)) - expected).applyfunc(sp.simplify) != sp.zeros(7, 4):
        raise ArithmeticError("the model's torques do not enter as -T_i/J_w in the wheel rows")
    free = list(model.rhs.subs({T: 0 for T in model.u}))
    exprs = model.concrete(free + [rd.phi] + list(rd.G) + [rd.yaw_damping])
    x = list(model.x)
    fn = sp.lambdify([x, model.delta, model.delta_dot], exprs, modules="math", cse=True)
    G = sp.lambdify([x, model.delta], exprs[8:12], modules="math", cse=True)
    return LoopFunctions(tyre_units, mz_form, float(yaw_parameters()[J_w]), fn, G)


@cache
def road_symbol() -> sp.Symbol:
    """μ, the road's adhesion relative to the seed's (every tyre curve times μ)."""
    return sp.Symbol("mu_road", positive=True)


@cache
def road_expressions(tyre_units: str = "percent_degree", mz_form: str = "physical"
                     ) -> tuple[list, list]:
    r"""The plant's torque-free ẋ (7,) on a road of μ times the seed's adhesion, and its
    arguments ``[x, delta, mu]``: the model's right-hand side at u = 0 with the Magic
    Formula curves scaled, :math:`f_x \to \mu f_x`, :math:`f_y \to \mu f_y`
    (:meth:`proofs.yaw.model.YawModel.concrete` with ``road``)."""
    model = relative_degree(tyre_units, mz_form).model
    free = list(model.rhs.subs({T: 0 for T in model.u}))
    mu = road_symbol()
    return [list(model.x), model.delta, mu], model.concrete(free, road=mu)


@cache
def road_plant(tyre_units: str = "percent_degree", mz_form: str = "physical") -> Callable:
    """:func:`road_expressions` as floats in, a list out: ``(x, delta, mu) -> ẋ (7,)``.
    At μ = 1 it is the ``x_dot_free`` of :func:`loop_functions` (to rounding: another
    expression tree)."""
    args, exprs = road_expressions(tyre_units, mz_form)
    return sp.lambdify(args, exprs, modules="math", cse=True)
