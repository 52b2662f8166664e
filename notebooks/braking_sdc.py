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
# # Chapter 3: the SDC factorisation, the matrix M, det(M12), and where Assumption 3.4 holds
#
# The seed verifies Assumption 3.4 (pointwise stabilizability of the SDC pair, needed by
# the SDRE) by hand: a block-triangular matrix $M$, a closed-form $\det M_{12}$, "$E_1,
# E_2, E_3$ are three nonzero scalars", so "controllable iff $\delta \neq 0$", and a
# separate construction for $\delta = 0$.  This notebook re-derives each step with sympy
# and pushes it to the whole operating envelope with interval arithmetic (arb).
# Every function called here is the one the ledger (`workbench verify --only 'C3.*'`)
# runs.  Default interpretation: `friction_velocity = lambda_v`, `sdc_force = chord`.

# %%
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Math, display

from vehicle_workbench.analysis.braking.figures import envelope_figure, nominal_margins
from vehicle_workbench.proofs.braking.chord_slope import slip_symbol, slope_function, zero_set
from vehicle_workbench.proofs.braking.controllability import chapter3_symbolic, seed_bracket_delta0
from vehicle_workbench.proofs.braking.envelope import envelope_certificate, replay_counterexample
from vehicle_workbench.proofs.braking.friction import NUMPY_FUNCTIONS, lambda_peak_v, mu, v_critical
from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import (
    SEED_VALUES,
    braking_parameters,
    braking_symbols,
)

FRICTION = "lambda_v"
P = braking_parameters()
S = braking_symbols()

# %% [markdown]
# ## Parameters (seed §3.3.2)

# %%
for name in ("m", "J_v", "l_1", "l_2", "l_3", "C_f", "R_w", "J_w", "tau",
             "c_1", "c_2", "c_3", "c_4", "lambda_star"):
    value, unit, where = SEED_VALUES[name]
    print(f"{name:12s} = {value:>8s} {unit:7s} ({where})")
for name in ("F_zf", "F_zrr"):
    print(f"{name:12s} = {float(P[S[name]]):8.2f} N       (static load, derived)")

# %% [markdown]
# ## The model and its SDC factorisation
#
# $e_1 = [V_x, V_y, \gamma, \delta, e_5, e_6, e_7]$ with $e_{4+\alpha} = \lambda_\alpha -
# \lambda^*$, $u = [\delta_S, T_f, T_{rr}, T_{rl}]$.  Every braking force is split as
# $F_{x\alpha} = F^0_\alpha + E_\alpha e_{4+\alpha}$; the *chord* factorisation takes
# $E_\alpha = F_{z\alpha}[\mu(\lambda_\alpha) - \mu(\lambda^*)]/e_{4+\alpha}$ (the form
# the seed's $\det M_{12}$ implies), the *secant* one $E_\alpha = S_\alpha =
# F_{z\alpha}\mu(\lambda_\alpha)/\lambda_\alpha$.  Both are written without a division
# by the state, through $\phi_0(x) = (e^x - 1)/x$, so the removable singularity at
# $e_\alpha = 0$ never appears.  Here is $A_1$ on the abstract slopes (the same matrix
# for both factorisations), and $G_1$:

# %%
model = braking_model(FRICTION, "chord")
display(Math(r"A_1 = " + sp.latex(model.A1_abstract[0:4, :])
             + r"\ \text{(rows } V_x, V_y, \gamma, \delta)"))
display(Math(r"A_1[4, :] = " + sp.latex(model.A1_abstract[4, :])))
display(Math(r"G_1 = " + sp.latex(model.G1)))
display(Math(r"E_1 = " + sp.latex(model.slope_values[model.E[0]])))

# %% [markdown]
# **(3.4), proved.**  $A_1e_1 + b - f_1$ with the split forces is zero after `cancel`,
# and the per-wheel identity $F^0_\alpha + E_\alpha e_\alpha = \mu(\lambda_\alpha)
# F_{z\alpha}$ reduces to zero once $\phi_0$ is rewritten; the augmented pair of option
# `bias = augment` reproduces the augmented drift exactly.

# %%
for force in ("chord", "secant"):
    proof = chapter3_symbolic(FRICTION, force).identity
    print(f"{force:6s}: structural {list(proof.structural)}, force {list(proof.force)}, "
          f"augmented {set(proof.augmented)} -> residual {proof.residual}")
    assert proof.residual == 0

