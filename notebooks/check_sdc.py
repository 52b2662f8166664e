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
# # Checking an SDC factorisation before it ships: `workbench check-sdc`
#
# **Claims computed here** (ledger ids; the report links each to this notebook):
# `C3.identity`, `C3.controllable`, `C3.stabilizable`.
#
# An SDRE controller for $\dot x = f(x) + B(x)u$ needs a factorisation
# $f(x) = A(x)x + b(x)$ and, at every state it will visit, a pair $(A(x), B(x))$ for
# which the Riccati equation has a stabilizing solution.  `workbench check-sdc FILE`
# checks that *before* deployment and answers, per property, **proved** (symbolically or
# by interval arithmetic over the whole domain), **refuted** (with a state you can plug
# in), **unknown** (with the reason) or **sampled** (the Riccati equation, which is only
# ever sampled).
#
# This tutorial writes a factorisation, checks it, reads the report, breaks it and
# repairs it.  Everything below calls the same functions as the command line.

# %%
import numpy as np

from vehicle_workbench.analysis.sdc import check_sdc, loads_sdc
from vehicle_workbench.proofs.controllability import (
    MatrixAtPoint,
    kalman_gap,
    uncontrollable_modes,
)

# %% [markdown]
# ## 1. Write a factorisation
#
# An inverted pendulum with a torque input, the angle $x_1$ measured from upright:
# $\dot x_1 = x_2$, $\dot x_2 = \frac{g}{l}\sin x_1 - c\,x_2 + u/(ml^2)$.  The usual SDC
# choice writes
# $\sin x_1 = \frac{\sin x_1}{x_1}\,x_1$: the quotient is removable at $x_1 = 0$, and the
# checker treats it so (a Taylor enclosure there, never a division by an interval that
# contains 0).  Expressions are parsed by walking Python's syntax tree over a whitelist;
# nothing in the file is ever evaluated.

# %%
PENDULUM = """
name = "inverted pendulum"
states = ["x1", "x2"]
inputs = ["u"]

[parameters]
g = 9.81
l = 0.5
m = 2.0
c = 0.4

[model]
f = ["x2", "g/l*sin(x1) - c*x2"]
B = [["0"], ["1/(m*l**2)"]]
A = [["0", "1"], ["g/l*sin(x1)/x1", "-c"]]

[domain]
x1 = [-3.0, 3.0]
x2 = [-6.0, 6.0]

[weights]
Q = [[10, 0], [0, 1]]
R = [[0.1]]
"""
model = loads_sdc(PENDULUM)
model.A  # noqa: B018

# %% [markdown]
# ## 2. Check it and read the report
#
# One line per property: its status, what stands behind it (the share of the domain
# certified, a counterexample, or samples), the time, and the detail (how it was
# established).  `print(report)` gives this text; `report.to_markdown()` and
# `report.to_json()` what `workbench check-sdc --markdown` and `--json` write.  The
# verdict is `pass` only when identity, stabilizability and detectability are proved and
# the Riccati equation held at every sample.

# %%
report = check_sdc(model, samples=32)
print(report)
assert report.verdict == "pass"

# %% [markdown]
# * `identity`: $A(x)x + b(x) - f(x)$ simplified to 0 (a proof, not a sample).
# * `controllability`: the Kalman matrix $[B, AB]$ has determinant $-1/(ml^2)^2$: a
#   constant, so the minor is nonzero everywhere.
# * `stabilizability` follows from controllability; `detectability` from $Q \succ 0$.
# * `riccati`: the CARE was solved at 33 Sobol states; the worst closed-loop margin and
#   where it occurs are reported.  Sampled is its best status, never proved.
#
# The JSON form (`--json FILE`) carries the same information for other tools:

# %%
print({p["name"]: p["status"] for p in report.as_dict()["properties"]})

# %% [markdown]
# ## 3. A factorisation that fails
#
# Now the torque acts through a linkage whose lever arm is $\cos x_1$:
# $B(x) = [0,\ \cos x_1/(ml^2)]^\top$.  The input loses all authority at
# $x_1 = \pm\pi/2$, inside the domain.

# %%
broken = loads_sdc(PENDULUM.replace('B = [["0"], ["1/(m*l**2)"]]',
                                    'B = [["0"], ["cos(x1)/(m*l**2)"]]'))
report = check_sdc(broken, samples=32)
print(report)
assert report.verdict == "fail" and report.exit_code == 1

