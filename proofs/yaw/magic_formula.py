r"""The Magic Formula (4.4)/(4.5), its slope (4.11)-(4.13), peak slip and cornering stiffness.

.. math:: \mathrm{MF}(x) = D\sin\bigl(C\arctan[Bx - E(Bx - \arctan Bx)]\bigr)

With :math:`\varpi_1 = Bx - E(Bx - \arctan Bx)` (4.11), :math:`\varpi_2 = C\arctan\varpi_1`
(4.12) and :math:`\varpi_3 = BCD\cos\varpi_2\,[(1-E)(1+B^2x^2) + E]` (4.13), the slope is

.. math:: \mathrm{MF}'(x) = \frac{\varpi_3(x)}{(1 + B^2x^2)(1 + \varpi_1(x)^2)}

(proved by :func:`slope_identity`).  The option ``tyre_units`` fixes what ``x`` is:

* ``percent_degree`` (Pacejka-89): :math:`f_x(\lambda) = \mathrm{MF}_x(100\lambda)`,
  :math:`f_y(\alpha) = \mathrm{MF}_y(180\alpha/\pi)` with α in rad;
* ``ratio_radian``: :math:`f_x(\lambda) = \mathrm{MF}_x(\lambda)`,
  :math:`f_y = \mathrm{MF}_y(\alpha)`.

So :math:`df_x/d\lambda = \kappa_x\,\mathrm{MF}_x'(\kappa_x\lambda)` with the unit scale
:math:`\kappa_x \in \{100, 1\}` (and :math:`\kappa_y \in \{180/\pi, 1\}`).

Examples
--------
>>> float(cornering_stiffness("ratio_radian"))  # B C D of the lateral data, N/rad
943.53...
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from typing import Literal

import sympy as sp

from vehicle_workbench.proofs.intervals import ArbFunction, bounds, interval
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

__all__ = [
    "TyreUnits",
    "magic_formula",
    "varpi",
    "magic_formula_slope",
    "slope_identity",
    "tyre_coefficients",
    "unit_scales",
    "TyreCurves",
    "tyre_curves",
    "numeric_tyre_curves",
    "cornering_stiffness",
    "PeakSlip",
    "peak_slip",
    "peak_slip_angle",
]

TyreUnits = Literal["percent_degree", "ratio_radian"]
TYRE_UNITS = ("percent_degree", "ratio_radian")


def varpi(x: sp.Expr, B, C, D, E) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    r"""The seed's auxiliary functions :math:`\varpi_1, \varpi_2, \varpi_3` (4.11)-(4.13)."""
    w1 = B * x - E * (B * x - sp.atan(B * x))
    w2 = C * sp.atan(w1)
    w3 = B * C * D * sp.cos(w2) * ((1 - E) * (1 + B**2 * x**2) + E)
    return w1, w2, w3


def magic_formula(x: sp.Expr, B, C, D, E) -> sp.Expr:
    r""":math:`D\sin(C\arctan[Bx - E(Bx - \arctan Bx)])`, (4.4)/(4.5)."""
    return D * sp.sin(varpi(x, B, C, D, E)[1])


def magic_formula_slope(x: sp.Expr, B, C, D, E) -> sp.Expr:
    r"""Closed-form slope :math:`\varpi_3/[(1 + B^2x^2)(1 + \varpi_1^2)]`."""
    w1, _, w3 = varpi(x, B, C, D, E)
    return w3 / ((1 + B**2 * x**2) * (1 + w1**2))


@cache
def slope_identity() -> sp.Expr:
    """``simplify(d MF/dx - magic_formula_slope)`` for symbolic B, C, D, E: ``0`` is the proof."""
    x, B, C, D, E = sp.symbols("x B C D E", real=True)
    return sp.simplify(sp.diff(magic_formula(x, B, C, D, E), x)
                       - magic_formula_slope(x, B, C, D, E))


def tyre_coefficients(direction: Literal["x", "y"]) -> tuple[sp.Symbol, ...]:
    """The symbols ``(B, C, D, E)`` of the longitudinal (``x``) or lateral (``y``) data."""
    s = yaw_symbols()
    return tuple(s[f"{name}_{direction}"] for name in "BCDE")


