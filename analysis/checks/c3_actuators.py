r"""Ledger checks of the chapter-3 actuation (seed §3.3.3): C3.sim.actuators, C3.sim.saturated.

The seed's runs command :math:`u = [\delta_S, T_f, T_{rr}, T_{rl}]` (§3.3.2, T > 0
brakes) and its figures show them as delivered.  Two physical limits the seed never
states:

* a brake only brakes, :math:`T_\alpha \ge 0`: a negative torque drives the wheel, which
  a friction brake cannot do;
* the steering command stays in the steering envelope :math:`|\delta_S| \le 0.2` rad
  (:data:`proofs.braking.parameters.ENVELOPE`, where the controllability certificate
  of Assumption 3.4 holds).

**C3.sim.actuators** measures, on each of the three runs (SDRE0, SDRE1, SDRE+ISMC) of the
interpretation, the extreme commanded torques and steering; ``gap`` where a run leaves
either limit (the seed's results rest on actuation that is not physical).

**C3.sim.saturated** re-runs the seed's C3.sim.* claims (their criteria unchanged) with
option ``braking.actuators=saturated``: the law's demand is clipped in the held
controller to :math:`|\delta_S| \le 0.2` rad and :math:`0 \le T_\alpha \le 1.5\,c_1
F_{z\alpha}R_w` (:func:`sim.braking.closed_loop.actuator_limits`).  The rule: ``gap`` if
a claim that is reproduced with ideal actuators is not with saturated ones (that result
needs the non-physical actuation), ``reproduced`` if every claim reproduced with ideal
actuators still is; claims that fail with ideal actuators are listed as failing and do
not count against the saturated reading.

Each check is four parts: a ``*_facts`` function computing a frozen facts dataclass
(no text), a ``*_status`` verdict on it, a ``*_reason`` sentence saying why, and a
``*_detail`` formatter of the ledger text.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vehicle_workbench.analysis.braking.sim_claims import SIM_CLAIMS, claim_vx_to_zero
from vehicle_workbench.analysis.braking.sim_runs import config_for, three_runs
from vehicle_workbench.analysis.checks._ledger import check
from vehicle_workbench.analysis.ledger import CheckContext, Finding
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols
from vehicle_workbench.proofs.options import Interpretation
from vehicle_workbench.sim.braking.closed_loop import BRAKE_CAPACITY, actuator_limits
from vehicle_workbench.sim.braking.run import INPUT_NAMES

__all__ = ["CaseActuation", "ActuatorFacts", "actuator_facts", "actuator_status",
           "actuator_reason", "actuator_detail", "SaturatedFacts", "saturated_facts",
           "saturated_status", "saturated_reason", "saturated_detail", "SIM_IDS",
           "METHOD_ACTUATORS", "METHOD_SATURATED"]

METHOD_ACTUATORS = ("simulation (sampled evidence): the commanded u of the three 1 kHz held "
                    "runs at every controller tick, against T >= 0 and |delta_S| <= 0.2 rad")
METHOD_SATURATED = ("simulation (sampled evidence): the seed's C3.sim claims, criteria "
                    "unchanged, evaluated with braking.actuators=ideal and =saturated")

#: the seed's simulation claims that C3.sim.saturated re-runs (not the added ones)
SIM_IDS = tuple(cid for cid in SIM_CLAIMS if cid.startswith("C3.sim."))


def _road_torques() -> np.ndarray:
    r""":math:`c_1F_{z\alpha}R_w` for f, rr, rl (N m): the most torque the road can react."""
    p, s = braking_parameters(), braking_symbols()
    return np.array([float((s["c_1"] * s[f"F_z{w}"] * s["R_w"]).xreplace(p))
                     for w in ("f", "rr", "rl")])


@dataclass(frozen=True)
class CaseActuation:
    r"""The actuation of one run, over its controller ticks.

    Attributes
    ----------
    case : str
        ``SDRE0``, ``SDRE1`` or ``SDRE+ISMC``.
    min_T, max_T : float
        The smallest and largest commanded brake torque over the three wheels (N m).
    max_abs_dS : float
        The largest commanded :math:`|\delta_S|` (rad).
    negative_share : float
        Share of the ticks with some :math:`T_\alpha < 0`.
    first_negative : tuple of float or None
        ``(t, V_x)`` at the first tick with a negative torque.
    steer_share : float
        Share of the ticks with :math:`|\delta_S|` above the envelope.
    first_steer : tuple of float or None
        ``(t, V_x)`` at the first such tick.
    peak_over_road : tuple of float
        :math:`\max_t T_\alpha/(c_1F_{z\alpha}R_w)` for f, rr, rl.
    demand_over_road : tuple of float
        The same for the law's demand (before any saturation).
    saturated_share : tuple of float
        Share of the ticks at which the actuators cut the demand, per input.
    ticks : int
        Number of controller ticks of the run.
    stop : str
        How the run ended (:meth:`sim.stop.Stop.describe`).
    """

    case: str
    min_T: float
    max_T: float
    max_abs_dS: float
    negative_share: float
    first_negative: tuple[float, float] | None
    steer_share: float
    first_steer: tuple[float, float] | None
    peak_over_road: tuple[float, float, float]
    demand_over_road: tuple[float, float, float]
    saturated_share: tuple[float, ...]
    ticks: int
    stop: str


@dataclass(frozen=True)
class ActuatorFacts:
    """The actuation of the three runs under one interpretation.

    Attributes
    ----------
    actuators : str
        The option ``braking.actuators`` of the runs.
    steer_limit : float
        The steering envelope's half width (rad).
    road : tuple of float
        :math:`c_1F_{z\\alpha}R_w` for f, rr, rl (N m).
    cases : tuple of CaseActuation
        SDRE0, SDRE1, SDRE+ISMC.
    """

    actuators: str
    steer_limit: float
    road: tuple[float, float, float]
    cases: tuple[CaseActuation, ...]

    @property
    def value(self) -> dict[str, dict[str, float]]:
        """The ledger value ``{case: {"min_T_Nm", "max_T_Nm", "max_abs_dS_rad"}}``."""
        return {c.case: {"min_T_Nm": c.min_T, "max_T_Nm": c.max_T,
                         "max_abs_dS_rad": c.max_abs_dS} for c in self.cases}

    def violations(self) -> dict[str, list[str]]:
        """Per case, the limits it leaves (``"drive torque"``, ``"steering"``)."""
        return {c.case: ([] if c.min_T >= 0 else ["drive torque"])
                + ([] if c.max_abs_dS <= self.steer_limit else ["steering"]) for c in self.cases}


def _first(mask: np.ndarray, run) -> tuple[float, float] | None:
    if not mask.any():
        return None
    k = int(np.argmax(mask))
    return float(run.t[k]), float(run.x[k, 0])


def actuator_facts(interp: Interpretation) -> ActuatorFacts:
    """Measure the commanded actuation of the interpretation's three runs.

    Parameters
    ----------
    interp : Interpretation
        The options (``braking.actuators`` included) the runs are simulated under.

    Returns
    -------
    ActuatorFacts
        What the runs command.
    """
    road = _road_torques()
    limit = float(actuator_limits()[1][0])
    cases = []
    for case, run in three_runs(config_for(interp)).items():
        T, dS = run.u[:, 1:], run.u[:, 0]
        negative, steer = (T < 0).any(axis=1), np.abs(dS) > limit
        n = len(run.t)

        def peak(values, n=n):
            return tuple(float(v) for v in (np.max(values, axis=0) / road)) if n else (0.0,) * 3
        cases.append(CaseActuation(
            case, float(T.min()) if n else 0.0, float(T.max()) if n else 0.0,
            float(np.abs(dS).max()) if n else 0.0, float(negative.mean()) if n else 0.0,
            _first(negative, run), float(steer.mean()) if n else 0.0, _first(steer, run),
            peak(T), peak(run.u_demand[:, 1:]), tuple(float(v) for v in run.saturated_share),
            n, run.stop.describe()))
    return ActuatorFacts(config_for(interp).actuators, limit, tuple(float(r) for r in road),
                         tuple(cases))


def actuator_status(facts: ActuatorFacts) -> str:
    """The verdict: ``gap`` if a run commands a drive torque or steers beyond the envelope.

    The seed's results are then obtained with actuation no brake or steering system
    delivers; ``reproduced`` when every run keeps to both limits.

    Parameters
    ----------
    facts : ActuatorFacts
        What the runs command.

    Returns
    -------
    str
        ``gap`` or ``reproduced``.
    """
    return "gap" if any(facts.violations().values()) else "reproduced"


def actuator_reason(facts: ActuatorFacts) -> str:
    """Why C3.sim.actuators has its status: which run leaves which limit, and by how much.

    Parameters
    ----------
    facts : ActuatorFacts
        What the runs command.

    Returns
    -------
    str
        One sentence with the offending extremes (or the extremes kept to).
    """
    limit = facts.steer_limit
    found = {"drive torque": lambda c: f"min T = {c.min_T:.4g} N m < 0",
             "steering": lambda c: f"max|delta_S| = {c.max_abs_dS:.4g} rad > {limit:g}"}
    parts = [f"{c.case} leaves the " + " and the ".join(f"{name} limit ({found[name](c)})"
                                                        for name in bad)
             for c, bad in zip(facts.cases, facts.violations().values()) if bad]
    if parts:
        return f"With {facts.actuators} actuators, " + "; ".join(parts) + "."
    return (f"With {facts.actuators} actuators every run keeps to T >= 0 and |delta_S| <= "
            f"{limit:g} rad (smallest T {min(c.min_T for c in facts.cases):.4g} N m, largest "
            f"|delta_S| {max(c.max_abs_dS for c in facts.cases):.4g} rad).")


def _at(point: tuple[float, float] | None) -> str:
    return "" if point is None else f", first at t = {point[0]:.3f} s (V_x = {point[1]:.3g} m/s)"


def actuator_detail(facts: ActuatorFacts) -> str:
    """The ledger's detail text of C3.sim.actuators.

    Parameters
    ----------
    facts : ActuatorFacts
        What the runs command.

    Returns
    -------
    str
        The detail, with the numbers it rests on.
    """
    road = ", ".join(f"{w} {r:.1f}" for w, r in zip(("f", "rr", "rl"), facts.road))
    parts = []
    for c, bad in zip(facts.cases, facts.violations().values()):
        text = (f"{c.case}: T in [{c.min_T:.4g}, {c.max_T:.4g}] N m"
                + (f", negative (drive) on {c.negative_share:.1%} of the ticks"
                   f"{_at(c.first_negative)}" if c.min_T < 0 else "")
                + f"; max|delta_S| = {c.max_abs_dS:.4g} rad"
                + (f", beyond the envelope on {c.steer_share:.1%} of the ticks"
                   f"{_at(c.first_steer)}" if c.max_abs_dS > facts.steer_limit else "")
                + "; peak T / (c1 Fz Rw) = "
                + ", ".join(f"{v:.3g}" for v in c.peak_over_road)
                + (f" (the law demands {', '.join(f'{v:.3g}' for v in c.demand_over_road)}; "
                   "cut on " + ", ".join(f"{n} {s:.1%}" for n, s in
                                         zip(INPUT_NAMES, c.saturated_share)) + " of the ticks)"
                   if facts.actuators == "saturated" else "")
                + (f": leaves the {' and the '.join(bad)} limit" if bad else ": physical"))
        parts.append(text)
    head = (f"actuators {facts.actuators}; limits: T >= 0 (a brake cannot drive), |delta_S| <= "
            f"{facts.steer_limit:g} rad (the steering envelope); for scale the most torque the "
            f"road reacts, c1 Fz Rw = {road} N m. ")
    tail = (" With saturated actuators the commands are inside the limits by construction; "
            "C3.sim.saturated says which of the seed's results survive that."
            if facts.actuators == "saturated" else
            " The seed's figures (3.5, 3.9) show these commands as delivered; which of its "
            "results survive saturated actuators is C3.sim.saturated.")
    return head + "; ".join(parts) + "." + tail


@check("C3.sim.actuators", perturbed=True)
def actuators_check(ctx: CheckContext) -> Finding:
    facts = actuator_facts(ctx.interpretation)
    return Finding(facts.value, actuator_status(facts), METHOD_ACTUATORS,
                   actuator_detail(facts), evidence="simulated", reason=actuator_reason(facts))


@dataclass(frozen=True)
class SaturatedFacts:
    """The seed's C3.sim claims with ideal and with saturated actuators.

    Attributes
    ----------
    ideal, saturated : dict of str to str
        Claim id -> status under ``braking.actuators=ideal`` / ``=saturated`` (other
        options as in the interpretation).
    brake_capacity : float
        The saturation's torque limit as a multiple of :math:`c_1F_zR_w`.
    limits : tuple of tuple of float
        The lower and upper limit of each input (rad, N m).
    saturated_runs : ActuatorFacts
        The actuation of the three saturated runs.
    ideal_runs : ActuatorFacts
        The actuation of the three ideal runs.
    """

    ideal: dict[str, str]
    saturated: dict[str, str]
    brake_capacity: float
    limits: tuple[tuple[float, ...], tuple[float, ...]]
    saturated_runs: ActuatorFacts
    ideal_runs: ActuatorFacts

    @property
    def holding(self) -> list[str]:
        """The claims reproduced with saturated actuators."""
        return [cid for cid, s in self.saturated.items() if s == "reproduced"]

    @property
    def failing(self) -> list[str]:
        """The claims not reproduced with saturated actuators."""
        return [cid for cid, s in self.saturated.items() if s != "reproduced"]

    @property
    def lost(self) -> list[str]:
        """Reproduced with ideal actuators, not with saturated ones."""
        return [cid for cid in self.failing if self.ideal[cid] == "reproduced"]

    @property
    def gained(self) -> list[str]:
        """Reproduced with saturated actuators only."""
        return [cid for cid in self.holding if self.ideal[cid] != "reproduced"]

    @property
    def value(self) -> dict[str, list[str]]:
        """The ledger value ``{"holding": [ids], "failing": [ids]}``."""
        return {"holding": self.holding, "failing": self.failing}


def _statuses(interp: Interpretation) -> dict[str, str]:
    config = config_for(interp)
    out = {}
    for cid in SIM_IDS:
        finding = (claim_vx_to_zero(config, convergence=False) if cid == "C3.sim.vx_to_zero"
                   else SIM_CLAIMS[cid](config))
        out[cid] = finding.status
    return out


def saturated_facts(interp: Interpretation) -> SaturatedFacts:
    """Evaluate the seed's C3.sim claims with ideal and with saturated actuators.

    Parameters
    ----------
    interp : Interpretation
        The other options (its own ``braking.actuators`` is overridden both ways).

    Returns
    -------
    SaturatedFacts
        The statuses both ways and the actuation of the runs.
    """
    ideal = interp.with_setting("braking.actuators=ideal")
    sat = interp.with_setting("braking.actuators=saturated")
    lo, hi = actuator_limits()
    return SaturatedFacts(_statuses(ideal), _statuses(sat), BRAKE_CAPACITY,
                          (tuple(lo.tolist()), tuple(hi.tolist())), actuator_facts(sat),
                          actuator_facts(ideal))


def saturated_status(facts: SaturatedFacts) -> str:
    """The verdict: ``gap`` if saturation loses a claim reproduced with ideal actuators.

    That result of the seed then rests on actuation no real brake or steering delivers;
    ``reproduced`` if every claim reproduced with ideal actuators still is.

    Parameters
    ----------
    facts : SaturatedFacts
        The statuses both ways.

    Returns
    -------
    str
        ``gap`` or ``reproduced``.
    """
    return "gap" if facts.lost else "reproduced"


def saturated_reason(facts: SaturatedFacts) -> str:
    """Why C3.sim.saturated has its status: the claims saturation loses, or that it keeps.

    Parameters
    ----------
    facts : SaturatedFacts
        The statuses both ways.

    Returns
    -------
    str
        One sentence naming the lost (or kept) claims with their statuses.
    """
    if facts.lost:
        lost = ", ".join(f"{cid} ({facts.ideal[cid]} -> {facts.saturated[cid]})"
                         for cid in facts.lost)
        return (f"Saturated actuators lose {lost}: reproduced with ideal actuators but not "
                f"with saturated ones, so these results need the non-physical actuation.")
    kept = [cid for cid, s in facts.ideal.items() if s == "reproduced"]
    if not kept:
        return "No C3.sim claim is reproduced with ideal actuators, so saturation loses none."
    return (f"Every claim reproduced with ideal actuators ({', '.join(kept)}) is reproduced "
            f"with saturated ones too.")


def saturated_detail(facts: SaturatedFacts) -> str:
    """The ledger's detail text of C3.sim.saturated.

    Parameters
    ----------
    facts : SaturatedFacts
        The statuses both ways.

    Returns
    -------
    str
        The detail, with the numbers it rests on.
    """
    lo, hi = facts.limits
    pairs = "; ".join(f"{cid.removeprefix('C3.sim.')}: {facts.ideal[cid]} -> "
                      f"{facts.saturated[cid]}" for cid in facts.ideal)
    cut = "; ".join(f"{c.case} " + ", ".join(f"{n} {s:.1%}" for n, s in
                                              zip(INPUT_NAMES, c.saturated_share) if s > 0)
                    for c in facts.saturated_runs.cases if any(c.saturated_share))
    need = "; ".join(f"{c.case} " + ", ".join(f"{v:.3g}" for v in c.peak_over_road)
                     for c in facts.ideal_runs.cases)
    rule = ("rule: gap if a claim reproduced with ideal actuators is not with saturated ones, "
            "reproduced if every one still is (claims failing both ways do not count). ")
    verdict = (f"Lost to saturation: {', '.join(facts.lost)}: these results need the "
               f"non-physical actuation." if facts.lost else
               "No claim reproduced with ideal actuators is lost.")
    return (f"saturated actuators: |delta_S| <= {hi[0]:g} rad, 0 <= T <= {facts.brake_capacity:g} "
            f"c1 Fz Rw = " + ", ".join(f"{v:.1f}" for v in hi[1:]) + " N m (f, rr, rl); "
            + rule + f"ideal -> saturated: {pairs}. " + verdict
            + f" The saturation cuts the law's demand on: {cut or 'no tick'}. Peak commanded "
            f"T / (c1 Fz Rw) with ideal actuators (f, rr, rl): {need}.")


@check("C3.sim.saturated", perturbed=True)
def saturated_check(ctx: CheckContext) -> Finding:
    facts = saturated_facts(ctx.interpretation)
    return Finding(facts.value, saturated_status(facts), METHOD_SATURATED,
                   saturated_detail(facts), evidence="simulated", reason=saturated_reason(facts))
