"""C4.lmi.beta_peak: an input-independent side-slip bound for (4.26) by LMI (cvxpy)."""
from __future__ import annotations

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.ledger._claims import CLAIMS
from vehicle_workbench.analysis.ledger._registry import CheckContext, Finding, check
from vehicle_workbench.analysis.lmi._certificates import peak_bound
from vehicle_workbench.proofs.yaw.beta_bound import (
    beta_bound,
    beta_coefficients,
    gamma_ss_at,
    side_slip_system,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.side_slip import simulate_constant_steering

SPEED = 30


@check("C4.lmi.beta_peak")
def beta_peak(ctx: CheckContext) -> Finding:
    which = ctx.interpretation["yaw"]["beta_coeffs"]
    printed = CLAIMS["C4.lmi.beta_peak"].printed
    delta_max = float(yaw_parameters()[yaw_symbols()["delta_amp"]])
    c = beta_coefficients(which, SPEED)
    # gamma_d = gamma_ss delta: beta_dot = a_beta beta + (a_gamma gamma_ss + a_delta) delta
    a = float(c.a_beta)
    b = float(c.a_gamma * gamma_ss_at(SPEED) + c.a_delta)
    static = peak_bound(np.array([[a]]), np.array([[b]]), np.array([[1.0]]), delta_max)
    A, Bv, _ = side_slip_system(which, SPEED)
    filtered = peak_bound(np.array(A, dtype=float), np.array(Bv, dtype=float),
                          np.array([[1.0, 0.0]]), delta_max)
    if static.bound is None:
        raise ArithmeticError(f"peak LMI failed: {static.detail}")
    # a concrete input that comes close to the bound: the constant delta = -delta_max
    worst = simulate_constant_steering(which, -delta_max, t_end=10.0, speed=SPEED)
    reached = float(np.abs(worst.beta).max())
    seed_signal = beta_bound(which, SPEED).value
    holds = static.bound <= float(printed)
    closed = sp.Abs(b) * delta_max / -a
    return Finding(
        {"lmi_bound": static.bound, "lmi_bound_filtered": filtered.bound,
         "seed_signal_max": seed_signal, "constant_input_reaches": reached},
        "reproduced" if holds else "differs",
        "invariant-ellipsoid LMI (cvxpy, Clarabel; numerical) + a replayed worst-case input",
        f"{which} coefficients, |delta| <= {delta_max}: the smallest invariant bound of "
        f"|beta| is {static.bound:.6f} (closed form |b| w/a = {float(closed):.6f}; with the "
        f"reference filter as a second state the ellipsoid gives {filtered.bound:.6f}). "
        f"The constant input delta = -{delta_max} drives |beta| to {reached:.6f} within "
        f"10 s, so {printed} bounds the seed's one lane-change signal "
        f"({seed_signal:.6f}) but {'also' if holds else 'not'} every steering input of "
        f"that size.")
