"""The three cases of §3.3.3 as scenarios: which plant, which controller.

* ``SDRE0``: the nominal plant (ΔG = 0, d = 0) under the SDRE control alone;
* ``SDRE1``: the uncertain plant (ΔG = diag(0, 0, 0, -0.4), d = 0.5 sin(20t) on the λrl
  row, :mod:`sim.braking.ismc`) under the SDRE control alone;
* ``SDRE+ISMC``: the uncertain plant under SDRE plus the integral sliding mode part.

A scenario is what :func:`sim.braking.closed_loop.simulate` runs, as the yaw loop's
:class:`sim.yaw.scenarios.YawScenario` is for :func:`sim.yaw.closed_loop.simulate`; the
initial state e1(0) and every numerical set-up stay in
:class:`sim.braking.closed_loop.BrakingConfig` (the analysis layer varies them per
interpretation, under the same three scenarios).

Examples
--------
>>> list(CASES)
['SDRE0', 'SDRE1', 'SDRE+ISMC']
>>> CASES["SDRE1"].uncertain, CASES["SDRE1"].ismc
(True, False)
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

__all__ = ["BrakingScenario", "CASES"]


@dataclass(frozen=True)
class BrakingScenario:
    """A named chapter-3 case (hashable).

    Attributes
    ----------
    name : str
        ``SDRE0``, ``SDRE1`` or ``SDRE+ISMC``.
    uncertain : bool
        Whether the plant has the actuator uncertainty ΔG and the disturbance d.
    ismc : bool
        Whether the ISMC part u1 is applied (it is computed in every case).
    """

    name: str
    uncertain: bool
    ismc: bool


#: the three cases of §3.3.3, by name
CASES: Mapping[str, BrakingScenario] = MappingProxyType({s.name: s for s in (
    BrakingScenario("SDRE0", uncertain=False, ismc=False),
    BrakingScenario("SDRE1", uncertain=True, ismc=False),
    BrakingScenario("SDRE+ISMC", uncertain=True, ismc=True),
)})
