r"""Figures of chapter 4, in the layout of the seed's Figs. 4.1-4.5 and its multi-fault cases.

Each function returns a matplotlib figure in the house style of
:mod:`analysis.figure_style`; the checks save them into the report with
:meth:`analysis.ledger.CheckContext.save_figure`, the notebooks show them.

**Figure numbers.**  Titles follow the seed's captions.  Its body text of §4.3.1 refers
to the same figures differently: "Figs. 1(c) and 1(d)" are Fig. 4.2(c), (d), and
"Fig. 4" (the sliding variables) is Fig. 4.5.  The seed names the two- and three-fault
cases ("Figs. 4.2-4.13") but shows no figures for them; :func:`fig_multi_fault` is the
workbench's.

**Captions.**  Next to each figure function ``fig_X`` stands ``caption_X`` with the same
inputs: one to three sentences saying what to see in the figure, every number taken from
the data the figure draws and every verdict word ("within", "exceeds", "coincide")
derived from it, so the caption stays true for any runs passed in.  The report (the
checks pass ``(path, caption)`` pairs) and the notebooks (``display(Markdown(...))``)
print the same caption under the same figure.

**Digits.**  A caption describes the nominal run, yet it reads the same on every
machine: every number measured on a simulated run is printed by :func:`_sim`, to 3
significant digits (a percentage of simulated quantities to 2), the digits the ledger's
perturbation family leaves alone (another BLAS kernel, another CARE backend, a finer
integration: :mod:`analysis.ledger.perturbation`), so a caption's "24.5 m/s" is the
ledger's ``RSMC=24.5``.  Numbers the seed prints are quoted from the claims table as
printed; inputs (the fault time, ρ, ε, the alarm threshold) as given; the certified bound
of (4.26) keeps 4 decimals; every verdict word is decided on the unrounded numbers.

Traces that coincide are drawn with different line styles and markers, and the figure
says which coincide (:func:`_coincidence`): e.g. :math:`T_1` lies under :math:`T_3` and
:math:`T_2` under :math:`T_4` while the car runs straight, because (4.24) distributes the
yaw moment in proportion to :math:`g_i` and :math:`g_1 = g_3`, :math:`g_2 = g_4` there.
"""
from __future__ import annotations

import math

import numpy as np

from vehicle_workbench.analysis.figure_style import (
    figure,
    figure_legend,
    hline,
    legend,
    pm_lines,
    symlog_y,
    vline,
)
from vehicle_workbench.analysis.ledger import agrees
from vehicle_workbench.analysis.yaw.figure_data import SlidingMargin, seed_beta_bound
from vehicle_workbench.analysis.yaw.sim_claims import (
    SETTLE,
    TRACKING_SHARE,
    max_abs_error,
    tracking,
    tracking_limit,
)
from vehicle_workbench.sim.yaw.closed_loop import ALARM_THRESHOLD, STEERING_CORNERS
from vehicle_workbench.sim.yaw.rsmc_control import seed_gains
from vehicle_workbench.sim.yaw.run import YawRun

__all__ = ["fig_4_1_vehicle", "fig_4_2", "fig_4_3", "fig_4_4_residuals", "fig_4_4_torques",
           "fig_4_5", "fig_beta_linear", "fig_multi_fault", "fig_calibration",
           "fig_sensitivity", "fig_gain_zero_set", "fig_sliding_margin", "fig_beta_bound",
           "caption_4_2", "caption_4_3", "caption_4_4_residuals", "caption_4_4_torques",
           "caption_4_5", "caption_beta_linear", "caption_multi_fault", "caption_calibration",
           "caption_sensitivity", "caption_gain_zero_set", "caption_sliding_margin",
           "caption_beta_bound", "BODY_NUMBER"]

_STYLE = {"RSMC": "-", "SMC": "--"}
_WHEEL_STYLE = (("tab:blue", "-", "o"), ("tab:orange", "--", "s"), ("tab:green", "-.", "^"),
                ("tab:red", ":", "v"))
#: seed caption -> how the body text of §4.3.1 refers to it
BODY_NUMBER = {"4.2": "1(a)-(d)", "4.5": "4"}


def _plt():
    import matplotlib
    if "inline" not in matplotlib.get_backend():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _title(number: str, text: str) -> str:
    body = BODY_NUMBER.get(number)
    note = f" (the seed's body text calls it Fig. {body})" if body else ""
    return f"Fig. {number}: {text}{note}"


def _grid(nrows=2, ncols=2, title="", height=3.0, width=11):
    _plt()
    fig, axes = figure(nrows, ncols, figsize=(width, height * nrows))
    fig.suptitle(title, fontsize=10)
    for ax in axes.flat:
        ax.set_xlabel("t [s]")
    return fig, axes


def _both(ax, runs, values, label, ylabel):
    for run in runs:
        ax.plot(run.t, values(run), _STYLE[run.config.scheme], lw=0.9,
                label=f"{label} {run.config.scheme}")
    ax.set_ylabel(ylabel)


def _faults(ax, run: YawRun, with_alarms: bool = True) -> None:
    """Vertical lines at the fault onsets (and the run's alarms), in the legend."""
    for f in run.scenario.faults:
        vline(ax, f.time, f"fault of T{f.wheel} at {f.time:g} s", color="0.4", ls="-.",
              lw=0.6)
    if with_alarms:
        for wheel, t in sorted(run.alarms.items()):
            vline(ax, t, f"alarm {wheel} ({run.config.scheme}) at {t:.4f} s", color="0.6",
                  ls=(0, (1, 3)), lw=0.8)


def _coinciding(traces: dict[str, np.ndarray], rel_tol: float = 0.03, mask=None
                ) -> list[tuple[list[str], float]]:
    """Groups of traces within ``rel_tol`` of the largest |value| of each other (``mask``
    selects the samples compared): ``(names, max difference)`` per group of two or more."""
    arrays = {k: np.asarray(v, dtype=float)[mask] if mask is not None else
              np.asarray(v, dtype=float) for k, v in traces.items()}
    scale = max((np.nanmax(np.abs(v)) for v in arrays.values() if v.size), default=0.0)
    left, groups = list(arrays), []
    while left:
        head = left.pop(0)
        group = [k for k in left if arrays[k].size and
                 np.nanmax(np.abs(arrays[k] - arrays[head])) <= rel_tol * max(scale, 1e-300)]
        if not group:
            continue
        left = [k for k in left if k not in group]
        diff = max(float(np.nanmax(np.abs(arrays[k] - arrays[head]))) for k in group)
        groups.append(([head, *group], diff))
    return groups


def _coincidence(ax, traces: dict[str, np.ndarray], unit: str, rel_tol: float = 0.03,
                 mask=None) -> list[str]:
    """Add a legend note for every group of :func:`_coinciding` traces; returns the notes."""
    notes = [f"{_names(names)} coincide\n(max diff. {diff:.3g} {unit})"
             for names, diff in _coinciding(traces, rel_tol, mask)]
    for note in notes:
        ax.plot([], [], ls="none", label=note)
    return notes


def _names(names: list[str]) -> str:
    """``r1 RSMC, r2 RSMC, r1 SMC`` -> ``r1, r2 (RSMC, SMC)`` when names are 'base tag'."""
    parts = [n.rsplit(" ", 1) for n in names]
    if all(len(p) == 2 for p in parts):
        bases = list(dict.fromkeys(p[0] for p in parts))
        tags = list(dict.fromkeys(p[1] for p in parts))
        if len(bases) * len(tags) == len(names):
            return ", ".join(bases) + f" ({', '.join(tags)})"
    return ", ".join(names[:-1]) + f" and {names[-1]}"


