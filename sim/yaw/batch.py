r"""Many chapter-4 runs at once: the held (1 kHz) closed loop, vectorised over a batch.

A falsification campaign needs thousands of runs of the loop of
:mod:`sim.yaw.closed_loop`; one run there is a few hundred thousand scalar calls of the
generated functions.  Here the *same* generated expressions (the proofs' model, filter,
law (4.24) and observer (4.27), lambdified with numpy instead of ``math``) are evaluated
on arrays holding one entry per run, so one call advances every run of the batch.

The loop is the ``held`` controller of :func:`sim.yaw.closed_loop.simulate`, tick for
tick: at :math:`t_k = kh` the law computes :math:`T_{cmd}` from the measured z(t_k) and
holds it on :math:`[t_k, t_{k+1})`; vehicle, filter and observer are continuous.  What
differs is the integrator across a hold: one classical Runge–Kutta (RK4) step of h
(1 ms) instead of adaptive Dormand–Prince, so every run of the batch takes the same
steps (h λ ≈ −1 for the filter pole −1/τ = −1000, inside RK4's stability interval
[−2.78, 0]).  A hold that contains a fault onset of a run is split there for that run
(two RK4 steps, the gains of each side), as the single-run simulator splits at its
corners.  An alarm (|r_i| ≥ 1 at the end of a hold) is reported at the time where the
linear interpolation of |r_i| across the hold reaches 1; the RSMC learns of it, and
switches, at the next tick, exactly as the single-run held loop.  Runs stop as there
(:data:`sim.yaw.closed_loop.V_MIN`, singular :math:`G_H`, a non-finite state), each
on its own: a stopped run is frozen and its stop recorded.

:func:`simulate_batch` returns the states and the commanded and delivered torques on
the recording grid (``dt_record``), the alarms and the stops; ``tests/sim/yaw/
test_batch.py`` holds it to :func:`sim.yaw.closed_loop.simulate` (``controller="held"``).

Examples
--------
>>> from vehicle_workbench.sim.yaw.config import YawConfig
>>> from vehicle_workbench.sim.yaw.scenarios import SCENARIOS
>>> out = simulate_batch([SCENARIOS["one_fault"]] * 2, YawConfig(controller="held", t_end=0.2))
>>> out.z.shape, out.stops[0].kind
((2, 41, 12), 'horizon')
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.infra.errors import InvalidArgument
from vehicle_workbench.proofs.yaw.beta_bound import (
    gamma_ss_expr,
    steering_signal,
    time_speed_symbols,
)
from vehicle_workbench.proofs.yaw.disturbance import disturbance_integral
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols
from vehicle_workbench.proofs.yaw.reldeg import relative_degree
from vehicle_workbench.proofs.yaw.rsmc_law import law_symbols, rsmc_law
from vehicle_workbench.sim.stop import Stop
from vehicle_workbench.sim.yaw.closed_loop import (
    ALARM_THRESHOLD,
    V_MIN,
    initial_state,
    singular_threshold,
)
from vehicle_workbench.sim.yaw.config import YawConfig
from vehicle_workbench.sim.yaw.loop_functions import road_expressions
from vehicle_workbench.sim.yaw.rsmc_control import seed_gains
from vehicle_workbench.sim.yaw.run import STATE_NAMES
from vehicle_workbench.sim.yaw.scenarios import YawScenario

__all__ = ["BatchRuns", "simulate_batch", "batch_functions"]

_HEALTHY_SETS = tuple(tuple(i for i in range(1, 5) if code >> (i - 1) & 1)
                      for code in range(16))


@dataclass(frozen=True)
class _Functions:
    """The numpy-vectorised generated functions of one model."""

    fused: Callable      # (x, delta, delta_dot) -> free (7), phi, G (4), damping
    free: Callable       # (x, delta) -> ẋ at zero torque (7)
    gss: Callable        # V -> γss(V)
    gss_dV: Callable     # V -> dγss/dV
    pieces: tuple        # ((cond(t), δ(t), δ̇(t)), ...) of the steering signal
    D: Callable          # t -> D(t)
    laws: dict           # healthy set -> u_H(g, u_hat, phi, γ̈d, ė, σ, ρ, η, ε, k2)
    J_w: float
    a: float
    tau: float


@cache
def batch_functions(tyre_units: str, mz_form: str) -> _Functions:
    """Generate (and cache) the vectorised functions of one ``(tyre_units, mz_form)`` model:
    the expressions of :func:`sim.yaw.loop_functions.loop_functions` and
    :func:`sim.yaw.rsmc_control.rsmc_control`, lambdified with numpy."""
    rd = relative_degree(tyre_units, mz_form)
    model = rd.model
    x = list(model.x)
    free = list(model.rhs.subs({T: 0 for T in model.u}))
    fused = model.concrete(free + [rd.phi] + list(rd.G) + [rd.yaw_damping])
    gen = lambda args, e: sp.lambdify(args, e, modules=[{"select": _select}, "numpy"],  # noqa: E731
                                      cse=True)
    p, s = yaw_parameters(), yaw_symbols()
    t, V = time_speed_symbols()
    gss = gamma_ss_expr().subs(p)
    pieces = tuple((gen(t, cond), gen(t, expr), gen(t, sp.diff(expr, t)))
                   for expr, cond in steering_signal().args)
    ls = law_symbols()
    args = ([ls[f"g_{i}"] for i in range(1, 5)], [ls[f"u_hat_{i}"] for i in range(1, 5)],
            *(ls[n] for n in ("phi", "gamma_dd_d", "e_dot", "sigma", "rho", "eta", "epsilon",
                              "k_2")))
    laws = {h: gen(list(args), list(rsmc_law(h).u_H)) for h in _HEALTHY_SETS if h}
    return _Functions(gen([x, model.delta, model.delta_dot], fused),
                      gen([x, model.delta], model.concrete(free)),
                      gen(V, gss), gen(V, sp.diff(gss, V)), pieces,
                      gen(t, disturbance_integral()), laws,
                      float(p[s["J_w"]]), float(p[s["a_obs"]]), float(p[s["tau"]]))


@cache
def road_function(tyre_units: str, mz_form: str) -> Callable:
    """:func:`sim.yaw.loop_functions.road_plant` lambdified with numpy: the plant's
    torque-free ẋ (7,) on a road of μ times the seed's adhesion, ``(x, delta, mu)``."""
    args, exprs = road_expressions(tyre_units, mz_form)
    return sp.lambdify(args, exprs, modules=[{"select": _select}, "numpy"], cse=True)


