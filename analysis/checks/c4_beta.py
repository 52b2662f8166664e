"""Ledger checks of the side-slip slice: C4.gamma_ss, C4.lt_ratio, C4.beta_coeffs,
C4.beta_bound (seed §4.3.1, eq. (4.26))."""
from __future__ import annotations

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.ledger._claims import CLAIMS
from vehicle_workbench.analysis.ledger._registry import CheckContext, Finding, check
from vehicle_workbench.analysis.ledger._tolerance import agrees, deviation, half_unit
from vehicle_workbench.proofs.yaw.beta_bound import (
    beta_bound,
    beta_coefficients,
    gamma_ss_at,
    gamma_ss_expr,
    lt_ratio_max,
    steering_response,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.side_slip import beta_closed_form, simulate_side_slip

SPEED = 30


@check("C4.gamma_ss")
def gamma_ss(ctx: CheckContext) -> Finding:
    value = gamma_ss_at(SPEED)
    s, p = yaw_symbols(), yaw_parameters()
    # The seed prints no gamma_ss; its max{lt gamma_d/V} = 0.016 under a steering
    # amplitude delta0 implies gamma_ss = 0.016 V / (lt delta0), within 0.016's half unit.
    printed = CLAIMS["C4.lt_ratio"].printed
    scale = SPEED / (p[s["l_t"]] * p[s["delta_amp"]])
    lo = float((sp.Rational(printed) - sp.Rational(half_unit(printed))) * scale)
    hi = float((sp.Rational(printed) + sp.Rational(half_unit(printed))) * scale)
    status = "reproduced" if lo <= value <= hi else "differs"
    neutral = sp.simplify(gamma_ss_expr().subs({s["C_r"]: s["C_f"], s["l_r"]: s["l_f"]}))
    return Finding(
        float(value), status, "exact evaluation of (4.9) (sympy)",
        f"gamma_ss = {value} 1/s per rad at V = {SPEED}; with Cf = Cr and lf = lr (4.9) "
        f"reduces to {neutral} (neutral steer). Not printed in the seed; the value its "
        f"max{{lt gamma_d/V}} = {printed} implies is [{lo:.4g}, {hi:.4g}].")


@check("C4.lt_ratio")
def lt_ratio(ctx: CheckContext) -> Finding:
    lo, hi = lt_ratio_max(SPEED)
    printed = CLAIMS["C4.lt_ratio"].printed
    value = (lo + hi) / 2
    ok = agrees(lo, printed) and agrees(hi, printed)
    return Finding(
        value, "reproduced" if ok else "differs",
        "closed form of the filter (4.8) (sympy) + arb branch and bound (rigorous)",
        f"max_t lt gamma_d(t)/V at V = {SPEED} lies in [{lo:.12g}, {hi:.12g}] "
        f"(certified); printed {printed}, tolerance +/-{half_unit(printed):g}.")


@check("C4.beta_coeffs")
def beta_coeffs(ctx: CheckContext) -> Finding:
    printed = CLAIMS["C4.beta_coeffs"].printed
    phys = beta_coefficients("physical", SPEED)
    b, d = float(-phys.a_beta), float(phys.a_delta)
    beta_ok = agrees(b, printed["beta_coeff"])
    delta_ok = agrees(d, printed["delta_coeff"])
    gamma_ok = phys.a_gamma == -1
    status = "reproduced" if beta_ok and delta_ok and gamma_ok else "differs"
    return Finding(
        {"beta_coeff": b, "delta_coeff_physical": d},
        status, "linearisation of the two-track lateral equation with (4.7) (sympy)",
        f"derived: beta_dot = -{phys.a_beta * -1} beta + ({phys.a_gamma}) gamma_d + "
        f"{phys.a_delta} delta, i.e. -2(Cf+Cr)/(mV) = -{b:.4f} "
        f"({'matches' if beta_ok else 'differs from'} -0.90), gamma_d coefficient "
        f"{phys.a_gamma} ({'matches' if gamma_ok else 'differs from'} -1), and "
        f"2Cf/(mV) = {d:.4f} for delta, which "
        f"{'matches' if delta_ok else 'differs from'} the printed 0.90 "
        f"({deviation(d, printed['delta_coeff'])}; 0.90 equals 2(Cf+Cr)/(mV), the "
        f"beta coefficient, not the delta one).")


def _bound_figure(ctx: CheckContext) -> list[str]:
    if ctx.report_dir is None:
        return []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.4))
    times = np.linspace(0, 10, 2001)
    for which, style in (("printed", "-"), ("physical", "--")):
        bound = beta_bound(which, SPEED)
        ax.plot(times, beta_closed_form(which, SPEED)(times), style,
                label=f"beta, {which} coefficients (max {bound.value:.4f})")
    ax.axhline(-0.3678, color="k", lw=0.7, ls=":", label="seed's bound 0.3678")
    ax.axhline(0.3678, color="k", lw=0.7, ls=":")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("beta [rad]")
    ax.set_title("(4.26) at V = 30 under the lane change: closed form")
    ax.legend(fontsize=8)
    path = ctx.save_figure(fig, "c4_beta_bound")
    return [path] if path else []


@check("C4.beta_bound")
def beta_bound_claim(ctx: CheckContext) -> Finding:
    which = ctx.interpretation["yaw"]["beta_coeffs"]
    other = "physical" if which == "printed" else "printed"
    printed = CLAIMS["C4.beta_bound"].printed
    resp = steering_response(which, SPEED)
    proved = all(r == 0 for r in resp.residuals)
    if not proved:
        raise ArithmeticError(f"closed form does not solve (4.26): residuals {resp.residuals}")
    bound, alt = beta_bound(which, SPEED), beta_bound(other, SPEED)
    lo, hi = bound.enclosure
    t_lo, t_hi = bound.t_peak
    t_mid = (t_lo + t_hi) / 2
    # the seed writes "at around t = 2.60": one unit of the last digit for the time
    value_ok = agrees(lo, printed["max_abs_beta"]) and agrees(hi, printed["max_abs_beta"])
    time_ok = agrees(t_lo, printed["t_peak"], units=1) and agrees(t_hi, printed["t_peak"], units=1)
    status = "reproduced" if value_ok and time_ok else "differs"
    run = simulate_side_slip(which, SPEED)
    ode_max = float(np.abs(run.beta).max())
    return Finding(
        {"max_abs_beta": bound.value, "t_peak": t_mid},
        status,
        "closed form (sympy, proved by substitution) + arb branch and bound (rigorous); "
        "cross-checked by a Radau integration",
        f"{which} coefficients: max_t |beta| in [{lo:.12f}, {hi:.12f}] (certified; "
        f"{'negative' if bound.sign < 0 else 'positive'} lobe), attained for t in "
        f"[{t_lo:.5f}, {t_hi:.5f}]; |beta| <= {bound.tail_bound:.4f} for t >= 5. "
        f"Printed {printed['max_abs_beta']} at around {printed['t_peak']} (value "
        f"+/-{half_unit(printed['max_abs_beta']):g}, time +/-0.01): "
        f"{'agrees' if value_ok else 'disagrees'} / {'agrees' if time_ok else 'disagrees'}. "
        f"With the {other} coefficients the maximum is {alt.value:.6f} "
        f"({deviation(alt.value, printed['max_abs_beta'])}). Numeric ODE max on a 1 ms "
        f"grid: {ode_max:.8f}.",
        _bound_figure(ctx))
