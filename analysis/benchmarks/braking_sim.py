"""Chapter 3 simulation: the per-step SDRE solve (warm-started Newton–Kleinman vs
``scipy.linalg.solve_continuous_are`` on the same matrices) and the three-case
reproduction of §3.3.3 (targets: >= 3x per step, <= 6 s for the three runs)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np
import scipy.linalg

from vehicle_workbench.analysis.bench import benchmark, pick
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig, sdc_pair, simulate, weights
from vehicle_workbench.sim.braking.loop_functions import loop_functions
from vehicle_workbench.sim.braking.scenarios import CASES
from vehicle_workbench.sim.solvers import NewtonKleinmanCare, care_residual

TICKS = 1500
BASELINE_S = 0.3


def _pairs(config: BrakingConfig, n: int = TICKS) -> list[tuple[np.ndarray, np.ndarray]]:
    """The (A, B) the SDRE met at the first n ticks of the SDRE+ISMC run."""
    n = pick(n, 100)
    run = simulate("SDRE+ISMC", config.with_(t_end=n * config.hold))
    lf = loop_functions(config.friction_velocity, config.sdc_force)
    return [sdc_pair(lf, x, t, config.bias)[:2] for t, x in zip(run.t, run.x)]


def per_step_measure() -> dict:
    """Time NK, scipy and slycot on the same pairs (in this process); see below."""
    import control

    config = BrakingConfig()
    pairs = _pairs(config)
    Q, R = weights()
    solver = NewtonKleinmanCare(Q, R)
    start = time.perf_counter()
    nk = [solver.solve(A, B) for A, B in pairs]
    t_nk = (time.perf_counter() - start) / len(pairs)
    start = time.perf_counter()
    ref = [scipy.linalg.solve_continuous_are(A, B, Q, R) for A, B in pairs]
    t_scipy = (time.perf_counter() - start) / len(pairs)
    start = time.perf_counter()
    for A, B in pairs:
        control.care(A, B, Q, R)
    t_slycot = (time.perf_counter() - start) / len(pairs)
    diff = max(float(np.abs(p - r).max() / np.abs(r).max()) for p, r in zip(nk, ref))
    res = max(care_residual(A, B, Q, R, p) for (A, B), p in zip(pairs, nk))
    return {"seconds": t_nk, "baseline_seconds": t_scipy, "ratio": t_scipy / t_nk,
            "slycot_seconds": t_slycot, "ratio_vs_slycot": t_slycot / t_nk,
            "steps": len(pairs), "nk_iterations_per_step": solver.stats.iterations / len(pairs),
            "fallbacks": solver.stats.fallbacks, "max_rel_diff_P_vs_scipy": diff,
            "max_nk_residual": res}


@benchmark("braking.sdre_per_step")
def sdre_per_step():
    """The same sequence of 1500 SDC pairs (1.5 s of the seed's SDRE+ISMC run at 1 kHz):
    warm-started NK (verified every step) vs scipy's CARE and python-control's (slycot)
    per pair; ratio = scipy / NK per step; also the largest relative difference of P.

    Measured twice: in this process, and in a fresh interpreter with single-threaded
    BLAS (``OPENBLAS_NUM_THREADS=1``): on a busy machine multi-threaded OpenBLAS makes
    the 7x7 full solves many times slower, which would flatter NK."""
    out = per_step_measure()
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
           **pick({}, {"WORKBENCH_BENCH_QUICK": "1"})}
    code = ("import json, os; from vehicle_workbench.analysis import bench; "
            "bench._QUICK[0] = bool(os.environ.get('WORKBENCH_BENCH_QUICK')); "
            "from vehicle_workbench.analysis.benchmarks.braking_sim import per_step_measure; "
            "print(json.dumps(per_step_measure()))")
    single = json.loads(subprocess.run([sys.executable, "-c", code], check=True, env=env,
                                       capture_output=True, text=True).stdout)
    out.update({f"{k}_1thread": single[k] for k in ("seconds", "baseline_seconds", "ratio",
                                                    "slycot_seconds", "ratio_vs_slycot")})
    out["target_ratio"] = 3.0
    return out


@benchmark("braking.three_case_reproduction")
def three_cases():
    """SDRE0, SDRE1, SDRE+ISMC of §3.3.3 under the default interpretation, fresh (no run
    cache; the generated functions already built).  Baseline: a full verified CARE solve
    at every tick instead of the warm start, timed on the first BASELINE_S seconds of the
    three cases; ratio = per-tick time of the baseline / of the warm-started runs."""
    config = BrakingConfig()
    config = pick(config, config.with_(t_end=0.5))
    loop_functions(config.friction_velocity, config.sdc_force)
    simulate("SDRE0", config.with_(t_end=0.002))            # warm the caches
    start = time.perf_counter()
    runs = {c: simulate(c, config) for c in CASES}
    seconds = time.perf_counter() - start
    start = time.perf_counter()
    full = {c: simulate(c, config.with_(riccati="full", t_end=pick(BASELINE_S, 0.05)))
            for c in CASES}
    baseline = time.perf_counter() - start
    ticks = sum(len(r.t) for r in runs.values())
    per_tick = baseline / sum(len(r.t) for r in full.values())
    same = max(abs(runs[c].x[len(full[c].t) - 1] - full[c].x[-1]).max() for c in CASES)
    return {"seconds": seconds, "baseline_seconds": per_tick * ticks,
            "ratio": per_tick * ticks / seconds, "baseline_measured_seconds": baseline,
            "baseline_ticks": sum(len(r.t) for r in full.values()),
            "target_seconds": 6.0, "ticks": ticks,
            "fallbacks": sum(r.care.fallbacks for r in runs.values()),
            "max_state_diff_nk_vs_full": same,
            **{f"seconds_{c}": r.seconds for c, r in runs.items()}}
