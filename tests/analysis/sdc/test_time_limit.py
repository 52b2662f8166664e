"""``--time-limit`` bounds the whole run, loading included, and memory stays bounded.

Each file below used to run unbounded (an ``expand`` of a power of a sum, eight nested
``exp`` evaluated by sympy at high precision, a CARE of a 30-state chain); each now ends
within the limit plus a few seconds.  The bound asserted is behavioural (limit + 10 s,
on a shared machine), not a benchmark.  What finished before the deadline is kept, what
did not reads ``unknown`` with reason ``time limit`` (or ``memory limit``), and the
verdict is then never ``pass``.
"""
from __future__ import annotations

import faulthandler
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import sympy as sp

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.sdc import _checker, _isolated, _pipeline
from vehicle_workbench.analysis.sdc._loader import loads_sdc
from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._properties import (
    TIME_LIMIT,
    equilibrium,
    identity,
    riccati,
)
from vehicle_workbench.analysis.sdc._request import CheckRequest
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.infra.growth import MAX_EXPANDED_TERMS, symbolic_cost

EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"
LIMIT = 5.0
SLACK = 10.0
NESTED = "exp(exp(exp(exp(exp(exp(exp(exp(x1))))))))"

#: An honest factorisation whose Kalman determinant is ((x1+x2+1)**64+1)**64: the rank
#: certificate expands it (about 10**120 terms, gigabytes within a minute).
POWER = """
name = "power"
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x2", "x1*((x1+x2+1)**64+1)**64"]
A = [["0", "1"], ["((x1+x2+1)**64+1)**64", "0"]]
B = [["1"], ["0"]]
[domain]
x1 = [-1, 1]
x2 = [-1, 1]
"""
#: Eight nested exp in the drift: sympy's zero test evaluated it at high precision.
NESTED_EXP = f"""
name = "nested"
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x2", "{NESTED}"]
A = [["0", "1"], ["0", "0"]]
B = [["0"], ["1"]]
[domain]
x1 = [-1, 1]
x2 = [-1, 1]
"""


def _chain(n: int = 30) -> str:
    """An honest constant chain x_i' = x_{i+1}, x_n' = -x_1 + u (its CARE is the slow part)."""
    states = [f"x{i}" for i in range(1, n + 1)]
    A = [["1" if j == i + 1 else "0" for j in range(n)] for i in range(n - 1)]
    A.append(["-1"] + ["0"] * (n - 1))
    return "\n".join([
        'name = "chain"', f"states = {json.dumps(states)}", 'inputs = ["u"]', "[model]",
        f"f = {json.dumps(states[1:] + ['-x1'])}", f"A = {json.dumps(A)}",
        f"B = {json.dumps([['0']] * (n - 1) + [['1']])}", "[domain]",
        *(f"{x} = [-1, 1]" for x in states), ""])


def _check(tmp_path, text: str, *argv: str, name: str = "model"):
    """Run ``workbench check-sdc`` on ``text``; ``(code, seconds, stdout, json)``."""
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    report = tmp_path / f"{name}.json"
    start = time.monotonic()
    code = main(["check-sdc", str(path), "--json", str(report), *argv])
    seconds = time.monotonic() - start
    return code, seconds, report.read_text(), json.loads(report.read_text())


def _statuses(doc) -> dict[str, tuple[str, str]]:
    return {p["name"]: (p["status"], p["detail"]) for p in doc["properties"]}


def _stopped(doc, reason: str = TIME_LIMIT) -> list[str]:
    return [p["name"] for p in doc["properties"]
            if p["status"] == "unknown" and p["detail"].startswith(reason)]


# -- the three findings, through the command --------------------------------------------


def test_a_power_of_a_sum_ends_at_the_time_limit(tmp_path, capsys):
    code, seconds, _, doc = _check(tmp_path, POWER, "--time-limit", str(LIMIT), name="power")
    out = capsys.readouterr().out
    assert seconds < LIMIT + SLACK
    assert code == 3 and doc["verdict"] == "unknown"
    assert "controllability" in _stopped(doc) and "time limit" in out
    assert _statuses(doc)["identity"][0] == "proved"  # finished before the deadline: kept


