# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Chapter 4 simulated: SMC against reliable SMC with fault detection
#
# **Claims computed here** (ledger ids; the report links each to this notebook):
# `C4.sim.beta_within`, `C4.sim.detect`, `C4.sim.speed`, `C4.sim.sigma`,
# `C4.sim.residual`, `C4.sim.controls_after_5`, `C4.sim.multi_fault`,
# `C4.beta_bound.assumptions`, `C4.scenario.adhesion`.
#
# The seed's §4.3 claims that when a wheel actuator fails mid-manoeuvre, the reliable SMC
# (RSMC), switched in by the observer's alarm, keeps the yaw rate on its reference and the
# side slip within the analytic bound 0.3678 of (4.26), while the conventional SMC loses
# tracking and brakes the car hard: V(10 s) = 24.48 m/s against 16.3 m/s, fault detected at
# about t = 2.506 s.  It names two- and three-fault cases and gives no data for them.
#
# This notebook runs the workbench's 7-DOF closed loop (`sim.yaw.closed_loop`: the
# generated model of the chapter-4 proofs, the filter (4.8), the law (4.24) with
# sat(σ/ε), the observer (4.27)-(4.28) and its alarm as an integration event) and shows
# what the ledger's C4.sim.* rows rest on.  The switching gain ρ is **not** in the seed;
# its calibration is below, and so is the table of which claims hold under which
# reading of the open options.
#
# **Symbols.**  State $x = [V, \beta, \gamma, \omega_1, \dots, \omega_4]$ (speed, side
# slip, yaw rate, wheel speeds; wheels 1-4 front-right, front-left, rear-right,
# rear-left, notebook `yaw_rsmc` draws them), torques $T_1, \dots, T_4$ ($T_i > 0$
# brakes), steering angle $\delta$.  $\gamma_d$ is the reference yaw rate from the filter
# (4.8) with time constant $\tau$ and the steady-state gain $\gamma_{ss}$ (4.9) of the
# cornering stiffnesses $C_f$, $C_r$, the mass $m$ and the axle distances $l_f$, $l_r$;
# $e = \gamma - \gamma_d$, $\sigma = \dot e + k_2e$.  (4.10) writes
# $\ddot\gamma = \phi + Gu + d$ with $G = [g_1, \dots, g_4]$; $H$ and $F$ are the healthy
# and faulty actuator sets with gains $G_H$, $G_F$ and pseudo-inverse $G_H^+$; $\hat u_F$
# is the diagnosed faulty torque; $\rho$, $\eta$ the switching gains, $\varepsilon$ the
# boundary layer.  The observer (4.27) has states $\zeta_i$, gain $a$ and residuals
# $r_i = \omega_i - \zeta_i$ (4.28); $R_w$, $J_w$ wheel radius and inertia, $f_{xi}$ the
# longitudinal tyre force, $T_{cmd}$ the commanded torque.  $d$ is the disturbance, $D$
# its integral; $\Delta$ the lumped uncertainty of Assumption 4.1.

# %%
import io

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Image, Markdown, Math, display

from vehicle_workbench.analysis.checks.c4_physics import adhesion_facts
from vehicle_workbench.analysis.notation import equation, latex
from vehicle_workbench.analysis.yaw import sim_figures as figs
from vehicle_workbench.analysis.yaw.calibration import disturbance_rho, figure_calibration
from vehicle_workbench.analysis.yaw.sensitivity import factorial, format_table, sensitivity
from vehicle_workbench.analysis.yaw.sim_beta import check_assumptions, linear_comparison
from vehicle_workbench.analysis.yaw.sim_claims import CLAIM_FUNCTIONS
from vehicle_workbench.analysis.yaw.sim_runs import RunKey, run_for
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound, gamma_ss_expr
from vehicle_workbench.proofs.yaw.disturbance import disturbance_proof
from vehicle_workbench.proofs.yaw.fdd_observer import alarm_delay
from vehicle_workbench.proofs.yaw.rsmc_law import law_symbols
from vehicle_workbench.sim.yaw.rsmc_control import seed_gains
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT, SCENARIOS


