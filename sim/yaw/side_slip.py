r"""Numeric side-slip response of (4.26) with the reference filter (4.8).

Integrates :math:`\dot z = A z + B\,\delta(t)` with the very ``A``, ``B`` and
:math:`\delta(t)` of :func:`proofs.yaw.beta_bound.side_slip_system`, and evaluates the
proved closed form as a numpy function, so the two can be compared.

Examples
--------
>>> run = simulate_side_slip("printed")
>>> round(float(abs(run.beta).max()), 4)
0.3678
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from vehicle_workbench.proofs.yaw.beta_bound import (
    side_slip_system,
    steering_response,
    steering_signal,
    time_speed_symbols,
)

__all__ = ["SideSlipRun", "simulate_side_slip", "simulate_constant_steering", "beta_closed_form",
           "BREAKS"]

#: corners of the steering signal, where the integrator is restarted
BREAKS = (0.0, 1.0, 5.0)


@dataclass(frozen=True)
class SideSlipRun:
    """Solution of the linear cascade on a time grid."""

    t: np.ndarray
    beta: np.ndarray
    gamma_d: np.ndarray
    delta: np.ndarray


@cache
def _rhs(which: str, speed) -> Callable[[float, np.ndarray], np.ndarray]:
    A, Bv, _ = side_slip_system(which, speed)
    z = sp.symbols("z0 z1", real=True)
    rhs = A * sp.Matrix(z) + Bv * steering_signal()
    t = time_speed_symbols()[0]
    fn = sp.lambdify((t, z), list(rhs), modules="numpy", cse=True)
    return lambda time, state: np.asarray(fn(time, state), dtype=float)


def simulate_side_slip(which: str = "printed", speed=30, t_end: float = 10.0,
                       t_eval: np.ndarray | None = None, rtol: float = 1e-10,
                       atol: float = 1e-13) -> SideSlipRun:
    """Integrate (4.26) + (4.8) from rest with an implicit solver (Radau).

    The filter pole at ``-1/tau = -1000`` makes the system stiff; the solver is
    restarted at the corners of δ(t) (t = 1 and t = 5) so no step straddles one.
    """
    if t_eval is None:
        t_eval = np.linspace(0.0, t_end, 10_001)
    t_eval = np.asarray(t_eval, dtype=float)
    rhs = _rhs(which, sp.Rational(speed))
    jac = np.array(side_slip_system(which, speed)[0], dtype=float)
    edges = sorted({*BREAKS, t_end})
    edges = [e for e in edges if e <= t_end]
    state = np.zeros(2)
    out = np.zeros((2, t_eval.size))
    for lo, hi in zip(edges[:-1], edges[1:]):
        mask = (t_eval >= lo) & ((t_eval < hi) | ((hi == edges[-1]) & (t_eval <= hi)))
        times = t_eval[mask]
        if times.size == 0 or times[-1] < hi:
            times = np.append(times, hi)
        sol = solve_ivp(rhs, (lo, hi), state, method="Radau", rtol=rtol, atol=atol,
                        jac=lambda *_: jac, t_eval=times)
        if not sol.success:
            raise RuntimeError(f"side-slip integration failed on [{lo}, {hi}]: {sol.message}")
        out[:, mask] = sol.y[:, :mask.sum()]
        state = sol.y[:, -1]
    delta = sp.lambdify(time_speed_symbols()[0], steering_signal(), modules="numpy")
    return SideSlipRun(t_eval, out[0], out[1], np.asarray(delta(t_eval), dtype=float)
                       * np.ones_like(t_eval))


@cache
def beta_closed_form(which: str = "printed", speed=30) -> Callable[[np.ndarray], np.ndarray]:
    """The proved closed form β(t) of :func:`proofs.yaw.beta_bound.steering_response`."""
    resp = steering_response(which, speed)
    t = time_speed_symbols()[0]
    on = sp.lambdify(t, resp.beta_on, modules="numpy", cse=True)
    tail = sp.lambdify(t, resp.beta_tail, modules="numpy", cse=True)

    def beta(times):
        times = np.asarray(times, dtype=float)
        out = np.zeros_like(times)
        # each branch is evaluated only where it applies: exp(1000 (1 - t)) of the
        # filter mode would overflow for t < 1
        mid = (times >= 1) & (times <= 5)
        late = times > 5
        out[mid] = on(times[mid])
        out[late] = tail(times[late])
        return out
    return beta


def simulate_constant_steering(which: str, delta: float, t_end: float = 10.0,
                               speed=30, n: int = 2001) -> SideSlipRun:
    """Response of the same cascade to a constant steering angle applied at t = 0.

    Used to replay the worst case of the peak bound (a constant input of the full
    amplitude drives β towards |a_δ + a_γ γss| δ / |a_β|).
    """
    A, Bv, _ = side_slip_system(which, speed)
    A = np.array(A, dtype=float)
    Bv = np.array(Bv, dtype=float).ravel() * delta
    times = np.linspace(0.0, t_end, n)
    sol = solve_ivp(lambda _t, z: A @ z + Bv, (0.0, t_end), np.zeros(2), method="Radau",
                    jac=lambda *_: A, t_eval=times, rtol=1e-10, atol=1e-13)
    if not sol.success:
        raise RuntimeError(f"constant-steering integration failed: {sol.message}")
    return SideSlipRun(times, sol.y[0], sol.y[1], np.full_like(times, delta))