@dataclass(frozen=True)
class BatchRuns:
    """The runs of a batch on the recording grid ``t`` (n,).

    Attributes
    ----------
    t : numpy.ndarray
        The grid t_j = j dt_record (n,).
    z : numpy.ndarray
        States (B, n, 12), columns :data:`sim.yaw.run.STATE_NAMES`; after a run's stop
        its last state is repeated (``stops[b].t`` says where it ended).
    T_cmd, T_act : numpy.ndarray
        Commanded and delivered torques (B, n, 4), the values held from each sample on.
    alarms : list of dict
        Alarm time by wheel, per run.
    stops : list of Stop
        Why and when each run ended.
    scenarios : tuple of YawScenario
        The runs' scenarios.
    """

    t: np.ndarray
    z: np.ndarray
    T_cmd: np.ndarray
    T_act: np.ndarray
    alarms: list
    stops: list
    scenarios: tuple

    def state(self, name: str) -> np.ndarray:
        """A state of :data:`sim.yaw.run.STATE_NAMES`, (B, n)."""
        return self.z[:, :, STATE_NAMES.index(name)]


def _as_columns(values, n: int) -> list:
    """Each output as an (n,) array (a generated expression that is constant gives a float)."""
    return [v if isinstance(v, np.ndarray) and v.shape == (n,)
            else np.broadcast_to(np.asarray(v, dtype=float), (n,)) for v in values]


def _select(condlist, choicelist, default=np.nan):
    """``numpy.select`` for the generated Piecewise code, as nested ``numpy.where`` (the
    same values; ``select`` costs ten times more on the short arrays of a batch)."""
    out = np.asarray(default, dtype=float)
    for cond, choice in zip(reversed(condlist), reversed(choicelist)):
        out = np.where(cond, choice, out)
    return out


