r"""Ledger check of the chapter-3 vehicle's physics: C3.critical_speed (bicycle part of the
braking model, seed §3.3.2).

The seed's vehicle oversteers, :math:`C_fl_1 > C_rl_2` with :math:`C_r = C_{rr} + C_{rl}`,
so the lateral :math:`(V_y, \gamma)` block of :math:`A_1` at straight running has a
positive real eigenvalue above the critical speed

.. math:: V_{crit} = (l_1 + l_2)\sqrt{\frac{C_fC_r}{m(C_fl_1 - C_rl_2)}},

and the chapter-3 runs start at :math:`V_x(0) = e_1(0)_1 = 30` m/s (§3.3.2).

The check is four parts: :func:`critical_speed_facts` computes a frozen
:class:`CriticalSpeedFacts` (no text), :func:`critical_speed_status` is the verdict on
it, :func:`critical_speed_reason` says why, and :func:`critical_speed_detail` formats the
ledger's detail text.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.proofs.braking.oversteer import (
    critical_speed,
    lateral_eigenvalues,
    textbook_identity,
)
from vehicle_workbench.proofs.braking.parameters import (
    braking_parameters,
    braking_symbols,
    initial_state,
)

METHOD_CRITICAL_SPEED = ("symbolic (sympy): positive root of det A1[1:3, 1:3] at delta = 0, "
                         "identity with the textbook formula on the oversteer domain; exact "
                         "eigenvalues of the lateral block at the start state")


@dataclass(frozen=True)
class CriticalSpeedFacts:
    r"""The critical speed of the seed's vehicle and the speed its runs start at.

    Attributes
    ----------
    front_moment, rear_moment : sympy.Rational
        :math:`C_fl_1` and :math:`C_rl_2` (N m/rad), exactly.
    oversteer : bool
        :math:`C_fl_1 > C_rl_2`.
    critical : sympy.Expr
        :math:`V_{crit}` at the seed's parameters, exactly (``oo`` if not oversteering).
    identity : sympy.Expr
        Model root minus the textbook formula, simplified on the oversteer domain
        (``0`` is the proof that they are the same expression).
    start_speed : sympy.Rational
        :math:`V_x(0)` of the seed's initial state :math:`e_1(0)`.
    start_delta : sympy.Rational
        :math:`\delta(0)` of the same state (rad).
    eigenvalues_straight : tuple of float
        Eigenvalues of the lateral block at :math:`V_x(0)`, :math:`\delta = 0` (1/s),
        from their exact expressions.
    eigenvalues_start : tuple of float
        The same at :math:`\delta = \delta(0)`, the seed's actual start state.
    """

    front_moment: sp.Rational
    rear_moment: sp.Rational
    oversteer: bool
    critical: sp.Expr
    identity: sp.Expr
    start_speed: sp.Rational
    start_delta: sp.Rational
    eigenvalues_straight: tuple[float, float]
    eigenvalues_start: tuple[float, float]

    @property
    def value(self) -> dict[str, float]:
        """The ledger value ``{"critical_speed": m/s, "start_speed": m/s}``."""
        return {"critical_speed": float(self.critical), "start_speed": float(self.start_speed)}

    @property
    def above(self) -> bool:
        """Whether the runs start above the critical speed."""
        return bool(self.start_speed > self.critical)

    @property
    def unstable_rate(self) -> float:
        """The largest real part of the lateral eigenvalues at the start state (1/s)."""
        return max(self.eigenvalues_start)


def critical_speed_facts(friction: str = "lambda_v", force: str = "chord") -> CriticalSpeedFacts:
    """Compute the critical speed, its textbook identity and the start state's lateral modes.

    Parameters
    ----------
    friction, force : str
        The braking interpretation (``friction_velocity``, ``sdc_force``).

    Returns
    -------
    CriticalSpeedFacts
        What the workbench found.

    Examples
    --------
    >>> facts = critical_speed_facts()
    >>> round(float(facts.critical), 2), facts.start_speed, facts.identity
    (26.05, 30, 0)
    """
    s, p = braking_symbols(), braking_parameters()
    front = (s["C_f"] * s["l_1"]).xreplace(p)
    rear = ((s["C_rr"] + s["C_rl"]) * s["l_2"]).xreplace(p)
    crit = critical_speed(friction, force)
    start = initial_state()
    v0, delta0 = start[0], start[3]

    def real_parts(values):
        return tuple(float(sp.re(sp.N(e, 30))) for e in values)

    return CriticalSpeedFacts(
        front, rear, crit.oversteer, crit.value, textbook_identity(friction, force), v0, delta0,
        real_parts(lateral_eigenvalues(v0, 0, friction, force)),
        real_parts(lateral_eigenvalues(v0, delta0, friction, force)))


def critical_speed_status(facts: CriticalSpeedFacts) -> str:
    """The verdict: ``gap`` when an oversteering vehicle's runs start above its critical speed.

    The seed's argument (Assumption 3.4: controllability of the SDC pair) never mentions
    that straight running is open-loop unstable at the start, so then the seed misses a
    case.  Otherwise the tested statement does not hold for the seed's data (``differs``);
    ``reproduced`` is never returned, because the seed states nothing about it.

    Parameters
    ----------
    facts : CriticalSpeedFacts
        What the workbench found.

    Returns
    -------
    str
        ``gap`` or ``differs``.
    """
    return "gap" if facts.oversteer and facts.above else "differs"


def critical_speed_reason(facts: CriticalSpeedFacts) -> str:
    """Why C3.critical_speed has its status: oversteer, and the start speed against V_crit.

    Parameters
    ----------
    facts : CriticalSpeedFacts
        What the workbench found.

    Returns
    -------
    str
        One or two sentences with the moments, the speeds and the unstable rate.
    """
    front, rear = float(facts.front_moment), float(facts.rear_moment)
    if not facts.oversteer:
        return (f"Cf l1 = {front:.6g} <= Cr l2 = {rear:.6g} N m/rad: the vehicle does not "
                f"oversteer, so straight running is open-loop stable at every speed (no gap).")
    start, crit = float(facts.start_speed), float(facts.critical)
    if not facts.above:
        return (f"The runs start at Vx(0) = {start:g} m/s, not above the critical speed "
                f"V_crit = {crit:.4f} m/s, so straight running is open-loop stable throughout "
                f"(no gap).")
    return (f"The vehicle oversteers (Cf l1 = {front:.6g} > Cr l2 = {rear:.6g} N m/rad) and the "
            f"runs start at Vx(0) = {start:g} m/s, above V_crit = {crit:.4f} m/s, so straight "
            f"running is open-loop unstable at the start (eigenvalue {facts.unstable_rate:+.6g} "
            f"1/s). The seed's argument (Assumption 3.4) does not mention it.")


def critical_speed_detail(facts: CriticalSpeedFacts) -> str:
    """The ledger's detail text of C3.critical_speed.

    Parameters
    ----------
    facts : CriticalSpeedFacts
        What the workbench found.

    Returns
    -------
    str
        The detail, with the numbers it rests on.
    """
    moments = (f"Cf l1 = {float(facts.front_moment):.6g} vs Cr l2 = (Crr + Crl) l2 = "
               f"{float(facts.rear_moment):.6g} N m/rad")
    if not facts.oversteer:
        return (f"{moments}: the vehicle does not oversteer, the lateral determinant is "
                f"positive at every speed and straight running is open-loop stable; the "
                f"tested statement does not hold (no gap).")
    identity = ("equal to the textbook (l1 + l2) sqrt(Cf Cr / (m (Cf l1 - Cr l2))) "
                "(symbolic identity, sympy)" if facts.identity == 0 else
                f"NOT equal to the textbook formula (residual {facts.identity})")
    head = (f"{moments}: the vehicle oversteers. det A1[Vy, gamma] at delta = 0 vanishes at "
            f"the critical speed V_crit = {float(facts.critical):.4f} m/s, {identity}; "
            f"the runs start at Vx(0) = {float(facts.start_speed):g} m/s")
    if not facts.above:
        return (f"{head}, not above it: straight running is open-loop stable throughout the "
                f"braking runs; the tested statement does not hold (no gap).")
    lo, hi = facts.eigenvalues_start
    s_lo, s_hi = facts.eigenvalues_straight
    doubling = math.log(2) / hi if hi > 0 else math.inf
    return (f"{head}, above it. The frozen-speed lateral block there has eigenvalues "
            f"{s_lo:.6g} and {s_hi:+.6g} 1/s at delta = 0 ({lo:.6g} and {hi:+.6g} at the "
            f"seed's delta(0) = {float(facts.start_delta):g} rad): straight running is "
            f"open-loop unstable (at that frozen speed a lateral disturbance doubles every "
            f"{doubling:.3g} s), and stays so until Vx has fallen below V_crit. For the "
            f"chapter-3 results this means the "
            f"SDRE (and the ISMC built on it) must actively stabilise an open-loop-unstable "
            f"lateral mode at the start, through the steering and the rear braking torques; "
            f"the seed's argument (Assumption 3.4, controllability of the SDC pair) does not "
            f"mention it.")


@check("C3.critical_speed")
def critical_speed_check(ctx: CheckContext) -> Finding:
    b = ctx.interpretation["braking"]
    facts = critical_speed_facts(b["friction_velocity"], b["sdc_force"])
    return Finding(facts.value, critical_speed_status(facts), METHOD_CRITICAL_SPEED,
                   critical_speed_detail(facts), evidence="proved",
                   reason=critical_speed_reason(facts))
