r"""The C4.sim.* claims computed from the closed-loop runs (statuses, values, details).

Each function takes an :class:`proofs.options.Interpretation` and returns a
:class:`analysis.ledger.Finding` without figures (the checks in
:mod:`analysis.checks.c4_sim` add them), so the sensitivity study can ask for the
status of every claim under any reading; ``brief=True`` leaves out what only the
detail needs (C4.sim.speed's convergence runs and ρ study, the SMC comparison runs of
C4.sim.multi_fault), never anything the status depends on.  Printed numbers are compared with
:func:`analysis.ledger._tolerance.agrees`; qualitative claims with the explicit criteria below,
fixed before looking at any run:

* "σ returns to the layer" (RSMC): |σ| > ε somewhere after the fault, and |σ| ≤ ε on a
  final stretch that starts by t = 5 s (before the manoeuvre ends) and lasts to 10 s;
  "SMC's does not, even for t ≥ 5": |σ| ≤ ε on less than 90% of [5, 10].
* "r4 quickly decreases to zero": |r4(10 s)| ≤ 1% of its peak after the switch.
* "controls near zero for t ≥ 5": max|T_i| on [5.1, 10] ≤ 5% of max|T_i| on [1.1, 5);
  0.1 s after each steering corner is left out of both (the corner's transient, which
  the seed itself blames for the peaks: 100 τ, 8 in-layer time constants ε/(ρ+η)).
* "still tracks" (multi-fault): max|e| after the last fault ≤ 10% of max|γd| of the run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vehicle_workbench.analysis.checks.claims import CLAIMS
from vehicle_workbench.analysis.ledger import Finding, agrees, deviation, half_unit
from vehicle_workbench.analysis.yaw.calibration import calibration, disturbance_rho
from vehicle_workbench.analysis.yaw.sim_beta import check_assumptions, linear_comparison
from vehicle_workbench.analysis.yaw.sim_runs import REFINEMENT, RunKey, run_for
from vehicle_workbench.proofs.options import OPTIONS, Interpretation
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound
from vehicle_workbench.proofs.yaw.fdd_observer import alarm_delay
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.sim.yaw.closed_loop import ALARM_THRESHOLD, CONTROLLERS
from vehicle_workbench.sim.yaw.rsmc_control import seed_gains
from vehicle_workbench.sim.yaw.run import YawRun
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT, SCENARIOS

__all__ = ["METHOD", "METHOD_HELD", "beta_within", "detect", "speed", "sigma", "residual",
           "controls_after_5", "multi_fault", "CLAIM_FUNCTIONS", "LAYER_SHARE_SMC",
           "RESIDUAL_SHARE", "CONTROL_SHARE", "SETTLE", "TRACKING_SHARE", "ControllerReading",
           "controller_readings", "supported_controller", "rho_dependence"]

METHOD = ("closed-loop simulation (LSODA, rtol = atol = 1e-8, restarted at t = 1, 5, the fault "
          "onsets and each alarm event; recorded on a 5 ms grid)")
METHOD_HELD = ("closed-loop simulation, control held for 1 ms by a 1 kHz controller (plant, "
               "filter and observer by Dormand-Prince 5(4) across each hold, rtol = atol = "
               "1e-8; alarms located inside the hold by bisection; recorded on a 5 ms grid)")


def _method(interp: Interpretation) -> str:
    """The method text of the interpretation's controller reading (``yaw.controller``)."""
    return METHOD_HELD if interp["yaw"]["controller"] == "held" else METHOD
#: thresholds of the qualitative claims (see the module docstring)
LAYER_SHARE_SMC, RESIDUAL_SHARE, CONTROL_SHARE, SETTLE, TRACKING_SHARE = 0.9, 0.01, 0.05, 0.1, 0.1
ONE = "one_fault"


def _rho_note(interp: Interpretation) -> str:
    run = run_for(interp, ONE, "RSMC")
    d = disturbance_rho(run)
    return (f" [rho = {interp['yaw']['rho']:g}: not in the seed (option yaw.rho, calibrated in "
            f"C4.sim.speed); the disturbance bound alone justifies rho >= {d.triangle:.3f}.]")


