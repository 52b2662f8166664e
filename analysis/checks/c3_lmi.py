"""C3.lmi.common_lyapunov: do the frozen SDRE loops of the braking model share a
quadratic Lyapunov function over the envelope?  (LMI with cvxpy; sampled envelope.)

The check is four parts: :func:`common_lyapunov_facts` computes the LMI outcomes, the
witness and the margin at the target (no text), :func:`common_lyapunov_status` is the
verdict, :func:`common_lyapunov_reason` says why, :func:`common_lyapunov_detail` is the
ledger's detail text.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from vehicle_workbench.analysis.braking.margin_map import scaled_pair
from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.analysis.lmi import (
    LMIResult,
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
from vehicle_workbench.proofs.controllability import is_hurwitz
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


@dataclass(frozen=True)
class Witness:
    r"""An unstable convex combination :math:`\theta A_{cl}(x_i) + (1-\theta)A_{cl}(x_j)`.

    A common :math:`P` with :math:`A^TP + PA \prec 0` for every frozen loop would make
    every convex combination of them Hurwitz; one combination with an eigenvalue of
    positive real part proves that no common quadratic Lyapunov function exists.

    Attributes
    ----------
    max_real_eig :
        Largest real part of an eigenvalue of the combination.
    i, j, theta :
        The two sample indices and the weight.
    x_i, x_j :
        The envelope states :math:`e_1` of those samples.
    proved_exactly :
        Both loops Hurwitz and the combination not, by exact Routh-Hurwitz minors.
    """

    max_real_eig: float
    i: int
    j: int
    theta: float
    x_i: np.ndarray
    x_j: np.ndarray
    proved_exactly: bool


@dataclass(frozen=True)
class CommonLyapunovFacts:
    r"""Common quadratic Lyapunov function of the frozen SDRE loops
    :math:`A_{cl}(x) = A(x) - B(x)R^{-1}B(x)^TP(x)` (Assumption 3.4 gives each one Hurwitz).

    Attributes
    ----------
    sdc_force, bias :
        The interpretation's options.
    lmi :
        The common-Lyapunov LMI over the envelope sample (largest common decay α).
    samples :
        Sobol states tried (loops plus CARE failures).
    care_failures :
        States where the CARE failed or the frozen loop was not Hurwitz.
    witness :
        For an LMI that found no P: the unstable convex combination (else ``None``).
    trajectory_loops, trajectory_failures :
        Frozen loops along the simulated SDRE0 run and CARE failures there.
    trajectory :
        The LMI along the run (``None`` without loops).
    v_c :
        The speed where the slope zero crosses :math:`\lambda^*`.
    margin_at_target :
        The stabilizability margin (LMI, :math:`P \succeq I`) of the scaled pair with
        every wheel at :math:`\lambda^*` and :math:`V_x = V_c`.
    """

    sdc_force: str
    bias: str
    lmi: LMIResult
    samples: int
    care_failures: tuple[str, ...]
    witness: Witness | None
    trajectory_loops: int
    trajectory_failures: int
    trajectory: LMIResult | None
    v_c: float
    margin_at_target: float | None

    @property
    def feasible(self) -> bool:
        return self.lmi.status == "feasible"

    @property
    def trajectory_feasible(self) -> bool:
        return self.trajectory is not None and self.trajectory.status == "feasible"

    @property
    def value(self) -> dict:
        value = {"feasible": self.feasible, "alpha": self.lmi.alpha, "samples": self.samples,
                 "care_failures": len(self.care_failures)}
        if self.witness is not None:
            value["witness_max_real_eig"] = self.witness.max_real_eig
            value["witness_proved_exactly"] = self.witness.proved_exactly
        value["trajectory_feasible"] = self.trajectory_feasible
        value["trajectory_alpha"] = None if self.trajectory is None else self.trajectory.alpha
        value["margin_at_target_Vc"] = self.margin_at_target
        return value


def common_lyapunov_facts(interp) -> CommonLyapunovFacts:
    """Solve the common-Lyapunov LMI over the envelope sample and along the SDRE0 run;
    search a witness when it fails; the stabilizability margin at the SDRE's target."""
    b = interp["braking"]
    loops, failures = frozen_loops(b["friction_velocity"], b["sdc_force"], b["bias"])
    res = common_lyapunov(loops, iters=20)
    witness = None
    if res.status != "feasible":
        worst, i, j, theta = convex_combination_witness(loops)
        xs = envelope_sample()
        combo = theta * loops[i] + (1 - theta) * loops[j]
        proved = worst > 0 and not is_hurwitz(combo) and is_hurwitz(loops[i]) \
            and is_hurwitz(loops[j])
        witness = Witness(worst, i, j, theta, xs[i], xs[j], proved)
    along, along_fail = trajectory_loops(interp)
    on_run = common_lyapunov(along, iters=20) if along else None
    # the margin map's finding at the SDRE's own target: every wheel at lambda*, V_c
    v_c = float(v_critical().xreplace(braking_parameters()))
    lam_star = float(braking_parameters()[braking_symbols()["lambda_star"]])
    fn = braking_functions(b["friction_velocity"], b["sdc_force"])
    at_target = stabilizability_margin(*scaled_pair(fn, v_c, lam_star))
    return CommonLyapunovFacts(b["sdc_force"], b["bias"], res, len(loops) + len(failures),
                               tuple(failures), witness, len(along), len(along_fail), on_run,
                               v_c, at_target.alpha)


