"""``workbench falsify``: simulation throughput, and CMA-ES against uniform random.

``falsify.throughput``: 1000 chapter-4 runs of 10 s (quick: 20 runs of 1 s) through the
campaign's evaluator (the batched held loop on every core, the requirement's robustness
included); target under 60 s on the 2-core machine.  Baseline, in the same run: the
single-run simulator (the continuous loop, LSODA, the ledger's C4.sim runs) on 5 of the
runs, scaled to the same count and divided among the same cores.

``falsify.cma_vs_random``: runs to the first falsification, CMA-ES (one per wheel cell)
against uniform random, over 20 seeds (quick: 2) on two requirements of the single-fault
space (wheel 1-4, onset in [1, 2.5] s, kappa in [0, 1.2], 3 s runs) whose falsifiers are
rare: ``always[0,3] (abs(beta) <= 0.3136)`` and the tracking error after the fault
``<= 0.0712``, thresholds at about the 99.7th percentile of 2400 uniform runs (a share
of about 0.3 % violates; the benchmark reports each one's measured share among its
random runs).  Budget 1000 runs per seed and search.  As in ARCH-COMP's tables: the
falsification rate (seeds that falsify within the budget) and the mean runs to the first
falsification over the seeds that do.  The 20 campaigns of a search run in lockstep
(every seed's batch in one batched simulation), so the benchmark costs about one
campaign; first falsification here is the first run of negative batched robustness (no
replay: the benchmark measures the search).
Target: at least 3x fewer runs than random at an equal or higher rate.
"""
from __future__ import annotations

import os
import time

import numpy as np

from vehicle_workbench.analysis.bench import benchmark, pick

BUDGET = 1000
REQUIREMENTS = {
    "beta_rare": "always[0,3] (abs(beta) <= 0.3136)",
    "tracking_rare": "always[0,3] ((faulted >= 0.5) implies (abs(e) <= 0.0712))",
}


def _evaluate(loop, req, points, executor):
    from vehicle_workbench.analysis.falsify.campaign import evaluate, worker_chunks

    jobs = [(loop, req.name, req.formula, c) for c in worker_chunks(points, executor.workers)]
    return [r for part in executor.map(evaluate, jobs) for r in part[0]]


@benchmark("falsify.throughput")
def throughput():
    from vehicle_workbench.analysis.falsify.stl import parse_requirement
    from vehicle_workbench.analysis.yaw.falsify_loop import YawLoop
    from vehicle_workbench.proofs.infra.parallel import local
    from vehicle_workbench.sim.yaw.closed_loop import simulate
    from vehicle_workbench.sim.yaw.config import YawConfig

    runs, t_end = pick(1000, 20), pick(10.0, 1.0)
    loop = YawLoop(t_end=t_end)
    space = loop.space({"faults": [1, 3], "onset": [0.2, t_end * 0.8], "factor": [0.0, 1.2]})
    req = parse_requirement("b", f"always[0,{t_end:g}] (abs(beta) <= 0.3678)",
                            signals=loop.signals, period=loop.period, horizon=loop.horizon)
    points = space.uniform(np.random.default_rng(0), runs)
    executor = local(None)
    try:
        _evaluate(loop, req, points[:2], executor)   # generated functions in every worker
        start = time.perf_counter()
        rob = _evaluate(loop, req, points, executor)
        seconds = time.perf_counter() - start
    finally:
        executor.close()
    cores = os.cpu_count() or 1
    sample = points[:5]
    start = time.perf_counter()
    for p in sample:
        simulate(loop.scenario(p), YawConfig(t_end=t_end))
    single = (time.perf_counter() - start) / len(sample)
    baseline = single * runs / cores
    return {"seconds": seconds, "runs": runs, "run_seconds": t_end, "cores": cores,
            "runs_per_second": runs / seconds, "baseline_seconds": baseline,
            "ratio": baseline / seconds, "target_seconds": 60.0 if runs == 1000 else None,
            "violations": int(sum(r < 0 for r in rob)),
            "baseline": "single-run continuous simulator (LSODA) on 5 runs, scaled to the "
                        "same count over the same cores"}


def _lockstep(loop, req, space, searches, executor, budget):
    """Run every search (one per seed) in lockstep; runs to the first negative each."""
    first = [None] * len(searches)
    runs = [0] * len(searches)
    rob_all = []
    while any(f is None and n < budget for f, n in zip(first, runs)):
        asked = []
        for k, s in enumerate(searches):
            if first[k] is None and runs[k] < budget:
                batch = s.ask()[: budget - runs[k]]
                asked.append((k, batch))
        points = [p for _, batch in asked for p in batch]
        rob = _evaluate(loop, req, points, executor)
        i = 0
        for k, batch in asked:
            r = rob[i:i + len(batch)]
            i += len(batch)
            searches[k]._pending = batch
            searches[k].tell(r)
            neg = [j for j, v in enumerate(r) if v < 0]
            if neg:
                first[k] = runs[k] + neg[0] + 1
            runs[k] += len(batch)
            rob_all += list(r)
    return first, rob_all


@benchmark("falsify.cma_vs_random")
def cma_vs_random():
    from vehicle_workbench.analysis.falsify.search import CmaSearch, RandomSearch
    from vehicle_workbench.analysis.falsify.stl import parse_requirement
    from vehicle_workbench.analysis.yaw.falsify_loop import YawLoop
    from vehicle_workbench.proofs.infra.parallel import local

    seeds = pick(20, 2)
    budget = pick(BUDGET, 48)
    loop = YawLoop(t_end=pick(3.0, 1.0))
    space = loop.space({"faults": [1, 1], "onset": [pick(1.0, 0.2), pick(2.5, 0.8)],
                        "factor": [0.0, 1.2]})
    out, start = {}, time.perf_counter()
    executor = local(None)
    try:
        for name, formula in REQUIREMENTS.items():
            if pick(False, True):   # the quick run: a horizon of 1 s
                formula = formula.replace("[0,3]", "[0,1]")
            req = parse_requirement(name, formula, signals=loop.signals, period=loop.period,
                                    horizon=loop.horizon)
            row = {"formula": formula, "seeds": seeds, "budget": budget}
            for search in ("cma-es", "random"):
                objs = [CmaSearch(space, s) if search == "cma-es"
                        else RandomSearch(space, s + 1, batch=50) for s in range(seeds)]
                first, rob = _lockstep(loop, req, space, objs, executor, budget)
                hit = [f for f in first if f is not None]
                row[search] = {"falsification_rate": len(hit) / seeds,
                               "mean_runs": float(np.mean(hit)) if hit else None,
                               "runs_to_first": first}
                if search == "random":
                    row["violating_share_of_random_runs"] = float(np.mean(np.array(rob) < 0))
            c, r = row["cma-es"], row["random"]
            row["runs_ratio_random_over_cma"] = (r["mean_runs"] / c["mean_runs"]
                                                 if c["mean_runs"] and r["mean_runs"] else None)
            out[name] = row
    finally:
        executor.close()
    seconds = time.perf_counter() - start
    ratios = [row["runs_ratio_random_over_cma"] for row in out.values()]
    return {"seconds": seconds, "requirements": out,
            "ratio": min(ratios) if all(x is not None for x in ratios) else None,
            "target_ratio": 3.0,
            "baseline": "uniform random sampling of the same space, same seeds and budget"}
