"""The soundness fuzzer, standalone: many random models, the checker against the oracle.

    python tests/soundness/run.py --models 2000 --out out/soundness.json [--seed 0]

Model ``i`` is drawn from ``random.Random(f"{seed}:{i}")`` (so a model is reproduced from
its seed and index alone), checked with ``check_sdc`` in a pool of worker processes and
judged by :func:`audit` (shared with ``test_soundness.py``):

* a property **proved** must hold, by the exact oracle, at every point of the exact grid
  (:func:`models.grid_points`) and at every refuting state the checker reported, wherever
  the entries are rational there; otherwise it is a *false proof*;
* a property **refuted** must fail, by the oracle, at the reported state (the exact one,
  else the floats read as decimals), which must lie in the domain; otherwise it is a
  *false refutation*.  Where the entries are not rational at that state (trig at a
  non-special angle) the refutation is counted as not exactly checkable;
* ``identity`` and ``equilibrium`` hold by construction (f = A x, b = 0): a refutation of
  either is listed too.

The JSON summary has the counts, the false proofs and refutations with their models, and
the crashes (an exception in the checker, with its traceback).  Exit code 1 if there is any
false proof or false refutation, else 0.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import json
import math
import random
import signal
import subprocess
import sys
import time
import traceback
from pathlib import Path

import sympy as sp

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from models import SoundnessModel, grid_points, random_model  # noqa: E402
from oracle import (  # noqa: E402
    controllable,
    detectable,
    exact_state_values,
    row_space_basis,
    stabilizable,
    uncontrollable_polynomial,
)

#: The properties judged by the oracle.
JUDGED = ("controllability", "stabilizability", "detectability")
#: The properties that hold by construction of the models.
BY_CONSTRUCTION = ("identity", "equilibrium")
#: The checker's budget per model.
CHECK_OPTIONS = {"samples": 8, "max_boxes": 2000, "time_limit": 20, "workers": 1}


def run_checker(model: SoundnessModel, **options):
    """``check_sdc`` on the model, built with the public API.

    Parameters
    ----------
    model : SoundnessModel
        The model.
    **options
        Overrides of :data:`CHECK_OPTIONS`.

    Returns
    -------
    SDCReport
        The checker's report.
    """
    from vehicle_workbench.analysis.sdc import check_sdc, sdc_model

    sdc = sdc_model(model.name, list(model.states), list(model.inputs), f=model.f,
                    B=sp.Matrix(model.B), A=sp.Matrix(model.A), domain=model.domain_dict(),
                    Q=sp.Matrix(model.Q), R=sp.Matrix(model.R))
    return check_sdc(sdc, **{**CHECK_OPTIONS, **options})


def _holds(prop: str, A: sp.Matrix, B: sp.Matrix, Q: sp.Matrix) -> bool:
    if prop == "controllability":
        return controllable(A, B)
    if prop == "stabilizability":
        return stabilizable(A, B)
    if prop == "detectability":
        return detectable(A, Q)
    raise ValueError(prop)


def reported_state(model: SoundnessModel, result) -> dict | None:
    """The refuting state of a result as exact sympy numbers, or None if there is none.

    The exact counterexample when given (parsed with ``sympify(rational=True)``), else the
    floats read exactly as their decimal ``repr``.
    """
    by_name = {s.name: s for s in model.states}
    canonical = result.extra.get("exact_state") if result.extra else None
    if canonical:  # the exact state the checker moved the refutation to
        return {by_name[k]: sp.sympify(v, rational=True) for k, v in canonical.items()}
    if result.exact_counterexample:
        return {by_name[k]: sp.sympify(v, rational=True)
                for k, v in result.exact_counterexample.items()}
    if result.counterexample:
        if not all(math.isfinite(v) for v in result.counterexample.values()):
            return None
        return {by_name[k]: sp.Rational(repr(float(v)))
                for k, v in result.counterexample.items()}
    return None


def in_domain(model: SoundnessModel, point: dict) -> bool | None:
    """Whether an exact state lies in the (closed) domain; None if sympy cannot tell."""
    if set(point) != set(model.states):
        return False
    for s, (lo, hi) in zip(model.states, model.domain):
        inside = sp.And(sp.Le(lo, point[s]), sp.Le(point[s], hi))
        if inside not in (sp.true, sp.false):
            return None
        if inside == sp.false:
            return False
    return True


#: A false refutation whose state is only near a zero of det K (the verdict stands).
APPROXIMATE = ("approximate witness: det K changes sign within 1e-45 of the state, so "
               "controllability does fail nearby, but not at the state given")


def det_k_changes_sign(model: SoundnessModel, point: dict, delta: int = 45) -> bool:
    """Whether det K (one input) takes both signs, or 0, within ``10**-delta`` of the state.

    A sign change of the continuous det K between two states of the domain puts a zero,
    a state where controllability fails, on the segment between them (intermediate value
    theorem).  Only rational evaluations count; False when it cannot tell.
    """
    if model.B.cols != 1:
        return False
    A, B = sp.Matrix(model.A), sp.Matrix(model.B)
    blocks = [B]
    for _ in range(A.rows - 1):
        blocks.append(A * blocks[-1])
    det = sp.Matrix.hstack(*blocks).det(method="berkowitz")
    signs = set()
    step = sp.Rational(1, 10**delta)
    shifts = [{}] + [{s: d} for s in model.states for d in (step, -step)]
    for shift in shifts:
        moved = {s: point[s] + shift.get(s, 0) for s in model.states}
        if not in_domain(model, moved):
            continue
        value = sp.expand(det.xreplace(moved))
        if value.is_Rational:
            signs.add(sp.sign(value))
    return 0 in signs or {1, -1} <= signs


def _gram_gap(prop: str, A: sp.Matrix, B: sp.Matrix, Q: sp.Matrix) -> sp.Rational:
    """det(K K^T), exactly, for the Kalman matrix of (A, B) (of (A^T, Q) for detectability):
    0 iff the rank drops, tiny when the state is only near a drop."""
    if prop == "detectability":
        A, B = A.T, Q
    blocks = [B]
    for _ in range(A.rows - 1):
        blocks.append(A * blocks[-1])
    K = sp.Matrix.hstack(*blocks)
    return (K * K.T).det()


def _how_near(model: SoundnessModel, prop: str, point: dict, A, B) -> str:
    """What a false refutation's state is: near a rank drop, or not a witness at all."""
    if prop == "controllability" and det_k_changes_sign(model, point):
        return APPROXIMATE
    gap = _gram_gap(prop, A, B, sp.Matrix(model.Q))
    if gap == 0:        # the rank drops here, and every lost mode is stable
        pair = (A, B) if prop == "stabilizability" else (A.T, row_space_basis(model.Q).T)
        lost = uncontrollable_polynomial(*pair)
        poly = sp.Poly([sp.Rational(c.numerator, c.denominator) for c in lost], sp.Symbol("s"))
        roots = ", ".join(str(sp.N(r, 3)) for r in poly.nroots(n=60))
        return (f"the rank drops here, but only for stable modes: lost part {poly.as_expr()} "
                f"(roots {roots}); the unstable mode the checker names is not lost at this "
                f"state (at most near one where it is)")
    if gap < sp.Rational(1, 10**40):
        return (f"near-singular: det(K K^T) = {sp.Float(gap, 3)} exactly at the state (the "
                f"rank drops nearby, if anywhere; not at the state given)")
    return f"not a counterexample: det(K K^T) = {sp.Float(gap, 3)} at the state"


