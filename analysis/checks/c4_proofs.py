"""Ledger checks of the chapter-4 derivations: C4.reldeg, C4.pinv, C4.sliding, C4.fdd,
C4.tyre_consistency (seed §4.2-4.3, eqs. (4.4)-(4.28))."""
from __future__ import annotations

import numpy as np
import sympy as sp

from vehicle_workbench.analysis.ledger._claims import CLAIMS
from vehicle_workbench.analysis.ledger._registry import CheckContext, Finding, check
from vehicle_workbench.analysis.ledger._tolerance import agrees, deviation, half_unit
from vehicle_workbench.proofs.yaw.fdd_observer import residual_derivation
from vehicle_workbench.proofs.yaw.magic_formula import cornering_stiffness, peak_slip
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


def _options(ctx: CheckContext) -> tuple[str, str]:
    yaw = ctx.interpretation["yaw"]
    return yaw["tyre_units"], yaw["mz_form"]


@check("C4.reldeg")
def reldeg(ctx: CheckContext) -> Finding:
    units, mz = _options(ctx)
    rd = relative_degree(units, mz)
    zeros = gain_zero_set(units, mz)
    jumps = slip_switch_smoothness()
    no_u = all(r == 0 for r in rd.residuals["gamma_dot_u"])
    value = "0" if no_u else str(rd.residuals["gamma_dot_u"])
    lam_lo, lam_hi = zeros.peak.enclosure
    g_ref = ", ".join(f"{(lo + hi) / 2:.4f}" for lo, hi in rd.residuals["G_at_reference"])
    c1 = all(jumps[k] == 0 for k in ("lambda", "d/dV", "d/domega"))
    other = relative_degree(units, "printed" if mz == "physical" else "physical")
    at_edge = {rd.model.delta: ENVELOPE.delta} | dict(yaw_parameters())
    change = max(abs(float((o.subs(at_edge) - m.subs(at_edge)) / m.subs(at_edge)))
                 for m, o in zip(rd.lever, other.lever))
    if not rd.proved:
        status = "differs"
    elif zeros.in_envelope and zeros.zero_proved:
        status = "gap"
    else:
        status = "reproduced"
    where = (f"|lambda_i| = lambda* in [{lam_lo:.12f}, {lam_hi:.12f}] (inside the envelope's "
             f"+/-{ENVELOPE.slip:g}); proved by sign changes of every g_i across it at V = 30 "
             f"(IVT, arb): each g_i vanishes where its wheel sits at peak slip, and G(x) = 0 "
             f"when all four do, so the relative degree is not defined there"
             if zeros.in_envelope else
             f"lambda* = {lam_lo:.6g} lies outside the physical slip range, so G never "
             f"vanishes in the envelope")
    detail = (
        f"{units}/{mz}: d(gamma_dot)/dT_i = {rd.residuals['gamma_dot_u']} (gamma_dot has no "
        f"u); d g_i/dT_j = 0 for all i, j (gamma_ddot = phi + G u exactly); g_i = -(dMz_i/dfx_i)"
        f" fx'(lambda_i) (dlambda_i/domega_i)/(Jv Jw) with levers {rd.lever} (|lever| >= "
        f"{min(zeros.lever_lower_bound):.4f} for |delta| <= {ENVELOPE.delta:g}; first zero at "
        f"|delta| = {zeros.lever_zero_delta} = {float(zeros.lever_zero_delta):.4f} rad) and "
        f"dlambda/domega < 0 on both branches ({zeros.sensitivity_negative}). G at x(0) = "
        f"[{g_ref}] 1/(s^2 N m) (rigorous, nonzero). Zero set of G: {where}. Slip switch "
        f"V = Rw omega: lambda is C1 ({'jumps of lambda and its gradient are 0' if c1 else 'NOT'}"
        f"), not C2 (d2lambda/domega2 jumps by {jumps['d2/domega2']}), so phi and G are "
        f"continuous there but not differentiable. mz_form sensitivity: the other form "
        f"changes the front levers to {other.lever[:2]}, i.e. g_1, g_2 by up to "
        f"{100 * change:.1f}% at |delta| = {ENVELOPE.delta:g} (rear wheels unchanged).")
    return Finding(value, status,
                   "structural derivation with abstract tyre forces (sympy); zero set: arb "
                   "enclosure of the peak slip + sign brackets (rigorous)", detail,
                   _gain_figure(ctx, units, mz))


