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


# f writes the mass-matrix determinant as 1 - sin(th)**2, A as cos(th)**2, expanded
# beyond the size sympy.simplify is tried at
_TH = "(x2 + cos(th))**3"
PYTHAGORAS = f"""
name = "pythagoras"
states = ["x1", "x2", "th"]
inputs = ["u"]
[model]
f = ["x1*(1 - sin(th)**2)*{_TH} + x2*sin(th)**2*cos(x1)**2", "x1 - x2", "-th"]
B = [["0"], ["1"], ["0"]]
A = [["cos(th)**2*{_TH}", "(1 - cos(th)**2)*(1 - sin(x1)**2)", "0"],
     ["1", "-1", "0"], ["0", "0", "-1"]]
b = ["0", "0", "0"]
[domain]
x1 = [-1.0, 1.0]
x2 = [-1.0, 1.0]
th = [-1.0, 1.0]
[weights]
Q = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
R = [[1]]
"""


def test_identity_needing_sin_squared_plus_cos_squared_is_proved():
    import sympy as sp

    from vehicle_workbench.analysis.sdc._properties import identity
    from vehicle_workbench.proofs.intervals._removable import (
        is_identically_zero,
        is_pythagorean_zero,
    )
    model = loads_sdc(PYTHAGORAS)
    residual = sp.expand((model.A * sp.Matrix(model.states) + model.b - model.f)[0])
    assert not is_identically_zero(residual)  # sympy's rewriting alone misses it
    assert is_pythagorean_zero(residual)
    result = identity(model, samples=8)
    assert result.status == "proved" and "Groebner" in result.method
    # a residual that is not 0 is still not proved
    wrong = sp.expand(residual + model.states[0] * sp.sin(model.states[2]) ** 3)
    assert not is_pythagorean_zero(wrong)


SLICE = """
name = "slice"
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["-x1 + x2**3", "0"]
B = [["0"], ["1"]]
A = [["-1", "x2**2"], ["0", "0"]]
b = ["0", "0"]
[domain]
x1 = [-1.0, 1.0]
x2 = [-1.0, 1.0]
[weights]
Q = [[1, 0], [0, 1]]
R = [[1]]
"""


def test_uncontrollable_only_where_the_lost_mode_is_stable_proves_stabilizability():
    model = loads_sdc(SLICE)
    report = check_sdc(model, time_limit=60, samples=8)
    assert report["controllability"].status != "proved"  # det K = -x2**2 vanishes at x2 = 0
    stab = report["stabilizability"]
    assert stab.status == "proved", stab.detail
    assert "x2 = 0" in stab.detail


NO_SIGN_CHANGE = """
name = "no_sign_change"
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x1 + 2*(1 - cos(x2))/x2**2*x2", "0"]
B = [["0"], ["1"]]
A = [["1", "2*(1 - cos(x2))/x2**2"], ["0", "0"]]
[domain]
x1 = [-1.0, 1.0]
x2 = [-7.0, 7.0]
"""


def test_a_zero_without_a_sign_change_is_refuted_at_its_exact_root():
    # det K = -2(1 - cos x2)/x2**2 >= 0 touches 0 at x2 = +-2 pi without changing sign
    # (no branch and bound can certify such a zero); there A = diag(1, 0) and the mode
    # +1 is lost: not stabilizable
    import math

    import sympy as sp

    model = loads_sdc(NO_SIGN_CHANGE)
    report = check_sdc(model, time_limit=60, samples=8)
    stab = report["stabilizability"]
    assert stab.status == "refuted" and report.verdict == "fail"
    assert abs(abs(stab.counterexample["x2"]) - 2 * math.pi) < 1e-12
    # replayed independently: the pair at the 50-digit state has the eigenvalue 1 with a
    # PBH gap below 1e-45
    x1, x2 = model.states
    point = {s: sp.Float(stab.exact_counterexample[s.name], 50) for s in model.states}
    A = model.A.subs(point).evalf(50)
    B = model.B.subs(point).evalf(50)
    M = (A - sp.eye(2)).row_join(B)  # PBH at lambda = 1: rank M < 2 iff det(M M') = 0
    assert abs((M * M.T).det()) < 1e-45
    far = {**point, x2: sp.Float(1, 50)}  # and the test can fail: away from the root
    M = (model.A.subs(far).evalf(50) - sp.eye(2)).row_join(model.B.subs(far).evalf(50))
    assert abs((M * M.T).det()) > 1e-3
