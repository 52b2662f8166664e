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
# **Claims computed here** (ledger ids; the report links each to this notebook):
# `C3.identity`, `C3.M.zero_block`, `C3.M21`, `C3.detM12`, `C3.detM12.delta0`,
# `C3.E_nonzero`, `C3.controllable`, `C3.stabilizable`, `C3.critical_speed`.
#
# The seed verifies Assumption 3.4 (pointwise stabilizability of the SDC pair, needed by
# the SDRE) by hand: a block-triangular matrix $M$, a closed-form $\det M_{12}$, "$E_1,
# E_2, E_3$ are three nonzero scalars", so "controllable iff $\delta \neq 0$", and a
# separate construction for $\delta = 0$.  This notebook re-derives each step with sympy
# in view and pushes it to the whole operating envelope with interval arithmetic (arb).
# Every function called here is the one the ledger (`workbench verify --only 'C3.*'`)
# runs.  Default interpretation: `friction_velocity = lambda_v`, `sdc_force = chord`.
#
# **Symbols.**  Wheels $\alpha \in \{f, rr, rl\}$: the front wheel and the rear-right and
# rear-left wheels of the seed's three-wheeled vehicle.  State
# $e_1 = [V_x, V_y, \gamma, \delta, e_5, e_6, e_7]$: longitudinal and lateral velocity,
# yaw rate, front steering angle, and the slip errors $e_{4+\alpha} = \lambda_\alpha -
# \lambda^*$ of the slip ratios $\lambda_\alpha$ from their target $\lambda^*$.  Input
# $u = [\delta_S, T_f, T_{rr}, T_{rl}]$: the steering command and the brake torques.
# $m$, $J_v$ vehicle mass and yaw inertia; $l_1$, $l_2$ the distances from the centre of
# gravity to the front and rear axle, $l_3$ half the rear track; $C_f$, $C_{rr}$, $C_{rl}$
# the cornering stiffnesses; $R_w$, $J_w$ wheel radius and inertia; $\tau$ the steering
# time constant.  $\mu(\lambda, V)$ is the friction curve with road constants
# $c_1, \dots, c_4$; $F_{z\alpha}$, $F_{x\alpha}$, $F_{y\alpha}$ the normal, braking and
# lateral tyre forces.  The SDC factorisation (3.4) writes the drift
# $f_1(e_1) = A_1(e_1)e_1 + b(e_1)$ with input matrix $G_1(e_1)$ (3.6); each braking force
# is split as $F_{x\alpha} = F^0_\alpha + E_\alpha e_{4+\alpha}$ with the slope
# $E_\alpha$ (written $E_1, E_2, E_3$ for $f, rr, rl$), and
# $\phi_0(x) = (e^x - 1)/x$ ($\phi_0(0) = 1$).  $M$, $M_{12}$, $M_{21}$ are the seed's
# controllability matrix and its blocks; $V_c$ is the speed at which the chord slope
# vanishes at $\lambda^*$; $V_{crit}$ the critical speed of the oversteering vehicle;
# $\alpha^*$ the stabilizability margin.  A dot is a time derivative.

# %%
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Markdown, Math, display

from vehicle_workbench.analysis.braking.figures import (
    envelope_caption,
    envelope_figure,
    friction_figure,
    margin_map_figure,
    margins_figure,
    nominal_margins,
)
from vehicle_workbench.analysis.braking.margin_map import margin_map, scaled_pair
from vehicle_workbench.analysis.lmi import riccati_margin
from vehicle_workbench.analysis.notation import equation, latex
from vehicle_workbench.proofs.braking.chord_slope import enclose_root, zero_set
from vehicle_workbench.proofs.braking.controllability import chapter3_symbolic, seed_bracket_delta0
from vehicle_workbench.proofs.braking.envelope import envelope_certificate, replay_counterexample
from vehicle_workbench.proofs.braking.friction import lambda_peak_v, v_critical
from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.oversteer import critical_speed
from vehicle_workbench.proofs.braking.parameters import (
    SEED_VALUES,
    braking_parameters,
    braking_symbols,
)
from vehicle_workbench.sim.braking.functions import braking_functions

FRICTION = "lambda_v"
P = braking_parameters()
S = braking_symbols()

# %% [markdown]
# ## Parameters (seed §3.3.2)

# %%
rows = ["| symbol | value | unit | where |", "|---|---|---|---|"]
for name in ("m", "J_v", "l_1", "l_2", "l_3", "C_f", "R_w", "J_w", "tau",
             "c_1", "c_2", "c_3", "c_4", "lambda_star"):
    value, unit, where = SEED_VALUES[name]
    rows.append(f"| ${latex(S[name])}$ | {value} | {unit} | {where} |")
