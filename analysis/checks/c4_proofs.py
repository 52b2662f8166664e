"""Ledger checks of the chapter-4 derivations: C4.reldeg, C4.pinv, C4.sliding, C4.fdd,
C4.tyre_consistency (seed §4.2-4.3, eqs. (4.4)-(4.28)).

Each check is three parts: a ``*_facts`` function computing a frozen dataclass of what
the workbench found (no text), a ``*_status`` verdict on those facts, a ``*_reason``
stating why that verdict, and a ``*_detail`` formatter producing the ledger's detail text
from them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import CheckContext, Finding, agrees, deviation, half_unit
from vehicle_workbench.analysis.yaw import sim_figures as figs
from vehicle_workbench.analysis.yaw.figure_data import gain_zero_set_curves, sliding_margin_curves
from vehicle_workbench.proofs.yaw.fdd_observer import residual_derivation
from vehicle_workbench.proofs.yaw.magic_formula import cornering_stiffness
from vehicle_workbench.proofs.yaw.model import ENVELOPE, slip_switch_smoothness
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.proofs.yaw.reldeg import gain_zero_set, relative_degree
from vehicle_workbench.proofs.yaw.rsmc_law import (
    all_splits,
    law_symbols,
    layer_margin,
    pinv_proof,
    rsmc_law,
    sliding_proof,
)
from vehicle_workbench.sim.yaw.functions import yaw_functions
from vehicle_workbench.sim.yaw.rsmc_control import build_case, evaluate_case, seed_gains

#: size and seed of the deterministic sample behind C4.sliding's worst margin
SAMPLE_SIZE, SAMPLE_SEED = 3000, 4

METHOD_RELDEG = ("structural derivation with abstract tyre forces (sympy); zero set: arb "
                 "enclosure of the peak slip + sign brackets (rigorous)")
METHOD_PINV = "symbolic identity (sympy) for all 15 splits with k >= 1"
METHOD_SLIDING = (f"symbolic substitution and sign argument (sympy) outside the layer; "
                  f"sampled: {SAMPLE_SIZE} deterministic states with the generated functions")
METHOD_FDD = "derivation and substitution of closed-form solutions (sympy)"
METHOD_TYRE = "exact slope of (4.5) at alpha = 0 (sympy)"


def _options(ctx: CheckContext) -> tuple[str, str]:
    yaw = ctx.interpretation["yaw"]
    return yaw["tyre_units"], yaw["mz_form"]


# --- C4.reldeg --------------------------------------------------------------------------

@dataclass(frozen=True)
class RelDegFacts:
    r"""Relative degree 2 of :math:`y = \gamma` and the zero set of G (4.10).

    :math:`\ddot\gamma = \varphi(x) + G(x)u` with
    :math:`g_i = -(\partial M_{zi}/\partial f_{xi})\,f_x'(\lambda_i)\,
    (\partial\lambda_i/\partial\omega_i)/(J_vJ_w)`; G vanishes where every wheel sits at
    the peak slip :math:`|\lambda_i| = \lambda^*` of the Magic Formula (4.5).

    Attributes
    ----------
    tyre_units, mz_form :
        The interpretation's options.
    proved :
        :math:`\dot\gamma` has no u, :math:`\ddot\gamma` is affine in u with the closed
        form G, and G is nonzero at the reference state.
    gamma_dot_u :
        :math:`\partial\dot\gamma/\partial T_i` (all 0 when proved).
    lever, other_lever :
        :math:`\partial M_{zi}/\partial f_{xi}` under ``mz_form`` and under the other form.
    lever_lower_bound, lever_zero_delta :
        Rigorous lower bound of :math:`|\text{lever}|` on the envelope's δ, and the
        smallest |δ| where a front lever vanishes (exact).
    sensitivity_negative :
        :math:`\partial\lambda/\partial\omega < 0` on both branches.
    G_at_reference :
        Rigorous enclosures of G at x(0).
    peak :
        Enclosure of the peak slip :math:`\lambda^*`.
    in_envelope, zero_proved :
        :math:`\lambda^*` inside the envelope's slip range; sign changes of every
        :math:`g_i` across it proved (IVT, arb).
    slip_jumps :
        Jumps of λ and its derivatives across the slip switch :math:`V = R_w\omega`.
    mz_change :
        Largest relative change of a front :math:`g_i` under the other ``mz_form`` at
        :math:`|\delta|` = ``ENVELOPE.delta``.
    """

    tyre_units: str
    mz_form: str
    proved: bool
    gamma_dot_u: tuple
    lever: tuple
    other_lever: tuple
    lever_lower_bound: tuple[float, ...]
    lever_zero_delta: sp.Expr
    sensitivity_negative: bool
    G_at_reference: tuple
    peak: tuple[float, float]
    in_envelope: bool
    zero_proved: bool
    slip_jumps: dict
    mz_change: float

    @property
    def no_u(self) -> bool:
        r""":math:`\dot\gamma` does not depend on u."""
        return all(r == 0 for r in self.gamma_dot_u)

    @property
    def slip_c1(self) -> bool:
        """λ and its gradient are continuous across the slip switch."""
        return all(self.slip_jumps[k] == 0 for k in ("lambda", "d/dV", "d/domega"))

    @property
    def value(self) -> str:
        return "0" if self.no_u else str(self.gamma_dot_u)


def reldeg_facts(tyre_units: str = "percent_degree", mz_form: str = "physical") -> RelDegFacts:
    r"""Derive the relative degree, enclose the peak slip, measure the mz_form sensitivity.

    Examples
    --------
    >>> f = reldeg_facts()
    >>> [round(x, 10) for x in f.peak], f.in_envelope
    ([0.1198849726, 0.1198849726], True)
    """
    rd = relative_degree(tyre_units, mz_form)
    zeros = gain_zero_set(tyre_units, mz_form)
    jumps = slip_switch_smoothness()
    other = relative_degree(tyre_units, "printed" if mz_form == "physical" else "physical")
    at_edge = {rd.model.delta: ENVELOPE.delta} | dict(yaw_parameters())
    change = max(abs(float((o.subs(at_edge) - m.subs(at_edge)) / m.subs(at_edge)))
                 for m, o in zip(rd.lever, other.lever, strict=True))
    return RelDegFacts(
        tyre_units, mz_form, rd.proved, tuple(rd.residuals["gamma_dot_u"]), rd.lever,
        other.lever, zeros.lever_lower_bound, zeros.lever_zero_delta,
        zeros.sensitivity_negative, tuple(rd.residuals["G_at_reference"]),
        tuple(zeros.peak.enclosure), zeros.in_envelope, zeros.zero_proved, dict(jumps), change)


def reldeg_status(facts: RelDegFacts) -> str:
    """``differs`` if the derivation fails, ``gap`` if G provably vanishes in the envelope."""
    if not facts.proved:
        return "differs"
    if facts.in_envelope and facts.zero_proved:
        return "gap"
    return "reproduced"


def _zero_set_sentence(facts: RelDegFacts) -> str:
    """The detail's sentence on the zero set of G."""
    lam_lo, lam_hi = facts.peak
    where = (f"|lambda_i| = lambda* in [{lam_lo:.12f}, {lam_hi:.12f}] (inside the envelope's "
             f"+/-{ENVELOPE.slip:g}); proved by sign changes of every g_i across it at V = 30 "
             f"(IVT, arb): each g_i vanishes where its wheel sits at peak slip, and G(x) = 0 "
             f"when all four do, so the relative degree is not defined there"
             if facts.in_envelope else
             f"lambda* = {lam_lo:.6g} lies outside the physical slip range, so G never "
             f"vanishes in the envelope")
    return f"Zero set of G: {where}."


