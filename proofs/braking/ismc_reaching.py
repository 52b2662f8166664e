r"""The integral sliding mode of §3.2 (3.12) and its reaching condition, symbolically.

Uncertain plant (§3.3.2): :math:`\dot e_1 = f_1(e_1) + G_1(e_1)(I + \Delta G)u + d`,
:math:`u = u_0 + u_1`.  Integral sliding variable and switching control

.. math::
    \sigma = D_s\Bigl[e_1(t) - e_1(0) - \int_0^t \bigl(f_1(e_1) + G_1(e_1)u_0\bigr)d\tau\Bigr],
    \qquad w = (D_sG_1)^T\sigma, \qquad u_1 = -\rho\,\frac{w}{\|w\|},

:math:`D_s = [0_{4\times3}\ D]`, :math:`D = I_4` (decoupled) or the coupled
:math:`D(c)` (:func:`sliding_D`; the seed prints no value), with the gain

.. math:: \rho = \frac{\kappa\|u_0\| + \rho_d\|(D_sG_1)^{-1}\| + \rho_g}{1 - \kappa}.

**Claim** (C3.reaching): under (P1) :math:`\|\Delta G\| \le \kappa < 1`,
(P2) :math:`I + \Delta G \succeq (1-\kappa)I` and (P3) :math:`\|D_sd\| \le \rho_d`,
:math:`\sigma^T\dot\sigma \le -\rho_g\|w\|` wherever :math:`w \ne 0` (outside the layer).

**Proof** (:func:`reaching_proof`; norms are Euclidean / induced 2-norms):

1. (sympy) :math:`\dot\sigma = D_sG_1[\Delta G\,u_0 + (I + \Delta G)u_1] + D_sd`: the
   drift :math:`f_1` cancels, whatever the friction model.
2. (sympy) :math:`D_sG_1 = D\,\mathrm{diag}(1/\tau, R_w/(J_wV_x) \times 3)` has
   :math:`\det = \det D \cdot R_w^3/(\tau J_w^3V_x^3)`, :math:`\det D = (1-c)^2(1+2c)`,
   nonzero for :math:`V_x > 0`, :math:`0 \le c < 1`; so :math:`\sigma = (D_sG_1)^{-T}w`
   and (sympy, identity) :math:`\sigma^T\dot\sigma = w^T\Delta G u_0 + w^T(I+\Delta G)u_1
   + w^T(D_sG_1)^{-1}D_sd`.
3. Cauchy–Schwarz and the induced norm with (P1): :math:`w^T\Delta Gu_0 \le
   \kappa\|w\|\|u_0\|`; with (P2) and :math:`\rho > 0`: :math:`w^T(I+\Delta G)u_1 =
   -\rho\,w^T(I+\Delta G)w/\|w\| \le -(1-\kappa)\rho\|w\|`; with (P3):
   :math:`w^T(D_sG_1)^{-1}D_sd \le \rho_d\|(D_sG_1)^{-1}\|\|w\|`.
4. (sympy, identity) :math:`\|w\|[\kappa\|u_0\| + \rho_dN - (1-\kappa)\rho] = -\rho_g\|w\|`
   for the gain above (:math:`N = \|(D_sG_1)^{-1}\|`).

(P2) is implied by (P1): :math:`w^T\Delta Gw \ge -\|w\|\|\Delta Gw\| \ge -\kappa\|w\|^2`.
The bound is tight: for :math:`\Delta G = -\kappa\hat w\hat w^T`, :math:`u_0 \parallel
-\hat w` and :math:`d` along the top singular direction, equality holds, so any
:math:`\rho` below the formula fails somewhere (``tests/test_ismc_reaching.py``).

Examples
--------
>>> proof = reaching_proof()
>>> proof.proved
True
>>> seed_premises(0).holds, seed_premises(sp.Rational(1, 2)).holds
(True, False)
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from types import MappingProxyType

import sympy as sp

from vehicle_workbench.proofs.braking.model import braking_model

__all__ = ["ismc_symbols", "ismc_parameters", "seed_uncertainty", "sliding_D", "sliding_Ds",
           "gain_expr", "ReachingProof", "reaching_proof", "Premises", "seed_premises",
           "COUPLING"]

#: the coupled variant's off-diagonal (c = 0.5 by default; option ``braking.ds_coupling``)
COUPLING = 0.5


@cache
def ismc_symbols() -> Mapping[str, sp.Symbol]:
    """``kappa, rho_d, rho_g`` (positive), ``c`` (coupling), ``norm_u0``, ``N`` (the norm
    of (Ds G1)^-1), ``norm_w``."""
    names = ("kappa", "rho_d", "rho_g", "norm_u0", "N", "norm_w")
    out = {n: sp.Symbol(n, positive=True) for n in names}
    out["c"] = sp.Symbol("c", nonnegative=True)
    return MappingProxyType(out)


@cache
def ismc_parameters() -> Mapping[sp.Symbol, sp.Rational]:
    """The seed's values (§3.3.2): kappa = 0.6, rho_g = 23, rho_d = 0.5."""
    s = ismc_symbols()
    return MappingProxyType({s["kappa"]: sp.Rational("0.6"), s["rho_g"]: sp.Integer(23),
                             s["rho_d"]: sp.Rational("0.5")})


