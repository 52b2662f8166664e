"""Figures of the chapter-3 simulation, laid out like the seed's Figs. 3.2-3.9.

Each function takes ``{case: BrakingRun}`` (or one SDRE+ISMC run) and returns a
matplotlib figure: the first four states, the three slip errors, the four sliding
variables :math:`w = (D_sG_1)^T\\sigma` with the boundary layer, and the four controls
(Trl as the *actual* torque for the uncertain plant, as the seed plots it).
"""
from __future__ import annotations

import numpy as np

from vehicle_workbench.sim.braking.run import BrakingRun

__all__ = ["states_figure", "slips_figure", "sliding_figure", "controls_figure", "COLOURS"]

COLOURS = {"SDRE0": "k", "SDRE1": "tab:red", "SDRE+ISMC": "tab:blue"}
_STATE_LABELS = ("V_x [m/s]", "V_y [m/s]", "gamma [rad/s]", "delta [rad]")
_INPUT_LABELS = ("delta_S [rad]", "T_f [N m]", "T_rr [N m]", "T_rl (actual) [N m]")


def _grid(rows: int, cols: int, title: str):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.8 * rows), sharex=True,
                             squeeze=False)
    fig.suptitle(title, fontsize=10)
    return fig, axes.ravel()


def _legend(ax, runs) -> None:
    ends = {c: f"{c} ({r.stop.kind} {r.t_stop:.3f} s)" for c, r in runs.items()}
    ax.legend([ends[c] for c in runs], fontsize=7)


def states_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.2: first four states"):
    """V_x, V_y, gamma, delta of the three cases."""
    fig, axes = _grid(2, 2, title)
    for k, ax in enumerate(axes):
        for case, run in runs.items():
            ax.plot(run.t, run.x[:, k], COLOURS[case], lw=0.9)
        ax.set_ylabel(_STATE_LABELS[k], fontsize=8)
    _legend(axes[0], runs)
    for ax in axes[2:]:
        ax.set_xlabel("t [s]")
    return fig


def slips_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.3: slip errors"):
    """e5, e6, e7 = lambda - lambda* of the three cases."""
    fig, axes = _grid(1, 3, title)
    for k, ax in enumerate(axes):
        for case, run in runs.items():
            ax.plot(run.t, run.x[:, 4 + k], COLOURS[case], lw=0.9)
        ax.set_ylabel(("e5 (lambda_f)", "e6 (lambda_rr)", "e7 (lambda_rl)")[k], fontsize=8)
        ax.set_xlabel("t [s]")
    _legend(axes[0], runs)
    return fig


def sliding_figure(run: BrakingRun, title: str = "Fig. 3.4: sliding variables (SDRE+ISMC)"):
    """The four components of w = (Ds G1)' sigma with +-eps, and ||w||/eps."""
    fig, axes = _grid(2, 3, title)
    axes[5].set_visible(False)
    eps = run.config.eps
    for k, ax in enumerate(axes[:4]):
        ax.plot(run.t, run.w[:, k], COLOURS[run.scenario.name], lw=0.8)
        ax.axhline(eps, color="grey", ls=":", lw=0.8)
        ax.axhline(-eps, color="grey", ls=":", lw=0.8)
        ax.set_ylim(-3 * eps, 3 * eps)
        ax.set_ylabel(f"w{k + 1}", fontsize=8)
    axes[4].semilogy(run.t, np.maximum(np.linalg.norm(run.w, axis=1) / eps, 1e-12), "k", lw=0.8)
    axes[4].axhline(1, color="grey", ls=":")
    axes[4].set_ylabel("||w|| / eps", fontsize=8)
    for ax in axes[2:5]:
        ax.tick_params(labelbottom=True)
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    return fig


def controls_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.5: controls"):
    """delta_S, T_f, T_rr commanded; T_rl actual ((I + dG) u: 60 % for the uncertain plant)."""
    fig, axes = _grid(2, 2, title)
    for k, ax in enumerate(axes):
        for case, run in runs.items():
            sig = run.u_actual[:, k] if k == 3 else run.u[:, k]
            ax.plot(run.t, sig, COLOURS[case], lw=0.8)
        ax.set_ylabel(_INPUT_LABELS[k], fontsize=8)
    _legend(axes[0], runs)
    for ax in axes[2:]:
        ax.set_xlabel("t [s]")
    return fig