def reldeg_reason(facts: RelDegFacts) -> str:
    """Why the verdict: the derivation, then where G vanishes against the envelope."""
    if not facts.proved:
        cause = ("so gamma_dot depends on u" if not facts.no_u else
                 "but gamma_ddot = phi + G u with G nonzero at x(0) is not proved")
        return (f"The structural derivation does not establish relative degree 2: "
                f"d(gamma_dot)/dT_i = {facts.gamma_dot_u}, {cause}.")
    if facts.in_envelope and not facts.zero_proved:
        lam_lo, lam_hi = facts.peak
        return (f"The peak slip lambda* in [{lam_lo:.12f}, {lam_hi:.12f}] lies inside the "
                f"envelope's +/-{ENVELOPE.slip:g}, but no sign change of every g_i across it "
                f"is proved, so G is not shown to vanish there.")
    return _zero_set_sentence(facts)


def reldeg_detail(facts: RelDegFacts) -> str:
    """The ledger's detail text of C4.reldeg."""
    g_ref = ", ".join(f"{(lo + hi) / 2:.4f}" for lo, hi in facts.G_at_reference)
    jumps = facts.slip_jumps
    return (
        f"{facts.tyre_units}/{facts.mz_form}: d(gamma_dot)/dT_i = {facts.gamma_dot_u} "
        f"(gamma_dot has no u); d g_i/dT_j = 0 for all i, j (gamma_ddot = phi + G u exactly); "
        f"g_i = -(dMz_i/dfx_i) fx'(lambda_i) (dlambda_i/domega_i)/(Jv Jw) with levers "
        f"{facts.lever} (|lever| >= {min(facts.lever_lower_bound):.4f} for |delta| <= "
        f"{ENVELOPE.delta:g}; first zero at |delta| = {facts.lever_zero_delta} = "
        f"{float(facts.lever_zero_delta):.4f} rad) and dlambda/domega < 0 on both branches "
        f"({facts.sensitivity_negative}). G at x(0) = [{g_ref}] 1/(s^2 N m) (rigorous, "
        f"nonzero). {_zero_set_sentence(facts)} Slip switch V = Rw omega: lambda is C1 "
        f"({'jumps of lambda and its gradient are 0' if facts.slip_c1 else 'NOT'}), not C2 "
        f"(d2lambda/domega2 jumps by {jumps['d2/domega2']}), so phi and G are continuous "
        f"there but not differentiable. mz_form sensitivity: the other form changes the "
        f"front levers to {facts.other_lever[:2]}, i.e. g_1, g_2 by up to "
        f"{100 * facts.mz_change:.1f}% at |delta| = {ENVELOPE.delta:g} (rear wheels "
        f"unchanged).")