for name in ("F_zf", "F_zrr"):
    rows.append(f"| ${latex(S[name])}$ | {float(P[S[name]]):.2f} | N | static load, derived |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# ## The SDC factorisation (3.4), step by step
#
# **Step 1: split every braking force.**  With an abstract friction curve $\mu$, the
# *chord* factorisation (the one the seed's $\det M_{12}$ implies) takes the base force at
# the target slip and the chord slope to it; the *secant* one the slope from the origin.
# Either split reproduces the force exactly:

# %%
mu_ = sp.Function("mu")
lam_star, F_z = S["lambda_star"], sp.Symbol("F_z", positive=True)
e = sp.Symbol("e", real=True)
splits = {
    "chord": (F_z * mu_(lam_star), F_z * (mu_(lam_star + e) - mu_(lam_star)) / e),
    "secant": (F_z * mu_(lam_star + e) / (lam_star + e) * lam_star,
               F_z * mu_(lam_star + e) / (lam_star + e)),
}
for name, (F0, E) in splits.items():
    display(Math(r"\text{" + name + r"}:\quad F^0 = " + latex(F0) + r",\quad E = " + latex(E)
                 + r",\quad F^0 + E\,e - F_z\mu(\lambda^* + e) = "
                 + latex(sp.simplify(F0 + E * e - F_z * mu_(lam_star + e)))))

# %% [markdown]
# Both are written in the library without a division by the state, through $\phi_0$, so
# the removable singularity at $e = 0$ (chord) or $\lambda = 0$ (secant) never appears.
# The chord slope of the front wheel, explicitly:

# %%
model = braking_model(FRICTION, "chord")
secant_model = braking_model(FRICTION, "secant")
display(Math(equation(r"E_1^{\rm chord}", model.slope_values[model.E[0]])))
display(Math(equation(r"E_1^{\rm secant}", secant_model.slope_values[model.E[0]])))

# %% [markdown]
# **Step 2: the $V_x$ row.**  The longitudinal equation, in the forces and then with the
# split forces:

# %%
e1 = sp.Matrix(model.states)
split = {model.F_x[a]: model.F0[a] + model.E[a] * model.states[4 + a] for a in range(3)}
f1_split = model.f1_forces.xreplace(split)
display(Math(equation(r"\dot V_x", model.f1_forces[0])))
display(Math(equation(r"\dot V_x", sp.expand(f1_split[0]))))

# %% [markdown]
# Every term is linear in one state with a state-dependent coefficient, except the
# product $V_y\gamma$, which the factorisation puts in the $V_y$ column (coefficient
# $\gamma$; the SDC form is not unique), and the base forces, which go to the bias $b$.
# The row of $A_1$, the bias, and the check that they rebuild the equation:

# %%
row, bias = model.A1_abstract[0, :], model.b_abstract[0]
display(Math(r"A_1[V_x, :] = " + latex(row)))
display(Math(equation(r"b[V_x]", bias)))
display(Math(equation(r"A_1[V_x, :]\,e_1 + b[V_x] - \dot V_x",
                      sp.cancel(sp.expand((row * e1)[0] + bias - f1_split[0])))))

# %% [markdown]
# **Step 3: the slip rows.**  $\dot\lambda_\alpha = (R_wT_\alpha - R_w^2F_{x\alpha})/(J_wV_x)
# + (1 - \lambda_\alpha)\dot V_x/V_x$: the $V_x$ row scaled by
# $(1 - e_{4+\alpha} - \lambda^*)/V_x$ (Appendix 3.A's "$a_{i3} = 1 - e_i - \lambda^*$")
# plus $-R_w^2E_\alpha/(J_wV_x)$ on the diagonal.  For the front wheel:

# %%
display(Math(equation(r"\dot e_5", model.f1_forces[4])))
display(Math(r"A_1[e_5, :] = " + latex(model.A1_abstract[4, :])))
display(Math(equation(r"A_1[e_5, :]\,e_1 + b[e_5] - \dot e_5", sp.cancel(sp.expand(
    (model.A1_abstract[4, :] * e1)[0] + model.b_abstract[4] - f1_split[4])))))
display(Math(r"G_1 = " + latex(model.G1)))

# %% [markdown]
# **(3.4), proved for the whole matrix.**  $A_1e_1 + b - f_1$ with the split forces is
# zero after `cancel`, the per-wheel split $F^0_\alpha + E_\alpha e_{4+\alpha} =
# \mu(\lambda_\alpha)F_{z\alpha}$ reduces to zero once $\phi_0$ is rewritten, and the
# augmented pair of option `bias = augment` reproduces the augmented drift exactly:

# %%
for force in ("chord", "secant"):
    proof = chapter3_symbolic(FRICTION, force).identity
    parts = (*proof.structural, *proof.force, *proof.augmented)
    display(Math(r"\text{" + force + r"}:\ \text{all } " + str(len(parts))
                 + r" \text{ residuals} = " + latex(proof.residual)))
    assert proof.residual == 0

# %% [markdown]
# ## M, its zero block, M21 and det(M12), step by step
#
# The seed's $M$: the four columns of $G_1$, then the $T_f$, $T_{rr}$, $T_{rl}$ columns of
# $A_1G_1$ (on the abstract slopes, the same for both factorisations):

# %%
AG = model.A1_abstract * model.G1
M = sp.Matrix.hstack(model.G1, AG[:, 1:4])
display(Math(r"M[0{:}3,\ 0{:}4] = " + latex(M[0:3, 0:4]) + r",\qquad M_{21} = M[3{:}7,\ 0{:}4] = "
             + latex(M[3:7, 0:4])))
M12 = M[0:3, 4:7]
display(Math(r"M_{12} = M[0{:}3,\ 4{:}7] = " + latex(M12)))

# %% [markdown]
# $M$ is block triangular, so $\det M = \pm\det M_{21}\det M_{12}$; $M_{21}$ is diagonal and
# nonzero for $V_x > 0$.  The determinant of $M_{12}$ (Berkowitz, then `factor`):

# %%
det_M12 = sp.factor(sp.cancel(M12.det(method="berkowitz")))
display(Math(equation(r"\det M_{12}", det_M12)))
seed = -2 * sp.Mul(*model.E) * S["R_w"]**3 * S["l_3"] * sp.sin(model.states[3]) / (
    S["J_w"]**3 * S["J_v"] * S["m"]**2 * model.states[0]**3)
sym = chapter3_symbolic(FRICTION, "chord")
assert sp.cancel(det_M12 - seed) == 0 and sp.cancel(det_M12 - sym.structure.det_M12) == 0

# %% [markdown]
# The seed's $\det M_{12}$ is reproduced exactly, sign included.  The block argument is
# really a PBH argument: any $w$ with $w^TG_1 = 0$ lives on $(V_x, V_y, \gamma)$, and
# then $w^TA_1 = s w^T$ needs $w^T A_1[0{:}3, 3{:}7] = 0$.  So *any* three columns of
# $A_1G_1$ give a valid M.  The four determinants:

# %%
for drop, det in sym.determinants.items():
    display(Math(r"\text{without the } " + latex(sp.Symbol(drop)) + r" \text{ column}:\quad "
                 + latex(det)))

# %% [markdown]
# Leaving out the $\delta_S$ column is the seed's M.  Leaving out the $T_f$ column
# gives a determinant with $\cos\delta$ instead of $\sin\delta$: $\delta = 0$ needs no
# special treatment, and two nonzero slopes always suffice.
#
# ## The seed's δ = 0 construction
#
# Column 5 of M replaced by the first column of $A_1^2G_1$, at $\delta = 0$, against the
# bracket the seed prints:

# %%
d0 = sym.delta0
display(Math(equation(r"\det M_{12}\big|_{\delta=0}", d0.det_at_zero)))
bracket = seed_bracket_delta0(FRICTION, "chord")
display(Math(r"\text{seed's bracket: } " + latex(bracket)))
display(Math(r"\text{slopes in the derived determinant: } " + latex(sp.Tuple(*d0.slopes))))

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
lambda_p = float(sp.N(lambda_peak_v().xreplace(P), 12))
V_c = float(sp.N(v_critical().xreplace(P), 15))
print(f"peak of mu under option v: lambda_p = {lambda_p:.10f}")
print(f"V_c (the peak sits at lambda* under lambda_v): {V_c:.10f} m/s")
friction_figure(FRICTION, (0.5, round(V_c, 3), 30.0))
plt.show()

# %% [markdown]
# Rigorously: a sign certificate of $D = E_\alpha/F_{z\alpha}$ over $[0, 1] \times
# [0.5, 35]$, $D(0, V) > 0 > D(1, V)$, and $\partial_\lambda D < 0$ on every undecided
# box, so there is exactly one zero $\lambda_0(V)$ per speed; interval Newton encloses
# it to 50 digits.

# %%
rows = ["| friction | certified share | one root per speed | zeros within $\\lambda \\in$ |",
        "|---|---|---|---|"]
zero_sets = {friction: zero_set(friction, "chord") for friction in ("lambda_v", "v")}
for friction, z in zero_sets.items():
    rows.append(f"| {friction} | {z.certificate.certified_fraction:.6f} | "
                f"{z.one_root_per_speed} | [{z.lambda_hull[0]:.5f}, {z.lambda_hull[1]:.5f}] |")
    assert z.one_root_per_speed
display(Markdown("\n".join(rows)))
print("secant slope proved positive on the envelope:",
      zero_set(FRICTION, "secant").certificate.sign == 1)

# %% [markdown]
# Under `lambda_v` the zero crosses $\lambda^*$ at $V_c$ (printed above): there
# $E_\alpha(\lambda^*) = F_{z\alpha}\partial_\lambda\mu(\lambda^*, V_c) = 0$ exactly, i.e.
# the slopes vanish *at the SDRE's own target slip*.  (The 50-digit root enclosures are
# in the appendix.)
#
# ## The envelope certificate
#
# Each determinant factor is proved nonzero over its own low-dimensional box; the
# certified share of the 5-D envelope ($V_x$, $\delta$, three slips) is the exact volume
# of the union of the proved sets.

# %%
chord = envelope_certificate(FRICTION, "chord")
secant = envelope_certificate(FRICTION, "secant")
rows = ["| SDC | seed's M certifies | the four constructions | counterexamples | "
        "slope$/F_z$ range |", "|---|---|---|---|---|"]
for cert in (chord, secant):
    rows.append(f"| {cert.sdc_force} | {cert.fraction_seed:.7f} | {cert.fraction:.9f} | "
                f"{len(cert.counterexamples)} | [{cert.slope_range[0]:.4g}, "
                f"{cert.slope_range[1]:.4g}] |")
display(Markdown("\n".join(rows)))
envelope_figure(chord, secant)
plt.show()
display(Markdown(envelope_caption(chord, secant)))

# %% [markdown]
# ## Counterexamples: where (A1, G1) is not controllable
#
# Where two or three slopes vanish, $A_{12}$ loses rank and the PBH equations have
# solutions.  Each state below is exact except for the slope zeros (50-digit interval
# Newton enclosures); the replay evaluates $w^T[A_1 - sI, G_1]$ there with 50-digit arb.
# (The full states are in the appendix.)

# %%
rows = ["| vanishing slopes | eigenvalue $s$ | stabilizable | $V_x$ [m/s] | $\\gamma$ [rad/s] | "
        "replayed $\\lvert w^T[A_1 - sI, G_1]\\rvert$ |", "|---|---|---|---|---|---|"]
for c in chord.counterexamples:
    again = replay_counterexample(FRICTION, "chord", c.family, c.state)
    rows.append(f"| {c.family} | {c.eigenvalue:.4f} | {'yes' if c.stabilizable else '**no**'} | "
                f"{float(c.state['V_x']):.6g} | {float(c.state.get('gamma', 0)):.4g} | "
                f"{again:.1e} |")
    assert again < 1e-40
display(Markdown("\n".join(rows)))

# %% [markdown]
# The most telling one is $E_1 = E_2 = E_3 = 0$ at $V_c$ with every wheel at
# $\lambda^*$, straight ($\delta = \gamma = 0$): the $V_x$ row of $A_1$ vanishes, so $V_x$
# is an uncontrollable mode at $s = 0$ and the pair is **not stabilizable** exactly
# where the SDRE drives the slips.  The $E_1 = E_2 = 0$ states need a yaw rate that is
# not physical; $E_2 = E_3 = 0$ at low speed has a stable uncontrollable mode.
#
# ## Chord or secant?
#
# The secant slope $\mu/\lambda$ is proved positive over the whole envelope, so the
# secant factorisation is certified controllable everywhere.  Sampled evidence along
# straight braking at $\lambda^*$: the smallest singular value of $A_1[0{:}3, 3{:}7]$
# (the block that decides controllability).

# %%
margins = nominal_margins(FRICTION)
margins_figure(margins, V_c)
plt.show()
print(f"smallest over the sample: chord {margins['chord'].min():.3e}, "
      f"secant {margins['secant'].min():.3e}")

# %% [markdown]
# Both are exact factorisations of the same drift (both identities are proved), but the
# chord one builds uncontrollable, even unstabilizable, points into $A_1$ on the braking
# path itself, and its controllability margin collapses near $V_c$; the secant one is
# certified controllable on the whole envelope with the slope bounded away from zero.
#
# ## Stabilizability and detectability
#
# With `bias = augment` the extra state $e_8$ has $\dot e_8 = -k_1e_8$ and no input, so
# $\mathrm{rank}[A - sI, B] = 1 + \mathrm{rank}[A_1 - sI, G_1]$ for $\mathrm{Re}\,s \ge 0$;
# $Q_{aug} = \mathrm{diag}(Q, 0)$ is singular, but $e_8$ is observable because
# $b_1 < 0$ (proved).  With `bias = cancel`, $Q \succ 0$ makes $(A_1, Q^{1/2})$ observable.

# %%
st = sym.stabilizability
display(Math(r"A[e_8, :] = " + latex(st.last_row_A) + r",\qquad B[e_8, :] = "
             + latex(st.last_row_B)))
print("b_1 < 0 on the envelope:", chord.bias_first_row.certificate.sign == -1)

# %% [markdown]
# ## The stabilizability margin over $(\lambda, V_x)$ (LMI)
#
# A rank test says "controllable" or not; the LMI margin
#
# $$\alpha^*(A, B) = \sup\{\alpha : \exists P \succeq I,\ AP + PA^T - BB^T \preceq -2\alpha P\}$$
#
# says *how much*: $K = -\tfrac12 B^TP^{-1}$ then places every closed-loop eigenvalue left
# of $-\alpha$ with a bounded gain, and $\alpha^*$ falls continuously to the decay rate of
# a mode as that mode loses its input.  It is computed for $(D^{-1}A_1D,\ D^{-1}G_1U)$ at
# straight braking, every wheel at slip $\lambda$: states in units of their envelope
# range ($D$), inputs in units of a budget ($U$: $|\delta_S| \le 0.2$ rad,
# $|T| \le c_1F_zR_w$, the most torque the road can react).  Each point: the Riccati form
# of the same $\alpha^*$, and on every 4th point of each axis one LMI solve at
# $0.99\,\alpha^*$ whose certificate is re-checked in floating point.  Numerical
# evidence, not an interval proof.  Nothing about the slopes is given to it.  The colour
# scale is symmetric-logarithmic: the map's values span two orders of magnitude on both
# sides of zero.

# %%
mm = margin_map(FRICTION, "chord")
print(f"{mm.certified_fraction():.1%} of the attempted LMI certificates succeed within "
      f"{mm.slack:.0%} of the Riccati value")
margin_map_figure(mm)
plt.show()

# %% [markdown]
# Two features appear that the computation was not told about: a thin pale line across
# the map, and a cliff near 26 m/s.  Now compare them with what the proofs know: the
# zero set $\lambda_0(V)$ of the chord slope (50-digit enclosures) and the critical speed
# of the model's lateral block.

# %%
roots = np.array([(r.lo + r.hi) / 2 for r in (enclose_root(FRICTION, v) for v in mm.speeds)])
v_crit = float(critical_speed().value)
margin_map_figure(mm, roots, v_crit, title="margin map with the proved slope zero and "
                  "critical speed")
plt.show()
step = mm.slips[1] - mm.slips[0]
valley = mm.valley()
rows = ["| $V_x$ [m/s] | grid minimum at $\\lambda$ | $\\lambda_0(V)$ |", "|---|---|---|"]
rows += [f"| {v:4.1f} | {found:.4f} | {root:.4f} |"
         for v, found, root in list(zip(mm.speeds, valley, roots, strict=True))[::5]]
display(Markdown("\n".join(rows)))
within = bool(np.all(np.abs(valley - roots) <= step + 1e-12))
print("every column's minimum within one grid step of lambda0:", within)

# %% [markdown]
# * **The E = 0 curve.**  Every column's minimum sits within one grid step of
#   $\lambda_0(V)$.  On the curve all three chord slopes vanish, the $V_x$ row of $A_1$
#   is zero, and $V_x$ is an uncontrollable mode at $s = 0$: the margin is exactly 0
#   there (the workbench's margin-map tests solve the LMI at $\lambda_0$ for three speeds
#   and find $|\alpha^*| < 10^{-6}$, and one grid step either side $\alpha^* > 0.01$).
#   The dip is narrow: away from the curve the slope is large enough that the margin is
#   set by the torque budget instead, as the budget test below shows.
# * **The critical speed.**  The seed's vehicle oversteers ($C_fl_1 > C_rl_2$), so
#   straight running is unstable above $V_{crit}$ (printed below).  Within the budgets
#   the margin under $P \succeq I$ is then negative: gain-limited, not unstabilizable,
#   since a larger torque budget brings it back.  The seed's runs start at 30 m/s, above
#   $V_{crit}$ (ledger claim C3.critical_speed).

# %%
print(f"V_crit = {v_crit:.2f} m/s")

# %% [markdown]
# Which budget sets the margin: $\alpha^*$ with the steering or the torque budget doubled.

# %%
fn = braking_functions(FRICTION, "chord")
rows = ["| $V_x$ [m/s] | $\\alpha^*$ | steering budget ×2 | torque budgets ×2 |",
        "|---|---|---|---|"]
for speed in (15.0, 30.0):
    A_s, B_s = scaled_pair(fn, speed, 0.05)
    base = riccati_margin(A_s, B_s)
    steer = riccati_margin(A_s, B_s @ np.diag([2.0, 1, 1, 1]))
    torque = riccati_margin(A_s, B_s @ np.diag([1.0, 2, 2, 2]))
    rows.append(f"| {speed:4.1f} | {base:+.4f} | {steer:+.4f} | {torque:+.4f} |")
display(Markdown("\n".join(rows) + "\n\n(straight braking, every wheel at $\\lambda = 0.05$; "
                 "$\\alpha^*$ in 1/s)"))

# %% [markdown]
# The secant factorisation has no $E = 0$ curve (its slope is proved positive), so its
# map shows the cliff but no line:

# %%
sec = margin_map(FRICTION, "secant", speeds=mm.speeds[::2], slips=mm.slips[::2],
                 certify_every=0)
sec_min = float(sec.alpha[:, sec.speeds < v_crit].min())
chord_min = float(mm.alpha[:, mm.speeds < v_crit].min())
print(f"smallest margin below V_crit: secant {sec_min:.4f} 1/s, chord {chord_min:.4f} 1/s")

# %% [markdown]
# ## Appendix: root enclosures, counterexample states, solver counters

# %%
for friction, z in zero_sets.items():
    for r in z.roots:
        print(f"{friction}: V = {r.speed:9.5f}: lambda_0 = {r.digits}")
for c in chord.counterexamples:
    print(f"{c.family:11s} s = {c.eigenvalue:8.4f}: "
          + ", ".join(f"{k}={float(v):.6g}" for k, v in c.state.items()))
for cert in (chord, secant):
    print(f"{cert.sdc_force}: {cert.boxes} interval boxes, {cert.seconds:.1f} s")
print(f"margin map: {mm.alpha.size} grid points, {int(mm.attempted.sum())} LMI solves attempted")

# %% [markdown]
# ## Summary of the computed numbers

# %%
summary = {
    "$V_c$: chord slopes vanish at $\\lambda^*$": f"{V_c:.3f} m/s",
    "$V_{crit}$: straight running unstable above": f"{v_crit:.2f} m/s",
    "envelope share certified, chord / secant": f"{chord.fraction:.7f} / {secant.fraction:.7f}",
    "counterexamples, chord / secant": f"{len(chord.counterexamples)} / "
                                       f"{len(secant.counterexamples)}",
    "smallest margin below $V_{crit}$, chord / secant": f"{chord_min:.4f} / {sec_min:.4f} 1/s",
}
display(Markdown("| quantity | value |\n|---|---|\n"
                 + "\n".join(f"| {k} | {v} |" for k, v in summary.items())))

# %% [markdown]
# ## What a designer should take from this
#
# * **Deploy the secant SDC factorisation.**  Both factorisations are exact, but the chord
#   one (the seed's) has slopes that vanish on the braking path, at the target slip
#   itself at $V_c$ (summary), where the SDC pair is not even stabilizable; the secant
#   one is certified controllable on the whole envelope.
# * Do not rely on "controllable iff $\delta \ne 0$": with the $T_f$ column left out of
#   $M$ the determinant carries $\cos\delta$, so two nonzero slopes suffice at any
#   steering angle; the seed's $\delta = 0$ bracket is not the determinant.
# * Mind the critical speed $V_{crit}$ of the summary: the seed's vehicle oversteers, and
#   its runs start at 30 m/s, above it.  There the margin is limited by the torque
#   budget, not by the factorisation: size the brake torques (or reduce the initial
#   speed) before tuning Q and R.