def _stopped(*runs: YawRun) -> str:
    """' RSMC run stopped: ...' for every run that did not reach t_end ('' if none)."""
    return "".join(f" {r.config.scheme} run stopped: {r.stop.message}." for r in runs
                   if not r.stop.ok)


def beta_within(interp: Interpretation, brief: bool = False) -> Finding:
    run = run_for(interp, ONE, "RSMC")
    which = interp["yaw"]["beta_coeffs"]
    bound = beta_bound(which, 30)
    lo, hi = bound.enclosure
    i = int(np.argmax(np.abs(run.beta)))
    peak, t_peak = float(abs(run.beta[i])), float(run.t[i])
    inside = peak <= lo and run.stop.ok
    lin = linear_comparison(run, which)
    assumptions = "; ".join(a.describe() for a in check_assumptions(run))
    printed = CLAIMS["C4.sim.beta_within"].printed
    verdict = (f"max|beta_RSMC| = {peak:.5f} at t = {t_peak:.3f} s, "
               f"{'inside' if inside else 'NOT inside'} the certified bound of (4.26) with the "
               f"{which} coefficients, max|beta| in [{lo:.6f}, {hi:.6f}] (seed prints {printed}).")
    detail = (f"{verdict} "
              f"(4.26) at V = 30 ({lin.coefficients[0]:.4f} beta + {lin.coefficients[1]:g} gamma_d"
              f" + {lin.coefficients[2]:.4f} delta) driven by the simulated gamma_d and delta "
              f"peaks at {lin.max_abs_linear:.4f} and differs from the simulated beta by up to "
              f"{lin.max_abs_difference:.4f} rad (t = {lin.t_max_difference:.3f} s, "
              f"{100 * lin.max_abs_difference / max(peak, 1e-12):.0f}% of the simulated peak): "
              f"the approximation the bound rests on is poor. Assumptions of (4.26) along the "
              f"run (t >= 1; thresholds fixed in vehicle_workbench.analysis.yaw.sim_beta): "
              f"{assumptions}; equal "
              f"side forces not evaluated. How much of this run lies outside the small-beta, "
              f"linear-tyre range (4.26) is derived for, with its slip angles, is "
              f"C4.beta_bound.assumptions.{_stopped(run)}" + _rho_note(interp))
    return Finding({"max_abs_beta_RSMC": peak, "bound": bound.value},
                   "reproduced" if inside else "differs",
                   _method(interp) + (" against the certified bound of "
                                      "vehicle_workbench.proofs.yaw.beta_bound (rigorous)"),
                   detail, evidence="simulated", reason=verdict + _stopped(run))


def _equivalent_torque(delay: float) -> float:
    """The constant |ΔT| whose alarm delay is ``delay`` (inverse of ``alarm_delay``)."""
    p, s = yaw_parameters(), yaw_symbols()
    a, J_w = float(p[s["a_obs"]]), float(p[s["J_w"]])
    return a * J_w * ALARM_THRESHOLD / (1 - math.exp(-a * delay))


