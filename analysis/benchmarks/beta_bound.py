"""The side-slip slice: certified maximum against a float ODE solve of the same system."""
from __future__ import annotations

import numpy as np

from vehicle_workbench.analysis.bench import benchmark, timed


@benchmark("beta_bound.certify")
def certify_vs_ode():
    from vehicle_workbench.proofs.yaw.beta_bound import beta_bound, steering_response
    from vehicle_workbench.sim.yaw.side_slip import simulate_side_slip

    steering_response("printed")  # the symbolic solve is cached: time the certificate
    measured, bound = timed(lambda: beta_bound.__wrapped__("printed"))
    baseline, run = timed(lambda: simulate_side_slip("printed"))
    return {"seconds": measured, "baseline_seconds": baseline,
            "ratio": baseline / measured, "boxes": bound.boxes,
            "boxes_per_second": bound.boxes / measured,
            "enclosure_width": bound.enclosure[1] - bound.enclosure[0],
            "ode_max_error": abs(float(np.abs(run.beta).max()) - bound.value),
            "baseline": "Radau solve of the same system on a 1 ms grid (float, no proof)"}


@benchmark("beta_bound.symbolic")
def symbolic_solve():
    from vehicle_workbench.proofs.yaw.beta_bound import steering_response

    measured, _ = timed(lambda: steering_response.__wrapped__("printed"), repeat=1)
    return {"seconds": measured}
