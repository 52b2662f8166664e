r"""Ledger check of the chapter-4 scenario's physics: C4.scenario.adhesion (seed §4.3).

The lane change of §4.3 steers :math:`\delta(t) = \delta_0\sin(\omega(t - 1))` on
:math:`[1, 5]` (:math:`\delta_0 = 0.05` rad) at :math:`V = 30` m/s, and the RSMC tracks the
output :math:`\gamma_d` of the reference filter (4.8),
:math:`\tau\dot\gamma_d = \gamma_{ss}\delta - \gamma_d`, with :math:`\gamma_{ss}` of (4.9).
Tracking :math:`\gamma = \gamma_d` at constant speed without side-slip rate takes the
lateral acceleration :math:`a_y = V(\dot\beta + \gamma) = V\gamma_d`; no tyre can give more
than its peak force, so

.. math:: \max_t V|\gamma_d(t)| \le \mu_{peak}\,g,\qquad
          \mu_{peak} = \frac{\max_\alpha f_y(\alpha)}{F_z} = \frac{D_y}{F_z}

is what the scenario needs.  The peak of the lateral Magic Formula (4.5) is exactly
:math:`D_y`: :math:`\sin\varpi_2 = 1` at :math:`\varpi_1 = \tan(\pi/(2C_y))`, which
:math:`\varpi_1` reaches once, being strictly increasing and unbounded for
:math:`E_y < 1`.

The check is three parts: :func:`adhesion_facts` computes a frozen
:class:`AdhesionFacts` (no text), :func:`adhesion_status` is the verdict on it,
:func:`adhesion_reason` states why, and :func:`adhesion_detail` formats the ledger's
detail text.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy.optimize import brentq

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.proofs.intervals import ArbFunction, bounds, enclose_max_1d
from vehicle_workbench.proofs.yaw.beta_bound import (
    gamma_ss_at,
    lt_ratio_max,
    steering_response,
    time_speed_symbols,
)
from vehicle_workbench.proofs.yaw.magic_formula import (
    peak_slip_angle,
    tyre_coefficients,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

#: gravity (m/s²); the seed prints none, but its loads F_z = m g l_r / (2 l) = 3188 N
#: are this value's, rounded to the newton (checked by :func:`adhesion_facts`)
GRAVITY = sp.Rational("9.81")

METHOD_ADHESION = ("closed form of the filter (4.8) (sympy) + arb branch and bound of "
                   "max_t V|gamma_d(t)| (rigorous); Magic Formula peak D_y (symbolic) and its "
                   "slip angle by arb bisection (rigorous); time above the limit computed "
                   "(Brent roots of the closed form)")


@dataclass(frozen=True)
class AdhesionFacts:
    r"""The lateral acceleration the lane change demands, and what the tyres can give.

    Attributes
    ----------
    speed : sympy.Rational
        V (m/s), the seed's :math:`V(0)`.
    gamma_ss : sympy.Rational
        (4.9) at ``speed`` (1/s per rad).
    delta_amp : sympy.Rational
        :math:`\delta_0` (rad).
    demand_lo, demand_hi : float
        Rigorous enclosure of :math:`\max_{t \ge 0} V|\gamma_d(t)|` (m/s²).
    demand_sign : int
        ``+1`` if the maximum of :math:`|\gamma_d|` is a left turn peak, ``-1`` if right.
    demand_time : tuple of float
        An interval containing every maximiser of :math:`|\gamma_d|` (s).
    ratio_demand_hi : float
        :math:`(V^2/l_t)\max_t l_t\gamma_d/V` from :func:`proofs.yaw.beta_bound.lt_ratio_max`
        (upper end), the same demand by another route (left turn only).
    d_y, d_x, f_z : sympy.Rational
        Peak lateral and longitudinal forces of (4.5), (4.4) and the normal load (N).
    mass : sympy.Rational
        m (kg).
    peak_identity : sympy.Expr
        :math:`\mathrm{MF}_y` at :math:`\varpi_1 = \tan(\pi/(2C_y))`, simplified (``D_y``).
    varpi1_slope : sympy.Expr
        :math:`\varpi_1'(x)` of the lateral data, simplified (proved positive).
    peak_angle : tuple of float
        Rigorous enclosure of the slip angle (rad) at which :math:`f_y` peaks, under
        ``tyre_units``.
    tyre_units : str
        The interpretation of the Magic Formula's argument.
    load_check : sympy.Rational
        :math:`m g l_r/(2(l_f + l_r))` with :data:`GRAVITY` (N), against ``f_z``.
    time_above : float
        Computed time (s) during which :math:`V|\gamma_d(t)|` exceeds the limit.
    """

    speed: sp.Rational
    gamma_ss: sp.Rational
    delta_amp: sp.Rational
    demand_lo: float
    demand_hi: float
    demand_sign: int
    demand_time: tuple[float, float]
    ratio_demand_hi: float
    d_y: sp.Rational
    d_x: sp.Rational
    f_z: sp.Rational
    mass: sp.Rational
    peak_identity: sp.Expr
    varpi1_slope: sp.Expr
    peak_angle: tuple[float, float]
    tyre_units: str
    load_check: sp.Rational
    time_above: float

    @property
    def mu_peak(self) -> sp.Rational:
        """:math:`D_y/F_z`, the lateral peak friction coefficient (exact)."""
        return self.d_y / self.f_z

    @property
    def adhesion_limit(self) -> sp.Rational:
        r""":math:`\mu_{peak}\,g` (m/s²), exact."""
        return self.mu_peak * GRAVITY

    @property
    def force_limit(self) -> sp.Rational:
        r""":math:`4D_y/m` (m/s²): the four tyres' peak lateral force over the mass, exact."""
        return 4 * self.d_y / self.mass

    @property
    def steady_demand(self) -> sp.Rational:
        r""":math:`V\gamma_{ss}\delta_0`, the demand of the filter's steady state (m/s²)."""
        return self.speed * self.gamma_ss * self.delta_amp

    @property
    def value(self) -> dict[str, float]:
        """The ledger value ``{"max_lateral_accel_demand": m/s², "adhesion_limit": m/s²}``."""
        return {"max_lateral_accel_demand": (self.demand_lo + self.demand_hi) / 2,
                "adhesion_limit": float(self.adhesion_limit)}

    @property
    def exceeds(self) -> bool:
        """Whether the demand provably exceeds the limit (its lower bound is above it)."""
        return self.demand_lo > float(self.adhesion_limit)

    @property
    def within(self) -> bool:
        """Whether the demand is provably within the limit (its upper bound is below it)."""
        return self.demand_hi <= float(self.adhesion_limit)