def detect(interp: Interpretation, brief: bool = False) -> Finding:
    run = run_for(interp, ONE, "RSMC")
    fault = SCENARIOS[ONE].faults[0]
    printed = CLAIMS["C4.sim.detect"].printed
    t_alarm = run.alarms.get(fault.wheel)
    false = {w: t for w, t in run.alarms.items() if w != fault.wheel}
    if t_alarm is None:
        missing = f"no alarm for T{fault.wheel} in the run.{_stopped(run)}"
        return Finding(None, "differs", _method(interp), missing + _rho_note(interp),
                       evidence="simulated", reason=missing)
    ok = agrees(t_alarm, printed) and not false
    k = int(np.argmax(run.t >= fault.time))  # the first sample at the onset
    T_cmd = float(run.signals[f"T_cmd_{fault.wheel}"][k])
    delay = t_alarm - fault.time
    seed_delay = float(printed) - fault.time
    constant = float(alarm_delay(abs(T_cmd)))
    verdict = (f"alarm |r{fault.wheel}| > {ALARM_THRESHOLD:g} at t = {t_alarm:.6f} s "
               f"(printed {printed}, +/-{half_unit(printed):g}: {deviation(t_alarm, printed)}), "
               f"a delay of {1e3 * delay:.3f} ms after the outage; false alarms: "
               f"{false or 'none'}.")
    detail = (f"{verdict} T{fault.wheel} was commanded {T_cmd:.2f} N m at the onset; a "
              f"constant command of that size would alarm after "
              f"{1e3 * constant:.3f} ms "
              f"(vehicle_workbench.proofs.yaw.fdd_observer.alarm_delay); the law "
              f"{'lowers' if delay > constant else 'raises'} the commands as sigma leaves the "
              f"layer, and the simulated delay "
              f"equals that of a constant {_equivalent_torque(delay):.1f} N m, the seed's "
              f"{1e3 * seed_delay:.0f} ms one of {_equivalent_torque(seed_delay):.1f} N m. Both "
              f"schemes alarm alike (identical before the first alarm)."
              + ("" if brief else " " + _controller_note(interp)) + _rho_note(interp))
    return Finding(t_alarm, "reproduced" if ok else "differs",
                   _method(interp) + ("; the alarm is an integration event"
                                      if interp["yaw"]["controller"] == "continuous" else ""),
                   detail, evidence="simulated", reason=verdict)


def speed(interp: Interpretation, brief: bool = False) -> Finding:
    R, S = run_for(interp, ONE, "RSMC"), run_for(interp, ONE, "SMC")
    printed = CLAIMS["C4.sim.speed"].printed
    V_R, V_S = R.final("V"), S.final("V")
    ok = (agrees(V_R, printed["RSMC"]) and agrees(V_S, printed["SMC"])
          and R.stop.ok and S.stop.ok)
    verdict = (f"V(10 s): RSMC {V_R:.4f} (printed {printed['RSMC']}, +/-"
               f"{half_unit(printed['RSMC']):g}: {deviation(V_R, printed['RSMC'])}), SMC "
               f"{V_S:.4f} (printed {printed['SMC']}, +/-{half_unit(printed['SMC']):g}: "
               f"{deviation(V_S, printed['SMC'])}); the SMC "
               f"{'does' if V_S < V_R else 'does NOT'} decelerate more than the RSMC."
               f"{_stopped(R, S)}")
    detail = verdict
    if not brief:
        fine_R, fine_S = (run_for(interp, ONE, s, refine=REFINEMENT) for s in ("RSMC", "SMC"))
        change = max(abs(fine_R.final("V") - V_R), abs(fine_S.final("V") - V_S))
        change_alarm = abs(fine_R.alarms.get(4, np.nan) - R.alarms.get(4, np.nan))
        study = calibration(RunKey.of(interp, ONE, "RSMC"))
        detail += (f" Converged: tolerances /{REFINEMENT:g} (rtol {R.config.rtol:g} -> "
                   f"{fine_R.config.rtol:g}) change V(10) by at most {change:.2e} m/s and the "
                   f"alarm time by {change_alarm:.1e} s. Calibration of rho: {study.summary()} "
                   + _circularity_note(interp, study))
    return Finding({"RSMC": V_R, "SMC": V_S}, "reproduced" if ok else "differs",
                   _method(interp) + "; convergence by re-running at tolerances / 100", detail,
                   evidence="simulated", reason=verdict)


@dataclass(frozen=True)
class ControllerReading:
    """The printed one-fault quantities under one reading of ``yaw.controller``.

    ``alarm`` the T4 alarm time (s, None without one), ``V_RSMC``, ``V_SMC`` the speeds at
    10 s (m/s), ``sigma_status`` the status of C4.sim.sigma (the σ behaviour the seed
    describes).
    """

    controller: str
    alarm: float | None
    V_RSMC: float
    V_SMC: float
    sigma_status: str


