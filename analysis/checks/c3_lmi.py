"""C3.lmi.common_lyapunov: do the frozen SDRE loops of the braking model share a
quadratic Lyapunov function over the envelope?  (LMI with cvxpy; sampled envelope.)"""
from __future__ import annotations

from functools import cache

import numpy as np

from vehicle_workbench.analysis.braking.margin_map import scaled_pair
from vehicle_workbench.analysis.ledger._registry import CheckContext, Finding, check
from vehicle_workbench.analysis.lmi._certificates import (
    common_lyapunov,
    convex_combination_witness,
    stabilizability_margin,
)
from vehicle_workbench.proofs.braking.friction import v_critical
from vehicle_workbench.proofs.braking.parameters import (
    ENVELOPE,
    braking_parameters,
    braking_symbols,
    seed_weights,
)
from vehicle_workbench.proofs.controllability._hurwitz import is_hurwitz
from vehicle_workbench.sim.braking.functions import braking_functions

#: Sobol sample of (Vx, delta, lambda_f, lambda_rr, lambda_rl), 2**7 - 1 points
SAMPLE_LOG2 = 7


def envelope_sample(log2: int = SAMPLE_LOG2) -> np.ndarray:
    """Deterministic (unscrambled Sobol) states e1 over the envelope, Vy = gamma = 0."""
    from scipy.stats import qmc

    lam_star = float(braking_parameters()[braking_symbols()["lambda_star"]])
    (v_lo, v_hi), (d_lo, d_hi), (l_lo, l_hi) = (ENVELOPE[k] for k in ("V_x", "delta", "lambda"))
    unit = qmc.Sobol(5, scramble=False).random_base2(log2)[1:]  # drop the corner point
    lo = np.array([v_lo, d_lo, l_lo, l_lo, l_lo])
    hi = np.array([v_hi, d_hi, l_hi, l_hi, l_hi])
    pts = lo + unit * (hi - lo)
    zeros = np.zeros(len(pts))
    return np.column_stack([pts[:, 0], zeros, zeros, pts[:, 1], pts[:, 2:] - lam_star])


def _closed_loops(fn, states: np.ndarray, bias: str) -> tuple[list[np.ndarray], list[str]]:
    """A - B R^-1 B' P at each state (python-control ``care``); failures are findings."""
    import control

    Q, R = (np.array(M, dtype=float) for M in seed_weights())
    if bias == "augment":
        Q = np.diag(np.append(np.diag(Q), 0.0))
    loops, failures = [], []
    for x in states:
        state = np.append(x, 1.0) if bias == "augment" else x
        A, B = fn.pair(state, bias)
        try:
            P, _, K = control.care(A, B, Q, R)
        except Exception as exc:  # a failed solve is a finding at that state, not a crash
            failures.append(f"Vx={x[0]:.3g}, delta={x[3]:.3g}: {type(exc).__name__}")
            continue
        acl = A - B @ np.asarray(K)
        if np.linalg.eigvals(acl).real.max() >= 0:
            failures.append(f"Vx={x[0]:.3g}, delta={x[3]:.3g}: closed loop not Hurwitz")
            continue
        loops.append(acl)
    return loops, failures


@cache
def frozen_loops(friction_velocity: str, sdc_force: str, bias: str
                 ) -> tuple[list[np.ndarray], list[str]]:
    """Closed-loop matrices A - B R^-1 B' P at the envelope sample."""
    return _closed_loops(braking_functions(friction_velocity, sdc_force), envelope_sample(),
                         bias)


def trajectory_loops(interp, count: int = 100) -> tuple[list[np.ndarray], list[str]]:
    """The frozen loops at ``count`` states of the simulated SDRE0 run (nominal plant)."""
    from vehicle_workbench.analysis.braking.sim_runs import braking_run, config_for

    b = interp["braking"]
    run = braking_run("SDRE0", config_for(interp))
    idx = np.unique(np.linspace(0, len(run.t) - 1, count).astype(int))
    return _closed_loops(braking_functions(b["friction_velocity"], b["sdc_force"]),
                         np.asarray(run.x)[idx, :7], b["bias"])


