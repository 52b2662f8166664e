"""Ledger check of the ISMC reaching condition (C3.reaching, seed §3.2, eq. (3.12)).

The proof is :func:`proofs.braking.ismc_reaching.reaching_proof` (symbolic steps + textbook
inequalities); the premises are checked exactly for the seed's ΔG and d under the
interpretation's Ds; and, as sampled evidence, the margin
:math:`-\\rho_g\\|w\\| - \\sigma^T\\dot\\sigma` is evaluated with the generated model at
states of the envelope, with u0 from the SDRE there and ΔG, d drawn inside the premises
(a third of the draws at their worst case, :func:`sim.braking.ismc.worst_case_uncertainty`).

The check is four parts: :func:`reaching_facts` computes the proof, the premises and the
sampled margins (no text), :func:`reaching_status` is the verdict, :func:`reaching_reason`
says why, :func:`reaching_detail` is the ledger's detail text.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.proofs.braking.ismc_reaching import (
    Premises,
    ReachingProof,
    reaching_proof,
    seed_premises,
)
from vehicle_workbench.proofs.braking.parameters import ENVELOPE
from vehicle_workbench.proofs.infra.errors import RiccatiFailure
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig, sdre_u0
from vehicle_workbench.sim.braking.functions import braking_functions
from vehicle_workbench.sim.braking.ismc import ismc_law, reaching_margin, worst_case_uncertainty

SAMPLES = 150
SEED = 20240
#: a sampled relative margin above -TOL counts as nonnegative (rounding)
TOL = 1e-9


def draw_state(rng: np.random.Generator) -> np.ndarray:
    """A state of the envelope (ENVELOPE; |V_y| <= 2 m/s, |gamma| <= 1 rad/s)."""
    lam = rng.uniform(*ENVELOPE["lambda"], size=3)
    return np.r_[rng.uniform(*ENVELOPE["V_x"]), rng.uniform(-2, 2), rng.uniform(-1, 1),
                 rng.uniform(*ENVELOPE["delta"]), lam - 0.15]


def draw_uncertainty(rng, law, w, u0, G1s, worst: bool):
    """ΔG with ||ΔG||_2 <= kappa and d with ||Ds d|| <= rho_d (uniform radius), or the
    worst case for this w."""
    if worst:
        return worst_case_uncertainty(w, u0, G1s, law)
    M = rng.standard_normal((4, 4))
    dG = law.kappa * rng.uniform() * M / np.linalg.norm(M, 2)
    d = rng.standard_normal(7)
    d *= law.rho_d * rng.uniform() / max(np.linalg.norm(law.Ds @ d), 1e-300)
    return dG, d


@dataclass(frozen=True)
class SampledMargins:
    r"""Reaching margins :math:`-\rho_g\|w\| - \sigma^T\dot\sigma` at drawn envelope states.

    Attributes
    ----------
    worst :
        The smallest margin.
    worst_relative :
        The smallest margin divided by :math:`\rho\|w\|`.
    n :
        Number of evaluated states.
    skipped :
        States skipped because no verified CARE solution exists there.
    negative :
        Number of negative margins.
    worst_state :
        The state :math:`e_1` of the smallest margin.
    """

    worst: float
    worst_relative: float
    n: int
    skipped: int
    negative: int
    worst_state: np.ndarray


def sampled_margins(config: BrakingConfig, n: int = SAMPLES, seed: int = SEED,
                    rho_offset: float = 0.0) -> SampledMargins:
    r"""Margins at ``n`` drawn points (worst = the minimum; relative = margin/(rho ||w||)).

    ``rho_offset`` is subtracted from the gain formula (to show a smaller gain fails).
    A third of the draws align :math:`w` with :math:`-u_0` and take the worst-case
    :math:`\Delta G, d`, where the bound of (3.12) is tight.
    """
    rng = np.random.default_rng(seed)
    fn = braking_functions(config.friction_velocity, config.sdc_force)
    law = ismc_law(config.ds_coupling)
    margins, relative, skipped, worst_state = [], [], 0, None
    for i in range(n):
        x = draw_state(rng)
        try:
            u0 = sdre_u0(x, config)
        except RiccatiFailure:
            skipped += 1
            continue
        G1s = fn.G1(x)[3:7]
        M = law.DsG1(G1s)
        aligned = i % 3 == 0
        w = -u0 if aligned else rng.standard_normal(4)
        w = w / np.linalg.norm(w) * config.eps * rng.uniform(1.01, 100)
        sigma = np.linalg.solve(M.T, w)
        dG, d = draw_uncertainty(rng, law, w, u0, G1s, aligned)
        rho = law.gain(u0, G1s) - rho_offset
        margin, nw = reaching_margin(fn, x, sigma, u0, dG, d, law, rho=rho)
        if not margins or margin < min(margins):
            worst_state = x
        margins.append(margin)
        relative.append(margin / (rho * nw))
    return SampledMargins(min(margins), min(relative), len(margins), skipped,
                          int(np.sum(np.array(margins) < 0)), worst_state)


@dataclass(frozen=True)
class ReachingFacts:
    r"""The ISMC reaching condition :math:`\sigma^T\dot\sigma \le -\rho_g\|w\|` (3.12).

    Attributes
    ----------
    proof :
        The symbolic proof: :math:`\dot\sigma = D_sG_1[\Delta Gu_0 + (I + \Delta G)u_1]
        + D_sd`, :math:`\det(D_sG_1)`, the split of :math:`\sigma^T\dot\sigma` and the
        gain identity (each residual 0 when proved).
    premises :
        (P1) :math:`\|\Delta G\| \le \kappa`, (P2) :math:`\lambda_{min}(I + \Delta G) \ge
        1 - \kappa`, (P3) :math:`\max\|D_sd\| \le \rho_d`, exact for the seed's data.
    sampled :
        Margins with the gain formula at envelope states.
    lowered :
        Margins with :math:`\rho` lowered by :math:`\rho_g/(1 - \kappa)` (the formula
        without its reaching term).
    """

    proof: ReachingProof
    premises: Premises
    sampled: SampledMargins
    lowered: SampledMargins

    @property
    def holds_sampled(self) -> bool:
        """No sampled relative margin below -TOL."""
        return self.sampled.worst_relative >= -TOL

    @property
    def value(self) -> dict:
        return {"worst_margin": self.sampled.worst,
                "worst_relative_margin": self.sampled.worst_relative}


def reaching_facts(config: BrakingConfig) -> ReachingFacts:
    """Prove (3.12) symbolically, check its premises exactly, sample its margin."""
    law = ismc_law(config.ds_coupling)
    return ReachingFacts(
        reaching_proof(config.friction_velocity), seed_premises(config.ds_coupling),
        sampled_margins(config),
        sampled_margins(config, rho_offset=law.rho_g / (1 - law.kappa)))


def reaching_status(facts: ReachingFacts) -> str:
    """``differs`` if the proof or a sample fails, ``gap`` if a premise fails."""
    if not facts.proof.proved or not facts.holds_sampled:
        return "differs"
    if not facts.premises.holds:
        return "gap"
    return "reproduced"


def reaching_reason(facts: ReachingFacts) -> str:
    """Why C3.reaching has its status: the proof, the sampled margins, then the premises."""
    proof, prem, s = facts.proof, facts.premises, facts.sampled
    if not proof.proved:
        return (f"The proof of (3.12) is incomplete: sigma_dot residual "
                f"{list(proof.sigma_dot_residual)}, split residual {proof.split_residual}, gain "
                f"residual {proof.gain_residual}, zeros of det D in c in [0, 1): "
                f"{proof.det_D_zeros}.")
    if not facts.holds_sampled:
        return (f"The proof is complete, but a sampled margin is negative: worst relative "
                f"margin {s.worst_relative:.3g} < -{TOL:g} over {s.n} envelope states.")
    premises = (f"(P1) ||dG|| = {prem.norm_dG} {'<=' if prem.p1 else '>'} kappa = "
                f"{prem.kappa}, (P2) lambda_min(I + dG) = {prem.min_eig} "
                f"{'>=' if prem.p2 else '<'} {prem.one_minus_kappa}, (P3) max||Ds d|| = "
                f"{prem.max_Ds_d} {'<=' if prem.p3 else '>'} rho_d = {prem.rho_d}")
    if not prem.holds:
        failed = ", ".join(n for n, ok in (("(P1)", prem.p1), ("(P2)", prem.p2),
                                           ("(P3)", prem.p3)) if not ok)
        return (f"The proof is complete, but the seed's data with c = {prem.c} violate "
                f"{failed}: {premises}.")
    return (f"The proof is complete (residuals 0, det D nonzero for c in [0, 1)); the seed's "
            f"data with c = {prem.c} satisfy {premises}; none of the {s.n} sampled margins is "
            f"negative (worst relative {s.worst_relative:.3g} >= -{TOL:g}).")


def reaching_method(facts: ReachingFacts) -> str:
    """The ledger's method text of C3.reaching (it names the sample size)."""
    return ("symbolic (sympy): sigma_dot of the uncertain plant, the split of sigma' sigma_dot, "
            "det(Ds G1) and the gain identity, with Cauchy-Schwarz / induced-norm bounds; "
            f"premises exact (sympy); sampled: {facts.sampled.n} envelope states (numpy seed "
            f"{SEED}), u0 from the SDRE, generated f1, G1")


