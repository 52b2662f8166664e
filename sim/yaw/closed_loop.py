r"""The chapter-4 closed loop: 7-DOF vehicle, reference filter, SMC or RSMC, observer, alarms.

State :math:`z = [V, \beta, \gamma, \omega_{1..4}, \gamma_d, \zeta_{1..4}]` (12): the model
of :mod:`proofs.yaw.model`, the filter (4.8) and the observer (4.27).  At every instant

* :math:`e = \gamma - \gamma_d`, :math:`\dot e = \dot\gamma - \dot\gamma_d`,
  :math:`\sigma = \dot e + k_2e` (4.21)-(4.22), with the measured γ̇ (it contains the
  disturbance integral D: all states are measured, §4.2.3);
* the law (4.24) with sat(σ/ε) (:func:`sim.yaw.rsmc_control.rsmc_control`) commands the
  healthy set H; before any alarm H = {1, 2, 3, 4} for both schemes; the SMC keeps it;
  the RSMC moves a wheel to F at its alarm, stops commanding it (T_cmd = 0) and uses
  the diagnosis :math:`\hat u_F = T_{F,cmd} - aJ_wr_F` (§4.2.3);
* the actuators deliver :math:`T_{act} = \kappa T_{cmd}` (:mod:`sim.yaw.faults`); the
  vehicle gets :math:`T_{act}` and γ̇ + D(t) (:func:`sim.yaw.functions.YawFunctions.dynamics`);
* the observer uses the commanded torque,
  :math:`\dot\zeta_i = (R_wf_{xi} - T_{i,cmd})/J_w + a(\omega_i - \zeta_i)`, where
  :math:`R_wf_{xi}/J_w = \dot\omega_i + T_{i,act}/J_w` is (4.2) itself; :math:`r = \omega - \zeta`.

Integration (option ``controller``): ``continuous``, the law evaluated at every instant
(the seed's equations): LSODA (stiff/non-stiff switching; the filter pole is −1/τ = −1000
and the wheels' about −500) with rtol = atol = 1e-8, restarted at the corners of the
right-hand side (t = 1, 5 of δ, every fault onset) and at each alarm, which is an
integration event (|r_i| = 1).  ``held``, a 1 kHz digital controller: at every tick
:math:`t_k = kh` (``hold`` h = 1 ms) the law computes :math:`T_{cmd}` from the measured
z(t_k) and holds it on :math:`[t_k, t_{k+1})`; the vehicle, the filter and the observer
stay continuous, integrated across each hold with the torques frozen by one
Dormand–Prince 5(4) call (:func:`sim.solvers.hold`, the step carried from hold to hold;
split only at a corner or a recording time inside the hold).  An alarm is located inside
its hold (bisection on |r_i| = 1, re-integrating from the hold's start); the RSMC learns
of it, and switches, at the next tick.

A run stops early, with a recorded :class:`sim.stop.Stop`, when the state or its
derivative is not finite, when V falls to :data:`V_MIN`, when
:math:`\|G_H\| \le` :data:`G_H_MIN_RATIO` :math:`\cdot\|G(x_0)\|/2`, x0 the seed's (the
pseudo-inverse is numerically singular: the law's gain :math:`1/\|G_H\|` is 10³ times
its value at the start), when no healthy actuator is left, or when the integrator fails
(held: V and G_H checked at each tick).

:func:`simulate` takes ``(scenario, config)`` as the braking loop's does: the scenario is a
:class:`sim.yaw.scenarios.YawScenario` (the faults and z(0)) or its name in
:data:`sim.yaw.scenarios.SCENARIOS`; the :class:`YawConfig` holds the scheme, the options
and the numerical set-up.

Examples
--------
>>> run = simulate("one_fault", YawConfig(scheme="RSMC", t_end=3.0))
>>> run.stop.kind, sorted(run.alarms), run.z.shape == (run.t.size, 12)
('horizon', [4], True)
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from vehicle_workbench.proofs.infra.errors import WorkbenchError
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.proofs.yaw.reldeg import REFERENCE_STATE
from vehicle_workbench.sim.solvers import Counter, IntegrationFailure, hold
from vehicle_workbench.sim.stop import Stop
from vehicle_workbench.sim.yaw.config import CONTROLLERS, YawConfig
from vehicle_workbench.sim.yaw.faults import Fault, fault_gains, fault_times
from vehicle_workbench.sim.yaw.functions import yaw_functions
from vehicle_workbench.sim.yaw.loop_functions import loop_functions, road_plant
from vehicle_workbench.sim.yaw.reference import reference_signals
from vehicle_workbench.sim.yaw.rsmc_control import rsmc_control, seed_gains
from vehicle_workbench.sim.yaw.run import SIGNALS, STATE_NAMES, YawRun
from vehicle_workbench.sim.yaw.scenarios import SCENARIOS, YawScenario

__all__ = ["YawConfig", "simulate", "initial_state", "singular_threshold", "V_MIN",
           "G_H_MIN_RATIO",
           "STEERING_CORNERS", "ALARM_THRESHOLD", "CONTROLLERS"]

#: corners of δ(t) (§4.3): the right-hand side is not smooth there
STEERING_CORNERS = (1.0, 5.0)
#: the alarm fires when |r_i| exceeds this (§4.3)
ALARM_THRESHOLD = 1.0
#: V (m/s) at which a run is stopped: (4.6) and the β equation divide by V
V_MIN = 1.0
#: ‖G_H‖ below this share of ‖G(x0)‖/2 (one wheel's |g| at x0) stops a run as singular
G_H_MIN_RATIO = 1e-3
WHEELS = (1, 2, 3, 4)
_T_CMD = SIGNALS.index("T_cmd_1")


def initial_state() -> tuple[float, ...]:
    """z(0): x(0) of §4.3, γd(0) = 0 (δ = 0 before t = 1), ζ(0) = ω(0)."""
    x0 = [float(v) for v in REFERENCE_STATE]
    return tuple(x0 + [0.0] + x0[3:])


class _Diverged(WorkbenchError):
    """Raised inside the integration; becomes the run's :class:`Stop` at time ``t``."""

    def __init__(self, kind: str, t: float, message: str, state: Sequence[float]):
        super().__init__(message)
        self.kind, self.t, self.state = kind, float(t), state


