"""Figures of the chapter-4 simulations, in the layout of the seed's Figs. 4.2-4.5.

Each function returns a matplotlib figure (Agg backend); the checks save them into the
report with :meth:`analysis.ledger._registry.CheckContext.save_figure`, the notebook shows them.
"""
from __future__ import annotations

import numpy as np

from vehicle_workbench.sim.yaw.rsmc_control import seed_gains
from vehicle_workbench.sim.yaw.run import YawRun

__all__ = ["fig_4_2", "fig_4_3", "fig_4_4_residuals", "fig_4_4_torques", "fig_4_5",
           "fig_beta_linear", "fig_multi_fault", "fig_calibration", "fig_sensitivity"]

_STYLE = {"RSMC": "-", "SMC": "--"}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _grid(nrows=2, ncols=2, title="", height=3.0):
    plt = _plt()
    fig, axes = plt.subplots(nrows, ncols, figsize=(11, height * nrows), sharex=True,
                             squeeze=False)
    fig.suptitle(title)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    return fig, axes


def _both(ax, runs, values, label, ylabel):
    for run in runs:
        ax.plot(run.t, values(run), _STYLE[run.config.scheme], label=f"{label} {run.config.scheme}")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)


def fig_4_2(R: YawRun, S: YawRun, bound: float):
    """(a) V, (b) β with the bound of (4.26), (c) γ and γd, (d) e = γ − γd."""
    fig, ax = _grid(title="Fig. 4.2: one fault (T4 = 0 from 2.5 s)")
    _both(ax[0, 0], (R, S), lambda r: r.V, "V", "V [m/s]")
    _both(ax[0, 1], (R, S), lambda r: r.beta, "beta", "beta [rad]")
    for sign in (1, -1):
        ax[0, 1].axhline(sign * bound, color="k", lw=0.7, ls=":")
    _both(ax[1, 0], (R, S), lambda r: r.gamma, "gamma", "gamma [rad/s]")
    ax[1, 0].plot(R.t, R.gamma_d, "k:", lw=0.8, label="gamma_d RSMC")
    ax[1, 0].legend(fontsize=7)
    _both(ax[1, 1], (R, S), lambda r: r.signals["e"], "e", "e [rad/s]")
    return fig


def fig_4_3(R: YawRun, S: YawRun):
    """Wheel speeds ω1..ω4."""
    fig, ax = _grid(title="Fig. 4.3: wheel speeds")
    for i in range(4):
        _both(ax.flat[i], (R, S), lambda r, i=i: r.omega[:, i], f"omega_{i + 1}", "[rad/s]")
    return fig


def fig_4_4_residuals(R: YawRun, S: YawRun):
    """(a) residuals r_i, (b) alarms, both schemes."""
    fig, ax = _grid(1, 2, "Fig. 4.4(a, b): residuals and alarms", height=3.4)
    for run in (R, S):
        for i in range(4):
            ax[0, 0].plot(run.t, run.signals[f"r_{i + 1}"], _STYLE[run.config.scheme],
                          label=f"r{i + 1} {run.config.scheme}")
            ax[0, 1].plot(run.t, run.alarm_signal(i + 1) + 0.02 * i, _STYLE[run.config.scheme],
                          label=f"alarm {i + 1} {run.config.scheme}")
    ax[0, 0].axhline(-1, color="k", lw=0.6, ls=":")
    ax[0, 0].axhline(1, color="k", lw=0.6, ls=":")
    ax[0, 0].set_ylabel("r_i [rad/s]")
    ax[0, 1].set_ylabel("alarm (offset by wheel)")
    for a in ax[0]:
        a.legend(fontsize=6, ncol=2)
    return fig


def fig_4_4_torques(R: YawRun, S: YawRun):
    """(c) commanded torques of the RSMC, (d) of the SMC."""
    fig, ax = _grid(1, 2, "Fig. 4.4(c, d): commanded torques", height=3.4)
    for a, run in zip(ax[0], (R, S)):
        T = run.wheels("T_cmd")
        for i in range(4):
            a.plot(run.t, T[:, i], label=f"T{i + 1}")
        a.set_title(run.config.scheme)
        a.set_ylabel("T [N m]")
        a.legend(fontsize=7)
    return fig


