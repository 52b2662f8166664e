"""Ledger checks of the side-slip slice: C4.gamma_ss, C4.lt_ratio, C4.beta_coeffs,
C4.beta_bound (seed §4.3.1, eq. (4.26)).

Each check is three parts: a ``*_facts`` function computing a frozen dataclass of what
the workbench found (no text), a ``*_status`` verdict on those facts, a ``*_reason``
stating why that verdict, and a ``*_detail`` formatter producing the ledger's detail text
from them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import CheckContext, Finding, agrees, deviation, half_unit
from vehicle_workbench.analysis.yaw.figure_data import beta_bound_curves
from vehicle_workbench.analysis.yaw.sim_figures import caption_beta_bound, fig_beta_bound
from vehicle_workbench.proofs.yaw.beta_bound import (
    beta_bound,
    beta_coefficients,
    gamma_ss_at,
    gamma_ss_expr,
    lt_ratio_max,
    steering_response,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.side_slip import simulate_side_slip

SPEED = 30

METHOD_GAMMA_SS = "exact evaluation of (4.9) (sympy)"
METHOD_LT_RATIO = "closed form of the filter (4.8) (sympy) + arb branch and bound (rigorous)"
METHOD_BETA_COEFFS = "linearisation of the two-track lateral equation with (4.7) (sympy)"
METHOD_BETA_BOUND = ("closed form (sympy, proved by substitution) + arb branch and bound "
                     "(rigorous); cross-checked by a Radau integration")


# --- C4.gamma_ss ------------------------------------------------------------------------

@dataclass(frozen=True)
class GammaSsFacts:
    r"""The steady-state yaw-rate gain (4.9) at one speed, and the range the seed implies.

    .. math:: \gamma_{ss} = \frac{2 V C_f C_r (l_f + l_r)}
              {2 C_f C_r (l_f + l_r)^2 - m V^2 (l_f C_f - l_r C_r)}

    The seed prints no :math:`\gamma_{ss}`; its :math:`\max_t l_t\gamma_d/V` = ``printed``
    under the steering amplitude :math:`\delta_0` implies
    :math:`\gamma_{ss} = (\text{printed} \pm \tfrac12\text{unit})\,V/(l_t\delta_0)`,
    the interval ``[implied_lo, implied_hi]``.

    Attributes
    ----------
    speed :
        V in m/s.
    gamma_ss :
        (4.9) at ``speed`` with the seed's parameters, exact (sympy).
    neutral :
        (4.9) with :math:`C_r = C_f`, :math:`l_r = l_f` (neutral steer), simplified.
    printed :
        The seed's :math:`\max_t l_t\gamma_d/V` (claim C4.lt_ratio).
    implied_lo, implied_hi :
        The :math:`\gamma_{ss}` range that ``printed`` implies.
    """

    speed: float
    gamma_ss: sp.Expr
    neutral: sp.Expr
    printed: str
    implied_lo: float
    implied_hi: float

    @property
    def value(self) -> float:
        return float(self.gamma_ss)


def gamma_ss_facts(speed: float = SPEED) -> GammaSsFacts:
    r"""Evaluate (4.9) exactly at ``speed`` and the range the printed 0.016 implies.

    Examples
    --------
    >>> gamma_ss_facts().gamma_ss
    12
    """
    s, p = yaw_symbols(), yaw_parameters()
    printed = CLAIMS["C4.lt_ratio"].printed
    scale = speed / (p[s["l_t"]] * p[s["delta_amp"]])
    lo = float((sp.Rational(printed) - sp.Rational(half_unit(printed))) * scale)
    hi = float((sp.Rational(printed) + sp.Rational(half_unit(printed))) * scale)
    neutral = sp.simplify(gamma_ss_expr().subs({s["C_r"]: s["C_f"], s["l_r"]: s["l_f"]}))
    return GammaSsFacts(speed, gamma_ss_at(speed), neutral, printed, lo, hi)


def gamma_ss_status(facts: GammaSsFacts) -> str:
    """``reproduced`` when (4.9) lies in the range the printed ratio implies."""
    return "reproduced" if facts.implied_lo <= facts.gamma_ss <= facts.implied_hi else "differs"


def gamma_ss_reason(facts: GammaSsFacts) -> str:
    """Why the verdict: (4.9) against the range the printed ratio implies."""
    inside = facts.implied_lo <= facts.gamma_ss <= facts.implied_hi
    return (f"gamma_ss = {facts.gamma_ss} 1/s per rad from (4.9) at V = {facts.speed} lies "
            f"{'inside' if inside else 'outside'} [{facts.implied_lo:.4g}, "
            f"{facts.implied_hi:.4g}], the range the seed's max{{lt gamma_d/V}} = "
            f"{facts.printed} implies.")


def gamma_ss_detail(facts: GammaSsFacts) -> str:
    """The ledger's detail text of C4.gamma_ss."""
    return (f"gamma_ss = {facts.gamma_ss} 1/s per rad at V = {facts.speed}; with Cf = Cr and "
            f"lf = lr (4.9) reduces to {facts.neutral} (neutral steer). Not printed in the "
            f"seed; the value its max{{lt gamma_d/V}} = {facts.printed} implies is "
            f"[{facts.implied_lo:.4g}, {facts.implied_hi:.4g}].")


