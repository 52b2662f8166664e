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
# **Claims computed here** (ledger ids; the report links each to this notebook):
# `C3.reaching`, `C3.sim.vx_to_zero`, `C3.sim.sdre1_lateral`, `C3.sim.sdre1_lambda_rl`,
# `C3.sim.in_layer`, `C3.sim.eps_trend`, `C3.sim.trl_actual`, `C3.sim.deltaS`, `C3.J`,
# `C3.J.order`, `C3.coupled`.
#
# The seed's case for the combined scheme (§3.3.3) is a simulation: with the rear-left
# torque at 60 % and a disturbance $0.5\sin 20t$ on $\dot\lambda_{rl}$, the SDRE alone
# (SDRE1) loses slip tracking and drifts sideways while SDRE+ISMC stays close to the
# nominal SDRE0.  This notebook re-runs it from the proved model of the `braking_sdc`
# notebook: a 1 kHz held controller, the plant integrated inside each hold
# (Dormand–Prince 5(4) with error control), stop at $V_x < 0.5$ m/s.  Every function
# called here is the one the ledger (`workbench verify --only 'C3.*'`) runs; the
# criteria of the seed's qualitative words are fixed in `analysis.braking.sim_runs.CRITERIA`.
#
# **Symbols.**  State $e_1 = [V_x, V_y, \gamma, \delta, e_5, e_6, e_7]$ (longitudinal and
# lateral velocity, yaw rate, steering angle, slip errors $e_{4+\alpha} = \lambda_\alpha -
# \lambda^*$ of the wheels $\alpha = f, rr, rl$); input $u = [\delta_S, T_f, T_{rr},
# T_{rl}]$ (steering command, brake torques).  The plant is $\dot e_1 = f_1(e_1) +
# G_1(e_1)(I + \Delta G)u + d$ with the SDC form $f_1 = A_1e_1 + b$ (3.4), the actuator
# uncertainty $\Delta G$ and the disturbance $d$.  The SDRE has weights $Q$, $R$ and the
# state-dependent Riccati solution $P(e_1)$; $u_0$ is its control.  The ISMC has the
# sliding variable $\sigma$ with matrix $D_s = [0_{4\times3}\ D]$, the switching
# variable $w = (D_sG_1)^T\sigma$, the switching control $u_1$ with gain $\rho$, the
# boundary layer $\varepsilon$, and the seed's bounds $\kappa$ (on $\|\Delta G\|$),
# $\rho_d$ (on $\|D_sd\|$) and the margin $\rho_g$.  $h$ is the controller hold,
# $J = \int e_1^TQe_1 + u^TRu\,dt$ the quadratic cost.

# %%
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Markdown, Math, display