def test_eight_nested_exp_end_within_the_limit(tmp_path, capsys):
    code, seconds, _, doc = _check(tmp_path, NESTED_EXP, "--time-limit", str(LIMIT),
                                   name="nested")
    capsys.readouterr()
    assert seconds < LIMIT + SLACK
    assert code == 3 and doc["verdict"] == "unknown"
    status, detail = _statuses(doc)["identity"]
    # not rewritten symbolically: the growth bound sends it to the 50-digit sampling
    assert status == "unknown" and "nests exp 8 deep" in detail
    assert all(s in ("proved", "sampled", "unknown") for s, _ in _statuses(doc).values())


def test_the_constant_30_state_chain_ends_within_the_limit(tmp_path, capsys):
    # it used to run for minutes; the structural certificate and Bartels-Stewart
    # Lyapunov solves now settle it well inside the limit
    limit = 2 * LIMIT
    code, seconds, _, doc = _check(tmp_path, _chain(), "--time-limit", str(limit),
                                   name="chain")
    capsys.readouterr()
    assert seconds < limit + SLACK
    assert code in (0, 3)
    statuses = _statuses(doc)
    assert statuses["identity"][0] == "proved"
    assert all(s in ("proved", "sampled") or name in _stopped(doc)
               for name, (s, _) in statuses.items())


def test_what_finished_before_the_deadline_is_kept(tmp_path, capsys):
    # far more Riccati samples than the limit allows: riccati cannot finish
    limit = 2 * LIMIT
    code, seconds, _, doc = _check(tmp_path, _chain(), "--time-limit", str(limit),
                                   "--samples", "100000", name="chain")
    out = capsys.readouterr().out
    assert seconds < limit + SLACK
    assert code == 3 and doc["verdict"] == "unknown"
    statuses = _statuses(doc)
    assert statuses["identity"][0] == "proved"
    assert statuses["riccati"][0] == "unknown" and "riccati" in _stopped(doc)
    # whatever did not finish says so; nothing unfinished reads proved
    assert all(s == "proved" or name in _stopped(doc) for name, (s, _) in statuses.items())
    assert f"time limit {limit:g} s" in out


def test_the_memory_limit_stops_a_growing_expansion_promptly(tmp_path):
    # a fresh interpreter, so the check process's address space is only its own
    path = tmp_path / "power.toml"
    path.write_text(POWER)
    report = tmp_path / "power.json"
    start = time.monotonic()
    run = subprocess.run([sys.executable, "-m", "vehicle_workbench.analysis.cli", "check-sdc",
                          str(path), "--memory-limit", "700", "--time-limit", "120",
                          "--json", str(report)], capture_output=True, text=True,
                         timeout=300)
    seconds = time.monotonic() - start
    assert run.returncode == 3, run.stderr
    assert seconds < 60
    assert "Traceback" not in run.stderr
    doc = json.loads(report.read_text())
    assert doc["verdict"] == "unknown" and "controllability" in _stopped(doc, "memory")
    assert "memory limit" in run.stdout


# -- the shipped examples -----------------------------------------------------------------


@pytest.mark.parametrize(("name", "expected"), [("pendulum", 0), ("braking_secant", 0)])
def test_the_examples_keep_their_verdicts_under_a_tighter_limit(name, expected, capsys):
    # under the default limit (600 s) the reports are the golden ones (test_golden);
    # braking_chord (the slowest) is run under 120 s by test_workers, against its golden
    argv = ["check-sdc", str(EXAMPLES / f"{name}.sdc.toml"), "--time-limit", "120"]
    assert main(argv) == expected
    capsys.readouterr()


# -- the child process ----------------------------------------------------------------------


def _pendulum():
    x1, x2, u = sp.symbols("x1 x2 u", real=True)
    return sdc_model("pendulum", [x1, x2], [u], f=[x2, -sp.sin(x1)], B=[[0], [1]],
                     A=[[0, 1], [-sp.sinc(x1), 0]], domain={x1: (-3, 3), x2: (-5, 5)})


def test_the_api_isolates_on_request_with_the_same_report():
    plain = _checker.check_sdc(_pendulum(), samples=4, max_boxes=700)
    seen = []
    isolated = _checker.check_sdc(_pendulum(), samples=4, max_boxes=700, isolate=True,
                                  time_limit=120, on_result=lambda r: seen.append(r.name))
    assert isolated.verdict == plain.verdict == "pass"
    assert [p.status for p in isolated.properties] == [p.status for p in plain.properties]
    assert tuple(seen) == tuple(p.name for p in plain.properties)  # streamed, in order