def _gain_figure(ctx: CheckContext, units: str, mz: str) -> list[str]:
    if ctx.report_dir is None:
        return []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from vehicle_workbench.proofs.yaw.model import wheel_speed

    fns = yaw_functions(units, mz)
    slips = np.linspace(-0.3, 0.3, 601)
    R_w = float(yaw_parameters()[yaw_symbols()["R_w"]])
    g = np.array([fns.G([30.0, 0.0, 0.0] + [float(wheel_speed(30.0, lam, R_w))] * 4, 0.0)
                  for lam in slips])
    fig, ax = plt.subplots(figsize=(7, 3.4))
    for i in range(4):
        ax.plot(slips, g[:, i], label=f"g_{i + 1}")
    lam = peak_slip(units).value
    if lam < 1:
        for sign in (1, -1):
            ax.axvline(sign * lam, color="k", lw=0.7, ls=":")
    return _finish(ctx, fig, ax, "c4_gain_zero_set",
                   "slip ratio of every wheel (V = 30 m/s, beta = gamma = delta = 0)",
                   "g_i [1/(s^2 N m)]", f"G(x) of (4.10), {units}: zeros at the peak slip")


def _finish(ctx: CheckContext, fig, ax, name: str, xlabel: str, ylabel: str, title: str
            ) -> list[str]:
    """Zero line, labels, legend; save as ``name`` in the report (or just close)."""
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    path = ctx.save_figure(fig, name)
    return [path] if path else []


@check("C4.pinv")
def pinv(ctx: CheckContext) -> Finding:
    units, mz = _options(ctx)
    failures = []
    for healthy in all_splits():
        proof = pinv_proof(healthy)
        for key, residual in proof.items():
            if key == "gram":
                continue
            if not (residual == 0 or (isinstance(residual, sp.MatrixBase)
                                      and residual.is_zero_matrix)):
                failures.append((healthy, key, residual))
    zeros = gain_zero_set(units, mz)
    value = "0" if not failures else str(failures[0][2])
    status = "reproduced" if not failures else "contradicted"
    rank_loss = (f"G_H = 0 (rank 0: G_H G_H^T = sum g_i^2 = 0 and (4.24) divides by zero) "
                 f"exactly when every healthy wheel is at peak slip |lambda| = "
                 f"{zeros.peak.value:.6f}, which the envelope contains: for k = 1 (three faults) "
                 f"this is a surface, near which |u_H| = |...|/|g_h| grows without bound"
                 if zeros.in_envelope else
                 "G_H never vanishes in the envelope under these tyre units")
    return Finding(value, status, "symbolic identity (sympy) for all 15 splits with k >= 1",
                   f"G_H G_H^+ - 1 = 0 and the four Penrose conditions hold for every split "
                   f"wherever G_H != 0 ({len(failures)} failures). {rank_loss}.")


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


@check("C4.sliding")
def sliding(ctx: CheckContext) -> Finding:
    units, mz = _options(ctx)
    rho = float(ctx.interpretation["yaw"]["rho"])
    gains = seed_gains()
    eta, eps = gains["eta"], gains["epsilon"]
    proof = sliding_proof()
    closed = all(rsmc_law(h).closed_loop == 0 for h in all_splits())
    fns = yaw_functions(units, mz)
    evals = [evaluate_case(c, fns) for c in _sample(fns, rho, SAMPLE_SIZE, SAMPLE_SEED)]
    worst = min(ev.margin for ev in evals)
    sampled_ok = all(ev.margin >= -ev.tolerance for ev in evals)
    s_star, theta_star, m_star = in_layer_counterexample(rho, eta, eps)
    replay = evaluate_case(_sample(fns, rho, 1, SAMPLE_SEED, theta=(theta_star, theta_star),
                                   sigma=(abs(s_star), abs(s_star)), sign=np.sign(s_star))[0],
                           fns)
    inside_fails = m_star < 0 and replay.margin < -replay.tolerance
    if not (proof.proved and closed and sampled_ok):
        status = "contradicted"
    elif inside_fails:
        status = "gap"
    else:
        status = "reproduced"
    bound = float(proof.ultimate_bound.subs(law_symbols()["rho"], rho).subs(yaw_parameters()))
    detail = (
        f"closed loop sigma_dot = Delta - (rho+eta) sat(sigma/eps), Delta = G_F dU_F + d, for "
        f"all 15 splits ({'proved' if closed else 'FAILED'}); outside the layer "
        f"(|sigma| >= eps) -eta|sigma| - sigma sigma_dot = {proof.outside_margin} >= 0 with "
        f"sigma = +/-eps(1+q), Delta = +/-(rho - r) ({'proved' if proof.proved else 'FAILED'}), "
        f"and for the sgn law as printed for every sigma != 0. Sampled: {SAMPLE_SIZE} states "
        f"of the envelope (seed {SAMPLE_SEED}), |Delta| <= rho = {rho:g}, |sigma| in "
        f"[eps, 100 eps], generated phi, G and law: worst margin {worst:.4g} "
        f"({'no' if sampled_ok else 'SOME'} violation beyond rounding). Inside the layer, the "
        f"sat law gives sigma_dot = Delta - (rho+eta) sigma/eps and (4.25) fails: minimum "
        f"margin {m_star:.4g} at sigma = {s_star:g} eps, Delta = {theta_star:g} rho "
        f"(replayed on a full state: margin {replay.margin:.4g}); only sigma sigma_dot <= "
        f"|sigma|(rho - (rho+eta)|sigma|/eps) holds (proved), so the layer is positively "
        f"invariant, reached within (|sigma(0)| - eps)/eta, and |sigma| <= rho eps/(rho+eta) = "
        f"{bound:.4g} is attractive; sigma = 0 is not reached, unlike the seed's 'reach the "
        f"sliding surface ... and remain there'.")
    return Finding({"worst_margin": worst}, status,
                   f"symbolic substitution and sign argument (sympy) outside the layer; "
                   f"sampled: {SAMPLE_SIZE} deterministic states with the generated functions",
                   detail, _layer_figure(ctx, rho, eta, eps))


