"""Ledger checks of the chapter-3 proofs: the SDC identity (3.4), M, M21, det(M12), the
δ = 0 construction, the slopes E_alpha, controllability over the envelope and
stabilizability (seed §3.3.2, Assumption 3.4)."""
from __future__ import annotations

import sympy as sp

from vehicle_workbench.analysis.braking.figures import envelope_figure
from vehicle_workbench.analysis.ledger._claims import CLAIMS
from vehicle_workbench.analysis.ledger._registry import CheckContext, Finding, check
from vehicle_workbench.proofs.braking.chord_slope import zero_set
from vehicle_workbench.proofs.braking.controllability import chapter3_symbolic, seed_bracket_delta0
from vehicle_workbench.proofs.braking.envelope import envelope_certificate, replay_counterexample
from vehicle_workbench.proofs.braking.friction import lambda_peak_v
from vehicle_workbench.proofs.braking.model import WHEELS, braking_model
from vehicle_workbench.proofs.braking.parameters import (
    braking_parameters,
    braking_symbols,
    initial_state,
)

OTHER_FORCE = {"chord": "secant", "secant": "chord"}
OTHER_FRICTION = {"lambda_v": "v", "v": "lambda_v"}


def _options(ctx: CheckContext) -> tuple[str, str]:
    b = ctx.interpretation["braking"]
    return b["friction_velocity"], b["sdc_force"]


def _parse(text: str, model) -> sp.Basic:
    names = {str(s): s for s in (*model.states, *model.E, *braking_symbols().values())}
    names["diag"] = sp.diag
    return sp.parse_expr(text, local_dict=names)


