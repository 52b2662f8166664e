"""Refutations of check-sdc: never false where the scale is extreme, still found where true.

A refutation is reported only when a local, scale-invariant PBH test at its own state
confirms it (:mod:`proofs.controllability._local_pbh`); a property is never refuted
where the checker proved properties that imply it (:func:`respect_implications`); the
float code generated from a model never shares a namespace with its state names.
Every refutation kept here is replayed at 50 digits.
"""
from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path

import pytest
import sympy as sp

from vehicle_workbench.analysis.sdc import _pipeline
from vehicle_workbench.analysis.sdc._checker import check_sdc, respect_implications
from vehicle_workbench.analysis.sdc._loader import load_sdc, loads_sdc
from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._output import as_json
from vehicle_workbench.analysis.sdc._properties import (
    REFUTED_BY_UNCONTROLLABLE_MODE,
    PropertyResult,
    controllability,
    riccati,
    stabilizability,
)
from vehicle_workbench.proofs.controllability import _mode_search, _stabilizability
from vehicle_workbench.proofs.controllability._local_pbh import LOCAL_TOL, balance, local_pbh
from vehicle_workbench.proofs.controllability._mode_search import (
    PairEvaluator,
    find_uncontrollable_mode,
)
from vehicle_workbench.proofs.controllability._pbh import MatrixAtPoint, uncontrollable_modes

EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"
x1, x2, x3, u = sp.symbols("x1 x2 x3 u", real=True)
BOX = {x1: (-3, 3), x2: (-5, 5)}

STIFF_SPRING = """
name = "stiff_spring"
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x2", "-exp(30*x1)*x1"]
B = [["0"], ["1"]]
A = [["0", "1"], ["-exp(30*x1)", "0"]]
[domain]
x1 = [-3.0, 3.0]
x2 = [-5.0, 5.0]
"""


def _linear(name, A, B, states=(x1, x2), box=BOX):
    A = sp.Matrix(A)
    return sdc_model(name, list(states), [u], f=list(A * sp.Matrix(states)), A=A.tolist(),
                     B=B, domain={s: box[s] for s in states})


def _spring(k):
    return _linear("spring", [[0, 1], [-k, 0]], [[0], [1]])


def _pendulum(g):
    return sdc_model("pendulum", [x1, x2], [u], f=[x2, -g * sp.sin(x1)], B=[[0], [1]],
                     A=[[0, 1], [-g * sp.sinc(x1), 0]], domain=BOX)


def _replay(model, result):
    """At the 50-digit state: an unstable mode is lost, by the box-free PBH test and by
    the local, scale-invariant one."""
    point = result.exact_counterexample or {k: repr(v) for k, v in
                                            result.counterexample.items()}
    coords = [point[n] for n in model.names]
    for name, (lo, hi) in zip(model.names, model.float_domain(), strict=True):
        assert lo <= float(point[name]) <= hi
    A = MatrixAtPoint(model.A, model.states)(coords)
    B = MatrixAtPoint(model.B, model.states)(coords)
    assert any(md.unstable and not md.controllable for md in uncontrollable_modes(A, B))
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain())
    assert local_pbh(pair, coords).refutes(unstable_only=True)


def _refuted(report):
    return [p.name for p in report.properties if p.status == "refuted"]


# ---------------------------------------------------------------- no false refutation

def test_stiff_spring_is_never_refuted():
    """det[B, AB] = -1: controllable everywhere, whatever exp(30 x1) does elsewhere."""
    report = check_sdc(loads_sdc(STIFF_SPRING), samples=16, max_boxes=2000)
    assert report.verdict != "fail" and not _refuted(report)
    assert report["controllability"].status == "proved"
    assert report["stabilizability"].status == "proved"
    assert report["riccati"].status in ("sampled", "unknown")


@pytest.mark.parametrize("model", [
    _spring(sp.Integer(10) ** 60), _spring(sp.Integer(10) ** 200),
    _spring(sp.Integer(10) ** 200 * sp.sqrt(2)),       # irrational: the numerical test
    _pendulum(sp.Integer(10) ** 150)], ids=["k=1e60", "k=1e200", "k=1e200*sqrt2", "g=1e150"])
def test_huge_but_healthy_pairs_are_never_refuted(model):
    report = check_sdc(model, samples=16, max_boxes=2000)
    assert report.verdict != "fail" and not _refuted(report)
    assert report["stabilizability"].status == "proved"
    assert riccati(model, samples=16).status != "refuted"     # on its own, too