def _max_abs_demand(expr: sp.Expr, tol: float):
    """Rigorous max of |expr| on [1, 5]: the larger of max expr and max -expr, and its sign."""
    t = time_speed_symbols()[0]
    best = None
    for sign in (1, -1):
        f = sign * expr
        enc = enclose_max_1d(ArbFunction(f, (t,)), ArbFunction(sp.diff(f, t), (t,)), 1, 5,
                             tol=tol)
        if best is None or enc.lower > best[0].lower:
            best = (enc, sign)
    return best


def _time_above(expr: sp.Expr, level: float, samples: int = 4001) -> float:
    """Computed measure of {t in [1, 5] : |expr(t)| > level}: sign changes on a grid, Brent."""
    t = time_speed_symbols()[0]
    f = sp.lambdify(t, expr, "numpy")

    def g(x):
        return abs(float(f(x))) - level

    grid = np.linspace(1.0, 5.0, samples)
    vals = np.array([g(x) for x in grid])
    edges = [1.0] + [brentq(g, grid[k], grid[k + 1]) for k in range(samples - 1)
                     if vals[k] * vals[k + 1] < 0] + [5.0]
    return sum(b - a for a, b in zip(edges, edges[1:], strict=False) if g((a + b) / 2) > 0)


def adhesion_facts(tyre_units: str = "percent_degree", tol: float = 1e-10) -> AdhesionFacts:
    r"""Enclose :math:`\max_t V|\gamma_d(t)|` and compute :math:`\mu_{peak}g` of (4.5).

    On :math:`[1, 5]` the closed form of :math:`\gamma_d` is bounded by branch and bound
    for both signs; for :math:`t \ge 5`, :math:`\gamma_d(t) = \gamma_d(5)e^{-(t-5)/\tau}`,
    whose modulus is at most :math:`|\gamma_d(5)|`, shown to be below the maximum (and
    :math:`\gamma_d \equiv 0` before :math:`t = 1`).

    Parameters
    ----------
    tyre_units : str
        Reading of the Magic Formula's argument (changes the peak slip angle, not the
        peak force).
    tol : float
        Width of the demand's enclosure.

    Returns
    -------
    AdhesionFacts
        What the workbench found.

    Examples
    --------
    >>> facts = adhesion_facts()
    >>> round(facts.demand_lo, 3), round(float(facts.adhesion_limit), 3)
    (18.0, 9.702)
    """
    s, p = yaw_symbols(), yaw_parameters()
    t = time_speed_symbols()[0]
    V = p[s["V_0"]]
    gss = gamma_ss_at(V)
    demand = V * steering_response("printed", V).gamma_d_on
    enc, sign = _max_abs_demand(demand, tol)
    at5 = bounds(ArbFunction(sp.Abs(demand.subs(t, 5)), ())([]))[1]
    if not at5 < enc.lower:
        raise ArithmeticError("V |gamma_d(5)| is not below the maximum on [1, 5]")
    lt = p[s["l_t"]]
    ratio_hi = lt_ratio_max(V)[1] * float(V) ** 2 / float(lt)
    angle, slope = peak_slip_angle(tyre_units)
    Cy, Dy = (p[c] for c in tyre_coefficients("y")[1:3])
    # MF_y = D sin(C atan(varpi_1)) (magic_formula), at the varpi_1 where its slope vanishes
    peak = sp.simplify(Dy * sp.sin(Cy * sp.atan(sp.tan(sp.pi / (2 * Cy)))))
    d_x = p[tyre_coefficients("x")[2]]
    load = p[s["m"]] * GRAVITY * p[s["l_r"]] / (2 * (p[s["l_f"]] + p[s["l_r"]]))
    limit = float(Dy / p[s["F_z"]] * GRAVITY)
    return AdhesionFacts(V, gss, p[s["delta_amp"]], enc.lower, enc.upper, sign, enc.argmax,
                         ratio_hi, Dy, d_x, p[s["F_z"]], p[s["m"]], peak, slope, angle,
                         tyre_units, load, _time_above(demand, limit))


