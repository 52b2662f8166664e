r"""Actuator faults as data: which wheel, from when, and what the actuator delivers.

A fault multiplies the commanded torque of one wheel from its onset on,

.. math:: T_{i,\mathrm{act}}(t) = \kappa_i\,T_{i,\mathrm{cmd}}(t), \quad t \ge t_i,

the three kinds the seed names (§4.2, "degradation, amplification and outage"):
outage κ = 0 (the seed's T4 = 0 after t = 2.5), degradation 0 < κ < 1 (e.g. the
chapter-3 example's 40 % loss, κ = 0.6), amplification κ > 1.  Before the onset, and on
wheels without a fault, κ = 1.  The fault is invisible to the controller; only the
observer (4.27)-(4.28) sees it, through :math:`\dot r = (T_{cmd} - T_{act})/J_w - ar`.

Examples
--------
>>> f = Fault(wheel=4, time=2.5)
>>> f.kind, f.gain(2.4), f.gain(2.5)
('outage', 1.0, 0.0)
>>> actual_torques((f,), 3.0, [10.0, 10.0, 10.0, 10.0])
[10.0, 10.0, 10.0, 0.0]
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["Fault", "actual_torques", "fault_gains", "fault_times", "validate_faults"]

WHEELS = (1, 2, 3, 4)


@dataclass(frozen=True)
class Fault:
    """One actuator fault.

    Parameters
    ----------
    wheel :
        1 front-right, 2 front-left, 3 rear-right, 4 rear-left.
    time :
        Onset (s); the fault is active for t ≥ time.
    factor :
        κ, the delivered share of the commanded torque (0: outage).
    """

    wheel: int
    time: float
    factor: float = 0.0

    def __post_init__(self):
        if self.wheel not in WHEELS:
            raise ValueError(f"wheel must be one of {WHEELS}, got {self.wheel}")
        if not (math.isfinite(self.time) and self.time >= 0):
            raise ValueError(f"fault time must be finite and >= 0, got {self.time}")
        if not (math.isfinite(self.factor) and self.factor >= 0):
            raise ValueError(f"fault factor must be finite and >= 0, got {self.factor}")
        if self.factor == 1:
            raise ValueError("factor 1 is no fault")

    @property
    def kind(self) -> str:
        """``outage`` (κ = 0), ``degradation`` (0 < κ < 1) or ``amplification`` (κ > 1)."""
        if self.factor == 0:
            return "outage"
        return "degradation" if self.factor < 1 else "amplification"

    def gain(self, t: float) -> float:
        """κ at time t (1 before the onset)."""
        return self.factor if t >= self.time else 1.0

    def describe(self) -> str:
        what = self.kind if self.factor == 0 else f"{self.kind} x{self.factor:g}"
        return f"T{self.wheel} {what} at {self.time:g} s"


def validate_faults(faults: Sequence[Fault]) -> tuple[Fault, ...]:
    """Faults sorted by time; at most one per wheel."""
    wheels = [f.wheel for f in faults]
    if len(set(wheels)) != len(wheels):
        raise ValueError(f"at most one fault per wheel, got wheels {wheels}")
    return tuple(sorted(faults, key=lambda f: (f.time, f.wheel)))


def fault_gains(faults: Sequence[Fault], t: float) -> list[float]:
    """κ of each wheel (4,) at time t."""
    out = [1.0] * 4
    for f in faults:
        out[f.wheel - 1] = f.gain(t)
    return out


def actual_torques(faults: Sequence[Fault], t: float, commanded: Sequence[float]) -> list[float]:
    """The torques the actuators deliver at time t for the commanded ones (4,)."""
    return [k * T for k, T in zip(fault_gains(faults, t), commanded)]


def fault_times(faults: Sequence[Fault]) -> tuple[float, ...]:
    """Distinct onsets, sorted: corners of the closed loop's right-hand side."""
    return tuple(sorted({f.time for f in faults}))
