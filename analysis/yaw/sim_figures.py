r"""Figures of chapter 4, in the layout of the seed's Figs. 4.1-4.5 and its multi-fault cases.

Each function returns a matplotlib figure in the house style of
:mod:`analysis.figure_style`; the checks save them into the report with
:meth:`analysis.ledger.CheckContext.save_figure`, the notebooks show them.

**Figure numbers.**  Titles follow the seed's captions.  Its body text of §4.3.1 refers
to the same figures differently: "Figs. 1(c) and 1(d)" are Fig. 4.2(c), (d), and
"Fig. 4" (the sliding variables) is Fig. 4.5.  The seed names the two- and three-fault
cases ("Figs. 4.2-4.13") but shows no figures for them; :func:`fig_multi_fault` is the
workbench's.

Traces that coincide are drawn with different line styles and markers, and the figure
says which coincide (:func:`_coincidence`): e.g. :math:`T_1` lies under :math:`T_3` and
:math:`T_2` under :math:`T_4` while the car runs straight, because (4.24) distributes the
yaw moment in proportion to :math:`g_i` and :math:`g_1 = g_3`, :math:`g_2 = g_4` there.
"""
from __future__ import annotations

import re

import numpy as np

from vehicle_workbench.analysis.figure_style import (
    figure,
    legend,
    pm_lines,
    symlog_y,
    vline,
)
from vehicle_workbench.sim.yaw.rsmc_control import seed_gains
from vehicle_workbench.sim.yaw.run import YawRun

__all__ = ["fig_4_1_vehicle", "fig_4_2", "fig_4_3", "fig_4_4_residuals", "fig_4_4_torques",
           "fig_4_5", "fig_beta_linear", "fig_multi_fault", "fig_calibration",
           "fig_sensitivity", "fig_gain_zero_set", "fig_beta_bound", "BODY_NUMBER"]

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


def _coincidence(ax, traces: dict[str, np.ndarray], unit: str, rel_tol: float = 0.03,
                 mask=None) -> list[str]:
    """Add a legend note for every group of traces within ``rel_tol`` of the plotted range
    of each other (``mask`` selects the samples compared); returns the notes."""
    arrays = {k: np.asarray(v, dtype=float)[mask] if mask is not None else
              np.asarray(v, dtype=float) for k, v in traces.items()}
    scale = max((np.nanmax(np.abs(v)) for v in arrays.values() if v.size), default=0.0)
    left, notes = list(arrays), []
    while left:
        head = left.pop(0)
        group = [k for k in left if arrays[k].size and
                 np.nanmax(np.abs(arrays[k] - arrays[head])) <= rel_tol * max(scale, 1e-300)]
        if not group:
            continue
        left = [k for k in left if k not in group]
        diff = max(float(np.nanmax(np.abs(arrays[k] - arrays[head]))) for k in group)
        notes.append(f"{_names([head, *group])} coincide\n(max diff. {diff:.3g} {unit})")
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


def fig_multi_fault(runs: dict[str, tuple[YawRun, YawRun | None]], bound: float | None = None):
    r"""Per multi-fault case (one row of panels each): V, β, e and σ of both schemes, the
    RSMC's residuals with the alarm threshold, and its commanded torques."""
    plt = _plt()
    eps = seed_gains()["epsilon"]
    n = len(runs)
    fig = plt.figure(figsize=(16, 5.4 * n), layout="constrained", dpi=110)
    subs = np.atleast_1d(fig.subfigures(n, 1))
    for sub, (case, (R, S)) in zip(subs, runs.items(), strict=False):
        pair = [r for r in (R, S) if r is not None]
        faults = ", ".join(f"T{f.wheel} at {f.time:g} s" for f in R.scenario.faults)
        sub.suptitle(f"{case}: outage of {faults} (the seed shows no figure for this case)",
                     fontsize=10)
        ax = sub.subplots(2, 3)
        _both(ax[0, 0], pair, lambda r: r.V, "V", "V [m/s]")
        _both(ax[0, 1], pair, lambda r: r.beta, r"$\beta$", r"$\beta$ [rad]")
        if bound is not None:
            pm_lines(ax[0, 1], bound, rf"one-fault bound of (4.26): $\pm${bound:.4f}")
        _both(ax[0, 2], pair, lambda r: r.signals["e"], "e", r"$e = \gamma - \gamma_d$ [rad/s]")
        _both(ax[1, 0], pair, lambda r: r.signals["sigma"], r"$\sigma$",
              r"$\sigma$ [rad/s$^2$] (symlog)")
        pm_lines(ax[1, 0], eps, rf"boundary layer $\pm${eps:g}")
        symlog_y(ax[1, 0], eps, np.concatenate([r.signals["sigma"] for r in pair]))
        _wheel_lines(ax[1, 1], R.t, R.wheels("r"), [f"$r_{i + 1}$ RSMC" for i in range(4)])
        pm_lines(ax[1, 1], 1.0, r"alarm threshold $|r_i| = 1$")
        ax[1, 1].set_ylabel(r"$r_i$ [rad/s]")
        _wheel_lines(ax[1, 2], R.t, R.wheels("T_cmd"), [f"$T_{i + 1}$ RSMC" for i in range(4)])
        ax[1, 2].set_ylabel("RSMC commanded T [N m]")
        events: dict[str, object] = {}
        for a in ax.flat:
            a.set_xlabel("t [s]")
            _faults(a, R, with_alarms=a is ax[1, 1])
            data: dict[str, object] = {}
            for h, lab in zip(*a.get_legend_handles_labels(), strict=False):
                is_event = lab.startswith("fault of") or re.match(r"alarm \d", lab)
                (events if is_event else data).setdefault(lab, h)
            a.legend(list(data.values()), list(data), fontsize=6)
        sub.legend(list(events.values()), list(events), loc="outside right upper", fontsize=7,
                   title="events (vertical lines)", title_fontsize=7)
    return fig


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


def fig_beta_bound(curves: dict[str, tuple[np.ndarray, np.ndarray]], bounds: dict[str, float],
                   seed_bound: float = 0.3678):
    """β(t) of (4.26) under the lane change for each coefficient reading, with each
    certified maximum and the seed's printed bound."""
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