@check("C4.reldeg")
def reldeg(ctx: CheckContext) -> Finding:
    units, mz = _options(ctx)
    facts = reldeg_facts(units, mz)
    return Finding(facts.value, reldeg_status(facts), METHOD_RELDEG, reldeg_detail(facts),
                   _gain_figure(ctx, units, mz), evidence="proved", reason=reldeg_reason(facts))


def _gain_figure(ctx: CheckContext, units: str, mz: str) -> list[tuple[str, str]]:
    """The report's ``c4_gain_zero_set`` with its caption (nothing without a report): the
    data of :func:`analysis.yaw.figure_data.gain_zero_set_curves`, drawn and captioned by
    :mod:`analysis.yaw.sim_figures` as the notebook ``yaw_rsmc`` does."""
    if ctx.report_dir is None:
        return []
    curves = gain_zero_set_curves(units, mz)
    path = ctx.save_figure(figs.fig_gain_zero_set(*curves, units), "c4_gain_zero_set")
    return [(path, figs.caption_gain_zero_set(*curves, units))] if path else []


# --- C4.pinv ----------------------------------------------------------------------------

@dataclass(frozen=True)
class PinvFacts:
    r"""The pseudo-inverse :math:`G_H^+ = G_H^T(G_HG_H^T)^{-1}` of (4.24) for every split.

    Attributes
    ----------
    failures :
        ``(healthy, key, residual)`` for every nonzero residual of
        :math:`G_HG_H^+ - 1` or a Penrose condition, over the 15 splits with k >= 1.
    peak_slip :
        :math:`\lambda^*`, where :math:`G_H = 0` (every healthy wheel at peak slip).
    in_envelope :
        Whether that rank loss lies in the envelope.
    """

    failures: tuple
    peak_slip: float
    in_envelope: bool

    @property
    def value(self) -> str:
        return "0" if not self.failures else str(self.failures[0][2])


