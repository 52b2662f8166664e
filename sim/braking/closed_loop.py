r"""The chapter-3 closed loop (§3.3.3): SDRE0, SDRE1 and SDRE+ISMC with a 1 kHz held controller.

Plant (``spec/braking-model.md``): :math:`\dot e_1 = f_1 + G_1(I + \Delta G)u + d` with
:math:`\Delta G = \mathrm{diag}(0,0,0,-0.4)`, :math:`d = 0.5\sin(20t)` on the λrl row for
the uncertain plant (SDRE1, SDRE+ISMC) and :math:`\Delta G = 0, d = 0` for SDRE0.

Controller, at every tick :math:`t_k = kh` (h = 1 ms), from the measured state:

* SDC pair of option ``bias``: ``cancel``: :math:`(A_1, G_1)`,
  :math:`u_0 = -R^{-1}G_1^TPe_1 - (G_1[3{:}7,:])^{-1}b[3{:}7]`; ``augment``:
  :math:`A = [[A_1, b/e_8], [0, -k_1]]`, :math:`B = [G_1; 0]`, :math:`e_8 = e^{-k_1t}`,
  :math:`Q_{aug} = \mathrm{blkdiag}(Q, 0)`, :math:`u_0 = -R^{-1}B^TP[e_1; e_8]`; P from
  the warm-started Newton–Kleinman solver of :mod:`sim.solvers._riccati` (verified,
  fallbacks counted);
* SDRE+ISMC adds :math:`u_1` of :mod:`sim.braking.ismc`, with
  :math:`\sigma_k = D_s[e_1(t_k) - e_1(0) - z(t_k)]`, :math:`\dot z = f_1(e_1) + G_1(e_1)u_0`
  integrated with the plant (the integral of (3.12));
* the actuators (option ``actuators``): ``ideal`` (the seed's reading) deliver the law's
  :math:`u = u_0 + u_1` as commanded; ``saturated`` clip it, after the law, to what a
  steering actuator and a brake can deliver (:func:`actuator_limits`):
  :math:`|\delta_S| \le 0.2` rad (the steering envelope of
  :data:`proofs.braking.parameters.ENVELOPE`) and
  :math:`0 \le T_\alpha \le` :data:`BRAKE_CAPACITY` :math:`\cdot c_1F_{z\alpha}R_w`
  (a brake cannot drive the wheel); the SDRE, the integral z and the ISMC compute as
  before, from :math:`u_0`, and the run records both the law's demand and the held,
  delivered command;
* the control is held on :math:`[t_k, t_k + h)` and the plant (with z and the state cost)
  integrated inside the hold by Dormand–Prince 5(4) with error control
  (:mod:`sim.solvers._dopri5`; ``rtol``, steps at most ``max_step``).

A run ends at ``t_end`` (3 s), when :math:`V_x < ` ``v_stop`` (0.5 m/s: the model is
singular at :math:`V_x = 0`), or with a recorded failure (:class:`sim.stop.Stop`).

:func:`simulate` takes ``(scenario, config)`` as the yaw loop's does: the scenario is a
:class:`sim.braking.scenarios.BrakingScenario` or its name in
:data:`sim.braking.scenarios.CASES` (which plant, whether the ISMC acts); the
:class:`BrakingConfig` holds the interpretation options, the numerical set-up and the
initial state.  Its steps are private helpers: :class:`_Controller` (one tick of the
held law), :class:`_Plant` (the integration inside a hold and the checks after it) and
:class:`_Recorder` (the tick signals, the cost and the final :class:`BrakingRun`).

Examples
--------
>>> run = simulate("SDRE0", BrakingConfig(t_end=0.01))
>>> run.stop.kind, run.x.shape, run.care.fallbacks
('horizon', (10, 7), 0)
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.integrate import solve_ivp

from vehicle_workbench.proofs.braking.parameters import (
    ENVELOPE,
    braking_parameters,
    braking_symbols,
    initial_state,
    seed_weights,
)
from vehicle_workbench.sim.braking.config import BrakingConfig
from vehicle_workbench.sim.braking.functions import PARAMETER_NAMES
from vehicle_workbench.sim.braking.ismc import disturbance_spec, ismc_law, seed_delta_G
from vehicle_workbench.sim.braking.loop_functions import loop_functions
from vehicle_workbench.sim.braking.run import BLOW_UP, STATE_NAMES, BrakingRun
from vehicle_workbench.sim.braking.scenarios import CASES, BrakingScenario
from vehicle_workbench.sim.solvers import (
    Counter,
    IntegrationFailure,
    NewtonKleinmanCare,
    RiccatiFailure,
    care,
    hold,
)
from vehicle_workbench.sim.stop import Stop

__all__ = ["BrakingConfig", "simulate", "sdc_pair", "sdre_law", "sdre_u0", "x0", "weights",
           "ACTUATORS", "BRAKE_CAPACITY", "actuator_limits", "actuator_gain"]

#: the actuator readings of option ``braking.actuators``
ACTUATORS = ("ideal", "saturated")

#: a brake's largest torque as a multiple of :math:`c_1F_zR_w`, the most the road can react
#: (:math:`\mu \le c_1`: the bracket of the friction curve stays below :math:`c_1` and its
#: exponential below 1).  1.5, not 1: the brake must also decelerate the wheel itself
#: (:math:`J_w\dot\omega`, about 7 % of :math:`c_1F_zR_w` at 1 g), and a brake is sized
#: to lock a wheel on the driest road with margin; at 1.0 the nominal SDRE0 run, which
#: needs up to 354 N m at the front wheel and 389 N m at the rear ones against
#: :math:`c_1F_zR_w` = 325 and 370 N m, would saturate, and the option would test the
#: brake's size, not the sign and steering the seed's runs ask of their actuators.
BRAKE_CAPACITY = 1.5


def x0() -> np.ndarray:
    """e1(0) = [30, 0, 0, 1e-4, -0.1, -0.1, -0.1] (§3.3.2)."""
    return np.array([float(v) for v in initial_state()])


def weights() -> tuple[np.ndarray, np.ndarray]:
    """Q and R of §3.3.2 as float arrays."""
    Q, R = seed_weights()
    return np.array(Q.tolist(), dtype=float), np.array(R.tolist(), dtype=float)


@cache
def _k1() -> float:
    return float(braking_parameters()[braking_symbols()["k_1"]])


@cache
def actuator_limits() -> tuple[np.ndarray, np.ndarray]:
    r"""Lower and upper limits of :math:`u = [\delta_S, T_f, T_{rr}, T_{rl}]` under
    ``saturated`` actuators.

    :math:`|\delta_S| \le 0.2` rad, the steering envelope (``ENVELOPE["delta"]``), and
    :math:`0 \le T_\alpha \le` :data:`BRAKE_CAPACITY` :math:`\cdot c_1F_{z\alpha}R_w`
    (rad, N m).

    Examples
    --------
    >>> lo, hi = actuator_limits()
    >>> lo.tolist(), hi.round(1).tolist()
    ([-0.2, 0.0, 0.0, 0.0], [0.2, 487.3, 555.2, 555.2])
    """
    p, s = braking_parameters(), braking_symbols()
    road = [float((s["c_1"] * s[f"F_z{w}"] * s["R_w"]).xreplace(p)) for w in ("f", "rr", "rl")]
    d_lo, d_hi = ENVELOPE["delta"]
    return (np.array([d_lo, 0.0, 0.0, 0.0]),
            np.array([d_hi] + [BRAKE_CAPACITY * r for r in road]))


_ROWS, _COLS = np.arange(3, 7), np.arange(4)
_LIMITS = np.array(list(BLOW_UP.values()))


def sdc_pair(lf, x, t: float, bias: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The SDRE pair of option ``bias`` at state ``x`` and time ``t`` (``e8 = exp(-k1 t)``),
    with the bias b and the G1 entries g: ``(A, B, b, g)``."""
    A1, b, g = lf.pair(x)
    n = 8 if bias == "augment" else 7
    A, B = np.zeros((n, n)), np.zeros((n, 4))
    A[:7, :7] = A1
    B[_ROWS, _COLS] = g
    if bias == "augment":
        k1 = _k1()
        A[:7, 7] = b / math.exp(-k1 * t)
        A[7, 7] = -k1
    elif bias != "cancel":
        raise ValueError(f"unknown bias option {bias!r}")
    return A, B, b, g


