r"""The reliable SMC law (4.24), its pseudo-inverse and the sliding inequality (4.25).

With the actuators split into a healthy set H (k ≥ 1 of them) and a faulty set F,
:math:`\ddot\gamma = \phi + G_Hu_H + G_Fu_F + d` (4.19), :math:`u_F = \hat u_F + \Delta u_F`
(4.20), :math:`e = \gamma - \gamma_d`, :math:`\sigma = \dot e + k_2e` (4.22), so (4.23)

.. math:: \dot\sigma = \phi + G_Hu_H + G_F(\hat u_F + \Delta u_F) + d - \ddot\gamma_d + k_2\dot e .

The law (4.24), with :math:`G_H^+ = G_H^T(G_HG_H^T)^{-1}` and the boundary layer of §4.3,

.. math:: u_H = -G_H^+\bigl[\phi + G_F\hat u_F - \ddot\gamma_d + k_2\dot e
          + (\rho + \eta)\,\mathrm{sat}(\sigma/\varepsilon)\bigr],
          \qquad \mathrm{sat}(z) = \tfrac12(|z + 1| - |z - 1|),

gives :math:`\dot\sigma = \Delta - (\rho+\eta)\,\mathrm{sat}(\sigma/\varepsilon)` with
:math:`\Delta = G_F\Delta u_F + d` whenever :math:`G_H \ne 0` (then
:math:`G_HG_H^+ = 1`).  Under Assumption 4.1, :math:`|\Delta| \le \rho`:

* outside the layer (:math:`|\sigma| \ge \varepsilon`, where sat = sgn), and everywhere
  for the sgn law as printed,
  :math:`-\eta|\sigma| - \sigma\dot\sigma = |\sigma|(\rho - \mathrm{sgn}(\sigma)\Delta) \ge 0`,
  i.e. (4.25) :math:`\sigma\dot\sigma \le -\eta|\sigma|`;
* inside (:math:`|\sigma| < \varepsilon`),
  :math:`\dot\sigma = \Delta - (\rho+\eta)\sigma/\varepsilon` and only
  :math:`\sigma\dot\sigma \le |\sigma|\,(\rho - (\rho+\eta)|\sigma|/\varepsilon)` holds:
  (4.25) fails (e.g. :math:`\Delta = \rho`, :math:`\sigma = \varepsilon/2`); |σ| decreases
  while :math:`|\sigma| > \rho\varepsilon/(\rho+\eta)`, so the layer is positively invariant
  and :math:`|\sigma| \le \rho\varepsilon/(\rho+\eta)` is attractive, but σ = 0 is not reached.

Examples
--------
>>> law = rsmc_law((1, 2, 3))
>>> law.faulty
(4,)
>>> sliding_proof().outside
(0, 0)
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from itertools import combinations
from types import MappingProxyType

import sympy as sp

from vehicle_workbench.proofs.yaw.parameters import yaw_symbols

__all__ = ["sat", "law_symbols", "all_splits", "RsmcLaw", "rsmc_law", "pinv_proof",
           "SlidingProof", "sliding_proof", "layer_margin"]

WHEELS = (1, 2, 3, 4)


def sat(z: sp.Expr) -> sp.Expr:
    r""":math:`\mathrm{sat}(z) = \tfrac12(|z+1| - |z-1|) = \min(1, \max(-1, z))`."""
    return (sp.Abs(z + 1) - sp.Abs(z - 1)) / 2


@cache
def law_symbols() -> Mapping[str, sp.Symbol]:
    """The symbols of (4.19)-(4.25), keyed by name (g_i, u_hat_i, Delta_u_i per wheel)."""
    s = yaw_symbols()
    out = {"phi": sp.Symbol("phi", real=True), "d": sp.Symbol("d", real=True),
           "gamma_dd_d": sp.Symbol("gamma_dd_d", real=True),
           "e_dot": sp.Symbol("e_dot", real=True), "sigma": sp.Symbol("sigma", real=True),
           "rho": sp.Symbol("rho", nonnegative=True), "eta": s["eta"],
           "epsilon": s["epsilon"], "k_2": s["k_2"]}
    for i in WHEELS:
        out[f"g_{i}"] = sp.Symbol(f"g_{i}", real=True)
        out[f"u_hat_{i}"] = sp.Symbol(f"u_hat_{i}", real=True)
        out[f"Delta_u_{i}"] = sp.Symbol(f"Delta_u_{i}", real=True)
    return MappingProxyType(out)


def all_splits() -> tuple[tuple[int, ...], ...]:
    """Every healthy set H with k ≥ 1 (15 of them), as sorted wheel numbers."""
    return tuple(h for k in range(4, 0, -1) for h in combinations(WHEELS, k))


@dataclass(frozen=True)
class RsmcLaw:
    """(4.24) for one split, and (4.23) with it substituted.

    Attributes
    ----------
    G_H, G_H_pinv :
        1×k row and its pseudo-inverse :math:`G_H^T(G_HG_H^T)^{-1}` (k×1).
    u_H, u_H_sign :
        The law with sat(σ/ε) (as simulated) and with sgn(σ) (as printed), k×1.
    sigma_dot :
        (4.23) as a function of the applied torques ``torques`` (T_1..T_4), for the
        numeric evaluation of σ̇ at any u.
    closed_loop :
        ``cancel(σ̇|_{u_H = law, u_F = û_F + Δu_F} − (Δ − (ρ+η) sat(σ/ε)))``: ``0`` is the
        proof that the law leaves only the uncertainty and the switching term.
    """

    healthy: tuple[int, ...]
    faulty: tuple[int, ...]
    G_H: sp.Matrix
    G_H_pinv: sp.Matrix
    u_H: sp.Matrix
    u_H_sign: sp.Matrix
    torques: tuple[sp.Symbol, ...]
    sigma_dot: sp.Expr
    closed_loop: sp.Expr


@cache
def rsmc_law(healthy: tuple[int, ...]) -> RsmcLaw:
    """Build (4.24) for the healthy set ``healthy`` (wheel numbers 1-4, k ≥ 1)."""
    healthy = tuple(sorted(healthy))
    if not healthy or not set(healthy) <= set(WHEELS) or len(set(healthy)) != len(healthy):
        raise ValueError(f"healthy set must be a nonempty subset of {WHEELS}, got {healthy}")
    faulty = tuple(i for i in WHEELS if i not in healthy)
    s = law_symbols()
    g = {i: s[f"g_{i}"] for i in WHEELS}
    G_H = sp.Matrix([[g[i] for i in healthy]])
    G_H_pinv = G_H.T / (G_H * G_H.T)[0, 0]
    G_F_uhat = sum((g[i] * s[f"u_hat_{i}"] for i in faulty), sp.Integer(0))
    core = s["phi"] + G_F_uhat - s["gamma_dd_d"] + s["k_2"] * s["e_dot"]
    gain = s["rho"] + s["eta"]
    u_H = -G_H_pinv * (core + gain * sat(s["sigma"] / s["epsilon"]))
    u_H_sign = -G_H_pinv * (core + gain * sp.sign(s["sigma"]))
    T = sp.symbols("T_1:5", real=True)
    sigma_dot = (s["phi"] + sum(g[i] * T[i - 1] for i in WHEELS) + s["d"] - s["gamma_dd_d"]
                 + s["k_2"] * s["e_dot"])
    applied = {T[i - 1]: u_H[healthy.index(i)] for i in healthy}
    applied |= {T[i - 1]: s[f"u_hat_{i}"] + s[f"Delta_u_{i}"] for i in faulty}
    Delta = sum((g[i] * s[f"Delta_u_{i}"] for i in faulty), sp.Integer(0)) + s["d"]
    expected = Delta - gain * sat(s["sigma"] / s["epsilon"])
    closed = sp.cancel(sp.together(sigma_dot.subs(applied) - expected))
    return RsmcLaw(healthy, faulty, G_H, G_H_pinv, u_H, u_H_sign, T, sigma_dot, closed)


@cache
def pinv_proof(healthy: tuple[int, ...]) -> Mapping[str, sp.Expr]:
    r"""Residuals proving :math:`G_HG_H^+ = 1` and that :math:`G_H^+` is the Moore-Penrose inverse.

    Valid where :math:`G_HG_H^T = \sum_{i\in H} g_i^2 \ne 0`, i.e. :math:`G_H \ne 0`
    (rank 1); at :math:`G_H = 0` the formula divides by zero.  Keys ``identity``
    (:math:`G_HG_H^+ - 1`) and ``penrose_1..4`` (:math:`AXA - A`, :math:`XAX - X`,
    :math:`(AX)^T - AX`, :math:`(XA)^T - XA` with A = G_H, X = G_H^+); all ``0``.
    """
    law = rsmc_law(healthy)
    A, X = law.G_H, law.G_H_pinv
    simp = lambda M: sp.simplify(M)  # noqa: E731 - one-liner used four times
    out = {"identity": sp.cancel((A * X)[0, 0] - 1),
           "penrose_1": simp(A * X * A - A), "penrose_2": simp(X * A * X - X),
           "penrose_3": simp((A * X).T - A * X), "penrose_4": simp((X * A).T - X * A),
           "gram": (A * A.T)[0, 0]}
    return MappingProxyType(out)


def layer_margin(s_rel, theta, rho, eta, epsilon):
    r"""Margin :math:`-\eta|\sigma| - \sigma\dot\sigma` inside the layer, σ = s ε, Δ = θρ.

    :math:`\dot\sigma = \theta\rho - (\rho + \eta)s` for :math:`|s| \le 1`.  Works on
    numbers, numpy arrays and sympy expressions.
    """
    sigma = s_rel * epsilon
    sigma_dot = theta * rho - (rho + eta) * s_rel
    return -eta * abs(sigma) - sigma * sigma_dot


@dataclass(frozen=True)
class SlidingProof:
    r"""The sliding inequality (4.25), symbolically.

    Attributes
    ----------
    outside :
        For σ = ±ε(1 + q), q > 0, and the side of Assumption 4.1 that matters,
        Δ = ±(ρ − r), r ≥ 0: the margin :math:`-\eta|\sigma| - \sigma\dot\sigma` minus
        :math:`\varepsilon(1+q)r` simplifies to these two residuals (``0``), and
        ``outside_margin`` is :math:`\varepsilon(1+q)r`, nonnegative by the sign of every
        factor (``outside_nonnegative``).
    sign_law :
        Same for the sgn law (4.24) as printed with σ = ±p, p > 0 (all σ ≠ 0).
    inside_sigma_dot :
        σ̇ for σ = εs, |s| ≤ 1: :math:`\Delta - (\rho + \eta)s`.
    inside_bound :
        Residuals (``0``) of
        :math:`\sigma\dot\sigma - |\sigma|(\rho - (\rho+\eta)|\sigma|/\varepsilon) =
        -\varepsilon|s|r` for s ≥ 0 and s ≤ 0: the only inequality inside the layer.
    ultimate_bound :
        :math:`\rho\varepsilon/(\rho+\eta)`: |σ| decreases while above it.
    """

    outside: tuple[sp.Expr, sp.Expr]
    outside_margin: sp.Expr
    outside_nonnegative: bool
    sign_law: tuple[sp.Expr, sp.Expr]
    inside_sigma_dot: sp.Expr
    inside_bound: tuple[sp.Expr, sp.Expr]
    ultimate_bound: sp.Expr

    @property
    def proved(self) -> bool:
        """(4.25) holds outside the layer (and for the sgn law), and the in-layer bound."""
        return (all(r == 0 for r in self.outside + self.sign_law + self.inside_bound)
                and self.outside_nonnegative)


@cache
def sliding_proof() -> SlidingProof:
    """Prove (4.25) outside the layer and the weaker in-layer bound (see the module doc).

    The closed loop is
    :math:`\\dot\\sigma = \\Delta - (\\rho+\\eta)\\mathrm{sat}(\\sigma/\\varepsilon)` for every
    split (:attr:`RsmcLaw.closed_loop`); the proofs here are in Δ.
    """
    s = law_symbols()
    rho, eta, eps = s["rho"], s["eta"], s["epsilon"]
    q, p = sp.symbols("q p", positive=True)
    r = sp.Symbol("r", nonnegative=True)
    Delta = sp.Symbol("Delta", real=True)

    def margin(sigma, sigma_dot):
        return -eta * sp.Abs(sigma) - sigma * sigma_dot

    outside, sign_law = [], []
    for side in (1, -1):
        sigma = side * eps * (1 + q)
        delta_side = side * (rho - r)  # Assumption 4.1 on the side that matters
        sdot = (Delta - (rho + eta) * sat(sigma / eps)).subs(Delta, delta_side)
        outside.append(sp.simplify(margin(sigma, sdot) - eps * (1 + q) * r))
        sigma_p = side * p
        sdot_sign = (Delta - (rho + eta) * sp.sign(sigma_p)).subs(Delta, delta_side)
        sign_law.append(sp.simplify(margin(sigma_p, sdot_sign) - p * r))
    outside_margin = eps * (1 + q) * r
    s_rel = sp.Symbol("s", real=True)
    # for |s| <= 1: s + 1 >= 0 and s - 1 <= 0 decide the two absolute values of sat
    sat_inside = sat(s_rel).subs({sp.Abs(s_rel + 1): s_rel + 1, sp.Abs(s_rel - 1): 1 - s_rel})
    inside_sdot = sp.expand(Delta - (rho + eta) * sat_inside)
    inside = []
    for side in (1, -1):
        a = sp.Symbol("a", nonnegative=True)  # |s|
        sigma = side * eps * a
        sdot = inside_sdot.subs({s_rel: side * a, Delta: side * (rho - r)})
        bound = eps * a * (rho - (rho + eta) * a)
        inside.append(sp.simplify(sigma * sdot - bound + eps * a * r))
    return SlidingProof(tuple(outside), outside_margin, bool(outside_margin.is_nonnegative),
                        tuple(sign_law), inside_sdot, tuple(inside),
                        rho * eps / (rho + eta))
