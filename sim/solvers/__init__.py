r"""Numeric solvers that know nothing of vehicles: Dormand–Prince inside one hold, Riccati.

:func:`hold` integrates :math:`\dot x = f(t, x)` over one controller hold with
Dormand–Prince 5(4); :func:`care` solves the continuous algebraic Riccati equation
:math:`A^TP + PA - PBR^{-1}B^TP + Q = 0` with a verified fallback (the one CARE of the
simulators and of the SDC checker); :class:`NewtonKleinmanCare` warm-starts it along a
trajectory; :func:`hurwitz_abscissa` is the float Hurwitz test, ``hurwitz_abscissa(M) <
0`` (the exact one is :func:`vehicle_workbench.proofs.controllability.is_hurwitz`).
"""

from __future__ import annotations

from vehicle_workbench.sim.solvers._abscissa import hurwitz_abscissa as hurwitz_abscissa
from vehicle_workbench.sim.solvers._dopri5 import Counter as Counter
from vehicle_workbench.sim.solvers._dopri5 import IntegrationFailure as IntegrationFailure
from vehicle_workbench.sim.solvers._dopri5 import hold as hold
from vehicle_workbench.sim.solvers._riccati import CareSolution as CareSolution
from vehicle_workbench.sim.solvers._riccati import CareStats as CareStats
from vehicle_workbench.sim.solvers._riccati import NewtonKleinmanCare as NewtonKleinmanCare
from vehicle_workbench.sim.solvers._riccati import RiccatiFailure as RiccatiFailure
from vehicle_workbench.sim.solvers._riccati import care as care
from vehicle_workbench.sim.solvers._riccati import care_residual as care_residual
from vehicle_workbench.sim.solvers._riccati import lyap as lyap
from vehicle_workbench.sim.solvers._riccati import newton_kleinman as newton_kleinman

__all__ = [
    "hold",
    "IntegrationFailure",
    "Counter",
    "care",
    "CareSolution",
    "RiccatiFailure",
    "hurwitz_abscissa",
    "care_residual",
    "lyap",
    "newton_kleinman",
    "CareStats",
    "NewtonKleinmanCare",
]
