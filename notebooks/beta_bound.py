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
# **Claims computed here** (ledger ids; the report links each to this notebook):
# `C4.gamma_ss`, `C4.lt_ratio`, `C4.beta_coeffs`, `C4.beta_bound`.
#
# The seed claims that, when the yaw rate tracks its reference, the side slip obeys the
# linear equation (4.26), which at $V \equiv 30$ m/s reads
# $\dot\beta = -0.90\,\beta - \gamma_d + 0.90\,\delta$, and that under the lane-change
# steering $\delta = 0.05 \sin(1.5708 (t-1))$ on $1 \le t \le 5$ it gives
# $\max_t |\beta| = 0.3678$ at about $t = 2.60$, with $\max_t l_t\gamma_d/V = 0.016$.
#
# This notebook derives (4.26) step by step from the lateral force balance, solves it in
# closed form, proves the solution by substitution, and certifies its maximum with
# interval arithmetic (arb).  Every function called here is the one the ledger
# (`workbench verify --only 'C4.*'`) runs.
#
# **Symbols.**  $m$ vehicle mass; $V$ speed; $\beta$ body side-slip angle (from the body
# axis to the velocity); $\gamma$ yaw rate; $\gamma_d$ its reference, the output of the
# filter (4.8) $\tau\dot\gamma_d = \gamma_{ss}\delta - \gamma_d$ with time constant $\tau$
# and steady-state gain $\gamma_{ss}$ (4.9); $\delta$ the front steering angle
# ($\delta_1 = \delta_2 = \delta$, $\delta_3 = \delta_4 = 0$; wheels 1-4 front-right,
# front-left, rear-right, rear-left); $\alpha_i$ the slip angle (4.7) and $f_{yi}$ the
# lateral force of wheel $i$; $C_f$, $C_r$ the cornering stiffness of one front and one
# rear tyre; $l_f$, $l_r$ the distances from the centre of gravity to the front and rear
# axle; $l_t$ half the track; $\delta_0$, $\Omega$ the amplitude and angular frequency of
# the lane-change steering; $a_\beta$, $a_\gamma$, $a_\delta$ the coefficients of (4.26);
# a dot is a time derivative.

# %%
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Markdown, Math, display

from vehicle_workbench.analysis.notation import equation, latex
from vehicle_workbench.analysis.yaw.figure_data import beta_bound_curves
from vehicle_workbench.analysis.yaw.sim_figures import caption_beta_bound, fig_beta_bound
from vehicle_workbench.proofs.yaw.beta_bound import (
    beta_bound,
    beta_coefficients,
    beta_equation_physical,
    gamma_ss_at,
    gamma_ss_expr,
    lt_ratio_max,
    side_slip_system,
    steering_response,
    time_speed_symbols,
)
from vehicle_workbench.proofs.yaw.parameters import SEED_VALUES, yaw_symbols
from vehicle_workbench.sim.yaw.side_slip import beta_closed_form, simulate_side_slip

S = yaw_symbols()
t, V = time_speed_symbols()

# %% [markdown]
# ## Parameters (seed §4.3)