def _wheel_lines(ax, t, values, names, n_marks: int = 14):
    """One line per wheel: colour, dash and marker differ, markers staggered so that
    coinciding traces stay visible."""
    every = max(1, len(t) // n_marks)
    for i in range(values.shape[1]):
        colour, ls, marker = _WHEEL_STYLE[i % 4]
        ax.plot(t, values[:, i], color=colour, ls=ls, marker=marker, ms=3.5, lw=0.9,
                markevery=(i * every // 4, every), label=names[i])


def _outside(ax, **kwargs):
    """The legend to the right of the axes (busy panels)."""
    return legend(ax, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, **kwargs)


# --- caption helpers: every number a caption prints comes from the drawn data ----------

def _sim(value: float, digits: int = 3) -> str:
    """A number measured on a simulated run as a caption prints it: ``digits`` significant
    digits (3; 2 for a percentage), no exponent below a million, a true minus sign.

    >>> _sim(24.5354), _sim(2.50757), _sim(-0.000557213), _sim(413.6), _sim(1186.2)
    ('24.5', '2.51', '−0.000557', '414', '1190')
    >>> _sim(2.62), _sim(1.0), _sim(7.6148, 2), _sim(0.0032 * 100, 2), _sim(0.0)
    ('2.62', '1', '7.6', '0.32', '0')
    """
    if not math.isfinite(value):
        return f"{value:g}".replace("-", "−")
    text = f"{abs(value):.{digits}g}"
    if "e+" in text and abs(value) < 1e6:  # 1.19e+03 reads 1190
        text = f"{float(text):.0f}"
    return ("−" if value < 0 else "") + text


def _peak(t: np.ndarray, values: np.ndarray, mask=None) -> tuple[float, float]:
    """``(max |values|, the time of it)``, over ``mask`` when given (NaN, NaN if empty);
    ``values`` of shape (n,) or (n, k) (the largest over the columns)."""
    t, values = np.asarray(t, dtype=float), np.asarray(values, dtype=float)
    if mask is not None:
        t, values = t[mask], values[mask]
    if not values.size:
        return float("nan"), float("nan")
    values = values.reshape(len(t), -1)
    i, k = np.unravel_index(int(np.nanargmax(np.abs(values))), values.shape)
    return float(abs(values[i, k])), float(t[i])


def _on(run: YawRun, values: np.ndarray, other: YawRun) -> np.ndarray:
    """``values`` of ``other`` on the time grid of ``run`` (interpolated when the grids differ)."""
    if other.t.shape == run.t.shape and np.array_equal(other.t, run.t):
        return np.asarray(values, dtype=float)
    return np.interp(run.t, other.t, values)


def _first_difference(R: YawRun, S: YawRun, values, rel_tol: float = 1e-9) -> float | None:
    """The first time the traces ``values(run)`` of R and S differ by more than ``rel_tol``
    of their largest |value| (a 2-D trace: any column); None if they never do."""
    a = np.asarray(values(R), dtype=float).reshape(len(R.t), -1)
    b = np.asarray(values(S), dtype=float).reshape(len(S.t), -1)
    b = np.column_stack([_on(R, b[:, k], S) for k in range(b.shape[1])])
    scale = max(float(np.nanmax(np.abs(a))), float(np.nanmax(np.abs(b))), 1e-300)
    apart = (np.abs(a - b) > rel_tol * scale).any(axis=1)
    return float(R.t[int(np.argmax(apart))]) if apart.any() else None


def _first_alarm(run: YawRun) -> float | None:
    return min(run.alarms.values(), default=None)


def _fault_words(run: YawRun) -> str:
    """``the outage of T4 at 2.5 s`` (or the faults' own descriptions), ``no fault``."""
    faults = run.scenario.faults
    if not faults:
        return "no fault"
    if all(f.factor == 0 for f in faults):
        return "the outage of " + _and([f"T{f.wheel} at {f.time:g} s" for f in faults])
    return _and([f.describe() for f in faults])


def _and(items: list[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + f" and {items[-1]}"


def _coincide_until(R: YawRun, S: YawRun, values, what: str) -> str:
    """``the two schemes' {what} coincide until the first alarm at 2.51 s`` (from the data)."""
    split, alarm = _first_difference(R, S, values), _first_alarm(R)
    if split is None:
        return f"the {what} of the two schemes coincide throughout"
    if alarm is not None and split >= alarm:
        return f"the {what} of the two schemes coincide until the first alarm at {_sim(alarm)} s"
    return f"the {what} of the two schemes coincide until t = {_sim(split)} s"


def _stopped_words(*runs: YawRun | None) -> str:
    """`` (the SMC run stopped at 7.1 s: ...)`` for runs that did not reach their end."""
    notes = [f"the {r.config.scheme} run stopped at {_sim(r.stop.t)} s ({r.stop.kind})"
             for r in runs if r is not None and not r.stop.ok]
    return f" ({'; '.join(notes)})" if notes else ""


def _span(values) -> str:
    """``24.3-25.3`` (or one number when all print alike; a negative end reads ``−``)."""
    lo, hi = _sim(min(values)), _sim(max(values))
    return lo if lo == hi else f"{lo}-{hi}"


def fig_4_1_vehicle():
    """Fig. 4.1: the four-wheeled vehicle, top view, wheel numbering and sign conventions.

    Wheels 1-4 are front-right, front-left, rear-right, rear-left as seen from the driver;
    the front wheels steer by δ; β is the angle from the body axis to the velocity V; γ
    is positive counter-clockwise (to the left); the lateral offsets of (4.3) are
    l_x = (−l_t, l_t, −l_t, l_t), the longitudinal ones l_y = (l_f, l_f, −l_r, −l_r);
    T_i > 0 brakes, λ_i > 0 under braking."""
    from matplotlib.patches import Arc, FancyArrowPatch, FancyBboxPatch, Rectangle
    from matplotlib.transforms import Affine2D

    _plt()
    fig, axes = figure(1, 1, figsize=(7.5, 6.6))
    ax = axes[0, 0]
    lf, lr, lt = 1.25, 1.25, 0.8
    delta = np.deg2rad(14)
    ax.add_patch(FancyBboxPatch((-lt + 0.15, -lr - 0.45), 2 * (lt - 0.15), lf + lr + 0.9,
                                boxstyle="round,pad=0.05,rounding_size=0.3", fc="0.93",
                                ec="0.3", lw=1.0))
    wheels = {1: (lt, lf, "front-right"), 2: (-lt, lf, "front-left"),
              3: (lt, -lr, "rear-right"), 4: (-lt, -lr, "rear-left")}
    for i, (x, y, name) in wheels.items():
        angle = np.rad2deg(delta) if y > 0 else 0.0
        patch = Rectangle((x - 0.11, y - 0.3), 0.22, 0.6, fc="0.2", ec="k")
        patch.set_transform(Affine2D().rotate_deg_around(x, y, angle) + ax.transData)
        ax.add_patch(patch)
        side = 1 if x > 0 else -1
        ax.annotate(f"{i}: {name}\n$l_{{x{i}}} = {'-' if x > 0 else '+'}l_t$, "
                    f"$l_{{y{i}}} = {'+l_f' if y > 0 else '-l_r'}$",
                    (x + side * 0.28, y), ha="left" if side > 0 else "right", va="center",
                    fontsize=8)
        heading = np.array([-np.sin(delta), np.cos(delta)]) if y > 0 else np.array([0.0, 1.0])
        ax.add_patch(FancyArrowPatch((x, y), (x - 0.55 * heading[0], y - 0.55 * heading[1]),
                                     arrowstyle="-|>", mutation_scale=9, color="tab:red",
                                     lw=1.0))
    ax.annotate(r"$f_{x1}$ (braking, $T_1 > 0$)", (lt + 0.1, lf - 0.65), color="tab:red",
                fontsize=8)
    # steering angle of wheel 2
    ax.plot([-lt, -lt], [lf, lf + 0.75], color="0.5", lw=0.6, ls="--")
    ax.add_patch(Arc((-lt, lf), 1.2, 1.2, theta1=90, theta2=90 + np.rad2deg(delta),
                     color="tab:purple"))
    ax.annotate(r"$\delta$", (-lt - 0.22, lf + 0.66), color="tab:purple", fontsize=10)
    # CG, body axis, velocity and side slip
    beta = np.deg2rad(12)
    ax.plot(0, 0, "ko", ms=5)
    ax.annotate("CG", (0.08, -0.18), fontsize=9)
    ax.add_patch(FancyArrowPatch((0, 0), (0, 1.0), arrowstyle="-|>", mutation_scale=10,
                                 color="0.3", lw=1.0, ls="--"))
    ax.add_patch(FancyArrowPatch((0, 0), (-1.0 * np.sin(beta), 1.0 * np.cos(beta)),
                                 arrowstyle="-|>", mutation_scale=12, color="tab:blue", lw=1.6))
    ax.annotate("V", (-0.3, 1.02), color="tab:blue", fontsize=11)
    ax.add_patch(Arc((0, 0), 1.3, 1.3, theta1=90, theta2=90 + np.rad2deg(beta),
                     color="tab:blue"))
    ax.annotate(r"$\beta$", (-0.24, 0.5), color="tab:blue", fontsize=10)
    ax.add_patch(Arc((0, 0), 0.9, 0.9, theta1=200, theta2=340, color="tab:green", lw=1.2))
    ax.add_patch(FancyArrowPatch((0.42, -0.15), (0.45, -0.02), arrowstyle="-|>",
                                 mutation_scale=10, color="tab:green"))
    ax.annotate(r"$\gamma > 0$ (counter-clockwise)", (0.15, -0.62), color="tab:green",
                fontsize=8)
    # dimensions
    for (x0, y0), (x1, y1), text, pos in (((-2.75, 0), (-2.75, lf), "$l_f$", (-2.95, lf / 2)),
                                         ((-2.75, 0), (-2.75, -lr), "$l_r$", (-2.95, -lr / 2)),
                                         ((0, -2.0), (lt, -2.0), "$l_t$", (lt / 2, -2.2))):
        ax.add_patch(FancyArrowPatch((x0, y0), (x1, y1), arrowstyle="<->", mutation_scale=8,
                                     color="0.3", lw=0.8))
        ax.annotate(text, pos, ha="center", va="center", fontsize=10)
    ax.annotate("forward", (0.05, 2.0), fontsize=8, color="0.3")
    ax.add_patch(FancyArrowPatch((0, 1.6), (0, 2.2), arrowstyle="-|>", mutation_scale=10,
                                 color="0.3"))
    ax.annotate("$T_i > 0$ brakes; $\\lambda_i > 0$ braking, $< 0$ driving (4.6)\n"
                "$\\delta_1 = \\delta_2 = \\delta$, $\\delta_3 = \\delta_4 = 0$; "
                "$\\delta, \\beta, \\gamma > 0$ to the left", (-3.1, -2.4), fontsize=7.5,
                va="bottom", color="0.2")
    ax.set_xlim(-3.2, 3.2)
    ax.set_ylim(-2.5, 2.5)
    ax.set_aspect("equal")
    ax.set_xlabel("lateral position, to the driver's right [m] (seed: $l_x$ positive to "
                  "the left)")
    ax.set_ylabel("longitudinal position, forward [m]")
    ax.set_title("Fig. 4.1: four-wheeled vehicle model (top view, drawn to the seed's "
                 "$l_f = l_r = 1.25$ m, $l_t = 0.8$ m)", fontsize=9)
    return fig


def fig_4_2(R: YawRun, S: YawRun, bound: float):
    """(a) V, (b) β with the bound of (4.26), (c) γ and γd, (d) e = γ − γd."""
    fig, ax = _grid(title=_title("4.2", "one fault (T4 = 0 from 2.5 s)")
                    + "\nRSMC and SMC coincide until the first alarm: both run (4.24) "
                    "with all four wheels")
    _both(ax[0, 0], (R, S), lambda r: r.V, "V", "V [m/s]")
    _both(ax[0, 1], (R, S), lambda r: r.beta, r"$\beta$", r"$\beta$ [rad]")
    pm_lines(ax[0, 1], bound, rf"bound of (4.26): $\pm${bound:.4f} rad")
    _both(ax[1, 0], (R, S), lambda r: r.gamma, r"$\gamma$", r"$\gamma$ [rad/s]")
    ax[1, 0].plot(R.t, R.gamma_d, "k:", lw=0.8, label=r"$\gamma_d$ (RSMC run)")
    _both(ax[1, 1], (R, S), lambda r: r.signals["e"], "e", r"$e = \gamma - \gamma_d$ [rad/s]")
    for a, letter in zip(ax.flat, "abcd", strict=False):
        _faults(a, R, with_alarms=False)
        a.set_title(f"({letter})", fontsize=9, loc="left")
        legend(a)
    return fig


def _within(value: float, bound: float) -> str:
    return "within" if value <= bound else "beyond"


def caption_4_2(R: YawRun, S: YawRun, bound: float) -> str:
    """What to see in :func:`fig_4_2`: the speeds at 10 s, |β| against the bound, the
    tracking error after the first fault (same inputs as the figure)."""
    t0 = min((f.time for f in R.scenario.faults), default=float(R.t[0]))
    V_R, V_S = R.final("V"), S.final("V")
    harder = ("the SMC brakes the car harder" if V_S < V_R else
              "the RSMC brakes the car harder" if V_R < V_S else "both end at the same speed")
    b_R, t_R = _peak(R.t, R.beta)
    b_S, t_S = _peak(S.t, S.beta)
    e_R, e_S = max_abs_error(R, t0), max_abs_error(S, t0)
    limit = tracking_limit(R)
    after = "after the fault" if R.scenario.faults else "from the start"
    return (f"With {_fault_words(R)}, (a) {_coincide_until(R, S, lambda r: r.V, 'speeds')}"
            f"; at 10 s the RSMC runs at V = {_sim(V_R)} m/s and the SMC at {_sim(V_S)} m/s, "
            f"so {harder}{_stopped_words(R, S)}. (b) |β| peaks at {_sim(b_R)} rad at "
            f"{_sim(t_R)} s for the RSMC and at {_sim(b_S)} rad at {_sim(t_S)} s for the SMC, "
            + ("both within" if max(b_R, b_S) <= bound else
               "both beyond" if min(b_R, b_S) > bound else
               f"the {'RSMC' if b_R <= bound else 'SMC'} within and the "
               f"{'SMC' if b_R <= bound else 'RSMC'} beyond")
            + f" the bound ±{bound:.4f} of (4.26). (c, d) {after.capitalize()} max|e| is "
            f"{_sim(e_R)} rad/s for the RSMC and {_sim(e_S)} rad/s for the SMC, against "
            f"{TRACKING_SHARE:g} max|γd| = {_sim(limit)} rad/s: the RSMC is "
            f"{_within(e_R, limit)} it, the SMC {_within(e_S, limit)}.")


def fig_4_3(R: YawRun, S: YawRun):
    """Wheel speeds ω1..ω4."""
    fig, ax = _grid(title="Fig. 4.3: wheel speeds (RSMC and SMC coincide until the first "
                    "alarm)")
    for i, a in enumerate(ax.flat):
        _both(a, (R, S), lambda r, i=i: r.omega[:, i], rf"$\omega_{i + 1}$",
              rf"$\omega_{i + 1}$ [rad/s]")
        _faults(a, R, with_alarms=False)
        legend(a)
    return fig


def caption_4_3(R: YawRun, S: YawRun) -> str:
    """What to see in :func:`fig_4_3`: where the schemes' wheel speeds part and where they
    end (same inputs as the figure)."""
    end_R, end_S = R.omega[-1], S.omega[-1]
    lower = ("the SMC's wheels end slower, as its car does" if end_S.max() < end_R.min() else
             "the RSMC's wheels end slower, as its car does" if end_R.max() < end_S.min() else
             "neither scheme's wheels end uniformly slower")
    return (f"Wheel speeds with {_fault_words(R)}: "
            f"{_coincide_until(R, S, lambda r: r.omega, 'wheel speeds')}. At 10 s the RSMC's "
            f"ω_i are {_span(end_R)} rad/s and the SMC's {_span(end_S)} rad/s (V = "
            f"{_sim(R.final('V'))} against {_sim(S.final('V'))} m/s): {lower}"
            f"{_stopped_words(R, S)}.")


def fig_4_4_residuals(R: YawRun, S: YawRun):
    """(a) residuals r_i, (b) alarms, both schemes."""
    fig, ax = _grid(1, 2, "Fig. 4.4(a, b): residuals and alarms", height=4.0, width=15)
    for run in (R, S):
        for i in range(4):
            colour = _WHEEL_STYLE[i][0]
            ax[0, 0].plot(run.t, run.signals[f"r_{i + 1}"], _STYLE[run.config.scheme],
                          color=colour, lw=0.9, label=f"$r_{i + 1}$ {run.config.scheme}")
            ax[0, 1].plot(run.t, run.alarm_signal(i + 1) + 0.03 * i, _STYLE[run.config.scheme],
                          color=colour, lw=0.9,
                          label=f"alarm {i + 1} {run.config.scheme} (+{0.03 * i:.2f})")
    pm_lines(ax[0, 0], 1.0, r"alarm threshold $|r_i| = 1$ rad/s")
    _coincidence(ax[0, 0], {f"r{i} {run.config.scheme}": run.signals[f"r_{i}"]
                            for run in (R, S) for i in (1, 2, 3, 4)}, "rad/s", rel_tol=1e-3)
    if all(np.array_equal(R.alarm_signal(i), S.alarm_signal(i)) for i in (1, 2, 3, 4)):
        ax[0, 1].plot([], [], ls="none", label="RSMC and SMC alarms coincide")
    ax[0, 0].set_ylabel("$r_i = \\omega_i - \\zeta_i$ [rad/s]")
    ax[0, 1].set_ylabel("alarm [0/1] (offset by 0.03 per wheel)")
    _outside(ax[0, 0])
    _outside(ax[0, 1])
    return fig


def caption_4_4_residuals(R: YawRun, S: YawRun) -> str:
    """What to see in :func:`fig_4_4_residuals`: when each faulty wheel's residual crosses
    the threshold, false alarms, and each residual's course after the alarm."""
    faults = R.scenario.faults
    if not faults:
        def raised(run: YawRun) -> str:
            return _and([f"wheel {w} at {_sim(t)} s" for w, t in sorted(run.alarms.items())]
                        ) or "none"

        return (f"Residuals and alarms without a fault: max|r_i| = "
                f"{_sim(max(_peak(r.t, r.wheels('r'))[0] for r in (R, S)))} rad/s, alarms "
                f"{raised(R)} (RSMC), {raised(S)} (SMC).")
    alarms, after = [], []
    for f in faults:
        t_R, t_S = R.alarms.get(f.wheel), S.alarms.get(f.wheel)
        if t_R is None:
            alarms.append(f"r{f.wheel} of the RSMC never crosses it")
            continue
        same = "in both schemes" if t_S == t_R else (
            "not in the SMC" if t_S is None else f"the SMC's at {_sim(t_S)} s")
        alarms.append(f"r{f.wheel} crosses it at {_sim(t_R)} s, {_sim(1e3 * (t_R - f.time))} "
                      f"ms after T{f.wheel} fails ({same})")
        r_R, r_S = R.signals[f"r_{f.wheel}"], S.signals[f"r_{f.wheel}"]
        peak_S, t_peak_S = _peak(S.t, r_S, S.t >= t_R)
        cut = _peak(R.t, R.signals[f"T_cmd_{f.wheel}"], R.t > t_R)[0] == 0
        kept = _peak(S.t, S.signals[f"T_cmd_{f.wheel}"], S.t > t_R)[0] > 0
        after.append(f"the RSMC {'stops commanding' if cut else 'still commands'} T{f.wheel} and "
                     f"its r{f.wheel} is {_sim(r_R[-1])} rad/s at 10 s, while the SMC "
                     f"{'keeps commanding' if kept else 'stops commanding'} it and its "
                     f"|r{f.wheel}| reaches {_sim(peak_S)} rad/s at {_sim(t_peak_S)} s")
    faulty = {f.wheel for f in faults}
    false = sorted({w for run in (R, S) for w in run.alarms if w not in faulty})
    return (f"Residuals r_i = ω_i − ζ_i against the alarm threshold |r_i| = "
            f"{ALARM_THRESHOLD:g} rad/s: {_and(alarms)}; false alarms: "
            + (", ".join(f"wheel {w}" for w in false) if false else "none")
            + (". After the alarm " + _and(after) if after else "")
            + f"{_stopped_words(R, S)}.")


def fig_4_4_torques(R: YawRun, S: YawRun):
    """(c) commanded torques of the RSMC, (d) of the SMC."""
    fig, ax = _grid(1, 2, "Fig. 4.4(c, d): commanded torques", height=4.0, width=15)
    for a, run in zip(ax[0], (R, S), strict=False):
        T = run.wheels("T_cmd")
        _wheel_lines(a, run.t, T, [f"$T_{i + 1}$" for i in range(4)])
        first = min((f.time for f in run.scenario.faults), default=np.inf)
        _coincidence(a, {"T1": T[:, 0], "T3": T[:, 2]}, "N m", mask=run.t < first)
        _coincidence(a, {"T2": T[:, 1], "T4": T[:, 3]}, "N m", mask=run.t < first)
        _faults(a, run)
        a.set_title(f"{run.config.scheme} (coincidence checked before the first fault)",
                    fontsize=9)
        a.set_ylabel("commanded T [N m] (> 0 brakes)")
        _outside(a)
    return fig


def caption_4_4_torques(R: YawRun, S: YawRun) -> str:
    """What to see in :func:`fig_4_4_torques`: the pairs that coincide before the first
    fault, the failed wheel's command after the alarm, and the commands after the
    manoeuvre (the windows of C4.sim.controls_after_5)."""
    first = min((f.time for f in R.scenario.faults), default=np.inf)
    before = R.t < first
    T_R, T_S = R.wheels("T_cmd"), S.wheels("T_cmd")
    pairs = [f"{names[0]} with {_and(names[1:])} (within {_sim(diff)} N m)"
             for pair in ({"T1": T_R[:, 0], "T3": T_R[:, 2]}, {"T2": T_R[:, 1], "T4": T_R[:, 3]})
             for names, diff in _coinciding(pair, mask=before)]
    peak, t_peak = _peak(R.t, T_R, before)
    corner = next((c for c in STEERING_CORNERS if abs(t_peak - c) <= SETTLE), None)
    alike = _coincide_until(R, S, lambda r: r.wheels("T_cmd"), "commands")
    opening = (f"Before {'the first fault' if np.isfinite(first) else 'the end'} "
               + ("the RSMC's " + " and ".join(pairs).replace(" with ", " coincides with ", 1)
                  if pairs else "no torque pair of the RSMC coincides")
               + f", and {alike}; the largest command is {_sim(peak)} N m at {_sim(t_peak)} s"
               + (f" (the steering corner at {corner:g} s)" if corner is not None else "")
               + ".")
    middle = []
    for f in R.scenario.faults:
        t_a = R.alarms.get(f.wheel)
        if t_a is None:
            continue
        k = f.wheel - 1
        cut_R, _ = _peak(R.t, T_R[:, k], R.t > t_a)
        kept_S, _ = _peak(S.t, T_S[:, k], S.t > t_a)
        middle.append(f"after the alarm at {_sim(t_a)} s the RSMC commands "
                      + (f"T{f.wheel} = 0" if cut_R == 0 else
                         f"|T{f.wheel}| <= {_sim(cut_R)} N m")
                      + f", the SMC up to {_sim(kept_S)} N m")
    late_R, _ = _peak(R.t, T_R, R.t >= 5.0 + SETTLE)
    lane_R, _ = _peak(R.t, T_R, (R.t >= 1.0 + SETTLE) & (R.t < 5.0))
    late_S, _ = _peak(S.t, T_S, S.t >= 5.0 + SETTLE)
    share = 100 * late_R / lane_R if lane_R > 0 else float("nan")
    ending = (f"from {5 + SETTLE:g} s on the RSMC's |T_i| stay <= {_sim(late_R)} N m, "
              f"{_sim(share, 2)}% of its largest command on [{1 + SETTLE:g}, 5) s "
              f"({_sim(lane_R)} N m), the SMC's <= {_sim(late_S)} N m{_stopped_words(R, S)}")
    rest = "; ".join([*middle, ending])
    return f"{opening} {rest[0].upper()}{rest[1:]}."


def fig_4_5(R: YawRun, S: YawRun):
    """σ of both schemes with the boundary layer ±ε (symmetric-log axis, linear in the layer)."""
    eps = seed_gains()["epsilon"]
    fig, ax = _grid(1, 2, _title("4.5", f"sliding variables, boundary layer ±{eps:g}"),
                    height=3.8)
    for a, run in zip(ax[0], (R, S), strict=False):
        a.plot(run.t, run.signals["sigma"], lw=0.9, label=f"$\\sigma$ {run.config.scheme}")
        pm_lines(a, eps, rf"boundary layer $\pm\varepsilon = \pm${eps:g}")
        symlog_y(a, eps, run.signals["sigma"])
        _faults(a, run)
        a.set_ylabel(r"$\sigma = \dot e + k_2 e$ [rad/s$^2$] (symlog)")
        legend(a)
    return fig


def _layer_words(run: YawRun, eps: float, t0: float) -> str:
    """How a run's σ lies against the layer ±ε from ``t0`` on (from the data)."""
    sigma = run.signals["sigma"]
    out = np.abs(sigma) > eps
    after = run.t >= t0
    before = ~after
    peak, t_peak = _peak(run.t, sigma, after)
    late = run.t >= 5.0
    share = 100 * float(np.mean(~out[late])) if late.any() else float("nan")
    who = f"the {run.config.scheme}'s σ"
    if not (out & after).any():
        return f"{who} stays inside the layer (max |σ| {_sim(peak)})"
    leaves = "leaves the layer" if before.any() and not out[before][-1] else "is outside the layer"
    last = float(run.t[out & after].max())
    if last < run.t[-1] - 1e-9:
        k = int(np.argmax(run.t > last))
        return (f"{who} {leaves} (peak |σ| = {_sim(peak)} at {_sim(t_peak)} s) and is back in "
                f"it for good from {_sim(run.t[k])} s (inside {_sim(share, 2)}% of [5, 10] s)")
    return (f"{who} {leaves} (peak |σ| = {_sim(peak)} at {_sim(t_peak)} s) and is inside it "
            f"only {_sim(share, 2)}% of [5, 10] s")


def _entry_words(run: YawRun, eps: float) -> tuple[str, str, str]:
    """σ(0) and when σ first enters the layer ±ε, as words (plural and singular verb)."""
    sigma = run.signals["sigma"]
    inside = np.abs(sigma) <= eps
    start = _sim(float(sigma[0]))
    if inside[0]:
        return start, "start inside it", "starts inside it"
    if not inside.any():
        return start, "never enter it", "never enters it"
    t = f"{_sim(float(run.t[int(np.argmax(inside))]))} s"
    return start, f"enter it at {t}", f"enters it at {t}"


def caption_4_5(R: YawRun, S: YawRun) -> str:
    """What to see in :func:`fig_4_5`: when σ enters the boundary layer, how far it leaves
    it after the fault, and whether it returns (same inputs as the figure)."""
    eps = seed_gains()["epsilon"]
    (s_R, both, enter_R), (s_S, _, enter_S) = _entry_words(R, eps), _entry_words(S, eps)
    layer = f"the boundary layer ±ε = ±{eps:g}"
    start = (f"Both schemes' σ start at {s_R} against {layer} and {both}"
             if (s_R, enter_R) == (s_S, enter_S) else
             f"Against {layer} the RSMC's σ starts at {s_R} and {enter_R}, the SMC's at {s_S} "
             f"and {enter_S}")
    t0 = min((f.time for f in R.scenario.faults), default=float(R.t[0]))
    return (f"{start}. With {_fault_words(R)} {_layer_words(R, eps, t0)}; "
            f"{_layer_words(S, eps, t0)}{_stopped_words(R, S)}.")


def fig_beta_linear(R: YawRun, beta_linear: np.ndarray, bound: float, which: str):
    """Simulated β of the RSMC against (4.26) driven by the simulated γd and δ."""
    _plt()
    fig, axes = figure(1, 1, figsize=(8, 3.6))
    ax = axes[0, 0]
    ax.plot(R.t, R.beta, label=r"$\beta$, RSMC (7-DOF model)")
    ax.plot(R.t, beta_linear, "--", label=rf"(4.26), {which} coefficients, simulated $\gamma_d$")
    pm_lines(ax, bound, rf"certified bound of (4.26): $\pm${bound:.4f} rad")
    _faults(ax, R, with_alarms=False)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\beta$ [rad]")
    ax.set_title(f"side slip against the bound {bound:.4f}", fontsize=9)
    legend(ax, fontsize=8)
    return fig


def caption_beta_linear(R: YawRun, beta_linear: np.ndarray, bound: float, which: str) -> str:
    """What to see in :func:`fig_beta_linear`: both peaks against the bound and how far
    (4.26) driven by the run is from the simulated β."""
    b, t_b = _peak(R.t, R.beta)
    lin, t_lin = _peak(R.t, beta_linear)
    diff, t_diff = _peak(R.t, np.asarray(R.beta) - np.asarray(beta_linear))
    return (f"Side slip of the RSMC run against (4.26) with the {which} coefficients driven by "
            f"the run's γd and δ: the simulated |β| peaks at {_sim(b)} rad at {_sim(t_b)} s, "
            f"{_within(b, bound)} the certified bound {bound:.4f} ({_sim(100 * b / bound, 2)}% "
            f"of it), (4.26) at {_sim(lin)} rad at {_sim(t_lin)} s ({_within(lin, bound)} it). "
            f"The two differ by up to {_sim(diff)} rad at {_sim(t_diff)} s, "
            f"{_sim(100 * diff / max(b, 1e-12), 2)}% of the simulated peak: that is how well "
            f"the linear model behind the bound describes this run.")


#: line styles of the schemes in :func:`fig_multi_fault` (colours apart from the wheels')
_SCHEME_LINE = {"RSMC": {"color": "k", "ls": "-", "lw": 1.0},
                "SMC": {"color": "tab:purple", "ls": "--", "lw": 1.0}}


def _case_title(case: str, run: YawRun) -> str:
    faults = run.scenario.faults
    if all(f.factor == 0 for f in faults):
        what = "outage of " + ", ".join(f"T{f.wheel} ({f.time:g} s)" for f in faults)
    else:
        what = ", ".join(f.describe() for f in faults)
    return f"{case}\n{what}"


def _error_axis(ax, limit: float, values) -> None:
    """A symmetric-log axis for e, linear within ±``limit`` (the tracking band), ticks at the
    limit and at round values beyond it; the lower end stops just below the data."""
    from matplotlib.ticker import NullLocator

    values = np.asarray(values, dtype=float)
    top, bottom = float(np.nanmax(values)), float(np.nanmin(values))
    ax.set_yscale("symlog", linthresh=limit, linscale=1.0)
    rounds = (0.2, 1.0, 5.0)
    ticks = {0.0, limit, -limit}
    ticks |= {v for v in rounds if v <= 1.2 * top} | {-v for v in rounds if -v >= 1.2 * bottom}
    ticks_sorted = sorted(ticks)
    ax.set_yticks(ticks_sorted, [f"{t:.2g}" for t in ticks_sorted])
    ax.yaxis.set_minor_locator(NullLocator())
    low = min(bottom, -limit)
    ax.set_ylim(low * (1.25 if low > -limit * 1.0001 else 1.5), max(top, limit) * 1.5)


def fig_multi_fault(runs: dict[str, tuple[YawRun, YawRun | None]], bound: float | None = None):
    r"""The multi-fault cases as a signals × cases grid: one column per case, rows the yaw
    rate error e (with the tracking limit of C4.sim.multi_fault), β (with the one-fault
    bound of (4.26) when given), V, and the RSMC's commanded torques.

    Each row shares its y axis across the cases; faults and the RSMC's alarms are
    vertical lines; one legend serves the whole figure.  The e row is symmetric-log,
    linear within the tracking limit, so the RSMC's small errors and the SMC's large ones
    both read.
    """
    _plt()
    n = len(runs)
    fig, ax = figure(4, n, figsize=(max(3.25 * n, 7.0), 8.6), sharex=True, sharey="row")
    limits = [tracking_limit(R) for R, _ in runs.values()]
    same_limit = len({f"{v:.4f}" for v in limits}) == 1
    limit_label = (rf"tracking limit {TRACKING_SHARE:g} max$|\gamma_d|$"
                   + (rf" = $\pm${limits[0]:.4f} rad/s" if same_limit else " (per case)")
                   + " (C4.sim.multi_fault)")
    errors = []
    for j, (case, (R, S)) in enumerate(runs.items()):
        pair = [r for r in (R, S) if r is not None]
        for run in pair:
            style = _SCHEME_LINE.get(run.config.scheme, {})
            ax[0, j].plot(run.t, run.signals["e"], label=run.config.scheme, **style)
            ax[1, j].plot(run.t, run.beta, label=run.config.scheme, **style)
            ax[2, j].plot(run.t, run.V, label=run.config.scheme, **style)
            errors.append(run.signals["e"])
        pm_lines(ax[0, j], limits[j], limit_label, color="tab:green")
        if bound is not None:
            pm_lines(ax[1, j], bound, rf"one-fault bound of (4.26) $\pm${bound:.4f} rad",
                     color="tab:red")
        _wheel_lines(ax[3, j], R.t, R.wheels("T_cmd"), [f"$T_{i + 1}$ (RSMC)" for i in range(4)],
                     n_marks=10)
        for a in ax[:, j]:
            for f in R.scenario.faults:
                vline(a, f.time, "fault onset", color="0.35", ls="-.", lw=0.7)
            for t in R.alarms.values():
                vline(a, t, "RSMC alarm", color="tab:cyan", ls=(0, (1, 2)), lw=1.0)
        ax[0, j].set_title(_case_title(case, R), fontsize=9)
    _error_axis(ax[0, 0], min(limits), np.concatenate(errors))
    rows = (r"$e = \gamma - \gamma_d$ [rad/s]" + "\n(symlog)", r"$\beta$ [rad]", "V [m/s]",
            "RSMC commanded\n$T_i$ [N m]")
    for i, label in enumerate(rows):
        for j in range(n):
            a = ax[i, j]
            # every axes is labelled; the shared axes show theirs on the outer panels only
            a.set_ylabel(label)
            a.yaxis.label.set_visible(j == 0)
            a.set_xlabel("t [s]")
            a.xaxis.label.set_visible(i == len(rows) - 1)
            a.grid(True, lw=0.3, alpha=0.5)
    fig.suptitle("Two and three wheel outages (the workbench's cases; the seed shows no "
                 "figure for them)", fontsize=10)
    figure_legend(fig, *ax.flat, ncol=5, fontsize=9)
    return fig


def caption_multi_fault(runs: dict[str, tuple[YawRun, YawRun | None]],
                        bound: float | None = None) -> str:
    """What to see in :func:`fig_multi_fault`: which cases track within the limit of
    C4.sim.multi_fault after the last fault, the speeds at 10 s, |β| against the bound."""
    tracks, fails, smc_fail, smc_e, V_R, V_S, beta_R, beta_S = [], [], [], [], [], [], {}, {}
    limits = []
    for case, (R, S) in runs.items():
        last = R.scenario.last_fault if R.scenario.faults else float(R.t[0])
        e_R, ok = tracking(R, last)
        limits.append(tracking_limit(R))
        (tracks if ok else fails).append(f"{case} ({_sim(e_R)}"
                                         + (f", stopped at {_sim(R.stop.t)} s"
                                            if not R.stop.ok else "") + ")")
        V_R.append(R.final("V"))
        beta_R[case] = _peak(R.t, R.beta)[0]
        if S is not None:
            e_S, ok_S = tracking(S, last)
            smc_e.append(e_S)
            if not ok_S:
                smc_fail.append(case)
            V_S.append(S.final("V"))
            beta_S[case] = _peak(S.t, S.beta)[0]
    same = len({_sim(v) for v in limits}) == 1
    limit = f"{TRACKING_SHARE:g} max|γd|" + (f" = {_sim(limits[0])} rad/s" if same else "")
    first = (f"One column per case, RSMC solid{', SMC dashed' if V_S else ''}. After the last "
             f"fault the RSMC's "
             f"max|e| stays within the tracking limit {limit} of C4.sim.multi_fault in "
             + (_and(tracks) if tracks else "no case")
             + ("" if not fails else f", not in {_and(fails)}") + ".")
    second = ""
    if V_S:
        count = (f"all {len(V_S)}" if len(smc_fail) in (0, len(V_S)) else
                 f"{len(smc_fail)} of {len(V_S)}")
        second = ((f" The SMC exceeds it in {count} cases" if smc_fail
                   else f" The SMC stays within it in {count} cases")
                  + f" (max|e| {_span(smc_e)} rad/s) and ends at V(10 s) = {_span(V_S)} "
                  f"m/s against {_span(V_R)} m/s for the RSMC.")
    third = ""
    if bound is not None:
        over_R = [c for c, b in beta_R.items() if b > bound]
        over_S = [c for c, b in beta_S.items() if b > bound]
        worst = max(beta_R, key=beta_R.get)
        third = (f" |β| of the RSMC stays within the one-fault bound {bound:.4f} of (4.26) "
                 + ("in every case" if not over_R else f"except in {_and(over_R)}")
                 + f" (largest {_sim(beta_R[worst])}, {worst})"
                 + (f"; the SMC's exceeds it in {len(over_S)} of {len(beta_S)} (largest "
                    f"{_sim(max(beta_S.values()))})" if beta_S else "") + ".")
    return first + second + third


def fig_calibration(study):
    """V(10 s) of both schemes and the alarm time against ρ, printed values dotted."""
    from vehicle_workbench.analysis.checks.claims import CLAIMS

    printed = CLAIMS["C4.sim.speed"].printed
    rho = [r.rho for r in study.rows]
    fig, ax = _grid(1, 2, "Calibration of the switching gain ρ (not in the seed)", height=3.6)
    ax[0, 0].plot(rho, [r.V_RSMC for r in study.rows], "o-", label="V(10 s) RSMC")
    ax[0, 0].plot(rho, [r.V_SMC for r in study.rows], "s--", label="V(10 s) SMC")
    for key, ls in (("RSMC", ":"), ("SMC", "-.")):
        ax[0, 0].axhline(float(printed[key]), color="k", lw=0.6, ls=ls,
                         label=f"printed V(10 s) {key} = {float(printed[key]):g} m/s")
    ax[0, 1].plot(rho, [np.nan if r.alarm_RSMC is None else r.alarm_RSMC for r in study.rows],
                  "o-", label="alarm time RSMC")
    detect = float(CLAIMS["C4.sim.detect"].printed)
    ax[0, 1].axhline(detect, color="k", lw=0.6, ls=":", label=f"printed alarm {detect:g} s")
    for a in ax[0]:
        bound = study.disturbance.triangle
        vline(a, bound, f"disturbance bound ρ = {bound:.3g}", color="r", ls="-")
        vline(a, study.current, f"ρ in use = {study.current:g}", color="g", ls="-")
        a.set_xlabel(r"switching gain $\rho$ [rad/s$^3$]")
        legend(a)
    ax[0, 0].set_ylabel("V(10 s) [m/s]")
    ax[0, 1].set_ylabel("alarm time t [s]")
    return fig


def caption_calibration(study) -> str:
    """What to see in :func:`fig_calibration`: where the SMC starts to lose speed, the
    best-fitting ρ against the one in use, and how little the alarm time moves.

    The grid's ρ are inputs, printed as given, except the disturbance bound, which is
    measured on the run (its largest damping) and printed as a simulated number."""
    from vehicle_workbench.analysis.checks.claims import CLAIMS

    rows = sorted(study.rows, key=lambda r: r.rho)
    printed = CLAIMS["C4.sim.speed"].printed
    detect = CLAIMS["C4.sim.detect"].printed
    bound = study.disturbance.triangle

    def rho(value: float) -> str:
        return _sim(value) if math.isclose(value, bound, rel_tol=1e-3) else f"{value:g}"

    slower = [r.rho for r in rows if r.V_SMC < r.V_RSMC]
    low = rows[0]
    if not slower:
        contrast = "the SMC never ends slower than the RSMC on this grid"
    elif slower == [r.rho for r in rows if r.rho >= slower[0]]:
        contrast = (f"the SMC ends slower than the RSMC from ρ = {rho(slower[0])} on"
                    + ("" if slower[0] == low.rho else
                       f", faster below it (V(10 s) {_sim(low.V_SMC)} against "
                       f"{_sim(low.V_RSMC)} m/s at ρ = {rho(low.rho)})"))
    else:
        contrast = ("the SMC ends slower than the RSMC at ρ = "
                    + ", ".join(rho(r) for r in slower) + " only")
    best = study.best
    in_use = ("the ρ in use" if best.rho == study.current else
              f"while the ρ in use is {study.current:g}"
              + (f" (misfit {_sim(100 * study.row(study.current).misfit, 2)}%)"
                 if any(r.rho == study.current for r in rows) else ""))
    alarms = [r.alarm_RSMC for r in rows if r.alarm_RSMC is not None]
    seed_alarm = float(detect)
    if alarms:
        where = ("later than" if min(alarms) > seed_alarm else
                 "earlier than" if max(alarms) < seed_alarm else "around")
        lo, hi = _sim(min(alarms)), _sim(max(alarms))
        every = " at every ρ" if where != "around" else ""
        alarm = (f"The alarm time is {lo} s to 3 digits at every ρ of the grid, {where} the "
                 f"printed {detect} s" + (" throughout" if every else "") if lo == hi else
                 f"The alarm time moves only between {lo} and {hi} s over the grid, {where} "
                 f"the printed {detect} s{every}" if every else
                 f"The alarm time moves between {lo} and {hi} s, around the printed {detect} s")
    else:
        alarm = "No run raises the alarm"
    stopped = [f"ρ = {rho(r.rho)} ({r.stopped})" for r in rows if r.stopped]
    return (f"V(10 s) of both schemes at {len(rows)} values of ρ from {rho(low.rho)} (the "
            f"disturbance bound) to {rho(rows[-1].rho)}: {contrast}. The misfit to the printed "
            f"{printed['RSMC']} and {printed['SMC']} m/s is smallest at ρ = {rho(best.rho)} "
            f"({_sim(100 * best.misfit, 2)}%), {in_use}. {alarm}"
            + (f"; runs stopped at {_and(stopped)}" if stopped else "") + ".")


def fig_sensitivity(rows, claim_ids):
    """The sensitivity table as a coloured grid (rows: readings, columns: claims)."""
    _plt()
    colours = {"reproduced": "#b7e1b0", "differs": "#f4c7a1", "gap": "#f7e59c",
               "contradicted": "#f0a0a0", "not-checkable": "#dddddd"}
    fig, axes = figure(1, 1, figsize=(12, 0.3 * len(rows) + 0.9))
    ax = axes[0, 0]
    ax.axis("off")
    cells = [[r.statuses[c] for c in claim_ids] for r in rows]
    table = ax.table(cellText=cells, rowLabels=[r.label for r in rows],
                     colLabels=[c.removeprefix("C4.sim.") for c in claim_ids],
                     cellColours=[[colours.get(s, "white") for s in row] for row in cells],
                     cellLoc="center", bbox=[0.22, 0.0, 0.78, 1.0])
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    ax.set_title("C4.sim.* statuses under each reading", fontsize=10)
    return fig


def caption_sensitivity(rows, claim_ids) -> str:
    """What to see in :func:`fig_sensitivity`: how many claims the first reading
    reproduces, which statuses each other reading changes against it, then every status
    (the readings may be one option at a time, the report's, or a factorial grid)."""
    short = {c: c.removeprefix("C4.sim.") for c in claim_ids}
    base = rows[0]
    summary = [f"{base.label}: {sum(base.statuses[c] == 'reproduced' for c in claim_ids)} of "
               f"{len(claim_ids)} reproduced"]
    for r in rows[1:]:
        changed = [f"{short[c]} {base.statuses[c]} -> {r.statuses[c]}" for c in claim_ids
                   if r.statuses[c] != base.statuses[c]]
        summary.append(f"{r.label} changes " + (f"{len(changed)} ({', '.join(changed)})"
                                                 if changed else "none"))
    listing = "; ".join(f"{r.label}: " + ", ".join(f"{short[c]} {r.statuses[c]}"
                                                    for c in claim_ids) for r in rows)
    return ("Option sensitivity (statuses of the C4.sim.* claims, columns, under each "
            f"reading of the options, rows; changes against the first row, {base.label}): "
            + "; ".join(summary) + f". All statuses: {listing}.")


def fig_gain_zero_set(slips: np.ndarray, g: np.ndarray, peak: float, units: str):
    r"""The gains :math:`g_i` of (4.10) against the slip of every wheel (V = 30 m/s,
    β = γ = δ = 0), with the peak slip :math:`\pm\lambda^*` where they vanish."""
    _plt()
    fig, axes = figure(1, 1, figsize=(10, 3.8))
    ax = axes[0, 0]
    _wheel_lines(ax, slips, g, [f"$g_{i + 1}$" for i in range(4)], n_marks=20)
    _coincidence(ax, {f"g{i + 1}": g[:, i] for i in range(4)}, "rad/(s² N m)", rel_tol=1e-9)
    if peak < 1:
        for sign in (1, -1):
            vline(ax, sign * peak, rf"peak slip $\pm\lambda^* = \pm${peak:.4f}: $g_i = 0$")
    ax.axhline(0.0, color="grey", lw=0.5, label="$g_i = 0$")
    ax.set_xlabel(r"slip ratio $\lambda$ of every wheel [-] (V = 30 m/s)")
    ax.set_ylabel(r"$g_i$ [rad/(s$^2$ N m)]")
    ax.set_title(f"input gains of (4.10), tyre units {units}", fontsize=9)
    _outside(ax)
    return fig


def _zero_crossings(x: np.ndarray, y: np.ndarray) -> list[float]:
    """Where ``y`` changes sign along ``x`` (linear interpolation between the samples)."""
    out = []
    for k in np.flatnonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0):
        out.append(float(x[k] - y[k] * (x[k + 1] - x[k]) / (y[k + 1] - y[k])))
    return out


def caption_gain_zero_set(slips: np.ndarray, g: np.ndarray, peak: float, units: str) -> str:
    """What to see in :func:`fig_gain_zero_set`: which gains coincide, their largest
    value, and where they change sign against the peak slip λ*."""
    slips, g = np.asarray(slips, dtype=float), np.asarray(g, dtype=float)
    groups = _coinciding({f"g{i + 1}": g[:, i] for i in range(4)}, rel_tol=1e-9)
    pairs = [" = ".join(names) for names, _ in groups]
    size, at = _peak(slips, g)
    opening = (f"The gains g_i of (4.10) with every wheel at the same slip λ (V = 30 m/s, "
               f"β = γ = δ = 0, tyre units {units}): "
               + (f"{_and(pairs)} (drawn with distinct markers)" if pairs else
                  "no two gains coincide")
               + f", and |g_i| is largest, {size:.3g} rad/(s² N m), at λ = {at:.3f}.")
    step = float(np.max(np.diff(slips))) if slips.size > 1 else 0.0
    crossings = [_zero_crossings(slips, g[:, i]) for i in range(4)]

    def near(found: list[float], x: float) -> bool:
        return any(abs(v - x) <= 2 * step for v in found)

    if peak <= np.max(np.abs(slips)):
        at_peak = all(near(c, peak) and near(c, -peak) for c in crossings)
        listed = sorted({round(x, 4) for c in crossings for x in c})
        zeros = (f"Every g_i changes sign at λ = ±{peak:.4f}, the peak slip ±λ* of the Magic "
                 f"Formula: each vanishes there, and G(x) = 0 when all four wheels sit there."
                 if at_peak else
                 f"The peak slip ±λ* = ±{peak:.4f} is marked; the gains change sign at λ = "
                 + (", ".join(f"{x:.4f}" for x in listed) if listed else "no slip drawn")
                 + ".")
    else:
        some = any(crossings)
        zeros = (f"The peak slip λ* = {peak:.4g} lies outside the drawn slips "
                 f"[{slips.min():g}, {slips.max():g}], and "
                 + ("yet some g_i changes sign on them." if some else
                    "no g_i vanishes on them: G(x) ≠ 0 over the physical slip range."))
    return f"{opening} {zeros}"


def _times_rho(theta: float, tex: bool = False) -> str:
    """``ρ``, ``−ρ``, ``0``, ``0.5ρ`` (``\\rho`` in TeX)."""
    rho = r"\rho" if tex else "ρ"
    if theta == 0:
        return "0"
    head = {1.0: "", -1.0: "-" if tex else "−"}.get(theta, f"{theta:g}")
    return head + rho


def fig_sliding_margin(curves: SlidingMargin):
    r"""The margin :math:`-\eta|\sigma| - \sigma\dot\sigma` of (4.25) under the sat law
    against :math:`\sigma/\varepsilon`, one curve per :math:`\Delta = \theta\rho`, with the
    boundary layer shaded and the lowest point marked."""
    _plt()
    fig, axes = figure(1, 1, figsize=(9, 3.8))
    ax = axes[0, 0]
    styles = (("tab:blue", "-"), ("tab:orange", "--"), ("tab:green", "-."), ("tab:red", ":"))
    for k, theta in enumerate(curves.thetas):
        colour, ls = styles[k % len(styles)]
        ax.plot(curves.s, curves.margin[:, k], color=colour, ls=ls, lw=1.2,
                label=rf"$\Delta = {_times_rho(theta, tex=True)}$")
    i, k = np.unravel_index(int(np.argmin(curves.margin)), curves.margin.shape)
    ax.plot(curves.s[i], curves.margin[i, k], "ko", ms=4,
            label=rf"lowest: {curves.margin[i, k]:.3g} at $\sigma = {curves.s[i]:.3g}\varepsilon$")
    ax.axvspan(-1, 1, color="0.9", label=r"boundary layer $|\sigma| < \varepsilon$")
    hline(ax, 0.0, "margin 0: (4.25) holds above", color="0.3", ls="-", lw=0.6)
    ax.set_xlabel(r"$\sigma/\varepsilon$")
    ax.set_ylabel(r"$-\eta|\sigma| - \sigma\dot\sigma$ [rad$^2$/s$^4$]")
    ax.set_title(rf"(4.25) under the sat law: $\rho = {curves.rho:g}$, $\eta = {curves.eta:g}$, "
                 rf"$\varepsilon = {curves.epsilon:g}$", fontsize=9)
    _outside(ax)
    return fig


def caption_sliding_margin(curves: SlidingMargin) -> str:
    """What to see in :func:`fig_sliding_margin`: the sign of the margin outside and
    inside the boundary layer, and its lowest point."""
    outside = np.abs(curves.s) >= 1.0
    inside = ~outside
    ok_out = True
    parts = []
    if outside.any():
        low_out = float(curves.margin[outside].min())
        ok_out = low_out >= 0
        parts.append("outside the boundary layer (|σ| ≥ ε) "
                     + (f"every curve stays ≥ 0 (lowest {low_out:.3g})" if ok_out else
                        f"some curve is negative (lowest {low_out:.3g})"))
    negative = []
    for k, theta in enumerate(curves.thetas):
        below = inside & (curves.margin[:, k] < 0)
        if below.any():
            s = curves.s[below]
            negative.append(f"Δ = {_times_rho(theta)} on σ/ε in [{s.min():.3g}, "
                            f"{s.max():.3g}]")
    masked = np.where(inside[:, None], curves.margin, np.inf)
    lowest = float(masked.min())
    where = [f"σ = {curves.s[int(np.argmin(masked[:, k]))]:.3g}ε with Δ = {_times_rho(theta)}"
             for k, theta in enumerate(curves.thetas)
             if masked[:, k].min() <= lowest + 1e-12 * max(abs(lowest), 1.0)]
    if negative:
        parts.append(f"inside it the margin is negative for {_and(negative)}, lowest "
                     f"{lowest:.3g} at {_and(where)}")
    else:
        parts.append(f"inside it too (lowest {lowest:.3g})")
    verdict = ("so (4.25) holds outside the layer only" if ok_out and negative else
               "so (4.25) holds on every curve" if ok_out else
               "so (4.25) fails outside the layer" + (" and inside it" if negative else ""))
    return (f"Margin −η|σ| − σσ̇ of (4.25) under the sat law (ρ = {curves.rho:g}, "
            f"η = {curves.eta:g}, ε = {curves.epsilon:g}), one curve per Δ in {{"
            + ", ".join(_times_rho(t) for t in curves.thetas) + "}: "
            + "; ".join(parts) + f", {verdict}.")


def fig_beta_bound(curves: dict[str, tuple[np.ndarray, np.ndarray]], bounds: dict[str, float],
                   seed_bound: float | None = None):
    """β(t) of (4.26) under the lane change for each coefficient reading, with each
    certified maximum and the seed's printed bound (default: the claims table's)."""
    seed_bound = seed_beta_bound() if seed_bound is None else seed_bound
    _plt()
    fig, axes = figure(1, 1, figsize=(8, 3.8))
    ax = axes[0, 0]
    for (which, (t, beta)), ls in zip(curves.items(), ("-", "--", "-."), strict=False):
        (line,) = ax.plot(t, beta, ls=ls, label=fr"$\beta$, {which} coefficients")
        k = int(np.argmax(np.abs(beta)))
        ax.plot(t[k], beta[k], "o", ms=5, color=line.get_color(),
                label=f"max |β| {which}: {bounds[which]:.4f} at "
                f"t = {t[k]:.2f} s")
    pm_lines(ax, seed_bound, rf"seed's bound $\pm${seed_bound}", color="k")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\beta$ [rad]")
    ax.set_title("(4.26) at V = 30 m/s under the lane change", fontsize=9)
    legend(ax, fontsize=8)
    return fig


def caption_beta_bound(curves: dict[str, tuple[np.ndarray, np.ndarray]],
                       bounds: dict[str, float], seed_bound: float | None = None) -> str:
    """What to see in :func:`fig_beta_bound`: each reading's peak and its time against the
    seed's bound (same inputs as the figure)."""
    seed = seed_beta_bound() if seed_bound is None else seed_bound
    parts = []
    for which, (t, beta) in curves.items():
        peak, t_peak = _peak(t, beta)
        certified = bounds[which]
        if agrees(certified, f"{seed:g}"):
            verdict = f"the seed's {seed:g} to its printed digits"
        else:
            verdict = (f"{100 * abs(certified / seed - 1):.1f}% "
                       f"{'above' if certified > seed else 'below'} the seed's {seed:g}")
        parts.append(f"with the {which} coefficients |β| peaks at {peak:.4f} rad at "
                     f"t = {t_peak:.2f} s (certified maximum {certified:.4f}: {verdict})")
    above = [w for w, b in bounds.items() if b > seed and not agrees(b, f"{seed:g}")]
    return ("β(t) of (4.26) at V = 30 m/s under the lane change (closed form): "
            + "; ".join(parts) + "." + (f" A bound of {seed:g} under-estimates the peak with "
                                        f"the {_and(above)} coefficients." if above else ""))