@dataclass(frozen=True)
class Uncertainty:
    r"""The seed's uncertainty: :math:`\Delta G = \mathrm{diag}(0, 0, 0, -0.4)` (rear-left
    torque at 60 %) and :math:`d = a\sin(\omega t)` on state ``row`` (λrl)."""

    delta_G: sp.Matrix
    amplitude: sp.Rational
    omega: sp.Integer
    row: int


@cache
def seed_uncertainty() -> Uncertainty:
    """ΔG and d of §3.3.2 (exact)."""
    return Uncertainty(sp.diag(0, 0, 0, sp.Rational("-0.4")), sp.Rational("0.5"),
                       sp.Integer(20), 6)


def sliding_D(c) -> sp.Matrix:
    """D = [[1,0,0,0],[0,1,c,c],[0,c,1,c],[0,c,c,1]] (c = 0: the identity)."""
    return sp.Matrix([[1, 0, 0, 0], [0, 1, c, c], [0, c, 1, c], [0, c, c, 1]])


def sliding_Ds(c) -> sp.Matrix:
    """Ds = [0_{4x3} D(c)] (4 x 7)."""
    return sp.Matrix.hstack(sp.zeros(4, 3), sliding_D(c))


@cache
def gain_expr() -> sp.Expr:
    r""":math:`\rho = [\kappa\|u_0\| + \rho_dN + \rho_g]/(1 - \kappa)` in the symbols of
    :func:`ismc_symbols` (``norm_u0``, ``N``)."""
    s = ismc_symbols()
    return (s["kappa"] * s["norm_u0"] + s["rho_d"] * s["N"] + s["rho_g"]) / (1 - s["kappa"])


@dataclass(frozen=True)
class ReachingProof:
    """The exact steps of the proof (module docstring); each residual is 0 when proved.

    Attributes
    ----------
    sigma_dot :
        The derived :math:`\\dot\\sigma` (4 x 1).
    sigma_dot_residual :
        Step 1: derived minus :math:`D_sG_1[\\Delta Gu_0 + (I+\\Delta G)u_1] + D_sd`.
    det_DsG1, det_D_zeros :
        Step 2: the factored determinant and the zeros of det D in c in [0, 1).
    split_residual :
        Step 2: :math:`\\sigma^T\\dot\\sigma` minus its three-term split.
    gain_residual :
        Step 4: the bound plus :math:`\\rho_g\\|w\\|`.
    """

    sigma_dot: sp.Matrix
    sigma_dot_residual: sp.Matrix
    det_DsG1: sp.Expr
    det_D_zeros: sp.Set
    split_residual: sp.Expr
    gain_residual: sp.Expr

    @property
    def proved(self) -> bool:
        return (self.sigma_dot_residual.is_zero_matrix and self.split_residual == 0
                and self.gain_residual == 0 and self.det_D_zeros == sp.S.EmptySet)


