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
# # Chapter 4 by machine: relative degree, the reliable SMC law and the fault observer
#
# The seed sketches three derivations for its reliable yaw-moment controller: that
# $y = \gamma$ has relative degree 2, $\ddot\gamma = \phi(x) + G(x)u + d$ (4.10); that the
# law (4.24) gives the reaching inequality $\sigma\dot\sigma \le -\eta|\sigma|$ (4.25)
# under Assumption 4.1; and that the observer (4.27)-(4.28) diagnoses a fault with an
# error decaying at rate $a_i$.  This notebook derives each with sympy, states where it
# holds and where it does not, and replays every counterexample.  The functions called
# are those behind `workbench verify --only 'C4.*'`.

# %%
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Math, display

from vehicle_workbench.analysis.checks import c4_proofs
from vehicle_workbench.analysis.ledger._registry import CheckContext
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.proofs.yaw.fdd_observer import alarm_delay, residual_derivation
from vehicle_workbench.proofs.yaw.magic_formula import (
    cornering_stiffness,
    peak_slip,
    slope_identity,
)
from vehicle_workbench.proofs.yaw.model import slip_switch_smoothness, wheel_speed, yaw_model
from vehicle_workbench.proofs.yaw.reldeg import gain_zero_set, relative_degree
from vehicle_workbench.proofs.yaw.rsmc_law import (
    all_splits,
    law_symbols,
    layer_margin,
    pinv_proof,
    rsmc_law,
    sliding_proof,
)
from vehicle_workbench.sim.yaw.functions import yaw_functions
from vehicle_workbench.sim.yaw.rsmc_control import build_case, evaluate_case

# %% [markdown]
# ## The model and its two open choices
#
# The body equations (4.1) are missing from the seed; the spec's two-track model is used,
# with the tyre forces kept as *abstract* functions $f_x(\lambda_i)$, $f_y(\alpha_i)$ while
# differentiating.  The yaw moment follows the physical form or (4.3) as printed:

# %%
phys, printed = yaw_model("percent_degree", "physical"), yaw_model("percent_degree", "printed")
display(Math(r"M_{z1}^{\rm physical} = " + sp.latex(phys.yaw_moment[0])))
display(Math(r"M_{z1}^{\rm printed} = " + sp.latex(printed.yaw_moment[0])))

# %% [markdown]
# The slip ratio (4.6) switches branch at $V = R_w\omega$ (the max).  Its branches differ
# by a square, so $\lambda$ is $C^1$ across the switch but not $C^2$: $\ddot\gamma$,
# which needs only first derivatives of $\lambda$, is continuous there; $\phi$ and $G$
# are not differentiable there.

# %%
for key, jump in slip_switch_smoothness().items():
    print(f"{key:18s} {jump}")

# %% [markdown]
# ## The Magic Formula data against $C_f = C_r = 8741$ N/rad
#
# $\mathrm{MF}'(x) = \varpi_3/[(1+B^2x^2)(1+\varpi_1^2)]$ (4.11)-(4.13), so the cornering
# stiffness is $\mathrm{MF}'(0) = BCD$ in the units of the argument.

# %%
print("d MF/dx - closed form (4.13) =", slope_identity())
for units in ("percent_degree", "ratio_radian"):
    c = float(cornering_stiffness(units))
    print(f"{units:15s}: dfy/dalpha(0) = {c:10.1f} N/rad per wheel = {c / 8741:.4f} x 8741")

# %% [markdown]
# Neither reading reproduces 8741 N/rad: the seed's linear-tyre stiffness (used in (4.9)
# and (4.26)) is not the slope of its own Magic Formula.
#
# ## Relative degree 2, and where it is lost

# %%
rd = relative_degree("percent_degree", "physical")
for key, residual in rd.residuals.items():
    print(f"{key:15s} {residual}")
display(Math(r"g_1 = " + sp.latex(rd.G_closed[0])))

# %% [markdown]
# $\dot\gamma$ has no $u$; $\ddot\gamma$ is affine in $u$ with
# $g_i = -\frac{1}{J_vJ_w}\frac{\partial M_{zi}}{\partial f_{xi}} f_x'(\lambda_i)\frac{\partial\lambda_i}{\partial\omega_i}$.
# The lever and $\partial\lambda/\partial\omega$ never vanish in the envelope, so
# $g_i = 0$ exactly where wheel $i$ is at the peak slip $|\lambda_i| = \lambda^*$ of the
# longitudinal Magic Formula.  Under the Pacejka-89 reading $\lambda^* \approx 0.12$, inside
# the envelope: $G(x) = 0$ when all four wheels sit there, and the relative degree is not
# defined (C4.reldeg: `gap`).

