"""The C3.sim.*, C3.J, C3.J.order and C3.coupled claims as functions of a configuration.

Each ``claim_*`` takes a :class:`sim.braking.closed_loop.BrakingConfig` and returns the
:class:`analysis.ledger.Finding`; the ledger checks (:mod:`analysis.checks.c3_sim`)
call them with the interpretation's configuration, the convergence study and the
notebook's interpretations table with others.  Statuses follow the criteria of
:data:`analysis.braking.sim_runs.CRITERIA`, fixed before any run was looked at; every
measure is over the whole run (to V_x < 0.5 m/s) unless a detail says otherwise.  A
claim whose runs did not end normally is ``differs`` and names the recorded stop.
"""
from __future__ import annotations

import numpy as np

from vehicle_workbench.analysis.braking.sim_runs import (
    CRITERIA,
    braking_run,
    common,
    first_exit,
    hold_study,
    layer_radius,
    q_distance,
    refined,
    rms,
    settle_index,
    three_runs,
    window_note,
)
from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import Finding, agrees, deviation
from vehicle_workbench.proofs.braking.friction import v_critical
from vehicle_workbench.proofs.braking.ismc_reaching import COUPLING, seed_premises
from vehicle_workbench.proofs.braking.parameters import braking_parameters
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig, weights
from vehicle_workbench.sim.braking.scenarios import CASES

__all__ = ["SIM_CLAIMS", "claim_vx_to_zero", "claim_sdre1_lateral", "claim_sdre1_lambda_rl",
           "claim_in_layer", "claim_eps_trend", "claim_trl_actual", "claim_deltaS", "claim_J",
           "claim_J_order", "claim_coupled"]

METHOD = ("simulation (sampled evidence): 1 kHz held SDRE (warm-started Newton-Kleinman, "
          "verified) / ISMC, plant by Dormand-Prince 5(4) inside each hold (rtol {rtol:g}, "
          "max step {max_step:g} s), generated from the proved model")
SHORT = {"SDRE0": "SDRE0", "SDRE1": "SDRE1", "SDRE+ISMC": "ISMC"}
OTHER_FORCE = {"chord": "secant", "secant": "chord"}


def _method(config: BrakingConfig, extra: str = "") -> str:
    sat = ("; saturated actuators (|delta_S| <= 0.2 rad, 0 <= T <= 1.5 c1 Fz Rw)"
           if config.actuators == "saturated" else "")
    return METHOD.format(rtol=config.rtol, max_step=config.max_step) + sat + extra


def _failures(*runs) -> list[str]:
    return [f"{r.scenario.name} (eps {r.config.eps:g}, c {r.config.ds_coupling:g}) ended "
            f"{r.stop.describe()}" for r in runs if not r.stop.ok]


def _status(ok: bool, runs, alternative: str = "differs") -> tuple[str, str]:
    failed = _failures(*runs)
    if failed:
        return "differs", " FAILED RUNS: " + "; ".join(failed) + "."
    return ("reproduced" if ok else alternative), ""


def _reason(verdict: str, failed: str) -> str:
    """The reason of a status from :func:`_status`: the failed runs when there are any
    (they make it ``differs``), else ``verdict`` (the criterion applied to the computed
    quantity, in a sentence)."""
    return failed.strip() if failed else verdict


def _ratio(a: float, b: float) -> float:
    return a / b if b else float("inf")


def claim_vx_to_zero(config: BrakingConfig, convergence: bool = True) -> Finding:
    """Vx converges to zero in all three cases: every run reaches V_x < v_stop within
    the seed's 3 s horizon (Fig. 3.2(a) spans 0-3 s).  ``convergence`` adds the
    integration check of the three runs to the detail (three more runs; no effect on the
    status)."""
    runs = three_runs(config)
    value = {c: (r.t_stop if r.stop.kind == "v_stop" else None) for c, r in runs.items()}
    status, failed = _status(all(v is not None for v in value.values()), runs.values())
    short = [f"{c} ends {r.stop.kind} at t = {r.stop.t:.4f} s" for c, r in runs.items()
             if value[c] is None]
    verdict = ((f"Not every run reaches V_x < {config.v_stop:g} m/s within t_end = "
                f"{config.t_end:g} s: " + "; ".join(short) + ".") if short else
               (f"Every run reaches V_x < {config.v_stop:g} m/s within t_end = "
                f"{config.t_end:g} s: " + ", ".join(f"{c} at t = {r.stop.t:.4f} s"
                                                     for c, r in runs.items()) + "."))
    parts = [f"{c}: {r.stop.describe()}; Riccati: {r.care.full_solves} full solves, "
             f"{r.care.nk_solves} Newton-Kleinman steps, {r.care.fallbacks} fallbacks"
             + (f" (first at t = {r.fallback_times[0]:.3f} s: {r.care.fallback_log[0][1]})"
                if r.fallback_times else "")
             + f", closed-loop abscissa max {np.nanmax(r.abscissa):.3g}"
             for c, r in runs.items()]
    return Finding(value, status, _method(config),
                   "; ".join(parts) + "." + failed + " " + _factorisation_note(config)
                   + (" " + _convergence_note(config) if convergence else ""), evidence="simulated",
                   reason=_reason(verdict, failed))