@check("C4.gamma_ss")
def gamma_ss(ctx: CheckContext) -> Finding:
    facts = gamma_ss_facts()
    return Finding(facts.value, gamma_ss_status(facts), METHOD_GAMMA_SS, gamma_ss_detail(facts),
                   evidence="computed", reason=gamma_ss_reason(facts))


# --- C4.lt_ratio ------------------------------------------------------------------------

@dataclass(frozen=True)
class LtRatioFacts:
    r"""Certified enclosure of :math:`\max_t l_t\gamma_d(t)/V` under the lane change.

    :math:`\gamma_d` is the closed-form output of the reference filter (4.8).

    Attributes
    ----------
    speed :
        V in m/s.
    lo, hi :
        Rigorous enclosure of the maximum (arb).
    printed :
        The seed's value (0.016).
    agrees :
        Both ends within half a unit of the printed last digit.
    """

    speed: float
    lo: float
    hi: float
    printed: str
    agrees: bool

    @property
    def value(self) -> float:
        return (self.lo + self.hi) / 2


def lt_ratio_facts(speed: float = SPEED) -> LtRatioFacts:
    r"""Enclose :math:`\max_t l_t\gamma_d/V` and compare it with the printed value."""
    lo, hi = lt_ratio_max(speed)
    printed = CLAIMS["C4.lt_ratio"].printed
    return LtRatioFacts(speed, lo, hi, printed, agrees(lo, printed) and agrees(hi, printed))


def lt_ratio_status(facts: LtRatioFacts) -> str:
    """``reproduced`` when the whole enclosure agrees with the printed value."""
    return "reproduced" if facts.agrees else "differs"


def lt_ratio_reason(facts: LtRatioFacts) -> str:
    """Why the verdict: the certified enclosure against the printed value's tolerance."""
    return (f"The certified enclosure [{facts.lo:.12g}, {facts.hi:.12g}] of max_t lt "
            f"gamma_d(t)/V at V = {facts.speed} lies {'within' if facts.agrees else 'outside'} "
            f"the printed {facts.printed} +/-{half_unit(facts.printed):g}.")


def lt_ratio_detail(facts: LtRatioFacts) -> str:
    """The ledger's detail text of C4.lt_ratio."""
    return (f"max_t lt gamma_d(t)/V at V = {facts.speed} lies in [{facts.lo:.12g}, "
            f"{facts.hi:.12g}] (certified); printed {facts.printed}, tolerance "
            f"+/-{half_unit(facts.printed):g}.")