# %% [markdown]
# ## M, its zero block, M21 and det(M12)

# %%
sym = chapter3_symbolic(FRICTION, "chord")
display(Math(r"M[0{:}3, 0{:}4] = " + sp.latex(sym.structure.zero_block)))
display(Math(r"M_{21} = " + sp.latex(sym.structure.M21)))
display(Math(r"\det M_{12} = " + sp.latex(sym.structure.det_M12)))
seed = -2 * sp.Mul(*model.E) * S["R_w"]**3 * S["l_3"] * sp.sin(model.states[3]) / (
    S["J_w"]**3 * S["J_v"] * S["m"]**2 * model.states[0]**3)
assert sp.cancel(sym.structure.det_M12 - seed) == 0  # the seed's formula, sign included

# %% [markdown]
# The seed's $\det M_{12}$ is reproduced exactly, sign included.  The block argument is
# really a PBH argument: any $w$ with $w^TG_1 = 0$ lives on $(V_x, V_y, \gamma)$, and
# then $w^TA_1 = s w^T$ needs $w^T A_1[0{:}3, 3{:}7] = 0$.  So *any* three columns of
# $A_1G_1$ give a valid M.  The four determinants:

# %%
for drop, det in sym.determinants.items():
    display(Math(r"\text{without } " + sp.latex(sp.Symbol(drop)) + r":\quad "
                 + sp.latex(det)))

# %% [markdown]
# Leaving out the $\delta_S$ column is the seed's M.  Leaving out the $T_f$ column
# gives a determinant with $\cos\delta$ instead of $\sin\delta$: $\delta = 0$ needs no
# special treatment, and two nonzero slopes always suffice.
#
# ## The seed's δ = 0 construction
#
# Column 5 of M replaced by the first column of $A_1^2G_1$, at $\delta = 0$:

# %%
d0 = sym.delta0
display(Math(r"\det M_{12}\big|_{\delta=0} = " + sp.latex(d0.det_at_zero)))
bracket = seed_bracket_delta0(FRICTION, "chord")
display(Math(r"\text{seed's bracket: } " + sp.latex(bracket)))
print("slopes in the derived determinant:", d0.slopes)

# %% [markdown]
# The derived determinant contains $E_2E_3$ and a speed polynomial (proved positive on
# the envelope below), but no $E_1$ and no $(1 - \lambda_\alpha)$: it is not the seed's
# bracket.  And the seed's conclusion "nonzero unless all wheels lock" fails both ways:
# with every wheel locked the bracket is zero but the determinant is not; and the
# determinant vanishes wherever $E_2$ or $E_3$ does, with no wheel locked.
#
# ## Where the slopes vanish
#
# The peak of $\mu(\cdot, V)$ is not $\lambda^* = 0.15$: under option `v` it is
# $\ln(c_1c_2/c_3)/c_2$, and under `lambda_v` it moves with speed.  The chord slope
# vanishes where $\mu(\lambda) = \mu(\lambda^*)$ again on the far side of the peak.

# %%
print("peak under v: lambda_p =", sp.N(lambda_peak_v().xreplace(P), 12))
print("V_c (peak = lambda* under lambda_v):", sp.N(v_critical().xreplace(P), 15), "m/s")
lam = np.linspace(0, 1, 801)
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.6))
V = model.states[0]
LAM = slip_symbol()
mu_num = sp.lambdify((LAM, V), mu(LAM, V, FRICTION).xreplace(P), "numpy")
chord_num = sp.lambdify((LAM, V), slope_function(FRICTION, "chord"),
                        [NUMPY_FUNCTIONS, "numpy"])
for speed in (0.5, 13.725, 30):
    ax1.plot(lam, mu_num(lam, speed), label=f"V = {speed} m/s")
    ax2.plot(lam, chord_num(lam, speed), label=f"V = {speed} m/s")
for ax in (ax1, ax2):
    ax.axvline(0.15, color="k", lw=0.6, ls=":")
    ax.set_xlim(0, 0.5)
    ax.set_xlabel(r"$\lambda$")
    ax.legend(fontsize=8)
