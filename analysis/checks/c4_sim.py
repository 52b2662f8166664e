"""Ledger checks of the chapter-4 simulations: C4.sim.* (seed §4.3, Figs. 4.2-4.13).

The statuses and values come from :mod:`analysis.yaw.sim_claims` (shared with the
sensitivity study); this module adds the figures of the report.  C4.sim.speed also
carries the ρ calibration and, when a report is written, the one-option-at-a-time
sensitivity table (:mod:`analysis.yaw.sensitivity`; it integrates the other readings,
about 15 s more).
"""
from __future__ import annotations

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.analysis.yaw import sim_claims as claims
from vehicle_workbench.analysis.yaw import sim_figures as figs
from vehicle_workbench.analysis.yaw.calibration import calibration
from vehicle_workbench.analysis.yaw.sensitivity import one_at_a_time, sensitivity
from vehicle_workbench.analysis.yaw.sim_beta import linear_comparison
from vehicle_workbench.analysis.yaw.sim_runs import RunKey, run_for
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT

ONE = "one_fault"


def _pair(ctx: CheckContext):
    return run_for(ctx.interpretation, ONE, "RSMC"), run_for(ctx.interpretation, ONE, "SMC")


def _with_figures(found: Finding, ctx: CheckContext, makers) -> Finding:
    """Attach the figures ``makers`` (name -> function returning a figure) when reporting."""
    if ctx.report_dir is None:
        return found
    for name, make in makers.items():
        path = ctx.save_figure(make(), name)
        if path:
            found.figures.append(path)
    return found


@check("C4.sim.beta_within", perturbed=True)
def beta_within(ctx: CheckContext) -> Finding:
    found = claims.beta_within(ctx.interpretation)
    which = ctx.interpretation["yaw"]["beta_coeffs"]
    R, _ = _pair(ctx)
    return _with_figures(found, ctx, {"c4_sim_beta_linear": lambda: figs.fig_beta_linear(
        R, linear_comparison(R, which).beta_linear, beta_bound(which, 30).value, which)})


@check("C4.sim.detect", perturbed=True)
def detect(ctx: CheckContext) -> Finding:
    return _with_figures(claims.detect(ctx.interpretation), ctx,
                         {"c4_sim_fig4_4ab": lambda: figs.fig_4_4_residuals(*_pair(ctx))})


@check("C4.sim.speed", perturbed=True)
def speed(ctx: CheckContext) -> Finding:
    found = claims.speed(ctx.interpretation)
    which = ctx.interpretation["yaw"]["beta_coeffs"]
    makers = {"c4_sim_fig4_2": lambda: figs.fig_4_2(*_pair(ctx), beta_bound(which, 30).value),
              "c4_sim_fig4_3": lambda: figs.fig_4_3(*_pair(ctx)),
              "c4_sim_calibration": lambda: figs.fig_calibration(
                  calibration(RunKey.of(ctx.interpretation, ONE, "RSMC")))}
    if ctx.report_dir is None:
        return found
    # the study is the report's, in the nominal member only: it goes into its figure's
    # caption, never into the detail, whose text every member of the perturbation family
    # must share (else the combined detail would carry the nominal run's digits alone)
    rows = sensitivity(one_at_a_time(ctx.interpretation))
    makers["c4_sim_sensitivity"] = lambda: figs.fig_sensitivity(rows, list(claims.CLAIM_FUNCTIONS))
    found = _with_figures(found, ctx, makers)
    caption = ("Option sensitivity (statuses of the C4.sim.* claims, one option switched at "
               "a time): " + "; ".join(
                   f"{r.label}: " + ", ".join(f"{k.removeprefix('C4.sim.')} {v}"
                                             for k, v in r.statuses.items())
                   for r in rows) + ".")
    found.figures[:] = [(f, caption) if f.endswith("c4_sim_sensitivity.png") else f
                        for f in found.figures]
    return found


@check("C4.sim.sigma", perturbed=True)
def sigma(ctx: CheckContext) -> Finding:
    return _with_figures(claims.sigma(ctx.interpretation), ctx,
                         {"c4_sim_fig4_5": lambda: figs.fig_4_5(*_pair(ctx))})


@check("C4.sim.residual", perturbed=True)
def residual(ctx: CheckContext) -> Finding:
    return claims.residual(ctx.interpretation)


@check("C4.sim.controls_after_5", perturbed=True)
def controls_after_5(ctx: CheckContext) -> Finding:
    return _with_figures(claims.controls_after_5(ctx.interpretation), ctx,
                         {"c4_sim_fig4_4cd": lambda: figs.fig_4_4_torques(*_pair(ctx))})


@check("C4.sim.multi_fault", perturbed=True)
def multi_fault(ctx: CheckContext) -> Finding:
    interp = ctx.interpretation
    found = claims.multi_fault(interp)
    return _with_figures(found, ctx, {"c4_sim_multi_fault": lambda: figs.fig_multi_fault(
        {case: (run_for(interp, case, "RSMC"), run_for(interp, case, "SMC"))
         for case in MULTI_FAULT})})
