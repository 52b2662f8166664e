"""check-sdc on the chapter-3 example files agrees with the chapter-3 proofs (proofs.braking_*).

The files ``analysis/sdc/examples/braking_{chord,secant}.sdc.toml`` are user input written by
hand from ``shared/spec/braking-model.md``; here they are compared with
:func:`proofs.braking.model.braking_model` (same plant and factorisation), and the
checker's verdicts with what :mod:`proofs.braking.model`, :mod:`proofs.braking.chord_slope` and
:mod:`proofs.braking.controllability` prove: the identity, whether controllability is
refuted, where the chord slope vanishes, and the uncontrollable eigenvalue.
"""
from __future__ import annotations

import functools
from pathlib import Path

import pytest
import sympy as sp

from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._loader import load_sdc
from vehicle_workbench.proofs.controllability._pbh import (
    MatrixAtPoint,
    kalman_gap,
    uncontrollable_modes,
)

EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"
#: one worker for the module, so each file's report (about 30 s) is computed once
pytestmark = pytest.mark.xdist_group("braking_examples")
FACTORISATIONS = ("chord", "secant")


@functools.cache
def report(sdc_force: str):
    return check_sdc(load_sdc(EXAMPLES / f"braking_{sdc_force}.sdc.toml"), samples=16,
                     max_boxes=6000)


@functools.cache
def theirs(sdc_force: str):
    from vehicle_workbench.proofs.braking.model import braking_model

    return braking_model("lambda_v", sdc_force)


@pytest.mark.parametrize("sdc_force", FACTORISATIONS)
def test_the_file_is_the_chapter3_model(sdc_force):
    """Same f1, G1, A1, b as proofs.braking.model (default options), entry by entry."""
    mine = load_sdc(EXAMPLES / f"braking_{sdc_force}.sdc.toml")
    model = theirs(sdc_force)
    rename = dict(zip(model.states, mine.states))
    params = model.parameters
    for name, ours, ref in (("f", mine.f, model.f1), ("B", mine.B, model.G1),
                            ("A", mine.A, model.A1), ("b", mine.b, model.b)):
        ref = sp.Matrix(model.explicit(sp.Matrix(ref))).xreplace(params).xreplace(rename)
        assert ours.shape == ref.shape, name
        points = [dict(zip(mine.states, p)) for p in
                  ([sp.Rational(31, 2), sp.Rational(1, 3), sp.Rational(-1, 5),
                    sp.Rational(1, 10), sp.Rational(1, 20), sp.Rational(-1, 10),
                    sp.Rational(3, 10)],
                   [sp.Rational(3, 2), sp.Rational(-7, 4), sp.Rational(2, 3),
                    sp.Rational(-3, 20), sp.Rational(7, 10), sp.Rational(1, 7),
                    sp.Rational(-1, 8)])]
        for i in range(ref.shape[0]):
            for j in range(ref.shape[1]):
                for point in points:
                    diff = (ours[i, j] - ref[i, j]).xreplace(point)
                    assert abs(sp.N(diff, 40)) < 1e-30, (name, i, j)


@pytest.mark.parametrize("sdc_force", FACTORISATIONS)
def test_identity_agrees(sdc_force):
    from vehicle_workbench.proofs.braking.model import sdc_identity

    assert sdc_identity("lambda_v", sdc_force).residual == 0
    assert report(sdc_force)["identity"].status == "proved"


def test_secant_passes_and_chord_fails_as_the_chapter3_proofs_say():
    from vehicle_workbench.proofs.braking.chord_slope import zero_set
    from vehicle_workbench.proofs.braking.controllability import uncontrollable_families

    # chapter 3: the secant slope is positive on the envelope, the chord slope vanishes
    assert not zero_set("lambda_v", "secant", 2000).has_zeros
    assert zero_set("lambda_v", "chord", 2000).has_zeros
    secant, chord = report("secant"), report("chord")
    assert secant["controllability"].status == "proved"
    assert secant.verdict == "pass" and secant.exit_code == 0
    assert chord["controllability"].status == "refuted"
    # chapter 3's families: an uncontrollable mode 0 (not stabilizable) when slopes vanish
    unstabilizable = [f for f in uncontrollable_families("lambda_v", "chord")
                      if not f.stabilizable]
    assert unstabilizable
    assert chord["stabilizability"].status == "refuted"
    assert chord.verdict == "fail" and chord.exit_code == 1
    assert chord["detectability"].status == secant["detectability"].status == "proved"


def test_chord_counterexample_sits_on_the_slope_zero_set():
    """At the checker's state, at least two slopes vanish (chapter 3's families need two),
    each slip on the zero lambda_0(Vx) that proofs.braking.chord_slope encloses to 50
    digits."""
    from vehicle_workbench.proofs.braking.chord_slope import enclose_root

    result = report("chord")["controllability"]
    point = result.exact_counterexample or {k: repr(v) for k, v in
                                            result.counterexample.items()}
    speed = sp.Rational(point["Vx"])
    root = enclose_root("lambda_v", speed)
    on_zero = [k for k in ("e5", "e6", "e7")
               if abs(float(sp.Rational(point[k]) + sp.Rational(3, 20)) - root.mid) < 1e-9]
    assert len(on_zero) >= 2, (point, root)


@pytest.mark.parametrize("name", ["controllability", "stabilizability"])
def test_chord_counterexamples_replay(name):
    model = load_sdc(EXAMPLES / "braking_chord.sdc.toml")
    result = report("chord")[name]
    point = result.exact_counterexample
    coords = [point[n] for n in model.names]
    A = MatrixAtPoint(model.A, model.states)(coords)
    B = MatrixAtPoint(model.B, model.states)(coords)
    from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator

    scaling = PairEvaluator(model.A, model.B, model.states, model.float_domain()).scaling
    assert kalman_gap(A, B, scaling) < 1e-30
    modes = uncontrollable_modes(A, B, scaling=scaling)
    lost = [md for md in modes if not md.controllable]
    # the mode chapter 3 finds: lambda = 0, uncontrollable, so not stabilizable
    assert any(abs(md.eigenvalue) < 1e-30 and md.unstable for md in lost)
    # and the float state as reported is within rounding of it
    floats = [repr(result.counterexample[n]) for n in model.names]
    near = kalman_gap(MatrixAtPoint(model.A, model.states)(floats),
                      MatrixAtPoint(model.B, model.states)(floats), scaling)
    assert near < 1e-12
