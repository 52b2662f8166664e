r"""The simulated side slip against the linear (4.26) and its assumptions (C4.sim.beta_within).

The bound 0.3678 rests on (4.26) at V ≡ 30, :math:`\dot\beta = a_\beta\beta + a_\gamma\gamma_d
+ a_\delta\delta` (coefficients of :func:`proofs.yaw.beta_bound.beta_coefficients`, option
``yaw.beta_coeffs``), which the seed obtains assuming γ ≈ γd, |V̇| ≈ 0, |β| ≪ 1,
lt γd/V ≪ 1 and equal tyre forces on both sides.  Here (4.26) is driven by the
*simulated* γd(t) and δ(t) (exact discretisation for piecewise-linear inputs on the
run's grid), compared with the simulated β, and every assumption is checked along the
trajectory against a fixed threshold (:data:`ASSUMPTIONS`; "≈"/"≪" read as "within a
tenth"), chosen before looking at any run.  The equal-side-forces assumption is not
evaluated: the tyre forces stay inside the generated dynamics.

Examples
--------
>>> import numpy as np
>>> t = np.linspace(0, 10, 1001)
>>> beta = drive_linear(-0.9, np.ones_like(t), t)
>>> round(float(beta[-1]), 4)  # 1/0.9 (1 - e^-9)
1.111
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from vehicle_workbench.proofs.yaw.beta_bound import beta_coefficients
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.run import YawRun

__all__ = ["drive_linear", "LinearComparison", "linear_comparison", "AssumptionCheck",
           "ASSUMPTIONS", "check_assumptions", "SPEED", "SMALL_BETA"]

#: the speed (4.26) is written for (§4.3.1)
SPEED = 30.0
#: "|β| ≪ 1" read as |β| ≤ 0.1 rad (tan β within 0.34 % of β, cos β ≥ 0.995)
SMALL_BETA = 0.1
_G = 9.81


def drive_linear(a: float, u: np.ndarray, t: np.ndarray) -> np.ndarray:
    r"""Solve :math:`\dot\beta = a\beta + u(t)`, β(t0) = 0, for u linear between samples.

    On each step h: :math:`\beta_{k+1} = e^{ah}\beta_k + u_k\frac{e^{ah}-1}{a}
    + \frac{u_{k+1}-u_k}{h}\,\frac{e^{ah}-1-ah}{a^2}` (exact; a ≠ 0).  Repeated time
    stamps (one-sided values at a corner) are steps of length 0.
    """
    beta = np.zeros_like(t, dtype=float)
    for k in range(len(t) - 1):
        h = t[k + 1] - t[k]
        if h <= 0:
            beta[k + 1] = beta[k]
            continue
        E = np.exp(a * h)
        slope = (u[k + 1] - u[k]) / h
        beta[k + 1] = E * beta[k] + u[k] * (E - 1) / a + slope * (E - 1 - a * h) / a ** 2
    return beta


@dataclass(frozen=True)
class LinearComparison:
    """β of the run, β of (4.26) driven by the run's γd and δ, and their difference."""

    coefficients: tuple[float, float, float]
    beta_linear: np.ndarray
    max_abs_linear: float
    max_abs_difference: float
    t_max_difference: float


def linear_comparison(run: YawRun, which: str) -> LinearComparison:
    """(4.26) with ``which`` coefficients at V = 30 along ``run``."""
    c = beta_coefficients(which, int(SPEED))
    a_b, a_g, a_d = float(c.a_beta), float(c.a_gamma), float(c.a_delta)
    u = a_g * run.gamma_d + a_d * run.signals["delta"]
    lin = drive_linear(a_b, u, run.t)
    diff = np.abs(run.beta - lin)
    i = int(np.argmax(diff))
    return LinearComparison((a_b, a_g, a_d), lin, float(np.abs(lin).max()), float(diff[i]),
                            float(run.t[i]))


@dataclass(frozen=True)
class AssumptionCheck:
    """Where one assumption of (4.26) fails on the run (t in [1, stop])."""

    name: str
    threshold: str
    share_failed: float
    first_failure: float | None
    worst: float

    def describe(self) -> str:
        if self.first_failure is None:
            return f"{self.name} ({self.threshold}) holds throughout (worst {self.worst:.3g})"
        return (f"{self.name} ({self.threshold}) fails from t = {self.first_failure:.3f} s, "
                f"{100 * self.share_failed:.0f}% of the time (worst {self.worst:.3g})")


def _lt() -> float:
    return float(yaw_parameters()[yaw_symbols()["l_t"]])


#: name -> (threshold text, measure(run) -> per-sample value, limit(run) -> bound)
ASSUMPTIONS: dict[str, tuple[str, Callable, Callable]] = {
    "gamma ~ gamma_d": ("|e| <= 0.1 max|gamma_d|", lambda r: np.abs(r.signals["e"]),
                        lambda r: 0.1 * float(np.abs(r.gamma_d).max())),
    "|V_dot| ~ 0": ("|V_dot| <= 0.1 g", lambda r: np.abs(r.signals["V_dot"]),
                    lambda r: 0.1 * _G),
    "V ~ 30": ("|V - 30| <= 3 m/s", lambda r: np.abs(r.V - SPEED), lambda r: 0.1 * SPEED),
    "|beta| << 1": (f"|beta| <= {SMALL_BETA:g} rad", lambda r: np.abs(r.beta),
                    lambda r: SMALL_BETA),
    "lt gamma_d/V << 1": ("lt |gamma_d|/V <= 0.1", lambda r: _lt() * np.abs(r.gamma_d) / r.V,
                          lambda r: 0.1),
}


def check_assumptions(run: YawRun, t0: float = 1.0) -> list[AssumptionCheck]:
    """Each of :data:`ASSUMPTIONS` on the samples with t ≥ t0 (the manoeuvre starts at 1 s)."""
    m = run.window(t0)
    out = []
    for name, (text, measure, limit) in ASSUMPTIONS.items():
        values = measure(run)[m]
        failed = values > limit(run)
        first = float(run.t[m][np.argmax(failed)]) if failed.any() else None
        out.append(AssumptionCheck(name, text, float(failed.mean()), first,
                                   float(values.max())))
    return out