def adhesion_status(facts: AdhesionFacts) -> str:
    r"""The verdict: ``gap`` when the demand provably exceeds the adhesion limit.

    The seed's results (the RSMC tracking γd, the side-slip bound (4.26)) rest on a
    manoeuvre the tyres can carry; a demand above :math:`\mu_{peak}g` is a case its
    argument misses.  A demand provably within the limit confirms the seed's unstated
    premise (``reproduced``); an enclosure containing the limit decides nothing
    (``not-checkable`` at that tolerance).

    Parameters
    ----------
    facts : AdhesionFacts
        What the workbench found.

    Returns
    -------
    str
        ``gap``, ``reproduced`` or ``not-checkable``.
    """
    if facts.exceeds:
        return "gap"
    return "reproduced" if facts.within else "not-checkable"


def adhesion_reason(facts: AdhesionFacts) -> str:
    """Why the verdict: the certified demand against the adhesion limit mu_peak g.

    Parameters
    ----------
    facts : AdhesionFacts
        What the workbench found.

    Returns
    -------
    str
        One sentence, for each of ``gap``, ``reproduced`` and ``not-checkable``.
    """
    limit = float(facts.adhesion_limit)
    if facts.exceeds:
        return (f"The demand is {facts.demand_lo / limit:.3g} times the limit, and exceeds it "
                f"for {facts.time_above:.3g} s of the 4 s manoeuvre (computed).")
    enclosure = f"[{facts.demand_lo:.12g}, {facts.demand_hi:.12g}] m/s^2"
    if facts.within:
        return (f"The certified demand max_t V|gamma_d| in {enclosure} is within the adhesion "
                f"limit mu_peak g = {limit:.5g} m/s^2.")
    return (f"The certified demand max_t V|gamma_d| in {enclosure} contains the adhesion limit "
            f"mu_peak g = {limit:.5g} m/s^2, so it is undecided at this tolerance.")


