r"""The stabilizability-margin map of the braking SDC pair over (λ, V_x).

At straight braking (:math:`V_y = \gamma = \delta = 0`, all three wheels at slip λ,
:math:`e = \lambda - \lambda^*`) the margin :math:`\alpha^*` of
:func:`analysis.lmi._certificates.stabilizability_margin` is computed for the pair
:math:`(\tilde A, \tilde B) = (D^{-1}A_1D,\; D^{-1}G_1U)` on a (λ, V_x) grid.

Scaling (the margin is not scale-invariant, so the units are a modelling choice, written
down here).  States in units of their envelope range (``ENVELOPE``: V_x 35 m/s, δ 0.2
rad, slip 1) and 1 m/s, 1 rad/s for :math:`V_y, \gamma` (the seed gives no range);
inputs in units of a budget: :math:`|\delta_S| \le 0.2` rad (the envelope) and
:math:`|T_\alpha| \le c_1F_{z\alpha}R_w`, the largest torque the road can react, since
the Burckhardt curve never exceeds :math:`c_1`.  :math:`P \succeq I` then bounds the
gain in these units.  Raw SI units make the torque columns of :math:`G_1` about 1e-2
and the map flat; the SDRE's own Q, R (a 1e11 spread) make the LMI too
ill-conditioned to solve.

Method.  :func:`analysis.lmi._certificates.riccati_margin` gives α* at every grid point (Brent on a
CARE, about 10 ms); :func:`analysis.lmi._certificates.certify_margin` then solves the LMI once at
``(1 - slack)·α*`` (for α* > 0) on every ``certify_every``-th point of each axis, so the
plotted value is LMI-certified there to within the slack.  Both are numerical
(floating-point) evidence, not interval proofs.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from threadpoolctl import threadpool_limits

from vehicle_workbench.analysis.lmi import certify_margin, riccati_margin
from vehicle_workbench.proofs.braking.parameters import (
    ENVELOPE,
    braking_parameters,
    braking_symbols,
)
from vehicle_workbench.sim.braking.functions import braking_functions

__all__ = ["margin_scaling", "scaled_pair", "MarginMap", "margin_map", "DEFAULT_SPEEDS",
           "DEFAULT_SLIPS"]

#: the notebook's grid: 1 m/s and 0.0025 slip steps
DEFAULT_SPEEDS = np.linspace(1.0, 35.0, 35)
DEFAULT_SLIPS = np.linspace(0.0, 0.3, 121)


@cache
def margin_scaling() -> tuple[np.ndarray, np.ndarray]:
    """``(D, U)``: state scales and input budgets (see the module docstring)."""
    p, s = braking_parameters(), braking_symbols()
    D = np.diag([ENVELOPE["V_x"][1], 1.0, 1.0, ENVELOPE["delta"][1],
                 ENVELOPE["lambda"][1], ENVELOPE["lambda"][1], ENVELOPE["lambda"][1]])
    torque = [float(p[s["c_1"]] * p[s[f"F_z{w}"]] * p[s["R_w"]]) for w in ("f", "rr", "rl")]
    U = np.diag([ENVELOPE["delta"][1], *torque])
    return D, U


def scaled_pair(fn, speed: float, slip: float) -> tuple[np.ndarray, np.ndarray]:
    """:math:`(D^{-1}A_1D, D^{-1}G_1U)` at straight braking, every wheel at ``slip``."""
    D, U = margin_scaling()
    lam_star = float(braking_parameters()[braking_symbols()["lambda_star"]])
    e = slip - lam_star
    x = [speed, 0.0, 0.0, 0.0, e, e, e]
    Dinv = np.diag(1 / np.diag(D))
    return Dinv @ fn.A1(x) @ D, Dinv @ fn.G1(x) @ U


@dataclass(frozen=True)
class MarginMap:
    """α* on the grid: ``alpha[i, j]`` at ``slips[i]``, ``speeds[j]`` (Riccati value);
    ``attempted`` where the LMI was solved, ``certified`` the LMI-certified lower bound
    there (NaN where the certificate failed or was not attempted); ``slack`` the relative
    step below α* the LMI was asked to certify."""

    friction: str
    sdc_force: str
    speeds: np.ndarray
    slips: np.ndarray
    alpha: np.ndarray
    attempted: np.ndarray
    certified: np.ndarray
    slack: float

    def valley(self) -> np.ndarray:
        """Per speed, the grid slip where α* is smallest (NaN where that is a grid edge)."""
        k = np.argmin(self.alpha, axis=0)
        out = self.slips[k].astype(float)
        out[(k == 0) | (k == len(self.slips) - 1)] = np.nan
        return out

    def certified_fraction(self) -> float:
        """Share of the attempted LMI certificates that succeeded."""
        return float(np.sum(~np.isnan(self.certified)) / max(1, np.sum(self.attempted)))


def margin_map(friction: str = "lambda_v", sdc_force: str = "chord", speeds=None,
               slips=None, certify_every: int = 4, slack: float = 0.01) -> MarginMap:
    """Compute the map (see the module docstring); ``certify_every = 0`` skips the LMI.

    BLAS runs single-threaded here: every solve is of a 7 x 7 or 11 x 11 matrix, where
    threads only cost.  With OpenBLAS's default (one thread per core) on a loaded
    2-core machine one Riccati point took 351 ms instead of 22 ms, and the map 227 s.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _margin_map(friction, sdc_force, speeds, slips, certify_every, slack)


def _margin_map(friction: str, sdc_force: str, speeds, slips, certify_every: int,
                slack: float) -> MarginMap:
    fn = braking_functions(friction, sdc_force)
    speeds = DEFAULT_SPEEDS if speeds is None else np.asarray(speeds, dtype=float)
    slips = DEFAULT_SLIPS if slips is None else np.asarray(slips, dtype=float)
    alpha = np.empty((len(slips), len(speeds)))
    attempted = np.zeros(alpha.shape, dtype=bool)
    if certify_every:
        attempted[::certify_every, ::certify_every] = True
    certified = np.full_like(alpha, np.nan)
    for j, v in enumerate(speeds):
        hint = None
        for i, lam in enumerate(slips):
            A, B = scaled_pair(fn, v, lam)
            alpha[i, j] = hint = riccati_margin(A, B, hint=hint)
            if attempted[i, j]:
                res = certify_margin(A, B, alpha[i, j] - slack * abs(alpha[i, j]))
                if res.status == "feasible":
                    certified[i, j] = res.alpha
    return MarginMap(friction, sdc_force, speeds, slips, alpha, attempted, certified, slack)