def show(fig, caption=None):
    """Display a figure as PNG at its own resolution (at least 100 dpi), then its caption
    (the report's, from the caption function beside the figure function)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=max(fig.dpi, 100), bbox_inches="tight")
    plt.close(fig)
    display(Image(buffer.getvalue()))
    if caption is not None:
        display(Markdown(caption))


interp = default_interpretation()
print(dict(interp["yaw"]))

# %% [markdown]
# ## The control law being simulated
#
# The reference yaw rate: the steady-state gain (4.9) through the first-order filter (4.8),
# $\tau\dot\gamma_d = \gamma_{ss}\delta - \gamma_d$, with

# %%
display(Math(equation(r"\gamma_{ss}", gamma_ss_expr())))

# %% [markdown]
# The reliable SMC (4.24) for a healthy set $H$, with the seed's anti-chatter
# replacement of $\mathrm{sgn}(\sigma)$ by $\mathrm{sat}(\sigma/\varepsilon)$; for the
# seed's single fault $H = \{1, 2, 3\}$, $F = \{4\}$:

# %%
ls = law_symbols()
sat = sp.Function("sat")
g_ = [ls[f"g_{i}"] for i in (1, 2, 3, 4)]
G_H = sp.Matrix([g_[:3]])
G_H_pinv = G_H.T / (G_H * G_H.T)[0, 0]
bracket = (ls["phi"] + g_[3] * ls["u_hat_4"] - ls["gamma_dd_d"] + ls["k_2"] * ls["e_dot"]
           + (ls["rho"] + ls["eta"]) * sat(ls["sigma"] / ls["epsilon"]))
display(Math(r"u_H = -G_H^+\bigl[\phi + G_F\hat u_F - \ddot\gamma_d + k_2\dot e + (\rho + \eta)"
             r"\,\mathrm{sat}(\sigma/\varepsilon)\bigr],\qquad G_H^+ = G_H^T(G_HG_H^T)^{-1}"))
display(Math(r"\begin{bmatrix}T_1\\T_2\\T_3\end{bmatrix} = u_H = " + latex(-G_H_pinv * bracket)
             + r",\qquad \mathrm{sat}(z) = \min(1, \max(-1, z))"))

# %% [markdown]
# The diagnosis from the observer (4.27)-(4.28), which also raises the alarm:

# %%
display(Math(r"\dot\zeta_i = \frac{R_wf_{xi} - T_{cmd,i}}{J_w} + a(\omega_i - \zeta_i),\quad "
             r"r_i = \omega_i - \zeta_i,\quad \hat u_F = T_{F,cmd} - aJ_wr_F,\quad "
             r"\text{alarm } i \text{ when } |r_i| > 1"))
gains = seed_gains()
display(Math(r",\quad ".join(equation(latex(ls[k]), sp.nsimplify(v)) for k, v in gains.items())
             + r",\quad " + equation(r"\rho", sp.nsimplify(interp["yaw"]["rho"]))
             + r"\ \text{(not in the seed; calibrated below)}"))

# %% [markdown]
# The conventional **SMC** is the same law with $H = \{1, 2, 3, 4\}$, $F = \emptyset$
# throughout: it keeps commanding the failed wheel.  The **RSMC** starts the same way and
# moves an alarmed wheel from $H$ to $F$, stops commanding it and uses its diagnosis
# $\hat u_F$.
#
# ## One fault: T4 = 0 from t = 2.5 s (§4.3.1)

# %%
R, S = (run_for(interp, "one_fault", scheme) for scheme in ("RSMC", "SMC"))
rows = ["| scheme | end | alarms [s] | V(10 s) [m/s] | max abs β [rad] |",
        "|---|---|---|---|---|"]
for run in (R, S):
    alarms = ", ".join(f"wheel {w}: {t:.4f}" for w, t in run.alarms.items())
    rows.append(f"| {run.config.scheme} | {run.stop.kind} | {alarms} | {run.final('V'):.4f} | "
                f"{np.abs(run.beta).max():.4f} |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# The figures carry the seed's caption numbers; its body text calls Fig. 4.2(c), (d)
# "Figs. 1(c) and 1(d)" and Fig. 4.5 "Fig. 4".  Under each figure, the caption the
# report prints under it (computed from the same runs).

# %%
bound = beta_bound(interp["yaw"]["beta_coeffs"], 30)
show(figs.fig_4_2(R, S, bound.value), figs.caption_4_2(R, S, bound.value))
show(figs.fig_4_3(R, S), figs.caption_4_3(R, S))

# %%
show(figs.fig_4_4_residuals(R, S), figs.caption_4_4_residuals(R, S))
show(figs.fig_4_4_torques(R, S), figs.caption_4_4_torques(R, S))
show(figs.fig_4_5(R, S), figs.caption_4_5(R, S))

# %% [markdown]
# The alarm delay against the observer's closed form: a constant mismatch ΔT trips
# |r| > 1 after $-\ln(1 - aJ_w/|\Delta T|)/a$ (`proofs.yaw.fdd_observer.alarm_delay`).  The
# commanded T4 changes during the delay, because σ leaves the layer as soon as T4 is lost.

# %%
k = int(np.argmax(R.t >= 2.5))
T4 = R.signals["T_cmd_4"][k]
print(f"T4 commanded at the onset: {T4:.2f} N m -> constant-fault delay "
      f"{1e3 * float(alarm_delay(abs(T4))):.3f} ms; simulated {1e3 * (R.alarms[4] - 2.5):.3f} ms; "
      f"the seed's 2.506 s means {1e3 * (2.506 - 2.5):.0f} ms")

# %% [markdown]
# ## The side slip against the linear (4.26)
#
# The bound 0.3678 is the maximum of (4.26) at V ≡ 30 under the reference γd.  Driving
# (4.26) with the *simulated* γd(t) and δ(t) shows how good the approximation is, and the
# seed's assumptions can be checked along the trajectory (thresholds fixed in
# `analysis.yaw.sim_beta`).

# %%
lin = linear_comparison(R, interp["yaw"]["beta_coeffs"])
linear = (R, lin.beta_linear, bound.value, interp["yaw"]["beta_coeffs"])
show(figs.fig_beta_linear(*linear), figs.caption_beta_linear(*linear))
print(f"max|beta| simulated {np.abs(R.beta).max():.4f}, (4.26) driven by the run "
      f"{lin.max_abs_linear:.4f}, largest difference {lin.max_abs_difference:.4f} rad at "
      f"t = {lin.t_max_difference:.3f} s; certified bound {bound.value:.6f}")
for a in check_assumptions(R):
    print(" -", a.describe())

# %% [markdown]
# ## What the lane change asks of the tyres
#
# Tracking $\gamma = \gamma_d$ at constant speed takes the lateral acceleration
# $V\gamma_d$; no tyre gives more than its peak force, $\mu_{peak}g$ with
# $\mu_{peak} = D_y/F_z$ of the lateral Magic Formula (ledger claim
# C4.scenario.adhesion):

# %%
adhesion = adhesion_facts()
demand, limit = adhesion.demand_lo, float(adhesion.adhesion_limit)
print(f"max V|gamma_d| >= {demand:.2f} m/s^2 against the adhesion limit {limit:.2f} m/s^2 "
      f"({demand / limit:.2f} times)")

# %% [markdown]
# ## Calibrating ρ
#
# Assumption 4.1 asks $|G_F\Delta u_F + d_{\rm eff}| \le \rho$.  With d entering through γ̇,
# $d_{\rm eff} = d + (\partial F_\gamma/\partial\gamma)D$: the disturbance bound alone gives
# $\rho_d = 1.6 + \max_t|\partial F_\gamma/\partial\gamma|\,\sup|D|$.  During a detection
# window (fault active, no alarm yet) no ρ covers an undetected outage.

# %%
proof = disturbance_proof()
d = disturbance_rho(R)
print(f"sup|d| in [{proof.sup_d[0]:.10f}, {proof.sup_d[1]:.10f}] (certified; triangle "
      f"{float(proof.triangle_d)}), sup|D| = {proof.sup_D[1]:.6f}")
print(f"max |dF_gamma/dgamma| along the RSMC run = {d.max_damping:.4f} 1/s")
print(f"rho_d = {d.triangle:.4f} (triangle), {d.certified:.4f} (certified sup|d|); "
      f"sampled |Delta| outside the detection windows <= {d.sampled_delta:.4f} "
      f"(t = {d.t_sampled:.3f} s)")

# %% [markdown]
# V(10 s) of both schemes and the alarm time against ρ from $\rho_d$ up to 10, on the grid
# of the report's figure (`analysis.yaw.calibration.figure_grid`; the ledger's detail uses
# the coarser `ledger_grid`).  The misfit is the larger relative deviation of the two
# V(10) from the printed 24.48 and 16.3.

# %%
study = figure_calibration(RunKey.of(interp, "one_fault", "RSMC"))
rows = ["| ρ | V(10) RSMC | V(10) SMC | alarm RSMC [s] | misfit | stopped |",
        "|---|---|---|---|---|---|"]
rows += [f"| {r.rho:.3g} | {r.V_RSMC:.3f} | {r.V_SMC:.3f} | {r.alarm_RSMC:.5f} | "
         f"{100 * r.misfit:.2f} % | {r.stopped} |" for r in study.rows]
display(Markdown("\n".join(rows)))
print(f"best on this grid: rho = {study.best.rho:g}; in use: rho = {study.current:g}")
show(figs.fig_calibration(study), figs.caption_calibration(study))

# %% [markdown]
# What the disturbance bound justifies (ρ ≈ 2) does not reproduce the seed: near it the
# SMC keeps its speed.  The printed speeds need a larger gain; the default ρ = 7 is the
# grid point with the smallest misfit, and no single ρ reproduces both printed speeds to
# their printed digits, nor the alarm time (which barely moves with ρ).
#
# ## Two and three faults
#
# The workbench's cases: T4 at 2.5 s then T3 at 3.5 s (then T2 at 4.0 s), and the same
# wheels failing together at 2.5 s.  With three faults one healthy wheel (k = 1) carries
# (4.24) alone, and $G_H = g_1$ vanishes at its peak slip (C4.pinv).  The figure has one
# column per case: e against the tracking limit of C4.sim.multi_fault, β against the
# one-fault bound, V, and the RSMC's commanded torques.

# %%
multi = {case: (run_for(interp, case, "RSMC"), run_for(interp, case, "SMC"))
         for case in MULTI_FAULT}
rows = ["| case | RSMC end | alarms | RSMC max abs e after the last fault | min norm of $G_H$ | "
        "V(10) RSMC | SMC max abs e | V(10) SMC |", "|---|---|---|---|---|---|---|---|"]
for case, (Rm, Sm) in multi.items():
    last = SCENARIOS[case].last_fault
    e_R = np.abs(Rm.signals["e"][Rm.window(last)]).max()
    e_S = np.abs(Sm.signals["e"][Sm.window(last)]).max()
    alarms = ", ".join(f"{w}: {t:.3f}" for w, t in Rm.alarms.items())
    rows.append(f"| {case} | {Rm.stop.kind} | {alarms} | {e_R:.4f} | "
                f"{Rm.signals['G_H_norm'].min():.3f} | {Rm.final('V'):.2f} | {e_S:.4f} | "
                f"{Sm.final('V'):.2f} |")
display(Markdown("\n".join(rows)))
show(figs.fig_multi_fault(multi, bound.value), figs.caption_multi_fault(multi, bound.value))

# %% [markdown]
# ## The ledger rows under the defaults

# %%


def fmt(value):
    """A ledger value for a table: floats to 4 digits, dicts entry-wise."""
    if isinstance(value, dict):
        return ", ".join(f"{k} = {fmt(v)}" for k, v in value.items())
    return f"{value:.4g}" if isinstance(value, float) else str(value)


table = ["| claim | status | value |", "|---|---|---|"]
for cid, fn in CLAIM_FUNCTIONS.items():
    found = fn(interp)
    table.append(f"| {cid} | {found.status} | {fmt(found.value)} |")
display(Markdown("\n".join(table)))

# %% [markdown]
# ## Which claims hold under which reading
#
# Every combination of `tyre_units`, `mz_form` and ρ ∈ {2, 7} (the other options as set).
# `ratio_radian` tyres are about 60 times softer than the percent/degree reading, and the
# RSMC's one healthy wheel reaches its peak slip in the three-fault cases.

# %%
rows = sensitivity(factorial(interp))
print(format_table(rows))
show(figs.fig_sensitivity(rows, list(CLAIM_FUNCTIONS)),
     figs.caption_sensitivity(rows, list(CLAIM_FUNCTIONS)))

# %% [markdown]
# The numbers behind the statuses, per reading:

# %%
print(f"{'reading':33s} {'V_RSMC':>7} {'V_SMC':>7} {'alarm':>8} {'max|beta|':>9} "
      f"{'T>5.1/T':>8} {'3 faults max|e|':>15}")
for r in rows:
    v = r.values
    speed, controls = v["C4.sim.speed"], v["C4.sim.controls_after_5"]
    share = controls["max_abs_T_after_5.1s"] / controls["max_abs_T_lane_change"]
    print(f"{r.label:33s} {speed['RSMC']:7.3f} {speed['SMC']:7.3f} {v['C4.sim.detect']:8.5f} "
          f"{v['C4.sim.beta_within']['max_abs_beta_RSMC']:9.4f} {share:8.3f} "
          f"{v['C4.sim.multi_fault']['three_simultaneous']:15.4f}")

# %% [markdown]
# ## Appendix: integrator counters

# %%
for run in (R, S):
    print(f"{run.config.scheme}: {run.nfev} right-hand-side calls, stop: {run.stop.describe()}")
for case, (Rm, Sm) in multi.items():
    print(f"{case}: RSMC {Rm.nfev}, SMC {Sm.nfev} right-hand-side calls")

# %% [markdown]
# ## Summary of the computed numbers

# %%
summary = {
    "V(10 s) RSMC / SMC (seed 24.48 / 16.3)": f"{R.final('V'):.2f} / {S.final('V'):.2f} m/s",
    "alarm of wheel 4 (seed 2.506 s)": f"{R.alarms[4]:.4f} s",
    "max abs β RSMC against the bound of (4.26)":
        f"{np.abs(R.beta).max():.4f} / {bound.value:.4f} rad",
    "lateral acceleration demanded / adhesion limit": f"{demand:.1f} / {limit:.1f} m/s²",
    "ρ from the disturbance bound / in use": f"{d.triangle:.2f} / {study.current:g}",
}
display(Markdown("| quantity | value |\n|---|---|\n"
                 + "\n".join(f"| {k} | {v} |" for k, v in summary.items())))

# %% [markdown]
# ## What a designer should take from this
#
# Built from the runs and checks above (`analysis.yaw.notes`): every number and every
# "holds" here is the ledger's, so the notes cannot contradict its rows.

# %%
from vehicle_workbench.analysis.yaw.notes import render, yaw_notes  # noqa: E402

display(Markdown(render(yaw_notes(interp))))