def _at_the_bound(model: SoundnessModel, prop: str, point: dict) -> str:
    """For a state just outside the domain: what the oracle says at the nearest bound."""
    snapped = {}
    for s, (lo, hi) in zip(model.states, model.domain):
        v = point[s]
        snapped[s] = lo if bool(v < lo) else hi if bool(v > hi) else v
    distance = max(abs(sp.N(point[s] - snapped[s], 30)) for s in model.states)
    matrices = exact_state_values(model.A, model.B, model.states, snapped)
    at_bound = ("the oracle cannot judge the nearest state of the domain" if matrices is None
                else f"at the nearest state of the domain {_show(snapped)} the oracle finds "
                     f"{prop} {'holds' if _holds(prop, *matrices, model.Q) else 'fails'}")
    return f"outside by {sp.Float(distance, 3)}; {at_bound}"


def _show(point: dict) -> dict:
    return {s.name: str(v) for s, v in point.items()}


def audit(model: SoundnessModel, report) -> dict:
    """Judge a report against the oracle.

    Parameters
    ----------
    model : SoundnessModel
        The model checked.
    report : SDCReport
        The checker's report on it.

    Returns
    -------
    dict
        ``statuses`` ({property: status}), ``false_proofs``, ``false_refutations``,
        ``confirmed_refutations``, ``unchecked_refutations``,
        ``construction_refutations`` (lists of dicts), ``grid`` (points judged / skipped).
    """
    results = {p.name: p for p in report.properties}
    out = {"statuses": {name: r.status for name, r in results.items()},
           "false_proofs": [], "false_refutations": [], "confirmed_refutations": [],
           "unchecked_refutations": [], "construction_refutations": [],
           "grid": {"judged": 0, "not rational": 0}}
    for name in BY_CONSTRUCTION:
        if name in results and results[name].status == "refuted":
            out["construction_refutations"].append(
                {"property": name, "detail": results[name].detail})

    values: dict = {}

    def at(point: dict):
        key = tuple(point[s] for s in model.states)
        if key not in values:
            values[key] = exact_state_values(model.A, model.B, model.states, point)
        return values[key]

    extra_points = []
    for prop in JUDGED:
        result = results.get(prop)
        if result is None or result.status != "refuted":
            continue
        point = reported_state(model, result)
        if point is None:
            out["unchecked_refutations"].append(
                {"property": prop, "state": None, "reason": "no counterexample given"})
            continue
        if set(point) != set(model.states):
            out["unchecked_refutations"].append(
                {"property": prop, "state": _show(point), "reason": "not a full state"})
            continue
        inside = in_domain(model, point)
        if inside is False:
            out["false_refutations"].append(
                {"property": prop, "state": _show(point), "reason": "outside the domain",
                 "kind": _at_the_bound(model, prop, point), "detail": result.detail})
            continue
        if inside is True:
            extra_points.append(point)
        matrices = at(point) if inside else None
        if matrices is None:
            out["unchecked_refutations"].append(
                {"property": prop, "state": _show(point),
                 "reason": "entries not rational there" if inside else "domain undecided"})
            continue
        if _holds(prop, *matrices, model.Q):
            out["false_refutations"].append(
                {"property": prop, "state": _show(point),
                 "reason": f"the oracle finds {prop} holds there",
                 "kind": _how_near(model, prop, point, *matrices),
                 "A": str(matrices[0].tolist()), "B": str(matrices[1].tolist()),
                 "detail": result.detail})
        else:
            out["confirmed_refutations"].append({"property": prop, "state": _show(point)})

    proved = [p for p in JUDGED if p in results and results[p].status == "proved"]
    if proved:
        seen = set()
        for point in [*grid_points(model), *extra_points]:
            key = tuple(point[s] for s in model.states)
            if key in seen:
                continue
            seen.add(key)
            matrices = at(point)
            if matrices is None:
                out["grid"]["not rational"] += 1
                continue
            out["grid"]["judged"] += 1
            for prop in list(proved):
                if not _holds(prop, *matrices, model.Q):
                    out["false_proofs"].append(
                        {"property": prop, "state": _show(point),
                         "A": str(matrices[0].tolist()), "B": str(matrices[1].tolist()),
                         "detail": results[prop].detail})
                    proved.remove(prop)     # one witness per property is enough
            if not proved:
                break
    return out