def sdre_law(P, B, x, b, g, t: float, bias: str, Rinv) -> np.ndarray:
    r""":math:`u_0`: ``cancel``: :math:`-R^{-1}G_1^TPe_1 - (G_1[3{:}7,:])^{-1}b[3{:}7]`
    (:math:`G_1[3{:}7,:] = \mathrm{diag}(g)`); ``augment``: :math:`-R^{-1}B^TP[e_1; e_8]`."""
    K = Rinv @ B.T @ P
    if bias == "augment":
        return -K @ np.r_[x, math.exp(-_k1() * t)]
    return -K @ x - b[3:7] / g


def sdre_u0(x, config: BrakingConfig = BrakingConfig(), t: float = 0.0) -> np.ndarray:
    """The SDRE control at one state from a full (verified) CARE solve, no warm start.

    Raises
    ------
    RiccatiFailure
        Where no verified stabilizing solution exists (e.g. an unstabilizable state).
    """
    lf = loop_functions(config.friction_velocity, config.sdc_force)
    A, B, b, g = sdc_pair(lf, np.asarray(x, dtype=float), t, config.bias)
    Q, R = weights()
    Qc = np.zeros(A.shape)
    Qc[:7, :7] = Q
    P = care(A, B, Qc, R).P
    return sdre_law(P, B, x, b, g, t, config.bias, np.linalg.inv(R))