ax1.set_ylabel(r"$\mu(\lambda, V)$")
ax2.axhline(0, color="k", lw=0.6)
ax2.set_ylabel(r"$E_\alpha / F_{z\alpha}$ (chord)")
plt.show()

# %% [markdown]
# Rigorously: a sign certificate of $D = E_\alpha/F_{z\alpha}$ over $[0, 1] \times
# [0.5, 35]$, $D(0, V) > 0 > D(1, V)$, and $\partial_\lambda D < 0$ on every undecided
# box, so there is exactly one zero $\lambda_0(V)$ per speed; interval Newton encloses
# it to 50 digits.

# %%
for friction in ("lambda_v", "v"):
    z = zero_set(friction, "chord")
    print(f"{friction}: certified share {z.certificate.certified_fraction:.6f}, one root per "
          f"speed: {z.one_root_per_speed}, zeros within lambda in "
          f"[{z.lambda_hull[0]:.5f}, {z.lambda_hull[1]:.5f}]")
    for r in z.roots:
        print(f"   V = {r.speed:9.5f}: lambda_0 = {r.digits}")
    assert z.one_root_per_speed
print("secant slope proved positive on the envelope:", zero_set(FRICTION, "secant").certificate.sign == 1)

# %% [markdown]
# Under `lambda_v` the zero crosses $\lambda^*$ at $V_c \approx 13.72$ m/s: there
# $E_\alpha(\lambda^*) = F_{z\alpha}\partial_\lambda\mu(\lambda^*, V_c) = 0$ exactly, i.e.
# the slopes vanish *at the SDRE's own target slip*.
#
# ## The envelope certificate
#
# Each determinant factor is proved nonzero over its own low-dimensional box; the
# certified share of the 5-D envelope ($V_x$, $\delta$, three slips) is the exact volume
# of the union of the proved sets.

# %%
chord = envelope_certificate(FRICTION, "chord")
secant = envelope_certificate(FRICTION, "secant")
for cert in (chord, secant):
    print(f"{cert.sdc_force:6s}: seed's M certifies {cert.fraction_seed:.7f}, the four "
          f"constructions {cert.fraction:.9f}; {len(cert.counterexamples)} counterexamples; "
          f"slope/F_z in [{cert.slope_range[0]:.4g}, {cert.slope_range[1]:.4g}]; "
          f"{cert.boxes} boxes, {cert.seconds:.1f} s")
fig = envelope_figure(chord, secant)
plt.show()

# %% [markdown]
# ## Counterexamples: where (A1, G1) is not controllable
#
# Where two or three slopes vanish, $A_{12}$ loses rank and the PBH equations have
# solutions.  Each state below is exact except for the slope zeros (50-digit interval
# Newton enclosures); the replay evaluates $w^T[A_1 - sI, G_1]$ there with 50-digit arb.

# %%
for c in chord.counterexamples:
    st = ", ".join(f"{k}={float(v):.6g}" for k, v in c.state.items())
    again = replay_counterexample(FRICTION, "chord", c.family, c.state)
    print(f"{c.family:11s} s = {c.eigenvalue:8.4f} "
          f"({'stabilizable' if c.stabilizable else 'NOT stabilizable'}): {st}; "
          f"|w[A1 - sI, G1]| <= {again:.1e}")
    assert again < 1e-40

# %% [markdown]
# The most telling one is $E_1 = E_2 = E_3 = 0$ at $V_c$ with every wheel at
# $\lambda^*$, straight ($\delta = \gamma = 0$): the $V_x$ row of $A_1$ vanishes, so $V_x$
# is an uncontrollable mode at $s = 0$ and the pair is **not stabilizable** exactly
# where the SDRE drives the slips.  The $E_1 = E_2 = 0$ states need a yaw rate of
# 16.6 rad/s (not physical); $E_2 = E_3 = 0$ at 2.90 m/s has a stable uncontrollable mode.
#
# ## Chord or secant?
#
# The secant slope $\mu/\lambda$ is proved positive over the whole envelope, so the
# secant factorisation is certified controllable everywhere.  Sampled evidence along
# straight braking at $\lambda^*$: the smallest singular value of $A_1[0{:}3, 3{:}7]$
# (the block that decides controllability).