@check("C4.lt_ratio")
def lt_ratio(ctx: CheckContext) -> Finding:
    facts = lt_ratio_facts()
    return Finding(facts.value, lt_ratio_status(facts), METHOD_LT_RATIO, lt_ratio_detail(facts),
                   evidence="proved", reason=lt_ratio_reason(facts))


# --- C4.beta_coeffs ---------------------------------------------------------------------

@dataclass(frozen=True)
class BetaCoeffsFacts:
    r"""The linearised side-slip equation (4.26) derived from the two-track model.

    .. math:: \dot\beta = a_\beta\beta + a_\gamma\gamma_d + a_\delta\delta,\quad
              a_\beta = -\frac{2(C_f + C_r)}{mV},\ a_\gamma = -1,\
              a_\delta = \frac{2C_f}{mV}

    Attributes
    ----------
    a_beta, a_gamma, a_delta :
        The derived coefficients at V = 30 (exact).
    printed :
        The seed's ``beta_coeff`` and ``delta_coeff`` (both 0.90).
    beta_ok, delta_ok, gamma_ok :
        Whether :math:`-a_\beta`, :math:`a_\delta` agree with the printed values
        and :math:`a_\gamma = -1`.
    """

    a_beta: sp.Expr
    a_gamma: sp.Expr
    a_delta: sp.Expr
    printed: dict
    beta_ok: bool
    delta_ok: bool
    gamma_ok: bool

    @property
    def beta_coeff(self) -> float:
        r""":math:`2(C_f + C_r)/(mV) = -a_\beta`."""
        return float(-self.a_beta)

    @property
    def delta_coeff(self) -> float:
        r""":math:`2C_f/(mV) = a_\delta`."""
        return float(self.a_delta)

    @property
    def value(self) -> dict:
        return {"beta_coeff": self.beta_coeff, "delta_coeff_physical": self.delta_coeff}


def beta_coeffs_facts(speed: float = SPEED) -> BetaCoeffsFacts:
    r"""Derive (4.26)'s coefficients and compare them with the printed 0.90, -1, 0.90."""
    printed = CLAIMS["C4.beta_coeffs"].printed
    phys = beta_coefficients("physical", speed)
    return BetaCoeffsFacts(
        phys.a_beta, phys.a_gamma, phys.a_delta, printed,
        agrees(float(-phys.a_beta), printed["beta_coeff"]),
        agrees(float(phys.a_delta), printed["delta_coeff"]), phys.a_gamma == -1)


def beta_coeffs_status(facts: BetaCoeffsFacts) -> str:
    """``reproduced`` when all three coefficients agree with the seed's."""
    return ("reproduced" if facts.beta_ok and facts.delta_ok and facts.gamma_ok
            else "differs")


def beta_coeffs_reason(facts: BetaCoeffsFacts) -> str:
    """Why the verdict: which derived coefficients match the printed ones and which differ."""
    printed = facts.printed
    rows = ((f"-2(Cf+Cr)/(mV) = -{facts.beta_coeff:.4f}", f"-{printed['beta_coeff']}",
             facts.beta_ok, deviation(facts.beta_coeff, printed["beta_coeff"])),
            (f"the gamma_d coefficient {facts.a_gamma}", "-1", facts.gamma_ok, None),
            (f"2Cf/(mV) = {facts.delta_coeff:.4f} for delta", printed["delta_coeff"],
             facts.delta_ok, deviation(facts.delta_coeff, printed["delta_coeff"])))
    differ = [f"{name} differs from the printed {seed}" + (f" ({dev})" if dev else "")
              for name, seed, ok, dev in rows if not ok]
    match = [f"{name} matches {seed}" for name, seed, ok, _ in rows if ok]
    if not differ:
        return f"All three derived coefficients of (4.26) match the seed's: {', '.join(match)}."
    return (f"Derived from the two-track model, {'; '.join(differ)}"
            + (f", while {' and '.join(match)}" if match else "") + ".")