def controller_readings(interp: Interpretation) -> tuple[ControllerReading, ...]:
    """The one-fault runs under each reading of ``yaw.controller`` (other options kept)."""
    out = []
    for controller in CONTROLLERS:
        reading = interp.with_setting(f"yaw.controller={controller}")
        R, S = run_for(reading, ONE, "RSMC"), run_for(reading, ONE, "SMC")
        out.append(ControllerReading(controller, R.alarms.get(SCENARIOS[ONE].faults[0].wheel),
                                     R.final("V"), S.final("V"),
                                     sigma(reading, brief=True).status))
    return tuple(out)


def supported_controller(readings: tuple[ControllerReading, ...]
                         ) -> tuple[str | None, dict[str, list[str]]]:
    """Which reading each printed quantity supports, and the reading most of them support.

    The printed alarm time and the two printed speeds each support the reading(s) whose
    value is nearest to it; the σ behaviour supports the readings under which
    C4.sim.sigma is reproduced.  The supported reading has the most votes (None on a tie).
    """
    printed_alarm = float(CLAIMS["C4.sim.detect"].printed)
    speeds = CLAIMS["C4.sim.speed"].printed
    measures = {
        f"alarm {CLAIMS['C4.sim.detect'].printed} s": lambda r: (
            math.inf if r.alarm is None else abs(r.alarm - printed_alarm)),
        f"V_RSMC {speeds['RSMC']}": lambda r: abs(r.V_RSMC - float(speeds["RSMC"])),
        f"V_SMC {speeds['SMC']}": lambda r: abs(r.V_SMC - float(speeds["SMC"])),
    }
    votes: dict[str, list[str]] = {}
    for name, distance in measures.items():
        best = min(distance(r) for r in readings)
        votes[name] = [r.controller for r in readings if distance(r) == best]
    votes["sigma behaviour"] = [r.controller for r in readings if r.sigma_status == "reproduced"]
    count = {r.controller: sum(r.controller in v for v in votes.values()) for r in readings}
    top = max(count.values())
    winners = [c for c, n in count.items() if n == top]
    return (winners[0] if len(winners) == 1 else None), votes


def _controller_note(interp: Interpretation) -> str:
    """The held and the continuous controller against the printed values (computed)."""
    readings = controller_readings(interp)
    supported, votes = supported_controller(readings)
    default = OPTIONS["yaw"]["controller"].default
    printed, speeds = CLAIMS["C4.sim.detect"].printed, CLAIMS["C4.sim.speed"].printed
    rows = "; ".join(
        f"{r.controller}: alarm "
        + ("none" if r.alarm is None else f"{r.alarm:.6f} ({deviation(r.alarm, printed)})")
        + f", V_RSMC {r.V_RSMC:.4f} ({deviation(r.V_RSMC, speeds['RSMC'])}), V_SMC "
        f"{r.V_SMC:.4f} ({deviation(r.V_SMC, speeds['SMC'])}), C4.sim.sigma {r.sigma_status}"
        for r in readings)
    verdict = ("No reading is supported by more of them" if supported is None else
               f"So {supported} is supported by {sum(supported in v for v in votes.values())} "
               f"of {len(votes)}")
    return (f"Controller reading (option yaw.controller; the seed does not say whether its "
            f"controller was sampled; held = 1 kHz zero-order hold): {rows}. Nearest the "
            f"printed values / reproducing them: "
            + "; ".join(f"{name}: {', '.join(v) or 'neither'}" for name, v in votes.items())
            + f". {verdict}; the default is yaw.controller={default}"
            + ("" if supported is None else
               (" (the supported reading)." if supported == default else
                " (NOT the supported reading).")))


def rho_dependence(interp: Interpretation, rhos: tuple[float, ...]) -> dict[str, list[str]]:
    """The status of every C4.sim claim but C4.sim.speed at each ρ of ``rhos`` (brief)."""
    out: dict[str, list[str]] = {cid: [] for cid in CLAIM_FUNCTIONS if cid != "C4.sim.speed"}
    for rho in rhos:
        reading = interp.with_setting(f"yaw.rho={rho}")
        for cid in out:
            out[cid].append(CLAIM_FUNCTIONS[cid](reading, brief=True).status)
    return out