# %%
margins = nominal_margins(FRICTION)
fig, ax = plt.subplots(figsize=(7, 3.4))
for force in ("chord", "secant"):
    ax.semilogy(margins["V_x"], margins[force], label=force)
ax.axvline(float(v_critical().xreplace(P)), color="k", lw=0.6, ls=":", label="V_c")
ax.set_xlabel("V_x [m/s]")
ax.set_ylabel(r"$\sigma_{min}(A_1[0{:}3, 3{:}7])$")
ax.legend()
plt.show()
print("min over the sample: chord", margins["chord"].min(), " secant", margins["secant"].min())

# %% [markdown]
# **Recommendation.** Deploy the secant factorisation.  Both are exact factorisations
# of the same drift (both identities are proved), but the chord one builds
# uncontrollable, even unstabilizable, points into $A_1$ on the braking path itself,
# and its controllability margin collapses near $V_c$; the secant one is certified
# controllable on 100% of the envelope with the slope bounded away from zero.
#
# ## Stabilizability and detectability
#
# With `bias = augment` the extra state has $\dot e_8 = -k_1e_8$ and no input, so
# $\mathrm{rank}[A - sI, B] = 1 + \mathrm{rank}[A_1 - sI, G_1]$ for $\mathrm{Re}\,s \ge 0$;
# $Q_{aug} = \mathrm{diag}(Q, 0)$ is singular, but $e_8$ is observable because
# $b_1 < 0$ (proved).  With `bias = cancel`, $Q \succ 0$ makes $(A_1, Q^{1/2})$ observable.

# %%
st = sym.stabilizability
print("last row of A:", st.last_row_A.tolist(), " last row of B:", st.last_row_B.tolist())
print("b_1 < 0 on the envelope:", chord.bias_first_row.certificate.sign == -1)

# %% [markdown]
# ## The stabilizability margin over $(\lambda, V_x)$ (LMI, issue 8)
#
# A rank test says "controllable" or not; the LMI margin
#
# $$\alpha^*(A, B) = \sup\{\alpha : \exists P \succeq I,\ AP + PA^T - BB^T \preceq -2\alpha P\}$$
#
# says *how much*: $K = -\tfrac12 B^TP^{-1}$ then places every closed-loop eigenvalue left
# of $-\alpha$ with a bounded gain, and $\alpha^*$ falls continuously to the decay rate of
# a mode as that mode loses its input.  It is computed for $(D^{-1}A_1D,\ D^{-1}G_1U)$ at
# straight braking, every wheel at slip $\lambda$: states in units of their envelope
# range, inputs in units of a budget ($|\delta_S| \le 0.2$ rad, $|T| \le c_1F_zR_w$, the
# most torque the road can react).  Each point: the Riccati form of the same $\alpha^*$
# (`analysis.lmi._certificates.riccati_margin`), and on every 4th point of each axis one cvxpy/Clarabel
# LMI solve at $0.99\,\alpha^*$ whose certificate is re-checked in floating point.
# Numerical evidence, not an interval proof.  Nothing about the slopes is given to it.

# %%
from vehicle_workbench.analysis.braking.margin_map import margin_map
from vehicle_workbench.proofs.braking.oversteer import critical_speed

mm = margin_map(FRICTION, "chord")
print(f"{mm.alpha.size} grid points; LMI certificates: {int(mm.attempted.sum())} attempted, "
      f"{mm.certified_fraction():.1%} certified within {mm.slack:.0%} of the Riccati value")
fig, ax = plt.subplots(figsize=(8, 4))
im = ax.pcolormesh(mm.speeds, mm.slips, mm.alpha, shading="nearest", cmap="RdBu",
                   vmin=-0.02, vmax=0.02)
fig.colorbar(im, ax=ax, label=r"$\alpha^*$ [1/s] (clipped at $\pm 0.02$)")
ax.set_xlabel("V_x [m/s]")
ax.set_ylabel(r"slip $\lambda$ (all wheels)")
ax.set_title("stabilizability margin of the chord SDC pair, straight braking")
plt.show()

# %% [markdown]
# Two features appear that the computation was not told about: a thin pale line across
# the map, and a cliff near 26 m/s.  Now compare them with what the proofs know: the
# zero set $\lambda_0(V)$ of the chord slope (50-digit enclosures, `proofs.braking.chord_slope`)
# and the critical speed of the model's lateral block (`proofs.braking.oversteer`).

