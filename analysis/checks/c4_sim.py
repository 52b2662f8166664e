"""Ledger checks of the chapter-4 simulations: C4.sim.* (seed §4.3, Figs. 4.2-4.13).

The statuses and values come from :mod:`analysis.yaw.sim_claims` (shared with the
sensitivity study); this module adds the figures of the report, each with its caption
from the caption function beside its figure function in :mod:`analysis.yaw.sim_figures`
(the notebook ``yaw_sim`` shows the same figures with the same captions).  C4.sim.speed
also carries the ρ calibration (the figure on the finer grid of
:func:`analysis.yaw.calibration.figure_calibration`, about 2 s more) and, when a report is
written, the one-option-at-a-time sensitivity table (:mod:`analysis.yaw.sensitivity`; it
integrates the other readings, about 15 s more).
"""
from __future__ import annotations

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.analysis.yaw import sim_claims as claims
from vehicle_workbench.analysis.yaw import sim_figures as figs
from vehicle_workbench.analysis.yaw.calibration import figure_calibration
from vehicle_workbench.analysis.yaw.sensitivity import one_at_a_time, sensitivity
from vehicle_workbench.analysis.yaw.sim_beta import linear_comparison
from vehicle_workbench.analysis.yaw.sim_runs import RunKey, run_for
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT

ONE = "one_fault"


def _pair(ctx: CheckContext):
    return run_for(ctx.interpretation, ONE, "RSMC"), run_for(ctx.interpretation, ONE, "SMC")


def _with_figures(found: Finding, ctx: CheckContext, makers) -> Finding:
    """Attach the figures ``makers`` when reporting, each with its caption.

    ``makers`` maps a figure's file name to a function returning ``(figure function,
    caption function, inputs)``: both functions of :mod:`analysis.yaw.sim_figures` are
    called on the same inputs, so the caption's numbers are the drawn data's.  Nothing
    is computed without a report.
    """
    if ctx.report_dir is None:
        return found
    for name, make in makers.items():
        draw, caption, inputs = make()
        path = ctx.save_figure(draw(*inputs), name)
        if path:
            found.figures.append((path, caption(*inputs)))
    return found


def _bound(ctx: CheckContext) -> float:
    """The certified bound of (4.26) at V = 30 under the interpretation's coefficients."""
    return beta_bound(ctx.interpretation["yaw"]["beta_coeffs"], 30).value


@check("C4.sim.beta_within", perturbed=True)
def beta_within(ctx: CheckContext) -> Finding:
    found = claims.beta_within(ctx.interpretation)
    which = ctx.interpretation["yaw"]["beta_coeffs"]
    R, _ = _pair(ctx)
    return _with_figures(found, ctx, {"c4_sim_beta_linear": lambda: (
        figs.fig_beta_linear, figs.caption_beta_linear,
        (R, linear_comparison(R, which).beta_linear, _bound(ctx), which))})


@check("C4.sim.detect", perturbed=True)
def detect(ctx: CheckContext) -> Finding:
    return _with_figures(claims.detect(ctx.interpretation), ctx, {"c4_sim_fig4_4ab": lambda: (
        figs.fig_4_4_residuals, figs.caption_4_4_residuals, _pair(ctx))})


@check("C4.sim.speed", perturbed=True)
def speed(ctx: CheckContext) -> Finding:
    found = claims.speed(ctx.interpretation)
    if ctx.report_dir is None:
        return found
    # the calibration figure's finer study and the sensitivity study are the report's, in
    # the nominal member only: they go into their figures and captions, never into the
    # detail, whose text every member of the perturbation family must share (else the
    # combined detail would carry the nominal run's digits alone)
    makers = {"c4_sim_fig4_2": lambda: (figs.fig_4_2, figs.caption_4_2,
                                        (*_pair(ctx), _bound(ctx))),
              "c4_sim_fig4_3": lambda: (figs.fig_4_3, figs.caption_4_3, _pair(ctx)),
              "c4_sim_calibration": lambda: (figs.fig_calibration, figs.caption_calibration, (
                  figure_calibration(RunKey.of(ctx.interpretation, ONE, "RSMC")),)),
              "c4_sim_sensitivity": lambda: (figs.fig_sensitivity, figs.caption_sensitivity, (
                  sensitivity(one_at_a_time(ctx.interpretation)),
                  list(claims.CLAIM_FUNCTIONS)))}
    return _with_figures(found, ctx, makers)


@check("C4.sim.sigma", perturbed=True)
def sigma(ctx: CheckContext) -> Finding:
    return _with_figures(claims.sigma(ctx.interpretation), ctx, {"c4_sim_fig4_5": lambda: (
        figs.fig_4_5, figs.caption_4_5, _pair(ctx))})


@check("C4.sim.residual", perturbed=True)
def residual(ctx: CheckContext) -> Finding:
    return claims.residual(ctx.interpretation)


@check("C4.sim.controls_after_5", perturbed=True)
def controls_after_5(ctx: CheckContext) -> Finding:
    return _with_figures(claims.controls_after_5(ctx.interpretation), ctx,
                         {"c4_sim_fig4_4cd": lambda: (figs.fig_4_4_torques,
                                                      figs.caption_4_4_torques, _pair(ctx))})


@check("C4.sim.multi_fault", perturbed=True)
def multi_fault(ctx: CheckContext) -> Finding:
    interp = ctx.interpretation
    found = claims.multi_fault(interp)
    return _with_figures(found, ctx, {"c4_sim_multi_fault": lambda: (
        figs.fig_multi_fault, figs.caption_multi_fault,
        ({case: (run_for(interp, case, "RSMC"), run_for(interp, case, "SMC"))
          for case in MULTI_FAULT}, _bound(ctx)))})
