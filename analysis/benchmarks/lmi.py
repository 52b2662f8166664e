"""LMI certificates: a common Lyapunov solve over 200 random Hurwitz 7x7 matrices."""
from __future__ import annotations

import numpy as np

from vehicle_workbench.analysis.bench import benchmark, pick, timed


def _family(count: int = 200, n: int = 7, seed: int = 0) -> list[np.ndarray]:
    # a nominal Hurwitz matrix and small perturbations of it: a family that does
    # share a quadratic Lyapunov function, like frozen SDRE loops near one state
    rng = np.random.default_rng(seed)
    base = -np.eye(n) * 2 + rng.normal(scale=0.5, size=(n, n))
    base -= np.eye(n) * max(0.0, np.linalg.eigvals(base).real.max() + 1.0)
    return [base + rng.normal(scale=0.05, size=(n, n)) for _ in range(count)]


@benchmark("lmi.common_lyapunov_200x7")
def common_lyapunov_200():
    from vehicle_workbench.analysis import lmi

    mats = _family(pick(200, 10))
    iters = pick(20, 4)
    measured, res = timed(lambda: lmi.common_lyapunov(mats, iters=iters), repeat=1)
    with lmi.solvers(("SCS",)):
        baseline, base_res = timed(lambda: lmi.common_lyapunov(mats, iters=iters), repeat=1)
    return {"seconds": measured, "baseline_seconds": baseline, "ratio": baseline / measured,
            "baseline": "the same bisection with SCS instead of Clarabel",
            "status": res.status, "alpha": res.alpha, "alpha_scs": base_res.alpha,
            "condition_P": res.condition}


@benchmark("lmi.margin_map")
def margin_map_default():
    """The notebook's (lambda, V_x) margin map against pointwise LMI bisection.

    Baseline: :func:`analysis.lmi._certificates.stabilizability_margin` (LMI bisection, 12
    steps in a Riccati bracket) at every 8th slip of one speed column, extrapolated per
    point to the whole grid (running it on all 4235 points would take minutes).
    """
    from vehicle_workbench.analysis import lmi
    from vehicle_workbench.analysis.braking.margin_map import (
        DEFAULT_SLIPS,
        DEFAULT_SPEEDS,
        margin_map,
        scaled_pair,
    )
    from vehicle_workbench.sim.braking.functions import braking_functions

    grid = pick({}, {"speeds": DEFAULT_SPEEDS[::7], "slips": DEFAULT_SLIPS[::20]})
    measured, m = timed(lambda: margin_map(**grid), repeat=1)
    fn = braking_functions("lambda_v", "chord")
    pairs = [scaled_pair(fn, 20.0, lam) for lam in DEFAULT_SLIPS[::pick(8, 40)]]
    per_point, _ = timed(lambda: [lmi.stabilizability_margin(A, B) for A, B in pairs],
                         repeat=1)
    baseline = per_point / len(pairs) * m.alpha.size
    return {"seconds": measured, "baseline_seconds": baseline, "ratio": baseline / measured,
            "baseline": "LMI bisection per point, measured on 16 points, times the grid",
            "points": int(m.alpha.size), "lmi_certified_fraction": m.certified_fraction(),
            "target_seconds": 60.0}
