"""Chapter-4 model: cost of deriving φ, G, and generated φ, G against sympy evaluation.

Targets of issue 4: symbolic φ, G ≤ 15 s cold and ≤ 1 s warm; the generated φ, G at
least 100× faster per state than ``subs().evalf()``.
"""
from __future__ import annotations

import time

import numpy as np

from vehicle_workbench.analysis.bench import benchmark, timed

STATES = [[30.0, 0.0, 0.5, 102.0, 102.0, 102.0, 102.0],
          [20.0, 0.05, -0.3, 60.0, 70.0, 65.0, 66.0],
          [35.0, -0.1, 0.8, 120.0, 110.0, 118.0, 119.0]]


def _clear_caches():
    from sympy.core.cache import clear_cache

    from vehicle_workbench.proofs.yaw.magic_formula import numeric_tyre_curves, tyre_curves
    from vehicle_workbench.proofs.yaw.model import force_functions, yaw_model
    from vehicle_workbench.proofs.yaw.reldeg import relative_degree

    for fn in (relative_degree, yaw_model, numeric_tyre_curves, tyre_curves, force_functions):
        fn.cache_clear()
    clear_cache()


def _brute_force():
    """Baseline: differentiate the concrete γ̇ (Magic Formula substituted) directly."""
    import sympy as sp

    from vehicle_workbench.proofs.yaw.model import yaw_model

    m = yaw_model()
    gamma_dot, rhs = m.concrete(m.rhs[2]), m.concrete(m.rhs)
    gdd = (sum(sp.diff(gamma_dot, xk) * rhs[k] for k, xk in enumerate(m.x))
           + sp.diff(gamma_dot, m.delta) * m.delta_dot)
    return gdd.subs({T: 0 for T in m.u}), [sp.diff(gdd, T) for T in m.u]


@benchmark("yaw.symbolic_phi_G")
def symbolic_phi_g():
    from vehicle_workbench.proofs.yaw.reldeg import relative_degree

    _clear_caches()
    start = time.perf_counter()
    relative_degree("percent_degree", "physical")
    cold = time.perf_counter() - start
    warm, _ = timed(lambda: relative_degree("percent_degree", "physical"), repeat=5)
    _clear_caches()
    start = time.perf_counter()
    _brute_force()
    baseline = time.perf_counter() - start
    return {"seconds": cold, "warm_seconds": warm, "baseline_seconds": baseline,
            "ratio": baseline / cold, "target_cold_seconds": 15.0, "target_warm_seconds": 1.0,
            "baseline": "brute-force differentiation of the concrete gamma_dot (no proofs, "
                        "no structure); measured includes the relative-degree proofs"}


@benchmark("yaw.generated_vs_evalf")
def generated_vs_evalf():
    from vehicle_workbench.proofs.yaw.reldeg import relative_degree
    from vehicle_workbench.sim.yaw.functions import yaw_functions

    rd = relative_degree()
    m = rd.model
    phi, G = m.concrete(rd.phi), m.concrete(list(rd.G))
    fns = yaw_functions()
    calls = 2000

    def generated():
        for k in range(calls):
            x = STATES[k % len(STATES)]
            fns.phi(x, 0.02, 0.01)
            fns.G(x, 0.02)
    measured, _ = timed(generated)

    def evalf():
        worst = 0.0
        for x in STATES:
            point = dict(zip(m.x, x)) | {m.delta: 0.02, m.delta_dot: 0.01}
            ref = np.array([float(phi.subs(point).evalf())]
                           + [float(g.subs(point).evalf()) for g in G])
            got = np.array([fns.phi(x, 0.02, 0.01), *fns.G(x, 0.02)])
            worst = max(worst, float(np.abs(ref - got).max() / max(1.0, np.abs(ref).max())))
        return worst
    baseline, worst = timed(evalf, repeat=1)
    per_state, per_state_base = measured / calls, baseline / len(STATES)
    return {"seconds": per_state, "baseline_seconds": per_state_base,
            "ratio": per_state_base / per_state, "target_ratio": 100.0,
            "max_relative_difference": worst,
            "baseline": "sympy subs().evalf() of phi and G at the same states"}
