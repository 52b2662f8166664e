"""Cached chapter-4 closed-loop runs, keyed by scenario and the run's configuration.

Every C4.sim.* check, the calibration study and the notebook ask for runs here, so a
process integrates each (scenario, :class:`~sim.yaw.config.YawConfig`) once.  The
configuration is built from the interpretation by the simulation layer
(:meth:`~sim.yaw.config.YawConfig.from_interpretation`); no option is mapped here.

Examples
--------
>>> from vehicle_workbench.proofs.options import default_interpretation
>>> key = RunKey.of(default_interpretation(), "one_fault", "RSMC")
>>> key.config.rho, key.config.tyre_units, key.config.controller in ("continuous", "held")
(7.0, 'percent_degree', True)
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache

from vehicle_workbench.analysis.ledger import perturbation
from vehicle_workbench.proofs.options import Interpretation
from vehicle_workbench.sim.yaw.closed_loop import simulate
from vehicle_workbench.sim.yaw.config import YawConfig
from vehicle_workbench.sim.yaw.run import YawRun
from vehicle_workbench.sim.yaw.scenarios import SCENARIOS

__all__ = ["RunKey", "closed_loop_run", "run_for", "REFINEMENT"]

#: tolerance divisor of the convergence runs (rtol 1e-8 -> 1e-10)
REFINEMENT = 100.0


@dataclass(frozen=True)
class RunKey:
    """What determines a run: the scenario's name and the configuration (scheme, the
    loop's yaw options, the set-up at its defaults)."""

    scenario: str
    config: YawConfig

    @classmethod
    def of(cls, interpretation: Interpretation, scenario: str, scheme: str) -> RunKey:
        return cls(scenario, YawConfig.from_interpretation(interpretation, scheme=scheme))

    def with_(self, **changes) -> RunKey:
        """The same scenario with configuration fields changed (``rho``, ``scheme``)."""
        return replace(self, config=self.config.with_(**changes))

    def run_config(self, refine: float = 1.0, record: bool = True) -> YawConfig:
        """The configuration integrated: tolerances divided by ``refine``; without
        ``record``, only the segment ends (final values and events)."""
        base = self.config
        if not record:
            base = base.with_(dt_record=base.t_end)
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
    return simulate(SCENARIOS[key.scenario], key.run_config(refine, record))


closed_loop_run.cache_clear = _closed_loop_run.cache_clear  # type: ignore[attr-defined]


def run_for(interpretation: Interpretation, scenario: str, scheme: str,
            refine: float = 1.0) -> YawRun:
    """The run of a scenario and scheme under an interpretation.

    Recorded on the full grid at the default tolerances; a refined run (``refine`` > 1,
    for convergence checks) records only its segment ends, final values and events.
    """
    return closed_loop_run(RunKey.of(interpretation, scenario, scheme), refine,
                           record=refine == 1.0)
