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
# **Claims computed here** (ledger ids; the report links each to this notebook):
# `C4.reldeg`, `C4.pinv`, `C4.sliding`, `C4.fdd`, `C4.tyre_consistency`.
#
# The seed sketches three derivations for its reliable yaw-moment controller: that
# $y = \gamma$ has relative degree 2, $\ddot\gamma = \phi(x) + G(x)u + d$ (4.10); that the
# law (4.24) gives the reaching inequality $\sigma\dot\sigma \le -\eta|\sigma|$ (4.25)
# under Assumption 4.1; and that the observer (4.27)-(4.28) diagnoses a fault with an
# error decaying at rate $a_i$.  This notebook does each derivation step by step with
# sympy, states where it holds and where it does not, and replays every counterexample.
# The functions called are those behind `workbench verify --only 'C4.*'`.
#
# **Symbols.**  State $x = [V, \beta, \gamma, \omega_1, \dots, \omega_4]$: speed, body
# side slip, yaw rate, wheel angular speeds; input $u = [T_1, \dots, T_4]$, the wheel
# torques ($T_i > 0$ brakes); wheels 1-4 are front-right, front-left, rear-right,
# rear-left.  $\delta$, $\dot\delta$ the front steering angle and its rate (known
# signals).  $m$, $J_v$, $J_w$, $R_w$: vehicle mass, yaw inertia, wheel inertia, wheel
# radius; $l_f$, $l_r$ the distances from the centre of gravity to the axles, $l_t$ half
# the track; $l_{xi}$, $l_{yi}$ the lateral and longitudinal offsets of wheel $i$.
# $\lambda_i$ the slip ratio (4.6), $\alpha_i$ the slip angle (4.7) ($\alpha_f$ of the
# front wheels, $\alpha_r$ of the rear ones); $f_{xi} = f_x(\lambda_i)$ and
# $f_{yi} = f_y(\alpha_i)$ the tyre forces, $f_x'$, $f_y'$ their slopes; $M_{zi}$ the yaw
# moment of wheel $i$ (4.3).  $F_\gamma = \dot\gamma$ the yaw acceleration as a function
# of the state.  In (4.10): $\phi$ the drift, $G = [g_1, \dots, g_4]$ the input gains,
# $d$ the uncertainty.  In (4.19)-(4.25): $H$, $F$ the healthy and faulty actuator sets,
# $u_H$, $u_F$ their torques, $G_H$, $G_F$ their gains, $G_H^+$ the pseudo-inverse,
# $\hat u_F$ the diagnosed faulty torque and $\Delta u_F$ its error; $\gamma_d$ the
# reference yaw rate, $e = \gamma - \gamma_d$, $\sigma = \dot e + k_2e$ the sliding
# variable, $\rho$ the bound of Assumption 4.1 on $\Delta = G_F\Delta u_F + d$, $\eta$
# the reaching gain, $\varepsilon$ the boundary-layer width, $\mathrm{sat}$ the
# saturation.  The Magic Formula has stiffness, shape, peak and curvature factors $B, C,
# D, E$ and auxiliary functions $\varpi_1, \varpi_2, \varpi_3$ (4.11)-(4.13);
# $\lambda^*$ is its peak slip.  The observer (4.27) has states $\zeta_i$, gains
# $a_i = a$, residuals $r_i$ (4.28); $T_{cmd}$, $T_{act}$ are the commanded and the
# actually delivered torque, $\Delta T$ their difference, $e_u$ the diagnosis error.

# %%
import matplotlib.pyplot as plt
import sympy as sp
from IPython.display import Markdown, Math, display

