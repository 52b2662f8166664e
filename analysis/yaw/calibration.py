r"""Calibration of the switching gain ρ of (4.24), which the seed does not give.

Two questions, answered separately:

1. **What the disturbance bound alone justifies.**  Assumption 4.1 asks
   :math:`|G_F\Delta u_F + d_{\rm eff}| \le \rho`.  Without faults,
   :math:`d_{\rm eff} = d + (\partial F_\gamma/\partial\gamma)D` (d enters through γ̇,
   :mod:`proofs.yaw.disturbance`), so
   :math:`\rho_d = (1 + 0.5 + 0.1) + \max_t|\partial F_\gamma/\partial\gamma|\cdot\sup|D|`
   suffices (the triangle bound; the certified :math:`\sup|d|` is smaller), with the
   yaw-damping gain taken along the simulated RSMC run (sampled).  The lumped Δ the run
   actually meets outside the detection windows (after each fault, before its alarm,
   no ρ can cover an undetected outage) is reported next to it.
2. **What reproduces the seed.**  The V(10 s) of RSMC and SMC against ρ on a grid from
   :math:`\rho_d` to 10, with the misfit = the larger relative deviation from the
   printed 24.48 and 16.3; the alarm time hardly depends on ρ and is shown, not fitted.

The ledger's detail uses the coarse :func:`ledger_grid` (its digits are the ledger's, the
same in every member of the perturbation family); the figure of the report and the
notebook ``yaw_sim`` use the finer :func:`figure_grid` through :func:`figure_calibration`,
so both draw the same study.

Examples
--------
>>> ledger_grid(2.07, 7.0)
(2.07, 4.0, 7.0, 10.0)
>>> len(figure_grid(2.07)), figure_grid(2.07, 7.25)[-5:]
(11, (7.25, 7.5, 8.0, 9.0, 10.0))
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import perturbation
from vehicle_workbench.analysis.yaw.sim_runs import RunKey, closed_loop_run
from vehicle_workbench.proofs.yaw.disturbance import disturbance_proof
from vehicle_workbench.sim.yaw.run import YawRun

__all__ = ["DisturbanceRho", "disturbance_rho", "detection_windows", "CalibrationRow",
           "Calibration", "calibration", "ledger_grid", "RHO_MAX", "FIGURE_RHO",
           "figure_grid", "figure_calibration"]

#: the top of the calibration range (the lead's brief: "from the disturbance bound up to 10")
RHO_MAX = 10.0
#: the ρ values of the calibration figure above the disturbance bound (finer around 7)
FIGURE_RHO = (3.0, 4.0, 5.0, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, RHO_MAX)


@dataclass(frozen=True)
class DisturbanceRho:
    """ρ from the disturbance alone, and the Δ a run actually meets.

    ``triangle`` = 1.6 + max|k| sup|D|; ``certified`` uses the certified sup|d|;
    ``max_damping`` = max_t |∂F_γ/∂γ| along the run (sampled); ``sampled_delta`` =
    max |Δ| outside the detection windows, at time ``t_sampled``.
    """

    triangle: float
    certified: float
    max_damping: float
    sup_D: float
    sup_d: float
    sampled_delta: float
    t_sampled: float


def detection_windows(run: YawRun) -> np.ndarray:
    """Mask of the times when some fault is active but not yet alarmed."""
    mask = np.zeros_like(run.t, dtype=bool)
    for fault in run.scenario.faults:
        t_alarm = run.alarms.get(fault.wheel, np.inf)
        mask |= (run.t >= fault.time) & (run.t <= t_alarm)
    return mask


def disturbance_rho(run: YawRun) -> DisturbanceRho:
    """:class:`DisturbanceRho` along ``run`` (an RSMC run)."""
    proof = disturbance_proof()
    sup_D = proof.sup_D[1]
    k = float(np.abs(run.signals["damping"]).max())
    outside = ~detection_windows(run)
    delta = np.where(outside, np.abs(run.signals["Delta"]), -np.inf)
    i = int(np.argmax(delta))
    return DisturbanceRho(float(proof.triangle_d) + k * sup_D, proof.sup_d[1] + k * sup_D, k,
                          sup_D, proof.sup_d[1], float(delta[i]), float(run.t[i]))


@dataclass(frozen=True)
class CalibrationRow:
    rho: float
    V_RSMC: float
    V_SMC: float
    alarm_RSMC: float | None
    misfit: float
    stopped: str


@dataclass(frozen=True)
class Calibration:
    """The ρ study: rows by ρ, the best row, and the disturbance-only ρ."""

    rows: tuple[CalibrationRow, ...]
    best: CalibrationRow
    disturbance: DisturbanceRho
    current: float

    def row(self, rho: float) -> CalibrationRow:
        return next(r for r in self.rows if r.rho == rho)

    def summary(self) -> str:
        """One paragraph for the ledger's details."""
        d = self.disturbance
        table = "; ".join(f"rho={r.rho:.3g}: V_RSMC={r.V_RSMC:.3f}, V_SMC={r.V_SMC:.3f}, "
                          f"alarm={_fmt(r.alarm_RSMC)}, misfit={100 * r.misfit:.2f}%"
                          + (f" ({r.stopped})" if r.stopped else "") for r in self.rows)
        return (f"rho = {self.current:g} (option yaw.rho; not in the seed). The disturbance "
                f"bound alone justifies rho >= {d.triangle:.3f} (1 + 0.5 + 0.1 = 1.6 plus "
                f"max|dF_gamma/dgamma| = {d.max_damping:.3f} 1/s along the RSMC run times "
                f"sup|D| = {d.sup_D:.5f}; with the certified sup|d| = {d.sup_d:.4f}: "
                f"{d.certified:.3f}); the lumped uncertainty the RSMC run meets outside the "
                f"detection windows is |Delta| <= {d.sampled_delta:.3f} (sampled, at t = "
                f"{d.t_sampled:.3f} s). Calibration against the printed V(10) (misfit = larger "
                f"relative deviation from 24.48 and 16.3): {table}. Best on this grid: rho = "
                f"{self.best.rho:.3g}.")


