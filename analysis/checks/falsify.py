"""Ledger checks of the falsification campaigns: C4.falsify.* and C3.falsify.slip_tracking.

Each runs :func:`analysis.falsify.campaign.run_campaign` on the RSMC loop
(:class:`analysis.yaw.falsify_loop.YawLoop`, the held 1 kHz controller) with the
requirement, space and budget of its requirements file in ``analysis/yaw/requirements``
(the files a user runs with ``workbench falsify``):

* ``C4.falsify.beta_bound`` (``beta_bound.toml``): ``always[0,10] (abs(beta) <= 0.3678)``
  over up to three faults on any wheels, onsets in [1, 8] s, κ ∈ [0, 1.2];
* ``C4.falsify.tracking`` (``tracking.toml``): after the fault,
  ``abs(gamma - gamma_ref) <= L`` over one fault on any wheel, onset in [1, 8] s,
  κ ∈ [0, 1], with L the C4.sim.multi_fault limit, 0.1 max|γd| of the seed's lane change
  (the check computes L from the fault-free run and refuses a file whose constant is
  not L to 4 digits);
* ``C3.falsify.slip_tracking`` (``analysis/braking/requirements/slip_tracking.toml``):
  SDRE+ISMC keeps every slip error within 0.05 from 0.5 s on while V_x >= 5 m/s, over
  road adhesion scaled by [0.6, 1.0] and initial speed in [20, 35] m/s.

Status: ``contradicted`` when a counterexample holds on replay (its scenario is in the
value and a test replays it); otherwise ``reproduced`` with evidence ``sampled``: the
detail gives the runs, the lowest robustness and where, and the Clopper–Pearson bound
(a search that finds nothing is evidence, never a proof).  Numbers are rounded to 4
significant digits (scenario values to 6), the digits every machine gives.
"""
from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import numpy as np

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.falsify.campaign import CampaignResult, run_campaign
from vehicle_workbench.analysis.falsify.report import fmt
from vehicle_workbench.analysis.falsify.requirements import Document, load_document
from vehicle_workbench.analysis.falsify.stl import parse_requirement
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.analysis.yaw.falsify_loop import YawLoop
from vehicle_workbench.analysis.yaw.sim_claims import TRACKING_SHARE
from vehicle_workbench.sim.yaw.closed_loop import simulate
from vehicle_workbench.sim.yaw.config import YawConfig
from vehicle_workbench.sim.yaw.scenarios import YawScenario

__all__ = ["REQUIREMENTS", "WORKERS", "requirement_file", "campaign", "tracking_limit"]

#: local worker processes of a campaign (None: one per core); a campaign is the same on
#: any number of workers (tests/analysis/yaw/test_falsify.py), so this sets only its speed
WORKERS: int | None = None

#: the requirements files of the checks, by chapter
REQUIREMENTS = {4: Path(__file__).resolve().parent.parent / "yaw" / "requirements",
                3: Path(__file__).resolve().parent.parent / "braking" / "requirements"}


def requirement_file(name: str, chapter: int = 4) -> Document:
    """The requirements file ``analysis/{yaw,braking}/requirements/NAME.toml``."""
    return load_document(REQUIREMENTS[chapter] / f"{name}.toml")


def _loop(doc: Document):
    if doc.system == "braking":
        from vehicle_workbench.analysis.braking.falsify_loop import BrakingLoop

        return BrakingLoop(t_end=doc.horizon or 6.0, case=doc.scheme or "SDRE+ISMC")
    return YawLoop(scheme=doc.scheme or "RSMC", t_end=doc.horizon or 10.0)


@cache
def tracking_limit() -> float:
    """L = TRACKING_SHARE max|γd| of the fault-free seed lane change (held controller)."""
    run = simulate(YawScenario("fault_free"), YawConfig(controller="held"))
    return TRACKING_SHARE * float(np.abs(run.gamma_d).max())


@cache
def campaign(name: str, chapter: int = 4) -> CampaignResult:
    """The campaign of a requirements file, as its ``[search]`` says (cached)."""
    doc = requirement_file(name, chapter)
    loop = _loop(doc)
    req = parse_requirement(doc.requirement_name, doc.formula, signals=loop.signals,
                            period=loop.period, horizon=loop.horizon)
    return run_campaign(loop, req, loop.space(doc.space), budget=doc.search.get("budget", 200),
                        seed=doc.search.get("seed", 0), workers=WORKERS,
                        random_batch=doc.search.get("batch", 100))


def _rounded(d: dict | None) -> dict | None:
    if d is None:
        return None
    return {k: float(f"{v:.6g}") if isinstance(v, float) else v for k, v in d.items()}


def _shown(result: CampaignResult, runs: str) -> tuple[str, str]:
    """(method, detail) shared by the checks; ``runs`` says how runs are made."""
    d = result.as_dict()
    parts = [f"{s['search']}: {s['runs']} runs, lowest robustness "
             f"{fmt(s['lowest_robustness'])}"
             + (f", falsified after {s['runs_to_falsify']} runs" if s["counterexample"] else "")
             for s in d["searches"].values()]
    method = (f"falsification campaign (sampled): CMA-ES per fault cell and uniform random, "
              f"{len(result.space.cells)} cells, budget {result.budget} runs per search, seed "
              f"{result.seed}; {runs}")
    detail = f"Requirement `{result.formula}`. " + "; ".join(parts) + "."
    return method, detail


