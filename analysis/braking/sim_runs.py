"""Cached chapter-3 runs and the measures the C3.sim.* claims are judged by.

Every check of :mod:`analysis.checks.c3_sim` asks :func:`braking_run` for the runs it
needs; one process simulates each (case, configuration) once (``functools.cache``), so
the several claims on the seed's three runs share them.

The measures are written down here, before any result is looked at, with the
criterion each qualitative word of the seed is held to (:data:`CRITERIA`).

Examples
--------
>>> from vehicle_workbench.proofs.options import default_interpretation
>>> config_for(default_interpretation()).sdc_force
'chord'
>>> refined(config_for(default_interpretation())).max_step
0.0005
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from types import MappingProxyType

import numpy as np

from vehicle_workbench.analysis.ledger import perturbation
from vehicle_workbench.proofs.options import Interpretation
from vehicle_workbench.sim.braking.closed_loop import (
    BrakingConfig,
    actuator_gain,
    simulate,
    weights,
)
from vehicle_workbench.sim.braking.ismc import ismc_law
from vehicle_workbench.sim.braking.loop_functions import loop_functions
from vehicle_workbench.sim.braking.run import BrakingRun
from vehicle_workbench.sim.braking.scenarios import CASES

__all__ = ["CRITERIA", "braking_run", "three_runs", "config_for", "refined", "first_exit",
           "common", "rms", "q_distance", "layer_radius", "settle_index", "window_note",
           "HOLDS", "HoldStudy", "hold_study"]

#: the criteria of the qualitative words, fixed before the simulations were run
CRITERIA = MappingProxyType({
    "much_larger": 2.0,     # "much larger / much smaller": a ratio of maxima of at least 2
    "not_achieved": 2.0,    # SDRE1's RMS slip error at least twice the others'
    "approximates": 0.10,   # RMS difference at most 10 % of the reference signal's RMS
    "helps": 0.10,          # Tf, Trr carry at least 10 % of the ISMC correction |u1| ...
    "helps_vs_decoupled": 2.0,  # ... and at least twice their share with the decoupled Ds
    "settle": 0.02,         # SDRE0's e7 has settled: within 2 % of |e7(0)| from then on
    "eps_factors": (2.0, 1.0, 0.5),  # epsilon = factor * the interpretation's eps
})


def braking_run(case: str, config: BrakingConfig) -> BrakingRun:
    """:func:`sim.braking.closed_loop.simulate`, once per process per (case, config).

    SDRE0 and SDRE1 do not use eps or the sliding matrix (their sigma, w are diagnostics),
    so their runs are shared across those options: simulated with the seed's eps and the
    decoupled Ds.
    """
    if not CASES[case].ismc:
        config = config.with_(eps=BrakingConfig.eps, ds_coupling=0.0)
    member = perturbation.current()
    return _run(case, perturbed(config, member), member)


def perturbed(config: BrakingConfig, member: str) -> BrakingConfig:
    """The configuration of a member of the ledger's perturbation family
    (:mod:`analysis.ledger.perturbation`): ``finer integration`` halves the largest step
    inside the hold and divides the tolerance by 10; ``other CARE backend`` makes the
    full CARE solves try scipy before slycot; the others change nothing here (``one BLAS
    thread`` acts on the process, and is a key of the cache)."""
    if member == "finer integration":
        return config.with_(max_step=config.max_step / 2, rtol=config.rtol / 10)
    if member == "other CARE backend":
        return config.with_(care_backends=("scipy", "slycot"))
    return config


@cache
def _run(case: str, config: BrakingConfig, member: str) -> BrakingRun:
    return simulate(case, config)


def three_runs(config: BrakingConfig) -> dict[str, BrakingRun]:
    """SDRE0, SDRE1 and SDRE+ISMC under one configuration."""
    return {case: braking_run(case, config) for case in CASES}


def config_for(interp: Interpretation, **setup) -> BrakingConfig:
    """The configuration of an interpretation (the seed's set-up unless ``setup``)."""
    return BrakingConfig.from_interpretation(interp, **setup)


def refined(config: BrakingConfig) -> BrakingConfig:
    """The convergence check's integration: maximal step inside the hold halved and the
    error tolerance divided by 100 (the hold, the controller and the plant unchanged)."""
    return config.with_(max_step=config.max_step / 2, rtol=config.rtol / 100)


def first_exit(run: BrakingRun) -> int | None:
    """Index of the first tick with ``||w|| > eps`` (None if the run stays in the layer)."""
    out = np.linalg.norm(run.w, axis=1) > run.config.eps
    return int(np.argmax(out)) if out.any() else None


def common(*runs: BrakingRun) -> int:
    """Number of ticks all runs have (the same tick grid from t = 0)."""
    return min(len(r.t) for r in runs)


def rms(values: np.ndarray) -> float:
    """Root mean square over the ticks (a time average: the grid is uniform)."""
    values = np.asarray(values, dtype=float)
    return float(np.sqrt(np.mean(values ** 2))) if values.size else float("nan")


def q_distance(a: BrakingRun, b: BrakingRun, n: int | None = None) -> float:
    r"""RMS over the first ``n`` common ticks of :math:`\sqrt{\Delta e_1^TQ\Delta e_1}` (Q
    of §3.3.2: the designer's own weighting of the state), :math:`\Delta e_1` the
    difference of the two state trajectories."""
    n = common(a, b) if n is None else n
    diff = a.x[:n] - b.x[:n]
    q = np.diag(weights()[0])
    return rms(np.sqrt(diff ** 2 @ q))


def layer_radius(run: BrakingRun) -> np.ndarray:
    r"""Spectral radius, per tick, of the held boundary-layer map of σ,
    :math:`I - \frac{h\rho}{\varepsilon}D_sG_1(I + \Delta G)(D_sG_1)^T`: inside the layer
    the 1 kHz controller updates σ by this matrix (plus bounded terms), so a radius above 1
    means the held layer loop is unstable even though the continuous-time one is not."""
    law = ismc_law(run.config.ds_coupling)
    lf = loop_functions(run.config.friction_velocity, run.config.sdc_force)
    unc = actuator_gain(run.scenario, run.config)
    h, eps = run.config.hold, run.config.eps
    out = np.full(len(run.t), np.nan)
    for k, (x, rho) in enumerate(zip(run.x, run.rho)):
        if not np.isfinite(rho):
            continue
        M = law.DsG1(np.diag(lf.plant(x)[1]))
        out[k] = np.max(np.abs(np.linalg.eigvals(np.eye(4) - h * rho / eps * M @ unc @ M.T)))
    return out


def settle_index(run: BrakingRun, column: int = 6) -> int:
    """First tick after which ``|x[:, column]|`` stays within CRITERIA['settle'] of its
    initial magnitude."""
    values = np.abs(run.x[:, column])
    out = np.nonzero(values > CRITERIA["settle"] * values[0])[0]
    return int(out[-1] + 1) if out.size else 0


def window_note(run: BrakingRun) -> str:
    """How the SDRE+ISMC run ended its boundary layer, in words (for details)."""
    k = first_exit(run)
    if k is None:
        return f"{run.scenario.name} stays in its boundary layer for the whole run"
    return (f"{run.scenario.name} leaves its boundary layer at t = {run.t[k]:.3f} s (V_x = "
            f"{run.x[k, 0]:.3f} m/s) and the held-layer radius there is "
            f"{layer_radius(run)[k]:.3g}")


#: the controller holds of the hold study (s): the seed's 1 kHz and two shorter ones
HOLDS = (1e-3, 5e-4, 2.5e-4)


@dataclass(frozen=True)
class HoldStudy:
    r"""Where SDRE+ISMC leaves its boundary layer, per controller hold h.

    The held layer map :math:`I - \frac{h\rho}{\varepsilon}D_sG_1(D_sG_1)^T`
    (:func:`layer_radius`) loses stability when :math:`h\rho\lambda_{max}/\varepsilon
    > 2` with :math:`\lambda_{max} \propto 1/V_x^2`, which predicts an exit speed
    :math:`\propto h^{1/2}`, going to 0 with h, if the loss is the hold's doing.
    ``exponent`` is the least-squares slope of log(exit speed) against log(h);
    ``exit_speed`` is NaN for a run that never leaves the layer.
    """

    holds: tuple[float, ...]
    exit_time: tuple[float, ...]
    exit_speed: tuple[float, ...]
    exponent: float


def hold_study(config: BrakingConfig, holds: tuple[float, ...] = HOLDS) -> HoldStudy:
    """Run SDRE+ISMC at each hold (largest integrator step at most the hold)."""
    times, speeds = [], []
    for h in holds:
        run = braking_run("SDRE+ISMC", config.with_(hold=h, max_step=min(config.max_step, h)))
        k = first_exit(run)
        times.append(float("nan") if k is None else float(run.t[k]))
        speeds.append(float("nan") if k is None else float(run.x[k, 0]))
    ok = np.isfinite(speeds)
    exponent = (float(np.polyfit(np.log(np.asarray(holds)[ok]), np.log(np.asarray(speeds)[ok]),
                                 1)[0]) if ok.sum() >= 2 else float("nan"))
    return HoldStudy(tuple(holds), tuple(times), tuple(speeds), exponent)