from vehicle_workbench.analysis.checks import c4_proofs
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.analysis.notation import equation, latex
from vehicle_workbench.analysis.yaw.figure_data import gain_zero_set_curves, sliding_margin_curves
from vehicle_workbench.analysis.yaw.sim_figures import (
    caption_gain_zero_set,
    caption_sliding_margin,
    fig_4_1_vehicle,
    fig_gain_zero_set,
    fig_sliding_margin,
)
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.proofs.yaw.fdd_observer import alarm_delay, residual_derivation
from vehicle_workbench.proofs.yaw.magic_formula import (
    cornering_stiffness,
    peak_slip,
    slope_identity,
)
from vehicle_workbench.proofs.yaw.model import (
    slip_ratio,
    slip_switch_smoothness,
    yaw_model,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_symbols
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
from vehicle_workbench.sim.yaw.rsmc_control import build_case, evaluate_case, seed_gains

S = yaw_symbols()
J_v, J_w, R_w = S["J_v"], S["J_w"], S["R_w"]

# %% [markdown]
# ## The vehicle
#
# Wheel numbering and sign conventions of (4.1)-(4.7), drawn to the seed's dimensions:

# %%
fig_4_1_vehicle()
plt.show()

# %% [markdown]
# ## The model and its two open choices
#
# The body equations (4.1) are missing from the seed; the workbench completes them with
# the standard two-track model, keeping the tyre forces as *abstract* functions
# $f_x(\lambda_i)$, $f_y(\alpha_i)$ while differentiating.  The yaw moment of wheel 1
# follows the physical form or (4.3) as printed:

# %%
phys, printed = yaw_model("percent_degree", "physical"), yaw_model("percent_degree", "printed")
lam = sp.symbols("lambda_1:5", real=True)
alpha_f, alpha_r = sp.symbols("alpha_f alpha_r", real=True)


def readable(model, expr):
    """Write lambda_i and alpha_f, alpha_r for the slip expressions (4.6), (4.7)."""
    names = {model.slip[i]: lam[i] for i in range(4)}
    names |= {model.slip_angle[0]: alpha_f, model.slip_angle[2]: alpha_r}
    return expr.xreplace(names)


display(Math(r"M_{z1}^{\rm physical} = " + latex(readable(phys, phys.yaw_moment[0]))))
display(Math(r"M_{z1}^{\rm printed} = " + latex(readable(printed, printed.yaw_moment[0]))))
display(Math(equation(r"\lambda_1", phys.slip[0])))
display(Math(equation(r"\alpha_f", phys.slip_angle[0])))

# %% [markdown]
# The slip ratio (4.6) switches branch at $V = R_w\omega$ (the max).  Its branches differ
# by a square, so $\lambda$ is $C^1$ across the switch but not $C^2$: $\ddot\gamma$,
# which needs only first derivatives of $\lambda$, is continuous there; $\phi$ and $G$
# are not differentiable there.  Jumps (driving minus braking branch) on the switch:

# %%
jumps = slip_switch_smoothness()
names = {"lambda": r"\lambda", "d/dV": r"\partial_V\lambda", "d/domega": r"\partial_\omega\lambda",
         "d2/domega2": r"\partial^2_\omega\lambda",
         "d2/dVdomega": r"\partial_V\partial_\omega\lambda",
         "d2/dV2": r"\partial^2_V\lambda", "branch_difference": r"\text{driving} - \text{braking}"}
display(Math(r",\quad ".join(r"[" + names[k] + r"] = " + latex(v) for k, v in jumps.items())))

# %% [markdown]
# ## The Magic Formula data against $C_f = C_r = 8741$ N/rad
#
# $\mathrm{MF}'(x) = \varpi_3/[(1+B^2x^2)(1+\varpi_1^2)]$ (4.11)-(4.13), so the cornering
# stiffness is $\mathrm{MF}'(0) = BCD$ in the units of the argument.  sympy checks the
# slope formula:

# %%
display(Math(r"\frac{d\,\mathrm{MF}}{dx} - \frac{\varpi_3}{(1+B^2x^2)(1+\varpi_1^2)} = "
             + latex(slope_identity())))
stiffness = {units: float(cornering_stiffness(units)) for units in ("percent_degree",
                                                                      "ratio_radian")}
display(Markdown("| tyre units | $df_y/d\\alpha(0)$ per wheel [N/rad] | ratio to 8741 |\n"
                 "|---|---|---|\n" + "\n".join(f"| {u} | {c:.1f} | {c / 8741:.4f} |"
                                                for u, c in stiffness.items())))

# %% [markdown]
# Neither reading reproduces 8741 N/rad: the seed's linear-tyre stiffness (used in (4.9)
# and (4.26)) is not the slope of its own Magic Formula.
#
# ## $\ddot\gamma = \phi + Gu + d$ (4.10), step by step
#
# **Step 1: $\dot\gamma$ has no input.**  $\dot\gamma = F_\gamma(x, \delta) =
# \frac{1}{J_v}\sum_i M_{zi}$; the torques act only on the wheel speeds, so:

# %%
model = phys
x, u = model.x, model.u
V, beta, gamma = x[:3]
omega = x[3:]
delta, delta_dot = model.delta, model.delta_dot
F_gamma = model.rhs[2]
display(Math(r"\frac{\partial\dot\gamma}{\partial T_i} = "
             + latex(sp.Matrix([[sp.diff(F_gamma, T) for T in u]]))))

# %% [markdown]
# **Step 2: differentiate along the motion** (chain rule), keeping $\dot V$, $\dot\beta$,
# $\dot\gamma$ and $\dot\delta$ as symbols and substituting only the wheel equation (4.2)
# $\dot\omega_i = (R_wf_{xi} - T_i)/J_w$, where the torque enters.  Per wheel,
#
# $$J_v\ddot\gamma = \sum_i \frac{\partial M_{zi}}{\partial f_{xi}}f_x'(\lambda_i)\dot\lambda_i
#   + \frac{\partial M_{zi}}{\partial f_{yi}}f_y'(\alpha_i)\dot\alpha_i
#   + \frac{\partial M_{zi}}{\partial\delta_i}\dot\delta_i,\qquad
#   \dot\lambda_i = \frac{\partial\lambda_i}{\partial V}\dot V
#   + \frac{\partial\lambda_i}{\partial\omega_i}\dot\omega_i .$$
#
# Built with sympy, wheel 1's term on the braking branch ($V \ge R_w\omega_1$) reads:

# %%
V_dot, beta_dot, gamma_dot = sp.symbols("V_dot beta_dot gamma_dot", real=True)
forces = model.forces


def slip_angle_rate(a):
    """d alpha / dt along the motion, alpha = alpha(V, beta, gamma, delta)."""
    return (sp.diff(a, V) * V_dot + sp.diff(a, beta) * beta_dot
            + sp.diff(a, gamma) * gamma_dot + sp.diff(a, delta) * delta_dot)


def wheel_term(i, slip, alpha_dot=None):
    """(1/J_v) d M_zi / dt along the motion, for slip expression ``slip`` of wheel i
    (``alpha_dot``: a symbol standing for the slip-angle rate, or None to expand it)."""
    Fx, Fy = sp.Dummy("F_x"), sp.Dummy("F_y")
    Mz = model.yaw_moment[i].xreplace({model.fx[i]: Fx, model.fy[i]: Fy})
    back = {Fx: forces.fx(slip), Fy: model.fy[i]}
    a = model.slip_angle[i]
    lam_dot = (sp.diff(slip, V) * V_dot
               + sp.diff(slip, omega[i]) * (R_w * forces.fx(slip) - u[i]) / J_w)
    rate = slip_angle_rate(a) if alpha_dot is None else alpha_dot
    return (sp.diff(Mz, Fx).xreplace(back) * forces.dfx(slip) * lam_dot
            + sp.diff(Mz, Fy).xreplace(back) * forces.dfy(a) * rate
            + sp.diff(Mz, delta).xreplace(back) * delta_dot) / J_v


alpha_f_dot = sp.Symbol("alpha_f_dot", real=True)
braking_slip = slip_ratio(V, omega[0], R_w)[0]
term1 = wheel_term(0, braking_slip, alpha_f_dot)
shown = sp.collect(sp.expand(term1.xreplace({braking_slip: lam[0]})).xreplace(
    {model.slip_angle[0]: alpha_f}), [u[0], V_dot, alpha_f_dot, delta_dot])
display(Math(r"\frac{1}{J_v}\frac{dM_{z1}}{dt} = " + latex(shown)))
display(Math(equation(r"\dot\alpha_f", sp.collect(sp.simplify(
    slip_angle_rate(model.slip_angle[0])), [V_dot, beta_dot, gamma_dot, delta_dot]))))

# %% [markdown]
# **Step 3: $G$ is the coefficient of $T_i$.**  $T_i$ appears once, through
# $\dot\omega_i$, so $\ddot\gamma$ is affine in $u$ and
# $g_i = -\frac{1}{J_vJ_w}\frac{\partial M_{zi}}{\partial f_{xi}}\,f_x'(\lambda_i)\,
# \frac{\partial\lambda_i}{\partial\omega_i}$.  The three factors, per wheel (slip
# sensitivity on both branches of (4.6)):

# %%
rows = ["| wheel | $\\partial M_{zi}/\\partial f_{xi}$ | $\\partial\\lambda_i/\\partial\\omega_i$ "
        "braking | driving | $g_i$ (braking) |", "|---|---|---|---|---|"]
g_braking = []
for i in range(4):
    X = sp.Dummy("f_x")
    lever = sp.diff(model.yaw_moment[i].xreplace({model.fx[i]: X}), X)
    brake, drive, _ = slip_ratio(V, omega[i], R_w)
    g_i = sp.diff(wheel_term(i, brake), u[i])
    assert sp.simplify(g_i + lever * forces.dfx(brake) * sp.diff(brake, omega[i])
                       / (J_v * J_w)) == 0
    g_braking.append(g_i)
    rows.append(f"| {i + 1} | ${latex(lever)}$ | ${latex(sp.simplify(sp.diff(brake, omega[i])))}$"
                f" | ${latex(sp.simplify(sp.diff(drive, omega[i])))}$ | "
                f"${latex(sp.simplify(g_i.xreplace({brake: lam[i]})))}$ |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# **Step 4: $\phi$ is the rest**, $\phi = \ddot\gamma|_{u = 0}$, once $\dot V$,
# $\dot\beta$, $\dot\gamma$ are replaced by the model's right-hand sides.  The
# step-by-step chain rule (on the full piecewise slip) agrees with the library's
# derivation term by term:

# %%
rd = relative_degree("percent_degree", "physical")
chain = sum(wheel_term(i, model.slip[i]) for i in range(4))
motion = {V_dot: model.rhs[0], beta_dot: model.rhs[1], gamma_dot: model.rhs[2]}
gamma_ddot = chain.xreplace(motion)
checks = {r"\ddot\gamma_{\rm steps} - \ddot\gamma_{\rm library}":
          sp.expand(gamma_ddot - rd.gamma_ddot),
          r"\phi_{\rm steps} - \phi_{\rm library}": sp.expand(gamma_ddot.subs({T: 0 for T in u})
                                                           - rd.phi)}
checks |= {rf"g_{{{i + 1}}}^{{\rm steps}} - g_{{{i + 1}}}^{{\rm library}}":
           sp.expand(sp.diff(gamma_ddot, u[i]) - rd.G[i]) for i in range(4)}
checks[r"\partial^2\ddot\gamma/\partial T_i\partial T_j"] = sp.Matrix(
    4, 4, lambda a, b: sp.diff(gamma_ddot, u[a], u[b]))
for lhs, value in checks.items():
    display(Math(equation(lhs, value)))
assert rd.proved and all(sp.Matrix([v]).is_zero_matrix for v in checks.values())

# %% [markdown]
# So $\dot\gamma$ has no $u$ and $\ddot\gamma$ is affine in $u$ with the gains above:
# the relative degree is 2 wherever $G(x) \ne 0$.
#
# ## Where $G$ vanishes
#
# The lever $\partial M_{zi}/\partial f_{xi}$ and $\partial\lambda/\partial\omega$ never
# vanish in the envelope, so $g_i = 0$ exactly where wheel $i$ is at the peak slip
# $|\lambda_i| = \lambda^*$ of the longitudinal Magic Formula.  Under the Pacejka-89
# reading ($\lambda$ in percent) $\lambda^*$ lies inside the envelope: $G(x) = 0$ when all
# four wheels sit there, and the relative degree is not defined (C4.reldeg: `gap`).

# %%
zeros = gain_zero_set("percent_degree", "physical")
lam_peak = float(zeros.peak.value)
print(f"peak slip lambda* in [{zeros.peak.enclosure[0]:.10f}, {zeros.peak.enclosure[1]:.10f}]"
      f"; sign change of every g_i proved: {zeros.zero_proved}")
print(f"ratio_radian reading: lambda* = {float(peak_slip('ratio_radian').value):.4g} "
      "(outside any physical slip)")
gains_curves = gain_zero_set_curves("percent_degree", "physical")
assert gains_curves.peak == lam_peak  # the figure's peak slip is the proof's
fig_gain_zero_set(*gains_curves, "percent_degree")
plt.show()
display(Markdown(caption_gain_zero_set(*gains_curves, "percent_degree")))

# %% [markdown]
# With every wheel at the same slip and $\delta = 0$ the levers are $\mp l_t$, so
# $g_1 = g_3$ and $g_2 = g_4 = -g_1$ (the figure marks the coinciding curves; the report
# draws the same figure for C4.reldeg, with the same caption).
#
# ## The law (4.24) and the reaching inequality (4.25), step by step
#
# Take one healthy set, $H = \{1, 2, 3\}$, $F = \{4\}$ (the seed's single-fault case).
#
# **Step 1: $\dot\sigma$ (4.23).**  $\sigma = \dot e + k_2e$, so
# $\dot\sigma = \ddot\gamma - \ddot\gamma_d + k_2\dot e$; insert (4.19) and the
# diagnosis (4.20), $T_4 = \hat u_4 + \Delta u_4$:

# %%
ls = law_symbols()
phi, d, sigma, rho, eta, eps, k_2 = (ls[k] for k in ("phi", "d", "sigma", "rho", "eta",
                                                     "epsilon", "k_2"))
gdd_d, e_dot = ls["gamma_dd_d"], ls["e_dot"]
g_ = [ls[f"g_{i}"] for i in (1, 2, 3, 4)]
T = sp.symbols("T_1:5", real=True)
gamma_ddot_419 = phi + sum(gi * Ti for gi, Ti in zip(g_, T, strict=True)) + d
sigma_dot = (gamma_ddot_419 - gdd_d + k_2 * e_dot).subs(T[3], ls["u_hat_4"] + ls["Delta_u_4"])
display(Math(equation(r"\dot\sigma", sigma_dot)))

# %% [markdown]
# **Step 2: the law (4.24)**, $u_H = -G_H^+[\phi + G_F\hat u_F - \ddot\gamma_d + k_2\dot e
# + (\rho + \eta)\,\mathrm{sgn}(\sigma)]$ with $G_H^+ = G_H^T(G_HG_H^T)^{-1}$:

# %%
G_H = sp.Matrix([g_[:3]])
G_H_pinv = G_H.T / (G_H * G_H.T)[0, 0]
core = phi + g_[3] * ls["u_hat_4"] - gdd_d + k_2 * e_dot
u_H = -G_H_pinv * (core + (rho + eta) * sp.sign(sigma))
display(Math(r"G_H = " + latex(G_H) + r",\qquad G_H^+ = " + latex(G_H_pinv)))
display(Math(r"u_H = " + latex(u_H)))
display(Math(equation(r"G_HG_H^+", sp.cancel((G_H * G_H_pinv)[0, 0]))))

# %% [markdown]
# **Step 3: substitute** $u_H$ into $\dot\sigma$.  Because $G_HG_H^+ = 1$ (where
# $G_H \ne 0$), everything the law knows cancels, leaving the uncertainty
# $\Delta = G_F\Delta u_F + d$ and the switching term:

# %%
closed = sp.cancel(sp.together(sigma_dot.subs({T[i]: u_H[i] for i in range(3)})))
display(Math(equation(r"\dot\sigma", sp.collect(sp.expand(closed), [sp.sign(sigma)]))))
Delta = sp.Symbol("Delta", real=True)
assert sp.simplify(closed - (g_[3] * ls["Delta_u_4"] + d - (rho + eta) * sp.sign(sigma))) == 0

# %% [markdown]
# **Step 4: multiply by $\sigma$** (with $\sigma\,\mathrm{sgn}(\sigma) = |\sigma|$) and use
# Assumption 4.1, $|\Delta| \le \rho$, so $\sigma\Delta \le |\sigma|\rho$:

# %%
s_sdot = sp.expand(sigma * (Delta - (rho + eta) * sp.sign(sigma))).subs(
    sigma * sp.sign(sigma), sp.Abs(sigma))
display(Math(equation(r"\sigma\dot\sigma", s_sdot)))
margin = sp.expand(s_sdot + eta * sp.Abs(sigma))
display(Math(r"\sigma\dot\sigma + \eta|\sigma| = " + latex(margin)
             + r"\ \le\ |\sigma|\,(|\Delta| - \rho)\ \le\ 0"))
assert sp.simplify(margin - (sigma * Delta - rho * sp.Abs(sigma))) == 0

# %% [markdown]
# which is (4.25), $\sigma\dot\sigma \le -\eta|\sigma|$, for the sign law as printed.  The
# same holds for all 15 healthy sets with $k \ge 1$: $G_HG_H^+ = 1$, the four Penrose
# conditions hold wherever $G_H \ne 0$, and the substituted $\dot\sigma$ is
# $\Delta - (\rho + \eta)\,\mathrm{sat}(\sigma/\varepsilon)$ for the simulated law:

# %%
ok = all(pinv_proof(h)["identity"] == 0 and rsmc_law(h).closed_loop == 0 for h in all_splits())
print(len(all_splits()), "healthy sets; pseudo-inverse identity and closed loop proved:", ok)
assert ok

# %% [markdown]
# **Inside the boundary layer** the simulation uses $\mathrm{sat}(\sigma/\varepsilon)$ for
# $\mathrm{sgn}(\sigma)$, so for $|\sigma| < \varepsilon$,
# $\dot\sigma = \Delta - (\rho+\eta)\sigma/\varepsilon$ and (4.25) can fail.  At the edge
# of Assumption 4.1, $\Delta = \rho$, and $\sigma = \varepsilon/2$:

# %%
inside = Delta - (rho + eta) * sigma / eps
witness = sp.factor((sigma * inside + eta * sp.Abs(sigma)).subs({Delta: rho, sigma: eps / 2}))
display(Math(r"\sigma\dot\sigma + \eta|\sigma|\,\Big|_{\Delta = \rho,\ \sigma = \varepsilon/2} = "
             + latex(witness) + r"\ > 0"))
proof = sliding_proof()
display(Math(r"\text{ultimate bound: } |\sigma| \le " + latex(proof.ultimate_bound)
             + r" = " + latex(proof.ultimate_bound.subs(
                 {rho: 7, eps: sp.Rational(1, 10), eta: 1}))
             + r"\quad(\rho = 7,\ \eta = 1,\ \varepsilon = 0.1)"))
assert proof.proved
print("in-layer margin -eta|sigma| - sigma sigma_dot at sigma = eps/2, Delta = rho:",
      layer_margin(0.5, 1.0, 7.0, 1.0, 0.1))

# %% [markdown]
# The margin of (4.25) across the layer, for the uncertainty at both edges of
# Assumption 4.1 and at zero (the report's figure of C4.sliding, with the same caption):

# %%
gains = seed_gains()
margins = sliding_margin_curves(float(default_interpretation()["yaw"]["rho"]), gains["eta"],
                                gains["epsilon"])
fig_sliding_margin(margins)
plt.show()
display(Markdown(caption_sliding_margin(margins)))

# %% [markdown]
# $|\sigma|$ still decreases while above $\rho\varepsilon/(\rho+\eta)$, so the layer is
# positively invariant and that band is attractive, but $\sigma = 0$ is not reached.
#
# The same statement on the generated functions: one concrete state and healthy set,
# the uncertainty inside Assumption 4.1 ($\Delta = 0.9\rho$), $\sigma$ outside and inside
# the layer ($\varepsilon = 0.1$):

# %%
fns = yaw_functions("percent_degree", "physical")
common = dict(V=30.0, beta=0.01, gamma=0.3, slips=[0.02, -0.01, 0.05, 0.0], delta=0.03,
              delta_dot=0.02, healthy=(1, 2, 3), u_hat=[0, 0, 0, 120.0], theta=0.9, d=0.8,
              spread=[0, 0, 0, 10.0], gamma_dd_d=2.0, e=0.1, rho=7.0)
rows = ["| $\\sigma$ | $\\Delta$ | $-\\eta\\lvert\\sigma\\rvert - \\sigma\\dot\\sigma$ |",
        "|---|---|---|"]
for s_val in (0.5, 0.1, 0.05, 0.01):
    ev = evaluate_case(build_case(fns, sigma=s_val, **common), fns)
    rows.append(f"| {s_val:.2f} | {ev.Delta:.3f} | {ev.margin:+.4f} |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# ## The fault observer (4.27)-(4.28)
#
# Subtracting the observer (4.27), which uses the commanded torque, from the wheel
# equation (4.2), which sees the delivered one, gives the residual dynamics; the
# diagnosis $\hat u = T_{cmd} - aJ_wr$ then has the error dynamics below.  For a
# constant fault $\Delta T$ from $t_0$ with $r(t_0) = r_0$, and for a sinusoidal fault
# $\Delta T = T_0\sin\Omega t$:

# %%
obs = residual_derivation()
display(Math(latex(obs.ode)))
display(Math(latex(obs.error_ode)))
display(Math(equation(r"e_u(t)\big|_{\Delta T\ \rm constant}", obs.step_error)))
display(Math(r"\limsup|e_u|\,\big|_{\Delta T = T_0\sin\Omega t} = "
             + latex(obs.sinusoid_amplitude)))
assert obs.proved
delay_100 = float(alarm_delay(100))
print(f"alarm delay for a constant 100 N m mismatch: {1e3 * delay_100:.2f} ms")

# %% [markdown]
# The diagnosis error decays exactly at rate $a$ for a constant fault (the seed's
# outages), but a time-varying fault, which the seed explicitly allows, leaves an error
# of amplitude $T_0\Omega/\sqrt{a^2 + \Omega^2}$: C4.fdd is a `gap`.
#
# ## The ledger rows

# %%
ctx = CheckContext(default_interpretation())


def fmt(value):
    """A ledger value for a table: sympy as LaTeX, floats to 4 digits, dicts entry-wise."""
    if isinstance(value, dict):
        return ", ".join(f"{k} = {fmt(v)}" for k, v in value.items())
    if isinstance(value, str) and value.startswith(("Eq(", "Derivative(")):
        value = sp.sympify(value)  # a ledger value stored as sympy text
    if isinstance(value, sp.Basic):
        return f"${latex(value)}$"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


rows = ["| claim | status | value |", "|---|---|---|"]
for name in ("reldeg", "pinv", "sliding", "fdd", "tyre_consistency"):
    found = getattr(c4_proofs, name)(ctx)
    rows.append(f"| C4.{name} | {found.status} | {fmt(found.value)} |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# ## Summary of the computed numbers

# %%
summary = {
    "peak slip $\\lambda^*$ where $g_i = 0$ (percent reading)": f"{lam_peak:.4f}",
    "tyre slope at 0 / 8741 N/rad (percent reading)": f"{stiffness['percent_degree'] / 8741:.3f}",
    "tyre slope at 0 / 8741 N/rad (ratio reading)": f"{stiffness['ratio_radian'] / 8741:.3f}",
    "in-layer ultimate bound $\\rho\\varepsilon/(\\rho+\\eta)$, $\\rho = 7$":
        f"{float(proof.ultimate_bound.subs({rho: 7, eps: sp.Rational(1, 10), eta: 1})):.4f}",
    "alarm delay, 100 N m outage": f"{1e3 * delay_100:.2f} ms",
}
display(Markdown("| quantity | value |\n|---|---|\n"
                 + "\n".join(f"| {k} | {v} |" for k, v in summary.items())))

# %% [markdown]
# ## What a designer should take from this
#
# * The relative degree is 2 only while $G(x) \ne 0$, and every $g_i$ vanishes at the
#   peak slip $\lambda^*$ of the summary.  Keep each wheel's slip below that zero (a slip
#   limiter in the torque allocation), or regularise the pseudo-inverse,
#   $G_H^T(G_HG_H^T + \mu^2)^{-1}$ with a small $\mu$, so that (4.24) stays bounded when
#   one healthy wheel is left near its peak slip (the three-fault case).
# * (4.25) holds outside the boundary layer only.  With $\mathrm{sat}(\sigma/\varepsilon)$
#   the guarantee is the band $|\sigma| \le \rho\varepsilon/(\rho+\eta)$, not
#   $\sigma \to 0$; size $\varepsilon$ for the tracking error that band allows.
# * The observer diagnoses outages and constant degradations exactly (rate $a$), but a
#   time-varying fault leaves a persistent diagnosis error; raise $a$, or add it to
#   $\rho$ through Assumption 4.1.
# * The linear cornering stiffness used in (4.9) and (4.26) is not the slope of the
#   Magic Formula data (ratios in the summary): take both from one tyre model.