def pinv_facts(tyre_units: str = "percent_degree", mz_form: str = "physical") -> PinvFacts:
    """Check the pseudo-inverse identities for all splits; locate the rank loss of G_H."""
    failures = []
    for healthy in all_splits():
        proof = pinv_proof(healthy)
        for key, residual in proof.items():
            if key == "gram":
                continue
            if not (residual == 0 or (isinstance(residual, sp.MatrixBase)
                                      and residual.is_zero_matrix)):
                failures.append((healthy, key, residual))
    zeros = gain_zero_set(tyre_units, mz_form)
    return PinvFacts(tuple(failures), zeros.peak.value, zeros.in_envelope)


def pinv_status(facts: PinvFacts) -> str:
    """``reproduced`` when every identity holds, else ``contradicted``."""
    return "reproduced" if not facts.failures else "contradicted"


def _identities_sentence(facts: PinvFacts) -> str:
    """The detail's sentence on the identities of (4.24)."""
    return (f"G_H G_H^+ - 1 = 0 and the four Penrose conditions hold for every split "
            f"wherever G_H != 0 ({len(facts.failures)} failures).")


def pinv_reason(facts: PinvFacts) -> str:
    """Why the verdict: whether every identity of (4.24) holds, else the first failure."""
    if not facts.failures:
        return _identities_sentence(facts)
    healthy, key, residual = facts.failures[0]
    return (f"An identity of the pseudo-inverse (4.24) fails (failures in all: "
            f"{len(facts.failures)}): {key} for the healthy wheels {healthy}, residual "
            f"{residual}.")


def pinv_detail(facts: PinvFacts) -> str:
    """The ledger's detail text of C4.pinv."""
    rank_loss = (f"G_H = 0 (rank 0: G_H G_H^T = sum g_i^2 = 0 and (4.24) divides by zero) "
                 f"exactly when every healthy wheel is at peak slip |lambda| = "
                 f"{facts.peak_slip:.6f}, which the envelope contains: for k = 1 (three "
                 f"faults) this is a surface, near which |u_H| = |...|/|g_h| grows without "
                 f"bound"
                 if facts.in_envelope else
                 "G_H never vanishes in the envelope under these tyre units")
    return f"{_identities_sentence(facts)} {rank_loss}."


@check("C4.pinv")
def pinv(ctx: CheckContext) -> Finding:
    facts = pinv_facts(*_options(ctx))
    return Finding(facts.value, pinv_status(facts), METHOD_PINV, pinv_detail(facts),
                   evidence="proved", reason=pinv_reason(facts))


def _sample(functions, rho: float, n: int, seed: int, theta=(-1.0, 1.0),
            sigma=(1.0, 100.0), sign: float | None = None) -> list:
    """Deterministic cases over the envelope; |sigma| in eps * [sigma range].

    The sign of sigma is random, or ``sign`` when given.
    """
    rng = np.random.default_rng(seed)
    eps = seed_gains()["epsilon"]
    splits = all_splits()
    out = []
    for k in range(n):
        sign_k = (1.0 if rng.random() < 0.5 else -1.0) if sign is None else sign
        out.append(build_case(
            functions, V=rng.uniform(*ENVELOPE.V), beta=rng.uniform(-ENVELOPE.beta, ENVELOPE.beta),
            gamma=rng.uniform(-ENVELOPE.gamma, ENVELOPE.gamma),
            slips=rng.uniform(-ENVELOPE.slip, ENVELOPE.slip, 4),
            delta=rng.uniform(-ENVELOPE.delta, ENVELOPE.delta),
            delta_dot=rng.uniform(-ENVELOPE.delta_dot, ENVELOPE.delta_dot),
            healthy=splits[k % len(splits)], u_hat=rng.uniform(-500, 500, 4),
            theta=rng.uniform(*theta), d=rng.uniform(-1.6, 1.6),
            spread=rng.uniform(-300, 300, 4), gamma_dd_d=rng.uniform(-50, 50),
            e=rng.uniform(-1, 1), sigma=sign_k * eps * rng.uniform(*sigma), rho=rho))
    return out


def in_layer_counterexample(rho: float, eta: float, epsilon: float, n: int = 201):
    """Grid search of the in-layer margin over σ = sε, Δ = θρ (|s|, |θ| ≤ 1): its minimum."""
    s, th = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    margin = layer_margin(s, th, rho, eta, epsilon)
    k = np.unravel_index(np.argmin(margin), margin.shape)
    return float(s[k]), float(th[k]), float(margin[k])