@check("C3.identity")
def identity(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    proofs = {f: chapter3_symbolic(friction, f).identity for f in ("chord", "secant")}
    mine = proofs[force]
    residual = mine.residual
    return Finding(
        str(residual), "reproduced" if residual == 0 else "differs",
        "symbolic identity (sympy): A1 e1 + b - f1 with abstract forces F0 + E e, "
        "cancel; per-wheel force identity F0 + E e = mu Fz (exp_moment rewritten, cancel); "
        "augmented pair A[e1; e8] = [f1; -k1 e8]",
        f"{force} factorisation, friction {friction}: structural residual "
        f"{list(mine.structural)}, force residuals {list(mine.force)}, augmented residual "
        f"{list(mine.augmented)}. The other factorisation ({OTHER_FORCE[force]}) gives "
        f"residual {proofs[OTHER_FORCE[force]].residual}. The chord slope is entire "
        f"(written with phi_0(x) = (e^x - 1)/x), so the identity holds on all of V_x > 0 "
        f"including e_alpha = 0.")


@check("C3.M.zero_block")
def zero_block(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    sym = chapter3_symbolic(friction, force)
    block = sym.structure.zero_block
    ok = block.is_zero_matrix
    return Finding(
        "0" if ok else str(block), "reproduced" if ok else "differs",
        "symbolic (sympy): M = [G1, (A1 G1)[:, T_f, T_rr, T_rl]] on abstract slopes",
        f"M[0:3, 0:4] = G1[0:3, :] = {block.tolist()}: G1 acts only on the delta and slip "
        f"rows. The same holds for the delta = 0 variant "
        f"({'zero' if sym.delta0.zero_block.is_zero_matrix else 'NOT zero'}), which only "
        f"changes column 5.")


@check("C3.M21")
def m21(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    model = braking_model(friction, force)
    derived = chapter3_symbolic(friction, force).structure.M21
    printed = _parse(CLAIMS["C3.M21"].printed, model)
    ok = (derived - printed).applyfunc(sp.cancel).is_zero_matrix
    text = (f"diag({', '.join(str(derived[i, i]) for i in range(4))})"
            if derived.is_diagonal() else str(derived))
    return Finding(
        text, "reproduced" if ok else "differs", "symbolic (sympy): M[3:7, 0:4] = G1[3:7, :]",
        f"derived M21 = {text}; printed {CLAIMS['C3.M21'].printed} "
        f"({'identical' if ok else 'different'}). Nonsingular for V_x > 0 (the seed's "
        f"'e1 != 0').")


@check("C3.detM12")
def det_m12(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    model = braking_model(friction, force)
    sym = chapter3_symbolic(friction, force)
    derived = sym.structure.det_M12
    printed = _parse(CLAIMS["C3.detM12"].printed, model)
    if sp.cancel(derived - printed) == 0:
        status, how = "reproduced", "identical, sign included"
    elif sp.cancel(derived + printed) == 0:
        status, how = "differs", "opposite sign"
    else:
        status, how = "differs", f"ratio {sp.cancel(derived / printed)}"
    dets = "; ".join(f"without the {k} column of A1 G1: {v}" for k, v in sym.determinants.items())
    slope = "chord slopes E_alpha" if force == "chord" else "secant slopes S_alpha = mu Fz/lambda"
    return Finding(
        str(derived), status, "symbolic (sympy): Berkowitz determinant of M12, factor",
        f"det(M12) = {derived} ({how} to the seed's readable form), with E1, E2, E3 the "
        f"{slope}. It vanishes at delta = 0 and wherever one slope vanishes "
        f"(C3.E_nonzero). The same block argument works for every choice of three "
        f"columns of A1 G1 (each M is block triangular): {dets}. The T_f-less choice "
        f"needs only E2 E3 cos(delta) != 0, so delta = 0 is not special.")


@check("C3.detM12.delta0")
def det_delta0(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    model = braking_model(friction, force)
    d0 = chapter3_symbolic(friction, force).delta0
    derived = d0.det_at_zero
    bracket = seed_bracket_delta0(friction, force)
    ratio = sp.cancel(derived / bracket)
    proportional = not ratio.has(*model.E, *model.states[4:])
    cert = envelope_certificate(friction, force)
    slope = zero_set(friction, force)
    locked_nonzero = slope.edges[1].sign is not None  # slope at lambda = 1, all speeds
    speed_ok = cert.delta0_speed_factor.certificate.sign is not None
    lam_star = braking_symbols()["lambda_star"]
    at_lock = sp.simplify(bracket.xreplace({model.states[4 + a]: 1 - lam_star
                                            for a in range(3)}))
    vanish = [str(e) for e in model.E if derived.has(e)]
    status = "reproduced" if proportional else "differs"
    zero_text = (f"{' or '.join(vanish)} vanishes, i.e. where lambda_rr or lambda_rl equals "
                 f"the slope zero lambda_0(V_x) of C3.E_nonzero (no wheel locked)"
                 if slope.has_zeros else f"never on the envelope ({' '.join(vanish)} > 0)")
    return Finding(
        str(derived), status,
        "symbolic (sympy): column 5 of M <- (A1^2 G1)[:, 0], delta = 0, Berkowitz, factor; "
        "arb branch and bound for the sign of the speed factor and of the slope at lambda = 1",
        f"derived det(M12) at delta = 0: {derived}. It contains only {', '.join(vanish)} and "
        f"a speed polynomial {d0.speed_factor} "
        f"({'proved > 0' if speed_ok else 'sign NOT proved'} on 0.5 <= V_x <= 35): no "
        f"(1 - lambda_alpha) terms and no E1. The seed's bracket (1-lambda_f)(1+Rw^2/Jw)E1^2 + "
        f"(1-lambda_rr)E1E2 + (1-lambda_rl)E1E3 is {'proportional' if proportional else 'not proportional'} "
        f"to it (their ratio depends on {sorted(map(str, ratio.free_symbols & set((*model.E, *model.states[4:]))))}). The seed's argument 'nonzero unless all wheels lock' fails "
        f"both ways: with every wheel locked (lambda = 1) the bracket is {at_lock} while the "
        f"derived det is nonzero (slope at lambda = 1 {'proved < 0' if locked_nonzero else 'not proved'} "
        f"for every speed); and the derived det is zero where {zero_text}. For delta != 0 the "
        f"same construction gives {d0.det_general}.")


def _root_text(z) -> str:
    return "; ".join(f"V_x = {r.speed:.6g}: lambda_0 in [{r.lo:.15f}, {r.hi:.15f}]"
                     f"{' (isolated in [0, 1])' if r.isolated else ''}" for r in z.roots)


@check("C3.E_nonzero")
def e_nonzero(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    z = zero_set(friction, force)
    other = zero_set(OTHER_FRICTION[friction], force)
    alt = zero_set(friction, OTHER_FORCE[force])
    peak = lambda_peak_v().xreplace(braking_parameters())
    if not z.has_zeros:
        value = {"lambda_zero": None}
        status = "reproduced"
        what = (f"the {force} slope per unit load is proved {'positive' if z.certificate.sign > 0 else 'negative'} "
                f"on all of [0, 1] x [0.5, 35] ({z.certificate.boxes} boxes)")
    else:
        at30 = next(r for r in z.roots if abs(r.speed - 30) < 1e-12)
        by_speed = {r.speed: r.mid for r in z.roots}
        value = {"lambda_zero": at30.mid, "lambda_zero_at_v_min": by_speed[0.5],
                 "lambda_zero_at_v_max": by_speed[35.0]}
        if z.v_critical is not None:
            value["v_critical"] = sum(z.v_critical) / 2
        status = "gap"
        cert = z.certificate
        what = (f"(lambda_zero is the zero at V_x = 30 m/s, the seed's initial speed.) "
                f"E_alpha = F_z,alpha D(lambda_alpha, V_x) and D vanishes: sign certificate over "
                f"[0, 1] x [0.5, 35] proves D > 0 / < 0 on {cert.certified_fraction:.6f} of the "
                f"box ({cert.boxes} boxes), D(0, V) > 0 > D(1, V) for every speed, and "
                f"dD/dlambda < 0 on every undecided box ({'proved' if z.decreasing else 'NOT proved'}), "
                f"so {'exactly one zero lambda_0(V_x) per speed' if z.one_root_per_speed else 'uniqueness not proved'}, "
                f"inside lambda in [{z.lambda_hull[0]:.6f}, {z.lambda_hull[1]:.6f}]. "
                f"Interval-Newton enclosures (50 digits): {_root_text(z)}. "
                + ("The zero set does not depend on the speed (e^(-c4 V) splits off). "
                   if z.v_independent else
                   f"The zero moves with speed and crosses lambda* = 0.15 at V_c in "
                   f"[{z.v_critical[0]:.12f}, {z.v_critical[1]:.12f}] m/s, where "
                   f"E_alpha(lambda*) = F_z dmu/dlambda(lambda*, V_c) = 0 exactly: the SDRE's "
                   f"target slip itself. ")
                + f"Cause: the friction peak is not lambda* (under v it is ln(c1c2/c3)/c2 = "
                f"{float(peak):.6f}), so mu(lambda) = mu(lambda*) again on the far side of it.")
    other_text = (f"friction {OTHER_FRICTION[friction]}: " + (_root_text(other) if other.has_zeros
                  else "no zero"))
    alt_text = (f"{OTHER_FORCE[force]} factorisation: "
                + ("no zero: the slope is proved of one sign on the envelope"
                   if not alt.has_zeros else _root_text(alt)))
    return Finding(
        value, status,
        "arb branch and bound (rigorous sign certificate of the slope over (lambda, V_x)) + "
        "interval Newton root enclosures + derivative sign for uniqueness",
        f"{force} factorisation, friction {friction}: {what} Other options: {other_text}; "
        f"{alt_text}.")


def _cex_text(cert) -> str:
    out = []
    for c in cert.counterexamples:
        st = ", ".join(f"{k}={v:.10g}" for k, v in c.as_floats().items())
        yaw = abs(float(c.state["gamma"]))
        odd = f" (a yaw rate of {yaw:.3g} rad/s: outside any physical manoeuvre)" if yaw > 1 else ""
        out.append(f"[{c.family}{odd}: {st}; uncontrollable eigenvalue {c.eigenvalue:.6g} "
                   f"({'stable: still stabilizable' if c.stabilizable else 'NOT stabilizable'}); "
                   f"replay max|w[A1 - sI, G1]| <= {c.residual:.2e} at 50 digits; {c.note}]")
    return " ".join(out)


@check("C3.controllable")
def controllable(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    cert = envelope_certificate(friction, force)
    alt = envelope_certificate(friction, OTHER_FORCE[force])
    by = {"chord": cert if force == "chord" else alt, "secant": cert if force == "secant" else alt}
    n = len(cert.counterexamples)
    value = {"fraction_certified": cert.fraction, "counterexamples": n,
             "fraction_certified_seed_M": cert.fraction_seed}
    if n:
        status = "gap"
    elif cert.fraction == 1.0:
        status = "reproduced"
    else:
        status = "not-checkable"
    req = "; ".join(f"M without the {k} column needs {', '.join(f'E{i + 1}' for i in sorted(v))} != 0"
                    for k, v in cert.requirements.items() if v is not None)
    figures = []
    if ctx.report_dir is not None:
        import matplotlib
        matplotlib.use("Agg")
        path = ctx.save_figure(envelope_figure(by["chord"], by["secant"]), "c3_envelope")
        figures = [path] if path else []
    sec, cho = by["secant"], by["chord"]
    e0 = initial_state()
    lam_star = float(braking_parameters()[braking_symbols()["lambda_star"]])
    lam0 = [lam_star + float(e) for e in e0[4:]]
    start = next((r for r in cert.slope.roots if r.speed == float(e0[0])), None)
    transient = ""
    if start is not None and all(min(l0, lam_star) < start.mid < max(l0, lam_star) for l0 in lam0):
        transient = (f" The seed's own run starts at V_x = {float(e0[0]):g} with every slip at "
                     f"{lam0[0]:g} and drives it to lambda* = {lam_star:g}: on the way each "
                     f"slip crosses the slope zero lambda_0(V_x) ({start.mid:.6f} at "
                     f"{float(e0[0]):g} m/s), and the three start equal, so the transient "
                     f"passes near the E1=E2=E3=0 family.")
    verdict = (
        f"Deploy the secant factorisation: its slope S/F_z = mu/lambda is proved in "
        f"[{sec.slope_range[0]:.4g}, {sec.slope_range[1]:.4g}] > 0 on the whole envelope, so "
        f"(A1, G1) is certified controllable everywhere (share {sec.fraction}, "
        f"{len(sec.counterexamples)} counterexamples), whereas the chord slope ranges over "
        f"[{cho.slope_range[0]:.4g}, {cho.slope_range[1]:.4g}] through 0 and leaves "
        f"{len(cho.counterexamples)} certified uncontrollable states"
        + (", one of them the braking target itself (all wheels at lambda*, straight, at V_c)"
           if any("V_c" in c.note for c in cho.counterexamples) else "") + ".")
    return Finding(
        value, status,
        "arb branch and bound per factor of the factored det(M12) of four block-triangular "
        "M-constructions (rigorous; volume of the certified set computed exactly from the "
        "proved boxes); PBH families solved symbolically, counterexample states with "
        "interval-Newton slope zeros, replayed at 50 digits",
        f"{force} factorisation, friction {friction}, envelope V_x in [0.5, 35], |delta| <= "
        f"0.2, lambda_alpha in [0, 1] (any V_y, gamma). Factors: {req}; sin(delta) = delta "
        f"sinc(delta) with sinc > 0 proved, so the seed's M certifies share "
        f"{cert.fraction_seed:.7f} (all three slopes nonzero, delta != 0; delta = 0 by the "
        f"delta = 0 construction, which needs E2 E3 != 0 and a speed polynomial proved "
        f"{'> 0' if cert.delta0_speed_factor.certificate.sign == 1 else 'of one sign' if cert.delta0_speed_factor.proved_nonzero else 'NOT of one sign'}); "
        f"all four constructions certify {cert.fraction:.9f}. Slope certificate: "
        f"{cert.slope.certificate.boxes} boxes; total {cert.boxes} boxes in "
        f"{cert.seconds:.1f} s. States where the seed's det(M12) = 0 but another M proves "
        f"controllability: {[{k: round(v, 9) if isinstance(v, float) else v for k, v in s.items()} for s in cert.det_zero_states]}. "
        f"Certified counterexamples ({n}): {_cex_text(cert) or 'none'}.{transient} {verdict}",
        figures)


@check("C3.stabilizable")
def stabilizable(ctx: CheckContext) -> Finding:
    friction, force = _options(ctx)
    bias = ctx.interpretation["braking"]["bias"]
    sym = chapter3_symbolic(friction, force)
    st = sym.stabilizability
    cert = envelope_certificate(friction, force)
    k1 = braking_symbols()["k_1"]
    block_ok = (st.last_row_B.is_zero_matrix and st.last_row_A[:, :7].is_zero_matrix
                and st.last_row_A[0, 7] == -k1 and st.k1_positive)
    b_ok = cert.bias_first_row.certificate.sign == -1
    observable = st.q_positive if bias == "cancel" else b_ok
    # the most telling failing state first: smallest yaw rate, then the SDRE's target
    failing = sorted((c for c in cert.counterexamples if not c.stabilizable),
                     key=lambda c: (abs(float(c.state["gamma"])), "V_c" not in c.note))
    if not (block_ok and observable):
        status = "differs"
        value = ("block structure of (A, B) not as claimed" if not block_ok
                 else "(A, Q^1/2) observability not proved")
    elif failing:
        c = failing[0]
        lam_star = float(braking_parameters()[braking_symbols()["lambda_star"]])
        lams = ", ".join(f"lambda_{w}={lam_star + float(c.state[f'e{5 + k}']):.12g}"
                         for k, w in enumerate(WHEELS))
        value = (f"(A1, G1) has the uncontrollable eigenvalue {c.eigenvalue:g} at V_x="
                 f"{float(c.state['V_x']):.12g}, V_y={float(c.state['V_y']):g}, gamma="
                 f"{float(c.state['gamma']):.12g}, delta={float(c.state['delta']):g}, {lams} "
                 f"({c.family}): not stabilizable")
        status = "gap"
    else:
        value, status = "0", "reproduced"
    obs = ("Q = diag(1e-5, 1e-2 x3, 1e6 x3) > 0, so Q^1/2 is invertible and (A1, Q^1/2) is "
           "observable" if bias == "cancel" else
           f"Q_aug = diag(Q, 0) is singular (the seed's reason does not apply); the only "
           f"candidate unobservable mode is e8, observable iff b != 0, and b_1 (V_x row) "
           f"< 0 is {'proved' if b_ok else 'NOT proved'} on the envelope")
    stable_cex = [c for c in cert.counterexamples if c.stabilizable]
    augmented = ""
    if failing:
        worst = max(replay_counterexample(friction, force, c.family, c.state, bias="augment")
                    for c in failing)
        augmented = (f"The augmented pair (bias = augment) keeps these modes: the left vector "
                     f"[w, w b/(e8 (k1 + s))] annihilates [A - sI, B] (replay <= {worst:.1e} "
                     f"at 50 digits).")
    return Finding(
        value, status,
        "symbolic block structure (PBH) + arb sign certificate of b_1; stabilizability at the "
        "certified uncontrollable states of C3.controllable from their exact eigenvalue",
        f"bias option {bias}: "
        + ("(A, B) = (A1, G1). " if bias == "cancel" else
           f"last row of A = {st.last_row_A.tolist()}, of B = {st.last_row_B.tolist()}, so "
           f"for Re s >= 0 rank[A - sI, B] = 1 + rank[A1 - sI, G1]: (A, B) is stabilizable "
           f"iff (A1, G1) is ({'proved' if block_ok else 'NOT proved'}). ")
        + f"{obs}. The implication holds, but its premise fails on the envelope "
        f"({len(cert.counterexamples)} uncontrollable states, C3.controllable): "
        f"{len(stable_cex)} of them have a stable uncontrollable mode (still stabilizable), "
        f"{len(failing)} have the eigenvalue 0 (not stabilizable). {augmented} Factorisation "
        f"{force}, friction {friction}.")