@check("C3.lmi.common_lyapunov")
def common_lyapunov_claim(ctx: CheckContext) -> Finding:
    b = ctx.interpretation["braking"]
    loops, failures = frozen_loops(b["friction_velocity"], b["sdc_force"], b["bias"])
    res = common_lyapunov(loops, iters=20)
    value = {"feasible": res.status == "feasible", "alpha": res.alpha,
             "samples": len(loops) + len(failures), "care_failures": len(failures)}
    where = ""
    if res.status == "feasible":
        status = "reproduced"
        where = (f"a common P >= I exists with decay alpha = {res.alpha:.3g} "
                 f"(cond P = {res.condition:.3g}, re-check margin {res.check_margin:.2g})")
    else:
        worst, i, j, theta = convex_combination_witness(loops)
        value["witness_max_real_eig"] = worst
        status = "gap" if res.status == "infeasible" else "not-checkable"
        xs = envelope_sample()
        where = (f"the LMI solver finds no common P ({res.status}: {res.detail})")
        combo = theta * loops[i] + (1 - theta) * loops[j]
        proved = worst > 0 and not is_hurwitz(combo) and is_hurwitz(loops[i]) \
            and is_hurwitz(loops[j])
        value["witness_proved_exactly"] = proved
        if worst > 0:
            where += (f"; none can exist, since {theta:.2f} A_cl(x_{i}) + {1 - theta:.2f} "
                      f"A_cl(x_{j}) has an eigenvalue with real part {worst:.3g} > 0, with "
                      f"x_{i} = (Vx {xs[i][0]:.3g}, delta {xs[i][3]:.3g}) and x_{j} = "
                      f"(Vx {xs[j][0]:.3g}, delta {xs[j][3]:.3g}), while both loops are Hurwitz "
                      f"({'proved by exact Routh-Hurwitz minors' if proved else 'float only'}"
                      f"); a common P would make every convex combination Hurwitz")
    along, along_fail = trajectory_loops(ctx.interpretation)
    on_run = common_lyapunov(along, iters=20) if along else None
    value["trajectory_feasible"] = on_run is not None and on_run.status == "feasible"
    value["trajectory_alpha"] = None if on_run is None else on_run.alpha
    where += (f". Along the simulated SDRE0 run ({len(along)} frozen loops"
              f"{f', {len(along_fail)} CARE failures' if along_fail else ''}): "
              + ("no loops" if on_run is None else
                 f"a common P exists, decay {on_run.alpha:.3g}" if on_run.status == "feasible"
                 else f"no common P ({on_run.status})"))
    # the margin map's finding at the SDRE's own target: every wheel at lambda*, V_c
    v_c = float(v_critical().xreplace(braking_parameters()))
    lam_star = float(braking_parameters()[braking_symbols()["lambda_star"]])
    fn = braking_functions(b["friction_velocity"], b["sdc_force"])
    at_target = stabilizability_margin(*scaled_pair(fn, v_c, lam_star))
    value["margin_at_target_Vc"] = at_target.alpha
    where += (f". The stabilizability margin (LMI, P >= I, scaled pair as in "
              f"notebooks/braking_sdc) at the target state at V_c = {v_c:.5g} m/s is "
              f"{at_target.alpha:.3g} 1/s"
              + (" (the uncontrollable V_x mode at s = 0)" if at_target.alpha is not None
                 and abs(at_target.alpha) < 1e-6 else ""))
    return Finding(
        value, status,
        f"sampled: {value['samples']} Sobol states of the envelope and 100 states of the "
        "SDRE0 run; CARE (python-control) at each, then a common-Lyapunov LMI "
        "(cvxpy/Clarabel, numerical)",
        f"{b['sdc_force']} factorisation, bias {b['bias']}: {where}. Pointwise "
        "stabilizability, which the seed verifies, makes each frozen loop Hurwitz but "
        "does not give one Lyapunov function for the family"
        + (f"; CARE failed at {len(failures)} states: {'; '.join(failures[:3])}"
           if failures else "") + ".")
