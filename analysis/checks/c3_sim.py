"""Ledger checks of the chapter-3 simulation (seed §3.3.3): C3.sim.*, C3.J, C3.J.order,
C3.coupled, with figures like the seed's Figs. 3.2-3.9.

The claims themselves are :mod:`analysis.braking.sim_claims`; here each is registered,
run under the interpretation's configuration, and given its figures when a report is
being written, each as a ``(path, caption)`` pair: the caption (what to see in the
figure) is computed from the same runs as the figure.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from vehicle_workbench.analysis.braking.sim_claims import SIM_CLAIMS
from vehicle_workbench.analysis.braking.sim_figures import (
    controls_caption,
    controls_figure,
    sliding_caption,
    sliding_figure,
    slips_caption,
    slips_figure,
    states_caption,
    states_figure,
)
from vehicle_workbench.analysis.braking.sim_runs import braking_run, config_for, three_runs
from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.proofs.braking.ismc_reaching import COUPLING


def _decoupled(config):
    return three_runs(config)


def _coupled(config):
    runs = dict(three_runs(config))
    c = config.ds_coupling or float(COUPLING)
    runs["SDRE+ISMC"] = braking_run("SDRE+ISMC", config.with_(ds_coupling=c))
    return runs


#: claim id -> [(figure name, figure function, caption function)]; both functions take the
#: configuration, the caption function returns what to see in the figure (the
#: ``analysis.braking.sim_figures`` caption of the same runs)
FIGURES: dict[str, list[tuple[str, Callable, Callable[..., str]]]] = {
    "C3.sim.vx_to_zero": [("c3_fig32_states", lambda c: states_figure(_decoupled(c)),
                           lambda c: states_caption(_decoupled(c)))],
    "C3.sim.sdre1_lambda_rl": [("c3_fig33_slips", lambda c: slips_figure(_decoupled(c)),
                                lambda c: slips_caption(_decoupled(c)))],
    "C3.sim.in_layer": [("c3_fig34_sliding",
                         lambda c: sliding_figure(_decoupled(c)["SDRE+ISMC"]),
                         lambda c: sliding_caption(_decoupled(c)["SDRE+ISMC"]))],
    "C3.sim.trl_actual": [("c3_fig35_controls", lambda c: controls_figure(_decoupled(c)),
                           lambda c: controls_caption(_decoupled(c)))],
    "C3.coupled": [
        ("c3_fig36_states_coupled",
         lambda c: states_figure(_coupled(c), "Fig. 3.6: first four states, coupled Ds"),
         lambda c: states_caption(_coupled(c))),
        ("c3_fig37_slips_coupled",
         lambda c: slips_figure(_coupled(c), "Fig. 3.7: slip errors, coupled Ds"),
         lambda c: slips_caption(_coupled(c))),
        ("c3_fig38_sliding_coupled",
         lambda c: sliding_figure(_coupled(c)["SDRE+ISMC"],
                                  "Fig. 3.8: sliding variables, coupled Ds"),
         lambda c: sliding_caption(_coupled(c)["SDRE+ISMC"])),
        ("c3_fig39_controls_coupled",
         lambda c: controls_figure(_coupled(c), "Fig. 3.9: controls, coupled Ds"),
         lambda c: controls_caption(_coupled(c))),
    ],
}


def _register(claim_id: str) -> None:
    evaluate = SIM_CLAIMS[claim_id]

    def run(ctx: CheckContext) -> Finding:
        config = config_for(ctx.interpretation)
        finding = evaluate(config)
        if ctx.report_dir is None or claim_id not in FIGURES:
            return finding
        import matplotlib
        matplotlib.use("Agg")
        figures = [(ctx.save_figure(make(config), name), caption(config))
                   for name, make, caption in FIGURES[claim_id]]
        return replace(finding, figures=[(p, text) for p, text in figures if p])

    run.__name__ = run.__qualname__ = "check_" + claim_id.replace(".", "_")
    run.__doc__ = evaluate.__doc__
    check(claim_id, perturbed=True)(run)


for _id in SIM_CLAIMS:
    _register(_id)