def common_lyapunov_status(facts: CommonLyapunovFacts) -> str:
    """``reproduced`` with a common P; ``gap`` when the LMI is infeasible; else
    ``not-checkable`` (the solver failed)."""
    if facts.feasible:
        return "reproduced"
    return "gap" if facts.lmi.status == "infeasible" else "not-checkable"


def common_lyapunov_reason(facts: CommonLyapunovFacts) -> str:
    """Why C3.lmi.common_lyapunov has its status: the LMI's outcome over the envelope sample,
    and the unstable convex combination when it finds no P."""
    res, w = facts.lmi, facts.witness
    loops = f"the {facts.samples - len(facts.care_failures)} frozen loops of the envelope sample"
    if facts.feasible:
        return (f"A common P >= I exists for {loops}, with decay alpha = {res.alpha:.3g} "
                f"(re-check margin {res.check_margin:.2g}).")
    if res.status != "infeasible":
        return (f"The LMI solver did not decide ({res.status}: {res.detail}), so neither a "
                f"common P for {loops} nor its absence is established.")
    reason = f"The LMI solver finds no common P for {loops} ({res.status}: {res.detail})"
    if w.max_real_eig > 0:
        how = "proved by exact Routh-Hurwitz minors" if w.proved_exactly else "float only"
        reason += (f"; none can exist: {w.theta:.2f} A_cl(x_{w.i}) + {1 - w.theta:.2f} "
                   f"A_cl(x_{w.j}) has an eigenvalue with real part {w.max_real_eig:.3g} > 0 "
                   f"while both loops are Hurwitz ({how})")
    return reason + "."


def common_lyapunov_method(facts: CommonLyapunovFacts) -> str:
    """The ledger's method text of C3.lmi.common_lyapunov (it names the sample size)."""
    return (f"sampled: {facts.samples} Sobol states of the envelope and 100 states of the "
            "SDRE0 run; CARE (python-control) at each, then a common-Lyapunov LMI "
            "(cvxpy/Clarabel, numerical)")


def common_lyapunov_detail(facts: CommonLyapunovFacts) -> str:
    """The ledger's detail text of C3.lmi.common_lyapunov."""
    res, w = facts.lmi, facts.witness
    if facts.feasible:
        where = (f"a common P >= I exists with decay alpha = {res.alpha:.3g} "
                 f"(cond P = {res.condition:.3g}, re-check margin {res.check_margin:.2g})")
    else:
        where = (f"the LMI solver finds no common P ({res.status}: {res.detail})")
        if w.max_real_eig > 0:
            i, j = w.i, w.j
            how = "proved by exact Routh-Hurwitz minors" if w.proved_exactly else "float only"
            where += (f"; none can exist, since {w.theta:.2f} A_cl(x_{i}) + "
                      f"{1 - w.theta:.2f} A_cl(x_{j}) has an eigenvalue with real part "
                      f"{w.max_real_eig:.3g} > 0, with x_{i} = (Vx {w.x_i[0]:.3g}, delta "
                      f"{w.x_i[3]:.3g}) and x_{j} = (Vx {w.x_j[0]:.3g}, delta {w.x_j[3]:.3g}), "
                      f"while both loops are Hurwitz ({how}); a common P would make every convex "
                      f"combination Hurwitz")
    on_run, n_fail = facts.trajectory, facts.trajectory_failures
    where += (f". Along the simulated SDRE0 run ({facts.trajectory_loops} frozen loops"
              f"{f', {n_fail} CARE failures' if n_fail else ''}): "
              + ("no loops" if on_run is None else
                 f"a common P exists, decay {on_run.alpha:.3g}" if on_run.status == "feasible"
                 else f"no common P ({on_run.status})"))
    alpha = facts.margin_at_target
    where += (f". The stabilizability margin (LMI, P >= I, scaled pair as in "
              f"notebooks/braking_sdc) at the target state at V_c = {facts.v_c:.5g} m/s is "
              f"{alpha:.3g} 1/s"
              + (" (the uncontrollable V_x mode at s = 0)" if alpha is not None
                 and abs(alpha) < 1e-6 else ""))
    failures = facts.care_failures
    return (f"{facts.sdc_force} factorisation, bias {facts.bias}: {where}. Pointwise "
            "stabilizability, which the seed verifies, makes each frozen loop Hurwitz but "
            "does not give one Lyapunov function for the family"
            + (f"; CARE failed at {len(failures)} states: {'; '.join(failures[:3])}"
               if failures else "") + ".")


@check("C3.lmi.common_lyapunov")
def common_lyapunov_claim(ctx: CheckContext) -> Finding:
    facts = common_lyapunov_facts(ctx.interpretation)
    return Finding(facts.value, common_lyapunov_status(facts), common_lyapunov_method(facts),
                   common_lyapunov_detail(facts), evidence="sampled",
                   reason=common_lyapunov_reason(facts))