# -- the runner -----------------------------------------------------------------------------------
class _Hang(Exception):
    pass


def _alarm(signum, frame):
    raise _Hang("the checker ran past its time limit by more than 120 s")


def one_model(seed: int, index: int) -> dict:
    """Draw, check and audit model ``index`` of ``seed`` (in a worker process).

    Parameters
    ----------
    seed : int
        The run's seed.
    index : int
        The model's index.

    Returns
    -------
    dict
        The model's description, the audit (or the crash) and the seconds taken.
    """
    model = random_model(random.Random(f"{seed}:{index}"), name=f"fuzz{index}")
    record = {"index": index, "model": model.describe()}
    start = time.perf_counter()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(int(CHECK_OPTIONS["time_limit"]) + 120)
    try:
        report = run_checker(model)
        record["check_seconds"] = time.perf_counter() - start
        record["verdict"] = report.verdict
        record["audit"] = audit(model, report)
    except Exception as exc:        # a crash of the checker (or of the audit) is a finding
        record["crash"] = f"{type(exc).__name__}: {exc}"
        record["traceback"] = traceback.format_exc()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    record["seconds"] = time.perf_counter() - start
    return record


def summarise(records: list[dict], seconds: float) -> dict:
    """The JSON summary of a run."""
    counts = {p: {"proved": 0, "refuted": 0, "unknown": 0, "sampled": 0, "other": 0,
                  "confirmed_refutations": 0} for p in JUDGED}
    summary = {"models": len(records), "seconds": round(seconds, 2),
               "mean_seconds_per_model": round(
                   sum(r["seconds"] for r in records) / max(len(records), 1), 3),
               "mean_check_seconds": round(
                   sum(r.get("check_seconds", 0) for r in records) / max(len(records), 1), 3),
               "max_seconds": round(max((r["seconds"] for r in records), default=0), 2),
               "counts": counts, "false_proofs": [], "false_refutations": [],
               "construction_refutations": [], "refutations_not_exactly_checkable": 0,
               "unchecked_refutations": [], "crashes": []}
    limit = CHECK_OPTIONS["time_limit"]
    summary["over_time_limit"] = [
        {"index": r["index"], "seconds": round(r["seconds"], 1), "model": r["model"]}
        for r in sorted(records, key=lambda r: -r["seconds"]) if r["seconds"] > 1.5 * limit]
    for r in sorted(records, key=lambda r: r["index"]):
        if "crash" in r:
            summary["crashes"].append({"index": r["index"], "model": r["model"],
                                       "error": r["crash"], "traceback": r["traceback"]})
            continue
        a = r["audit"]
        for p in JUDGED:
            status = a["statuses"].get(p, "other")
            counts[p][status if status in counts[p] else "other"] += 1
        for c in a["confirmed_refutations"]:
            counts[c["property"]]["confirmed_refutations"] += 1
        for key in ("false_proofs", "false_refutations", "construction_refutations"):
            for item in a[key]:
                summary[key].append({"index": r["index"], "model": r["model"], **item})
        for item in a["unchecked_refutations"]:
            summary["refutations_not_exactly_checkable"] += 1
            if len(summary["unchecked_refutations"]) < 20:
                summary["unchecked_refutations"].append({"index": r["index"], **item})
    return summary


