"""Chapter-4 closed loop: one 10 s run, and every simulation behind the C4.sim.* ledger.

Targets of issue 6: one run ≤ 0.5 s; all chapter-4 ledger simulations ≤ 10 s.  The
generated functions are built first and timed separately (``generation_seconds``).
``cpu_seconds`` (process time) is reported next to the wall time, because on a shared
machine the wall time also counts other processes.
Baselines, measured in the same process: the same run with scipy's Radau (the textbook
stiff solver) at the same tolerances; for the ledger, the same checks without the
shared run cache (each check integrates its own runs).
"""
from __future__ import annotations

import time

from vehicle_workbench.analysis.bench import benchmark, timed


def _warm():
    from vehicle_workbench.proofs.yaw.rsmc_law import all_splits
    from vehicle_workbench.sim.yaw.loop_functions import loop_functions
    from vehicle_workbench.sim.yaw.reference import reference_signals
    from vehicle_workbench.sim.yaw.rsmc_control import rsmc_control

    start = time.perf_counter()
    loop_functions()
    reference_signals()
    for healthy in all_splits():
        rsmc_control(healthy)
    return time.perf_counter() - start


@benchmark("yaw.sim.one_run")
def one_run():
    from dataclasses import replace

    from vehicle_workbench.sim.yaw.closed_loop import simulate
    from vehicle_workbench.sim.yaw.config import YawConfig
    from vehicle_workbench.sim.yaw.scenarios import SCENARIOS

    generation = _warm()
    scenario = SCENARIOS["one_fault"]
    config = YawConfig(scheme="RSMC")
    measured, run = timed(lambda: simulate(scenario, config))
    cpu = _cpu(lambda: simulate(scenario, config))
    baseline, base = timed(lambda: simulate(scenario, replace(config, method="Radau")), repeat=1)
    return {"seconds": measured, "baseline_seconds": baseline, "ratio": baseline / measured,
            "cpu_seconds": cpu, "target_seconds": 0.5, "generation_seconds": generation,
            "nfev": run.nfev,
            "V10_difference_to_baseline": abs(run.final("V") - base.final("V")),
            "baseline": "same run with scipy Radau at the same tolerances"}


def _cpu(fn) -> float:
    start = time.process_time()
    fn()
    return time.process_time() - start


def _ledger_pass(clear_between: bool) -> float:
    from vehicle_workbench.analysis.yaw.calibration import calibration
    from vehicle_workbench.analysis.yaw.sim_claims import CLAIM_FUNCTIONS
    from vehicle_workbench.analysis.yaw.sim_runs import closed_loop_run
    from vehicle_workbench.proofs.options import default_interpretation

    interp = default_interpretation()
    closed_loop_run.cache_clear()
    calibration.cache_clear()
    start = time.perf_counter()
    for fn in CLAIM_FUNCTIONS.values():
        if clear_between:
            closed_loop_run.cache_clear()
            calibration.cache_clear()
        fn(interp)
    return time.perf_counter() - start


@benchmark("yaw.sim.ledger")
def ledger():
    from vehicle_workbench.analysis.yaw.sim_claims import beta_within
    from vehicle_workbench.proofs.options import default_interpretation

    generation = _warm()
    beta_within(default_interpretation())  # the certified bound (not a simulation) once
    cpu_start = time.process_time()
    measured = _ledger_pass(clear_between=False)
    cpu = time.process_time() - cpu_start
    baseline = _ledger_pass(clear_between=True)
    return {"seconds": measured, "baseline_seconds": baseline, "ratio": baseline / measured,
            "cpu_seconds": cpu, "target_seconds": 10.0, "generation_seconds": generation,
            "baseline": "the same C4.sim.* checks without the shared run cache"}