def _stop(kind: str, t: float, state, message: str) -> Stop:
    """A :class:`Stop` of this loop (its state named by :data:`sim.yaw.run.STATE_NAMES`)."""
    return Stop.of(kind, t, state, message, STATE_NAMES)


class _Loop:
    """The closed loop in one mode (healthy set), as right-hand side and recorder."""

    def __init__(self, config: YawConfig, faults: tuple[Fault, ...],
                 healthy: tuple[int, ...], segment: tuple[float, float],
                 scenario_gain: float = 1.0, road_adhesion: float = 1.0):
        p, s = yaw_parameters(), yaw_symbols()
        self.loop = loop_functions(config.tyre_units, config.mz_form)
        # the plant's torque-free ẋ on a road of μ times the seed's adhesion; the law's
        # φ, G keep the seed's road (YawScenario.road_adhesion)
        self.road = (None if road_adhesion == 1.0 else
                     (road_plant(config.tyre_units, config.mz_form), float(road_adhesion)))
        self.sig = reference_signals()
        self.law = rsmc_control(healthy)
        self.healthy = healthy
        self.faulty = tuple(i for i in WHEELS if i not in healthy)
        self.config = config
        # segments run between corners: on each, δ is one smooth piece and the fault
        # gains are constant (their values inside the segment also hold at its ends)
        inside = (segment[0] + segment[1]) / 2
        delta, delta_dot = self.sig.steering_piece(inside)
        if scenario_gain == 1.0:
            self.delta, self.delta_dot = delta, delta_dot
        else:  # a scaled lane change (YawScenario.steering_gain)
            self.delta = lambda t, f=delta: scenario_gain * f(t)
            self.delta_dot = lambda t, f=delta_dot: scenario_gain * f(t)
        self.gains = fault_gains(faults, inside)
        gains = seed_gains()
        self.k_2, self.eta, self.epsilon = gains["k_2"], gains["eta"], gains["epsilon"]
        self.J_w, self.a = float(p[s["J_w"]]), float(p[s["a_obs"]])
        self.dist = 1.0 if config.disturbance else 0.0

    def evaluate(self, t: float, z: Sequence[float], record: bool = False,
                 T_held: Sequence[float] | None = None):
        """ż (12,) at ``(t, z)``, and with ``record`` the signal row; ``T_held``: the
        commanded torques of a held controller instead of the law's at this instant."""
        sig = self.sig
        z = z.tolist() if isinstance(z, np.ndarray) else list(z)  # floats index faster
        x = z[:7]
        delta, delta_dot = self.delta(t), self.delta_dot(t)
        d, D = self.dist * sig.d(t), self.dist * sig.D(t)
        free, phi, G, damping = self.loop.evaluate(x, delta, delta_dot)
        if self.road is not None:   # the true plant; the law's model stays the seed's
            free = self.road[0](x, delta, self.road[1])
        free[2] += D  # γ̇ = F_γ + D; V̇, β̇, γ̇ have no u
        gd_dot, gd_ddot = sig.filter_rates(V=x[0], V_dot=free[0], delta=delta,
                                           delta_dot=delta_dot, gamma_d=z[7])
        e = x[2] - z[7]
        e_dot = free[2] - gd_dot
        sigma = e_dot + self.k_2 * e
        r = [x[3 + k] - z[8 + k] for k in range(4)]
        u_hat = [0.0] * 4
        for i in self.faulty:  # no longer commanded: T_cmd = 0, diagnosis (4.27)
            u_hat[i - 1] = -self.a * self.J_w * r[i - 1]
        if T_held is None:
            u_H = self.law(phi=phi, G=G, u_hat=u_hat, gamma_dd_d=gd_ddot, e_dot=e_dot,
                           sigma=sigma, rho=self.config.rho)
            T_cmd = [0.0] * 4
            for i, value in zip(self.healthy, u_H):
                T_cmd[i - 1] = float(value)
        else:
            T_cmd = list(T_held)
        T_act = [k * T for k, T in zip(self.gains, T_cmd)]
        x_dot = self.loop.with_torques(free, T_act)
        zeta_dot = [x_dot[3 + k] + (T_act[k] - T_cmd[k]) / self.J_w + self.a * r[k]
                    for k in range(4)]
        out = x_dot + [gd_dot] + zeta_dot
        if not math.isfinite(sum(out)):  # NaN or inf anywhere makes the sum non-finite
            raise _Diverged("non_finite", t,
                            f"non-finite right-hand side at t = {t:.6g} "
                            f"(state {np.array2string(np.asarray(z), precision=4)})", z)
        if not record:
            return out
        gamma_ddot = phi + sum(g * T for g, T in zip(G, T_act)) + d + damping * D
        sigma_dot = gamma_ddot - gd_ddot + self.k_2 * e_dot
        sat = max(-1.0, min(1.0, sigma / self.epsilon))
        G_H = [G[i - 1] for i in self.healthy]
        row = [x_dot[0], delta, d, D, gd_dot, gd_ddot, e, e_dot, sigma, sigma_dot,
               sigma_dot + (self.config.rho + self.eta) * sat, phi, damping,
               math.sqrt(sum(g * g for g in G_H)), *G, *T_cmd, *T_act, *r, *u_hat]
        return out, row

    def rhs(self, t, z, T_held: Sequence[float] | None = None):
        try:
            return self.evaluate(t, z, T_held=T_held)
        except (ZeroDivisionError, OverflowError, ValueError) as exc:  # math-module errors
            raise _Diverged("non_finite", t, f"{type(exc).__name__} ({exc}) in the "
                                             f"right-hand side at t = {t:.6g}", z) from exc

    def control(self, t: float, z: Sequence[float]) -> list[float]:
        """The law's commanded torques :math:`T_{cmd}` (4,) at ``(t, z)``, 0 off H."""
        try:
            _, row = self.evaluate(t, z, record=True)
        except (ZeroDivisionError, OverflowError, ValueError) as exc:
            raise _Diverged("non_finite", t, f"{type(exc).__name__} ({exc}) in the "
                                             f"control at t = {t:.6g}", z) from exc
        return row[_T_CMD:_T_CMD + 4]