def _continuous(loop: YawLoop, point, name: str, formula: str) -> float:
    """The robustness of a point under the continuous law (the ledger's C4.sim runs)."""
    cfg = YawConfig(scheme=loop.scheme, t_end=loop.t_end)
    run = simulate(loop.scenario(point), cfg)
    grid = np.linspace(0.0, cfg.t_end, int(round(cfg.t_end / cfg.dt_record)) + 1)
    rows = np.array([np.flatnonzero(np.abs(run.t - g) <= 1e-9)[-1]
                     if np.any(np.abs(run.t - g) <= 1e-9) else len(run.t) - 1 for g in grid])
    onset = min((f.time for f in run.scenario.faults), default=math.inf)
    sig = {"beta": run.beta[rows], "gamma": run.gamma[rows], "gamma_ref": run.gamma_d[rows],
           "faulted": (grid >= onset).astype(float)}
    req = parse_requirement(name, formula, signals=tuple(sig), period=cfg.dt_record,
                            horizon=cfg.t_end)
    return req.cross_check(sig)


_YAW_RUNS = ("batched held RSMC loop, STL robustness (discrete time, 5 ms) cross-checked by "
             "rtamt; counterexamples replayed with Dormand-Prince at rtol 1e-10")


def _finding(result: CampaignResult, value: dict, what: str, runs: str = _YAW_RUNS) -> Finding:
    method, detail = _shown(result, runs)
    d = result.as_dict()
    ce = result.counterexample
    if ce is not None:
        detail += (f" Counterexample {_point_text(ce['scenario'])}: robustness "
                   f"{fmt(ce['batch_robustness'])}, replayed {fmt(ce['replayed_robustness'])} "
                   f"(rtamt {fmt(ce['rtamt_robustness'])})")
        if result.system == "yaw":
            loop = YawLoop(t_end=10.0)
            cont = _continuous(loop, result.counterexample_point, result.requirement,
                               result.formula)
            detail += f", under the continuous law {fmt(cont)}"
        detail += "."
        reason = (f"A scenario of the envelope breaks {what}: replayed at rtol 1e-10 its "
                  f"robustness is {fmt(ce['replayed_robustness'])} (< -{ce['margin']:g}), "
                  f"found after {d['searches'][_first(result)]['runs_to_falsify']} runs of "
                  f"{_first(result)}.")
        return Finding(value, "contradicted", method, detail, evidence="simulated",
                       reason=reason)
    detail += (f" No counterexample: lowest robustness {fmt(d['lowest_robustness'])} at "
               f"{_point_text(d['lowest_at'])}; {d['random_violations']} violations in "
               f"{d['random_runs']} uniform runs, P(violation) <= "
               f"{fmt(d['violation_probability_bound'])} at 95 % (Clopper-Pearson).")
    reason = (f"No run of {d['runs']} breaks {what} (lowest robustness "
              f"{fmt(d['lowest_robustness'])}); sampled evidence, not a proof: the probability "
              f"of a violation under the uniform distribution of the space is at most "
              f"{fmt(d['violation_probability_bound'])} at 95 %.")
    return Finding(value, "reproduced", method, detail, evidence="sampled", reason=reason)


def _first(result: CampaignResult) -> str:
    return next(k for k, s in result.searches.items() if s.counterexample is not None)


def _point_text(d: dict | None) -> str:
    if d is None:
        return "n/a"
    return "(" + ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                           for k, v in d.items() if k != "cell") + ")"


def _r4(x):
    return None if x is None else float(f"{x:.4g}")


@check("C4.falsify.beta_bound")
def beta_bound(ctx: CheckContext) -> Finding:
    result = campaign("beta_bound")
    d = result.as_dict()
    lowest = d["lowest_robustness"]
    ce = result.counterexample
    value = {"worst_abs_beta": _r4(0.3678 - lowest) if lowest is not None else None,
             "scenario": _rounded(ce["scenario"]) if ce else None, "runs": d["runs"],
             "search": "cma-es",
             "violation_probability_bound": _r4(d["violation_probability_bound"])}
    return _finding(result, value, "the seed's bound max|beta| <= 0.3678")


@check("C4.falsify.tracking")
def tracking(ctx: CheckContext) -> Finding:
    doc = requirement_file("tracking")
    limit = tracking_limit()
    if f"<= {limit:.4g})" not in doc.formula.replace(" )", ")"):
        raise ValueError(f"tracking.toml's limit is not C4.sim.multi_fault's "
                         f"0.1 max|gamma_d| = {limit:.4g}: {doc.formula}")
    result = campaign("tracking")
    d = result.as_dict()
    ce = result.counterexample
    value = {"worst_robustness": _r4(d["lowest_robustness"]),
             "scenario": _rounded(ce["scenario"]) if ce else None, "runs": d["runs"],
             "violation_probability_bound": _r4(d["violation_probability_bound"])}
    return _finding(result, value, f"the tracking limit |gamma - gamma_d| <= {limit:.4g} "
                                   f"after the fault")


_BRAKING_RUNS = ("single-run SDRE+ISMC loop (1 kHz held, Dormand-Prince rtol 1e-8), STL "
                 "robustness (discrete time, 1 ms) cross-checked by rtamt; counterexamples "
                 "replayed with scipy Radau at rtol 1e-10 on every hold")


@check("C3.falsify.slip_tracking")
def slip_tracking(ctx: CheckContext) -> Finding:
    result = campaign("slip_tracking", 3)
    d = result.as_dict()
    ce = result.counterexample
    value = {"worst_robustness": _r4(d["lowest_robustness"]),
             "scenario": _rounded(ce["scenario"]) if ce else None, "runs": d["runs"],
             "violation_probability_bound": _r4(d["violation_probability_bound"])}
    return _finding(result, value, "slip tracking within 0.05 while V_x >= 5 m/s",
                    _BRAKING_RUNS)