@pytest.mark.parametrize("A, point", [
    ([[0, 1], [-sp.exp(30 * x1), 0]], [-3.0, 0.0]),
    ([[0, 1], [-sp.exp(30 * x1), 0]], [3.0, 1.0]),
    ([[0, 1], [-sp.Integer(10) ** 150 * sp.sinc(x1), 0]], [1.0, 0.0]),
    ([[0, 1], [-sp.Integer(10) ** 200 * sp.sqrt(3), 0]], [0.5, 0.5]),
    ([[1, 0], [sp.Integer(10) ** 60 * sp.exp(x1), -1]], [0.25, 0.0])])
def test_the_local_test_finds_healthy_states_controllable(A, point):
    pair = PairEvaluator(sp.Matrix(A), sp.Matrix([[0], [1]]) if A[0][0] == 0 else
                         sp.Matrix([[1], [0]]), (x1, x2), list(BOX.values()))
    check = local_pbh(pair, point, exact_point=True)
    assert check.controllable and check.stabilizable and not check.exact
    assert min(md.gap for md in check.modes) > 1e-3 > LOCAL_TOL


def test_balance_is_exact_and_scale_free():
    import mpmath

    with mpmath.workdps(50):
        A = mpmath.matrix([[0, 1], [-mpmath.mpf(2) ** 400, 0]])
        Ah, Bh = balance(A, mpmath.matrix([[0], [1]]))
        assert Ah[0, 1] == 2 ** 200 and Ah[1, 0] == -2 ** 200 and Bh[1, 0] == 2 ** 200


def test_the_mode_search_needs_the_local_confirmation(monkeypatch):
    """exp(100 x1): against the box's scale the state x1 = -3 looks uncontrollable."""
    pair = PairEvaluator(sp.Matrix([[0, 1], [-sp.exp(100 * x1), 0]]), sp.Matrix([[0], [1]]),
                         (x1, x2), list(BOX.values()))
    starts = [[-3.0, 0.0], [-2.0, 1.0]]
    assert find_uncontrollable_mode(pair, starts, min_real=0) is None
    assert find_uncontrollable_mode(pair, starts) is None

    class Anything:
        how = "stub"

        def refutes(self, unstable_only):
            return True
    monkeypatch.setattr(_mode_search, "local_pbh", lambda *a, **k: Anything())
    assert find_uncontrollable_mode(pair, starts, min_real=0) is not None  # not vacuous


def test_the_rank_counterexample_needs_the_local_confirmation(monkeypatch):
    """B = [0, 1, x2]: at x2 = 0 the stable mode -1 is lost; the oscillator, stiff at the
    box's scale, is not."""
    A = [[0, 1, 0], [-sp.exp(100 * x1), 0, 0], [0, 0, -1]]
    box = {x1: (-3, 3), x2: (-2, 2), x3: (-1, 1)}
    model = _linear("stiff3", A, [[0], [1], [x2]], (x1, x2, x3), box)
    rank = controllability(model, max_boxes=2000)
    assert rank.status == "refuted"
    result = stabilizability(model, rank, time_limit=60)
    assert result.status == "unknown" and "does not confirm" in result.detail

    class Anything:
        how = "stub"

        def refutes(self, unstable_only):
            return True
    monkeypatch.setattr(_stabilizability, "local_pbh", lambda *a, **k: Anything())
    assert stabilizability(model, rank, time_limit=60).status == "refuted"  # not vacuous


# ------------------------------------------------------------ true refutations stay

@pytest.mark.parametrize("scale", [1, sp.Integer(10) ** 60])
def test_an_unstable_uncontrollable_mode_still_fails(scale):
    model = _linear("lost", [[scale, 0], [0, -scale]], [[0], [1]])
    report = check_sdc(model, samples=8, max_boxes=500)
    assert report.verdict == "fail"
    assert {"stabilizability", "riccati"} <= set(_refuted(report))
    for name in ("stabilizability", "riccati"):
        _replay(model, report[name])
    assert report["riccati"].extra["cause"] == REFUTED_BY_UNCONTROLLABLE_MODE


def test_an_input_gain_that_vanishes_still_refutes():
    """B(x) = (0, x1 - 1/3): all modes lost on x1 = 1/3, an unstable one among them."""
    model = _linear("gain", [[sp.Rational(1, 2), 1], [0, -1]], [[0], [x1 - sp.Rational(1, 3)]])
    report = check_sdc(model, samples=8, max_boxes=2000)
    assert report["stabilizability"].status == "refuted"
    _replay(model, report["stabilizability"])


