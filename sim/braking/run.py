"""The record of one chapter-3 closed-loop run: sampled signals, cost, why it stopped.

A run never ends in an exception or in silent garbage: it ends with a
:class:`sim.stop.Stop` naming what happened (``v_stop``: V_x fell below the threshold,
the normal end; ``horizon``: t_end reached; ``non_finite``: NaN/inf in the state or the
control; ``riccati``: no verified CARE solution; ``integrator``: the error control needed
a step below its minimum; ``blown_up``: the state left :data:`BLOW_UP`), when, and in
which state.  Arrays are time-first, (ticks, ...), as in :class:`sim.yaw.run.YawRun`.

Examples
--------
>>> from vehicle_workbench.sim.stop import Stop
>>> Stop.of("v_stop", 2.91, (0.49,) + (0.0,) * 6, "V_x < 0.5", STATE_NAMES).ok
True
>>> Stop.of("riccati", 1.2, (13.7,) + (0.0,) * 6, "scipy: residual 1e-3", STATE_NAMES).ok
False
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from vehicle_workbench.sim.braking.config import BrakingConfig
from vehicle_workbench.sim.braking.scenarios import BrakingScenario
from vehicle_workbench.sim.solvers import CareStats
from vehicle_workbench.sim.stop import Stop

__all__ = ["BrakingRun", "BLOW_UP", "STATE_NAMES", "INPUT_NAMES"]

STATE_NAMES = ("V_x", "V_y", "gamma", "delta", "e5", "e6", "e7")
INPUT_NAMES = ("delta_S", "T_f", "T_rr", "T_rl")

#: a state outside these magnitudes is "blown up" (far outside any braking manoeuvre:
#: 100 m/s, 50 m/s sideways, 20 rad/s yaw, 1.5 rad steering, slip ratio beyond +-10)
BLOW_UP: Mapping[str, float] = MappingProxyType({
    "V_x": 100.0, "V_y": 50.0, "gamma": 20.0, "delta": 1.5, "e5": 10.0, "e6": 10.0,
    "e7": 10.0})


@dataclass(frozen=True)
class BrakingRun:
    """One closed-loop run, sampled at the controller ticks ``t_k = k h``.

    Attributes
    ----------
    scenario, config :
        The :class:`sim.braking.scenarios.BrakingScenario` (``SDRE0`` / ``SDRE1`` /
        ``SDRE+ISMC``) and the :class:`sim.braking.closed_loop.BrakingConfig`.
    t, x :
        Tick times (N,) and the state e1 at each tick (N, 7).
    u, u_actual, u0, u1 :
        The commanded control held on [t_k, t_k + h) (what the actuators deliver: under
        ``saturated`` actuators the law's demand clipped to their limits), the torque
        the plant received ((I + ΔG)u for the uncertain plant), and the SDRE and ISMC
        parts of the law (N, 4).
    sigma, w, rho :
        The sliding variable σ, w = (Ds G1)ᵀσ (both computed in every case, applied in
        SDRE+ISMC only) and the gain ρ (NaN outside SDRE+ISMC) (N, 4), (N, 4), (N,).
    abscissa, P_norm :
        The largest real part of eig(A - BK) and the Frobenius norm of P at each tick (N,).
    x_end, t_stop :
        The state when the run ended and the stop time, ``stop.state`` and ``stop.t``
        (for ``v_stop`` the time is interpolated linearly to V_x = v_stop between the last
        two ticks).
    J_cmd, J_act :
        :math:`\\int_0^{t_{end}} e_1^TQe_1 + u^TRu\\,dt` with the commanded and with the
        actual torque, up to the last completed hold.
    stop, care, fallback_times, steps, seconds :
        Why it ended, the Riccati solver's statistics, the times of its fallbacks, the
        integrator's (accepted, rejected) steps and the wall time of the run.
    u_demand :
        The law's demand u0 + u1 before the actuators (N, 4); equal to ``u`` with
        ``ideal`` actuators.
    """

    scenario: BrakingScenario
    config: BrakingConfig
    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    u_actual: np.ndarray
    u0: np.ndarray
    u1: np.ndarray
    sigma: np.ndarray
    w: np.ndarray
    rho: np.ndarray
    abscissa: np.ndarray
    P_norm: np.ndarray
    x_end: np.ndarray
    t_stop: float
    J_cmd: float
    J_act: float
    stop: Stop
    care: CareStats
    fallback_times: tuple[float, ...]
    steps: tuple[int, int]
    seconds: float
    u_demand: np.ndarray

    def __post_init__(self):
        for name in ("t", "x", "u", "u_actual", "u0", "u1", "sigma", "w", "rho", "abscissa",
                     "P_norm", "x_end", "u_demand"):
            getattr(self, name).setflags(write=False)

    def signal(self, name: str) -> np.ndarray:
        """A state (``V_x`` ... ``e7``) or input (``delta_S`` ... ``T_rl``, commanded) by name.

        Parameters
        ----------
        name : str
            One of :data:`STATE_NAMES` or :data:`INPUT_NAMES`.

        Returns
        -------
        numpy.ndarray
            The signal at each tick, (N,).
        """
        if name in STATE_NAMES:
            return self.x[:, STATE_NAMES.index(name)]
        return self.u[:, INPUT_NAMES.index(name)]

    @property
    def saturated_share(self) -> np.ndarray:
        """Share of the ticks at which the actuators cut the law's demand, per input (4,)
        (zeros with ``ideal`` actuators)."""
        if not len(self.t):
            return np.zeros(4)
        return np.mean(self.u != self.u_demand, axis=0)