def fig_4_5(R: YawRun, S: YawRun):
    """σ of both schemes with the boundary layer ±ε."""
    eps = seed_gains()["epsilon"]
    fig, ax = _grid(1, 2, f"Fig. 4.5: sliding variables, layer +/-{eps:g}", height=3.4)
    for a, run in zip(ax[0], (R, S)):
        a.plot(run.t, run.signals["sigma"], label=f"sigma {run.config.scheme}")
        for sign in (1, -1):
            a.axhline(sign * eps, color="k", lw=0.7, ls=":")
        a.set_ylim(-1, 1)
        a.set_ylabel("sigma [rad/s^2]")
        a.legend(fontsize=7)
    return fig


def fig_beta_linear(R: YawRun, beta_linear: np.ndarray, bound: float, which: str):
    """Simulated β of the RSMC against (4.26) driven by the simulated γd and δ."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 3.4))
    ax.plot(R.t, R.beta, label="beta, RSMC (7-DOF)")
    ax.plot(R.t, beta_linear, "--", label=f"(4.26), {which} coefficients, simulated gamma_d")
    for sign in (1, -1):
        ax.axhline(sign * bound, color="k", lw=0.7, ls=":")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("beta [rad]")
    ax.set_title(f"side slip against the bound {bound:.4f}")
    ax.legend(fontsize=8)
    return fig


def fig_multi_fault(runs: dict[str, tuple[YawRun, YawRun | None]]):
    """Per multi-fault case: e of both schemes, and the RSMC's commanded torques."""
    fig, ax = _grid(len(runs), 2, "Two and three actuator outages", height=2.6)
    for row, (case, (R, S)) in zip(ax, runs.items()):
        _both(row[0], [r for r in (R, S) if r is not None], lambda r: r.signals["e"],
              "e", f"{case}\ne [rad/s]")
        T = R.wheels("T_cmd")
        for i in range(4):
            row[1].plot(R.t, T[:, i], label=f"T{i + 1}")
        row[1].set_ylabel("RSMC T [N m]")
        row[1].legend(fontsize=6, ncol=4)
    return fig


def fig_calibration(study):
    """V(10 s) of both schemes and the alarm time against ρ, printed values dashed."""
    from vehicle_workbench.analysis.ledger._claims import CLAIMS

    printed = CLAIMS["C4.sim.speed"].printed
    rho = [r.rho for r in study.rows]
    fig, ax = _grid(1, 2, "Calibration of rho (not in the seed)", height=3.4)
    ax[0, 0].plot(rho, [r.V_RSMC for r in study.rows], "o-", label="V(10) RSMC")
    ax[0, 0].plot(rho, [r.V_SMC for r in study.rows], "s--", label="V(10) SMC")
    for key in ("RSMC", "SMC"):
        ax[0, 0].axhline(float(printed[key]), color="k", lw=0.6, ls=":")
    ax[0, 1].plot(rho, [np.nan if r.alarm_RSMC is None else r.alarm_RSMC for r in study.rows],
                  "o-", label="alarm time")
    ax[0, 1].axhline(float(CLAIMS["C4.sim.detect"].printed), color="k", lw=0.6, ls=":")
    for a in ax[0]:
        a.axvline(study.disturbance.triangle, color="r", lw=0.7, label="disturbance bound")
        a.axvline(study.current, color="g", lw=0.7, label="rho in use")
        a.set_xlabel("rho")
        a.legend(fontsize=7)
    ax[0, 0].set_ylabel("V(10 s) [m/s]")
    ax[0, 1].set_ylabel("t [s]")
    return fig


def fig_sensitivity(rows, claim_ids):
    """The sensitivity table as a coloured grid (rows: readings, columns: claims)."""
    plt = _plt()
    colours = {"reproduced": "#b7e1b0", "differs": "#f4c7a1", "gap": "#f7e59c",
               "contradicted": "#f0a0a0", "not-checkable": "#dddddd"}
    fig, ax = plt.subplots(figsize=(11, 0.45 * len(rows) + 1.2))
    ax.axis("off")
    cells = [[r.statuses[c] for c in claim_ids] for r in rows]
    table = ax.table(cellText=cells, rowLabels=[r.label for r in rows],
                     colLabels=[c.removeprefix("C4.sim.") for c in claim_ids],
                     cellColours=[[colours.get(s, "white") for s in row] for row in cells],
                     loc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1, 1.3)
    ax.set_title("C4.sim.* statuses under each reading")
    return fig
