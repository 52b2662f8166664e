"""Numeric simulation built from the symbolic models of :mod:`proofs`.

Every right-hand side here is generated (``sympy.lambdify`` with ``cse=True``) from the
expressions that ``proofs`` derives and proves; no model is typed in twice.  ``sim``
imports ``proofs`` and never ``analysis``.  Generic solvers are in
:mod:`~sim.solvers`; the two closed loops in
:mod:`~sim.braking` and :mod:`~sim.yaw`.  Both speak one vocabulary:
``simulate(scenario, config)`` returns a run record (``BrakingRun``, ``YawRun``) with
time-first arrays and a :class:`~sim.stop.Stop` saying why the run ended.  This
package imports nothing, so ``import vehicle_workbench.sim`` loads no sympy.
"""