@dataclass
class _Recorder:
    t: list = field(default_factory=list)
    z: list = field(default_factory=list)
    rows: list = field(default_factory=list)
    healthy: list = field(default_factory=list)

    def add(self, loop: _Loop, times, states, T_held=None):
        for k, tk in enumerate(times):
            _, row = loop.evaluate(tk, states[:, k], record=True, T_held=T_held)
            self.t.append(tk)
            self.z.append(states[:, k])
            self.rows.append(row)
            self.healthy.append([i in loop.healthy for i in WHEELS])


def _events(loop: _Loop, alarmed: set[int], g_min: float):
    out, names = [], []
    for i in WHEELS:
        if i in alarmed:
            continue
        def ev(t, z, i=i):
            return abs(z[2 + i] - z[7 + i]) - ALARM_THRESHOLD
        ev.terminal, ev.direction = True, 1
        out.append(ev)
        names.append(("alarm", i))
    speed = lambda t, z: z[0] - V_MIN  # noqa: E731
    speed.terminal, speed.direction = True, -1
    G_of, healthy = loop.loop.G, loop.healthy

    def singular(t, z):
        try:
            G = G_of(z[:7].tolist(), loop.delta(t))
        except (ZeroDivisionError, OverflowError, ValueError) as exc:
            raise _Diverged("non_finite", t,
                            f"{type(exc).__name__} ({exc}) in G at t = {t:.6g}", z) from exc
        return math.sqrt(sum(G[i - 1] ** 2 for i in healthy)) - g_min
    singular.terminal, singular.direction = True, -1
    return out + [speed, singular], names + [("V_to_zero", 0), ("singular_G_H", 0)]