def _convergence_note(config: BrakingConfig) -> str:
    """The three runs again with the maximal step inside the hold halved and rtol / 100."""
    out = []
    for case, a in three_runs(config).items():
        b = braking_run(case, refined(config))
        n = common(a, b)
        dx = np.abs(a.x[:n] - b.x[:n]).max(axis=1) if n else np.zeros(1)
        text = (f"{case}: J {a.J_cmd:.9g} vs {b.J_cmd:.9g}, stop {a.t_stop:.6f} vs "
                f"{b.t_stop:.6f} s, max |de1| {dx.max():.2g}")
        radius = layer_radius(a) if CASES[case].ismc else np.zeros(0)
        if radius.size and (radius > 1).any():
            k = int(np.argmax(radius > 1))
            text += (f" (before its held-layer radius exceeds 1 at t = {a.t[k]:.3f} s: "
                     f"{dx[:k].max():.2g}; after it the 1 kHz loop amplifies any difference)")
        out.append(text)
    return ("Integration check (max step halved, rtol / 100): " + "; ".join(out) + ".")


def _factorisation_note(config: BrakingConfig) -> str:
    """What the SDRE met near V_c (all slips at lambda*: chord pair not stabilizable)
    under this and under the other factorisation."""
    vc = float(v_critical().xreplace(braking_parameters()))
    out = []
    for force in (config.sdc_force, OTHER_FORCE[config.sdc_force]):
        for case in ("SDRE0", "SDRE1"):
            r = braking_run(case, config.with_(sdc_force=force))
            if len(r.t) == 0 or r.x[:, 0].min() > vc:
                out.append(f"{force} {case}: never reaches V_c")
                continue
            k = int(np.argmin(np.abs(r.x[:, 0] - vc)))
            out.append(f"{force} {case}: at V_x = {r.x[k, 0]:.3f} (t = {r.t[k]:.3f}) slips "
                       f"{np.array2string(r.x[k, 4:], precision=5)}, delta {r.x[k, 3]:.3g}, "
                       f"abscissa {r.abscissa[k]:.3g}, ||P||_F {r.P_norm[k]:.3g} (run max "
                       f"{np.nanmax(r.P_norm):.3g}), {r.care.fallbacks} fallbacks, "
                       f"ends {r.stop.kind} at {r.t_stop:.4f} s")
    return (f"Near V_c = {vc:.5f} m/s (where the chord pair loses stabilizability with "
            f"every slip at lambda* and delta = gamma = 0): " + "; ".join(out) + ".")


def claim_sdre1_lateral(config: BrakingConfig) -> Finding:
    """SDRE1's V_y, gamma, delta much larger: max|.| of SDRE1 at least CRITERIA
    ['much_larger'] times that of SDRE0 and of SDRE+ISMC, for each of the three."""
    runs = three_runs(config)
    value, ratios = {}, []
    for name, col in (("vy", 1), ("gamma", 2), ("delta", 3)):
        peak = {c: float(np.max(np.abs(r.x[:, col]))) for c, r in runs.items()}
        for c, v in peak.items():
            value[f"max_{name}_{SHORT[c]}"] = v
        ratios += [(name, other, _ratio(peak["SDRE1"], peak[other]))
                   for other in ("SDRE0", "SDRE+ISMC")]
    ok = all(q >= CRITERIA["much_larger"] for *_, q in ratios)
    status, failed = _status(ok, runs.values())
    verdict = (f"criterion: 'much larger' = ratio of maxima >= {CRITERIA['much_larger']:g}; "
               + ", ".join(f"max|{n}| SDRE1/{o} = {q:.3g}" for n, o, q in ratios) + ".")
    missed = [r for r in ratios if not r[2] >= CRITERIA["much_larger"]]
    n, o, q = min(missed or ratios, key=lambda r: r[2])
    smallest = f" The smallest, max|{n}| SDRE1/{o} = {q:.3g}, {'meets' if ok else 'misses'} it."
    return Finding(value, status, _method(config), verdict + failed, evidence="simulated",
                   reason=_reason(verdict + smallest, failed))