def reaching_detail(facts: ReachingFacts) -> str:
    """The ledger's detail text of C3.reaching."""
    proof, prem, s, low = facts.proof, facts.premises, facts.sampled, facts.lowered
    return (
        f"proof {'complete' if proof.proved else 'INCOMPLETE'}: sigma_dot = Ds G1 [dG u0 + "
        f"(I + dG) u1] + Ds d (residual {list(proof.sigma_dot_residual)}), det(Ds G1) = "
        f"{proof.det_DsG1} (zeros of det D in c in [0, 1): {proof.det_D_zeros}), split "
        f"residual {proof.split_residual}, gain residual {proof.gain_residual}. (P2) "
        f"follows from (P1). Seed's data with c = {prem.c}: ||dG|| = {prem.norm_dG} <= "
        f"kappa = {prem.kappa} ({prem.p1}); lambda_min(I + dG) = {prem.min_eig} >= "
        f"{prem.one_minus_kappa} ({prem.p2}); max||Ds d|| = {prem.max_Ds_d} <= rho_d = "
        f"{prem.rho_d} ({prem.p3})"
        + ("" if prem.p3 else ": the seed's own disturbance violates (P3) for this Ds, so "
           "the reaching condition is not guaranteed for its coupled simulation")
        + f". Sampled: worst margin {s.worst:.4g} (relative to rho ||w|| "
        f"{s.worst_relative:.3g}; a third of the draws at the worst-case dG, d with u0 || "
        f"-w, where the bound is tight), {s.skipped} states skipped (no verified CARE). "
        f"With rho lowered by rho_g/(1 - kappa) (the formula without its reaching term): "
        f"{low.negative} of {low.n} margins negative, worst {low.worst:.4g}.")


@check("C3.reaching")
def reaching(ctx: CheckContext) -> Finding:
    facts = reaching_facts(BrakingConfig.from_interpretation(ctx.interpretation))
    return Finding(facts.value, reaching_status(facts), reaching_method(facts),
                   reaching_detail(facts), evidence="sampled", reason=reaching_reason(facts))