def _layer_figure(ctx: CheckContext, rho: float, eta: float, eps: float) -> list[str]:
    if ctx.report_dir is None:
        return []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = np.linspace(-3, 3, 1201)
    fig, ax = plt.subplots(figsize=(7, 3.4))
    for theta in (-1.0, 0.0, 1.0):
        sat_s = np.clip(s, -1, 1)
        sdot = theta * rho - (rho + eta) * sat_s
        ax.plot(s, -eta * np.abs(s * eps) - s * eps * sdot, label=f"Delta = {theta:g} rho")
    ax.axvspan(-1, 1, color="0.9", label="boundary layer")
    return _finish(ctx, fig, ax, "c4_sliding_margin", "sigma / eps",
                   "-eta|sigma| - sigma sigma_dot",
                   "(4.25) margin under the sat law: >= 0 outside the layer only")


@check("C4.fdd")
def fdd(ctx: CheckContext) -> Finding:
    der = residual_derivation()
    sym = der.symbols
    vanishes = sp.simplify(der.sinusoid_amplitude) == 0
    if not der.proved:
        status = "differs"
    elif not vanishes:
        status = "gap"
    else:
        status = "reproduced"
    return Finding(
        str(der.ode), status,
        "derivation and substitution of closed-form solutions (sympy)",
        f"from (4.2), (4.27), (4.28): {der.ode}; r(t) = {der.solution} (r(0) = 0, verified); "
        f"diagnosis u_hat = {der.diagnosis}, error e_u = u_hat - T_act obeys {der.error_ode}. "
        f"Constant fault Delta_T = T_cmd - T_act from t_0: e_u = {der.step_error}, exponential "
        f"at rate {sym['a']} as claimed (an outage, a fixed degradation). In general |e_u(t)| <= "
        f"|e_u(t_0)| exp(-a(t-t_0)) + sup|dDelta_T/dt|/a (1 - exp(-a(t-t_0))). The seed allows "
        f"time-varying faults (§4.2); for Delta_T = T_0 sin(Omega t) e_u keeps the amplitude "
        f"{der.sinusoid_amplitude} and does not converge to zero.")


@check("C4.tyre_consistency")
def tyre_consistency(ctx: CheckContext) -> Finding:
    units = ctx.interpretation["yaw"]["tyre_units"]
    other = "ratio_radian" if units == "percent_degree" else "percent_degree"
    printed = CLAIMS["C4.tyre_consistency"].printed
    value = float(cornering_stiffness(units))
    alt = float(cornering_stiffness(other))
    ok = agrees(value, printed)
    p, s = yaw_parameters(), yaw_symbols()
    a_beta = -4 * value / float(p[s["m"]] * 30)
    return Finding(
        {"mf_cornering_stiffness_per_wheel": value, "ratio_to_seed": value / float(printed)},
        "reproduced" if ok else "differs", "exact slope of (4.5) at alpha = 0 (sympy)",
        f"dfy/dalpha at 0 = B_y C_y D_y x (unit scale) = {cornering_stiffness(units)} = "
        f"{value:.6g} N/rad per wheel under {units} ({deviation(value, printed)} against "
        f"{printed} +/-{half_unit(printed):g}, ratio {value / float(printed):.4f}); under {other} "
        f"{alt:.6g} N/rad (ratio {alt / float(printed):.4f}). Neither reading of the seed's "
        f"Magic Formula data gives its Cf = Cr. With the MF stiffness the beta coefficient of "
        f"(4.26) at V = 30 would be -4C/(mV) = {a_beta:.4g}, not -0.90.")