def claim_sdre1_lambda_rl(config: BrakingConfig) -> Finding:
    """lambda_rl -> lambda* not achieved for SDRE1: after SDRE0's e7 has settled, SDRE1's
    RMS e7 is at least CRITERIA['not_achieved'] times SDRE0's and SDRE+ISMC's.  If SDRE0
    never settles (or a run ends before), the window is the whole run."""
    runs = three_runs(config)
    k0 = settle_index(runs["SDRE0"])
    settled = k0 < min(len(r.t) for r in runs.values())
    k0 = k0 if settled else 0
    t0 = float(runs["SDRE0"].t[k0]) if len(runs["SDRE0"].t) else 0.0
    err = {c: rms(r.x[k0:, 6]) for c, r in runs.items()}
    value = {"rms_err_SDRE1": err["SDRE1"], "rms_err_ISMC": err["SDRE+ISMC"],
             "rms_err_SDRE0": err["SDRE0"], "window_start_s": t0}
    ok = all(err["SDRE1"] >= CRITERIA["not_achieved"] * err[c] for c in ("SDRE0", "SDRE+ISMC"))
    status, failed = _status(ok, runs.values())
    ismc = runs["SDRE+ISMC"]
    k1 = first_exit(ismc)
    pre = (f" Before the ISMC run leaves its layer (t < {ismc.t[k1]:.3f} s) its RMS e7 is "
           f"{rms(ismc.x[k0:k1, 6]):.3g}." if k1 is not None and k1 > k0 else "")
    e7 = runs["SDRE1"].x[k0:, 6]
    freq = _dominant_frequency(e7 - e7.mean(), config.hold) if e7.size else float("nan")
    window = (f"from SDRE0's e7 settling (within {CRITERIA['settle']:.0%} of |e7(0)|) at "
              f"t = {t0:.3f} s" if settled else
              f"SDRE0's e7 never settles within {CRITERIA['settle']:.0%} of |e7(0)|: the whole run")
    below = [SHORT[c] for c in ("SDRE0", "SDRE+ISMC")
             if not err["SDRE1"] >= CRITERIA["not_achieved"] * err[c]]
    verdict = (f"From t = {t0:.3f} s ({'SDRE0' if settled else 'the whole run: SDRE0'}'s e7 "
               f"{'settled' if settled else 'never settles'}) to each run's end, SDRE1's RMS e7 "
               f"is {_ratio(err['SDRE1'], err['SDRE0']):.3g} x SDRE0's and "
               f"{_ratio(err['SDRE1'], err['SDRE+ISMC']):.3g} x ISMC's: "
               + (f"below the criterion's {CRITERIA['not_achieved']:g} x for "
                  + " and ".join(below) if below else
                  f"at least the criterion's {CRITERIA['not_achieved']:g} x both") + ".")
    return Finding(value, status, _method(config),
                   f"window: {window} to each run's end; criterion: SDRE1's RMS e7 "
                   f">= {CRITERIA['not_achieved']:g} x the others'. Ratios SDRE1/SDRE0 = "
                   f"{_ratio(err['SDRE1'], err['SDRE0']):.3g}, SDRE1/ISMC = "
                   f"{_ratio(err['SDRE1'], err['SDRE+ISMC']):.3g}; SDRE1's mean e7 "
                   f"{np.mean(e7) if e7.size else float('nan'):.4g}; the dominant frequency of "
                   f"its oscillation is {freq:.3g} rad/s (d: 20 rad/s)." + pre + failed,
                   evidence="simulated", reason=_reason(verdict, failed))


def _dominant_frequency(signal: np.ndarray, h: float) -> float:
    if signal.size < 4:
        return float("nan")
    spec = np.abs(np.fft.rfft(signal * np.hanning(signal.size)))
    freqs = 2 * np.pi * np.fft.rfftfreq(signal.size, h)
    return float(freqs[1 + np.argmax(spec[1:])])