def _circularity_note(interp: Interpretation, study) -> str:
    """rho is fitted to the printed V(10 s): what the other claims do across the fit's grid."""
    rhos = tuple(r.rho for r in study.rows)
    moves = rho_dependence(interp, rhos)
    changing = [cid.removeprefix("C4.sim.") for cid, s in moves.items() if len(set(s)) > 1]
    steady = [cid.removeprefix("C4.sim.") for cid, s in moves.items() if len(set(s)) == 1]
    alarms = [r.alarm_RSMC for r in study.rows if r.alarm_RSMC is not None]
    fitted = study.current == study.best.rho
    head = (f"Circularity: rho = {study.current:g} is the calibration's best fit to the printed "
            f"V(10 s) this claim compares, so the comparison is in-sample (it fits rho, it does "
            f"not test the model). " if fitted else
            f"rho = {study.current:g} is not the calibration's best fit ({study.best.rho:g}). ")
    return (head + "Out of sample, across the calibration grid rho = "
            + ", ".join(f"{r:g}" for r in rhos) + ": "
            + "; ".join(f"{cid.removeprefix('C4.sim.')} {'/'.join(s)}"
                        for cid, s in moves.items())
            + f". Statuses that move with rho: {', '.join(changing) or 'none'}; that do not: "
            f"{', '.join(steady) or 'none'}"
            + (f"; the alarm time spans {min(alarms):.5f}-{max(alarms):.5f} s over the grid."
               if alarms else "."))


def _back_in_layer(run: YawRun, t_fault: float, eps: float) -> tuple[bool, float | None]:
    """(left the layer after t_fault, start of the final in-layer stretch or None)."""
    after = run.window(t_fault)
    outside = np.abs(run.signals["sigma"]) > eps
    idx = np.flatnonzero(after & outside)
    if idx.size == 0:
        return False, None
    last = idx[-1]
    if last + 1 >= run.t.size:
        return True, None
    return True, float(run.t[last + 1])


def sigma(interp: Interpretation, brief: bool = False) -> Finding:
    R, S = run_for(interp, ONE, "RSMC"), run_for(interp, ONE, "SMC")
    eps = seed_gains()["epsilon"]
    t_fault = SCENARIOS[ONE].faults[0].time
    left, back = _back_in_layer(R, t_fault, eps)
    holds_R = left and back is not None and back <= 5.0 and R.stop.ok
    m = S.window(5.0, 10.0)
    share = float(np.mean(np.abs(S.signals["sigma"][m]) <= eps)) if m.any() else float("nan")
    holds_S = share < LAYER_SHARE_SMC and S.stop.ok
    reach = {r.config.scheme: _first_entry(r, eps) for r in (R, S)}
    rsmc = (f"RSMC: sigma {'leaves' if left else 'never leaves'} the layer "
            f"after the fault at {t_fault:g} s (max |sigma| = "
            f"{np.abs(R.signals['sigma'][R.window(t_fault)]).max():.4f}) and is back to stay "
            f"from t = {back if back is None else round(back, 4)} s (criterion: by 5 s, to "
            f"10 s): {'holds' if holds_R else 'fails'}.")
    smc = (f"SMC: |sigma| <= epsilon on "
           f"{100 * share:.1f}% of [5, 10] (criterion < {100 * LAYER_SHARE_SMC:.0f}%): "
           f"{'holds' if holds_S else 'fails'}")
    detail = (f"epsilon = {eps:g}. {rsmc} {smc}; max |sigma_SMC| for t >= 5 is "
              f"{np.abs(S.signals['sigma'][m]).max():.4f}. Reaching phase: first entry into "
              f"the layer at {reach}.{_stopped(R, S)}" + _rho_note(interp))
    return Finding({"RSMC_back_in_layer_at": back, "SMC_share_in_layer_after_5s": share},
                   "reproduced" if holds_R and holds_S else "differs", _method(interp), detail,
                   evidence="simulated", reason=f"{rsmc} {smc}.{_stopped(R, S)}")


def _first_entry(run: YawRun, eps: float) -> float | None:
    inside = np.abs(run.signals["sigma"]) <= eps
    return round(float(run.t[np.argmax(inside)]), 4) if inside.any() else None


