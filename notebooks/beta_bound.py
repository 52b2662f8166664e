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
# # The side-slip bound of §4.3.1, re-derived
#
# The seed claims that, when the yaw rate tracks its reference, the side slip obeys the
# linear equation (4.26), which at $V \equiv 30$ m/s reads
# $\dot\beta = -0.90\,\beta - \gamma_d + 0.90\,\delta$, and that under the lane-change
# steering $\delta = 0.05 \sin(1.5708 (t-1))$ on $1 \le t \le 5$ it gives
# $\max_t |\beta| = 0.3678$ at about $t = 2.60$, with $\max_t l_t\gamma_d/V = 0.016$.
#
# This notebook derives each number from the parameters of §4.3, proves the closed-form
# solution by substitution, and certifies its maximum with interval arithmetic (arb).
# Every function called here is the one the ledger (`workbench verify --only 'C4.*'`) runs.

# %%
import numpy as np
import sympy as sp
from IPython.display import Math, display

from vehicle_workbench.proofs.yaw.beta_bound import (
    beta_bound,
    beta_coefficients,
    beta_equation_physical,
    gamma_ss_at,
    gamma_ss_expr,
    lt_ratio_max,
    steering_response,
)
from vehicle_workbench.proofs.yaw.parameters import SEED_VALUES
from vehicle_workbench.sim.yaw.side_slip import beta_closed_form, simulate_side_slip

# %% [markdown]
# ## Parameters (seed §4.3)

# %%
for name in ("m", "C_f", "C_r", "l_f", "l_r", "l_t", "tau", "delta_amp", "omega_steer"):
    value, unit, where = SEED_VALUES[name]
    print(f"{name:12s} = {value:>8s} {unit:6s} ({where})")

# %% [markdown]
# ## The reference gain $\gamma_{ss}$ (4.9)

# %%
display(Math(r"\gamma_{ss} = " + sp.latex(gamma_ss_expr())))
gss = gamma_ss_at(30)
display(Math(r"\gamma_{ss}\big|_{V=30} = " + sp.latex(gss)))
assert gss == 12  # Cf = Cr, lf = lr: neutral steer, gamma_ss = V / (lf + lr)

# %% [markdown]
# ## Where (4.26) comes from
#
# Lateral force balance of the two-track model, $mV(\dot\beta + \gamma) =
# \sum_i f_{yi}\cos(\delta_i - \beta)$ (no net longitudinal force, as the seed
# assumes), linear tyres $f_{yi} = C\alpha_i$ on the slip angles (4.7), linearised at
# $\beta = \gamma = \delta = 0$:

# %%
a_b, a_g, a_d = beta_equation_physical()
display(Math(r"\dot\beta = " + sp.latex(a_b) + r"\,\beta + \left(" + sp.latex(a_g)
             + r"\right)\gamma_d + " + sp.latex(a_d) + r"\,\delta"))
phys, printed = beta_coefficients("physical"), beta_coefficients("printed")
print("physical at V = 30:", phys.a_beta, "=", float(phys.a_beta), "|",
      phys.a_gamma, "|", phys.a_delta, "=", float(phys.a_delta))
print("printed           :", printed.a_beta, "|", printed.a_gamma, "|", printed.a_delta)

# %% [markdown]
# The $\beta$ coefficient $-2(C_f + C_r)/(mV) = -0.8965$ rounds to the printed
# $-0.90$, and the $\gamma_d$ coefficient is exactly $-1$ because $l_rC_r = l_fC_f$.
# The $\delta$ coefficient, however, is $2C_f/(mV) = 0.448$, **half** the printed 0.90:
# the seed appears to have reused the $\beta$ coefficient.  The ledger marks
# C4.beta_coeffs `differs` and carries both readings through the bound.

# %%
assert abs(float(phys.a_delta) - 0.9 / 2) < 0.01

# %% [markdown]
# ## Closed form
#
# With $z = (\beta, \gamma_d)$ and the filter (4.8), $\tau\dot\gamma_d = \gamma_{ss}\delta
# - \gamma_d$, the cascade is linear; its solution on $[1, 5]$ is a particular sinusoid
# plus $e^{A(t-1)}$ times the initial mismatch, and for $t > 5$ a free decay.  All
# constants are exact rationals.  Substituting back gives residuals that simplify to 0,
# which is the proof:

# %%
resp = steering_response("printed")
print("residuals (ODE for beta, ODE for gamma_d, jump at t = 5, |z(1)|):", resp.residuals)
assert resp.residuals == (0, 0, 0, 0)
display(Math(r"\beta(t)\big|_{1\le t\le 5} = " + sp.latex(sp.N(resp.beta_on, 6))))

# %% [markdown]
# ## The certified maximum
#
# Branch and bound on $[1, 5]$ with arb balls (natural extension intersected with the
# mean-value form); for $t \ge 5$, $|\beta| \le |c_1| + |c_2|$ bounds the free decay.

# %%
for which in ("printed", "physical"):
    b = beta_bound(which)
    print(f"{which:9s}: max|beta| in [{b.enclosure[0]:.12f}, {b.enclosure[1]:.12f}] "
          f"at t in [{b.t_peak[0]:.5f}, {b.t_peak[1]:.5f}]; tail <= {b.tail_bound:.4f}; "
          f"{b.boxes} ball evaluations")
lo, hi = lt_ratio_max()
print(f"max lt*gamma_d/V in [{lo:.10f}, {hi:.10f}]  (seed: 0.016)")

# %% [markdown]
# With the printed coefficients the seed's 0.3678 is reproduced (0.367821, at
# $t = 2.594$, "around 2.60").  With the physical $\delta$ coefficient the bound is
# 0.3835, about 4% larger: a designer relying on 0.3678 under-estimates the peak.
#
# ## Cross-check: numeric integration

# %%
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(7, 3.4))
for which, style in (("printed", "-"), ("physical", "--")):
    run = simulate_side_slip(which)
    closed = beta_closed_form(which)(run.t)
    print(f"{which}: max |closed form - Radau| = {np.abs(closed - run.beta).max():.2e}")
    assert np.abs(closed - run.beta).max() < 1e-8
    ax.plot(run.t, run.beta, style, label=f"{which} coefficients")
ax.axhline(-0.3678, color="k", lw=0.7, ls=":", label="0.3678 (seed)")
ax.set_xlabel("t [s]"); ax.set_ylabel(r"$\beta$ [rad]"); ax.legend()
plt.show()
