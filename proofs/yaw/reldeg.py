r"""Relative degree of y = γ (4.10): γ̈ = φ(x) + G(x)u + d, derived by machine.

Differentiating :math:`\dot\gamma = F_\gamma(x, \delta)` along the dynamics of
:mod:`proofs.yaw.model`, with δ, δ̇ known signals,

.. math:: \ddot\gamma = \sum_k \frac{\partial F_\gamma}{\partial x_k}\dot x_k
          + \frac{\partial F_\gamma}{\partial\delta}\dot\delta ,
          \qquad \phi = \ddot\gamma\big|_{u=0},\quad g_i = \frac{\partial\ddot\gamma}{\partial T_i}.

The tyre forces are abstract functions, so the structure is visible and the proof is
structural: :math:`F_\gamma` depends on u through nothing (``∂γ̇/∂T_i = 0``); u enters
γ̈ only through :math:`\dot\omega_i = (R_w f_{xi} - T_i)/J_w` inside
:math:`\dot f_{xi} = f_x'(\lambda_i)\,\dot\lambda_i`, which gives the closed form

.. math:: g_i(x) = -\frac{1}{J_vJ_w}\,\frac{\partial M_{zi}}{\partial f_{xi}}\,
          f_x'(\lambda_i)\,\frac{\partial\lambda_i}{\partial\omega_i}

with the lever :math:`\partial M_{zi}/\partial f_{xi} = l_{xi}\cos\delta_i - l_{yi}\sin\delta_i`
(``physical``; ``printed``: :math:`+l_{yi}\sin\delta_i`) and
:math:`\partial\lambda_i/\partial\omega_i = -R_w/V` (braking) or
:math:`-V/(R_w\omega_i^2)` (driving).  γ̈ is affine in u (``∂g_i/∂T_j = 0``), so
:math:`\ddot\gamma = \phi + Gu` exactly.  d is the additive term of (4.10).

**Where G vanishes.**  The lever is bounded away from 0 for |δ| ≤ 0.05 and ∂λ/∂ω < 0, so
:math:`g_i = 0 \iff f_x'(\lambda_i) = 0 \iff |\lambda_i| = \lambda^*`, the peak slip of
:func:`proofs.yaw.magic_formula.peak_slip`; G(x) = 0 iff every wheel is at peak slip.

Examples
--------
>>> rd = relative_degree("percent_degree", "physical")
>>> rd.residuals["gamma_dot_u"]
(0, 0, 0, 0)
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from types import MappingProxyType

import sympy as sp

from vehicle_workbench.proofs.intervals import (
    ArbFunction,
    bounds,
    high_precision_value,
    interval,
)
from vehicle_workbench.proofs.yaw.magic_formula import PeakSlip, TyreUnits, peak_slip
from vehicle_workbench.proofs.yaw.model import ENVELOPE, MzForm, YawModel, wheel_speed, yaw_model
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

__all__ = ["RelativeDegree", "relative_degree", "rational_state", "evaluate_exact",
           "GainZeroSet", "gain_zero_set", "REFERENCE_STATE"]

#: the seed's initial state x(0) = [30, 0, 0.5, 102, 102, 102, 102] (§4.3), δ = 0
REFERENCE_STATE = (30, 0, sp.Rational(1, 2), 102, 102, 102, 102)


@dataclass(frozen=True)
class RelativeDegree:
    """φ, G and the proof that y = γ has relative degree 2.

    Attributes
    ----------
    gamma_dot, gamma_ddot, phi, G :
        Expressions in the abstract tyre forces (:meth:`YawModel.concrete` substitutes
        the Magic Formula).
    G_closed, lever, slip_sensitivity :
        The closed form of each :math:`g_i` and its factors ∂M_zi/∂f_xi and ∂λ_i/∂ω_i.
    yaw_damping :
        :math:`\\partial F_\\gamma/\\partial\\gamma`: an additive yaw-acceleration input
        D(t) to γ̇ (the integral of d) reaches γ̈ as d + (∂F_γ/∂γ) D.
    residuals :
        ``gamma_dot_u`` (∂γ̇/∂T_i), ``affine`` (∂g_i/∂T_j, 16 entries), ``G_closed``
        (g_i − closed form): all zero is the proof.  ``G_at_reference`` are rigorous
        enclosures of G at :data:`REFERENCE_STATE` (nonzero: u does appear in γ̈).
    """

    model: YawModel
    gamma_dot: sp.Expr
    gamma_ddot: sp.Expr
    phi: sp.Expr
    G: tuple[sp.Expr, ...]
    G_closed: tuple[sp.Expr, ...]
    lever: tuple[sp.Expr, ...]
    slip_sensitivity: tuple[sp.Expr, ...]
    yaw_damping: sp.Expr
    residuals: Mapping[str, tuple]

    @property
    def proved(self) -> bool:
        """γ̇ has no u, γ̈ is affine in u with the closed-form G, and G ≢ 0."""
        zero = all(r == 0 for key in ("gamma_dot_u", "affine", "G_closed")
                   for r in self.residuals[key])
        nonzero = any(not (lo <= 0 <= hi) for lo, hi in self.residuals["G_at_reference"])
        return zero and nonzero


def rational_state(values) -> dict[sp.Symbol, sp.Rational]:
    """Exact rationals for a numeric state (floats taken at their binary value)."""
    return {k: sp.Rational(v) for k, v in values.items()}


def evaluate_exact(expr: sp.Expr, point: Mapping[sp.Symbol, object], dps: int = 40
                   ) -> tuple[float, float]:
    """Rigorous bounds of a concrete expression at an exact point.

    ``Piecewise`` conditions are decided exactly on the rational point first, then the
    remaining expression is enclosed with arb
    (:func:`proofs.intervals._enclosure.high_precision_value`).
    """
    resolved = expr.subs(rational_state(point))
    if resolved.has(sp.Piecewise):
        resolved = sp.piecewise_fold(resolved).doit()
    return bounds(high_precision_value(resolved, {}, dps))


@cache
def relative_degree(tyre_units: TyreUnits = "percent_degree",
                    mz_form: MzForm = "physical") -> RelativeDegree:
    """Derive φ and G by differentiating γ̇ along the dynamics (cached)."""
    model = yaw_model(tyre_units, mz_form)
    s = yaw_symbols()
    J_v, J_w = s["J_v"], s["J_w"]
    rhs = model.rhs
    gamma_dot = rhs[2]
    gamma_ddot = (sum(sp.diff(gamma_dot, xk) * rhs[k] for k, xk in enumerate(model.x))
                  + sp.diff(gamma_dot, model.delta) * model.delta_dot)
    G = tuple(sp.diff(gamma_ddot, T) for T in model.u)
    phi = gamma_ddot.subs({T: 0 for T in model.u})
    forces = model.forces
    X = sp.Dummy("f_x")  # stands for the force value f_xi while differentiating M_zi
    lever = tuple(sp.diff(model.yaw_moment[i].xreplace({model.fx[i]: X}), X)
                  for i in range(4))
    sensitivity = tuple(sp.diff(model.slip[i], model.omega[i]) for i in range(4))
    G_closed = tuple(-lever[i] * forces.dfx(model.slip[i]) * sensitivity[i] / (J_v * J_w)
                     for i in range(4))
    residuals = {
        "gamma_dot_u": tuple(sp.diff(gamma_dot, T) for T in model.u),
        "affine": tuple(sp.diff(g, T) for g in G for T in model.u),
        "G_closed": tuple(sp.expand(g - c) for g, c in zip(G, G_closed)),
    }
    point = dict(zip(model.x, REFERENCE_STATE)) | {model.delta: 0}
    residuals["G_at_reference"] = tuple(evaluate_exact(model.concrete(g), point) for g in G)
    return RelativeDegree(model, gamma_dot, gamma_ddot, phi, G, G_closed, lever,
                          sensitivity, sp.diff(gamma_dot, model.x[2]),
                          MappingProxyType(residuals))


@dataclass(frozen=True)
class GainZeroSet:
    r"""Where :math:`g_i` and G vanish, inside the envelope :data:`proofs.yaw.model.ENVELOPE`.

    Attributes
    ----------
    lever_lower_bound :
        Rigorous lower bounds of :math:`|\partial M_{zi}/\partial f_{xi}|` over
        :math:`|\delta| \le` ``ENVELOPE.delta`` (> 0: the lever never vanishes there).
    lever_zero_delta :
        The smallest |δ| where a front lever vanishes (exact), far outside the envelope.
    sensitivity_negative :
        ∂λ/∂ω < 0 on both branches (sympy sign with V, ω > 0).
    peak :
        The peak slip λ* (rigorous enclosure).
    in_envelope :
        Whether |λ| = λ* lies inside the envelope's slip range, i.e. where G = 0 is
        reachable; also inside the physical range (λ ≤ 1 braking, λ > −1 driving).
    witness :
        Per wheel and slip sign: ``(omega_lo, omega_hi, g(omega_lo), g(omega_hi))`` at
        V = 30, β = γ = δ = 0 with rigorous bounds of g_i; a sign change proves a zero of
        g_i between the two wheel speeds (intermediate value theorem).
    """

    tyre_units: str
    mz_form: str
    lever_lower_bound: tuple[float, ...]
    lever_zero_delta: sp.Expr
    sensitivity_negative: bool
    peak: PeakSlip
    in_envelope: bool
    witness: Mapping[tuple[int, int], tuple]

    @property
    def zero_proved(self) -> bool:
        """Every witness bracket shows a sign change of its g_i."""
        return all((g_lo[1] < 0 < g_hi[0]) or (g_hi[1] < 0 < g_lo[0])
                   for _, _, g_lo, g_hi in self.witness.values())


@cache
def gain_zero_set(tyre_units: TyreUnits = "percent_degree",
                  mz_form: MzForm = "physical") -> GainZeroSet:
    """Locate the zero set of G in the envelope (see :class:`GainZeroSet`)."""
    rd = relative_degree(tyre_units, mz_form)
    model = rd.model
    p = yaw_parameters()
    delta = model.delta
    delta_box = interval(-ENVELOPE.delta, ENVELOPE.delta)
    lever_lb = []
    for lev in rd.lever:
        lev_num = lev.subs(p)
        ball = ArbFunction(sp.Abs(lev_num), (delta,))([delta_box])
        lever_lb.append(bounds(ball)[0])
    front = rd.lever[0].subs(p)
    zero_deltas = [z for z in sp.solve(sp.expand_trig(front), delta) if z.is_real]
    lever_zero = min((abs(z) for z in zero_deltas), key=lambda z: float(z))
    V, omega = sp.symbols("V omega", positive=True)
    R_w = yaw_symbols()["R_w"]
    braking = sp.simplify(sp.diff((V - R_w * omega) / V, omega))
    driving = sp.simplify(sp.diff((V - R_w * omega) / (R_w * omega), omega))
    negative = bool(braking.is_negative and driving.is_negative)
    peak = peak_slip(tyre_units)
    lam_lo, lam_hi = (sp.Rational(v) for v in peak.enclosure)
    in_envelope = bool(lam_hi <= ENVELOPE.slip) and bool(lam_hi < 1)
    witness = {}
    speed = 30
    base = {model.x[0]: speed, model.x[1]: 0, model.x[2]: 0, delta: 0}
    if in_envelope:
        for i in range(4):
            g = model.concrete(rd.G[i])
            for sign in (1, -1):
                w_lo = wheel_speed(speed, sign * lam_lo, p[R_w])
                w_hi = wheel_speed(speed, sign * lam_hi, p[R_w])
                others = {w: 100 for w in model.omega}
                g_lo = evaluate_exact(g, base | others | {model.omega[i]: w_lo})
                g_hi = evaluate_exact(g, base | others | {model.omega[i]: w_hi})
                witness[(i + 1, sign)] = (w_lo, w_hi, g_lo, g_hi)
    return GainZeroSet(tyre_units, mz_form, tuple(lever_lb), lever_zero, negative, peak,
                       in_envelope, MappingProxyType(witness))