def _stop(kind: str, t: float, state, message: str) -> Stop:
    """A :class:`Stop` of this loop (its state named by :data:`STATE_NAMES`)."""
    return Stop.of(kind, t, state, message, STATE_NAMES)


def actuator_gain(scenario: BrakingScenario, config: BrakingConfig) -> np.ndarray:
    """I + ΔG, what the plant receives of a commanded u: ΔG the seed's times
    ``config.delta_G_scale`` on the uncertain plant, 0 on the nominal one."""
    return np.eye(4) + (config.delta_G_scale * seed_delta_G() if scenario.uncertain else 0.0)


def _plant_rhs(lf, uncertain: bool, road_adhesion: float = 1.0,
               disturbance_scale: float = 1.0):
    r"""The right-hand side inside a hold, ``f(t, y, ua, u0)``, of
    :math:`y = [e_1, z, q]`: :math:`\dot e_1 = f_1 + G_1u_a + d`, :math:`\dot z = (f_1 +
    G_1u_0)[3{:}7]`, :math:`\dot q = e_1^TQe_1` (scalar code: the hot path); d's
    amplitude times ``disturbance_scale``."""
    plant, p = lf.plant_list, list(lf.default)
    if road_adhesion != 1.0:  # the road's peak friction c1 (the controller keeps the seed's)
        p[PARAMETER_NAMES.index("c_1")] *= road_adhesion
    amp, omega, row = disturbance_spec() if uncertain else (0.0, 0.0, 6)
    amp *= disturbance_scale
    q0, q1, q2, q3, q4, q5, q6 = np.diag(weights()[0]).tolist()

    def rhs(t, yy, ua, u0):
        xl = yy[:7].tolist()
        f0, f1, f2, f3, f4, f5, f6, g0, g1, g2, g3 = plant(xl, p)   # f1 and the G1 entries
        a, b, c, d = ua
        z0, z1, z2, z3 = u0
        xd = [f0, f1, f2, f3 + g0 * a, f4 + g1 * b, f5 + g2 * c, f6 + g3 * d]
        xd[row] += amp * math.sin(omega * t)
        v, vy, r, de, e5, e6, e7 = xl
        q = (q0 * v * v + q1 * vy * vy + q2 * r * r + q3 * de * de + q4 * e5 * e5
             + q5 * e6 * e6 + q6 * e7 * e7)
        return np.array(xd + [f3 + g0 * z0, f4 + g1 * z1, f5 + g2 * z2, f6 + g3 * z3, q])
    return rhs


def _after_hold(x, y, t: float, config: BrakingConfig) -> Stop | None:
    """The checks at the end of a hold: finite, inside BLOW_UP, V_x above v_stop."""
    h = config.hold
    if not np.all(np.isfinite(y)):
        return _stop("non_finite", t + h, y[:7], "non-finite state after the hold")
    out = np.abs(y[:7]) > _LIMITS
    if out.any():
        names = ", ".join(np.array(list(BLOW_UP))[out])
        return _stop("blown_up", t + h, y[:7], f"|{names}| beyond BLOW_UP")
    if y[0] < config.v_stop:
        frac = float((x[0] - config.v_stop) / (x[0] - y[0]))
        return _stop("v_stop", t + frac * h, y[:7], f"V_x < {config.v_stop:g} m/s")
    return None


@dataclass(frozen=True)
class _Tick:
    """What the controller decided at one tick: the held control and its parts."""

    u: np.ndarray
    u_actual: np.ndarray
    u0: np.ndarray
    u1: np.ndarray
    sigma: np.ndarray
    w: np.ndarray
    rho: float
    abscissa: float
    P_norm: float
    u_demand: np.ndarray


