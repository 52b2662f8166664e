r"""Known signals of the chapter-4 closed loop: steering, disturbance and the reference filter.

The reference yaw rate (4.8)-(4.9) is the first-order filter

.. math:: \tau\dot\gamma_d = \gamma_{ss}(V)\,\delta - \gamma_d, \qquad
          \ddot\gamma_d = \frac{\gamma_{ss}'(V)\dot V\delta + \gamma_{ss}(V)\dot\delta
          - \dot\gamma_d}{\tau},

with γss of (4.9) at the *actual* speed V (spec) and τ = 10⁻³ s; the law (4.24) needs
:math:`\dot\gamma_d` (in ė) and :math:`\ddot\gamma_d`.  Every function is generated from
the proofs' expressions: γss and its V-derivative from
:func:`proofs.yaw.beta_bound.gamma_ss_expr`, δ from :func:`proofs.yaw.beta_bound.steering_signal`
(via :func:`sim.yaw.functions.lane_change_inputs`), d and its zero-mean integral D from
:mod:`proofs.yaw.disturbance`.

Examples
--------
>>> sig = reference_signals()
>>> sig.gamma_ss(30.0)
12.0
>>> rates = sig.filter_rates(V=30.0, V_dot=0.0, delta=0.0, delta_dot=0.0, gamma_d=0.0)
>>> rates
(0.0, 0.0)
>>> delta, delta_dot = sig.steering_piece(6.0)  # the piece after the lane change
>>> delta(5.0), delta_dot(5.0)  # one-sided values at the corner t = 5
(0.0, 0.0)
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from vehicle_workbench.proofs.yaw.beta_bound import (
    gamma_ss_expr,
    steering_signal,
    time_speed_symbols,
)
from vehicle_workbench.proofs.yaw.disturbance import disturbance, disturbance_integral
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.functions import lane_change_inputs

__all__ = ["ReferenceSignals", "reference_signals"]


@dataclass(frozen=True)
class ReferenceSignals:
    """Generated scalar functions of the reference filter and the known signals."""

    tau: float
    gamma_ss: Callable[[float], float]
    gamma_ss_dV: Callable[[float], float]
    delta: Callable[[float], float]
    delta_dot: Callable[[float], float]
    d: Callable[[float], float]
    D: Callable[[float], float]
    pieces: tuple[tuple[Callable[[float], bool], Callable[[float], float],
                        Callable[[float], float]], ...] = ()

    def steering_piece(self, t_inside: float) -> tuple[Callable[[float], float],
                                                        Callable[[float], float]]:
        """(δ, δ̇) of the smooth piece of δ(t) that contains ``t_inside``.

        Used on a whole integration segment between corners (ends included), so the
        right-hand side at a corner takes the one-sided value of its own segment.
        """
        return next((f, df) for holds, f, df in self.pieces if holds(t_inside))

    def filter_rates(self, *, V: float, V_dot: float, delta: float, delta_dot: float,
                     gamma_d: float) -> tuple[float, float]:
        r""":math:`(\dot\gamma_d, \ddot\gamma_d)` of the filter (4.8) at one instant."""
        g = self.gamma_ss(V)
        rate = (g * delta - gamma_d) / self.tau
        accel = (self.gamma_ss_dV(V) * V_dot * delta + g * delta_dot - rate) / self.tau
        return rate, accel


@cache
def reference_signals() -> ReferenceSignals:
    """Generate (and cache) the signal functions (``math`` module, floats)."""
    p, s = yaw_parameters(), yaw_symbols()
    time_symbol, speed_symbol = time_speed_symbols()  # the t of d(t) is the same symbol
    gss = gamma_ss_expr().subs(p)
    steer = lane_change_inputs()

    def gen(expr, var):
        fn = sp.lambdify(var, expr, modules="math", cse=True)
        return lambda value: float(fn(value))
    pieces = []
    for expr, cond in steering_signal().args:
        holds = sp.lambdify(time_symbol, cond, modules="math")
        pieces.append((lambda value, h=holds: bool(h(value)), gen(expr, time_symbol),
                       gen(sp.diff(expr, time_symbol), time_symbol)))
    return ReferenceSignals(float(p[s["tau"]]), gen(gss, speed_symbol),
                            gen(sp.diff(gss, speed_symbol), speed_symbol),
                            steer.delta, steer.delta_dot,
                            gen(disturbance(), time_symbol),
                            gen(disturbance_integral(), time_symbol),
                            tuple(pieces))
