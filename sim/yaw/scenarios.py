r"""The fault scenarios of §4.3 and the spec: one, two and three actuator outages.

* ``one_fault`` (seed §4.3.1): T4 = 0 from t = 2.5 s.
* ``two_staggered``: T4 at 2.5 s, then T3 at 3.5 s (the seed names a two-fault case
  and gives no data; the spec's choice).
* ``three_staggered``: T4, T3, T2 at 2.5, 3.5, 4.0 s (one healthy wheel, k = 1, remains).
* ``two_simultaneous``, ``three_simultaneous``: the same wheels all failing at 2.5 s.

All outages (κ = 0); :class:`sim.yaw.faults.Fault` also models degradation and
amplification, e.g. ``Fault(4, 2.5, 0.6)``.  A :class:`YawScenario` is what
:func:`sim.yaw.closed_loop.simulate` runs: the faults and the initial state z(0)
(``z0 = None``: the seed's, :func:`sim.yaw.closed_loop.initial_state`); a scenario
without faults is ``YawScenario("fault_free")``.

Examples
--------
>>> [f.describe() for f in SCENARIOS["two_staggered"].faults]
['T4 outage at 2.5 s', 'T3 outage at 3.5 s']
>>> SCENARIOS["three_simultaneous"].last_fault
2.5
>>> YawScenario("fault_free").faults, YawScenario("fault_free").last_fault
((), None)
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from vehicle_workbench.sim.yaw.faults import Fault, validate_faults

__all__ = ["YawScenario", "SCENARIOS", "MULTI_FAULT"]

#: the length of the closed loop's state z (:data:`sim.yaw.run.STATE_NAMES`)
_STATES = 12


@dataclass(frozen=True)
class YawScenario:
    """A named chapter-4 run set-up: the faults and the initial state (hashable).

    Attributes
    ----------
    name : str
        The scenario's name (the key in :data:`SCENARIOS` for the spec's cases).
    faults : tuple of Fault
        The actuator faults, validated and sorted by :func:`sim.yaw.faults.validate_faults`.
    source : str
        Where the scenario comes from (seed section or spec).
    z0 : tuple of float or None
        z(0), 12 values in the order of :data:`sim.yaw.run.STATE_NAMES`; ``None``: the
        seed's initial state.
    steering_gain : float
        The lane change's steering scaled by this factor, δ = gain · δ_seed(t) (1: the
        seed's amplitude 0.05 rad); a falsification campaign varies it.
    road_adhesion : float
        The road's adhesion relative to the seed's (every tyre force curve times it, the
        peaks D_x, D_y of (4.4), (4.5)); the plant drives on it, the law's φ and G keep
        the seed's road, as a controller that does not know the road (1: the seed's).
        On such a road the recorded γ̈ and σ̇ of :func:`sim.yaw.closed_loop.simulate`
        are the law's model's (φ + G·T on the seed's road), not the plant's.
    """

    name: str
    faults: tuple[Fault, ...] = ()
    source: str = ""
    z0: tuple[float, ...] | None = None
    steering_gain: float = 1.0
    road_adhesion: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "faults", validate_faults(self.faults))
        if self.z0 is not None:
            z0 = tuple(float(v) for v in self.z0)
            if len(z0) != _STATES:
                raise ValueError(f"z0 needs {_STATES} values, got {len(z0)}")
            object.__setattr__(self, "z0", z0)
        gain = float(self.steering_gain)
        if not (math.isfinite(gain) and gain >= 0):
            raise ValueError(f"steering_gain must be finite and >= 0, got {self.steering_gain}")
        object.__setattr__(self, "steering_gain", gain)
        mu = float(self.road_adhesion)
        if not (math.isfinite(mu) and 0 < mu <= 2):
            raise ValueError(f"road_adhesion must be in (0, 2], got {self.road_adhesion}")
        object.__setattr__(self, "road_adhesion", mu)

    @property
    def last_fault(self) -> float | None:
        """The time of the last fault onset (``None`` without faults)."""
        return max((f.time for f in self.faults), default=None)

    @property
    def healthy_after(self) -> tuple[int, ...]:
        """The wheels still healthy after every fault."""
        return tuple(i for i in (1, 2, 3, 4) if i not in {f.wheel for f in self.faults})


def _scenarios() -> Mapping[str, YawScenario]:
    out = [
        YawScenario("one_fault", (Fault(4, 2.5),), "seed §4.3.1"),
        YawScenario("two_staggered", (Fault(4, 2.5), Fault(3, 3.5)), "spec (seed: no data)"),
        YawScenario("two_simultaneous", (Fault(4, 2.5), Fault(3, 2.5)), "spec (seed: no data)"),
        YawScenario("three_staggered", (Fault(4, 2.5), Fault(3, 3.5), Fault(2, 4.0)),
                    "spec (seed: no data)"),
        YawScenario("three_simultaneous", (Fault(4, 2.5), Fault(3, 2.5), Fault(2, 2.5)),
                    "spec (seed: no data)"),
    ]
    return MappingProxyType({s.name: s for s in out})


#: every scenario by name
SCENARIOS = _scenarios()
#: the cases of C4.sim.multi_fault
MULTI_FAULT = ("two_staggered", "two_simultaneous", "three_staggered", "three_simultaneous")