def claim_in_layer(config: BrakingConfig) -> Finding:
    """All sliding variables within the boundary layer: max_t ||w(t_k)||/eps <= 1 at every
    controller tick of the SDRE+ISMC run."""
    ismc = three_runs(config)["SDRE+ISMC"]
    ratio = np.linalg.norm(ismc.w, axis=1) / config.eps
    k = first_exit(ismc)
    radius = layer_radius(ismc)
    unstable = np.nonzero(radius > 1)[0]
    # the exit is an event at a tick of the chattering loop: it moves by a few ticks
    # (ms) under any perturbation of the run (another BLAS kernel, step or CARE
    # backend), so its time is given to 10 ms, its speed to 0.1 m/s, the share to 0.01
    value = {"max_w_over_eps": float(ratio.max()) if ratio.size else float("nan"),
             "first_exit_s": None if k is None else round(float(ismc.t[k]), 2),
             "share_of_ticks_in_layer": round(float(np.mean(ratio <= 1)), 2)
             if ratio.size else 0.0}
    status, failed = _status(k is None, [ismc])
    criterion = f"||(Ds G1)' sigma|| <= eps = {config.eps:g} at every tick"
    note = window_note(ismc)
    verdict = (f"{criterion} holds: max ||w||/eps over the {len(ratio)} ticks is "
               f"{ratio.max() if ratio.size else float('nan'):.3g}." if k is None else
               f"The criterion {criterion} fails: {note}.")
    why = ""
    if k is not None:
        why = (f" {note}. The held-layer map's radius first exceeds 1 at t = "
               f"{ismc.t[unstable[0]]:.3f} s (V_x = {ismc.x[unstable[0], 0]:.3f} m/s)"
               if unstable.size else f" {note}")
        why += (f"; max ||w||/eps before the exit {ratio[:k].max():.3g}, after it "
                f"{ratio[k:].max():.3g}. Inside the layer u1 = -rho w/eps is a gain rho/eps "
                f"on w, and with G1 ~ 1/V_x the 1 ms hold makes the discrete layer loop "
                f"unstable at low speed; the seed does not say how it sampled the "
                f"controller." if unstable.size else ".")
        study = hold_study(config)
        value["hold_study"] = {"holds_s": list(study.holds),
                               "exit_speed": [round(v, 1) for v in study.exit_speed],
                               "exponent": round(study.exponent, 1)}
        why += (" Hold study (the same run with shorter holds): the layer is left at V_x = "
                + ", ".join(f"{v:.1f} m/s (h = {h * 1e3:g} ms)"
                            for h, v in zip(study.holds, study.exit_speed))
                + f", an exit speed proportional to h^{study.exponent:.1f} (the held-layer "
                  "map predicts h^0.5): the loss shrinks with the hold, so it is the "
                  "sampling's, not the continuous-time law's.")
    return Finding(value, status, _method(config),
                   f"criterion: ||(Ds G1)' sigma|| <= eps = {config.eps:g} at every tick "
                   f"({len(ratio)} ticks, sigma(0) = 0 so there is no reaching phase)." + why
                   + failed, evidence="simulated", reason=_reason(verdict, failed))


def claim_eps_trend(config: BrakingConfig) -> Finding:
    """The smaller eps, the closer SDRE+ISMC is to SDRE0: the Q-weighted RMS state distance
    (:func:`analysis.braking.sim_runs.q_distance`) decreases strictly at each halving of eps
    over CRITERIA['eps_factors'] x eps."""
    sdre0 = braking_run("SDRE0", config)
    eps = [f * config.eps for f in CRITERIA["eps_factors"]]
    runs = [braking_run("SDRE+ISMC", config.with_(eps=e)) for e in eps]
    dist = [q_distance(r, sdre0) for r in runs]
    ok = all(b < a for a, b in zip(dist, dist[1:]))
    status, failed = _status(ok, [sdre0, *runs])
    exits = [first_exit(r) for r in runs]
    n_pre = min([common(r, sdre0) if k is None else k for r, k in zip(runs, exits)])
    pre = [q_distance(r, sdre0, n_pre) for r in runs]
    verdict = (f"The distance to SDRE0 {'decreases' if ok else 'does not decrease'} strictly as "
               f"eps halves (the criterion): "
               + ", ".join(f"{d:.4g} at eps {e:g}" for e, d in zip(eps, dist)) + ".")
    return Finding(
        {"eps": eps, "distance": dist}, status, _method(config),
        "distance = RMS over the common run of sqrt(de' Q de), de = e1(ISMC) - e1(SDRE0); "
        "criterion: strictly decreasing as eps halves. "
        + "; ".join(f"eps {e:g}: distance {d:.4g}, "
                    + ("stays in the layer" if k is None
                       else f"leaves the layer at t = {r.t[k]:.3f} s")
                    for e, d, r, k in zip(eps, dist, runs, exits))
        + f". Over the first {n_pre * config.hold:.3f} s (before any of these runs leaves "
        f"its layer) the distances are {', '.join(f'{d:.4g}' for d in pre)} "
        f"({'decreasing' if all(b < a for a, b in zip(pre, pre[1:])) else 'not decreasing'})."
        + failed, evidence="simulated", reason=_reason(verdict, failed))