# --- C4.sliding -------------------------------------------------------------------------

@dataclass(frozen=True)
class SlidingFacts:
    r"""The sliding inequality (4.25) under the sat law (4.24) with boundary layer ε.

    Closed loop :math:`\dot\sigma = \Delta - (\rho+\eta)\,\mathrm{sat}(\sigma/\varepsilon)`,
    :math:`\Delta = G_F\,\delta U_F + d`, :math:`|\Delta| \le \rho`.  Outside the layer
    :math:`-\eta|\sigma| - \sigma\dot\sigma \ge 0`; inside it only
    :math:`\sigma\dot\sigma \le |\sigma|(\rho - (\rho+\eta)|\sigma|/\varepsilon)` holds, so
    :math:`|\sigma| \le \rho\varepsilon/(\rho+\eta)` is attractive.

    Attributes
    ----------
    rho, eta, epsilon :
        The gains ρ (the interpretation's), η and ε (the seed's).
    proved :
        The symbolic outside-the-layer, sgn-law and in-layer arguments.
    closed_loop :
        The closed loop above holds for all 15 splits.
    outside_margin :
        :math:`-\eta|\sigma| - \sigma\dot\sigma` outside the layer (nonnegative form).
    worst_margin, sampled_ok :
        The smallest sampled margin over ``SAMPLE_SIZE`` states, and whether no sample
        violates (4.25) beyond rounding.
    s_star, theta_star, layer_min :
        The in-layer minimum of the margin at :math:`\sigma = s^*\varepsilon`,
        :math:`\Delta = \theta^*\rho`.
    replay_margin, inside_fails :
        The margin of that point replayed on a full state, and whether both are negative.
    ultimate_bound :
        :math:`\rho\varepsilon/(\rho+\eta)`.
    """

    rho: float
    eta: float
    epsilon: float
    proved: bool
    closed_loop: bool
    outside_margin: sp.Expr
    worst_margin: float
    sampled_ok: bool
    s_star: float
    theta_star: float
    layer_min: float
    replay_margin: float
    inside_fails: bool
    ultimate_bound: float

    @property
    def value(self) -> dict:
        return {"worst_margin": self.worst_margin}


def sliding_facts(tyre_units: str = "percent_degree", mz_form: str = "physical",
                  rho: float = 7.0) -> SlidingFacts:
    """Prove (4.25) outside the layer, sample it, and find and replay the in-layer minimum."""
    gains = seed_gains()
    eta, eps = gains["eta"], gains["epsilon"]
    proof = sliding_proof()
    closed = all(rsmc_law(h).closed_loop == 0 for h in all_splits())
    fns = yaw_functions(tyre_units, mz_form)
    evals = [evaluate_case(c, fns) for c in _sample(fns, rho, SAMPLE_SIZE, SAMPLE_SEED)]
    worst = min(ev.margin for ev in evals)
    sampled_ok = all(ev.margin >= -ev.tolerance for ev in evals)
    s_star, theta_star, m_star = in_layer_counterexample(rho, eta, eps)
    replay = evaluate_case(_sample(fns, rho, 1, SAMPLE_SEED, theta=(theta_star, theta_star),
                                   sigma=(abs(s_star), abs(s_star)), sign=np.sign(s_star))[0],
                           fns)
    inside_fails = m_star < 0 and replay.margin < -replay.tolerance
    bound = float(proof.ultimate_bound.subs(law_symbols()["rho"], rho).subs(yaw_parameters()))
    return SlidingFacts(rho, eta, eps, proof.proved, closed, proof.outside_margin, worst,
                        sampled_ok, s_star, theta_star, m_star, replay.margin, inside_fails,
                        bound)


def sliding_status(facts: SlidingFacts) -> str:
    """``contradicted`` if a proof or a sample fails, ``gap`` if (4.25) fails in the layer."""
    if not (facts.proved and facts.closed_loop and facts.sampled_ok):
        return "contradicted"
    if facts.inside_fails:
        return "gap"
    return "reproduced"


