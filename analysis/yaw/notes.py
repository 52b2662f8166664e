"""What a designer should take from chapter 4's simulations, built from the computed facts.

The closing notes of ``notebooks/yaw_sim.py`` are :func:`render` of :func:`yaw_notes`:
every number and every "holds" in them comes from the same runs and checks the ledger
uses (``C4.sim.multi_fault``, ``C4.sim.detect``, ``C4.scenario.adhesion``), so a note
cannot say the RSMC tracks in a case where the ledger says it does not
(``tests/analysis/yaw/test_notes.py`` holds the two together).
"""
from __future__ import annotations

from dataclasses import dataclass

from vehicle_workbench.analysis.checks.c4_physics import adhesion_facts
from vehicle_workbench.analysis.yaw.calibration import disturbance_rho
from vehicle_workbench.analysis.yaw.sim_claims import ONE, max_abs_error, tracking, tracking_limit
from vehicle_workbench.analysis.yaw.sim_runs import run_for
from vehicle_workbench.proofs.options import Interpretation
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT, SCENARIOS

__all__ = ["CaseNote", "YawNotes", "yaw_notes", "render"]


@dataclass(frozen=True)
class CaseNote:
    """One multi-fault case: the RSMC's largest yaw-rate error after the last fault
    against the tracking limit (``C4.sim.multi_fault``'s criterion), the SMC's, and the
    least ``||G_H||`` of the RSMC run."""

    case: str
    e_rsmc: float
    limit: float
    tracks: bool
    e_smc: float
    min_gain: float


@dataclass(frozen=True)
class YawNotes:
    """The facts of the closing notes."""

    cases: tuple[CaseNote, ...]
    alarm_delay_ms: float | None
    adhesion_ratio: float
    rho_disturbance: float
    rho: float


def yaw_notes(interp: Interpretation) -> YawNotes:
    """The facts under ``interp`` (the runs are the ledger's, cached per process)."""
    cases = []
    for case in MULTI_FAULT:
        last = SCENARIOS[case].last_fault
        R, S = run_for(interp, case, "RSMC"), run_for(interp, case, "SMC")
        e_R, tracks = tracking(R, last)
        cases.append(CaseNote(case, e_R, tracking_limit(R), tracks, max_abs_error(S, last),
                              float(R.signals["G_H_norm"].min())))
    one = run_for(interp, ONE, "RSMC")
    fault = SCENARIOS[ONE].faults[0]
    alarm = one.alarms.get(fault.wheel)
    adhesion = adhesion_facts()
    return YawNotes(tuple(cases), None if alarm is None else 1e3 * (alarm - fault.time),
                    adhesion.demand_lo / float(adhesion.adhesion_limit),
                    float(disturbance_rho(one).triangle), float(interp["yaw"]["rho"]))


def render(notes: YawNotes) -> str:
    """The notes as Markdown bullets."""
    held = [c for c in notes.cases if c.tracks]
    lost = [c for c in notes.cases if not c.tracks]
    if not lost:
        tracking = (f"after each alarm the RSMC holds the yaw rate on its reference in all "
                    f"{len(notes.cases)} multi-fault cases")
    else:
        tracking = (f"after the alarms the RSMC holds the yaw rate on its reference in "
                    f"{len(held)} of {len(notes.cases)} multi-fault cases"
                    + (f" ({', '.join(c.case for c in held)})" if held else "")
                    + "; " + "; ".join(
                        f"in {c.case} its error after the last fault, {c.e_rsmc:.4f} rad/s, "
                        + ("exceeds" if c.e_rsmc > c.limit else "is within")
                        + f" the tracking limit {c.limit:.4f}"
                        + ("" if c.e_rsmc > c.limit else " but the run stopped early")
                        for c in lost))
    worse = [c for c in notes.cases if c.e_smc > c.e_rsmc]
    smc = ("; the SMC's error is larger in "
           + ("all of them" if len(worse) == len(notes.cases) else f"{len(worse)} of them")
           if worse else "; the SMC's error is not larger in any")
    alarm = ("no alarm comes after the outage" if notes.alarm_delay_ms is None else
             f"the alarm comes {notes.alarm_delay_ms:.1f} ms after the outage")
    weakest = min(notes.cases, key=lambda c: c.min_gain)
    bullets = [
        f"The reliable switch: {tracking}{smc} (multi-fault table).  Keep the observer "
        f"and the switch of $H$; {alarm}.",
        f"The seed's lane change is not drivable as specified: it demands "
        f"{notes.adhesion_ratio:.2f} times the adhesion limit of its own tyres "
        f"(`C4.scenario.adhesion`).  Re-plan the manoeuvre (smaller steering amplitude or "
        f"speed) before judging any controller on it.",
        f"$\\rho$ is not in the seed: the disturbance bound gives {notes.rho_disturbance:.2f}, "
        f"the runs use {notes.rho:g}; choose $\\rho$ from Assumption 4.1 for the faults you "
        f"must survive, and remember that no $\\rho$ covers the detection window of an "
        f"undetected outage.",
        f"The least $\\lVert G_H\\rVert$ of the multi-fault runs is {weakest.min_gain:.3g} "
        f"({weakest.case}): where one healthy wheel is left near its peak slip the "
        f"pseudo-inverse of (4.24) is nearly singular; limit that wheel's slip or "
        f"regularise it (notebook `yaw_rsmc`).",
    ]
    return "\n".join(f"* {b}" for b in bullets)