class _Batch:
    """The vectorised right-hand side and law of a batch (states as (12, B) arrays)."""

    def __init__(self, fns: _Functions, config: YawConfig, scenarios: Sequence[YawScenario]):
        self.fns, self.config = fns, config
        B = len(scenarios)
        self.B = B
        self.onset = np.full((4, B), np.inf)
        self.kappa = np.ones((4, B))
        for b, sc in enumerate(scenarios):
            for f in sc.faults:
                self.onset[f.wheel - 1, b] = f.time
                self.kappa[f.wheel - 1, b] = f.factor
        self.steer = np.array([sc.steering_gain for sc in scenarios], dtype=float)
        self.mu = np.array([sc.road_adhesion for sc in scenarios], dtype=float)
        self.road = (road_function(config.tyre_units, config.mz_form)
                     if np.any(self.mu != 1.0) else None)
        self.dist = 1.0 if config.disturbance else 0.0
        g = seed_gains()
        self.k_2, self.eta, self.epsilon = g["k_2"], g["eta"], g["epsilon"]

    def steering(self, t, t_mid, cols=slice(None)):
        """(δ, δ̇) of the runs ``cols`` at times t on the smooth piece holding t_mid
        (floats, or arrays over ``cols``)."""
        delta = np.zeros(np.broadcast(t, t_mid).shape)
        delta_dot = np.zeros_like(delta)
        taken = np.zeros(delta.shape, dtype=bool)
        for cond, f, df in self.fns.pieces:
            here = np.asarray(cond(t_mid), dtype=bool) & ~taken
            if here.any():
                delta = np.where(here, f(t), delta)
                delta_dot = np.where(here, df(t), delta_dot)
            taken |= here
        return delta * self.steer[cols], delta_dot * self.steer[cols]

    def on_road(self, free: list, z, delta, cols=slice(None)) -> list:
        """The torque-free ẋ (7 arrays over ``cols``) with the runs on a road of their own
        (μ ≠ 1) evaluated on it; the others' values untouched, so a run's numbers do not
        depend on its batch."""
        if self.road is None:
            return free
        mu = self.mu[cols]
        idx = np.flatnonzero(mu != 1.0)
        if idx.size == 0:
            return free
        road = _as_columns(self.road(list(z[:7, idx]), delta[idx], mu[idx]), idx.size)
        out = [np.array(f, dtype=float) for f in free]   # a copy (free may be a broadcast view)
        for k in range(7):
            out[k][idx] = road[k]
        return out

    def gains(self, t_mid, cols=slice(None)) -> np.ndarray:
        """κ of each wheel (4, b) of the runs ``cols`` on a step whose midpoint is t_mid."""
        return np.where(t_mid >= self.onset[:, cols], self.kappa[:, cols], 1.0)

    def rhs(self, t, z, T_cmd, kappa, t_mid, cols=slice(None)):
        """ż (12, b) of the runs ``cols`` at times t under the held T_cmd (4, b)."""
        fns = self.fns
        delta, _ = self.steering(t, t_mid, cols)
        n = z.shape[1]
        free = self.on_road(_as_columns(fns.free(list(z[:7]), delta), n), z, delta, cols)
        gamma_dot = free[2] + self.dist * fns.D(t)
        gss = fns.gss(z[0])
        gd_dot = (gss * delta - z[7]) / fns.tau
        T_act = kappa * T_cmd
        out = np.empty_like(z)
        out[0], out[1], out[2] = free[0], free[1], gamma_dot
        r = z[3:7] - z[8:12]
        for k in range(4):
            out[3 + k] = free[3 + k] - T_act[k] / fns.J_w
            out[8 + k] = out[3 + k] + (T_act[k] - T_cmd[k]) / fns.J_w + fns.a * r[k]
        out[7] = gd_dot
        return out

    def control(self, t: float, z, healthy_code, t_mid: float):
        """The law's T_cmd (4, B) at the tick t, and ‖G_H‖ (B,)."""
        fns, cfg = self.fns, self.config
        delta, delta_dot = self.steering(t, t_mid)
        out = _as_columns(fns.fused(list(z[:7]), delta, delta_dot), self.B)
        free, phi, G = self.on_road(out[:7], z, delta), out[7], np.array(out[8:12])
        D = self.dist * fns.D(t)
        gamma_dot = free[2] + D
        gss, gss_dV = fns.gss(z[0]), fns.gss_dV(z[0])
        gd_dot = (gss * delta - z[7]) / fns.tau
        gd_ddot = (gss_dV * free[0] * delta + gss * delta_dot - gd_dot) / fns.tau
        e = z[2] - z[7]
        e_dot = gamma_dot - gd_dot
        sigma = e_dot + self.k_2 * e
        r = z[3:7] - z[8:12]
        T = np.zeros((4, self.B))
        norm = np.zeros(self.B)
        for code in np.unique(healthy_code):
            cols = np.flatnonzero(healthy_code == code)
            healthy = _HEALTHY_SETS[int(code)]
            u_hat = [np.zeros(cols.size) if i in healthy else -fns.a * fns.J_w * r[i - 1, cols]
                     for i in range(1, 5)]
            u_H = fns.laws[healthy]([G[i, cols] for i in range(4)], u_hat, phi[cols],
                                    gd_ddot[cols], e_dot[cols], sigma[cols], cfg.rho,
                                    self.eta, self.epsilon, self.k_2)
            for i, value in zip(healthy, u_H):
                T[i - 1, cols] = value
            norm[cols] = np.sqrt(sum(G[i - 1, cols] ** 2 for i in healthy))
        return T, norm