def sliding_reason(facts: SlidingFacts) -> str:
    """Why the verdict: the proofs and samples outside the layer, then the in-layer minimum."""
    failed = [what for what, ok in (("the closed loop for all 15 splits", facts.closed_loop),
                                    ("the proof outside the layer", facts.proved),
                                    (f"the {SAMPLE_SIZE} samples (worst margin "
                                     f"{facts.worst_margin:.4g})", facts.sampled_ok)) if not ok]
    if failed:
        return f"(4.25) is not established outside the layer: {', '.join(failed)} failed."
    if facts.inside_fails:
        return (f"Inside the layer (|sigma| < eps) the sat law violates (4.25): its margin "
                f"reaches {facts.layer_min:.4g} at sigma = {facts.s_star:g} eps, Delta = "
                f"{facts.theta_star:g} rho (replayed on a full state: {facts.replay_margin:.4g}), "
                f"so only |sigma| <= rho eps/(rho+eta) = {facts.ultimate_bound:.4g} is attractive "
                f"and sigma = 0 is not reached.")
    inside = (f"inside it the margin stays >= 0 (minimum {facts.layer_min:.4g})"
              if facts.layer_min >= 0 else
              f"inside it the grid minimum {facts.layer_min:.4g} is no violation on a full "
              f"state (replayed margin {facts.replay_margin:.4g})")
    return (f"(4.25) holds outside the layer (proved, worst sampled margin "
            f"{facts.worst_margin:.4g}), and {inside}.")


def sliding_detail(facts: SlidingFacts) -> str:
    """The ledger's detail text of C4.sliding."""
    return (
        f"closed loop sigma_dot = Delta - (rho+eta) sat(sigma/eps), Delta = G_F dU_F + d, for "
        f"all 15 splits ({'proved' if facts.closed_loop else 'FAILED'}); outside the layer "
        f"(|sigma| >= eps) -eta|sigma| - sigma sigma_dot = {facts.outside_margin} >= 0 with "
        f"sigma = +/-eps(1+q), Delta = +/-(rho - r) ({'proved' if facts.proved else 'FAILED'}), "
        f"and for the sgn law as printed for every sigma != 0. Sampled: {SAMPLE_SIZE} states "
        f"of the envelope (seed {SAMPLE_SEED}), |Delta| <= rho = {facts.rho:g}, |sigma| in "
        f"[eps, 100 eps], generated phi, G and law: worst margin {facts.worst_margin:.4g} "
        f"({'no' if facts.sampled_ok else 'SOME'} violation beyond rounding). Inside the "
        f"layer, the sat law gives sigma_dot = Delta - (rho+eta) sigma/eps and (4.25) fails: "
        f"minimum margin {facts.layer_min:.4g} at sigma = {facts.s_star:g} eps, Delta = "
        f"{facts.theta_star:g} rho (replayed on a full state: margin "
        f"{facts.replay_margin:.4g}); only sigma sigma_dot <= |sigma|(rho - "
        f"(rho+eta)|sigma|/eps) holds (proved), so the layer is positively invariant, reached "
        f"within (|sigma(0)| - eps)/eta, and |sigma| <= rho eps/(rho+eta) = "
        f"{facts.ultimate_bound:.4g} is attractive; sigma = 0 is not reached, unlike the "
        f"seed's 'reach the sliding surface ... and remain there'.")


@check("C4.sliding")
def sliding(ctx: CheckContext) -> Finding:
    units, mz = _options(ctx)
    facts = sliding_facts(units, mz, float(ctx.interpretation["yaw"]["rho"]))
    return Finding(facts.value, sliding_status(facts), METHOD_SLIDING, sliding_detail(facts),
                   _layer_figure(ctx, facts.rho, facts.eta, facts.epsilon), evidence="sampled",
                   reason=sliding_reason(facts))


def _layer_figure(ctx: CheckContext, rho: float, eta: float, eps: float
                  ) -> list[tuple[str, str]]:
    """The report's ``c4_sliding_margin`` with its caption (nothing without a report),
    from :func:`analysis.yaw.figure_data.sliding_margin_curves` as in the notebook."""
    if ctx.report_dir is None:
        return []
    curves = sliding_margin_curves(rho, eta, eps)
    path = ctx.save_figure(figs.fig_sliding_margin(curves), "c4_sliding_margin")
    return [(path, figs.caption_sliding_margin(curves))] if path else []


