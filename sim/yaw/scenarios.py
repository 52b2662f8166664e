r"""The fault scenarios of §4.3 and the spec: one, two and three actuator outages.

* ``one_fault`` (seed §4.3.1): T4 = 0 from t = 2.5 s.
* ``two_staggered``: T4 at 2.5 s, then T3 at 3.5 s (the seed names a two-fault case
  and gives no data; the spec's choice).
* ``three_staggered``: T4, T3, T2 at 2.5, 3.5, 4.0 s (one healthy wheel, k = 1, remains).
* ``two_simultaneous``, ``three_simultaneous``: the same wheels all failing at 2.5 s.

All outages (κ = 0); :class:`sim.yaw.faults.Fault` also models degradation and
amplification, e.g. ``Fault(4, 2.5, 0.6)``.

Examples
--------
>>> [f.describe() for f in SCENARIOS["two_staggered"].faults]
['T4 outage at 2.5 s', 'T3 outage at 3.5 s']
>>> SCENARIOS["three_simultaneous"].last_fault
2.5
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from vehicle_workbench.sim.yaw.faults import Fault, validate_faults

__all__ = ["Scenario", "SCENARIOS", "MULTI_FAULT"]


@dataclass(frozen=True)
class Scenario:
    """A named set of faults (hashable)."""

    name: str
    faults: tuple[Fault, ...]
    source: str

    def __post_init__(self):
        object.__setattr__(self, "faults", validate_faults(self.faults))

    @property
    def last_fault(self) -> float:
        return max(f.time for f in self.faults)

    @property
    def healthy_after(self) -> tuple[int, ...]:
        """The wheels still healthy after every fault."""
        return tuple(i for i in (1, 2, 3, 4) if i not in {f.wheel for f in self.faults})


def _scenarios() -> Mapping[str, Scenario]:
    out = [
        Scenario("one_fault", (Fault(4, 2.5),), "seed §4.3.1"),
        Scenario("two_staggered", (Fault(4, 2.5), Fault(3, 3.5)), "spec (seed: no data)"),
        Scenario("two_simultaneous", (Fault(4, 2.5), Fault(3, 2.5)), "spec (seed: no data)"),
        Scenario("three_staggered", (Fault(4, 2.5), Fault(3, 3.5), Fault(2, 4.0)),
                 "spec (seed: no data)"),
        Scenario("three_simultaneous", (Fault(4, 2.5), Fault(3, 2.5), Fault(2, 2.5)),
                 "spec (seed: no data)"),
    ]
    return MappingProxyType({s.name: s for s in out})


#: every scenario by name
SCENARIOS = _scenarios()
#: the cases of C4.sim.multi_fault
MULTI_FAULT = ("two_staggered", "two_simultaneous", "three_staggered", "three_simultaneous")