# %%
from vehicle_workbench.proofs.braking.chord_slope import enclose_root

roots = np.array([(r.lo + r.hi) / 2 for r in (enclose_root(FRICTION, v) for v in mm.speeds)])
v_crit = float(critical_speed().value)
fig, ax = plt.subplots(figsize=(8, 4))
im = ax.pcolormesh(mm.speeds, mm.slips, mm.alpha, shading="nearest", cmap="RdBu",
                   vmin=-0.02, vmax=0.02)
fig.colorbar(im, ax=ax, label=r"$\alpha^*$ [1/s]")
ax.plot(mm.speeds, roots, "k--", lw=0.8, label=r"$E = 0$: $\lambda_0(V)$ (proofs)")
ax.axvline(v_crit, color="k", lw=0.8, ls=":", label=f"V_crit = {v_crit:.2f} m/s (proofs)")
ax.set_xlabel("V_x [m/s]")
ax.set_ylabel(r"slip $\lambda$")
ax.legend(loc="upper right", fontsize=8)
plt.show()
step = mm.slips[1] - mm.slips[0]
valley = mm.valley()
print("grid minimum of each column vs lambda0(V):")
for v, found, root in list(zip(mm.speeds, valley, roots))[::5]:
    print(f"  V = {v:4.1f}: minimum at {found:.4f}, lambda0 = {root:.4f}")
print("every column's minimum within one grid step of lambda0:",
      bool(np.all(np.abs(valley - roots) <= step + 1e-12)))

# %% [markdown]
# * **The E = 0 curve.**  Every column's minimum sits within one grid step
#   (0.0025) of $\lambda_0(V)$.  On the curve all three chord slopes vanish, the $V_x$ row
#   of $A_1$ is zero, and $V_x$ is an uncontrollable mode at $s = 0$: the margin is
#   exactly 0 there (`tests/test_margin_map.py` solves the LMI at $\lambda_0$ for three
#   speeds and finds $|\alpha^*| < 10^{-6}$, and 0.0025 either side $\alpha^* > 0.01$).
#   The dip is narrow: away from the curve the slope is large enough that the margin is
#   set by the torque budget instead (the $V_x$ mode, at $s = 0$, is reached only
#   through the slips), as the budget test below shows.
# * **The critical speed.**  The seed's vehicle oversteers ($C_fl_1 > C_rl_2$), so
#   straight running is unstable above $V_{crit} = 26.05$ m/s.  Within the budgets
#   (steering through the 30 s actuator, differential braking through the rear
#   torques) the margin under $P \succeq I$ is then negative: gain-limited, not
#   unstabilizable, since a larger torque budget brings it back.  The seed's runs start
#   at 30 m/s, above $V_{crit}$ (ledger claim C3.critical_speed).
#
# Which budget sets the margin: $\alpha^*$ with the steering or the torque budget doubled.

# %%
from vehicle_workbench.analysis.braking.margin_map import scaled_pair
from vehicle_workbench.analysis.lmi._certificates import riccati_margin
from vehicle_workbench.sim.braking.functions import braking_functions

fn = braking_functions(FRICTION, "chord")
for speed in (15.0, 30.0):
    A_s, B_s = scaled_pair(fn, speed, 0.05)
    base = riccati_margin(A_s, B_s)
    steer = riccati_margin(A_s, B_s @ np.diag([2.0, 1, 1, 1]))
    torque = riccati_margin(A_s, B_s @ np.diag([1.0, 2, 2, 2]))
    print(f"V = {speed:4.1f} m/s, lambda = 0.05: alpha* = {base:+.4f}; steering x2 "
          f"{steer:+.4f}; torques x2 {torque:+.4f}")

# %% [markdown]
# The secant factorisation has no $E = 0$ curve (its slope is proved positive), so its
# map shows the cliff but no line:

# %%
sec = margin_map(FRICTION, "secant", speeds=mm.speeds[::2], slips=mm.slips[::2],
                 certify_every=0)
print("secant: smallest margin below V_crit:",
      f"{sec.alpha[:, sec.speeds < v_crit].min():.4f} 1/s;",
      "chord: ", f"{mm.alpha[:, mm.speeds < v_crit].min():.4f} 1/s")