# --- C4.fdd -----------------------------------------------------------------------------

@dataclass(frozen=True)
class FddFacts:
    r"""The fault-diagnosis residual of (4.2), (4.27), (4.28) and its diagnosis error.

    :math:`\dot r = (T_{cmd} - T_{act})/J_w - ar`, :math:`\hat u = T_{cmd} - aJ_wr`,
    :math:`\dot e_u = \dot{\Delta T} - ae_u` with :math:`e_u = \hat u - T_{act}`.

    Attributes
    ----------
    ode, solution, diagnosis, error_ode :
        The residual's ODE, its solution with r(0) = 0, the diagnosis and the error ODE.
    step_error :
        :math:`e_u(t)` after a constant fault from :math:`t_0`.
    sinusoid_amplitude :
        Steady amplitude of :math:`e_u` for :math:`\Delta T = T_0\sin\Omega t`.
    rate :
        The symbol a (the observer's rate).
    proved :
        Every derivation residual is 0.
    vanishes :
        Whether the sinusoid amplitude is 0 (convergence for time-varying faults).
    """

    ode: sp.Eq
    solution: sp.Expr
    diagnosis: sp.Expr
    error_ode: sp.Eq
    step_error: sp.Expr
    sinusoid_amplitude: sp.Expr
    rate: sp.Symbol
    proved: bool
    vanishes: bool

    @property
    def value(self) -> str:
        return str(self.ode)


def fdd_facts() -> FddFacts:
    """Derive the residual and the diagnosis error in closed form."""
    der = residual_derivation()
    return FddFacts(der.ode, der.solution, der.diagnosis, der.error_ode, der.step_error,
                    der.sinusoid_amplitude, der.symbols["a"], der.proved,
                    sp.simplify(der.sinusoid_amplitude) == 0)


def fdd_status(facts: FddFacts) -> str:
    """``differs`` if a derivation fails, ``gap`` if a sinusoidal fault is not diagnosed."""
    if not facts.proved:
        return "differs"
    if not facts.vanishes:
        return "gap"
    return "reproduced"


def _sinusoid_sentence(facts: FddFacts) -> str:
    """The detail's sentence on a time-varying (sinusoidal) fault."""
    return (f"The seed allows time-varying faults (§4.2); for Delta_T = T_0 sin(Omega t) e_u "
            f"keeps the amplitude {facts.sinusoid_amplitude} and does not converge to zero.")


def fdd_reason(facts: FddFacts) -> str:
    """Why the verdict: the derivation, then the diagnosis error under a sinusoidal fault."""
    if not facts.proved:
        return ("A derivation residual of (4.2), (4.27), (4.28) is nonzero, so the residual "
                "and its diagnosis error are not established in closed form.")
    if not facts.vanishes:
        return _sinusoid_sentence(facts)
    return (f"The diagnosis error decays at rate {facts.rate} after a constant fault, and its "
            f"steady amplitude {facts.sinusoid_amplitude} under a sinusoidal fault vanishes.")


def fdd_detail(facts: FddFacts) -> str:
    """The ledger's detail text of C4.fdd."""
    return (
        f"from (4.2), (4.27), (4.28): {facts.ode}; r(t) = {facts.solution} (r(0) = 0, "
        f"verified); diagnosis u_hat = {facts.diagnosis}, error e_u = u_hat - T_act obeys "
        f"{facts.error_ode}. Constant fault Delta_T = T_cmd - T_act from t_0: e_u = "
        f"{facts.step_error}, exponential at rate {facts.rate} as claimed (an outage, a fixed "
        f"degradation). In general |e_u(t)| <= |e_u(t_0)| exp(-a(t-t_0)) + sup|dDelta_T/dt|/a "
        f"(1 - exp(-a(t-t_0))). {_sinusoid_sentence(facts)}")


@check("C4.fdd")
def fdd(ctx: CheckContext) -> Finding:
    facts = fdd_facts()
    return Finding(facts.value, fdd_status(facts), METHOD_FDD, fdd_detail(facts), evidence="proved",
                   reason=fdd_reason(facts))


# --- C4.tyre_consistency ----------------------------------------------------------------