def unit_scales(tyre_units: TyreUnits) -> tuple[sp.Expr, sp.Expr]:
    r"""``(kappa_x, kappa_y)``: the MF argument is ``kappa_x * lambda`` and ``kappa_y * alpha``."""
    if tyre_units == "percent_degree":
        return sp.Integer(100), 180 / sp.pi
    if tyre_units == "ratio_radian":
        return sp.Integer(1), sp.Integer(1)
    raise ValueError(f"unknown tyre_units {tyre_units!r}; one of {', '.join(TYRE_UNITS)}")


@dataclass(frozen=True)
class TyreCurves:
    r"""Tyre force curves of one unit reading, as ``sympy.Lambda`` of λ (or α in rad).

    ``fx``, ``fy`` are the forces (4.4), (4.5); ``fx_slope``, ``fy_slope`` their
    derivatives with respect to λ and α (chain rule through the unit scale included).
    Parameters are symbols; substitute :func:`proofs.yaw.parameters.yaw_parameters`.
    """

    tyre_units: str
    fx: sp.Lambda
    fy: sp.Lambda
    fx_slope: sp.Lambda
    fy_slope: sp.Lambda


@cache
def tyre_curves(tyre_units: TyreUnits = "percent_degree") -> TyreCurves:
    """The force curves and slopes under ``tyre_units`` (cached)."""
    kx, ky = unit_scales(tyre_units)
    s = sp.Symbol("s", real=True)
    cx, cy = tyre_coefficients("x"), tyre_coefficients("y")
    return TyreCurves(
        tyre_units,
        sp.Lambda(s, magic_formula(kx * s, *cx)),
        sp.Lambda(s, magic_formula(ky * s, *cy)),
        sp.Lambda(s, kx * magic_formula_slope(kx * s, *cx)),
        sp.Lambda(s, ky * magic_formula_slope(ky * s, *cy)))


@cache
def numeric_tyre_curves(tyre_units: TyreUnits = "percent_degree") -> TyreCurves:
    """:func:`tyre_curves` with the seed's coefficients substituted (cached)."""
    c = tyre_curves(tyre_units)
    p = yaw_parameters()
    return TyreCurves(tyre_units, *(curve.xreplace(dict(p)) for curve in
                                    (c.fx, c.fy, c.fx_slope, c.fy_slope)))


def cornering_stiffness(tyre_units: TyreUnits = "percent_degree") -> sp.Expr:
    r"""Per-wheel cornering stiffness :math:`df_y/d\alpha|_{\alpha=0}` in N/rad, exactly.

    :math:`\mathrm{MF}'(0) = BCD`, so it is :math:`\kappa_y B_yC_yD_y`: per degree ×180/π
    under ``percent_degree``, per rad under ``ratio_radian``.
    """
    curves = tyre_curves(tyre_units)
    return sp.nsimplify(curves.fy_slope(0).subs(yaw_parameters()), [sp.pi])


@dataclass(frozen=True)
class PeakSlip:
    r"""Where the longitudinal slope vanishes: :math:`df_x/d\lambda = 0 \iff |\lambda| = \lambda^*`.

    Attributes
    ----------
    enclosure :
        Rigorous interval ``(lo, hi)`` containing λ* (in slip ratio, whatever the units).
    varpi1_star :
        :math:`\tan(\pi/(2C_x))`, the value of :math:`\varpi_1` at the peak.
    monotone :
        The simplified :math:`\varpi_1'(x)`, a sum of positive terms for 0 ≤ E < 1, which
        makes the zero unique on each side (:math:`\mathrm{MF}_x` is odd).
    """

    tyre_units: str
    enclosure: tuple[float, float]
    varpi1_star: sp.Expr
    monotone: sp.Expr

    @property
    def value(self) -> float:
        return (self.enclosure[0] + self.enclosure[1]) / 2


