"""No false proof: the models that once got one, the recheck and the exact cross-check.

Each model here was once reported ``proved`` (or refuted at a state where nothing
fails): a lost mode no input reaches, B ≡ 0, a lost mode at λ = 0, a parameter that is
exactly 0 in disguise, an undefined entry folded away by sympy, a jump taken for a
removable singularity.
"""
from __future__ import annotations

import dataclasses

import pytest
import sympy as sp

from vehicle_workbench.analysis.sdc import check_sdc, loads_sdc, sdc_model
from vehicle_workbench.analysis.sdc._recheck import (
    Certificate,
    RecheckFailed,
    cross_check,
    exact_stabilizable,
    gate,
)

x1, x2, u = sp.symbols("x1 x2 u", real=True)
BOX = {x1: (-2, 2), x2: (-2, 2)}


def _model(A, B, Q=None, box=BOX):
    A, B = sp.Matrix(A), sp.Matrix(B)
    return sdc_model("m", [x1, x2], [u], f=A * sp.Matrix([x1, x2]), B=B, A=A, domain=box,
                     Q=Q)


def _check(model):
    return check_sdc(model, samples=8, max_boxes=2000, time_limit=60, workers=1)


def _exactly_not_stabilizable_at(model, state):
    subs = {s: sp.sympify(state[s.name], rational=True) for s in model.states}
    return exact_stabilizable(model.A.subs(subs), model.B.subs(subs)) is False


@pytest.mark.parametrize("A, B", [
    ([[1, 0], [x1, -1]], [[0], [1]]),          # x1' = x1, unreached (the issue's model)
    ([[1, 0], [0, -1]], [[0], [0]]),           # B = 0
    ([[-1, x1], [0, 0]], [[1], [0]]),          # x2' = 0: the lost mode is at 0
    ([[0, 1], [-1, 0]], [[0], [0]]),           # a lost oscillator, Re = 0
])
def test_a_lost_mode_with_nonnegative_real_part_fails_at_an_exact_state(A, B):
    report = _check(_model(A, B))
    stab = report["stabilizability"]
    assert report.verdict == "fail" and report.exit_code == 1
    assert stab.status == "refuted"
    exact = stab.extra.get("exact_state") or stab.exact_counterexample or {
        k: repr(v) for k, v in stab.counterexample.items()}
    assert _exactly_not_stabilizable_at(report.model, exact)


def test_detectability_with_an_unobserved_unstable_mode_is_refuted():
    model = _model([[1, 0], [x1, -1]], [[1], [1]], Q=[[0, 0], [0, 1]])
    assert _check(model)["detectability"].status == "refuted"


def test_constants_are_decided_not_assumed():
    text = """
states = ["x1", "x2"]
inputs = ["u"]
[parameters]
k = "log(6) - log(2) - log(3)"
[model]
f = ["x2", "-x1"]
B = [["0"], ["k"]]
A = [["0", "1"], ["-1", "0"]]
[domain]
x1 = [-2.0, 2.0]
x2 = [-2.0, 2.0]
"""
    model = loads_sdc(text)
    assert model.B[1, 0] == 0                  # the parameter is exactly 0
    report = _check(model)
    assert report["controllability"].status != "proved"
    assert report["stabilizability"].status == "refuted" and report.verdict == "fail"


def test_undefined_parts_are_not_folded_away():
    text = """
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x2", "-x1"]
B = [["0"], ["1 + log(x1 - 5) - log(x1 - 5)"]]
A = [["0", "1 + 0*log(x1 - 5)"], ["-1", "sqrt(x1 - 5)**2/(x1 - 5)"]]
[domain]
x1 = [-1.0, 1.0]
x2 = [-2.0, 2.0]
"""
    model = loads_sdc(text)
    assert model.guards                         # log(x1 - 5), sqrt(x1 - 5), ...
    report = _check(model)
    for name in ("controllability", "stabilizability", "detectability"):
        assert report[name].status == "unknown" and "not real" in report[name].detail


