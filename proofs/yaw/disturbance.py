r"""The disturbance of §4.3, its zero-mean integral and certified bounds.

The seed takes :math:`d = \sin 20t + 0.5\sin 30t + 0.1\sin 50t` in (4.10),
:math:`\ddot\gamma = \phi + Gu + d`.  The spec lets d enter γ̈ through γ̇: the yaw rate
equation gets the zero-mean integral

.. math:: D(t) = \int d\,dt = -\frac{\cos 20t}{20} - \frac{\cos 30t}{60} - \frac{\cos 50t}{500},
          \qquad \dot D = d,\quad \frac{1}{P}\int_0^P D\,dt = 0,\quad P = \frac{2\pi}{10},

so that :math:`\ddot\gamma = \phi + Gu + d + (\partial F_\gamma/\partial\gamma)D` along the
model (:attr:`proofs.yaw.reldeg.RelativeDegree.yaw_damping`).  Assumption 4.1 without
faults therefore asks :math:`\rho \ge \sup|d + (\partial F_\gamma/\partial\gamma)D|`,
which is at most :math:`\sup|d| + \sup|\partial F_\gamma/\partial\gamma|\,\sup|D|`.
This module proves :math:`\dot D = d` and the zero mean, and encloses
:math:`\sup_t|d|` and :math:`\sup_t|D|` rigorously (both are P-periodic: 20, 30, 50 are
multiples of 10), next to the triangle bounds 1 + 0.5 + 0.1 = 1.6 and
1/20 + 1/60 + 1/500.

Examples
--------
>>> disturbance_proof().residuals
(0, 0)
>>> disturbance_proof().triangle_d
8/5
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from vehicle_workbench.proofs.intervals import ArbFunction, enclose_max_1d

__all__ = ["DISTURBANCE_TERMS", "time_symbol", "disturbance", "disturbance_integral",
           "DisturbanceProof", "disturbance_proof"]

#: (amplitude, frequency in rad/s) of each term of d (§4.3, printed)
DISTURBANCE_TERMS = (("1", "20"), ("0.5", "30"), ("0.1", "50"))


def _terms() -> tuple[tuple[sp.Rational, sp.Rational], ...]:
    """:data:`DISTURBANCE_TERMS` as exact rationals."""
    return tuple((sp.Rational(a), sp.Rational(w)) for a, w in DISTURBANCE_TERMS)


@cache
def time_symbol() -> sp.Symbol:
    """The real symbol ``t`` (s) of d(t) and D(t)."""
    return sp.Symbol("t", real=True)


@cache
def disturbance() -> sp.Expr:
    """d(t) of §4.3 (1/s²)."""
    t = time_symbol()
    return sum(a * sp.sin(w * t) for a, w in _terms())


@cache
def disturbance_integral() -> sp.Expr:
    """D(t), the zero-mean antiderivative of d (1/s): what γ̇ receives."""
    t = time_symbol()
    return sum(-a / w * sp.cos(w * t) for a, w in _terms())


@dataclass(frozen=True)
class DisturbanceProof:
    r"""Facts about d and D.

    Attributes
    ----------
    residuals :
        :math:`\dot D - d` and the mean of D over one period P, simplified: ``(0, 0)``.
    period :
        P = 2π/10.
    sup_d, sup_D :
        Rigorous enclosures (lo, hi) of :math:`\sup_t|d(t)|` and :math:`\sup_t|D(t)|`
        (branch and bound over one period, both signs).
    triangle_d, triangle_D :
        The triangle-inequality bounds :math:`\sum|a|` and :math:`\sum|a|/\omega`.
    """

    residuals: tuple[sp.Expr, sp.Expr]
    period: sp.Expr
    sup_d: tuple[float, float]
    sup_D: tuple[float, float]
    triangle_d: sp.Rational
    triangle_D: sp.Rational


def _sup_abs(expr: sp.Expr, hi: float, tol: float) -> tuple[float, float]:
    t = time_symbol()
    best = (-float("inf"), -float("inf"))
    for sign in (1, -1):
        f = ArbFunction(sign * expr, (t,))
        df = ArbFunction(sp.diff(sign * expr, t), (t,))
        enc = enclose_max_1d(f, df, 0, hi, tol=tol)
        if enc.lower > best[0]:
            best = (enc.lower, enc.upper)
    return best


@cache
def disturbance_proof(tol: float = 1e-10) -> DisturbanceProof:
    """Prove Ḋ = d and the zero mean, and enclose sup|d| and sup|D| (cached)."""
    t = time_symbol()
    d, D = disturbance(), disturbance_integral()
    period = 2 * sp.pi / 10
    res_derivative = sp.simplify(sp.diff(D, t) - d)
    res_mean = sp.simplify(sp.integrate(D, (t, 0, period)) / period)
    # the search interval [0, 0.63] contains a whole period (P = 0.6283...), and both
    # functions are P-periodic, so the maximum over it is the supremum over all t
    hi = 0.63
    if not sp.N(period) < hi:
        raise ArithmeticError("search interval does not cover a period")
    triangle_d = sum(abs(a) for a, _ in _terms())
    triangle_D = sum(abs(a) / w for a, w in _terms())
    return DisturbanceProof((res_derivative, res_mean), period, _sup_abs(d, hi, tol),
                            _sup_abs(D, hi, tol), triangle_d, triangle_D)
