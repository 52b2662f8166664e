r"""Ledger check C4.beta_bound.assumptions: do the assumptions of (4.26) hold along the run?

The bound :math:`\max_t|\beta| = 0.3678` (seed §4.3.1) is computed from the linear
side-slip equation (4.26), which the seed derives for small angles and linear tyres:

* **small β**: :math:`\sin\beta \approx \tan\beta \approx \beta`, :math:`\cos\beta
  \approx 1`; read here as :math:`|\beta| \le \beta_s = 0.1` rad, the threshold of
  :data:`analysis.yaw.sim_beta.ASSUMPTIONS` (at 0.1 rad :math:`\tan\beta` exceeds β by
  0.33 %, :math:`\sin\beta` falls short by 0.17 %);
* **linear tyres**: every slip angle α_i (4.7) inside the range where the lateral Magic
  Formula (4.5) stays within :data:`LINEAR_TOLERANCE` (10 %) of its linear slope,
  :math:`f_y(\alpha) \ge 0.9\,f_y'(0)\,\alpha` for :math:`|\alpha| \le \alpha_{lin}`
  (:func:`linear_limit`, from :func:`proofs.yaw.magic_formula.numeric_tyre_curves` under
  the option ``yaw.tyre_units``; the MF is concave there, so the ratio
  :math:`f_y(\alpha)/(f_y'(0)\alpha)` falls monotonically from 1).

Along the simulated RSMC run of the one-fault lane change (the run of C4.sim.beta_within)
the check measures the share of time, weighted by the sample intervals (trapezoid rule
on the flags), at which either assumption fails, and the largest slip angle.  The
verdict is ``gap`` when that share is at least :data:`MATERIAL_SHARE` (5 % of the run:
more than the transients at the steering corners), ``reproduced`` otherwise.

The check is three parts: :func:`assumption_facts` computes a frozen
:class:`AssumptionFacts` (no text), :func:`assumption_status` is the verdict,
:func:`assumption_reason` states why and :func:`assumption_detail` formats the ledger's
detail text.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from scipy.optimize import brentq

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.analysis.yaw.sim_beta import SMALL_BETA
from vehicle_workbench.analysis.yaw.sim_runs import run_for
from vehicle_workbench.proofs.options import Interpretation
from vehicle_workbench.proofs.yaw.magic_formula import numeric_tyre_curves
from vehicle_workbench.sim.yaw.functions import yaw_functions

__all__ = ["LINEAR_TOLERANCE", "MATERIAL_SHARE", "linear_limit", "AssumptionFacts",
           "assumption_facts", "assumption_status", "assumption_reason", "assumption_detail",
           "METHOD"]

#: the lateral force may fall this far below its linear slope inside the "linear range"
LINEAR_TOLERANCE = 0.10
#: the share of the run from which a failure of the assumptions is material
MATERIAL_SHARE = 0.05
#: the slip angles considered at all (rad): beyond 90 degrees there is no tyre model
_ALPHA_MAX = math.pi / 2
#: the lane change of §4.3 (s)
_MANOEUVRE = (1.0, 5.0)

METHOD = ("closed-loop simulation (sampled evidence) of the one-fault RSMC run, its slip "
          "angles from the generated (4.7); the Magic Formula's linear range by Brent's "
          "method on f_y(alpha) / (f_y'(0) alpha) = 1 - tolerance")


@cache
def linear_limit(tyre_units: str = "percent_degree",
                 tolerance: float = LINEAR_TOLERANCE) -> float:
    r"""The slip angle :math:`\alpha_{lin}` (rad) where :math:`f_y(\alpha) = (1 - tol)
    f_y'(0)\alpha`, capped at π/2 (the linear range then covers every slip angle).

    Parameters
    ----------
    tyre_units : str
        The option ``yaw.tyre_units`` (how the Magic Formula reads α).
    tolerance : float
        The allowed relative shortfall of the force below its linear slope.

    Returns
    -------
    float
        :math:`\alpha_{lin}` in rad.

    Examples
    --------
    >>> round(linear_limit("percent_degree"), 5), linear_limit("ratio_radian") > 1
    (0.03314, True)
    """
    curves = numeric_tyre_curves(tyre_units)
    a = sp.Symbol("a", real=True)
    fy = sp.lambdify(a, curves.fy(a), modules="math")
    slope = float(curves.fy_slope(0))

    def shortfall(alpha: float) -> float:
        return fy(alpha) / (slope * alpha) - (1 - tolerance)
    if shortfall(_ALPHA_MAX) >= 0:
        return _ALPHA_MAX
    return float(brentq(shortfall, 1e-9, _ALPHA_MAX, xtol=1e-15))


@dataclass(frozen=True)
class AssumptionFacts:
    r"""Where the small-angle and linear-tyre assumptions of (4.26) fail along the run.

    Attributes
    ----------
    small_beta : float
        :math:`\beta_s` (rad).
    alpha_lin : float
        :math:`\alpha_{lin}` (rad) of the tyre reading.
    tyre_units : str
        The option ``yaw.tyre_units``.
    duration : float
        The time the run covers (s).
    share_outside : float
        Share of that time at which :math:`|\beta| > \beta_s` or some
        :math:`|\alpha_i| > \alpha_{lin}`.
    share_beta, share_alpha : float
        The same for each assumption alone.
    share_manoeuvre : float
        The share of the lane change [1, 5] s at which either fails.
    first_outside : float or None
        The first time either fails.
    max_abs_beta : float
        :math:`\max_t|\beta|` (rad).
    max_abs_alpha : float
        :math:`\max_{t,i}|\alpha_i|` (rad).
    worst_wheel : int
        The wheel (1-4) of that slip angle.
    t_max_alpha : float
        Its time (s).
    tan_error : float
        :math:`\tan\beta_s/\beta_s - 1`.
    stop : str
        How the run ended.
    """

    small_beta: float
    alpha_lin: float
    tyre_units: str
    duration: float
    share_outside: float
    share_beta: float
    share_alpha: float
    share_manoeuvre: float
    first_outside: float | None
    max_abs_beta: float
    max_abs_alpha: float
    worst_wheel: int
    t_max_alpha: float
    tan_error: float
    stop: str

    @property
    def value(self) -> dict[str, float]:
        """The ledger value (``share_of_time_outside``, ``max_abs_slip_angle_rad``, ...)."""
        return {"share_of_time_outside": self.share_outside,
                "max_abs_slip_angle_rad": self.max_abs_alpha,
                "max_abs_beta_rad": self.max_abs_beta, "linear_limit_rad": self.alpha_lin,
                "small_beta_rad": self.small_beta}


def _share(t: np.ndarray, flags: np.ndarray) -> float:
    """Time share of ``flags`` by the trapezoid rule (zero-length steps weigh nothing)."""
    dt = np.diff(t)
    total = float(dt.sum())
    if total <= 0:
        return float(flags.mean()) if flags.size else 0.0
    f = flags.astype(float)
    return float(np.sum(dt * (f[:-1] + f[1:]) / 2) / total)


def assumption_facts(interp: Interpretation) -> AssumptionFacts:
    """Measure the assumptions of (4.26) along the one-fault RSMC run of ``interp``.

    Parameters
    ----------
    interp : Interpretation
        The yaw options of the run (``tyre_units`` also fixes the linear range).

    Returns
    -------
    AssumptionFacts
        Where and how much the assumptions fail.
    """
    yaw = interp["yaw"]
    run = run_for(interp, "one_fault", "RSMC")
    fns = yaw_functions(yaw["tyre_units"], yaw["mz_form"])
    alpha = np.array([fns.slip_angle(z[:7], d) for z, d in zip(run.z, run.signals["delta"])])
    abs_alpha = np.abs(alpha).reshape(-1, 4)
    limit = linear_limit(yaw["tyre_units"])
    beta_out = np.abs(run.beta) > SMALL_BETA
    alpha_out = (abs_alpha > limit).any(axis=1)
    outside = beta_out | alpha_out
    lane = run.window(*_MANOEUVRE)
    k = np.unravel_index(int(np.argmax(abs_alpha)), abs_alpha.shape)
    return AssumptionFacts(
        SMALL_BETA, limit, yaw["tyre_units"], float(run.t[-1] - run.t[0]),
        _share(run.t, outside), _share(run.t, beta_out), _share(run.t, alpha_out),
        _share(run.t[lane], outside[lane]),
        float(run.t[np.argmax(outside)]) if outside.any() else None,
        float(np.abs(run.beta).max()), float(abs_alpha[k]), int(k[1]) + 1, float(run.t[k[0]]),
        math.tan(SMALL_BETA) / SMALL_BETA - 1, f"{run.stop.kind} at t = {run.stop.t:.4g} s")


def assumption_status(facts: AssumptionFacts) -> str:
    """The verdict: ``gap`` when the assumptions fail for at least :data:`MATERIAL_SHARE`.

    The bound of (4.26) then rests on approximations the run does not satisfy for a
    material part of its time; ``reproduced`` when they hold but for less.

    Parameters
    ----------
    facts : AssumptionFacts
        What the run shows.

    Returns
    -------
    str
        ``gap`` or ``reproduced``.
    """
    return "gap" if facts.share_outside >= MATERIAL_SHARE else "reproduced"


def assumption_reason(facts: AssumptionFacts) -> str:
    """Why the verdict: the share of the run outside the assumptions, against the material one.

    Parameters
    ----------
    facts : AssumptionFacts
        What the run shows.

    Returns
    -------
    str
        One sentence, for ``gap`` and for ``reproduced``.
    """
    material = facts.share_outside >= MATERIAL_SHARE
    return (f"The small-beta (|beta| <= {facts.small_beta:g} rad) or linear-tyre (|alpha_i| <= "
            f"alpha_lin = {facts.alpha_lin:.5f} rad) assumption of (4.26) fails on "
            f"{'' if material else 'only '}{facts.share_outside:.1%} of the one-fault RSMC run, "
            f"{'at least' if material else 'below'} the {MATERIAL_SHARE:.0%} from which a "
            f"failure is material (largest slip angle {facts.max_abs_alpha:.4f} rad, "
            f"{facts.max_abs_alpha / facts.alpha_lin:.2g} x alpha_lin).")


def assumption_detail(facts: AssumptionFacts) -> str:
    """The ledger's detail text of C4.beta_bound.assumptions.

    Parameters
    ----------
    facts : AssumptionFacts
        What the run shows.

    Returns
    -------
    str
        The detail, with the numbers it rests on.
    """
    deg = 180 / math.pi
    material = facts.share_outside >= MATERIAL_SHARE
    return (f"thresholds: small beta |beta| <= {facts.small_beta:g} rad (tan beta exceeds beta "
            f"there by {facts.tan_error:.2%}); linear tyres |alpha_i| <= alpha_lin = "
            f"{facts.alpha_lin:.5f} rad ({facts.alpha_lin * deg:.3f} deg), where the lateral "
            f"Magic Formula ({facts.tyre_units}) falls {LINEAR_TOLERANCE:.0%} below its "
            f"linear slope. Along the one-fault RSMC run ({facts.duration:g} s, "
            f"{facts.stop}): either assumption fails on {facts.share_outside:.1%} of the time"
            + (f" (first at t = {facts.first_outside:.3f} s)" if facts.first_outside is not None
               else "")
            + f", {facts.share_manoeuvre:.1%} of the lane change [1, 5] s; |beta| > "
            f"{facts.small_beta:g} rad on {facts.share_beta:.1%} (max|beta| = "
            f"{facts.max_abs_beta:.4f} rad), a slip angle beyond alpha_lin on "
            f"{facts.share_alpha:.1%}; the largest slip angle is {facts.max_abs_alpha:.4f} rad "
            f"({facts.max_abs_alpha * deg:.2f} deg, {facts.max_abs_alpha / facts.alpha_lin:.2g}"
            f" x alpha_lin) at wheel {facts.worst_wheel}, t = {facts.t_max_alpha:.3f} s. "
            f"Criterion: a failure on >= {MATERIAL_SHARE:.0%} of the run is material: "
            + ("the bound 0.3678 of (4.26) rests on small-angle, linear-tyre approximations "
               "this run leaves for a material share of its time (the seed does not check "
               "them)." if material else
               "the assumptions hold but for an immaterial share of the run."))


@check("C4.beta_bound.assumptions")
def assumptions_check(ctx: CheckContext) -> Finding:
    facts = assumption_facts(ctx.interpretation)
    return Finding(facts.value, assumption_status(facts), METHOD, assumption_detail(facts),
                   evidence="simulated", reason=assumption_reason(facts))
