"""What a designer should take from chapter 3's simulations, built from the computed facts.

The closing notes of ``notebooks/braking_sim.py`` are :func:`render` of
:func:`braking_notes`: the lateral comparison of ``C3.sim.sdre1_lateral``, the actuator
commands of ``C3.sim.actuators``, the layer exit of ``C3.sim.in_layer``, the premise
(P3) under the coupled :math:`D_s` and the cost ordering of ``C3.J.order`` are the
ledger's own facts, so a note cannot recommend the ISMC without the actuation it needs
(``tests/analysis/braking/test_sim_claims.py`` holds the two together).  Numbers of the
runs are the nominal run's (as in the notebook); the statuses are the ledger's.
"""
from __future__ import annotations

from dataclasses import dataclass

from vehicle_workbench.analysis.braking.sim_claims import claim_J_order, claim_sdre1_lateral
from vehicle_workbench.analysis.braking.sim_runs import first_exit, three_runs
from vehicle_workbench.analysis.checks.c3_actuators import actuator_facts
from vehicle_workbench.proofs.braking.ismc_reaching import COUPLING, seed_premises
from vehicle_workbench.proofs.options import Interpretation
from vehicle_workbench.sim.braking.config import BrakingConfig

__all__ = ["BrakingNotes", "braking_notes", "render"]


@dataclass(frozen=True)
class BrakingNotes:
    """The facts of the closing notes."""

    lateral_status: str
    lateral_ratio: float
    actuators: str
    violations: dict[str, tuple[str, ...]]
    max_steer: dict[str, float]
    steer_limit: float
    exit_time: float | None
    exit_speed: float | None
    p3_coupled: bool
    order_status: str


def braking_notes(interp: Interpretation) -> BrakingNotes:
    """The facts under ``interp`` (the runs are the ledger's, cached per process)."""
    config = BrakingConfig.from_interpretation(interp)
    lateral = claim_sdre1_lateral(config)
    actuation = actuator_facts(interp)
    ismc = three_runs(config)["SDRE+ISMC"]
    k = first_exit(ismc)
    return BrakingNotes(
        str(lateral.status),
        lateral.value["max_vy_SDRE1"] / lateral.value["max_vy_ISMC"],
        actuation.actuators,
        {case: tuple(bad) for case, bad in actuation.violations().items()},
        {c.case: c.max_abs_dS for c in actuation.cases},
        actuation.steer_limit,
        None if k is None else float(ismc.t[k]),
        None if k is None else float(ismc.x[k, 0]),
        bool(seed_premises(COUPLING).p3),
        str(claim_J_order(config).status),
    )


def render(notes: BrakingNotes) -> str:
    """The notes as Markdown bullets."""
    bad = {case: limits for case, limits in notes.violations.items() if limits}
    if notes.lateral_status == "reproduced":
        first = (f"The combined scheme does what the seed claims for the transient: under the "
                 f"40 % rear-left degradation SDRE1 drifts sideways ({notes.lateral_ratio:.3g} "
                 f"times SDRE+ISMC's largest V_y), SDRE+ISMC stays close to SDRE0 "
                 f"(`C3.sim.sdre1_lateral`)")
    else:
        first = (f"The lateral comparison the seed draws does not reproduce "
                 f"(`C3.sim.sdre1_lateral`: {notes.lateral_status})")
    if bad:
        def said(case, limits):
            parts = []
            if "steering" in limits:
                parts.append(f"steers up to {notes.max_steer[case]:.3g} rad against "
                             f"{notes.steer_limit:g} rad")
            if "drive torque" in limits:
                parts.append("drives with its brakes (negative torques)")
            return f"{case} " + " and ".join(parts)

        first += (f"; but only with {notes.actuators} actuators: "
                  + "; ".join(said(c, lim) for c, lim in bad.items())
                  + " (`C3.sim.actuators`).  Keep the ISMC on top of the SDRE only with "
                  "its actuation limits in the design (what survives them: "
                  "`C3.sim.saturated`).")
    else:
        first += (f", within the steering and torque limits of {notes.actuators} actuators "
                  f"(`C3.sim.actuators`).  Keep the ISMC on top of the SDRE.")
    if notes.exit_time is None:
        layer = "SDRE+ISMC stays in its boundary layer to the stop (`C3.sim.in_layer`)."
    else:
        layer = (f"SDRE+ISMC leaves its boundary layer at t = {notes.exit_time:.2f} s, "
                 f"V_x = {notes.exit_speed:.2f} m/s (`C3.sim.in_layer`): it is lost at low "
                 f"speed by the 1 kHz hold, not by the law.  Either raise the control rate, "
                 f"or widen $\\varepsilon$ (or lower $\\rho$) as $V_x$ falls, since the held "
                 f"layer gain grows like $h\\rho/(\\varepsilon V_x^2)$; or hand over to a "
                 f"plain ABS below that speed.")
    p3 = ("With the coupled $D_s$ the seed's disturbance bound (P3) no longer holds: raise "
          "$\\rho_d$ with the coupling, or the reaching guarantee is void."
          if not notes.p3_coupled else
          "The seed's disturbance bound (P3) still holds with the coupled $D_s$.")
    order = ("Do not choose between the schemes by the seed's printed costs: their ordering "
             f"is {notes.order_status} by the runs (`C3.J.order`)"
             + (", and the SDRE+ISMC cost is inflated by its chattering tail below the "
                "layer-exit speed." if notes.exit_time is not None else ".")
             if notes.order_status != "reproduced" else
             "The runs order the costs as the seed prints them (`C3.J.order`).")
    return "\n".join(f"* {b}" for b in (first, layer, p3, order))