def _checker_version() -> str:
    """The commit of the checked-out project, with ``+dirty`` for uncommitted changes."""
    root = HERE.parents[1]
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, text=True,
                              capture_output=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "analysis", "proofs",
                                "sim"], cwd=root, text=True, capture_output=True,
                               check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("+dirty" if dirty else "")


def main(argv: list[str] | None = None) -> int:
    """Run the fuzzer; write the JSON summary; 1 if anything unsound was found."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("out/soundness.json"))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--start", type=int, default=0, help="index of the first model")
    args = parser.parse_args(argv)

    checker = _checker_version()        # before the run: the checker may change meanwhile
    start = time.perf_counter()
    records = []
    last = start
    with concurrent.futures.ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = [pool.submit(one_model, args.seed, i)
                   for i in range(args.start, args.start + args.models)]
        for future in concurrent.futures.as_completed(futures):
            records.append(future.result())
            now = time.perf_counter()
            if now - last > 30 or len(records) == args.models:
                last = now
                bad = sum(len(r.get("audit", {}).get("false_proofs", []))
                          + len(r.get("audit", {}).get("false_refutations", []))
                          for r in records)
                crashes = sum("crash" in r for r in records)
                print(f"[soundness] {len(records)}/{args.models} models, {now - start:.0f} s,"
                      f" {bad} unsound, {crashes} crashes", file=sys.stderr, flush=True)
    summary = summarise(records, time.perf_counter() - start)
    summary["seed"] = args.seed
    summary["checker"] = checker
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(summary, indent=1))
    print(f"[soundness] {len(summary['false_proofs'])} false proofs, "
          f"{len(summary['false_refutations'])} false refutations, "
          f"{len(summary['crashes'])} crashes -> {args.out}", file=sys.stderr)
    return 1 if summary["false_proofs"] or summary["false_refutations"] else 0


if __name__ == "__main__":
    sys.exit(main())
