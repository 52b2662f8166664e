"""Unknowns that are decidable: a Kalman determinant vanishing at one interior point."""
from __future__ import annotations

from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._loader import loads_sdc
from vehicle_workbench.proofs.controllability._local_pbh import local_pbh
from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator

POINT_ZERO = """
name = "point_zero"
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x1 + ((x1 - 3/10)**2 + (x2 - 1/5)**2)*x2", "0"]
B = [["0"], ["1"]]
A = [["1", "(x1 - 3/10)**2 + (x2 - 1/5)**2"], ["0", "0"]]
b = ["0", "0"]
[domain]
x1 = [-1.0, 1.0]
x2 = [-1.0, 1.0]
[weights]
Q = [[1, 0], [0, 1]]
R = [[1]]
"""


def test_det_k_vanishing_at_a_single_point_refutes_stabilizability_there():
    model = loads_sdc(POINT_ZERO)
    report = check_sdc(model, time_limit=60, samples=8)
    stab = report["stabilizability"]
    assert stab.status == "refuted"
    assert report.verdict == "fail"
    point = stab.exact_counterexample or {k: repr(v) for k, v in stab.counterexample.items()}
    assert abs(float(point["x1"]) - 0.3) < 1e-9 and abs(float(point["x2"]) - 0.2) < 1e-9
    # replayed at 50 digits, independently of the checker
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain())
    local = local_pbh(pair, [point[k] for k in model.names], exact_point=True)
    assert local is not None and local.refutes(unstable_only=True)