from vehicle_workbench.analysis.braking.sim_claims import SIM_CLAIMS
from vehicle_workbench.analysis.braking.sim_figures import (
    abscissa_figure,
    controls_caption,
    controls_figure,
    layer_radius_figure,
    sliding_caption,
    sliding_figure,
    slips_caption,
    slips_figure,
    states_caption,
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
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.analysis.notation import equation, latex
from vehicle_workbench.proofs.braking.ismc_reaching import (
    COUPLING,
    gain_expr,
    ismc_parameters,
    ismc_symbols,
    reaching_proof,
    seed_premises,
    seed_uncertainty,
    sliding_D,
)
from vehicle_workbench.proofs.braking.parameters import seed_weights
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig

CONFIG = BrakingConfig()

# %% [markdown]
# ## The control laws being simulated
#
# **SDRE** (option `bias = cancel`): at every tick the Riccati equation of the SDC pair is
# solved at the measured state and the bias of (3.4) is cancelled through the input rows:

# %%
A1, P_, Q_ = (sp.MatrixSymbol(n, 7, 7) for n in ("A_1", "P", "Q"))
G1, R_ = sp.MatrixSymbol("G_1", 7, 4), sp.MatrixSymbol("R", 4, 4)
e1 = sp.MatrixSymbol("e_1", 7, 1)
riccati = A1.T * P_ + P_ * A1 - P_ * G1 * R_.I * G1.T * P_ + Q_
display(Math(latex(riccati) + r" = 0,\qquad P = P(e_1) \succ 0"))
display(Math(r"u_0 = " + latex(-R_.I * G1.T * P_ * e1)
             + r" - \bigl(G_1[3{:}7, :]\bigr)^{-1}\,b[3{:}7]"))
Q, R = seed_weights()
display(Math(r"Q = " + latex(Q) + r",\qquad R = " + latex(R)))

# %% [markdown]
# **ISMC** (3.12): the integral sliding variable, its switching variable $w$, and the
# unit-vector control with the boundary layer of width $\varepsilon$ (the seed's
# anti-chatter replacement), with the gain $\rho$ that the reaching proof requires:

# %%
s = ismc_symbols()
w, norm_w, eps, rho = sp.Symbol("w"), s["norm_w"], sp.Symbol("epsilon"), sp.Symbol("rho")
display(Math(r"\sigma = D_s\Bigl[e_1(t) - e_1(0) - \int_0^t \bigl(f_1(e_1) + G_1(e_1)u_0\bigr)"
             r"\,d\tau\Bigr],\qquad w = (D_sG_1)^T\sigma"))
u1 = sp.Piecewise((-rho * w / norm_w, norm_w > eps), (-rho * w / eps, True))
display(Math(equation("u_1", u1) + r",\qquad u = u_0 + u_1"))
display(Math(equation(r"\rho", gain_expr()) + r",\quad " + ",\\ ".join(
    equation(k, v) for k, v in ismc_parameters().items()) + r",\quad "
    + equation(r"\varepsilon", sp.nsimplify(CONFIG.eps))))
display(Math(r"D_s = [0_{4\times3}\ D],\qquad D = " + latex(sliding_D(0))
             + r"\ \text{(decoupled)},\qquad D = " + latex(sliding_D(sp.Symbol("c")))
             + r"\ \text{(coupled)}"))

# %% [markdown]
# **The plant** of the uncertain cases (SDRE1, SDRE+ISMC); SDRE0 has $\Delta G = 0$, $d = 0$:

# %%
unc = seed_uncertainty()
t = sp.Symbol("t")
d = sp.zeros(7, 1)
d[unc.row] = unc.amplitude * sp.sin(unc.omega * t)
display(Math(r"\dot e_1 = f_1(e_1) + G_1(e_1)(I + \Delta G)u + d,\qquad \Delta G = "
             + latex(unc.delta_G) + r",\qquad d = " + latex(d.T) + r"^T"))

# %% [markdown]
# ## The three runs

# %%
runs = three_runs(CONFIG)
rows = ["| case | end | $J$ (commanded torque) | $J$ (actual torque) |", "|---|---|---|---|"]
for case, run in runs.items():
    rows.append(f"| {case} | {run.stop.kind} at t = {run.t_stop:.3f} s | {run.J_cmd:.6g} | "
                f"{run.J_act:.6g} |")
display(Markdown("\n".join(rows)))
display(Markdown("Criteria for the seed's qualitative words: "
                 + ", ".join(f"`{k}` = {v}" for k, v in CRITERIA.items())))

# %% [markdown]
# ## The first four states (seed Fig. 3.2) and the slips (Fig. 3.3)
#
# The figures carry the seed's *caption* numbers.  The body text of §3.3.3 numbers the
# same figures one lower ("Figs. 3.1-3.4"; its "Fig. 3.3" shows the sliding variables and
# its "Fig. 3.4" the controls); for Figs. 3.6-3.9 text and captions agree.  Under each
# figure, its caption as the report prints it (computed from the same runs).

# %%
states_figure(runs)
plt.show()
display(Markdown(states_caption(runs)))
slips_figure(runs)
plt.show()
display(Markdown(slips_caption(runs)))

# %% [markdown]
# SDRE1's lateral velocity, yaw rate and steering angle are far above the other two
# cases, and its rear-left slip stays far below $\lambda^* = 0.15$: the 40 % torque loss
# is compensated only through the slip error itself.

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
print("reaching proof complete:", reaching_proof().proved)
rows = ["| coupling $c$ | $\\lVert\\Delta G\\rVert$ | $\\kappa$ | (P1) | "
        "$\\max\\lVert D_sd\\rVert$ | $\\rho_d$ | (P3) |", "|---|---|---|---|---|---|---|"]
for c in (0, sp.Rational(1, 2)):
    p = seed_premises(c)
    rows.append(f"| ${latex(c)}$ | ${latex(p.norm_dG)}$ | ${latex(p.kappa)}$ | {p.p1} | "
                f"${latex(p.max_Ds_d)}$ | ${latex(p.rho_d)}$ | {p.p3} |")
display(Markdown("\n".join(rows)))
print(reaching(CheckContext(default_interpretation())).value)

# %% [markdown]
# Inside the layer the switching control is a gain $\rho/\varepsilon$ on
# $w = (D_sG_1)^T\sigma$, and $G_1 \propto 1/V_x$: held for $h$ = 1 ms, the layer map
# $I - \frac{h\rho}{\varepsilon}D_sG_1(I + \Delta G)(D_sG_1)^T$ loses contraction at low
# speed.  Its spectral radius crosses 1 shortly before the sliding variable leaves the
# layer (seed Fig. 3.4 claims it never does):

# %%
ismc = runs["SDRE+ISMC"]
radius = layer_radius(ismc)
k = first_exit(ismc)
layer_radius_figure(ismc, radius)
plt.show()
t_radius = float(ismc.t[np.argmax(radius > 1)])
t_exit, v_exit = float(ismc.t[k]), float(ismc.x[k, 0])
print(f"radius > 1 from t = {t_radius:.3f} s; first exit at t = {t_exit:.3f} s, "
      f"V_x = {v_exit:.3f} m/s")
assert t_radius <= t_exit

# %% [markdown]
# Is the exit the sampling's doing or the law's?  The radius crosses 1 where
# $h\rho\lambda_{max}(D_sG_1(D_sG_1)^T)/\varepsilon = 2$, and $\lambda_{max} \propto
# 1/V_x^2$, so if the hold is to blame the exit speed should scale like $h^{1/2}$ and go
# to 0 with h.  The same SDRE+ISMC run with shorter holds:

# %%
study = hold_study(CONFIG)
rows = ["| hold $h$ [ms] | leaves the layer at $t$ [s] | at $V_x$ [m/s] |", "|---|---|---|"]
rows += [f"| {h * 1e3:5.2f} | {t_e:.3f} | {v_e:.3f} |"
         for h, t_e, v_e in zip(study.holds, study.exit_time, study.exit_speed, strict=True)]
display(Markdown("\n".join(rows)))
print(f"exit speed ~ h^{study.exponent:.2f}")

# %% [markdown]
# It does: the exit speed falls roughly as $h^{1/2}$ (exponent printed above).  The
# layer loss belongs to the 1 kHz sampling, not to the continuous-time ISMC, which is why
# the ledger's `C3.sim.in_layer` says *differs* (for the 1 kHz reproduction) rather than
# *contradicted*.  The sliding variables (seed Fig. 3.4: it plots $w$, the variable the
# switching acts on) and the controls (Fig. 3.5); the shaded tail is where SDRE+ISMC is
# outside its layer:

# %%
sliding_figure(ismc)
plt.show()
display(Markdown(sliding_caption(ismc)))
controls_figure(runs)
plt.show()
display(Markdown(controls_caption(runs)))

# %% [markdown]
# ## The coupled sliding matrix (seed Figs. 3.6-3.9)
#
# The seed repeats the runs with a coupled $D_s$ (its matrix is not printed; the
# workbench uses $D(c)$ above with $c = 0.5$, option `braking.ds_coupling`).  SDRE0 and
# SDRE1 do not use $D_s$ and are unchanged; the coupled SDRE+ISMC run replaces the
# decoupled one.

# %%
coupled = dict(runs)
coupled["SDRE+ISMC"] = braking_run("SDRE+ISMC", CONFIG.with_(ds_coupling=float(COUPLING)))
display(Math(r"D = " + latex(sliding_D(sp.nsimplify(COUPLING)))))
states_figure(coupled, "Fig. 3.6: first four states, coupled Ds")
plt.show()
display(Markdown(states_caption(coupled)))
slips_figure(coupled, "Fig. 3.7: slip errors, coupled Ds")
plt.show()
display(Markdown(slips_caption(coupled)))
sliding_figure(coupled["SDRE+ISMC"], "Fig. 3.8: sliding variables, coupled Ds")
plt.show()
display(Markdown(sliding_caption(coupled["SDRE+ISMC"])))
controls_figure(coupled, "Fig. 3.9: controls, coupled Ds")
plt.show()
display(Markdown(controls_caption(coupled)))

# %% [markdown]
# ## The ledger rows under the default interpretation
#
# As `workbench verify` reports them: each claim evaluated under the perturbation family
# (nominal, finer integration, the other CARE backend), its status the members' common
# one and each number with only the digits they all agree on; `chaotic` where none
# does (the chattering after the layer exit).  These are the numbers that come out the
# same on every machine; the trajectories' numbers printed elsewhere in this notebook
# are the nominal run's on the machine that executed it, and after t = 2.5 s they differ
# from one machine to another.

# %%
from vehicle_workbench.analysis.checks import LEDGER  # noqa: E402
from vehicle_workbench.analysis.ledger import format_value  # noqa: E402

rows = {r.claim.id: r for r in LEDGER.run([LEDGER.claims[cid] for cid in SIM_CLAIMS],
                                          CheckContext(default_interpretation()))}
table = ["| claim | status | value |", "|---|---|---|"]
table += [f"| {cid} | {r.status} | {format_value(r.value)} |" for cid, r in rows.items()]
display(Markdown("\n".join(table)))

# %% [markdown]
# ## The Riccati solve along the run; chord against secant near $V_c$
#
# The chord pair loses stabilizability at $V_c \approx 13.725$ m/s *if* every slip sits
# at $\lambda^*$ with $\delta = \gamma = 0$ (notebook `braking_sdc`).  The simulated
# transients pass $V_c$ with $\delta \ne 0$, so the closed loop stays Hurwitz; the
# verified fallbacks of the Riccati solver all happen in the chattering tail of
# SDRE+ISMC.

# %%
print(f"Riccati fallbacks: SDRE0 {runs['SDRE0'].care.fallbacks}, SDRE1 "
      f"{runs['SDRE1'].care.fallbacks}, SDRE+ISMC {ismc.care.fallbacks} (first at "
      f"t = {min(ismc.fallback_times):.3f} s, after the layer exit at {t_exit:.3f} s)")
assert all(runs[c].care.fallbacks == 0 for c in ("SDRE0", "SDRE1"))
assert min(ismc.fallback_times) > ismc.t[k]       # every fallback after the layer exit
by_force = {force: braking_run("SDRE0", CONFIG.with_(sdc_force=force))
            for force in ("chord", "secant")}
abscissa_figure(by_force, 13.725)
plt.show()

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

# %% [markdown]
# ## Appendix: convergence in the integration step, run ends, solver counters
#
# The same runs with the largest step inside the hold halved and the tolerance divided
# by 100 (the `slow` test `test_halving_the_integration_step_changes_no_ledger_status`
# asserts the statuses and these agreements).  The figures here are single trajectories
# printed to many digits on purpose, to show where they part: before the layer exit
# they agree to about 1e-9, after it they do not, and another machine prints other
# digits after it too.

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
    # a refined run alone gives the family's status, or NOT ROBUST made it differs
    alone = SIM_CLAIMS[cid](refined(CONFIG), **kwargs).status
    assert alone == rows[cid].status or "NOT ROBUST" in rows[cid].detail, cid

# %%
print(rows["C3.sim.vx_to_zero"].detail)
for case, run in runs.items():
    print(f"{case:10s} {run.stop.describe()}\n{'':10s} {run.seconds:.2f} s wall; Riccati: "
          f"{run.care.nk_solves} warm-started NK steps, {run.care.full_solves} full solves, "
          f"{run.care.fallbacks} fallbacks")
for f, b in combos:
    for case in ("SDRE0", "SDRE1", "SDRE+ISMC"):
        r = braking_run(case, BrakingConfig(friction_velocity=f, bias=b))
        print(f"{f:8s} {b:7s} {case:10s} {r.stop.kind:8s} t = {r.t_stop:.3f} s, "
              f"V_x(end) = {r.x_end[0]:.3f}, J = {r.J_cmd:.4g}")

# %% [markdown]
# ## Summary of the computed numbers

# %%
summary = {
    "J: SDRE0 / SDRE1 / SDRE+ISMC (the ledger's digits)": " / ".join(
        str(rows["C3.J"].value[c]) for c in runs),
    "SDRE+ISMC leaves its layer at": f"t = {t_exit:.3f} s, V_x = {v_exit:.3f} m/s",
    "exit speed against the hold": f"~ h^{study.exponent:.2f}",
    "seed's premise (P3) with the coupled D_s": str(seed_premises(sp.Rational(1, 2)).p3),
}
display(Markdown("| quantity | value |\n|---|---|\n"
                 + "\n".join(f"| {k} | {v} |" for k, v in summary.items())))

# %% [markdown]
# ## What a designer should take from this
#
# Built from the facts the ledger's checks compute (`analysis.braking.notes`): each
# claim's status is the ledger's, so the notes cannot recommend the ISMC without the
# actuation it needs.

# %%
from vehicle_workbench.analysis.braking.notes import braking_notes, render  # noqa: E402

display(Markdown(render(braking_notes(default_interpretation()))))