def test_a_jump_is_no_removable_singularity():
    text = """
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x2", "-x1"]
B = [["0"], ["sqrt(x1**2 + x1**4)/x1"]]
A = [["0", "1"], ["-1", "0"]]
[domain]
x1 = [-1.0, 1.0]
x2 = [-2.0, 2.0]
"""
    report = _check(loads_sdc(text))
    # sign(x1) sqrt(1 + x1^2): not defined at 0, and never "0 at x1 = 0"
    assert report["controllability"].status == "unknown"
    assert report["stabilizability"].status == "unknown"


def test_every_proved_carries_a_rechecked_certificate():
    report = _check(_model([[0, 1], [-x1 ** 2 - 1, 0]], [[0], [1]]))
    assert report.verdict == "pass"
    for p in report.properties:
        if p.status == "proved" and p.name != "equilibrium":
            cert = p.extra["certificate_json"]
            assert cert["path"] and cert["theorem"] and cert["rechecked"]


def test_the_cross_check_refutes_a_false_proof_at_an_exact_state():
    model = _model([[1, 0], [x1, -1]], [[0], [1]])
    assert cross_check(model, "stabilizability") == {"x1": "-2", "x2": "-2"}
    assert cross_check(model, "controllability") is not None
    forged = check_sdc(_model([[-1, 0], [0, -1]], [[1], [1]]), samples=4,
                       workers=1)["stabilizability"]       # a constant pair: proved
    fake = dataclasses.replace(forged, extra={"path": "constant-pair"})
    for lie in (fake,                                     # the recheck sees the lie first
                dataclasses.replace(forged, extra={"path": "slices"})):  # needs det K != 0
        out = gate(lie, model, {})                        # never proved, never a crash
        assert out.status == "unknown" and out.extra["defect"].startswith("recheck failed")
        assert "the independent recheck did not confirm the proof" in out.detail
    honest = _model([[-1, 0], [0, 1]], [[0], [1]])        # the lost mode is at -1
    out = gate(dataclasses.replace(forged, extra={"path": "constant-pair"}), honest, {})
    assert out.status == "proved" and "Hurwitz" in out.extra["certificate_json"]["rechecked"]


def test_a_false_structural_certificate_does_not_recheck():
    model = _model([[1, 0], [0, -1]], [[0], [1]])          # x1 is not reached at all
    cert = Certificate("controllability", "structural", "forged", {})
    with pytest.raises(RecheckFailed):
        cert.recheck(model, {})


def _inside(model, state):
    values = {s: sp.sympify(state[s.name], rational=True) for s in model.states}
    return all(bool(lo <= values[s]) and bool(values[s] <= hi)
               for s, (lo, hi) in zip(model.states, model.domain))


@pytest.mark.parametrize("bound", [sp.pi, sp.sqrt(2), sp.Rational(7, 3)])
def test_a_refuting_state_lies_inside_the_exact_domain_when_a_bound_is_irrational(bound):
    # once: x2 at the float of -pi, outside [-pi, pi] by 3e-16, reported as the refutation
    model = _model([[x1 - 1, 0], [x1 ** 2, 0]], [[0], [-3]], Q=[[0, 0], [0, 0]],
                   box={x1: (-2, 2), x2: (-bound, bound)})
    stab = _check(model)["stabilizability"]
    assert stab.status == "refuted"
    exact = stab.extra.get("exact_state") or stab.exact_counterexample
    assert _inside(model, exact)
    assert _exactly_not_stabilizable_at(model, exact)


def test_a_refutation_outside_the_domain_is_withdrawn():
    from vehicle_workbench.analysis.sdc._properties import PropertyResult

    model = _model([[1, 0], [x1, -1]], [[0], [1]], box={x1: (-2, 2), x2: (-sp.pi, sp.pi)})
    outside = PropertyResult("stabilizability", "refuted", "lost mode", "search",
                             {"x1": 0.0, "x2": float(-sp.pi) - 1e-15},
                             exact_counterexample={"x1": "0",
                                                   "x2": str(sp.N(-sp.pi - 1e-15, 50))})
    result = gate(outside, model, {})
    assert result.status == "unknown" and result.counterexample is None
    assert "outside the domain" in result.detail
