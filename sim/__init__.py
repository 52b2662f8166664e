"""Numeric simulation built from the symbolic models of :mod:`proofs`.

Every right-hand side here is generated (``sympy.lambdify`` with ``cse=True``) from the
expressions that :mod:`proofs` derives and proves; no model is typed in twice.
``sim`` imports ``proofs`` and never ``analysis``.
"""
from __future__ import annotations

from sim.side_slip import SideSlipRun as SideSlipRun
from sim.side_slip import beta_closed_form as beta_closed_form
from sim.side_slip import simulate_side_slip as simulate_side_slip
from sim.yaw_closed_loop import ClosedLoopConfig as ClosedLoopConfig
from sim.yaw_closed_loop import simulate as simulate
from sim.yaw_faults import Fault as Fault
from sim.yaw_scenarios import SCENARIOS as SCENARIOS

__all__ = ["SideSlipRun", "beta_closed_form", "simulate_side_slip", "ClosedLoopConfig",
           "simulate", "Fault", "SCENARIOS"]
