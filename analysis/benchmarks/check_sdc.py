"""``workbench check-sdc`` on the example files (targets: pendulum <= 5 s, braking <= 60 s).

Baseline, measured in the same run: what an engineer does without the checker -- the
Kalman rank by float SVD at 1024 Sobol states of the same domain (no proof, no
counterexample confirmation).  ``ratio`` = baseline / measured.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from vehicle_workbench.analysis.bench import benchmark, pick, timed

EXAMPLES = Path(__file__).resolve().parents[1] / "sdc" / "examples"
TARGETS = {"pendulum": 5.0, "braking_chord": 60.0, "braking_secant": 60.0}


def _sampled_rank(model, count: int = 1024) -> int:
    from vehicle_workbench.proofs.controllability import PairEvaluator

    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain())
    deficient = 0
    for x in pair.sample_points(count):
        K = pair.float_kalman(x)
        if np.linalg.matrix_rank(K) < model.n:
            deficient += 1
    return deficient


def _run(name: str) -> dict:
    from vehicle_workbench.analysis.sdc import check_sdc, load_sdc

    model = load_sdc(EXAMPLES / f"{name}.sdc.toml")
    options = pick({}, {"samples": 8, "max_boxes": 200, "time_limit": 20})
    measured, report = timed(lambda: check_sdc(model, **options), repeat=1)
    baseline, deficient = timed(lambda: _sampled_rank(model, pick(1024, 64)), repeat=1)
    ctrl = report["controllability"]
    return {"seconds": measured, "baseline_seconds": baseline,
            "ratio": baseline / measured, "target_seconds": TARGETS[name],
            "within_target": measured <= TARGETS[name], "verdict": report.verdict,
            "boxes": ctrl.extra.get("boxes", 0),
            "boxes_per_second": ctrl.extra.get("boxes_per_second", 0.0),
            "certified_fraction": ctrl.certified_fraction,
            "sampled_rank_deficient": deficient,
            "baseline": "float SVD rank of the Kalman matrix at 1024 Sobol states (no proof)"}


@benchmark("check_sdc.pendulum")
def pendulum():
    return _run("pendulum")


@benchmark("check_sdc.braking_chord")
def braking_chord():
    return _run("braking_chord")


@benchmark("check_sdc.braking_secant")
def braking_secant():
    return _run("braking_secant")