def claim_trl_actual(config: BrakingConfig) -> Finding:
    """The actual Trl of SDRE+ISMC approximates SDRE0's: RMS of the difference at most
    CRITERIA['approximates'] of the RMS of SDRE0's Trl (over the common run)."""
    runs = three_runs(config)
    ref, ismc, sdre1 = runs["SDRE0"], runs["SDRE+ISMC"], runs["SDRE1"]
    n, n1 = common(ref, ismc), common(ref, sdre1)
    diff = rms(ismc.u_actual[:n, 3] - ref.u_actual[:n, 3])
    scale = rms(ref.u_actual[:n, 3])
    diff1 = rms(sdre1.u_actual[:n1, 3] - ref.u_actual[:n1, 3])
    k = first_exit(ismc)
    m = n if k is None else min(k, n)
    pre = rms(ismc.u_actual[:m, 3] - ref.u_actual[:m, 3])
    value = {"rms_diff_Nm": diff, "rms_Trl_SDRE0_Nm": scale, "rms_diff_SDRE1_Nm": diff1}
    status, failed = _status(diff <= CRITERIA["approximates"] * scale, runs.values())
    cmd = (float(np.mean(ismc.u[:n, 3])), float(np.mean(sdre1.u[:n, 3])))
    verdict = (f"criterion: RMS(Trl_actual,ISMC - Trl_SDRE0) <= {CRITERIA['approximates']:.0%} "
               f"of RMS(Trl_SDRE0) = {scale:.4g} N m, over the common {n * config.hold:.3f} s; "
               f"found {diff:.4g} N m ({_ratio(diff, scale):.1%})")
    return Finding(
        value, status, _method(config),
        verdict + "; SDRE1's actual Trl differs by "
        f"{diff1:.4g} N m; before the ISMC run leaves its layer ({m * config.hold:.3f} s) "
        f"the difference is {pre:.4g} N m ({_ratio(pre, rms(ref.u_actual[:m, 3])):.1%}). "
        f"Mean commanded Trl: ISMC {cmd[0]:.4g}, SDRE1 {cmd[1]:.4g} N m (the seed: ISMC a "
        f"little larger)." + failed, evidence="simulated", reason=_reason(verdict + ".", failed))


def claim_deltaS(config: BrakingConfig) -> Finding:
    """delta_S of SDRE+ISMC much smaller than SDRE1's: max|delta_S| ratio >= CRITERIA
    ['much_larger']."""
    runs = three_runs(config)
    peak = {c: float(np.max(np.abs(r.u[:, 0]))) for c, r in runs.items()}
    value = {"max_dS_ISMC": peak["SDRE+ISMC"], "max_dS_SDRE1": peak["SDRE1"]}
    q = _ratio(peak["SDRE1"], peak["SDRE+ISMC"])
    status, failed = _status(q >= CRITERIA["much_larger"], runs.values())
    verdict = (f"criterion: max|delta_S| SDRE1 / ISMC >= {CRITERIA['much_larger']:g}; found "
               f"{q:.3g} (SDRE0: {peak['SDRE0']:.3g} rad).")
    return Finding(value, status, _method(config), verdict + failed, evidence="simulated",
                   reason=_reason(verdict, failed))