class _Controller:
    """The held controller of one run: SDC pair, CARE, SDRE law and (with ISMC) u1."""

    def __init__(self, scenario: BrakingScenario, config: BrakingConfig):
        self.config, self.ismc = config, scenario.ismc
        self.lf = loop_functions(config.friction_velocity, config.sdc_force)
        self.law = ismc_law(config.ds_coupling)
        Q, self.R = weights()
        self.Rinv = np.linalg.inv(self.R)
        n = 8 if config.bias == "augment" else 7
        Qc = np.zeros((n, n))
        Qc[:7, :7] = Q
        self.solver = NewtonKleinmanCare(Qc, self.R, backends=config.care_backends)
        self.gain_actual = actuator_gain(scenario, config)
        self.Dinv = np.linalg.inv(self.law.D)
        if config.actuators not in ACTUATORS:
            raise ValueError(f"unknown actuators option {config.actuators!r}")
        self.limits = actuator_limits() if config.actuators == "saturated" else None

    def tick(self, x: np.ndarray, t: float, e_init: np.ndarray, z: np.ndarray) -> _Tick | Stop:
        """The control at tick ``t`` from the measured ``x`` and the integral ``z``.

        Returns
        -------
        _Tick or Stop
            The decision, or the stop when the state, the SDC pair, the CARE or the
            control fails.
        """
        config, law, solver = self.config, self.law, self.solver
        if not np.all(np.isfinite(x)):
            return _stop("non_finite", t, x, "non-finite state")
        try:
            A, B, b, g = sdc_pair(self.lf, x, t, config.bias)
            if config.riccati == "full":
                solver.reset()          # no warm start: a full solve every tick
            P = solver.solve(A, B)
        except ArithmeticError as exc:
            return _stop("non_finite", t, x, f"SDC pair: {type(exc).__name__}: {exc}")
        except (RiccatiFailure, np.linalg.LinAlgError) as exc:
            return _stop("riccati", t, x, f"no verified CARE solution: {exc}")
        u0 = sdre_law(P, B, x, b, g, t, config.bias, self.Rinv)
        sigma = law.D @ (x[3:7] - e_init[3:7] - z)
        w = g * (law.D.T @ sigma)
        u1, rho = np.zeros(4), math.nan
        if self.ismc:
            # ||(D diag g)^-1||_2 = ||diag(1/g) D^-1||_2 (max 1/|g| when D = I)
            Dinv = self.Dinv
            N = (float(np.max(1 / np.abs(g))) if law.c == 0 else
                 math.sqrt(np.linalg.eigvalsh(Dinv.T @ (Dinv / (g * g)[:, None]))[-1]))
            rho = law.gain(u0, None, N)
            u1 = law.u1(w, rho, config.eps)
        demand = u0 + u1
        if not np.all(np.isfinite(demand)):
            return _stop("non_finite", t, x, f"non-finite control u = {demand}")
        # the actuators: the law's demand as commanded, or saturated to what they deliver
        u = demand if self.limits is None else np.clip(demand, *self.limits)
        ua = self.gain_actual @ u
        return _Tick(u, ua, u0, u1, sigma, w, rho, solver.abscissa,
                     math.sqrt(float(P.ravel() @ P.ravel())), demand)


class _Plant:
    r"""The plant inside the holds: :math:`y = [e_1, z, q]` integrated by Dormand–Prince,
    the step size carried from hold to hold, the steps counted."""

    def __init__(self, scenario: BrakingScenario, config: BrakingConfig, lf):
        self.config = config
        self.rhs = _plant_rhs(lf, scenario.uncertain, config.road_adhesion,
                              config.disturbance_scale)
        self.dt, self.counter = config.max_step, Counter()
        self.atol = np.r_[np.full(11, 1e-10), 1e-6]  # states and z; the cost integral (J ~ 1e6)

    def hold(self, x: np.ndarray, y: np.ndarray, t: float, tick: _Tick
             ) -> tuple[np.ndarray, Stop | None]:
        """``y`` at ``t + h`` under the held control, and the stop if the hold ends the run.

        On an integration failure ``y`` is returned unchanged (the state at ``t``).
        """
        config, rhs = self.config, self.rhs
        ual, u0l = tick.u_actual.tolist(), tick.u0.tolist()
        try:
            if config.integrator == "radau":
                sol = solve_ivp(lambda ts, yy: rhs(ts, yy, ual, u0l), (t, t + config.hold), y,
                                method="Radau", rtol=config.rtol, atol=self.atol,
                                max_step=config.max_step)
                if sol.status != 0:
                    raise IntegrationFailure(f"Radau: {sol.message}")
                y, dt = sol.y[:, -1], self.dt
            else:
                y, dt = hold(lambda ts, yy: rhs(ts, yy, ual, u0l), t, config.hold, y, self.dt,
                             config.rtol, self.atol, counter=self.counter)
        except IntegrationFailure as exc:
            return y, _stop("integrator", t, x, f"inside the hold: {exc}")
        except ArithmeticError as exc:   # math overflow / division by zero in the plant
            return y, _stop("non_finite", t, x, f"plant: {type(exc).__name__}: {exc}")
        self.dt = min(dt, config.max_step)
        return y, _after_hold(x, y, t, config)