def test_braking_chord_fails_at_its_canonical_state():
    # The search's state moves with the BLAS kernel (seen: Vx 9.24300 and 9.24332, Vy
    # -1.691 and 1.176 on two machines); the reported one is moved to the canonical
    # state, a property of the model: the coordinates the rank condition leaves free
    # at the box's value (0, else the centre), the slips the common root of the chord
    # slopes at that speed, to 50 digits.  Read from the golden report, which
    # test_golden.py checks the CLI still writes (one run of the example for both).
    from vehicle_workbench.proofs.braking.chord_slope import enclose_root

    doc = json.loads((Path(__file__).resolve().parent / "golden" / "braking_chord.sdc.json"
                      ).read_text())
    props = {p["name"]: p for p in doc["properties"]}
    assert doc["verdict"] == "fail" and props["stabilizability"]["status"] == "refuted"
    exact = props["stabilizability"]["counterexample_exact"]
    assert [sp.Rational(exact[k]) for k in ("Vx", "Vy", "gamma", "delta")] == [
        sp.Rational(71, 4), 0, 0, 0]
    assert exact["e5"] == exact["e6"] == exact["e7"]
    root = enclose_root("lambda_v", sp.Rational(exact["Vx"]))
    assert abs(float(sp.Rational(exact["e5"]) + sp.Rational(3, 20)) - root.mid) < 1e-12
    assert props["controllability"]["counterexample_exact"] == exact
    model = load_sdc(EXAMPLES / "braking_chord.sdc.toml")
    result = PropertyResult("stabilizability", "refuted", "", "", {
        k: float(v) for k, v in props["stabilizability"]["counterexample"].items()},
        exact_counterexample=exact)
    _replay(model, result)


# ------------------------------------------------------------------ implications

def _proved(*names):
    return [PropertyResult(n, "proved", "", "", None, 1.0) for n in names]


def test_a_riccati_refutation_contradicting_proved_properties_is_withdrawn():
    care = PropertyResult("riccati", "refuted", "no stabilizing solution can exist at x1=0: "
                          "lambda = 1 ...; solver: no convergence", "sampled", {"x1": 0.0},
                          extra={"cause": REFUTED_BY_UNCONTROLLABLE_MODE,
                                 "solver": "no convergence"})
    for earlier in (_proved("stabilizability", "detectability"), _proved("stabilizability")):
        out = respect_implications(care, earlier)
        assert out.status == "unknown" and out.counterexample is None
        assert out.detail.startswith("solver trouble at x1=0: no convergence; no "
                                     "uncontrollable mode confirmed")
        assert out.extra["withdrawn"] == care.detail
    assert respect_implications(care, _proved("detectability")) is care
    other = dataclasses.replace(care, extra={})      # not by an uncontrollable mode
    assert respect_implications(other, _proved("stabilizability")) is other
    assert respect_implications(other, _proved("stabilizability", "detectability")
                                ).status == "unknown"


def test_stabilizability_is_never_refuted_where_controllability_is_proved():
    stab = PropertyResult("stabilizability", "refuted", "lambda = 1 lost", "PBH", {"x1": 0.0})
    assert respect_implications(stab, _proved("controllability")).status == "unknown"
    assert respect_implications(stab, _proved("detectability")) is stab


def test_check_sdc_applies_the_implications(monkeypatch):
    def bogus(model, samples=64, budget=None):
        return PropertyResult("riccati", "refuted", "no stabilizing solution can exist at "
                              "x1=0, x2=0: ...; solver: trouble", "sampled",
                              {"x1": 0.0, "x2": 0.0},
                              extra={"cause": REFUTED_BY_UNCONTROLLABLE_MODE,
                                     "solver": "trouble"})
    monkeypatch.setattr(_pipeline, "riccati", bogus)
    seen = []
    report = check_sdc(_spring(1), samples=8, max_boxes=500, on_result=seen.append)
    assert report["riccati"].status == "unknown" and report.verdict == "unknown"
    assert seen[-1].status == "unknown"                 # as streamed, too


# ---------------------------------------------- generated code and the user's names