def _rk4(batch: _Batch, t0, h, z, T, cols=slice(None)):
    """One RK4 step of length h (float or per-run array) from t0 under the held T."""
    t_mid = t0 + h / 2
    kappa = batch.gains(t_mid, cols)
    f = lambda s, y: batch.rhs(s, y, T, kappa, t_mid, cols)  # noqa: E731
    k1 = f(t0, z)
    k2 = f(t_mid, z + h / 2 * k1)
    k3 = f(t_mid, z + h / 2 * k2)
    k4 = f(t0 + h, z + h * k3)
    return z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def _steps(batch: _Batch, t0, t1, z, T, cols, substeps: int):
    """``substeps`` equal RK4 steps from t0 to t1 (floats or per-run arrays)."""
    dt = (t1 - t0) / substeps
    for j in range(substeps):
        s0 = t0 + j * dt
        z = _rk4(batch, s0, (t1 if j == substeps - 1 else s0 + dt) - s0, z, T, cols)
    return z


def simulate_batch(scenarios: Sequence[YawScenario], config: YawConfig,
                   substeps: int = 1) -> BatchRuns:
    """Run every scenario with the held controller of ``config``; see the module docstring.

    Parameters
    ----------
    scenarios : sequence of YawScenario
        One run each (faults, z(0), steering gain).
    config : YawConfig
        Scheme, options and set-up; ``controller`` must be ``held`` (the loop this
        simulates), ``hold`` its period, ``dt_record`` a whole number of holds.

    Returns
    -------
    BatchRuns
        The runs on the recording grid.
    """
    if config.controller != "held":
        raise InvalidArgument("config", "the batched simulator runs the held controller "
                                        "(YawConfig(controller='held'))")
    scenarios = tuple(scenarios)
    if not scenarios:
        raise InvalidArgument("scenarios", "a batch needs at least one scenario")
    h, t_end = config.hold, config.t_end
    every = config.dt_record / h
    if abs(every - round(every)) > 1e-9 or round(every) < 1:
        raise InvalidArgument("config", f"dt_record {config.dt_record:g} s must be a whole "
                                        f"number of holds ({h:g} s)")
    every = int(round(every))
    steps = int(math.ceil(t_end / h - 1e-9))
    n_grid = int(round(t_end / config.dt_record)) + 1
    fns = batch_functions(config.tyre_units, config.mz_form)
    batch = _Batch(fns, config, scenarios)
    B, tol = len(scenarios), 1e-9 * h
    z = np.array([initial_state() if sc.z0 is None else sc.z0 for sc in scenarios],
                 dtype=float).T.copy()
    g_min = singular_threshold(config.tyre_units, config.mz_form)
    code = np.full(B, 15)
    alive = np.ones(B, dtype=bool)
    alarms: list[dict] = [{} for _ in range(B)]
    stops: list[Stop | None] = [None] * B
    Z = np.empty((B, n_grid, 12))
    Tc = np.zeros((B, n_grid, 4))
    Ta = np.zeros((B, n_grid, 4))
    T = np.zeros((4, B))
    corners = batch.onset  # (4, B)

    def stop(b, kind, t, message):
        alive[b] = False
        stops[b] = Stop.of(kind, t, z[:, b], message, STATE_NAMES)

    def record(j, t, t_mid):
        # a stopped run's z and T are frozen: it repeats its last sample
        Z[:, j] = z.T
        Tc[:, j] = T.T
        Ta[:, j] = (batch.gains(t_mid) * T).T

    last = -1
    for k in range(steps):
        t, t_next = k * h, min((k + 1) * h, t_end)
        bad = alive & ~np.all(np.isfinite(z), axis=0)
        for b in np.flatnonzero(bad):
            stop(b, "non_finite", t, f"non-finite state at t = {t:.6g}")
        low = alive & (z[0] <= V_MIN)
        for b in np.flatnonzero(low):
            stop(b, "V_to_zero", t, f"V fell to {V_MIN:g} m/s at t = {t:.6g} s")
        with np.errstate(all="ignore"):
            T_new, norm = batch.control(t, z, code, t + h / 2)
        T = np.where(alive, T_new, T)
        for b in np.flatnonzero(alive & ~(norm > g_min)):
            kind = "singular_G_H" if np.isfinite(norm[b]) else "non_finite"
            stop(b, kind, t, f"||G_H|| of H = {set(_HEALTHY_SETS[code[b]])} <= {g_min:.3g} "
                             f"at t = {t:.6g} s" if kind == "singular_G_H"
                 else f"non-finite control at t = {t:.6g}")
        for b in np.flatnonzero(alive & ~np.all(np.isfinite(T), axis=0)):
            stop(b, "non_finite", t, f"non-finite control at t = {t:.6g}")
        inside = (corners > t + tol) & (corners < t_next - tol)
        if k % every == 0:
            first = np.where(inside, corners, t_next).min(axis=0)
            record(k // every, t, t + (first - t) / 2)
            last = k // every
        if not alive.any():
            break
        r_before = np.abs(z[3:7] - z[8:12])
        cut = np.where(inside, corners, np.inf)
        first = cut.min(axis=0)
        many = alive & (np.where(inside, corners, first) != first).any(axis=0)
        one = alive & np.isfinite(first) & ~many
        whole = alive & ~inside.any(axis=0)
        with np.errstate(all="ignore"):
            z_new = z.copy()
            for group, ends in ((whole, None), (one, first)):
                cols = np.flatnonzero(group)
                if cols.size:
                    y = z[:, cols]
                    pieces = ([(t, t_next)] if ends is None
                              else [(t, ends[cols]), (ends[cols], t_next)])
                    for s0, s1 in pieces:
                        y = _steps(batch, s0, s1, y, T[:, cols], cols, substeps)
                    z_new[:, cols] = y
            for b in np.flatnonzero(many):  # two onsets inside one hold: run by run
                cuts = sorted({t, *corners[inside[:, b], b].tolist(), t_next})
                y = z[:, [b]]
                for s0, s1 in zip(cuts, cuts[1:]):
                    y = _steps(batch, s0, s1, y, T[:, [b]], [b], substeps)
                z_new[:, b] = y[:, 0]
        z = np.where(alive, z_new, z)
        r_after = np.abs(z[3:7] - z[8:12])
        fired = alive & (r_after >= ALARM_THRESHOLD)
        for i, b in zip(*np.nonzero(fired)):
            if i + 1 in alarms[b]:
                continue
            rise = r_after[i, b] - r_before[i, b]
            share = (min(1.0, max(0.0, (ALARM_THRESHOLD - r_before[i, b]) / rise))
                     if rise > 0 else 1.0)
            alarms[b][i + 1] = t + share * (t_next - t)
            if config.scheme == "RSMC":
                code[b] &= ~(1 << i)
                if code[b] == 0:
                    stop(b, "no_healthy", t_next,
                         f"every actuator alarmed by t = {t_next:.6g} s (k = 0)")
    for j in range(last + 1, n_grid):
        record(j, t_end, t_end - h / 2)
    for b in range(B):
        if stops[b] is None:
            stops[b] = Stop.of("horizon", t_end, z[:, b], f"t_end = {t_end:g} s reached",
                               STATE_NAMES)
    grid = np.linspace(0.0, t_end, n_grid)
    return BatchRuns(grid, Z, Tc, Ta, alarms, stops, scenarios)
