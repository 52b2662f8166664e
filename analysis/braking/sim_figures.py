r"""Figures of the chapter-3 simulation, laid out like the seed's Figs. 3.2-3.9.

Each function takes ``{case: BrakingRun}`` (or one SDRE+ISMC run) and returns a
matplotlib figure: the first four states, the three slip errors, the four sliding
variables :math:`w = (D_sG_1)^T\sigma` with the boundary layer, and the four controls
(Trl as the *actual* torque for the uncertain plant, as the seed plots it).

**Figure numbers.**  The titles follow the seed's *captions* (3.2 states, 3.3 slips,
3.4 sliding variables, 3.5 controls; 3.6-3.9 the same for the coupled :math:`D_s`).  The
seed's body text of §3.3.3 numbers the decoupled set one lower ("Figs. 3.1-3.4": its
"Fig. 3.3" is the sliding variables, its "Fig. 3.4" the controls); for 3.6-3.9 body
and captions agree.  :data:`BODY_NUMBER` maps caption to body-text numbers.

Where the SDRE+ISMC run leaves its boundary layer (the chattering tail at low speed,
:func:`analysis.braking.sim_runs.first_exit`), the tail is shaded and the scale is not
cut: the sliding variables are drawn on a symmetric-log axis, linear within the layer.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from vehicle_workbench.analysis.figure_style import (
    figure,
    figure_legend,
    legend,
    mosaic,
    pm_lines,
    symlog_y,
    tail_span,
    transient_inset,
)
from vehicle_workbench.analysis.figure_style import hline as _hline
from vehicle_workbench.analysis.figure_style import vline as _vline
from vehicle_workbench.sim.braking.run import BrakingRun

__all__ = ["states_figure", "slips_figure", "sliding_figure", "controls_figure",
           "layer_radius_figure", "abscissa_figure", "COLOURS", "STYLES", "BODY_NUMBER"]

COLOURS = {"SDRE0": "k", "SDRE1": "tab:red", "SDRE+ISMC": "tab:blue"}
#: line style per case: SDRE0 and SDRE+ISMC nearly coincide, so they differ in dash too
STYLES = {"SDRE0": "-", "SDRE1": "--", "SDRE+ISMC": "-."}
#: seed caption number -> the number the body text of §3.3.3 uses for the same figure
BODY_NUMBER: Mapping[str, str] = {"3.2": "3.1", "3.3": "3.2", "3.4": "3.3", "3.5": "3.4",
                                  "3.6": "3.6", "3.7": "3.7", "3.8": "3.8", "3.9": "3.9"}
_STATE_LABELS = (r"$V_x$ [m/s]", r"$V_y$ [m/s]", r"$\gamma$ [rad/s]", r"$\delta$ [rad]")
_SLIP_LABELS = (r"$e_5 = \lambda_f - \lambda^*$ [-]", r"$e_6 = \lambda_{rr} - \lambda^*$ [-]",
                r"$e_7 = \lambda_{rl} - \lambda^*$ [-]")
#: units of w = (Ds G1)^T sigma: sigma_1 in rad times 1/tau; slips times R_w/(J_w V_x)
_W_UNITS = ("[rad/s]", "[1/(N m s)]", "[1/(N m s)]", "[1/(N m s)]")
_INPUT_LABELS = (r"$\delta_S$ [rad]", r"$T_f$ [N m]", r"$T_{rr}$ [N m]",
                 r"$T_{rl}$ (actual torque) [N m]")


def _title(title: str) -> str:
    """Add the body-text number when the seed's text numbers the figure differently."""
    for caption, body in BODY_NUMBER.items():
        if title.startswith(f"Fig. {caption}") and body != caption:
            return f"{title} (seed caption {caption}; the body text calls it Fig. {body})"
    return title


def _first_exit(run: BrakingRun) -> int | None:
    out = np.linalg.norm(run.w, axis=1) > run.config.eps
    return int(np.argmax(out)) if out.any() else None


def _mark_tail(ax, runs) -> float | None:
    """Shade the SDRE+ISMC tail after it first leaves the boundary layer; its start."""
    run = runs.get("SDRE+ISMC") if isinstance(runs, Mapping) else runs
    if run is None or not len(run.t):
        return None
    k = _first_exit(run)
    if k is None:
        return None
    tail_span(ax, run.t[k], run.t[-1], f"SDRE+ISMC outside its layer (t ≥ {run.t[k]:.3f} s)")
    return float(run.t[k])


def _plot_cases(ax, runs, values) -> None:
    for case, run in runs.items():
        ends = f"{case} ({run.stop.kind} at {run.t_stop:.3f} s)"
        ax.plot(run.t, values(run), color=COLOURS[case], ls=STYLES[case], lw=0.9, label=ends)


def states_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.2: first four states"):
    """V_x, V_y, gamma, delta of the three cases."""
    fig, axes = figure(2, 2, figsize=(10, 5.6))
    fig.suptitle(_title(title), fontsize=10)
    for k, ax in enumerate(axes.flat):
        _plot_cases(ax, runs, lambda r, k=k: r.x[:, k])
        ax.set_ylabel(_STATE_LABELS[k])
        ax.set_xlabel("t [s]")
    legend(axes[0, 0])
    return fig


