r"""Numeric solvers that know nothing of vehicles: Dormand–Prince inside one hold, Riccati.

:func:`hold` integrates :math:`\dot x = f(t, x)` over one controller hold with
Dormand–Prince 5(4); :func:`care` solves the continuous algebraic Riccati equation with a
verified fallback; :class:`NewtonKleinmanCare` warm-starts it along a trajectory.
"""
from __future__ import annotations

from vehicle_workbench.sim.solvers._dopri5 import Counter as Counter
from vehicle_workbench.sim.solvers._dopri5 import IntegrationFailure as IntegrationFailure
from vehicle_workbench.sim.solvers._dopri5 import hold as hold
from vehicle_workbench.sim.solvers._riccati import CareStats as CareStats
from vehicle_workbench.sim.solvers._riccati import NewtonKleinmanCare as NewtonKleinmanCare
from vehicle_workbench.sim.solvers._riccati import RiccatiFailure as RiccatiFailure
from vehicle_workbench.sim.solvers._riccati import care_residual as care_residual
from vehicle_workbench.sim.solvers._riccati import full_care as full_care
from vehicle_workbench.sim.solvers._riccati import is_hurwitz as is_hurwitz
from vehicle_workbench.sim.solvers._riccati import lyap as lyap
from vehicle_workbench.sim.solvers._riccati import newton_kleinman as newton_kleinman

__all__ = [
    "hold",
    "IntegrationFailure",
    "Counter",
    "lyap",
    "care_residual",
    "is_hurwitz",
    "newton_kleinman",
    "full_care",
    "RiccatiFailure",
    "CareStats",
    "NewtonKleinmanCare",
]