# %%
rows = ["| symbol | value | unit | where |", "|---|---|---|---|"]
for name in ("m", "C_f", "C_r", "l_f", "l_r", "l_t", "tau", "delta_amp", "omega_steer"):
    value, unit, where = SEED_VALUES[name]
    rows.append(f"| ${latex(S[name])}$ | {value} | {unit} | {where} |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# ## The reference gain $\gamma_{ss}$ (4.9)

# %%
display(Math(equation(r"\gamma_{ss}", gamma_ss_expr())))
gss = gamma_ss_at(30)
display(Math(equation(r"\gamma_{ss}\big|_{V=30}", gss)))
assert gss == 12  # Cf = Cr, lf = lr: neutral steer, gamma_ss = V / (lf + lr)

# %% [markdown]
# ## Where (4.26) comes from, step by step
#
# **Step 1: lateral force balance.**  Perpendicular to the velocity, the mass times the
# centripetal acceleration $V(\dot\beta + \gamma)$ equals the lateral tyre forces, each
# turned by the angle $\delta_i - \beta$ between its wheel and the velocity.  The seed
# assumes the longitudinal forces of the two sides equal, so their net lateral part is
# dropped:

# %%
m, C_f, C_r, l_f, l_r = (S[k] for k in ("m", "C_f", "C_r", "l_f", "l_r"))
beta, gamma, delta, gamma_d = sp.symbols("beta gamma delta gamma_d", real=True)
beta_dot = sp.Symbol("beta_dot", real=True)
f_y = sp.symbols("f_y1:5", real=True)
steer = (delta, delta, 0, 0)
balance = sp.Eq(m * V * (beta_dot + gamma),
                sum(f * sp.cos(d - beta) for f, d in zip(f_y, steer, strict=True)))
display(Math(latex(balance)))

# %% [markdown]
# **Step 2: slip angles (4.7)** of the front ($i = 1, 2$) and rear ($i = 3, 4$) wheels:

# %%
alpha_front = delta - sp.atan((l_f * gamma + V * sp.sin(beta)) / (V * sp.cos(beta)))
alpha_rear = sp.atan((l_r * gamma - V * sp.sin(beta)) / (V * sp.cos(beta)))
display(Math(equation(r"\alpha_{1} = \alpha_{2}", alpha_front)))
display(Math(equation(r"\alpha_{3} = \alpha_{4}", alpha_rear)))

# %% [markdown]
# **Step 3: linear tyres** $f_{yi} = C_f\alpha_i$ (front), $C_r\alpha_i$ (rear), and the
# balance solved for $\dot\beta$:

# %%
tyres = {f_y[0]: C_f * alpha_front, f_y[1]: C_f * alpha_front,
         f_y[2]: C_r * alpha_rear, f_y[3]: C_r * alpha_rear}
beta_dot_full = sp.solve(balance.subs(tyres), beta_dot)[0]
display(Math(equation(r"\dot\beta", beta_dot_full)))

# %% [markdown]
# **Step 4: linearise** at straight running $\beta = \gamma = \delta = 0$ (the seed's
# $|\beta| \ll 1$ and small steering; $l_t\gamma_d/V \ll 1$ is already built into (4.7),
# which ignores the track): each coefficient is a partial derivative there.

# %%
at_zero = {beta: 0, gamma: 0, delta: 0}
a_beta, a_gamma, a_delta = (sp.simplify(sp.diff(beta_dot_full, v).subs(at_zero))
                            for v in (beta, gamma, delta))
for name, coeff in ((r"a_\beta", a_beta), (r"a_\gamma", a_gamma), (r"a_\delta", a_delta)):
    display(Math(equation(name, coeff)))

# %% [markdown]
# **Step 5: the yaw rate tracks its reference**, $\gamma \approx \gamma_d$, which gives
# (4.26) in general form:

# %%
display(Math(equation(r"\dot\beta", a_beta * beta + a_gamma * gamma_d + a_delta * delta)))
assert all(sp.simplify(mine - lib) == 0
           for mine, lib in zip((a_beta, a_gamma, a_delta), beta_equation_physical(),
                                strict=True))  # the library's derivation is the same

# %% [markdown]
# **Step 6: the seed's numbers** at $V = 30$ m/s, against the printed coefficients:

# %%
phys, printed = beta_coefficients("physical"), beta_coefficients("printed")


def four_digits(c):
    """An exact coefficient to 4 significant digits (integers stay integers)."""
    return c if c.is_integer else sp.N(c, 4)


for label, c in (("derived", phys), ("printed (4.26)", printed)):
    display(Math(r"\text{" + label + r"}:\quad " + equation(
        r"\dot\beta", four_digits(c.a_beta) * beta + four_digits(c.a_gamma) * gamma_d
        + four_digits(c.a_delta) * delta)))
delta_ratio = float(phys.a_delta / printed.a_delta)

# %% [markdown]
# The $\beta$ coefficient $-2(C_f + C_r)/(mV)$ rounds to the printed $-0.90$, and the
# $\gamma_d$ coefficient is exactly $-1$ because $l_rC_r = l_fC_f$.  The $\delta$
# coefficient $2C_f/(mV)$, however, is about **half** the printed one (ratio
# `delta_ratio` below): the seed appears to have reused the $\beta$ coefficient.  The
# ledger marks C4.beta_coeffs `differs` and carries both readings through the bound.

# %%
print(f"delta_ratio = a_delta(derived) / a_delta(printed) = {delta_ratio:.4f}")
assert abs(float(phys.a_delta) - 0.9 / 2) < 0.01

# %% [markdown]
# ## Closed form
#
# With $z = (\beta, \gamma_d)$, the filter (4.8) and (4.26) form the linear cascade
# $\dot z = Az + B\delta$:

# %%
A, B, _ = side_slip_system("printed")
display(Math(r"A = " + latex(A) + r",\qquad B = " + latex(B)
             + r"\qquad\text{(printed coefficients, } V = 30)"))

# %% [markdown]
# Its solution on $[1, 5]$ is a particular sinusoid plus $e^{A(t-1)}$ times the initial
# mismatch; for $t > 5$ a free decay.  All constants are exact rationals (shown here to
# 4 digits):

# %%
resp = steering_response("printed")
display(Math(r"\beta(t)\big|_{1\le t\le 5} = " + latex(sp.N(resp.beta_on, 4))))
display(Math(r"\beta(t)\big|_{t\ge 5} = " + latex(sp.N(resp.beta_tail, 4))))

# %% [markdown]
# **The proof by substitution.**  Put the closed form back into both differential
# equations (with $\delta = \delta_0\sin(\Omega(t-1))$), and check continuity at $t = 5$ and
# the start $z(1) = 0$:

# %%
p_delta = printed.a_delta
steering = sp.nsimplify(SEED_VALUES["delta_amp"][0]) * sp.sin(
    sp.nsimplify(SEED_VALUES["omega_steer"][0]) * (t - 1))
tau = sp.nsimplify(SEED_VALUES["tau"][0])
checks = {
    r"\dot\beta - (a_\beta\beta + a_\gamma\gamma_d + a_\delta\delta)":
        sp.diff(resp.beta_on, t) - (printed.a_beta * resp.beta_on
                                    + printed.a_gamma * resp.gamma_d_on + p_delta * steering),
    r"\dot\gamma_d - (\gamma_{ss}\delta - \gamma_d)/\tau":
        sp.diff(resp.gamma_d_on, t) - (gss * steering - resp.gamma_d_on) / tau,
    r"\beta(5^+) - \beta(5^-)": resp.beta_tail.subs(t, 5) - resp.beta_on.subs(t, 5),
    r"|\beta(1)| + |\gamma_d(1)|": sp.Abs(resp.beta_on.subs(t, 1))
        + sp.Abs(resp.gamma_d_on.subs(t, 1)),
}
for lhs, residual in checks.items():
    residual = sp.simplify(residual)
    display(Math(equation(lhs, residual)))
    assert residual == 0

# %% [markdown]
# ## The certified maximum
#
# Branch and bound on $[1, 5]$ with arb balls (natural extension intersected with the
# mean-value form); for $t \ge 5$, $|\beta| \le |c_1| + |c_2|$ bounds the free decay
# $c_1e^{a_\beta(t-5)} + c_2e^{-(t-5)/\tau}$.

# %%
bounds = {which: beta_bound(which) for which in ("printed", "physical")}
rows = ["| coefficients | $\\max_t\\lvert\\beta\\rvert$ (enclosure) | at $t$ [s] | "
        "tail bound $t \\ge 5$ |", "|---|---|---|---|"]
for which, b in bounds.items():
    rows.append(f"| {which} | [{b.enclosure[0]:.12f}, {b.enclosure[1]:.12f}] | "
                f"[{b.t_peak[0]:.5f}, {b.t_peak[1]:.5f}] | {b.tail_bound:.4f} |")
display(Markdown("\n".join(rows)))
lo, hi = lt_ratio_max()
print(f"max lt*gamma_d/V in [{lo:.10f}, {hi:.10f}]  (seed: 0.016)")
increase = bounds["physical"].value / bounds["printed"].value - 1

# %% [markdown]
# With the printed coefficients the seed's 0.3678 is reproduced, at a time the seed
# rounds to "around 2.60".  With the derived $\delta$ coefficient the bound is larger by
# `increase` (printed below): a designer relying on 0.3678 under-estimates the peak.

# %%
print(f"increase of the bound under the derived coefficients: {increase:.1%}")

# %% [markdown]
# ## Cross-check: numeric integration
#
# The cascade integrated by Radau against the closed form, on the Radau run's 1 ms grid:

# %%
for which in ("printed", "physical"):
    run = simulate_side_slip(which)
    closed = beta_closed_form(which)(run.t)
    print(f"{which}: max |closed form - Radau| = {np.abs(closed - run.beta).max():.2e}")
    assert np.abs(closed - run.beta).max() < 1e-8

# %% [markdown]
# So the figure draws the proved closed form (`analysis.yaw.figure_data.beta_bound_curves`),
# the same data, figure and caption as the report's C4.beta_bound: the two side-slip
# histories with their certified peaks.

# %%
side_slip = beta_bound_curves()
assert side_slip.bounds == {w: b.value for w, b in bounds.items()}
fig_beta_bound(*side_slip)
plt.show()
display(Markdown(caption_beta_bound(*side_slip)))

# %% [markdown]
# ## Appendix: solver counters

# %%
for which, b in bounds.items():
    print(f"{which}: {b.boxes} arb ball evaluations in the branch and bound")

# %% [markdown]
# ## Summary of the computed numbers

# %%
summary = {
    "derived $a_\\delta$ / printed $a_\\delta$": f"{delta_ratio:.3f}",
    "$\\max\\lvert\\beta\\rvert$, printed coefficients": f"{bounds['printed'].value:.4f} rad",
    "$\\max\\lvert\\beta\\rvert$, derived coefficients": f"{bounds['physical'].value:.4f} rad",
    "increase over the seed's bound": f"{increase:.1%}",
    "$\\max l_t\\gamma_d/V$": f"{hi:.4f} (seed 0.016)",
}
display(Markdown("| quantity | value |\n|---|---|\n"
                 + "\n".join(f"| {k} | {v} |" for k, v in summary.items())))

# %% [markdown]
# ## What a designer should take from this
#
# Built from the facts the ledger's checks compute (`analysis.yaw.beta_notes`), so the
# notes cannot recommend a bound the ledger finds wanting.

# %%
from vehicle_workbench.analysis.yaw.beta_notes import beta_notes, render  # noqa: E402
from vehicle_workbench.proofs.options import default_interpretation  # noqa: E402

display(Markdown(render(beta_notes(default_interpretation()))))
