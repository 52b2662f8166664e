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
# # Chapter 3 re-simulated: SDRE0, SDRE1 and SDRE+ISMC under a degraded rear-left brake
#
# The seed's case for the combined scheme (§3.3.3) is a simulation: with the rear-left
# torque at 60 % and a disturbance $0.5\sin 20t$ on $\dot\lambda_{rl}$, the SDRE alone
# (SDRE1) loses slip tracking and drifts sideways while SDRE+ISMC stays close to the
# nominal SDRE0.  This notebook re-runs it from the proved model (issue 3) with the
# spec's set-up: a 1 kHz held controller, the plant integrated inside each hold
# (Dormand–Prince 5(4) with error control), stop at $V_x < 0.5$ m/s.  Every function
# called here is the one the ledger (`workbench verify --only 'C3.*'`) runs; the
# criteria of the seed's qualitative words are fixed in `analysis.braking.sim_runs.CRITERIA`.

# %%
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

from vehicle_workbench.analysis.braking.sim_claims import SIM_CLAIMS
from vehicle_workbench.analysis.braking.sim_figures import (
    controls_figure,
    sliding_figure,
    slips_figure,
    states_figure,
)
from vehicle_workbench.analysis.braking.sim_runs import (
    CRITERIA,
    braking_run,
    first_exit,
    hold_study,
    layer_radius,
    three_runs,
)
from vehicle_workbench.analysis.checks.c3_reaching import reaching
from vehicle_workbench.analysis.ledger._registry import CheckContext
from vehicle_workbench.proofs.braking.ismc_reaching import reaching_proof, seed_premises
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig

CONFIG = BrakingConfig()
runs = three_runs(CONFIG)
for case, run in runs.items():
    print(f"{case:10s} {run.stop.describe()}\n{'':10s} {run.seconds:.2f} s wall, "
          f"J = {run.J_cmd:.6g} (commanded), {run.J_act:.6g} (actual torque); Riccati: "
          f"{run.care.nk_solves} warm-started NK steps, {run.care.full_solves} full solves, "
          f"{run.care.fallbacks} fallbacks")
print(dict(CRITERIA))

# %% [markdown]
# ## The first four states (seed Fig. 3.2) and the slips (Fig. 3.3)

# %%
states_figure(runs)
plt.show()
slips_figure(runs)
plt.show()

# %% [markdown]
# SDRE1's lateral velocity, yaw rate and steering angle are far above the other two
# cases (ratios below), and its rear-left slip stays far below $\lambda^* = 0.15$: the
# 40 % torque loss is compensated only through the slip error itself.

# %%
lateral = SIM_CLAIMS["C3.sim.sdre1_lateral"](CONFIG)
slip = SIM_CLAIMS["C3.sim.sdre1_lambda_rl"](CONFIG)
print(lateral.status, lateral.detail)
print(slip.status, slip.value)
assert lateral.status == "reproduced" and slip.status == "reproduced"

# %% [markdown]
# ## The reaching condition and the boundary layer
#
# The reaching condition is proved symbolically for the uncertain plant (and sampled
# with the generated model); the seed's premises hold for the decoupled $D_s$ but the
# disturbance violates $\|D_sd\| \le \rho_d$ for the coupled one.

# %%
print("proof complete:", reaching_proof().proved)
for c in (0, 0.5):
    p = seed_premises(c)
    print(f"c = {c}: ||dG|| = {p.norm_dG} <= {p.kappa}: {p.p1}; max||Ds d|| = {p.max_Ds_d} "
          f"<= {p.rho_d}: {p.p3}")
print(reaching(CheckContext(default_interpretation())).value)

# %% [markdown]
# Inside the layer the switching control is a gain $\rho/\varepsilon$ on
# $w = (D_sG_1)^T\sigma$, and $G_1 \propto 1/V_x$: held for 1 ms, the layer map
# $I - \frac{h\rho}{\varepsilon}D_sG_1(I + \Delta G)(D_sG_1)^T$ loses contraction at low
# speed.  Its spectral radius crosses 1 shortly before the sliding variable leaves the
# layer (seed Fig. 3.4 claims it never does):

# %%
ismc = runs["SDRE+ISMC"]
radius = layer_radius(ismc)
k = first_exit(ismc)
fig, ax = plt.subplots(figsize=(7, 3))
ax.semilogy(ismc.t, radius, "k", lw=0.8, label="held-layer radius")
ax.semilogy(ismc.t, np.linalg.norm(ismc.w, axis=1) / CONFIG.eps, "tab:blue", lw=0.6,
            label="||w|| / eps")
ax.axhline(1, color="grey", ls=":")
ax.set_xlabel("t [s]")
ax.legend()
plt.show()
print(f"radius > 1 from t = {ismc.t[np.argmax(radius > 1)]:.3f} s, first exit at "
      f"t = {ismc.t[k]:.3f} s, V_x = {ismc.x[k, 0]:.3f} m/s")
assert ismc.t[np.argmax(radius > 1)] <= ismc.t[k]

# %% [markdown]
# Is the exit the sampling's doing or the law's?  The radius crosses 1 where
# $h\rho\lambda_{max}(D_sG_1(D_sG_1)^T)/\varepsilon = 2$, and $\lambda_{max} \propto
# 1/V_x^2$, so if the hold is to blame the exit speed should scale like $h^{1/2}$ and go
# to 0 with h.  The same SDRE+ISMC run with shorter holds:

# %%
study = hold_study(CONFIG)
for h, t_exit, v_exit in zip(study.holds, study.exit_time, study.exit_speed):
    print(f"hold {h * 1e3:5.2f} ms: leaves the layer at t = {t_exit:.3f} s, V_x = {v_exit:.3f} m/s")
print(f"exit speed ~ h^{study.exponent:.2f}")

# %% [markdown]
# It does: the exit speed falls roughly as $h^{1/2}$.  The layer loss belongs to
# the 1 kHz sampling, not to the continuous-time ISMC, which is why the ledger's
# `C3.sim.in_layer` says *differs* (for the 1 kHz reproduction) rather than
# *contradicted*.

# %%
sliding_figure(ismc)
plt.show()
controls_figure(runs)
plt.show()

# %% [markdown]
# ## The ledger rows under the default interpretation

# %%
rows = {cid: claim(CONFIG) for cid, claim in SIM_CLAIMS.items()}
table = ["| claim | status | value |", "|---|---|---|"]
for cid, f in rows.items():
    value = ", ".join(f"{k}={v:.5g}" if isinstance(v, float) else
                      f"{k}=[{', '.join(f'{e:.4g}' for e in v)}]" if isinstance(v, list) else
                      f"{k}={v}" for k, v in f.value.items())
    table.append(f"| {cid} | {f.status} | {value} |")
display(Markdown("\n".join(table)))

# %% [markdown]
# ## The Riccati solve along the run; chord against secant near $V_c$
#
# The chord pair loses stabilizability at $V_c \approx 13.725$ m/s *if* every slip sits
# at $\lambda^*$ with $\delta = \gamma = 0$.  The simulated transients pass $V_c$ with
# $\delta \ne 0$, so the closed loop stays Hurwitz; the verified fallbacks all happen in
# the chattering tail of SDRE+ISMC.

# %%
print(rows["C3.sim.vx_to_zero"].detail)
assert all(runs[c].care.fallbacks == 0 for c in ("SDRE0", "SDRE1"))
assert min(ismc.fallback_times) > ismc.t[k]       # every fallback after the layer exit
fig, ax = plt.subplots(figsize=(7, 3))
for force in ("chord", "secant"):
    run = braking_run("SDRE0", CONFIG.with_(sdc_force=force))
    ax.semilogy(run.x[:, 0], -run.abscissa, label=f"{force}: -max Re eig(A - BK)")
ax.axvline(13.725, color="grey", ls=":")
ax.set_xlabel("V_x [m/s]")
ax.legend()
plt.show()

# %% [markdown]
# ## Convergence in the integration step
#
# The same runs with the largest step inside the hold halved and the tolerance divided
# by 100 (the `slow` test `test_halving_the_integration_step_changes_no_ledger_status`
# asserts the statuses and these agreements):

# %%
from vehicle_workbench.analysis.braking.sim_runs import refined  # noqa: E402

fine = three_runs(refined(CONFIG))
for case in runs:
    a, b = runs[case], fine[case]
    n = min(len(a.t), len(b.t))
    print(f"{case:10s} J {a.J_cmd:.10g} vs {b.J_cmd:.10g}, stop {a.t_stop:.6f} vs "
          f"{b.t_stop:.6f}, max |dx| {np.abs(a.x[:n] - b.x[:n]).max():.2e}")
kr = int(np.argmax(radius > 1))
print(f"SDRE+ISMC until its layer map turns unstable (t < {ismc.t[kr]:.3f} s): max |dx| "
      f"{np.abs(ismc.x[:kr] - fine['SDRE+ISMC'].x[:kr]).max():.2e}")
for cid in rows:
    kwargs = {"convergence": False} if cid == "C3.sim.vx_to_zero" else {}
    assert SIM_CLAIMS[cid](refined(CONFIG), **kwargs).status == rows[cid].status

# %% [markdown]
# ## Interpretations table: each claim's status under `friction_velocity` × `bias`
#
# (`sdc_force = chord`, the seed's $\varepsilon$ and the coupled $c = 0.5$ for C3.coupled.)

# %%
combos = [(f, b) for f in ("lambda_v", "v") for b in ("cancel", "augment")]
status = {}
for f, b in combos:
    interp = default_interpretation().with_setting(f"braking.friction_velocity={f}")
    interp = interp.with_setting(f"braking.bias={b}")
    config = BrakingConfig.from_interpretation(interp)
    status[(f, b)] = {cid: claim(config).status for cid, claim in SIM_CLAIMS.items()
                      if cid != "C3.sim.vx_to_zero"}
    status[(f, b)]["C3.sim.vx_to_zero"] = SIM_CLAIMS["C3.sim.vx_to_zero"](
        config, convergence=False).status
    status[(f, b)]["C3.reaching"] = reaching(CheckContext(interp)).status
ids = ["C3.reaching", *SIM_CLAIMS]
head = "| claim | " + " | ".join(f"{f}, {b}" for f, b in combos) + " |"
lines = [head, "|---" * (len(combos) + 1) + "|"]
lines += [f"| {cid} | " + " | ".join(status[c][cid] for c in combos) + " |" for cid in ids]
display(Markdown("\n".join(lines)))
for f, b in combos:
    for case in ("SDRE0", "SDRE1", "SDRE+ISMC"):
        r = braking_run(case, BrakingConfig(friction_velocity=f, bias=b))
        print(f"{f:8s} {b:7s} {case:10s} {r.stop.kind:8s} t = {r.t_stop:.3f} s, "
              f"V_x(end) = {r.x_end[0]:.3f}, J = {r.J_cmd:.4g}")