def _fmt(value) -> str:
    return "none" if value is None else f"{value:.5f}"


def ledger_grid(rho_d: float, current: float) -> tuple[float, ...]:
    """ρ values of the ledger's study: ρ_d, 4, 7, 10 and the current ρ, sorted."""
    return tuple(sorted({float(rho_d), 4.0, 7.0, RHO_MAX, float(current)}))


def figure_grid(rho_d: float, current: float | None = None) -> tuple[float, ...]:
    """ρ values of the calibration figure: ρ_d, :data:`FIGURE_RHO` and the current ρ, sorted.

    Parameters
    ----------
    rho_d : float
        The disturbance-only ρ (rounded as the ledger rounds it, to 3 digits).
    current : float, optional
        The ρ in use, added when it is not on the grid.

    Returns
    -------
    tuple of float
        11 values under the defaults (ρ_d ≈ 2.07 and ρ = 7).
    """
    extra = set() if current is None else {float(current)}
    return tuple(sorted({float(rho_d), *FIGURE_RHO} | extra))


def _misfit(V_RSMC: float, V_SMC: float) -> float:
    printed = CLAIMS["C4.sim.speed"].printed
    return max(abs(V_RSMC / float(printed["RSMC"]) - 1), abs(V_SMC / float(printed["SMC"]) - 1))


def calibration(base: RunKey, grid: tuple[float, ...] | None = None) -> Calibration:
    """The study for the one-fault scenario around ``base`` (its ρ is the current one).

    ``grid`` defaults to :func:`ledger_grid`; runs at the current ρ are the recorded,
    shared ones, the others record only their segment ends.  Cached per member of the
    ledger's perturbation family (:mod:`analysis.ledger.perturbation`): each member's
    study is made of its own runs, so the digits the ledger prints of it are the ones
    the members agree on.
    """
    return _calibration(base, grid, perturbation.current())


@cache
def _calibration(base: RunKey, grid: tuple[float, ...] | None, member: str) -> Calibration:
    if base.scenario != "one_fault" or base.config.scheme != "RSMC":
        raise ValueError("calibrate on the one-fault RSMC key")
    current = closed_loop_run(base)
    rho_d = disturbance_rho(current)
    grid = ledger_grid(round(rho_d.triangle, 3), base.config.rho) if grid is None else grid
    rows = []
    for rho in grid:
        record = rho == base.config.rho
        rsmc = closed_loop_run(base.with_(rho=rho), record=record)
        smc = closed_loop_run(base.with_(rho=rho, scheme="SMC"), record=record)
        stopped = ", ".join(f"{r.config.scheme} {r.stop.kind} at {r.stop.t:.3g} s"
                            for r in (rsmc, smc) if not r.stop.ok)
        vr, vs = rsmc.final("V"), smc.final("V")
        rows.append(CalibrationRow(float(rho), vr, vs, rsmc.alarms.get(4), _misfit(vr, vs),
                                   stopped))
    best = min(rows, key=lambda r: (bool(r.stopped), r.misfit))
    return Calibration(tuple(rows), best, rho_d, base.config.rho)


def figure_calibration(base: RunKey) -> Calibration:
    """The study on :func:`figure_grid` around ``base``: what the report's calibration
    figure and the notebook draw.

    The points it shares with :func:`ledger_grid` (ρ_d, 4, 7, 10) are the ledger's cached
    runs; each other point costs two simulations.

    Parameters
    ----------
    base : RunKey
        The one-fault RSMC key; its ρ is the current one.

    Returns
    -------
    Calibration
        The study, rows in increasing ρ.
    """
    rho_d = disturbance_rho(closed_loop_run(base))
    return calibration(base, figure_grid(round(rho_d.triangle, 3), base.config.rho))


calibration.cache_clear = _calibration.cache_clear  # type: ignore[attr-defined]