def singular_threshold(tyre_units: str, mz_form: str) -> float:
    """‖G_H‖ at which a run stops: :data:`G_H_MIN_RATIO` ‖G(x0)‖/2 at the seed's x(0)."""
    G = loop_functions(tyre_units, mz_form).G(list(initial_state()[:7]), 0.0)
    return G_H_MIN_RATIO * math.hypot(*G) / 2


def simulate(scenario: YawScenario | str, config: YawConfig = YawConfig()) -> YawRun:
    """Integrate the closed loop of a scenario from its z(0) to ``t_end``.

    Parameters
    ----------
    scenario : YawScenario or str
        The faults and z(0) (``z0 = None``: :func:`initial_state`), or the name of a
        scenario in :data:`sim.yaw.scenarios.SCENARIOS`.
    config : YawConfig
        Scheme, options and numerical set-up.

    Returns
    -------
    YawRun
        The states and every signal on the recording grid, the alarm times and why the
        run stopped.
    """
    scenario = SCENARIOS[scenario] if isinstance(scenario, str) else scenario
    if config.controller == "held":
        return _simulate_held(scenario, config)
    faults = scenario.faults
    z = np.array(initial_state() if scenario.z0 is None else scenario.z0, dtype=float)
    t_end = config.t_end
    corners = sorted({*STEERING_CORNERS, *fault_times(faults), t_end})
    corners = [c for c in corners if 0 < c <= t_end]
    grid = np.linspace(0.0, t_end, int(round(t_end / config.dt_record)) + 1)
    g_min = singular_threshold(config.tyre_units, config.mz_form)
    healthy, alarms, switches = WHEELS, {}, []
    rec, nfev, t = _Recorder(), 0, 0.0
    stop = None
    while t < t_end:
        if not np.all(np.isfinite(z)):
            stop = _stop("non_finite", t, z, f"non-finite state at t = {t:.6g}: {z}")
            break
        hi = next(c for c in corners if c > t)
        loop = _Loop(config, faults, healthy, (t, hi), scenario.steering_gain,
                     scenario.road_adhesion)
        events, names = _events(loop, set(alarms), g_min)
        times = np.concatenate([[t], grid[(grid > t) & (grid < hi)], [hi]])
        try:
            sol = solve_ivp(loop.rhs, (t, hi), z, method=config.method, t_eval=times,
                            events=events, rtol=config.rtol, atol=config.atol)
        except _Diverged as exc:
            stop = _stop(exc.kind, exc.t, exc.state, str(exc))  # the segment's samples are lost
            break
        nfev += sol.nfev
        seg_t, seg_z = sol.t, sol.y
        fired = [(float(te[0]), names[k], ye[0]) for k, (te, ye)
                 in enumerate(zip(sol.t_events, sol.y_events)) if len(te)]
        if fired:
            te, _, ze = min(fired, key=lambda f: f[0])
            seg_t, seg_z = np.append(seg_t, te), np.column_stack([seg_z, ze])
        rec.add(loop, seg_t, seg_z)
        if sol.status == -1:
            stop = _stop("integrator", seg_t[-1], seg_z[:, -1],
                         f"integrator failed: {sol.message}")
            break
        if not fired:
            t, z = hi, sol.y[:, -1]
            continue
        t = min(f[0] for f in fired)
        z = next(f[2] for f in fired if f[0] == t)
        ends = [f for f in fired if f[0] == t and f[1][0] != "alarm"]
        for f in fired:
            if f[0] == t and f[1][0] == "alarm":
                alarms[f[1][1]] = t
        if ends:
            kind = ends[0][1][0]
            stop = _stop(kind, t, z, _stop_message(kind, t, z, healthy, config))
            break
        if config.scheme == "RSMC":
            new = tuple(i for i in healthy if i not in alarms)
            if not new:
                stop = _stop("no_healthy", t, z,
                             f"every actuator alarmed by t = {t:.6g} s (k = 0)")
                break
            if new != healthy:
                switches.append((t, new))
            healthy = new
    if stop is None:
        stop = _stop("horizon", t_end, z, f"t_end = {t_end:g} s reached")
    return YawRun.from_records(rec.t, rec.z, rec.rows, rec.healthy, SIGNALS, config, scenario,
                               dict(alarms), tuple(switches), stop, nfev)


