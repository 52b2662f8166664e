r"""Numeric reliable SMC law (4.24) and sliding rate (4.23), generated from
:mod:`proofs.yaw.rsmc_law`.

``rsmc_control(H)`` returns the commanded torques of the healthy wheels; the faulty ones
are not commanded by (4.24).  ``sliding_rate`` evaluates (4.23),
:math:`\dot\sigma = \phi + G u + d - \ddot\gamma_d + k_2\dot e`, at any applied torque
vector, so a closed-loop step can be checked against the proved
:math:`\dot\sigma = \Delta - (\rho+\eta)\mathrm{sat}(\sigma/\varepsilon)`.

Examples
--------
>>> law = rsmc_control((1, 2, 3, 4))
>>> G = np.array([-0.5, 0.5, -0.5, 0.5])
>>> u = law(phi=1.0, G=G, u_hat=np.zeros(4), gamma_dd_d=0.0, e_dot=0.0, sigma=0.0, rho=7.0)
>>> float(G @ u)  # G_H u_H = -(phi + ...) when sigma = 0
-1.0
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.yaw.model import wheel_speed
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.proofs.yaw.rsmc_law import law_symbols, rsmc_law

__all__ = ["rsmc_control", "sliding_rate", "seed_gains", "SlidingCase", "ReachingEvaluation",
           "evaluate_case", "build_case"]


@cache
def seed_gains() -> dict[str, float]:
    """η, ε and k_2 of §4.3 as floats (ρ is an interpretation option, passed explicitly)."""
    p, s = yaw_parameters(), yaw_symbols()
    return {name: float(p[s[name]]) for name in ("eta", "epsilon", "k_2")}

@cache
def _wheel_radius() -> float:
    return float(yaw_parameters()[yaw_symbols()["R_w"]])


_SCALARS = ("phi", "gamma_dd_d", "e_dot", "sigma", "rho", "eta", "epsilon", "k_2")


@cache
def rsmc_control(healthy: tuple[int, ...]) -> Callable[..., np.ndarray]:
    r"""The law (4.24) with sat(σ/ε) for the healthy set ``healthy`` (wheel numbers).

    The returned function takes keyword arguments ``phi`` (float), ``G`` (4,),
    ``u_hat`` (4,; only the faulty entries are used), ``gamma_dd_d``, ``e_dot``,
    ``sigma``, ``rho`` and optionally ``eta``, ``epsilon``, ``k_2`` (seed values by
    default), and returns :math:`u_H`, shape (k,), in the order of ``healthy``.
    """
    law = rsmc_law(tuple(healthy))
    s = law_symbols()
    g = [s[f"g_{i}"] for i in range(1, 5)]
    u_hat = [s[f"u_hat_{i}"] for i in range(1, 5)]
    args = [g, u_hat] + [s[n] for n in _SCALARS]
    fn = sp.lambdify(args, list(law.u_H), modules="math", cse=True)

    gains = seed_gains()

    def control(*, phi, G, u_hat, gamma_dd_d, e_dot, sigma, rho, eta=gains["eta"],
                epsilon=gains["epsilon"], k_2=gains["k_2"]):
        return np.array(fn(list(G), list(u_hat), phi, gamma_dd_d, e_dot, sigma, rho, eta,
                           epsilon, k_2), dtype=float)
    return control


@cache
def _sliding_rate_fn() -> Callable:
    law = rsmc_law((1, 2, 3, 4))  # (4.23) does not depend on the split
    s = law_symbols()
    g = [s[f"g_{i}"] for i in range(1, 5)]
    args = [g, list(law.torques), s["phi"], s["d"], s["gamma_dd_d"], s["e_dot"], s["k_2"]]
    return sp.lambdify(args, law.sigma_dot, modules="math", cse=True)


def sliding_rate(*, phi, G, u, d, gamma_dd_d, e_dot, k_2=None) -> float:
    r""":math:`\dot\sigma` of (4.23) at the applied torques ``u`` (4,) (k_2: seed value)."""
    k_2 = seed_gains()["k_2"] if k_2 is None else k_2
    return float(_sliding_rate_fn()(list(G), list(u), phi, d, gamma_dd_d, e_dot, k_2))


@dataclass(frozen=True)
class SlidingCase:
    r"""One concrete situation of the closed loop (4.23)-(4.24), for replay.

    ``x`` (7,), ``delta``, ``delta_dot``; the split ``healthy``; the diagnosed faulty
    torques ``u_hat`` (4,) and their errors ``Delta_u`` (4,; zero on H); the
    disturbance ``d``; the reference term ``gamma_dd_d``; ``e`` and ``sigma`` (then
    :math:`\dot e = \sigma - k_2e`); the switching gain ``rho``.
    """

    x: tuple[float, ...]
    delta: float
    delta_dot: float
    healthy: tuple[int, ...]
    u_hat: tuple[float, ...]
    Delta_u: tuple[float, ...]
    d: float
    gamma_dd_d: float
    e: float
    sigma: float
    rho: float

    @property
    def faulty(self) -> tuple[int, ...]:
        return tuple(i for i in (1, 2, 3, 4) if i not in self.healthy)


@dataclass(frozen=True)
class ReachingEvaluation:
    """σ̇ and the margin −η|σ| − σσ̇ of a :class:`SlidingCase`, from generated functions.

    ``Delta`` is :math:`G_F\\Delta u_F + d` (Assumption 4.1 asks |Delta| ≤ ρ);
    ``tolerance`` bounds the floating-point error of the margin: 1e-12 |σ| times the sum
    of the magnitudes of the terms of σ̇ (a few thousand ulps).
    """

    case: SlidingCase
    u: np.ndarray
    G: np.ndarray
    phi: float
    Delta: float
    sigma_dot: float
    margin: float
    tolerance: float


def evaluate_case(case: SlidingCase, functions, eta=None, epsilon=None, k_2=None
                  ) -> ReachingEvaluation:
    """Apply (4.24) to ``case`` with the generated φ, G of ``functions`` and evaluate σ̇."""
    gains = seed_gains()
    eta = gains["eta"] if eta is None else eta
    epsilon = gains["epsilon"] if epsilon is None else epsilon
    k_2 = gains["k_2"] if k_2 is None else k_2
    G = functions.G(case.x, case.delta)
    phi = functions.phi(case.x, case.delta, case.delta_dot)
    e_dot = case.sigma - k_2 * case.e
    u_H = rsmc_control(case.healthy)(phi=phi, G=G, u_hat=case.u_hat,
                                     gamma_dd_d=case.gamma_dd_d, e_dot=e_dot,
                                     sigma=case.sigma, rho=case.rho, eta=eta,
                                     epsilon=epsilon, k_2=k_2)
    u = np.zeros(4)
    for i, value in zip(case.healthy, u_H):
        u[i - 1] = value
    for i in case.faulty:
        u[i - 1] = case.u_hat[i - 1] + case.Delta_u[i - 1]
    sigma_dot = sliding_rate(phi=phi, G=G, u=u, d=case.d, gamma_dd_d=case.gamma_dd_d,
                             e_dot=e_dot, k_2=k_2)
    Delta = float(sum(G[i - 1] * case.Delta_u[i - 1] for i in case.faulty) + case.d)
    margin = -eta * abs(case.sigma) - case.sigma * sigma_dot
    scale = (abs(phi) + float(np.abs(G * u).sum()) + abs(case.d) + abs(case.gamma_dd_d)
             + abs(k_2 * e_dot) + case.rho + eta)
    return ReachingEvaluation(case, u, G, phi, Delta, sigma_dot, margin,
                              1e-12 * abs(case.sigma) * scale)


def build_case(functions, *, V, beta, gamma, slips, delta, delta_dot, healthy, u_hat,
               theta, d, spread, gamma_dd_d, e, sigma, rho) -> SlidingCase:
    r"""A :class:`SlidingCase` whose uncertainty is :math:`\Delta = \theta\rho` exactly.

    The wheel speeds follow from the slips (:func:`proofs.yaw.model.wheel_speed`).
    :math:`\Delta u_F` is ``spread`` (4,; any direction) with its component along
    :math:`G_F` replaced so that :math:`G_F\Delta u_F + d = \theta\rho`; with no faulty
    wheel, d itself is set to θρ.  |θ| ≤ 1 satisfies Assumption 4.1, |θ| > 1 violates it.
    """
    R_w = _wheel_radius()
    omega = [float(wheel_speed(V, lam, R_w)) for lam in slips]
    x = (float(V), float(beta), float(gamma), *omega)
    faulty = [i for i in (1, 2, 3, 4) if i not in healthy]
    Delta_u = np.zeros(4)
    target = theta * rho
    if faulty:
        G_F = functions.G(x, delta)[[i - 1 for i in faulty]]
        w = np.asarray([spread[i - 1] for i in faulty], dtype=float)
        norm2 = float(G_F @ G_F)
        w = w - (G_F @ w) / norm2 * G_F + (target - d) / norm2 * G_F
        for i, value in zip(faulty, w):
            Delta_u[i - 1] = value
    else:
        d = target
    return SlidingCase(x, float(delta), float(delta_dot), tuple(sorted(healthy)),
                       tuple(float(v) for v in u_hat), tuple(Delta_u), float(d),
                       float(gamma_dd_d), float(e), float(sigma), float(rho))
