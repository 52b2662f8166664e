r"""Data of the chapter-4 proof figures, computed once for the report and the notebooks.

The ledger's checks (:mod:`analysis.checks.c4_proofs`, :mod:`analysis.checks.c4_beta`)
and the notebooks ``yaw_rsmc`` and ``beta_bound`` draw the same figures of
:mod:`analysis.yaw.sim_figures` from these functions, so that what the report shows and
what a notebook shows are the same numbers:

* :func:`gain_zero_set_curves`: the gains :math:`g_i` of (4.10) with every wheel at the
  same slip (C4.reldeg, ``c4_gain_zero_set``);
* :func:`sliding_margin_curves`: the margin :math:`-\eta|\sigma| - \sigma\dot\sigma` of
  (4.25) under the sat law (C4.sliding, ``c4_sliding_margin``);
* :func:`beta_bound_curves`: β(t) of (4.26) under the lane change in the proved closed
  form, with each certified maximum (C4.beta_bound, ``c4_beta_bound``).

Examples
--------
>>> m = sliding_margin_curves(7.0, 1.0, 0.1)
>>> m.margin.shape, round(float(m.margin.min()), 4)
((1201, 3), -0.2)
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound
from vehicle_workbench.proofs.yaw.magic_formula import peak_slip
from vehicle_workbench.proofs.yaw.model import wheel_speed
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.functions import yaw_functions
from vehicle_workbench.sim.yaw.side_slip import beta_closed_form

__all__ = ["GainZeroSet", "gain_zero_set_curves", "SlidingMargin", "sliding_margin_curves",
           "BetaBoundCurves", "beta_bound_curves", "seed_beta_bound", "GAIN_SPEED"]

#: the speed of the gain figure (m/s): the seed's initial speed
GAIN_SPEED = 30.0


class GainZeroSet(NamedTuple):
    """The gains of (4.10) against the common slip of all wheels.

    Attributes
    ----------
    slips :
        Slip ratios λ, (n,).
    g :
        :math:`g_1, \\dots, g_4` at each slip, (n, 4), in rad/(s² N m).
    peak :
        The peak slip λ* of the longitudinal Magic Formula (the midpoint of its enclosure).
    """

    slips: np.ndarray
    g: np.ndarray
    peak: float


def gain_zero_set_curves(units: str = "percent_degree", mz: str = "physical",
                         slips: np.ndarray | None = None) -> GainZeroSet:
    r"""The gains :math:`g_i` of (4.10) with every wheel at slip λ, at V = :data:`GAIN_SPEED`,
    β = γ = δ = 0 (the generated functions of ``units`` and ``mz``).

    Parameters
    ----------
    units, mz :
        The options ``yaw.tyre_units`` and ``yaw.mz_form``.
    slips :
        The slips to evaluate at; default 601 values on [-0.3, 0.3].

    Returns
    -------
    GainZeroSet
        ``(slips, g, peak)``: unpack it into :func:`analysis.yaw.sim_figures.fig_gain_zero_set`.
    """
    fns = yaw_functions(units, mz)
    slips = np.linspace(-0.3, 0.3, 601) if slips is None else np.asarray(slips, dtype=float)
    R_w = float(yaw_parameters()[yaw_symbols()["R_w"]])
    g = np.array([fns.G([GAIN_SPEED, 0.0, 0.0]
                        + [float(wheel_speed(GAIN_SPEED, float(lam), R_w))] * 4, 0.0)
                  for lam in slips], dtype=float)
    return GainZeroSet(slips, g, float(peak_slip(units).value))


class SlidingMargin(NamedTuple):
    r"""The margin :math:`-\eta|\sigma| - \sigma\dot\sigma` of (4.25) under the sat law.

    Attributes
    ----------
    s :
        :math:`\sigma/\varepsilon`, (n,).
    thetas :
        :math:`\Delta/\rho` of each curve, (k,).
    margin :
        The margin at each ``s`` (rows) and ``theta`` (columns), (n, k).
    rho, eta, epsilon :
        The gains.
    """

    s: np.ndarray
    thetas: tuple[float, ...]
    margin: np.ndarray
    rho: float
    eta: float
    epsilon: float


def sliding_margin_curves(rho: float, eta: float, epsilon: float,
                          thetas: tuple[float, ...] = (-1.0, 0.0, 1.0),
                          s: np.ndarray | None = None) -> SlidingMargin:
    r"""The margin of (4.25) for the closed loop
    :math:`\dot\sigma = \Delta - (\rho+\eta)\,\mathrm{sat}(\sigma/\varepsilon)`,
    :math:`\Delta = \theta\rho`, on :math:`\sigma/\varepsilon` = ``s`` (default 1201 values
    on [-3, 3]); inside the layer it is :func:`proofs.yaw.rsmc_law.layer_margin`."""
    s = np.linspace(-3.0, 3.0, 1201) if s is None else np.asarray(s, dtype=float)
    sigma = s * epsilon
    columns = []
    for theta in thetas:
        sigma_dot = theta * rho - (rho + eta) * np.clip(s, -1.0, 1.0)
        columns.append(-eta * np.abs(sigma) - sigma * sigma_dot)
    return SlidingMargin(s, tuple(float(t) for t in thetas), np.column_stack(columns),
                         float(rho), float(eta), float(epsilon))


class BetaBoundCurves(NamedTuple):
    """β(t) of (4.26) per coefficient reading and each certified maximum.

    Attributes
    ----------
    curves :
        Reading (``printed``, ``physical``) -> (t, β(t)) of the proved closed form.
    bounds :
        Reading -> certified :math:`\\max_t|\\beta|` (the midpoint of its enclosure).
    seed_bound :
        The seed's printed bound (claim C4.beta_bound).
    """

    curves: dict[str, tuple[np.ndarray, np.ndarray]]
    bounds: dict[str, float]
    seed_bound: float


def seed_beta_bound() -> float:
    """The seed's printed :math:`\\max_t|\\beta|` of (4.26) (0.3678), from the claims table."""
    return float(CLAIMS["C4.beta_bound"].printed["max_abs_beta"])


def beta_bound_curves(readings: tuple[str, ...] = ("printed", "physical"), speed: int = 30,
                      times: np.ndarray | None = None) -> BetaBoundCurves:
    """β(t) of (4.26) under the lane change, closed form (exact), for each reading.

    Parameters
    ----------
    readings :
        The coefficient readings (option ``yaw.beta_coeffs``).
    speed :
        V in m/s.
    times :
        Sample times; default 10 001 values on [0, 10] (1 ms, the grid of
        :func:`sim.yaw.side_slip.simulate_side_slip`).

    Returns
    -------
    BetaBoundCurves
        ``(curves, bounds, seed_bound)``: unpack it into
        :func:`analysis.yaw.sim_figures.fig_beta_bound`.
    """
    times = np.linspace(0.0, 10.0, 10_001) if times is None else np.asarray(times, dtype=float)
    curves = {which: (times, beta_closed_form(which, speed)(times)) for which in readings}
    bounds = {which: float(beta_bound(which, speed).value) for which in readings}
    return BetaBoundCurves(curves, bounds, seed_beta_bound())