class _Segments:
    """The :class:`_Loop` of each (healthy set, smooth piece between corners), made once."""

    def __init__(self, config: YawConfig, faults: tuple[Fault, ...], corners: list[float],
                 gain: float = 1.0, road_adhesion: float = 1.0):
        self.config, self.faults, self.corners, self.loops = config, faults, corners, {}
        self.gain, self.road_adhesion = gain, road_adhesion

    def at(self, t0: float, t1: float, healthy: tuple[int, ...]) -> _Loop:
        """The loop of the piece containing the open interval (t0, t1)."""
        mid = (t0 + t1) / 2
        lo = max([0.0] + [c for c in self.corners if c <= mid])
        hi = min([c for c in self.corners if c > mid], default=self.config.t_end)
        key = (healthy, lo, hi)
        if key not in self.loops:
            self.loops[key] = _Loop(self.config, self.faults, healthy, (lo, hi), self.gain,
                                    self.road_adhesion)
        return self.loops[key]


def _alarm_time(loop: _Loop, wheel: int, t0: float, z0: np.ndarray, t1: float, T: list,
                config: YawConfig, iterations: int = 40) -> tuple[float, np.ndarray]:
    """Where |r_wheel| reaches the alarm threshold inside [t0, t1] under the held T (bisection,
    re-integrating from the hold's start ``(t0, z0)``): the time and the state there."""
    def state(t):
        if t <= t0:
            return z0
        return hold(lambda s, y: np.array(loop.rhs(s, y, T)), t0, t - t0, z0, t - t0,
                    config.rtol, config.atol)[0]
    lo, hi, z_hi = t0, t1, None
    for _ in range(iterations):
        mid = (lo + hi) / 2
        z_mid = state(mid)
        if abs(z_mid[2 + wheel] - z_mid[7 + wheel]) >= ALARM_THRESHOLD:
            hi, z_hi = mid, z_mid
        else:
            lo = mid
    return hi, (state(hi) if z_hi is None else z_hi)