def slips_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.3: slip errors"):
    """e5, e6, e7 = lambda - lambda* of the three cases."""
    fig, axes = figure(1, 3, figsize=(12, 3.4))
    fig.suptitle(_title(title), fontsize=10)
    for k, ax in enumerate(axes.flat):
        _plot_cases(ax, runs, lambda r, k=k: r.x[:, 4 + k])
        _hline(ax, 0.0, r"target $\lambda = \lambda^* = 0.15$", lw=0.6)
        ax.set_ylabel(_SLIP_LABELS[k])
        ax.set_xlabel("t [s]")
        t_exit = _mark_tail(ax, runs)
        if t_exit is not None:
            transient_inset(ax, t_exit - 0.02, _SLIP_LABELS[k].split(" =")[0] + "$ [-]",
                            "inside the layer")
    figure_legend(fig, *axes.flat, ncol=5)
    return fig


def sliding_figure(run: BrakingRun, title: str = "Fig. 3.4: sliding variables (SDRE+ISMC)"):
    r"""The four components of :math:`w = (D_sG_1)^T\sigma` with :math:`\pm\varepsilon`
    (symmetric-log axis, linear within :math:`\pm\varepsilon`), and :math:`\|w\|/\varepsilon`."""
    eps = run.config.eps
    fig, axd = mosaic([["w1", "w2"], ["w3", "w4"], ["n", "n"]], figsize=(10, 7.6))
    fig.suptitle(_title(title) + r": $w = (D_sG_1)^T\sigma$, the switching variable of "
                 r"$u_1$ (not $\sigma$ itself)", fontsize=10)
    colour = COLOURS.get(run.scenario.name, "tab:blue")
    for k in range(4):
        ax = axd[f"w{k + 1}"]
        ax.plot(run.t, run.w[:, k], color=colour, lw=0.8, label=f"$w_{k + 1}$")
        pm_lines(ax, eps, rf"boundary layer $\pm\varepsilon = \pm${eps:g}")
        symlog_y(ax, eps, run.w[:, k])
        _mark_tail(ax, run)
        ax.set_ylabel(f"$w_{k + 1}$ {_W_UNITS[k]} (symlog)", fontsize=8)
        ax.set_xlabel("t [s]")
        legend(ax, loc="upper left")
    ax = axd["n"]
    # from the first tick on: sigma(0) = 0 exactly, which a log axis cannot show
    ax.semilogy(run.t[1:], np.linalg.norm(run.w[1:], axis=1) / eps, "k", lw=0.8,
                label=r"$\|w\|/\varepsilon$ (from $t = h$; $\sigma(0) = 0$)")
    _hline(ax, 1.0, r"layer edge $\|w\| = \varepsilon$", color="grey")
    _mark_tail(ax, run)
    ax.set_ylabel(r"$\|w\|/\varepsilon$ [-]")
    ax.set_xlabel("t [s]")
    legend(ax, loc="upper left")
    return fig


def controls_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.5: controls"):
    """delta_S, T_f, T_rr commanded; T_rl actual ((I + dG) u: 60 % for the uncertain plant)."""
    fig, axes = figure(2, 2, figsize=(10, 5.6))
    fig.suptitle(_title(title) + "; $T_{rl}$ as applied (60 % of the command for the "
                 "uncertain plant)", fontsize=10)
    for k, ax in enumerate(axes.flat):
        _plot_cases(ax, runs, lambda r, k=k: r.u_actual[:, k] if k == 3 else r.u[:, k])
        ax.set_ylabel(_INPUT_LABELS[k])
        ax.set_xlabel("t [s]")
        t_exit = _mark_tail(ax, runs)
        if t_exit is not None:
            # 20 ms short of the exit: the last ticks before it already chatter
            transient_inset(ax, t_exit - 0.02, _INPUT_LABELS[k].split(" [")[0] + " [N m]"
                            if k else _INPUT_LABELS[0], "inside the layer")
    figure_legend(fig, *axes.flat)
    return fig


def layer_radius_figure(run: BrakingRun, radius: np.ndarray):
    r"""The spectral radius of the held boundary-layer map against :math:`\|w\|/\varepsilon`
    (:func:`analysis.braking.sim_runs.layer_radius`): above 1 the 1 kHz layer loop is unstable."""
    fig, axes = figure(1, 1, figsize=(8, 3.4))
    ax = axes[0, 0]
    ax.semilogy(run.t, radius, "k", lw=0.8, label="spectral radius of the held layer map")
    ax.semilogy(run.t[1:], np.linalg.norm(run.w[1:], axis=1) / run.config.eps,
                color="tab:blue", lw=0.6, label=r"$\|w\|/\varepsilon$ (from $t = h$)")
    _hline(ax, 1.0, "1 (contraction lost / layer edge)", color="grey")
    _mark_tail(ax, run)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("radius, $\\|w\\|/\\varepsilon$ [-]")
    ax.set_title("SDRE+ISMC: the sampled layer loop against the sliding variable", fontsize=9)
    legend(ax, loc="lower left")
    return fig


def abscissa_figure(runs: Mapping[str, BrakingRun], v_c: float):
    """Closed-loop stability margin −max Re eig(A − BK) along each run, against V_x.

    ``runs`` maps a label (e.g. the SDC force ``chord`` / ``secant``) to a run."""
    fig, axes = figure(1, 1, figsize=(8, 3.4))
    ax = axes[0, 0]
    for (label, run), ls in zip(runs.items(), ("-", "--", "-.", ":"), strict=False):
        ax.semilogy(run.x[:, 0], -run.abscissa, ls=ls,
                    label=f"{label}: $-\\max\\,$Re eig$(A - BK)$")
    _vline(ax, v_c, f"$V_c$ = {v_c:.3f} m/s (chord slopes vanish at $\\lambda^*$)", color="grey")
    ax.set_xlabel("$V_x$ [m/s]")
    ax.set_ylabel("stability margin [1/s]")
    ax.invert_xaxis()
    ax.set_title("SDRE0 closed loop along the run (time runs right to left)", fontsize=9)
    legend(ax)
    return fig