def claim_J(config: BrakingConfig) -> Finding:
    """The costs against the printed ones (half a unit of the last printed digit)."""
    runs = three_runs(config)
    printed = CLAIMS["C3.J"].printed
    value = {c: runs[c].J_cmd for c in printed}
    ok = all(agrees(value[c], printed[c]) for c in printed)
    status, failed = _status(ok, runs.values())
    off = [c for c in printed if not agrees(value[c], printed[c])]
    verdict = ((f"The commanded J of {', '.join(off)} " + ("does not agree with its printed value"
                if len(off) == 1 else "do not agree with their printed values") if off else
                "Every commanded J agrees with its printed value")
               + " within half a unit of the last printed digit: "
               + ", ".join(f"{c} {deviation(value[c], printed[c])}" for c in printed) + ".")
    ismc = runs["SDRE+ISMC"]
    k = first_exit(ismc)
    parts = [f"{c}: commanded {runs[c].J_cmd:.6g} ({deviation(runs[c].J_cmd, printed[c])}), "
             f"actual torque {runs[c].J_act:.6g} ({deviation(runs[c].J_act, printed[c])})"
             for c in printed]
    order = sorted(printed, key=lambda c: value[c])
    tail = ""
    if k is not None:
        share = 1 - _partial_cost(ismc, k) / ismc.J_cmd
        tail = (f" {share:.1%} of SDRE+ISMC's commanded J accrues after it leaves its layer "
                f"(t >= {ismc.t[k]:.3f} s).")
    return Finding(value, status, _method(config),
                   f"J = int e1'Q e1 + u'R u dt to the end of each run; printed {printed}; "
                   + "; ".join(parts) + ". Simulated order (commanded): "
                   + " < ".join(f"J_{c}" for c in order) + "." + tail + failed,
                   evidence="simulated", reason=_reason(verdict, failed))


def _partial_cost(run, k: int) -> float:
    """Commanded J over the first k holds (state part by the trapezoid rule on the ticks)."""
    Q, R = weights()
    h = run.config.hold
    xq = np.einsum("ij,jk,ik->i", run.x[:k + 1], Q, run.x[:k + 1])
    uq = np.einsum("ij,jk,ik->i", run.u[:k], R, run.u[:k])
    return float(h * (xq[:-1] + xq[1:]).sum() / 2 + h * uq.sum())


def claim_J_order(config: BrakingConfig) -> Finding:
    """The printed chain of inequalities evaluated on the printed numbers."""
    chain = [s.strip().removeprefix("J_") for s in CLAIMS["C3.J.order"].printed.split("<")]
    printed = CLAIMS["C3.J"].printed
    nums = [float(printed[c]) for c in chain]
    pairs = [f"J_{a} = {printed[a]} < J_{b} = {printed[b]} is "
             f"{float(printed[a]) < float(printed[b])}" for a, b in zip(chain, chain[1:])]
    holds = all(a < b for a, b in zip(nums, nums[1:]))
    runs = three_runs(config)
    sim_holds = all(runs[a].J_cmd < runs[b].J_cmd for a, b in zip(chain, chain[1:]))
    sim_act = all(runs[a].J_act < runs[b].J_act for a, b in zip(chain, chain[1:]))
    descending = sorted(chain, key=lambda c: -float(printed[c]))
    actual = " > ".join(f"J_{c}" for c in descending)
    ordered = f"The printed numbers are ordered {actual}"
    broken = [p for p, a, b in zip(pairs, chain, chain[1:])
              if not float(printed[a]) < float(printed[b])]
    ascending = " < ".join(f"J_{c}" for c in reversed(descending))
    reason = (f"The printed numbers are ordered {ascending}, as the printed chain says." if holds
              else f"{ordered}, " + ("the reverse of the printed chain" if descending == chain
                                     else "which breaks the printed chain: " + "; ".join(broken))
              + ".")
    return Finding(
        {"printed_order_holds_for_printed_numbers": holds,
         "simulated_order_holds_commanded": sim_holds, "simulated_order_holds_actual": sim_act},
        "reproduced" if holds else "contradicted",
        "exact comparison of the printed numbers (decimal literals); simulation for the "
        "simulated order",
        f"printed: {CLAIMS['C3.J.order'].printed}; with the printed values " + "; ".join(pairs)
        + f". {ordered}, the reverse of the printed chain"
        f"{'' if not holds else ' (no contradiction)'}. The simulated costs satisfy the printed "
        f"chain: commanded {sim_holds}, actual torque {sim_act}.", evidence="simulated",
        reason=reason)