def _simulate_held(scenario: YawScenario, config: YawConfig) -> YawRun:
    """:func:`simulate` with the law held for ``config.hold`` (the ``held`` controller)."""
    faults, h, t_end = scenario.faults, config.hold, config.t_end
    z = np.array(initial_state() if scenario.z0 is None else scenario.z0, dtype=float)
    corners = sorted(c for c in {*STEERING_CORNERS, *fault_times(faults)} if 0 < c < t_end)
    grid = np.linspace(0.0, t_end, int(round(t_end / config.dt_record)) + 1)
    g_min = singular_threshold(config.tyre_units, config.mz_form)
    segments = _Segments(config, faults, corners, scenario.steering_gain,
                         scenario.road_adhesion)
    counter = Counter()
    healthy, alarms, switches = WHEELS, {}, []
    rec, calls, dt, stop, T, loop = _Recorder(), 0, h, None, [0.0] * 4, None
    steps = int(math.ceil(t_end / h - 1e-9))
    tol = 1e-9 * h
    for k in range(steps):
        t, t_next = k * h, min((k + 1) * h, t_end)
        if not np.all(np.isfinite(z)):
            stop = _stop("non_finite", t, z, f"non-finite state at t = {t:.6g}: {z}")
            break
        if z[0] <= V_MIN:
            stop = _stop("V_to_zero", t, z, _stop_message("V_to_zero", t, z, healthy, config))
            break
        lo, hi = np.searchsorted(grid, (t - tol, t_next - tol))
        on_tick = lo < hi and grid[lo] <= t + tol
        inside = grid[lo + on_tick:hi].tolist()     # recording times inside the hold
        points = sorted({*inside, *(c for c in corners if t + tol < c < t_next - tol), t_next})
        loop = segments.at(t, points[0], healthy)
        try:
            G = loop.loop.G(z[:7].tolist(), loop.delta(t))
            if math.sqrt(sum(G[i - 1] ** 2 for i in healthy)) <= g_min:
                stop = _stop("singular_G_H", t, z,
                             _stop_message("singular_G_H", t, z, healthy, config))
                break
            T = loop.control(t, z)          # the tick: the law from the measured z(t_k)
        except (_Diverged, ZeroDivisionError, OverflowError, ValueError) as exc:
            stop = _stop("non_finite", t, z, str(exc))
            break
        calls += 1
        if on_tick:
            rec.add(loop, [t], z[:, None], T_held=T)
        s, fired = t, {}
        try:
            for p in points:
                piece = segments.at(s, p, healthy)
                z_s = z
                z, dt = hold(lambda ts, y, f=piece.rhs, u=T: np.array(f(ts, y, u)), s, p - s,
                             z_s, dt, config.rtol, config.atol, counter=counter)
                calls += 1
                for i in WHEELS:
                    if i in alarms or i in fired:
                        continue
                    if abs(z[2 + i] - z[7 + i]) >= ALARM_THRESHOLD:
                        fired[i] = _alarm_time(piece, i, s, z_s, p, T, config)
                        rec.add(piece, [fired[i][0]], fired[i][1][:, None], T_held=T)
                if p in inside or (p == t_end and abs(grid[-1] - p) <= tol):
                    rec.add(piece, [p], z[:, None], T_held=T)
                dt = min(dt, h)
                s = p
        except _Diverged as exc:
            stop = _stop(exc.kind, exc.t, exc.state, str(exc))
            break
        except IntegrationFailure as exc:
            stop = _stop("integrator", s, z, f"integrator failed inside the hold: {exc}")
            break
        for i, (ta, _) in sorted(fired.items(), key=lambda f: f[1][0]):
            alarms[i] = ta
        if fired and config.scheme == "RSMC":      # the controller learns of it at t_next
            new = tuple(i for i in healthy if i not in alarms)
            if not new:
                stop = _stop("no_healthy", t_next, z,
                             f"every actuator alarmed by t = {t_next:.6g} s (k = 0)")
                break
            if new != healthy:
                switches.append((t_next, new))
            healthy = new
    if stop is None:
        stop = _stop("horizon", t_end, z, f"t_end = {t_end:g} s reached")
    elif loop is not None and np.all(np.isfinite(z)) and (not rec.t or rec.t[-1] < stop.t):
        rec.add(loop, [stop.t], z[:, None], T_held=T)     # the state the run stopped in
    nfev = 6 * (counter.accepted + counter.rejected) + 2 * calls
    return YawRun.from_records(rec.t, rec.z, rec.rows, rec.healthy, SIGNALS, config, scenario,
                               dict(alarms), tuple(switches), stop, nfev)


def _stop_message(kind: str, t: float, z, healthy, config: YawConfig) -> str:
    if kind == "V_to_zero":
        return f"V fell to {V_MIN:g} m/s at t = {t:.6g} s"
    slips = ", ".join(f"{lam:.4f}" for lam in yaw_functions(config.tyre_units, config.mz_form)
                      .slip(z[:7]))
    return (f"G_H of H = {set(healthy)} numerically singular (||G_H|| <= {G_H_MIN_RATIO:g} "
            f"x |g(x0)|) at t = {t:.6g} s; wheel slips {slips}")
