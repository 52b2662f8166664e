r"""Numeric 7-DOF yaw dynamics, φ and G, generated from :mod:`proofs.yaw.reldeg`.

Every function here is ``sympy.lambdify(..., cse=True)`` of the proved expressions with
the Magic Formula and the seed's parameters substituted
(:meth:`proofs.yaw.model.YawModel.concrete`); nothing is typed in twice.  They take and
return floats (``math`` module: about 10 µs per call, the simulator's hot loop); shapes are

* ``x``: (7,) ``[V, beta, gamma, omega_1..omega_4]``; ``u``: (4,) ``[T_1..T_4]`` (N m);
* ``delta``, ``delta_dot``: steering angle (rad) and rate (rad/s), floats;
* ``D``: an additive yaw-acceleration input to γ̇ (1/s²), the integral of the
  disturbance d of (4.10); it reaches γ̈ as :math:`d + (\partial F_\gamma/\partial\gamma)D`
  (:meth:`YawFunctions.yaw_damping`).

Examples
--------
>>> fns = yaw_functions("percent_degree", "physical")
>>> x0 = [30.0, 0.0, 0.5, 102.0, 102.0, 102.0, 102.0]
>>> fns.G(x0, 0.0).round(3)
array([-0.467,  0.467, -0.467,  0.467])
>>> fns.dynamics(x0, [0.0] * 4, 0.0).shape
(7,)
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.yaw.beta_bound import steering_signal, time_speed_symbols
from vehicle_workbench.proofs.yaw.reldeg import relative_degree

__all__ = ["YawInputs", "YawFunctions", "yaw_functions", "lane_change_inputs"]

ArrayLike = Sequence[float] | np.ndarray


def _zero(_t: float) -> float:
    return 0.0


@dataclass(frozen=True)
class YawInputs:
    """Known signals of the model: steering δ(t), δ̇(t) and the yaw input D(t) (4.10)."""

    delta: Callable[[float], float]
    delta_dot: Callable[[float], float]
    disturbance_integral: Callable[[float], float] = _zero


@cache
def lane_change_inputs() -> YawInputs:
    """The lane change of §4.3, δ = 0.05 sin(1.5708(t − 1)) on [1, 5], no disturbance.

    Generated from :func:`proofs.yaw.beta_bound.steering_signal` and its derivative.
    """
    delta = steering_signal()
    time_symbol = time_speed_symbols()[0]
    f = sp.lambdify(time_symbol, delta, modules="math")
    df = sp.lambdify(time_symbol, sp.diff(delta, time_symbol), modules="math")
    return YawInputs(lambda s: float(f(s)), lambda s: float(df(s)))


@dataclass(frozen=True)
class YawFunctions:
    """Generated numeric functions of one ``(tyre_units, mz_form)`` model.

    See the module docstring for argument shapes.  ``f(t, x, u, params)`` is the
    right-hand side in python-control's argument order, with ``params`` a
    :class:`YawInputs`.
    """

    tyre_units: str
    mz_form: str
    _rhs: Callable
    _phi: Callable
    _G: Callable
    _damping: Callable
    _slip: Callable
    _alpha: Callable

    def dynamics(self, x: ArrayLike, u: ArrayLike, delta: float, D: float = 0.0) -> np.ndarray:
        r"""ẋ (7,), with γ̇ = F_γ(x, δ) + D."""
        out = np.array(self._rhs(x, u, delta), dtype=float)
        out[2] += D
        return out

    def phi(self, x: ArrayLike, delta: float, delta_dot: float) -> float:
        """φ(x) of (4.10) (1/s²)."""
        return float(self._phi(x, delta, delta_dot))

    def G(self, x: ArrayLike, delta: float) -> np.ndarray:
        """G(x) = [g_1..g_4] of (4.10), shape (4,), in 1/(s² N m)."""
        return np.array(self._G(x, delta), dtype=float)

    def yaw_damping(self, x: ArrayLike, delta: float) -> float:
        """∂F_γ/∂γ (1/s): the gain from the yaw input D to γ̈."""
        return float(self._damping(x, delta))

    def slip(self, x: ArrayLike) -> np.ndarray:
        """Slip ratios λ_i (4.6), shape (4,)."""
        return np.array(self._slip(x), dtype=float)

    def slip_angle(self, x: ArrayLike, delta: float) -> np.ndarray:
        """Slip angles α_i (4.7) in rad, shape (4,)."""
        return np.array(self._alpha(x, delta), dtype=float)

    def f(self, t: float, x: ArrayLike, u: ArrayLike, params: YawInputs) -> np.ndarray:
        """Right-hand side ẋ = f(t, x, u) with the signals of ``params``."""
        return self.dynamics(x, u, params.delta(t), params.disturbance_integral(t))

    def gamma_ddot(self, t: float, x: ArrayLike, u: ArrayLike, params: YawInputs,
                   d: float = 0.0) -> float:
        r"""γ̈ = φ + G u + d + (∂F_γ/∂γ) D along the dynamics ``f`` (4.10)."""
        delta = params.delta(t)
        return (self.phi(x, delta, params.delta_dot(t)) + float(self.G(x, delta) @ np.asarray(u))
                + d + self.yaw_damping(x, delta) * params.disturbance_integral(t))


@cache
def yaw_functions(tyre_units: str = "percent_degree", mz_form: str = "physical") -> YawFunctions:
    """Generate (and cache) the numeric functions of one model."""
    rd = relative_degree(tyre_units, mz_form)
    model = rd.model
    x, u = list(model.x), list(model.u)
    delta, delta_dot = model.delta, model.delta_dot

    def gen(args, expr):
        return sp.lambdify(args, model.concrete(expr), modules="math", cse=True)
    return YawFunctions(
        tyre_units, mz_form,
        gen([x, u, delta], list(model.rhs)),
        gen([x, delta, delta_dot], rd.phi),
        gen([x, delta], list(rd.G)),
        gen([x, delta], rd.yaw_damping),
        gen([x], list(model.slip)),
        gen([x, delta], list(model.slip_angle)))
