"""What a designer should take from the side-slip bound of §4.3.1, built from the facts.

The closing notes of ``notebooks/beta_bound.py`` are :func:`render` of
:func:`beta_notes`: the coefficients (``C4.beta_coeffs``), the certified bound under the
printed and the derived coefficients (``C4.beta_bound``), the LMI's bound over every
steering input of the lane change's size (``C4.lmi.beta_peak``) and the share of the
run outside the linear model's assumptions (``C4.beta_bound.assumptions``): the same
facts the ledger's checks compute, so the notes cannot recommend a bound the ledger
finds wanting (``tests/analysis/yaw/test_beta_notes.py``).
"""
from __future__ import annotations

from dataclasses import dataclass

from vehicle_workbench.analysis.checks.c4_assumptions import assumption_facts, assumption_status
from vehicle_workbench.analysis.checks.c4_beta import beta_bound_facts, beta_coeffs_facts
from vehicle_workbench.analysis.checks.c4_lmi import beta_peak_facts
from vehicle_workbench.proofs.options import Interpretation

__all__ = ["BetaNotes", "beta_notes", "render"]


@dataclass(frozen=True)
class BetaNotes:
    """The facts of the closing notes: the derived and printed delta coefficient, the
    certified bounds, the LMI's bound over all inputs of that size and what the constant
    input reaches, the share of the simulated run outside the assumptions."""

    delta_derived: float
    delta_printed: float
    bound_printed: float
    bound_derived: float
    lmi_bound: float
    constant_input_reaches: float
    lmi_holds: bool
    share_outside: float
    assumptions_status: str


def beta_notes(interp: Interpretation) -> BetaNotes:
    """The facts under ``interp``."""
    coeffs = beta_coeffs_facts()
    peak = beta_peak_facts(interp["yaw"]["beta_coeffs"])
    assumptions = assumption_facts(interp)
    return BetaNotes(coeffs.delta_coeff, float(coeffs.printed["delta_coeff"]),
                     beta_bound_facts("printed").value["max_abs_beta"],
                     beta_bound_facts("physical").value["max_abs_beta"],
                     float(peak.lmi_bound), float(peak.constant_input_reaches),
                     bool(peak.holds), assumptions.share_outside,
                     assumption_status(assumptions))


def render(notes: BetaNotes) -> str:
    """The notes as Markdown bullets."""
    ratio = notes.delta_printed / notes.delta_derived
    increase = notes.bound_derived / notes.bound_printed - 1
    lmi = (f"it is not a bound on the side slip of every steering input of that size: a "
           f"constant $\\delta$ of the same amplitude reaches {notes.constant_input_reaches:.4f} "
           f"rad, and the LMI's bound over all such inputs is {notes.lmi_bound:.4f} rad "
           f"(`C4.lmi.beta_peak`); budget with that one if the steering is not the seed's "
           f"signal" if not notes.lmi_holds else
           f"the LMI's bound over every steering input of that size, {notes.lmi_bound:.4f} "
           f"rad, confirms it (`C4.lmi.beta_peak`)")
    outside = (f"on the simulated one-fault run they fail during "
               f"{100 * notes.share_outside:.1f} % of the run "
               f"(`C4.beta_bound.assumptions`: {notes.assumptions_status}), so "
               f"the bound says nothing there" if notes.assumptions_status != "reproduced" else
               f"on the simulated one-fault run they fail during only "
               f"{100 * notes.share_outside:.1f} % of the run "
               f"(`C4.beta_bound.assumptions`)")
    bullets = [
        f"(4.26) is a one-line consequence of the lateral force balance with linear tyres, "
        f"linearised at straight running; its $\\beta$ and $\\gamma_d$ coefficients are "
        f"right, its printed $\\delta$ coefficient {notes.delta_printed:g} is "
        f"{ratio:.2f} times the derived {notes.delta_derived:.4f} (`C4.beta_coeffs`).  "
        f"Recompute the coefficients from $C_f$, $m$, $V$ before using the bound.",
        f"Under the derived coefficients the certified bound of the lane change is "
        f"{notes.bound_derived:.4f} rad, {100 * increase:+.1f} % from the printed reading's "
        f"{notes.bound_printed:.4f}; but {lmi}.",
        f"The bound is the maximum of a *linear* model at constant $V = 30$ m/s: it holds "
        f"only while the seed's assumptions hold ($\\gamma \\approx \\gamma_d$, "
        f"$\\dot V \\approx 0$, $|\\beta| \\ll 1$, linear tyres); {outside}.",
    ]
    return "\n".join(f"* {b}" for b in bullets)