@dataclass(frozen=True)
class TyreConsistencyFacts:
    r"""The Magic Formula's cornering stiffness (4.5) against the seed's :math:`C_f = C_r`.

    :math:`\partial f_y/\partial\alpha|_0 = B_yC_yD_y` times the unit scale of the
    tyre-unit reading; with it the β coefficient of (4.26) would be :math:`-4C/(mV)`.

    Attributes
    ----------
    tyre_units, other_units :
        The interpretation's reading of the tyre data and the other one.
    stiffness :
        The exact slope under ``tyre_units`` (sympy); ``value`` as a float.
    other_stiffness :
        The slope under ``other_units``.
    printed :
        The seed's :math:`C_f = C_r` (8741).
    agrees :
        Whether the slope agrees with it to half a unit.
    a_beta :
        :math:`-4C/(mV)` at V = 30 with the Magic Formula stiffness.
    """

    tyre_units: str
    other_units: str
    stiffness: sp.Expr
    other_stiffness: float
    printed: str
    agrees: bool
    a_beta: float

    @property
    def per_wheel(self) -> float:
        return float(self.stiffness)

    @property
    def ratio(self) -> float:
        return self.per_wheel / float(self.printed)

    @property
    def value(self) -> dict:
        return {"mf_cornering_stiffness_per_wheel": self.per_wheel, "ratio_to_seed": self.ratio}


def tyre_consistency_facts(tyre_units: str = "percent_degree") -> TyreConsistencyFacts:
    """Slope of (4.5) at zero under both readings of the seed's tyre data."""
    other = "ratio_radian" if tyre_units == "percent_degree" else "percent_degree"
    printed = CLAIMS["C4.tyre_consistency"].printed
    stiffness = cornering_stiffness(tyre_units)
    value = float(stiffness)
    p, s = yaw_parameters(), yaw_symbols()
    return TyreConsistencyFacts(tyre_units, other, stiffness, float(cornering_stiffness(other)),
                                printed, agrees(value, printed),
                                -4 * value / float(p[s["m"]] * 30))


def tyre_consistency_status(facts: TyreConsistencyFacts) -> str:
    """``reproduced`` when the Magic Formula stiffness agrees with the seed's."""
    return "reproduced" if facts.agrees else "differs"


def tyre_consistency_reason(facts: TyreConsistencyFacts) -> str:
    """Why the verdict: the Magic Formula's slope at zero against the seed's Cf = Cr."""
    value, printed = facts.per_wheel, facts.printed
    return (f"The Magic Formula's cornering stiffness dfy/dalpha at 0 = {value:.6g} N/rad per "
            f"wheel under {facts.tyre_units} {'agrees with' if facts.agrees else 'differs from'}"
            f" the seed's Cf = Cr = {printed} +/-{half_unit(printed):g} "
            f"({deviation(value, printed)}, ratio {facts.ratio:.4f}).")


def tyre_consistency_detail(facts: TyreConsistencyFacts) -> str:
    """The ledger's detail text of C4.tyre_consistency."""
    value, printed, alt = facts.per_wheel, facts.printed, facts.other_stiffness
    return (
        f"dfy/dalpha at 0 = B_y C_y D_y x (unit scale) = {facts.stiffness} = "
        f"{value:.6g} N/rad per wheel under {facts.tyre_units} ({deviation(value, printed)} "
        f"against {printed} +/-{half_unit(printed):g}, ratio {facts.ratio:.4f}); under "
        f"{facts.other_units} {alt:.6g} N/rad (ratio {alt / float(printed):.4f}). Neither "
        f"reading of the seed's Magic Formula data gives its Cf = Cr. With the MF stiffness the "
        f"beta coefficient of (4.26) at V = 30 would be -4C/(mV) = {facts.a_beta:.4g}, not "
        f"-0.90.")


@check("C4.tyre_consistency")
def tyre_consistency(ctx: CheckContext) -> Finding:
    facts = tyre_consistency_facts(ctx.interpretation["yaw"]["tyre_units"])
    return Finding(facts.value, tyre_consistency_status(facts), METHOD_TYRE,
                   tyre_consistency_detail(facts), evidence="computed",
                   reason=tyre_consistency_reason(facts))