def _named(n1, n2):
    """One model, its states renamed (names the loader rejects, built past it)."""
    base = sdc_model(
        "names", [x1, x2], [u], f=[x2, 0], B=[[0], [x1 - sp.Rational(1, 3) + x2 ** 2 / 50]],
        A=[[0, 1], [-sp.E * sp.exp(x1 / 3) - x1 ** 2 * x2 / 7,
                    sp.Rational(1, 2) + x2 ** 2 / 10 + sp.pi * sp.sin(x1) / 9]],
        domain={x1: (-3, 3), x2: (-2, 2)})
    base = dataclasses.replace(base, f=sp.ImmutableMatrix(base.A * sp.Matrix(base.states)))
    s1, s2 = sp.symbols(f"{n1} {n2}", real=True)
    to = {x1: s1, x2: s2}
    renamed = dataclasses.replace(base, states=(s1, s2),
                                  **{k: getattr(base, k).xreplace(to) for k in "fABb"})
    # check_sdc validates a model sdc_model did not build (and would refuse these names):
    # marked as validated, the renamed model reaches the numeric code the test is about
    object.__setattr__(renamed, "_validated", True)
    return renamed


def _numbers(model):
    report = check_sdc(model, samples=16, max_boxes=2000)
    names = model.names
    doc = as_json(report)
    del doc["seconds"]
    doc["domain"] = [doc["domain"][n] for n in names]
    for p in doc["properties"]:
        del p["seconds"]
        if p["counterexample_exact"]:
            p["counterexample_exact"] = [p["counterexample_exact"][n] for n in names]
        p["detail"] = re.sub(r"\d+ boxes/s", "", p["detail"])
        for i, name in enumerate(names):
            p["detail"] = re.sub(rf"(?<![\w.]){re.escape(name)}(?![\w.(])", f"<{i}>",
                                 p["detail"])
        if p["counterexample"]:
            p["counterexample"] = [p["counterexample"][n] for n in names]
        if p.get("counterexample_canonical"):
            p["counterexample_canonical"] = [p["counterexample_canonical"][n] for n in names]
        if p.get("certificate"):
            text = json.dumps(p["certificate"], sort_keys=True)
            for i, name in enumerate(names):
                text = re.sub(rf"(?<![\w.]){re.escape(name)}(?![\w.(])", f"<{i}>", text)
            p["certificate"] = text
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain())
    extra = dict(report["riccati"].extra)
    extra["where"] = list(extra["where"].values())
    exact = report["stabilizability"].exact_counterexample
    return {"json": json.dumps(doc, sort_keys=True), "scaling": pair.scaling,
            "riccati": extra, "refuting state": exact and [exact[n] for n in names],
            "A": [pair.fA(x).tolist() for x in pair.sample_points(8)],
            "B": [pair.fB(x).tolist() for x in pair.sample_points(8)]}


@pytest.mark.parametrize("names", [("e", "pi"), ("copysign", "exp"), ("exp", "math"),
                                   ("E", "I"), ("numpy", "sqrt")])
def test_state_names_do_not_change_the_numbers(names):
    reference = _numbers(_named("x1", "x2"))
    assert reference["refuting state"] is not None
    assert _numbers(_named(*names)) == reference


def test_lambdify_alone_would_be_fooled_by_a_state_named_e():
    e, y = sp.symbols("e y", real=True)
    naive = sp.lambdify([e, y], sp.exp(e) + sp.E, modules="math")
    generated = _mode_search.float_matrix_function(sp.Matrix([[sp.exp(e) + sp.E]]), (e, y))
    assert naive(0.0, 0.0) != generated([0.0, 0.0])[0, 0] == 1 + math.e


@pytest.mark.parametrize("n", [6, 20])
def test_a_spring_that_breaks_at_the_box_corner_is_refuted_there_exactly(n):
    """A chain whose middle spring kc (1 - (p_j - p_{j+1})^2) vanishes at the corner
    p_j = 1/2, p_{j+1} = -1/2 (or the mirror one): the entry that vanishes points at the
    corner, and the exact rank there refutes before any search, at any size."""
    from vehicle_workbench.analysis.benchmarks.chain import chain_toml
    from vehicle_workbench.analysis.sdc._loader import loads_sdc
    from vehicle_workbench.analysis.sdc._pair import controllability
    from vehicle_workbench.proofs.infra.budget import Budget

    j = n // 4
    text = chain_toml(n)
    for a, b in ((j, j + 1), (j + 1, j)):
        text = text.replace(f"(kl + kc*(p{a} - p{b})**2)", f"(kc*(1 - (p{a} - p{b})**2))")
    rank = controllability(loads_sdc(text), budget=Budget(60.0))
    assert rank.status == "refuted" and rank.boxes == 0  # no branch and bound at all
    cex = rank.counterexample
    assert abs(cex[f"p{j}"] - cex[f"p{j + 1}"]) == 1.0
    assert "exact Kalman rank" in rank.detail
    assert "the structure points at this state" in rank.detail and "at a corner" in rank.detail