def residual(interp: Interpretation, brief: bool = False) -> Finding:
    R, S = run_for(interp, ONE, "RSMC"), run_for(interp, ONE, "SMC")
    wheel = SCENARIOS[ONE].faults[0].wheel
    t_switch = R.alarms.get(wheel)
    if t_switch is None:
        missing = f"no alarm, no switch.{_stopped(R)}"
        return Finding(None, "differs", _method(interp), missing, evidence="simulated",
                       reason=missing)
    r = R.signals[f"r_{wheel}"]
    after = R.window(t_switch)
    peak = float(np.abs(r[after]).max())
    end = float(r[-1])
    holds = abs(end) <= RESIDUAL_SHARE * peak and R.stop.ok
    rate = math.log(peak / abs(end)) / (R.t[-1] - t_switch) if end != 0 else float("inf")
    a = float(yaw_parameters()[yaw_symbols()["a_obs"]])
    verdict = (f"RSMC switches at {t_switch:.6f} s; after it r{wheel} falls from {peak:.4f} to "
               f"{end:.3e} at t = {R.t[-1]:g} s ({100 * abs(end) / peak:.3f}% of its peak; "
               f"criterion <= {100 * RESIDUAL_SHARE:g}%): {'holds' if holds else 'fails'}.")
    detail = (f"{verdict} Mean "
              f"decay rate {rate:.4f} 1/s, the observer gain a = {a:g} "
              f"(vehicle_workbench.proofs.yaw.fdd_observer: "
              f"r' = (T_cmd - T_act)/J_w - a r, and T_cmd = T_act = 0 once T{wheel} is no longer "
              f"commanded). The SMC keeps commanding T{wheel}: its r{wheel}(10) = "
              f"{S.signals[f'r_{wheel}'][-1]:.3f}.{_stopped(R)}" + _rho_note(interp))
    return Finding({"r4_at_10s": end}, "reproduced" if holds else "differs", _method(interp),
                   detail, evidence="simulated", reason=verdict + _stopped(R))


def _torque_windows(run: YawRun) -> tuple[float, float, float]:
    T = np.abs(run.wheels("T_cmd")).max(axis=1)
    lane = (run.t >= 1.0 + SETTLE) & (run.t < 5.0)
    return (float(T[run.window(5.0)].max()), float(T[run.window(5.0 + SETTLE)].max()),
            float(T[lane].max()))


def controls_after_5(interp: Interpretation, brief: bool = False) -> Finding:
    R, S = run_for(interp, ONE, "RSMC"), run_for(interp, ONE, "SMC")
    after, settled, lane = _torque_windows(R)
    holds = settled <= CONTROL_SHARE * lane and R.stop.ok
    s_after, s_settled, s_lane = _torque_windows(S)
    verdict = (f"RSMC: max|T_i| = {after:.2f} N m on [5, 10] (the steering corner at 5 s "
               f"included), {settled:.3f} N m on [{5 + SETTLE:g}, 10], against {lane:.1f} N m on "
               f"[{1 + SETTLE:g}, 5) ({100 * settled / lane:.2f}%; criterion <= "
               f"{100 * CONTROL_SHARE:g}%): {'holds' if holds else 'fails'}.")
    detail = (f"{verdict} SMC for comparison: "
              f"{s_after:.2f} / {s_settled:.3f} / {s_lane:.1f} N m "
              f"({100 * s_settled / s_lane:.2f}%).{_stopped(R)}" + _rho_note(interp))
    return Finding({"max_abs_T_after_5s": after, "max_abs_T_after_5.1s": settled,
                    "max_abs_T_lane_change": lane},
                   "reproduced" if holds else "differs", _method(interp), detail,
                   evidence="simulated", reason=verdict + _stopped(R))


def max_abs_error(run: YawRun, t0: float) -> float:
    """max |e| = max |gamma - gamma_d| of ``run`` from ``t0`` on (NaN on an empty window)."""
    m = run.window(t0)
    return float(np.abs(run.signals["e"][m]).max()) if m.any() else float("nan")


