r"""The record of one chapter-4 closed-loop run: states, signals, alarms, why it stopped.

Times are the recording grid plus both ends of every integration segment, so a signal
that jumps at a corner (the torques at t = 5, at an alarm) appears with both one-sided
values at the same time stamp.  Signals (per time; ``_i`` for wheels 1-4):

``V_dot`` the acceleration V̇; ``delta, d, D`` steering, disturbance, its integral; ``gamma_d_dot, gamma_d_ddot`` the
filter rates; ``e, e_dot, sigma, sigma_dot`` (4.21)-(4.23); ``Delta`` =
:math:`\dot\sigma + (\rho+\eta)\mathrm{sat}(\sigma/\varepsilon)`, the lumped uncertainty
that acts (Assumption 4.1 asks :math:`|\Delta| \le \rho`); ``phi``, ``damping``
(:math:`\partial F_\gamma/\partial\gamma`, the gain of D in γ̈), ``G_i``,
``G_H_norm`` (‖G_H‖ of the mode in force); ``T_cmd_i``, ``T_act_i``; residuals ``r_i``;
diagnoses ``u_hat_i`` (0 on healthy wheels).

Examples
--------
>>> from vehicle_workbench.sim.yaw.closed_loop import ClosedLoopConfig, simulate
>>> run = simulate((), ClosedLoopConfig(t_end=0.5))
>>> run.V.shape == run.t.shape, run.stop.kind
(True, 'completed')
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Stop", "ClosedLoopRun", "SIGNALS", "STATE_NAMES"]

STATE_NAMES = ("V", "beta", "gamma", "omega_1", "omega_2", "omega_3", "omega_4", "gamma_d",
               "zeta_1", "zeta_2", "zeta_3", "zeta_4")
_WHEEL = ("G", "T_cmd", "T_act", "r", "u_hat")
SIGNALS = (("V_dot", "delta", "d", "D", "gamma_d_dot", "gamma_d_ddot", "e", "e_dot", "sigma",
            "sigma_dot", "Delta", "phi", "damping", "G_H_norm")
           + tuple(f"{name}_{i}" for name in _WHEEL for i in range(1, 5)))


@dataclass(frozen=True)
class Stop:
    """Why a run ended: ``completed``, ``non_finite``, ``V_to_zero``, ``singular_G_H``,
    ``no_healthy`` or ``integrator``; at time ``t``; a sentence ``message``."""

    kind: str
    t: float
    message: str

    @property
    def diverged(self) -> bool:
        return self.kind != "completed"


@dataclass(frozen=True)
class ClosedLoopRun:
    """States ``z`` (12, n) and ``signals`` (name → (n,)) on the times ``t`` (n,).

    ``alarms`` maps a wheel to its alarm time; ``switches`` lists the RSMC's
    ``(time, healthy set)`` changes; ``commanded`` (4, n) says which wheels (4.24)
    commands at each sample (the healthy set H in force).
    """

    t: np.ndarray
    z: np.ndarray
    signals: Mapping[str, np.ndarray]
    commanded: np.ndarray
    config: Any
    faults: tuple
    alarms: Mapping[int, float]
    switches: tuple
    stop: Stop
    nfev: int

    @classmethod
    def from_records(cls, times, states, rows, commanded, names: Sequence[str], config, faults,
                     alarms, switches, stop: Stop, nfev: int) -> ClosedLoopRun:
        t = np.asarray(times, dtype=float)
        z = np.array(states, dtype=float).T.reshape(len(STATE_NAMES), -1)
        table = np.array(rows, dtype=float).reshape(-1, len(names))
        signals = {name: table[:, j] for j, name in enumerate(names)}
        mask = np.array(commanded, dtype=bool).T.reshape(4, -1)
        return cls(t, z, signals, mask, config, faults, alarms, switches, stop, nfev)

    @property
    def k(self) -> np.ndarray:
        """Number of commanded wheels per sample (k of §4.2)."""
        return self.commanded.sum(axis=0)

    def state(self, name: str) -> np.ndarray:
        return self.z[STATE_NAMES.index(name)]

    @property
    def V(self) -> np.ndarray:
        return self.z[0]

    @property
    def beta(self) -> np.ndarray:
        return self.z[1]

    @property
    def gamma(self) -> np.ndarray:
        return self.z[2]

    @property
    def gamma_d(self) -> np.ndarray:
        return self.z[7]

    @property
    def omega(self) -> np.ndarray:
        return self.z[3:7]

    def wheels(self, name: str) -> np.ndarray:
        """A per-wheel signal as (4, n), e.g. ``wheels("T_cmd")``."""
        return np.array([self.signals[f"{name}_{i}"] for i in range(1, 5)])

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
