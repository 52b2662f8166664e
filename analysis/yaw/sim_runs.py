"""Cached chapter-4 closed-loop runs, keyed by scenario, scheme and the yaw options.

Every C4.sim.* check, the calibration study and the notebook ask for runs here, so a
process integrates each (scenario, scheme, tyre_units, mz_form, rho, controller) once.

Examples
--------
>>> from vehicle_workbench.proofs.options import default_interpretation
>>> key = RunKey.of(default_interpretation(), "one_fault", "RSMC")
>>> key.rho, key.tyre_units, key.controller in ("continuous", "held")
(7.0, 'percent_degree', True)
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache

from vehicle_workbench.analysis.ledger import perturbation
from vehicle_workbench.proofs.options import Interpretation
from vehicle_workbench.sim.yaw.closed_loop import YawConfig, simulate
from vehicle_workbench.sim.yaw.run import YawRun
from vehicle_workbench.sim.yaw.scenarios import SCENARIOS

__all__ = ["RunKey", "closed_loop_run", "run_for", "REFINEMENT"]

#: tolerance divisor of the convergence runs (rtol 1e-8 -> 1e-10)
REFINEMENT = 100.0


@dataclass(frozen=True)
class RunKey:
    """What determines a run: the scenario's name, the scheme and the yaw options
    (``controller``: option ``yaw.controller``, ``continuous`` or ``held``)."""

    scenario: str
    scheme: str
    tyre_units: str
    mz_form: str
    rho: float
    controller: str

    @classmethod
    def of(cls, interpretation: Interpretation, scenario: str, scheme: str) -> RunKey:
        yaw = interpretation["yaw"]
        return cls(scenario, scheme, yaw["tyre_units"], yaw["mz_form"], float(yaw["rho"]),
                   yaw["controller"])

    def with_rho(self, rho: float) -> RunKey:
        return replace(self, rho=float(rho))

    def config(self, refine: float = 1.0, record: bool = True) -> YawConfig:
        base = YawConfig(scheme=self.scheme, rho=self.rho, tyre_units=self.tyre_units,
                         mz_form=self.mz_form, controller=self.controller)
        if not record:  # only the segment ends: final values and events
            base = replace(base, dt_record=base.t_end)
        return base.refined(refine) if refine != 1.0 else base


def closed_loop_run(key: RunKey, refine: float = 1.0, record: bool = True) -> YawRun:
    """The run of ``key`` (tolerances divided by ``refine``), cached for the process.

    Under the ledger's perturbation family (:mod:`analysis.ledger.perturbation`) the member
    ``finer integration`` divides the tolerances by 10 more; the others change nothing
    in this loop (no Riccati solve; ``one BLAS thread`` acts on the process), and each
    member is a key of the cache.
    """
    member = perturbation.current()
    if member == "finer integration":
        refine *= 10.0
    return _closed_loop_run(key, refine, record, member)


@cache
def _closed_loop_run(key: RunKey, refine: float, record: bool, member: str) -> YawRun:
    return simulate(SCENARIOS[key.scenario], key.config(refine, record))


closed_loop_run.cache_clear = _closed_loop_run.cache_clear  # type: ignore[attr-defined]


def run_for(interpretation: Interpretation, scenario: str, scheme: str,
            refine: float = 1.0) -> YawRun:
    """The run of a scenario and scheme under an interpretation.

    Recorded on the full grid at the default tolerances; a refined run (``refine`` > 1,
    for convergence checks) records only its segment ends, final values and events.
    """
    return closed_loop_run(RunKey.of(interpretation, scenario, scheme), refine,
                           record=refine == 1.0)