def beta_coeffs_detail(facts: BetaCoeffsFacts) -> str:
    """The ledger's detail text of C4.beta_coeffs."""
    b, d = facts.beta_coeff, facts.delta_coeff
    return (f"derived: beta_dot = -{facts.a_beta * -1} beta + ({facts.a_gamma}) gamma_d + "
            f"{facts.a_delta} delta, i.e. -2(Cf+Cr)/(mV) = -{b:.4f} "
            f"({'matches' if facts.beta_ok else 'differs from'} -0.90), gamma_d coefficient "
            f"{facts.a_gamma} ({'matches' if facts.gamma_ok else 'differs from'} -1), and "
            f"2Cf/(mV) = {d:.4f} for delta, which "
            f"{'matches' if facts.delta_ok else 'differs from'} the printed 0.90 "
            f"({deviation(d, facts.printed['delta_coeff'])}; 0.90 equals 2(Cf+Cr)/(mV), the "
            f"beta coefficient, not the delta one).")


@check("C4.beta_coeffs")
def beta_coeffs(ctx: CheckContext) -> Finding:
    facts = beta_coeffs_facts()
    return Finding(facts.value, beta_coeffs_status(facts), METHOD_BETA_COEFFS,
                   beta_coeffs_detail(facts), evidence="computed",
                   reason=beta_coeffs_reason(facts))


# --- C4.beta_bound ----------------------------------------------------------------------

def _bound_figure(ctx: CheckContext) -> list[tuple[str, str]]:
    """The report's ``c4_beta_bound`` with its caption (nothing without a report): the
    closed form of :func:`analysis.yaw.figure_data.beta_bound_curves`, drawn and captioned
    by :mod:`analysis.yaw.sim_figures` as the notebook ``beta_bound`` does."""
    if ctx.report_dir is None:
        return []
    curves = beta_bound_curves(speed=SPEED)
    path = ctx.save_figure(fig_beta_bound(*curves), "c4_beta_bound")
    return [(path, caption_beta_bound(*curves))] if path else []


@dataclass(frozen=True)
class BetaBoundFacts:
    r"""Certified :math:`\max_{t\ge0}|\beta(t)|` of (4.26) under the seed's lane change.

    The closed form of (4.26) driven by the filter (4.8) is proved by substitution;
    the maximum is enclosed by arb branch and bound on [1, 5] and a tail bound on
    :math:`t \ge 5`; a Radau integration cross-checks it.

    Attributes
    ----------
    which, other :
        The interpretation's coefficients (``printed`` or ``physical``) and the other set.
    enclosure :
        Rigorous interval of :math:`\max_t|\beta|`; ``max_abs_beta`` its midpoint.
    t_peak :
        Interval containing every maximiser on [1, 5].
    sign :
        Sign of β at the maximum (the lobe).
    tail_bound :
        Rigorous bound of :math:`|\beta|` for :math:`t \ge 5`.
    other_max :
        The certified maximum under the other coefficients.
    ode_max :
        :math:`\max|\beta|` of the numerical integration on a 1 ms grid.
    printed :
        The seed's ``max_abs_beta`` (0.3678) and ``t_peak`` (2.60).
    value_ok, time_ok :
        Whether the enclosure agrees with 0.3678 (half a unit) and the peak time with
        2.60 (one unit of the last digit: "at around").
    """

    which: str
    other: str
    max_abs_beta: float
    enclosure: tuple[float, float]
    t_peak: tuple[float, float]
    sign: int
    tail_bound: float
    other_max: float
    ode_max: float
    printed: dict
    value_ok: bool
    time_ok: bool

    @property
    def t_peak_mid(self) -> float:
        return (self.t_peak[0] + self.t_peak[1]) / 2

    @property
    def value(self) -> dict:
        return {"max_abs_beta": self.max_abs_beta, "t_peak": self.t_peak_mid}