def tracking_limit(run: YawRun) -> float:
    """The tracking criterion of ``C4.sim.multi_fault``: TRACKING_SHARE * max |gamma_d|."""
    return TRACKING_SHARE * float(np.abs(run.gamma_d).max())


def tracking(run: YawRun, last: float) -> tuple[float, bool]:
    """max |e| after ``last`` and whether the run tracks: within :func:`tracking_limit`
    and ended normally."""
    e_after = max_abs_error(run, last)
    return e_after, run.stop.ok and e_after <= tracking_limit(run)


def multi_fault(interp: Interpretation, brief: bool = False) -> Finding:
    """``brief``: without the SMC runs for comparison."""
    value, parts, failed, singular, clauses = {}, [], [], [], {}
    for case in MULTI_FAULT:
        sc = SCENARIOS[case]
        R = run_for(interp, case, "RSMC")
        e_after, tracks = tracking(R, sc.last_fault)
        value[case] = e_after
        bound = tracking_limit(R)
        limit = f"{bound:.4f}"
        clauses[case] = (e_after / bound if bound else math.inf,
                         f"{case} max|e| after {sc.last_fault:g} s = {e_after:.4f} against "
                         f"{limit}" + (f" (stopped: {R.stop.message})" if not R.stop.ok else ""))
        if not tracks:
            failed.append(case)
        if R.stop.kind == "singular_G_H":
            singular.append(case)
        smc = ""
        if not brief:
            S = run_for(interp, case, "SMC")
            smc = f"; SMC max|e| {tracking(S, sc.last_fault)[0]:.4f}, V(10) {S.final('V'):.2f}"
        alarms = ", ".join(f"T{w} {t:.4f}" for w, t in sorted(R.alarms.items(), key=lambda x: x[1]))
        settled = max_abs_error(R, max(R.alarms.values(), default=sc.last_fault) + 1.0)
        parts.append(f"{case} ({', '.join(f.describe() for f in sc.faults)}): RSMC max|e| after "
                     f"{sc.last_fault:g} s = {e_after:.4f} (limit {TRACKING_SHARE:g} max|gamma_d| "
                     f"= {limit}: "
                     f"{'tracks' if tracks else 'does NOT track'}; from 1 s after the last alarm "
                     f"{'n/a' if math.isnan(settled) else f'{settled:.4f}'}), alarms {alarms}, "
                     f"min ||G_H|| = {R.signals['G_H_norm'].min():.3g}, V(10) = "
                     f"{R.final('V'):.2f}{smc}"
                     + (f"; stopped: {R.stop.message}" if not R.stop.ok else ""))
    status = "reproduced" if not failed else ("gap" if singular else "differs")
    rank = (f" The singular-G_H stops ({', '.join(singular)}) are the rank loss "
            f"C4.pinv found: with one healthy wheel at peak slip (4.24) has no solution."
            if singular else "")
    criterion = (f"max|e| after the last fault <= {TRACKING_SHARE:g} max|gamma_d| and the run "
                 f"ends normally")
    closest = max(clauses.values(), key=lambda c: c[0])[1] if clauses else "no case"
    reason = ((f"The RSMC does NOT track in {len(failed)} of {len(MULTI_FAULT)} cases "
               f"(criterion: {criterion}): " + "; ".join(clauses[c][1] for c in failed) + "."
               if failed else f"The RSMC tracks in all {len(MULTI_FAULT)} cases (criterion: "
               f"{criterion}); the closest is {closest}.") + rank)
    detail = ("Cases of the spec (the seed gives no data for them). " + "; ".join(parts) + "."
              + rank + _rho_note(interp))
    return Finding(value, status, _method(interp), detail, evidence="simulated", reason=reason)


#: claim id -> function of the interpretation
CLAIM_FUNCTIONS = {"C4.sim.beta_within": beta_within, "C4.sim.detect": detect,
                   "C4.sim.speed": speed, "C4.sim.sigma": sigma, "C4.sim.residual": residual,
                   "C4.sim.controls_after_5": controls_after_5,
                   "C4.sim.multi_fault": multi_fault}
