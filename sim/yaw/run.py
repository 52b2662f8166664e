r"""The record of one chapter-4 closed-loop run: states, signals, alarms, why it stopped.

Arrays are time-first, as in :class:`sim.braking.run.BrakingRun`: the states ``z`` are
(n, 12), per-wheel arrays (n, 4), signals (n,).  Times are the recording grid plus both
ends of every integration segment, so a signal that jumps at a corner (the torques at
t = 5, at an alarm) appears with both one-sided values at the same time stamp.  Signals
(per time; ``_i`` for wheels 1-4):

``V_dot`` the acceleration V̇; ``delta, d, D`` steering, disturbance, its integral;
``gamma_d_dot, gamma_d_ddot`` the filter rates; ``e, e_dot, sigma, sigma_dot``
(4.21)-(4.23); ``Delta`` = :math:`\dot\sigma + (\rho+\eta)\mathrm{sat}(\sigma/\varepsilon)`,
the lumped uncertainty that acts (Assumption 4.1 asks :math:`|\Delta| \le \rho`);
``phi``, ``damping`` (:math:`\partial F_\gamma/\partial\gamma`, the gain of D in γ̈),
``G_i``, ``G_H_norm`` (‖G_H‖ of the mode in force); ``T_cmd_i``, ``T_act_i``; residuals
``r_i``; diagnoses ``u_hat_i`` (0 on healthy wheels).

Examples
--------
>>> from vehicle_workbench.sim.yaw.closed_loop import simulate
>>> from vehicle_workbench.sim.yaw.config import YawConfig
>>> from vehicle_workbench.sim.yaw.scenarios import YawScenario
>>> run = simulate(YawScenario("fault_free"), YawConfig(t_end=0.5))
>>> run.V.shape == run.t.shape, run.z.shape[1], run.stop.kind, run.stop.ok
(True, 12, 'horizon', True)
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vehicle_workbench.sim.stop import Stop
from vehicle_workbench.sim.yaw.scenarios import YawScenario

__all__ = ["YawRun", "SIGNALS", "STATE_NAMES"]

STATE_NAMES = ("V", "beta", "gamma", "omega_1", "omega_2", "omega_3", "omega_4", "gamma_d",
               "zeta_1", "zeta_2", "zeta_3", "zeta_4")
_WHEEL = ("G", "T_cmd", "T_act", "r", "u_hat")
SIGNALS = (("V_dot", "delta", "d", "D", "gamma_d_dot", "gamma_d_ddot", "e", "e_dot", "sigma",
            "sigma_dot", "Delta", "phi", "damping", "G_H_norm")
           + tuple(f"{name}_{i}" for name in _WHEEL for i in range(1, 5)))


@dataclass(frozen=True)
class YawRun:
    """One closed-loop run on the times ``t`` (n,), time-first like the braking run's.

    Attributes
    ----------
    t : numpy.ndarray
        The sample times (n,): the recording grid plus both ends of every segment.
    z : numpy.ndarray
        The state at each sample (n, 12), columns :data:`STATE_NAMES`.
    signals : Mapping[str, numpy.ndarray]
        Every signal of :data:`SIGNALS` by name, (n,) each.
    commanded : numpy.ndarray
        Which wheels (4.24) commands at each sample, the healthy set H in force (n, 4).
    config, scenario :
        The :class:`sim.yaw.closed_loop.YawConfig` and the
        :class:`sim.yaw.scenarios.YawScenario` (faults, z(0)) of the run.
    alarms : Mapping[int, float]
        Alarm time by wheel.
    switches : tuple
        The RSMC's ``(time, healthy set)`` changes.
    stop : Stop
        Why and when the run ended (:class:`sim.stop.Stop`, state named by
        :data:`STATE_NAMES`).
    nfev : int
        Right-hand-side evaluations.
    """

    t: np.ndarray
    z: np.ndarray
    signals: Mapping[str, np.ndarray]
    commanded: np.ndarray
    config: Any
    scenario: YawScenario
    alarms: Mapping[int, float]
    switches: tuple
    stop: Stop
    nfev: int

    @classmethod
    def from_records(cls, times, states, rows, commanded, names: Sequence[str], config,
                     scenario: YawScenario, alarms, switches, stop: Stop, nfev: int) -> YawRun:
        """The run from per-sample lists: times, states (12 each), signal rows (one value
        per name), commanded flags (4 each)."""
        t = np.asarray(times, dtype=float)
        z = np.array(states, dtype=float).reshape(-1, len(STATE_NAMES))
        table = np.array(rows, dtype=float).reshape(-1, len(names))
        signals = {name: table[:, j] for j, name in enumerate(names)}
        mask = np.array(commanded, dtype=bool).reshape(-1, 4)
        return cls(t, z, signals, mask, config, scenario, alarms, switches, stop, nfev)

    @property
    def k(self) -> np.ndarray:
        """Number of commanded wheels per sample (k of §4.2), (n,)."""
        return self.commanded.sum(axis=1)

    def state(self, name: str) -> np.ndarray:
        """A state of :data:`STATE_NAMES` by name, (n,)."""
        return self.z[:, STATE_NAMES.index(name)]

    @property
    def V(self) -> np.ndarray:
        """The speed V, (n,)."""
        return self.z[:, 0]

    @property
    def beta(self) -> np.ndarray:
        """The side slip β, (n,)."""
        return self.z[:, 1]

    @property
    def gamma(self) -> np.ndarray:
        """The yaw rate γ, (n,)."""
        return self.z[:, 2]

    @property
    def gamma_d(self) -> np.ndarray:
        """The filtered reference γd, (n,)."""
        return self.z[:, 7]

    @property
    def omega(self) -> np.ndarray:
        """The wheel speeds ω1..ω4, (n, 4)."""
        return self.z[:, 3:7]

    def wheels(self, name: str) -> np.ndarray:
        """A per-wheel signal as (n, 4), e.g. ``wheels("T_cmd")``."""
        return np.column_stack([self.signals[f"{name}_{i}"] for i in range(1, 5)])

    def alarm_signal(self, wheel: int) -> np.ndarray:
        """The latched alarm of a wheel (0/1), as in the seed's Fig. 4.4(b)."""
        t_alarm = self.alarms.get(wheel)
        return np.zeros_like(self.t) if t_alarm is None else (self.t >= t_alarm).astype(float)

    def window(self, t0: float = -np.inf, t1: float = np.inf) -> np.ndarray:
        """Boolean mask of t0 ≤ t ≤ t1."""
        return (self.t >= t0) & (self.t <= t1)

    def final(self, name: str) -> float:
        """A state's last value (at ``stop.t``)."""
        return float(self.state(name)[-1])