# %% [markdown]
# With one input, $\det K = -\cos^2 x_1/(ml^2)^2$.  The checker factors it, and the
# branch and bound on the factor $\cos x_1$ finds two states, one unit in the last place
# apart, where arb proves opposite signs: by the intermediate value theorem a zero lies
# between them; bisected in arb to 50 digits, the reported state is within rounding of
# $x_1 = \pi/2$.  At that state $A$ has the eigenvalues of
# $\lambda^2 + c\lambda - \frac{g}{l}\frac{2}{\pi} = 0$, one of them positive, and the PBH
# test at 50 digits finds it uncontrollable: no SDRE can stabilise the pendulum there.
# `stabilizability` is refuted, and the verdict is `fail`.
#
# Every counterexample is a state you can plug in.  Replay it at the 50-digit state the
# test was made at (the floats are its rounding):

# %%
result = report["controllability"]
print("counterexample (floats):", result.counterexample)
print("tested at (50 digits):  ", result.exact_counterexample)
point = [result.exact_counterexample[name] for name in broken.names]
A = MatrixAtPoint(broken.A, broken.states)(point)
B = MatrixAtPoint(broken.B, broken.states)(point)
print("Kalman gap at 50 digits:", float(kalman_gap(A, B)))
for mode in uncontrollable_modes(A, B):
    print(mode.describe())
assert abs(abs(result.counterexample["x1"]) - np.pi / 2) < 1e-12

# %% [markdown]
# ## 4. Repair it
#
# Two honest repairs: restrict the operating domain to where the linkage works
# ($|x_1| \le 1.4 < \pi/2$), or actuate differently.  Restricting the domain:

# %%
repaired = loads_sdc(PENDULUM.replace('B = [["0"], ["1/(m*l**2)"]]',
                                      'B = [["0"], ["cos(x1)/(m*l**2)"]]')
                     .replace("x1 = [-3.0, 3.0]", "x1 = [-1.4, 1.4]"))
report = check_sdc(repaired, samples=32)
print(report)
assert report.verdict == "pass"

# %% [markdown]
# Now $\cos x_1 \ge \cos 1.4 > 0$ on the domain, and the branch and bound proves the
# factor's sign everywhere: controllability, hence stabilizability, is proved.
#
# ## 5. A wrong factorisation
#
# A typo in $A$ (here $\cos$ for $\sin$) is caught by the identity property, with the
# state and the residual at 50 digits:

# %%
typo = loads_sdc(PENDULUM.replace('"g/l*sin(x1)/x1", "-c"', '"g/l*cos(x1)/x1", "-c"'))
result = check_sdc(typo, samples=16)["identity"]
print(result.status, "-", result.detail)
assert result.status == "refuted"

# %% [markdown]
# ## 6. Not controllable, yet stabilizable: `unknown`
#
# Hang the same pendulum down ($\dot x_2 = -\frac{g}{l}\sin x_1 - c x_2 + \dots$).  The
# linkage still loses authority at $x_1 = \pm\pi/2$, but there the modes are damped
# oscillations, $\operatorname{Re}\lambda = -c/2 < 0$: the pair is stabilizable at that
# state.  The checker reports exactly that, and, since it cannot prove stabilizability on
# the whole set where controllability fails, says `unknown` rather than `proved`:

# %%
hanging = loads_sdc(PENDULUM.replace('B = [["0"], ["1/(m*l**2)"]]',
                                     'B = [["0"], ["cos(x1)/(m*l**2)"]]')
                    .replace('"g/l*sin(x1) - c*x2"', '"-g/l*sin(x1) - c*x2"')
                    .replace('"g/l*sin(x1)/x1", "-c"', '"-g/l*sin(x1)/x1", "-c"'))
report = check_sdc(hanging, samples=16)
print(report["stabilizability"].status, "-", report["stabilizability"].detail)
assert report.verdict == "unknown" and report.exit_code == 3

# %% [markdown]
# ## 7. The chapter-3 braking factorisations
#
# `analysis/sdc/examples/braking_chord.sdc.toml` and `braking_secant.sdc.toml` are the seed's
# antilock-braking model (chapter 3 of the seed) written as a user would write
# them.  The chord factorisation's slopes $E_\alpha$ vanish on the far side of the
# friction peak; where all three do (and the steering and yaw rate satisfy one more
# equation), the $V_x$ mode $\lambda = 0$ is uncontrollable, so the pair is not even
# stabilizable there.  The secant slopes $\mu/\lambda$ never vanish, and one maximal
# minor of $[B, AB]$ proves controllability on the whole envelope.  From the command line:
#
# ```
# workbench check-sdc analysis/sdc/examples/braking_secant.sdc.toml   # exit 0: pass
# workbench check-sdc analysis/sdc/examples/braking_chord.sdc.toml    # exit 1: fail
# ```

# %%
from vehicle_workbench.analysis.notebooks import NOTEBOOK_DIR  # noqa: E402
from vehicle_workbench.analysis.sdc import load_sdc  # noqa: E402

