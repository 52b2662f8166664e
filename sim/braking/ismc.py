r"""Numeric ISMC of §3.2 (3.12): the sliding matrix, the gain ρ, u1 with the boundary layer.

Everything is generated from :mod:`proofs.braking.ismc_reaching` (the matrix :math:`D_s(c)`, the
gain formula) and :mod:`sim.braking.functions` (:math:`f_1, G_1`):

.. math::
    w = (D_sG_1)^T\sigma, \qquad
    u_1 = \begin{cases} -\rho\,w/\|w\| & \|w\| > \varepsilon\\
                        -\rho\,w/\varepsilon & \|w\| \le \varepsilon \end{cases},\qquad
    \rho = \frac{\kappa\|u_0\| + \rho_d\|(D_sG_1)^{-1}\|_2 + \rho_g}{1 - \kappa}.

:func:`sigma_dot` evaluates :math:`\dot\sigma = D_s[\dot e_1 - f_1 - G_1u_0]` of the
uncertain plant from the generated functions (not from the proved closed form), so
:func:`reaching_margin` checks the proof against the simulated model.

Examples
--------
>>> import numpy as np
>>> ismc = ismc_law(0.0)
>>> G1s = np.diag([1 / 30, 0.01, 0.01, 0.01])
>>> rho = ismc.gain(np.array([0.0, 100.0, 100.0, 100.0]), G1s)
>>> round(rho, 6)  # (0.6 * 173.205 + 0.5 * 100 + 23) / 0.4
442.307621
>>> bool(ismc.u1(np.array([0.0, 0.0, 0.0, 1e-3]), rho, 5e-3)[3] == -rho * 0.2)
True
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.braking.ismc_reaching import (
    gain_expr,
    ismc_parameters,
    ismc_symbols,
    seed_uncertainty,
    sliding_Ds,
)

__all__ = ["IsmcLaw", "ismc_law", "seed_delta_G", "disturbance_spec", "disturbance",
           "sigma_dot", "reaching_margin", "worst_case_uncertainty"]


@dataclass(frozen=True)
class IsmcLaw:
    """The ISMC of one coupling ``c``: ``Ds`` (4 x 7), ``D`` (4 x 4), the seed's
    κ, ρd, ρg and the generated gain function ``rho(norm_u0, N)``."""

    c: float
    Ds: np.ndarray
    D: np.ndarray
    kappa: float
    rho_d: float
    rho_g: float
    _rho: object

    def DsG1(self, G1s: np.ndarray) -> np.ndarray:
        """:math:`D_sG_1 = D\\,G_1[3{:}7, :]` from the 4 x 4 lower block of G1."""
        return self.D @ G1s

    def gain(self, u0: np.ndarray, G1s: np.ndarray, N: float | None = None) -> float:
        """ρ at the control ``u0``; ``N`` = :math:`\\|(D_sG_1)^{-1}\\|_2` if already known."""
        if N is None:
            N = float(np.linalg.norm(np.linalg.inv(self.DsG1(G1s)), 2))
        return float(self._rho(float(np.linalg.norm(u0)), N))

    @staticmethod
    def u1(w: np.ndarray, rho: float, eps: float) -> np.ndarray:
        """The switching control with the boundary layer of width ``eps`` (§3.3.2)."""
        nw = float(np.linalg.norm(w))
        return -rho * w / (nw if nw > eps else eps)


@cache
def ismc_law(c: float = 0.0) -> IsmcLaw:
    """The ISMC with coupling ``c`` (option ``braking.ds_coupling``; 0 = decoupled)."""
    s = ismc_symbols()
    values = {k: float(v) for k, v in ismc_parameters().items()}
    Ds = np.array(sliding_Ds(sp.nsimplify(c)).tolist(), dtype=float)
    rho = sp.lambdify((s["norm_u0"], s["N"]), gain_expr().xreplace(ismc_parameters()))
    return IsmcLaw(float(c), Ds, Ds[:, 3:], values[s["kappa"]], values[s["rho_d"]],
                   values[s["rho_g"]], rho)


@cache
def seed_delta_G() -> np.ndarray:
    """ΔG = diag(0, 0, 0, -0.4) (the degraded rear-left torque)."""
    return np.array(seed_uncertainty().delta_G.tolist(), dtype=float)


@cache
def disturbance_spec() -> tuple[float, float, int]:
    """(amplitude, angular frequency, state row) of d: (0.5, 20, 6)."""
    unc = seed_uncertainty()
    return float(unc.amplitude), float(unc.omega), unc.row


def disturbance(t: float) -> np.ndarray:
    """d(t) = [0, ..., 0, 0.5 sin 20t] (on the λrl row)."""
    amp, omega, row = disturbance_spec()
    d = np.zeros(7)
    d[row] = amp * np.sin(omega * t)
    return d


def sigma_dot(fn, x, u0, u1, delta_G, d, law: IsmcLaw, params=None) -> np.ndarray:
    r""":math:`\dot\sigma = D_s[\dot e_1 - f_1 - G_1u_0]` with the uncertain plant
    :math:`\dot e_1 = f_1 + G_1(I + \Delta G)(u_0 + u_1) + d` (generated functions)."""
    f1, G1 = fn.f1(x, params), fn.G1(x, params)
    e1_dot = f1 + G1 @ ((np.eye(4) + delta_G) @ (u0 + u1)) + d
    return law.Ds @ (e1_dot - f1 - G1 @ u0)


def reaching_margin(fn, x, sigma, u0, delta_G, d, law: IsmcLaw, rho: float | None = None,
                    params=None) -> tuple[float, float]:
    r"""The margin :math:`-\rho_g\|w\| - \sigma^T\dot\sigma` of the reaching condition with
    the unit-vector law :math:`u_1 = -\rho w/\|w\|` (outside the layer), and ``‖w‖``.

    ``rho`` defaults to the gain formula at ``u0``; a smaller one shows the formula is
    needed.  A margin ≥ 0 means the condition holds at this point.
    """
    G1 = fn.G1(x, params)
    w = law.DsG1(G1[3:7]).T @ sigma
    rho = law.gain(u0, G1[3:7]) if rho is None else rho
    u1 = -rho * w / np.linalg.norm(w)
    sd = sigma_dot(fn, x, u0, u1, delta_G, d, law, params)
    nw = float(np.linalg.norm(w))
    return float(-law.rho_g * nw - sigma @ sd), nw


def worst_case_uncertainty(w, u0, G1s, law: IsmcLaw) -> tuple[np.ndarray, np.ndarray]:
    r"""ΔG and d at the edge of the premises that maximise :math:`\sigma^T\dot\sigma` for
    this w (module docstring of :mod:`proofs.braking.ismc_reaching`):
    :math:`\Delta G = -\kappa\hat w\hat w^T` (:math:`\|\Delta G\| = \kappa`,
    :math:`w^T(I + \Delta G)w = (1 - \kappa)\|w\|^2`; it also maximises
    :math:`w^T\Delta Gu_0` when :math:`u_0 \parallel -w`) and d on the δ/slip rows with
    :math:`D_sd = \rho_d\,M^Tw/\|M^Tw\|`, :math:`M = (D_sG_1)^{-1}`."""
    w = np.asarray(w, dtype=float)
    w_hat = w / np.linalg.norm(w)
    dG = -law.kappa * np.outer(w_hat, w_hat)
    M = np.linalg.inv(law.DsG1(G1s))
    v = M.T @ w
    d = np.zeros(7)
    d[3:7] = np.linalg.solve(law.D, law.rho_d * v / np.linalg.norm(v))
    return dG, d