def beta_bound_facts(which: str = "printed", speed: float = SPEED) -> BetaBoundFacts:
    r"""Prove the closed form, enclose :math:`\max_t|\beta|` and its time, integrate.

    Raises ``ArithmeticError`` when the closed form does not solve (4.26).

    Examples
    --------
    >>> f = beta_bound_facts("printed")
    >>> [round(x, 10) for x in f.enclosure], f.value_ok, f.time_ok
    ([0.3678208247, 0.3678208247], True, True)
    """
    other = "physical" if which == "printed" else "printed"
    printed = CLAIMS["C4.beta_bound"].printed
    resp = steering_response(which, speed)
    if not all(r == 0 for r in resp.residuals):
        raise ArithmeticError(f"closed form does not solve (4.26): residuals {resp.residuals}")
    bound, alt = beta_bound(which, speed), beta_bound(other, speed)
    lo, hi = bound.enclosure
    t_lo, t_hi = bound.t_peak
    # the seed writes "at around t = 2.60": one unit of the last digit for the time
    value_ok = agrees(lo, printed["max_abs_beta"]) and agrees(hi, printed["max_abs_beta"])
    time_ok = agrees(t_lo, printed["t_peak"], units=1) and agrees(t_hi, printed["t_peak"], units=1)
    run = simulate_side_slip(which, speed)
    return BetaBoundFacts(which, other, bound.value, (lo, hi), (t_lo, t_hi), bound.sign,
                          bound.tail_bound, alt.value, float(np.abs(run.beta).max()), printed,
                          value_ok, time_ok)


def beta_bound_status(facts: BetaBoundFacts) -> str:
    """``reproduced`` when both the maximum and its time agree with the seed."""
    return "reproduced" if facts.value_ok and facts.time_ok else "differs"


def beta_bound_reason(facts: BetaBoundFacts) -> str:
    """Why the verdict: the certified maximum and its time against the printed ones."""
    (lo, hi), (t_lo, t_hi), printed = facts.enclosure, facts.t_peak, facts.printed
    return (f"With the {facts.which} coefficients the certified max_t |beta| in [{lo:.12f}, "
            f"{hi:.12f}] {'agrees' if facts.value_ok else 'disagrees'} with the printed "
            f"{printed['max_abs_beta']} (+/-{half_unit(printed['max_abs_beta']):g}), and its "
            f"time t in [{t_lo:.5f}, {t_hi:.5f}] {'agrees' if facts.time_ok else 'disagrees'} "
            f"with 'at around {printed['t_peak']}' (+/-0.01).")


def beta_bound_detail(facts: BetaBoundFacts) -> str:
    """The ledger's detail text of C4.beta_bound."""
    (lo, hi), (t_lo, t_hi), printed = facts.enclosure, facts.t_peak, facts.printed
    return (
        f"{facts.which} coefficients: max_t |beta| in [{lo:.12f}, {hi:.12f}] (certified; "
        f"{'negative' if facts.sign < 0 else 'positive'} lobe), attained for t in "
        f"[{t_lo:.5f}, {t_hi:.5f}]; |beta| <= {facts.tail_bound:.4f} for t >= 5. "
        f"Printed {printed['max_abs_beta']} at around {printed['t_peak']} (value "
        f"+/-{half_unit(printed['max_abs_beta']):g}, time +/-0.01): "
        f"{'agrees' if facts.value_ok else 'disagrees'} / "
        f"{'agrees' if facts.time_ok else 'disagrees'}. "
        f"With the {facts.other} coefficients the maximum is {facts.other_max:.6f} "
        f"({deviation(facts.other_max, printed['max_abs_beta'])}). Numeric ODE max on a 1 ms "
        f"grid: {facts.ode_max:.8f}.")


@check("C4.beta_bound")
def beta_bound_claim(ctx: CheckContext) -> Finding:
    facts = beta_bound_facts(ctx.interpretation["yaw"]["beta_coeffs"])
    return Finding(facts.value, beta_bound_status(facts), METHOD_BETA_BOUND,
                   beta_bound_detail(facts), _bound_figure(ctx), evidence="proved",
                   reason=beta_bound_reason(facts))