def test_a_deadline_before_anything_finished_is_never_pass():
    report = _checker.check_sdc(_pendulum(), samples=4, isolate=True, time_limit=1e-3)
    assert report.verdict == "unknown" and report.exit_code == 3
    assert all(p.status == "unknown" and p.detail.startswith(TIME_LIMIT)
               for p in report.properties if p.status != "proved")


def _abort(*args, **kwargs):
    faulthandler.disable()  # no dump of the planted crash in the test's output
    os.kill(os.getpid(), signal.SIGSEGV)


def _no_memory(*args, **kwargs):
    raise MemoryError


def _bug(*args, **kwargs):
    raise TypeError("planted\nsecond line")


def test_a_crash_of_the_child_is_unknown_with_the_reason(monkeypatch, forked):
    monkeypatch.setattr(_pipeline, "riccati", _abort)
    outcome = _isolated.run_isolated(
        _pendulum(), CheckRequest(samples=4, max_boxes=700, time_limit=60))
    report = outcome.report
    assert outcome.exit_code == 3 and report.verdict == "unknown"
    assert report["detectability"].status == "proved"  # sent before the crash
    assert report["riccati"].status == "unknown" and "SIGSEGV" in report["riccati"].detail


def test_a_memory_error_in_the_child_is_unknown_memory_limit(monkeypatch, forked):
    monkeypatch.setattr(_pipeline, "riccati", _no_memory)
    report = _isolated.run_isolated(_pendulum(), CheckRequest(samples=4, max_boxes=700)).report
    assert report["riccati"].detail.startswith("memory limit") and report.verdict == "unknown"


def test_an_internal_error_is_exit_4_in_one_line(monkeypatch, tmp_path, capsys, forked):
    monkeypatch.setattr(_pipeline, "riccati", _bug)
    code = main(["check-sdc", str(EXAMPLES / "pendulum.sdc.toml"), "--samples", "4"])
    err = capsys.readouterr().err
    assert code == 4 and err.count("\n") == 1 and "TypeError: planted" in err
    assert "Traceback" not in err


# -- the cooperative budget and the growth bound ---------------------------------------------


def test_each_step_returns_unknown_time_limit_on_a_spent_budget():
    model = loads_sdc(_chain(4))
    spent = Budget(0.0)
    for result in (identity(model, budget=spent), equilibrium(model, budget=spent),
                   riccati(model, samples=4, budget=spent)):
        assert result.status == "unknown" and result.detail.startswith(TIME_LIMIT), result
    report = _checker.check_sdc(model, time_limit=1e-9, samples=4)
    assert report.verdict == "unknown"
    assert all(p.detail.startswith(TIME_LIMIT) for p in report.properties
               if p.status == "unknown")


def test_the_growth_bound_skips_expansions_before_they_start():
    x1, x2 = sp.symbols("x1 x2", real=True)
    huge = ((x1 + x2 + 1)**64 + 1)**64
    assert f"more than {MAX_EXPANDED_TERMS} terms" in symbolic_cost(x1 * (huge - 1))
    assert symbolic_cost(sp.sympify(NESTED, locals={"x1": x1})) is not None
    assert symbolic_cost((x1 + x2 + 1)**8 - sp.sin(x1) / x1) is None
    honest = sdc_model("p", [x1, x2], [sp.Symbol("u", real=True)], f=[x2, x1 * huge - x1],
                       A=[[0, 1], [huge - 1, 0]], B=[[0], [1]],
                       domain={x1: (-1, 1), x2: (-1, 1)})
    start = time.monotonic()
    result = identity(honest, samples=4)
    assert time.monotonic() - start < 30
    assert result.status == "unknown" and "not rewritten symbolically" in result.detail


#: A 4-state, 2-input pair with a trigonometric column (from a soundness run): the exact
#: determinant of K Kᵀ, which cannot be interrupted once started, ran for minutes past the
#: in-process deadline; its term bound (about 8e14) now skips it.
TRIG_4X2 = """
states = ["x1", "x2", "x3", "x4"]
inputs = ["u1", "u2"]
[model]
A = [["0", "x4**2 + 1", "sin(x3)", "-1"], ["0", "0", "x1**2 + 1", "x2**2 + 1"],
     ["-x1", "x4 - 1", "0", "0"], ["0", "x4 - 1", "1 - cos(x3)", "0"]]
f = ["(x4**2 + 1)*x2 + sin(x3)*x3 - x4", "(x1**2 + 1)*x3 + (x2**2 + 1)*x4",
     "-x1*x1 + (x4 - 1)*x2", "(x4 - 1)*x2 + (1 - cos(x3))*x3"]
B = [["-1", "0"], ["0", "-3"], ["-3", "2"], ["2", "-1"]]
[weights]
Q = [[0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
[domain]
x1 = [-2, 2]
x2 = [-2, 2]
x3 = ["-pi", "pi"]
x4 = [-2, 2]
"""