def adhesion_detail(facts: AdhesionFacts) -> str:
    """The ledger's detail text of C4.scenario.adhesion.

    Parameters
    ----------
    facts : AdhesionFacts
        What the workbench found.

    Returns
    -------
    str
        The detail, with the numbers it rests on.
    """
    limit = float(facts.adhesion_limit)
    lo, hi = facts.demand_lo, facts.demand_hi
    t0, t1 = facts.demand_time
    a0, a1 = facts.peak_angle
    turn = "left" if facts.demand_sign > 0 else "right"
    head = (
        f"The reference filter (4.8) with gamma_ss = {facts.gamma_ss} 1/s per rad (4.9) and "
        f"|delta| <= {float(facts.delta_amp):g} rad at V = {facts.speed} m/s demands "
        f"max_t V|gamma_d| in [{lo:.12g}, {hi:.12g}] m/s^2 (certified; {turn}-turn peak at t in "
        f"[{t0:.4f}, {t1:.4f}] s; the filter's steady state V gamma_ss delta0 = "
        f"{float(facts.steady_demand):g}; via max lt gamma_d/V: {facts.ratio_demand_hi:.12g}). "
        f"The lateral Magic Formula (4.5) peaks at exactly D_y = {float(facts.d_y):g} N "
        f"(sin(C_y atan(tan(pi/(2 C_y)))) = 1, varpi_1 increasing), at slip angle "
        f"[{a0:.6f}, {a1:.6f}] rad ({math.degrees(a0):.3f} deg) under {facts.tyre_units}; "
        f"with F_z = {float(facts.f_z):g} N (= m g l_r/(2l) = {float(facts.load_check):g} N "
        f"at g = {float(GRAVITY):g}) mu_peak = D_y/F_z = {float(facts.mu_peak):.5f}, so the "
        f"adhesion limit is mu_peak g = {limit:.5g} m/s^2 (4 D_y/m = "
        f"{float(facts.force_limit):.5g}; even the longitudinal peak D_x/F_z g = "
        f"{float(facts.d_x / facts.f_z * GRAVITY):.4g} m/s^2 is below the demand).")
    if facts.exceeds:
        return (
            f"{head} {adhesion_reason(facts)} For the chapter-4 "
            f"results this means no real tyre can deliver the demanded lateral "
            f"acceleration: with a_y = V(beta' + gamma) <= mu_peak g, a controller that makes "
            f"gamma follow gamma_d does so by side-slipping (beta' <= {limit:.4g}/V - "
            f"gamma_d, about {limit / float(facts.speed) - lo / float(facts.speed):.3g} "
            f"rad/s at the peak), with the tyres saturated at their peak force. The RSMC's "
            f"yaw-rate 'tracking' is that of a vehicle beyond its adhesion limit, outside "
            f"the linear-tyre assumptions of (4.26).")
    if facts.within:
        return f"{head} The demand is within the limit."
    return f"{head} The enclosure of the demand contains the limit: undecided."


@check("C4.scenario.adhesion")
def adhesion(ctx: CheckContext) -> Finding:
    facts = adhesion_facts(ctx.interpretation["yaw"]["tyre_units"])
    return Finding(facts.value, adhesion_status(facts), METHOD_ADHESION, adhesion_detail(facts),
                   evidence="proved", reason=adhesion_reason(facts))