def _u1_share(run, n: int | None = None) -> float:
    u1 = np.abs(run.u1[:n, 1:])
    total = u1.sum()
    return float(u1[:, :2].sum() / total) if total else 0.0


def claim_coupled(config: BrakingConfig) -> Finding:
    """With the coupled Ds, Tf and Trr help compensate Trl's degradation: they carry at
    least CRITERIA['helps'] of the ISMC correction sum|u1| (over the run) and at least
    CRITERIA['helps_vs_decoupled'] times their share with the decoupled Ds."""
    c = config.ds_coupling or float(COUPLING)
    coupled = braking_run("SDRE+ISMC", config.with_(ds_coupling=c))
    decoupled = braking_run("SDRE+ISMC", config.with_(ds_coupling=0.0))
    share, share_d = _u1_share(coupled), _u1_share(decoupled)
    exits = [first_exit(r) for r in (coupled, decoupled)]
    n_pre = min([len(r.t) if k is None else k for r, k in zip((coupled, decoupled), exits)])
    pre, pre_d = _u1_share(coupled, n_pre), _u1_share(decoupled, n_pre)
    ok = share >= CRITERIA["helps"] and share >= CRITERIA["helps_vs_decoupled"] * share_d
    status, failed = _status(ok, [coupled, decoupled])
    below = ([f"{CRITERIA['helps']:.0%}"] if not share >= CRITERIA["helps"] else []) + (
        [f"{CRITERIA['helps_vs_decoupled']:g} x the decoupled share"]
        if not share >= CRITERIA["helps_vs_decoupled"] * share_d else [])
    verdict = (f"With the coupled Ds, Tf and Trr carry {share:.3g} of the ISMC correction "
               f"sum|u1| over the run (criterion: >= {CRITERIA['helps']:.0%} and >= "
               f"{CRITERIA['helps_vs_decoupled']:g} x the decoupled share {share_d:.3g}): "
               + ("below " + " and ".join(below) if below else "met") + ".")
    prem = seed_premises(c)
    sdre0 = braking_run("SDRE0", config)
    n = common(coupled, sdre0)
    extra = np.mean(coupled.u_actual[:n, 1:3] - sdre0.u_actual[:n, 1:3], axis=0)
    return Finding(
        {"share_of_compensation_by_Tf_Trr": share, "share_decoupled": share_d,
         "share_before_layer_exit": pre},
        status, _method(config, f"; coupled D with c = {c:g}"),
        f"share = sum(|u1_f| + |u1_rr|) / sum(|u1_f| + |u1_rr| + |u1_rl|) over the run; "
        f"criterion: >= {CRITERIA['helps']:.0%} and >= {CRITERIA['helps_vs_decoupled']:g} x "
        f"the decoupled share ({share_d:.3g}). Before either run leaves its layer "
        f"({n_pre * config.hold:.3f} s): coupled {pre:.3g}, decoupled {pre_d:.3g}. Mean "
        f"extra actual torque over SDRE0: T_f {extra[0]:+.4g}, T_rr {extra[1]:+.4g} N m. "
        f"{window_note(coupled)}. On the sliding manifold sigma_dot = 0 and D invertible "
        f"give the same u1 as the decoupled Ds (Tf, Trr uncorrected): the coupling acts only "
        f"through sigma's transients. Premise (P3) ||Ds d|| <= rho_d of the reaching proof "
        f"{'holds' if prem.p3 else 'FAILS'} for this D: max ||Ds d|| = {prem.max_Ds_d} = "
        f"{float(prem.max_Ds_d):.4g} vs rho_d = {prem.rho_d}." + failed, evidence="simulated",
        reason=_reason(verdict, failed))


#: claim id -> evaluator
SIM_CLAIMS = {
    "C3.sim.vx_to_zero": claim_vx_to_zero, "C3.sim.sdre1_lateral": claim_sdre1_lateral,
    "C3.sim.sdre1_lambda_rl": claim_sdre1_lambda_rl, "C3.sim.in_layer": claim_in_layer,
    "C3.sim.eps_trend": claim_eps_trend, "C3.sim.trl_actual": claim_trl_actual,
    "C3.sim.deltaS": claim_deltaS, "C3.J": claim_J, "C3.J.order": claim_J_order,
    "C3.coupled": claim_coupled,
}