def _peak_argument(direction: str, tol: float) -> tuple[float, float, sp.Expr, sp.Expr]:
    r"""Enclose the Magic Formula argument x where :math:`\varpi_1(x) = \tan(\pi/(2C))`.

    ``direction`` ``"x"`` (longitudinal) or ``"y"`` (lateral) picks the coefficients.
    :math:`\varpi_1` is strictly increasing (its derivative is checked positive), so the
    root is unique; it is bisected with arb sign evaluations at the end points
    (intermediate value theorem).  Returns ``(lo, hi, tan(pi/(2C)), varpi_1')``.
    """
    p = yaw_parameters()
    B, C, D, E = (p[c] for c in tyre_coefficients(direction))
    # C < 3 keeps |varpi_2| < 3 pi / 2, so MF' = 0 only where cos(varpi_2) = 0; E < 1
    # (of either sign) keeps varpi_1 increasing, which the sympy check below confirms
    if not (E < 1 and 1 < C < 3):
        raise ArithmeticError(f"peak argument needs E_{direction} < 1 and "
                              f"1 < C_{direction} < 3")
    x = sp.Symbol("x", real=True)
    w1 = varpi(x, B, C, D, E)[0]
    slope_w1 = sp.simplify(sp.diff(w1, x))
    # B[(1 - E) + E/(1 + B^2 x^2)] with B > 0, 1 - E > 0, E >= 0: positive everywhere
    if not slope_w1.is_positive:
        raise ArithmeticError(f"varpi_1' = {slope_w1} not provably positive")
    target = sp.tan(sp.pi / (2 * C))
    h = ArbFunction(w1 - target, (x,))
    lo, hi = 0.0, 1000.0
    if not (bounds(h([interval(lo, lo)]))[1] < 0 < bounds(h([interval(hi, hi)]))[0]):
        raise ArithmeticError("no sign change of varpi_1 - tan(pi/2C) on [0, 1000]")
    while hi - lo > tol * max(1.0, hi):
        mid = (lo + hi) / 2
        val_lo, val_hi = bounds(h([interval(mid, mid)]))
        if val_hi < 0:
            lo = mid
        elif val_lo > 0:
            hi = mid
        else:  # the ball straddles zero: the enclosure cannot be tightened further
            break
    return lo, hi, target, slope_w1


def peak_slip_angle(tyre_units: TyreUnits = "percent_degree", tol: float = 1e-14
                    ) -> tuple[tuple[float, float], sp.Expr]:
    r"""Rigorous enclosure (rad) of the lateral peak slip angle, and :math:`\varpi_1'`.

    The lateral twin of :func:`peak_slip`: the argument x of the lateral Magic Formula
    where its slope vanishes, divided by the unit scale :math:`\kappa_y` in arb.

    Examples
    --------
    >>> (lo, hi), _ = peak_slip_angle()
    >>> round(lo, 4), hi - lo < 1e-12
    (0.1956, True)
    """
    lo, hi, _, slope = _peak_argument("y", tol)
    ky = unit_scales(tyre_units)[1]
    x = sp.Symbol("x", real=True)
    return bounds(ArbFunction(x / ky, (x,))([interval(lo, hi)])), slope


@cache
def peak_slip(tyre_units: TyreUnits = "percent_degree", tol: float = 1e-14) -> PeakSlip:
    r"""Rigorous enclosure of the peak slip λ* where :math:`f_x'(\lambda) = 0`.

    :math:`\mathrm{MF}'(x) = 0` iff :math:`\cos\varpi_2 = 0` (the other factors are positive
    for E < 1), and :math:`|\varpi_2| < C\pi/2 < 3\pi/2` for :math:`C = 1.65`, so iff
    :math:`\varpi_1(x) = \pm\tan(\pi/(2C))`.  :math:`\varpi_1` is strictly increasing
    (its derivative is checked positive), so the root is unique; it is enclosed by
    bisection with arb sign evaluations at the end points (intermediate value theorem).
    """
    lo, hi, target, slope_w1 = _peak_argument("x", tol)
    kx = unit_scales(tyre_units)[0]
    scale = float(kx)  # 100 or 1: round the division outward to stay rigorous
    enclosure = (math.nextafter(lo / scale, -math.inf), math.nextafter(hi / scale, math.inf))
    return PeakSlip(tyre_units, enclosure, target, slope_w1)
