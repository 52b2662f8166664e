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

# %%
import io

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, display

from vehicle_workbench.analysis.yaw import sim_figures as figs
from vehicle_workbench.analysis.yaw.calibration import RHO_MAX, calibration, disturbance_rho
from vehicle_workbench.analysis.yaw.sensitivity import factorial, format_table, sensitivity
from vehicle_workbench.analysis.yaw.sim_beta import check_assumptions, linear_comparison
from vehicle_workbench.analysis.yaw.sim_claims import CLAIM_FUNCTIONS
from vehicle_workbench.analysis.yaw.sim_runs import RunKey, run_for
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound
from vehicle_workbench.proofs.yaw.disturbance import disturbance_proof
from vehicle_workbench.proofs.yaw.fdd_observer import alarm_delay
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT, SCENARIOS


def show(fig):
    """Display a figure as PNG (the figure module draws with the Agg backend)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=70, bbox_inches="tight")
    plt.close(fig)
    display(Image(buffer.getvalue()))


interp = default_interpretation()
print(dict(interp["yaw"]))

# %% [markdown]
# ## One fault: T4 = 0 from t = 2.5 s (§4.3.1)
#
# Both schemes run (4.24) with all four wheels until the first alarm; the SMC keeps doing
# so, the RSMC moves the alarmed wheel to F, stops commanding it and uses the diagnosis
# $\hat u_F = T_{F,cmd} - aJ_wr_F$.

# %%
R, S = (run_for(interp, "one_fault", scheme) for scheme in ("RSMC", "SMC"))
for run in (R, S):
    print(f"{run.config.scheme}: stop = {run.stop.kind}, alarms = {run.alarms}, "
          f"V(10) = {run.final('V'):.4f} m/s, max|beta| = {np.abs(run.beta).max():.4f} rad, "
          f"{run.nfev} right-hand-side calls")

# %%
bound = beta_bound(interp["yaw"]["beta_coeffs"], 30)
show(figs.fig_4_2(R, S, bound.value))
show(figs.fig_4_3(R, S))

# %%
show(figs.fig_4_4_residuals(R, S))
show(figs.fig_4_4_torques(R, S))
show(figs.fig_4_5(R, S))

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
show(figs.fig_beta_linear(R, lin.beta_linear, bound.value, interp["yaw"]["beta_coeffs"]))
print(f"max|beta| simulated {np.abs(R.beta).max():.4f}, (4.26) driven by the run "
      f"{lin.max_abs_linear:.4f}, largest difference {lin.max_abs_difference:.4f} rad at "
      f"t = {lin.t_max_difference:.3f} s; certified bound {bound.value:.6f}")
for a in check_assumptions(R):
    print(" -", a.describe())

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
# V(10 s) of both schemes and the alarm time against ρ from $\rho_d$ up to 10.  The misfit
# is the larger relative deviation of the two V(10) from the printed 24.48 and 16.3.

# %%
grid = (round(d.triangle, 3), 3.0, 4.0, 5.0, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, RHO_MAX)
study = calibration(RunKey.of(interp, "one_fault", "RSMC"), grid)
print(f"{'rho':>6} {'V_RSMC':>8} {'V_SMC':>8} {'alarm':>9} {'misfit':>8}")
for r in study.rows:
    print(f"{r.rho:6.3g} {r.V_RSMC:8.3f} {r.V_SMC:8.3f} {r.alarm_RSMC:9.5f} "
          f"{100 * r.misfit:7.2f}% {r.stopped}")
print(f"best on this grid: rho = {study.best.rho:g}; in use: rho = {study.current:g}")
show(figs.fig_calibration(study))

# %% [markdown]
# What the disturbance bound justifies (ρ ≈ 2) does not reproduce the seed: near it the
# SMC keeps its speed.  The printed speeds need a larger gain; the default ρ = 7 is the
# grid point with the smallest misfit, and no single ρ reproduces both printed speeds to
# their printed digits, nor the alarm time (which barely moves with ρ).
#
# ## Two and three faults
#
# The spec's cases: T4 at 2.5 s then T3 at 3.5 s (then T2 at 4.0 s), and the same wheels
# failing together at 2.5 s.  With three faults one healthy wheel (k = 1) carries (4.24)
# alone, and $G_H = g_1$ vanishes at its peak slip (C4.pinv).

# %%
multi = {case: (run_for(interp, case, "RSMC"), run_for(interp, case, "SMC")) for case in MULTI_FAULT}
for case, (Rm, Sm) in multi.items():
    last = SCENARIOS[case].last_fault
    e_R = np.abs(Rm.signals["e"][Rm.window(last)]).max()
    e_S = np.abs(Sm.signals["e"][Sm.window(last)]).max()
    print(f"{case:19s} RSMC: {Rm.stop.kind}, alarms {Rm.alarms}, max|e| after {last:g} s = "
          f"{e_R:.4f}, min||G_H|| = {Rm.signals['G_H_norm'].min():.3f}, V(10) = "
          f"{Rm.final('V'):.2f} | SMC: max|e| = {e_S:.4f}, V(10) = {Sm.final('V'):.2f}")
show(figs.fig_multi_fault(multi))

# %% [markdown]
# ## The ledger rows under the defaults

# %%
for cid, fn in CLAIM_FUNCTIONS.items():
    found = fn(interp)
    print(f"{cid:24s} {found.status:11s} {found.value}")

# %% [markdown]
# ## Which claims hold under which reading
#
# Every combination of `tyre_units`, `mz_form` and ρ ∈ {2, 7} (the other options as set).
# `ratio_radian` tyres are about 60 times softer than the percent/degree reading, and the
# RSMC's one healthy wheel reaches its peak slip in the three-fault cases.

# %%
rows = sensitivity(factorial(interp))
print(format_table(rows))
show(figs.fig_sensitivity(rows, list(CLAIM_FUNCTIONS)))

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