examples = NOTEBOOK_DIR.parent / "analysis" / "sdc" / "examples"
for name in ("braking_secant", "braking_chord"):
    rep = check_sdc(load_sdc(examples / f"{name}.sdc.toml"), samples=16, max_boxes=6000)
    print(f"{name}: verdict {rep.verdict}; " + ", ".join(
        f"{p.name} {p.status}" for p in rep.properties))

# %% [markdown]
# ## 8. What the certificate covers: a picture of the domain
#
# A pair whose Kalman determinant has a zero curve inside the box:
# $A(x) = \begin{pmatrix} 0 & g(x) \\ 0 & 0 \end{pmatrix}$, $B = e_2$, with
# $g(x) = x_1 - x_2^2 + \tfrac15$, so $\det[B, AB] = -g(x)$.  The branch and bound proves
# the sign of $g$ box by box; where $g = 0$ the matrix $A$ is $0$ and the mode
# $\lambda = 0$ is uncontrollable, so the pair is not stabilizable there and the checker
# refutes it at a concrete state.  The figure shows the boxes proved positive and
# negative, the undecided slivers along the curve, and the refuting state.

# %%
import matplotlib.pyplot as plt  # noqa: E402
import sympy as sp  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from vehicle_workbench.proofs.intervals import certify_sign  # noqa: E402

curve = loads_sdc("""
name = "zero_curve"
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["(x1 - x2**2 + 1/5)*x2", "0"]
B = [["0"], ["1"]]
A = [["0", "x1 - x2**2 + 1/5"], ["0", "0"]]
[domain]
x1 = [-1.0, 1.0]
x2 = [-1.0, 1.0]
""")
curve_report = check_sdc(curve, samples=16, max_boxes=4000)
x1, x2 = curve.states
cert = certify_sign(x1 - x2**2 + sp.Rational(1, 5), (x1, x2), [(-1.0, 1.0), (-1.0, 1.0)],
                    max_boxes=1500)
fig, ax = plt.subplots(figsize=(6.4, 5.2), dpi=110, layout="constrained")
colours = {1: "tab:blue", -1: "tab:red"}
for box, sign in cert.proved_boxes:
    ax.add_patch(Rectangle((box.lows[0], box.lows[1]), box.highs[0] - box.lows[0],
                           box.highs[1] - box.lows[1], facecolor=colours[sign], alpha=0.35,
                           edgecolor="white", linewidth=0.3))
for box in cert.undecided:
    ax.add_patch(Rectangle((box.lows[0], box.lows[1]), box.highs[0] - box.lows[0],
                           box.highs[1] - box.lows[1], facecolor="0.6", edgecolor="none"))
t = np.linspace(-1, 1, 400)
ax.plot(t**2 - 0.2, t, "k--", linewidth=1, label=r"$g(x) = 0$: $\det[B, AB] = 0$")
refuted = curve_report["stabilizability"]
if refuted.counterexample:
    ax.plot(refuted.counterexample["x1"], refuted.counterexample["x2"], "k*",
            markersize=14, label="refuting state (replayed at 50 digits)")
ax.add_patch(Rectangle((0, 0), 0, 0, facecolor="tab:blue", alpha=0.35, label="proved g > 0"))
ax.add_patch(Rectangle((0, 0), 0, 0, facecolor="tab:red", alpha=0.35, label="proved g < 0"))
ax.add_patch(Rectangle((0, 0), 0, 0, facecolor="0.6", label="undecided"))
ax.set(xlim=(-1, 1), ylim=(-1, 1), xlabel=r"$x_1$ [state units]",
       ylabel=r"$x_2$ [state units]",
       title=f"sign certificate of det K: {len(cert.proved_boxes)} proved boxes, "
             f"{cert.boxes} evaluated")
ax.legend(loc="lower left", fontsize=8)
print(f"verdict {curve_report.verdict}; stabilizability {refuted.status}: {refuted.detail}")

# %% [markdown]
# ## What a designer should take from this
#
# * Run the checker on every new factorisation before it ships, and keep the files under
#   test: `pytest models/` collects every `*.sdc.toml` and fails on a refutation, printing
#   the state and its 50-digit replay.
# * A **proved** controllability on the whole box is what an SDRE needs; a refutation is a
#   state to plug in, and the fix is in the factorisation, not the controller: move terms
#   between $A(x)$ and $b(x)$, or use a factorisation whose slopes cannot vanish (the
#   braking secant form instead of the chord form).
# * A refuted controllability with a proved stabilizability is acceptable (the lost modes
#   are stable); a refuted stabilizability is not, whatever the Riccati samples say.
# * `riccati` is only ever **sampled**: it tells where the SDRE gain is computable, not
#   that the closed loop is stable between samples.