def _gain_model(gain, A=((0, 1), (0, 0)), box=((-1, 1), (-1, 1))):
    x1, x2, u = sp.symbols("x1 x2 u", real=True)
    A = sp.Matrix(A)
    return sdc_model("touch", [x1, x2], [u], f=list(A * sp.Matrix([x1, x2])), A=A.tolist(),
                     B=[[0], [gain(x1, x2)]], domain={x1: box[0], x2: box[1]})


def test_a_determinant_that_touches_zero_at_an_irrational_state_is_refuted_exactly():
    """det K = -g^2 with g = 81 (x2 - x1)^2 + (9 x1^2 - 2)^2 >= 0: no sign change for the
    intermediate value theorem, a zero at x1 = x2 = +-sqrt(2)/3 that the exact solve of
    g = grad g = 0 finds; replayed at 50 digits."""
    import mpmath

    model = _gain_model(lambda x1, x2: 81 * (x2 - x1) ** 2 + (9 * x1 ** 2 - 2) ** 2)
    report = check_sdc(model, samples=8, workers=1)
    rank = report["controllability"]
    assert rank.status == "refuted" and "touches 0 without changing sign" in rank.detail
    root = math.sqrt(2) / 3
    assert abs(abs(rank.counterexample["x1"]) - root) < 1e-15
    assert rank.counterexample["x1"] == rank.counterexample["x2"]
    with mpmath.workdps(50):
        x = mpmath.sqrt(2) / 3 * (1 if rank.counterexample["x1"] > 0 else -1)
        assert abs(81 * (x - x) ** 2 + (9 * x ** 2 - 2) ** 2) < mpmath.mpf(10) ** -45
    assert report["stabilizability"].status == "refuted"  # A's double 0 is lost there


def test_a_touching_zero_of_abs_terms_and_a_marginal_mode_are_decided_exactly():
    """A rotation whose gain (|x1| - 1/e, pi/4 - |x2|) vanishes at four irrational states
    (det K = -(a^2 + b^2)): the orthant pieces are solved exactly; the lost modes are +-i,
    marginal (Re = 0), never called unstable."""
    x1, x2, u = sp.symbols("x1 x2 u", real=True)
    A = sp.Matrix([[0, 1], [-1, 0]])
    model = sdc_model("rot", [x1, x2], [u], f=list(A * sp.Matrix([x1, x2])), A=A.tolist(),
                      B=[[sp.Abs(x1) - sp.exp(-1)], [sp.pi / 4 - sp.Abs(x2)]],
                      domain={x1: (-1, 1), x2: (-1, 1)})
    report = check_sdc(model, samples=8, workers=1)
    rank, stab = report["controllability"], report["stabilizability"]
    assert rank.status == "refuted" and "touches 0" in rank.detail
    assert abs(abs(rank.counterexample["x1"]) - math.exp(-1)) < 1e-15
    assert abs(abs(rank.counterexample["x2"]) - math.pi / 4) < 1e-15
    assert stab.status == "refuted" and "marginal, Re λ = 0 to 50 digits" in stab.detail
    assert "(unstable" not in stab.detail


def test_a_lost_marginal_mode_at_a_transcendental_state_is_decided_exactly():
    """B vanishes at x1 = 1/e; there A = [[0, e], [-pi, 0]] is all lost, with the
    characteristic polynomial s^2 + e pi: roots on the imaginary axis, shown exactly (its
    s coefficient is 0), at the exact state x1 = exp(-1)."""
    x1, x2, u = sp.symbols("x1 x2 u", real=True)
    A = sp.Matrix([[0, sp.E], [-sp.pi, 0]])
    model = sdc_model("osc", [x1, x2], [u], f=list(A * sp.Matrix([x1, x2])), A=A.tolist(),
                      B=[[0], [x1 - sp.exp(-1)]], domain={x1: (-1, 1), x2: (-1, 1)})
    stab = check_sdc(model, samples=8, workers=1)["stabilizability"]
    assert stab.status == "refuted"
    assert "x1 = exp(-1)" in stab.detail and "of dimension 2" in stab.detail
    assert "coefficient of s^1 is exactly 0" in stab.detail