_SIGNALS = ("u", "u_actual", "u0", "u1", "sigma", "w", "u_demand")


class _Recorder:
    """The tick signals (NaN-filled up to ``steps``), the control costs, the result."""

    def __init__(self, steps: int, h: float, R: np.ndarray):
        self.h, self.R, self.done = h, R, 0
        self.signals = {key: np.full((steps, 4), np.nan) for key in _SIGNALS}
        self.x, self.rho = np.full((steps, 7), np.nan), np.full(steps, np.nan)
        self.diag = np.full((steps, 2), np.nan)      # closed-loop abscissa, ||P||_F
        self.J_u_cmd = self.J_u_act = 0.0

    def add(self, k: int, x: np.ndarray, tick: _Tick) -> None:
        r"""Record tick ``k`` and add its hold's control cost :math:`h\,u^TRu`."""
        self.x[k], self.rho[k] = x, tick.rho
        self.diag[k] = tick.abscissa, tick.P_norm
        for key in _SIGNALS:
            self.signals[key][k] = getattr(tick, key)
        self.done = k + 1
        self.J_u_cmd += self.h * float(tick.u @ self.R @ tick.u)
        self.J_u_act += self.h * float(tick.u_actual @ self.R @ tick.u_actual)

    def run(self, scenario: BrakingScenario, config: BrakingConfig, y: np.ndarray, stop: Stop,
            controller: _Controller, plant: _Plant, start: float) -> BrakingRun:
        """The :class:`BrakingRun` of the recorded ticks, ``y`` the last integrated state."""
        J_x, sl, h, stats = float(y[11]), slice(0, self.done), self.h, controller.solver.stats
        return BrakingRun(
            scenario=scenario, config=config, t=np.arange(self.done) * h, x=self.x[sl].copy(),
            **{key: self.signals[key][sl].copy() for key in _SIGNALS}, rho=self.rho[sl].copy(),
            abscissa=self.diag[sl, 0].copy(), P_norm=self.diag[sl, 1].copy(),
            x_end=np.array(stop.state), t_stop=stop.t, J_cmd=J_x + self.J_u_cmd,
            J_act=J_x + self.J_u_act, stop=stop, care=stats,
            fallback_times=tuple(s * h for s, _ in stats.fallback_log),
            steps=(plant.counter.accepted, plant.counter.rejected),
            seconds=time.perf_counter() - start)


def simulate(scenario: BrakingScenario | str, config: BrakingConfig = BrakingConfig()
             ) -> BrakingRun:
    """Run one case under ``config``: at each tick control, record, hold, check.

    Parameters
    ----------
    scenario : BrakingScenario or str
        The case, or its name in :data:`sim.braking.scenarios.CASES` (``SDRE0``,
        ``SDRE1``, ``SDRE+ISMC``).
    config : BrakingConfig
        Options, numerical set-up and initial state.

    Returns
    -------
    BrakingRun
        Sampled signals, the costs, the Riccati statistics and the :class:`Stop`.
    """
    scenario = CASES[scenario] if isinstance(scenario, str) else scenario
    if config.riccati not in ("nk", "full"):
        raise ValueError(f"unknown riccati solver {config.riccati!r}")
    start = time.perf_counter()
    controller = _Controller(scenario, config)
    plant = _Plant(scenario, config, controller.lf)
    h, steps = config.hold, int(round(config.t_end / config.hold))
    rec = _Recorder(steps, h, controller.R)
    e_init = x0() if config.e1_0 is None else np.array(config.e1_0, dtype=float)
    y = np.zeros(12)            # [e1 (7), z = integral of (f1 + G1 u0)[3:7] (4), e1'Qe1 (1)]
    y[:7] = e_init
    for k in range(steps):
        t = k * h
        x = y[:7].copy()
        tick = controller.tick(x, t, e_init, y[7:11])
        if isinstance(tick, Stop):
            stop = tick
            break
        rec.add(k, x, tick)
        y, stop = plant.hold(x, y, t, tick)
        if stop is not None:
            break
    else:
        stop = _stop("horizon", steps * h, y[:7], f"t_end = {config.t_end:g} s reached")
    return rec.run(scenario, config, y, stop, controller, plant, start)