def test_an_in_process_check_of_a_dense_trigonometric_pair_ends_by_its_deadline():
    from vehicle_workbench.analysis.sdc._recheck import exact_stabilizable
    from vehicle_workbench.proofs.controllability._stabilizability import (
        MAX_DETERMINANT_TERMS,
        determinant_terms,
    )

    model = loads_sdc(TRIG_4X2)
    blocks = [model.B]
    for _ in range(model.n - 1):
        blocks.append(model.A * blocks[-1])
    K = sp.Matrix.hstack(*blocks)
    assert determinant_terms(K * K.T) > MAX_DETERMINANT_TERMS
    start = time.monotonic()
    report = _checker.check_sdc(model, samples=8, max_boxes=2000, time_limit=20, workers=1)
    assert time.monotonic() - start < 20 + 10
    stab = report["stabilizability"]
    if stab.status == "refuted":  # never at a state where the pair is exactly stabilizable
        # (sin and cos of a rational state are not algebraic: the exact test may not decide)
        # the exact state where there is one (an algebraic root such as sqrt(2)/2: its
        # 50-digit decimal is a rational where the pair may be stabilizable)
        state = (stab.extra.get("exact_state") or stab.exact_counterexample
                 or {k: repr(v) for k, v in stab.counterexample.items()})
        subs = {s: sp.nsimplify(state[s.name], rational=True) for s in model.states}
        assert exact_stabilizable(model.A.subs(subs), model.B.subs(subs)) is not True


#: Eight states, two inputs, sign, abs, sqrt and trigonometric entries (from an
#: adversarial run): the exact rank-deficient state along one coordinate once built a
#: determinant over a ring with one variable per transcendental constant (sin(1/2), ...)
#: and ran past five minutes, beyond any time limit.
EIGHT_STATES = """name = "s022"
states = ["x0", "x1", "x2", "x3", "x4", "x5", "x6", "x7"]
inputs = ["u0", "u1"]

[model]
f = ["(1)*x1 + (2 + sin(x4))*x3",
     "(-1)*x2 + (2 + tanh(x3))*x6",
     "(sqrt(2 + x2))*x5",
     "(x5*x5)*x0",
     "(2 + sign(x1))*x3",
     "(1 + abs(x4))*x7",
     "(-3/2)*x1 + (-1)*x6",
     "0"]
B = [["0", "0"],
     ["0", "0"],
     ["0", "0"],
     ["cos(x5)", "9/10*sin(x5)"],
     ["0", "0"],
     ["0", "0"],
     ["0", "0"],
     ["sin(x3)", "cos(x3)"]]
A = [["0", "1", "0", "2 + sin(x4)", "0", "0", "0", "0"],
     ["0", "0", "-1", "0", "0", "0", "2 + tanh(x3)", "0"],
     ["0", "0", "0", "0", "0", "sqrt(2 + x2)", "0", "0"],
     ["x5*x5", "0", "0", "0", "0", "0", "0", "0"],
     ["0", "0", "0", "2 + sign(x1)", "0", "0", "0", "0"],
     ["0", "0", "0", "0", "0", "0", "0", "1 + abs(x4)"],
     ["0", "-3/2", "0", "0", "0", "0", "-1", "0"],
     ["0", "0", "0", "0", "0", "0", "0", "0"]]
b = ["0", "0", "0", "0", "0", "0", "0", "0"]

[domain]
x0 = [-1.5, 1.5]
x1 = [-1.5, 1.5]
x2 = [-1.5, 1.5]
x3 = [-1.5, 1.5]
x4 = [-1.5, 1.5]
x5 = [-1.5, 1.5]
x6 = [-1.5, 1.5]
x7 = [-1.5, 1.5]
"""


def test_a_refutation_of_an_eight_state_nonsmooth_pair_ends_by_its_deadline():
    model = loads_sdc(EIGHT_STATES)
    start = time.monotonic()
    report = _checker.check_sdc(model, samples=8, max_boxes=2000, time_limit=20, workers=1)
    assert time.monotonic() - start < 20 + 10
    assert report["stabilizability"].status in ("refuted", "unknown")