# %%
zeros = gain_zero_set("percent_degree", "physical")
print("peak slip lambda* in", zeros.peak.enclosure, "| sign change proved:", zeros.zero_proved)
print("ratio_radian: lambda* =", peak_slip("ratio_radian").value, "(outside any physical slip)")
fns = yaw_functions("percent_degree", "physical")
slips = np.linspace(-0.3, 0.3, 601)
g = np.array([fns.G([30.0, 0.0, 0.0] + [float(wheel_speed(30.0, s))] * 4, 0.0)
              for s in slips])
fig, ax = plt.subplots(figsize=(7, 3.2))
ax.plot(slips, g, label=[f"g_{i}" for i in range(1, 5)])
for sign in (1, -1):
    ax.axvline(sign * zeros.peak.value, color="k", ls=":", lw=0.8)
ax.axhline(0, color="k", lw=0.5)
ax.set_xlabel("slip ratio of every wheel (V = 30)")
ax.set_ylabel("g_i")
ax.legend()
plt.show()

# %% [markdown]
# ## The law (4.24): pseudo-inverse and closed loop
#
# For every healthy set $H$ with $k \ge 1$, $G_HG_H^+ = 1$ and the four Penrose conditions
# hold wherever $G_H \ne 0$; substituting the law into (4.23) leaves
# $\dot\sigma = \Delta - (\rho+\eta)\,\mathrm{sat}(\sigma/\varepsilon)$ with
# $\Delta = G_F\Delta u_F + d$.

# %%
ok = all(pinv_proof(h)["identity"] == 0 and rsmc_law(h).closed_loop == 0 for h in all_splits())
print(len(all_splits()), "splits, pinv identity and closed loop proved:", ok)
display(Math(r"u_H\big|_{H=\{1,2,3\}} = " + sp.latex(rsmc_law((1, 2, 3)).u_H[0]) + r"\ (\text{wheel 1})"))

# %% [markdown]
# ## The sliding inequality (4.25)
#
# Outside the boundary layer the margin $-\eta|\sigma| - \sigma\dot\sigma$ factorises into
# nonnegative terms; inside, only the weaker bound holds and (4.25) itself fails.

# %%
proof = sliding_proof()
print("outside residuals", proof.outside, "| margin", proof.outside_margin,
      "| sgn law residuals", proof.sign_law)
print("inside: sigma_dot =", proof.inside_sigma_dot, "| bound residuals", proof.inside_bound)
ls = law_symbols()
print("ultimate bound rho eps/(rho + eta) =", proof.ultimate_bound.subs(
    {ls["rho"]: 7, ls["epsilon"]: sp.Rational(1, 10), ls["eta"]: 1}))
print("in-layer margin at sigma = eps/2, Delta = rho:", layer_margin(0.5, 1.0, 7.0, 1.0, 0.1))

# %% [markdown]
# The same statement on the generated functions: one concrete state and split, the
# uncertainty inside Assumption 4.1 ($\Delta = 0.9\rho$), σ outside and inside the layer
# ($\varepsilon = 0.1$).

# %%
common = dict(V=30.0, beta=0.01, gamma=0.3, slips=[0.02, -0.01, 0.05, 0.0], delta=0.03,
              delta_dot=0.02, healthy=(1, 2, 3), u_hat=[0, 0, 0, 120.0], theta=0.9, d=0.8,
              spread=[0, 0, 0, 10.0], gamma_dd_d=2.0, e=0.1, rho=7.0)
for sigma in (0.5, 0.1, 0.05, 0.01):
    ev = evaluate_case(build_case(fns, sigma=sigma, **common), fns)
    print(f"sigma = {sigma:5.2f}: Delta = {ev.Delta:.3f}, margin = {ev.margin:+.4f}")

# %% [markdown]
# ## The fault observer (4.27)-(4.28)

# %%
obs = residual_derivation()
display(Math(sp.latex(obs.ode)))
display(Math(sp.latex(obs.error_ode)))
print("constant fault: e_u =", obs.step_error)
print("Delta_T = T0 sin(Omega t): |e_u| -> ", obs.sinusoid_amplitude)
print("alarm delay for a 100 N m mismatch:", float(alarm_delay(100)), "s")

# %% [markdown]
# The diagnosis error decays exactly at rate $a$ for a constant fault (the seed's
# outages), but a time-varying fault, which the seed explicitly allows, leaves an error of
# amplitude $T_0\Omega/\sqrt{a^2 + \Omega^2}$: C4.fdd is a `gap`.
#
# ## The ledger rows

# %%
ctx = CheckContext(default_interpretation())
for name in ("reldeg", "pinv", "sliding", "fdd", "tyre_consistency"):
    found = getattr(c4_proofs, name)(ctx)
    print(f"{name:17s} {found.status:11s} {found.value}")