@cache
def reaching_proof(friction_velocity: str = "lambda_v") -> ReachingProof:
    """Prove steps 1, 2 and 4 symbolically (general 4x4 ΔG, general d, σ, u0, u1)."""
    model = braking_model(friction_velocity, "chord")
    s = ismc_symbols()
    c = s["c"]
    u0 = sp.Matrix(sp.symbols("u0_1:5", real=True))
    u1 = sp.Matrix(sp.symbols("u1_1:5", real=True))
    dG = sp.Matrix(4, 4, sp.symbols("dG_1:5(1:5)", real=True))
    d = sp.Matrix(sp.symbols("d_1:8", real=True))
    sigma = sp.Matrix(sp.symbols("sigma_1:5", real=True))
    G1, f1 = model.G1, model.f1_forces
    Ds = sliding_Ds(c)
    e1_dot = f1 + G1 * (sp.eye(4) + dG) * (u0 + u1) + d
    sigma_dot = (Ds * (e1_dot - f1 - G1 * u0)).applyfunc(sp.expand)
    expected = Ds * G1 * (dG * u0 + (sp.eye(4) + dG) * u1) + Ds * d
    step1 = (sigma_dot - expected).applyfunc(sp.expand)
    DsG1 = Ds * G1
    det = sp.factor(DsG1.det())
    zeros = sp.solveset(sliding_D(c).det(), c, sp.Interval.Ropen(0, 1))
    w = DsG1.T * sigma
    split = (w.T * dG * u0 + w.T * (sp.eye(4) + dG) * u1 + w.T * DsG1.inv() * Ds * d)[0, 0]
    step2 = sp.cancel((sigma.T * sigma_dot)[0, 0] - split)
    k, nw = s["kappa"], s["norm_w"]
    bound = nw * (k * s["norm_u0"] + s["rho_d"] * s["N"] - (1 - k) * gain_expr())
    step4 = sp.cancel(bound + s["rho_g"] * nw)
    return ReachingProof(sigma_dot, step1, det, zeros, step2, step4)


@dataclass(frozen=True)
class Premises:
    """The premises (P1)-(P3) for the seed's ΔG and d under coupling ``c`` (exact).

    Attributes
    ----------
    norm_dG, kappa :
        :math:`\\|\\Delta G\\|_2` and κ (P1: norm_dG <= kappa).
    min_eig, one_minus_kappa :
        :math:`\\lambda_{min}` of the symmetric part of :math:`I + \\Delta G` (P2).
    max_Ds_d, rho_d :
        :math:`\\max_t\\|D_sd(t)\\| = a\\,\\|D_s[:, row]\\|` and ρd (P3).
    """

    c: sp.Expr
    norm_dG: sp.Expr
    kappa: sp.Expr
    min_eig: sp.Expr
    one_minus_kappa: sp.Expr
    max_Ds_d: sp.Expr
    rho_d: sp.Expr

    @property
    def p1(self) -> bool:
        return bool(self.norm_dG <= self.kappa)

    @property
    def p2(self) -> bool:
        return bool(self.min_eig >= self.one_minus_kappa)

    @property
    def p3(self) -> bool:
        return bool(self.max_Ds_d <= self.rho_d)

    @property
    def holds(self) -> bool:
        return self.p1 and self.p2 and self.p3


def seed_premises(c) -> Premises:
    """Check (P1)-(P3) exactly for the seed's uncertainty and ``Ds(c)``."""
    c = sp.nsimplify(c)
    s, p = ismc_symbols(), ismc_parameters()
    unc = seed_uncertainty()
    dG = unc.delta_G
    norm = sp.sqrt(max((dG.T * dG).eigenvals()))
    sym = sp.eye(4) + (dG + dG.T) / 2
    min_eig = min(sym.eigenvals())
    col = sliding_Ds(c)[:, unc.row]
    max_d = unc.amplitude * sp.sqrt((col.T * col)[0, 0])
    kappa = p[s["kappa"]]
    return Premises(c, norm, kappa, min_eig, 1 - kappa, sp.simplify(max_d), p[s["rho_d"]])
