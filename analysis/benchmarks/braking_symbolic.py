"""Chapter 3: the symbolic pipeline (structured vs naive, cold vs warm cache) and the
rigorous envelope certificate (boxes per second vs an unproved float grid)."""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from vehicle_workbench.analysis.bench import benchmark, pick, quick, timed

OPTIONS = [(f, s) for f in ("lambda_v", "v") for s in ("chord", "secant")]


def _pipeline() -> str:
    return ("from vehicle_workbench.proofs.braking.controllability import chapter3_symbolic\n"
            f"for f, s in {pick(OPTIONS, OPTIONS[:1])!r}:\n    chapter3_symbolic(f, s)\n")


def _run_python(code: str, env: dict) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, env={**os.environ, **env})
    return time.perf_counter() - start


@benchmark("braking.symbolic_pipeline")
def pipeline_cold_and_warm():
    """Fresh interpreters: all four interpretations, first with an empty disk cache
    (cold: every proof recomputed), then again from the cache (warm).  Baseline: the
    cold run; ratio = cold / warm."""
    with tempfile.TemporaryDirectory() as tmp:
        env = {"XDG_CACHE_HOME": tmp}
        cold = _run_python(_pipeline(), env)
        warm = min(_run_python(_pipeline(), env) for _ in range(pick(2, 1)))
    import_only = _run_python("import vehicle_workbench.proofs.braking.controllability", {})
    return {"seconds": warm, "baseline_seconds": cold, "ratio": cold / warm,
            "cold_seconds": cold, "warm_seconds": warm, "import_seconds": import_only,
            "options": len(pick(OPTIONS, OPTIONS[:1])),
            "baseline": "the same pipeline with an empty cache (fresh interpreter)"}


@benchmark("braking.symbolic_structured_vs_naive")
def structured_vs_naive():
    """One interpretation (lambda_v, chord): identity (3.4) and det(M12).  Structured:
    abstract force symbols, cancel, Berkowitz + factor.  Naive (baseline): ``simplify``
    of every entry of A1 e1 + b - f1 with the friction curve substituted, and
    ``simplify(det(M12))`` of the explicit matrix."""
    import sympy as sp

    from vehicle_workbench.proofs.braking import controllability as bc
    from vehicle_workbench.proofs.braking import model as bm

    def structured():
        for fn in (bm.braking_model, bm.sdc_identity, bc.m_structure):
            fn.cache_clear()
        bm.sdc_identity("lambda_v", "chord")
        return bc.m_structure("lambda_v", "chord").det_M12

    def naive():
        model = bm.braking_model.__wrapped__("lambda_v", "chord")
        residual = model.A1 * sp.Matrix(model.states) + model.b - model.f1
        ok = all(sp.simplify(r.rewrite(sp.exp)) == 0 for r in residual)
        det = sp.simplify((model.A1 * model.G1)[0:3, 1:4].det())
        return ok, sp.count_ops(det)

    seconds, det = timed(structured, repeat=1)
    if quick():   # the naive simplify takes minutes: the quick run times the structured one
        return {"seconds": seconds, "structured_det_ops": int(sp.count_ops(det))}
    baseline, (ok, naive_ops) = timed(naive, repeat=1)
    return {"seconds": seconds, "baseline_seconds": baseline, "ratio": baseline / seconds,
            "naive_identity_proved": ok, "structured_det_ops": int(sp.count_ops(det)),
            "naive_det_ops": int(naive_ops)}


@benchmark("braking.envelope_certificate")
def envelope():
    """The rigorous certificate (lambda_v; chord and secant) from scratch.  Baseline: a
    float grid with as many points as the chord certificate has boxes, signs only (no
    proof, no zero enclosure)."""
    import sympy as sp

    from vehicle_workbench.proofs.braking import chord_slope as cs
    from vehicle_workbench.proofs.braking import envelope as be
    from vehicle_workbench.proofs.braking.friction import NUMPY_FUNCTIONS

    cs._zero_set.cache_clear()
    cs._arb.cache_clear()
    be._envelope_certificate.cache_clear()
    start = time.perf_counter()
    boxes = pick(20_000, 500)
    chord = be.envelope_certificate("lambda_v", "chord", boxes)
    secant = be.envelope_certificate("lambda_v", "secant", boxes)
    seconds = time.perf_counter() - start
    slope = sp.lambdify((cs.slip_symbol(), sp.Symbol("V_x", positive=True)),
                        cs.slope_function("lambda_v", "chord"), [NUMPY_FUNCTIONS, "numpy"])
    side = int(np.sqrt(chord.boxes))

    def grid():
        lam, v = np.meshgrid(np.linspace(0, 1, side), np.linspace(0.5, 35, side))
        return np.sign(slope(lam, v))
    baseline, _ = timed(grid)
    boxes = chord.boxes + secant.boxes
    return {"seconds": seconds, "baseline_seconds": baseline, "ratio": baseline / seconds,
            "boxes": boxes, "boxes_per_second": boxes / seconds,
            "slope_boxes_per_second": chord.slope.certificate.boxes_per_second,
            "fraction_chord": chord.fraction, "fraction_secant": secant.fraction,
            "counterexamples_chord": len(chord.counterexamples)}
