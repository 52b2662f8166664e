"""A fuzzer of ``workbench check-sdc``: random files through the CLI, in process.

Random expression trees over the whitelist (and a few forbidden constructs), inside
random TOML documents (keys missing, extra or of the wrong type, huge and non-finite
numbers, odd names), are written to a fresh folder and run through
``vehicle_workbench.analysis.cli.main`` with a small time limit and small budgets.
Whatever the file:

* the exit code is 0, 1, 2 or 3 (never 4, an internal error);
* stderr carries no traceback, and at most one line for exit code 2;
* nothing is written in the folder but the outputs named on the command line.

``FUZZ_EXAMPLES`` sets the number of files (by default 30, the same ones every run, for
CI); ``make fuzz`` runs many random ones.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

from vehicle_workbench.analysis.cli import main

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import processes  # noqa: E402

#: Files per run: a few, and the same ones every run (derandomised), unless FUZZ_EXAMPLES
#: asks for more; then they are random (``make fuzz``).
EXAMPLES = int(os.environ.get("FUZZ_EXAMPLES", "30"))
RANDOM = "FUZZ_EXAMPLES" in os.environ

# -- expressions ---------------------------------------------------------------------------
FUNCTIONS = ["sin", "cos", "tan", "exp", "log", "sqrt", "atan", "sinc", "abs", "sign", "tanh"]
NUMBERS = ["0", "1", "2", "0.5", "1e-3", "3.25", "1e308", "1e400", "10", "7", "0.1",
           "123456789"]
FORBIDDEN = ["__import__('os')", "x1.real", "x1[0]", "(lambda: 1)()", "eval('1')",
             "x1 if 1 else 2", "max(x1, 1)", "Piecewise(1)", "'a'", "x1 // 2", "x1 ^ 2",
             "not x1", "[x1]", "x1 == 1", "f'{x1}'", "1(2)", "'\\d'", "copysign(1, x1)", "e",
             "E", "I"]


def _leaves(names):
    return st.one_of(st.sampled_from(names), st.sampled_from(NUMBERS),
                     st.sampled_from(["pi", "k"]))


def _trees(names, forbidden: bool):
    def extend(inner):
        options = [
            st.tuples(inner, st.sampled_from(["+", "-", "*", "/"]), inner).map(
                lambda t: f"({t[0]}) {t[1]} ({t[2]})"),
            st.tuples(inner, st.sampled_from(["2", "3", "-1", "(1/3)", "0.5", "-2", "100",
                                              "x1"])).map(lambda t: f"({t[0]})**{t[1]}"),
            st.tuples(st.sampled_from(FUNCTIONS), inner).map(lambda t: f"{t[0]}({t[1]})"),
            inner.map(lambda t: f"-({t})"),
        ]
        return st.one_of(*options)
    base = _leaves(names)
    if forbidden:
        base = st.one_of(base, st.sampled_from(FORBIDDEN))
    return st.recursive(base, extend, max_leaves=6)


# -- documents ------------------------------------------------------------------------------
ODD_NAMES = ["e", "pi", "copysign", "lambda", "math", "\uff581", "x\n1", "x\u202e", "1x",
             "_x", "a b", "sin", "u", "x1"]
ODD_NUMBERS = ["1e400", "-1e400", "nan", "inf", "-inf", '"1e308*10"', "1e308", "-1e308",
               "true", '"pi"', "[1, 2]", "{a = 1}", "-0.0", "123456789012345678"]
#: What a document may get wrong (at most one per document, so that each is reached
#: past the others); None: nothing.
FAULTS = [None, None, None, None, "name", "state", "missing", "extra", "parameter",
          "forbidden", "shape", "domain", "weights", "corrupt", "dag", "deep"]
#: Definitions built on the previous one: used twice (the tree doubles, "dag") or nested
#: once (the depth grows, "deep").
DAG_FORMS = ["{p}*{p} + {p}", "({p} + x1)*{p}", "sin({p})*{p}", "{p}**2 - {p}",
             "{p}*{p}*{p}"]
DEEP_FORMS = ["sin({p})", "x1*({p} + 1)", "({p} + 1)**2", "exp({p}/3)", "tanh({p}) + x1",
              "atan({p})", "cos({p})*x1", "1 + {p}**3"]


def _toml_string(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)


@st.composite
def documents(draw) -> str:
    """A TOML model with random expressions and at most one random fault."""
    fault = draw(st.sampled_from(FAULTS))
    n = draw(st.integers(1, 2))
    states = [f"x{i + 1}" for i in range(n)]
    if fault == "state":
        states[draw(st.integers(0, n - 1))] = draw(st.sampled_from(ODD_NAMES + ["θ"]))
    names = [s for s in states if s.isidentifier()] or ["x1"]
    tree = _trees(names, forbidden=fault == "forbidden")

    def expr() -> str:
        return _toml_string(draw(tree))
    sections = {}
    name = (draw(st.sampled_from(["p\nverdict: pass", "", "\x1b[2J", "x" * 300, "ok"]))
            if fault == "name" else "fuzz")
    sections["name"] = f"name = {_toml_string(name)}"
    sections["states"] = "states = " + json.dumps(states, ensure_ascii=False)
    inputs = draw(st.sampled_from([["u"], ["u"], ["u", "v"]]))
    sections["inputs"] = "inputs = " + json.dumps(inputs)
    k = (draw(st.sampled_from(ODD_NUMBERS)) if fault == "parameter"
         else draw(st.sampled_from(["2", "0.5", "-1", "7"])))
    key = draw(st.sampled_from(["e", "x1", "sin", "k"])) if fault == "parameter" else "k"
    sections["parameters"] = f"[parameters]\n{key} = {k}"
    rows = n + (1 if fault == "shape" and draw(st.booleans()) else 0)
    model = ["[model]", "f = [" + ", ".join(expr() for _ in range(rows)) + "]",
             "A = [" + ", ".join("[" + ", ".join(expr() for _ in range(n)) + "]"
                                 for _ in range(n)) + "]"]
    m = len(inputs) + (1 if fault == "shape" and rows == n else 0)
    model.append("B = [" + ", ".join("[" + ", ".join(expr() if draw(st.booleans()) else '"1"'
                                                     for _ in range(m)) + "]"
                                     for _ in range(n)) + "]")
    if draw(st.booleans()):
        model.append("b = [" + ", ".join(expr() for _ in range(n)) + "]")
    sections["model"] = "\n".join(model)
    domain = ["[domain]"]
    for i, s in enumerate(states):
        low = draw(st.sampled_from(["-1", "-2.5", "0", "0.5"]))
        high = draw(st.sampled_from(["1", "2", "3.0", "0.75"]))
        if fault == "domain" and i == 0:
            low, high = draw(st.sampled_from([(low, o) for o in ODD_NUMBERS]
                                             + [(o, high) for o in ODD_NUMBERS]
                                             + [("2", "1")]))
        domain.append(f"{_toml_string(s)} = [{low}, {high}]")
    sections["domain"] = "\n".join(domain)
    if fault == "weights" or draw(st.integers(0, 4)) == 0:
        good = ["Q = " + json.dumps(np_eye(n)), "R = " + json.dumps(np_eye(len(inputs)))]
        bad = ["R = [[0]]", "R = [[1e400]]", "Q = [[1]]", 'R = [["1"]]', "S = 1",
               "R = [[nan]]", "Q = [[-1, 0], [0, 1]]"]
        sections["weights"] = "[weights]\n" + draw(st.sampled_from(bad if fault == "weights"
                                                                    else good))
    if fault in ("dag", "deep"):
        forms = draw(st.lists(st.sampled_from(DAG_FORMS if fault == "dag" else DEEP_FORMS),
                              min_size=1, max_size=draw(st.sampled_from([8, 40, 200]))))
        chain = ["[definitions]", 'd0 = "x1"'] + [
            f'd{i} = "{form.format(p=f"d{i - 1}")}"' for i, form in enumerate(forms, 1)]
        sections["definitions"] = "\n".join(chain)
        last = f"d{len(forms)}"
        sections["model"] = sections["model"].replace('f = ["', f'f = ["{last}*0 + ', 1) \
            .replace('A = [["', f'A = [["{last} + ', 1)
    if fault == "missing":
        del sections[draw(st.sampled_from(sorted(sections)))]
    if fault == "extra":
        sections["extra"] = draw(st.sampled_from(["extra = 1", "[Model]\nf = 1",
                                                  '"evil\\nverdict: pass" = 1']))
    top = [sections.pop(k) for k in ("extra", "name", "states", "inputs") if k in sections]
    if "definitions" in sections:  # after the parameters, before the model
        order = ["parameters", "definitions", "model", "domain", "weights"]
        sections = {k: sections[k] for k in order if k in sections}
    text = "\n".join(top + list(sections.values())) + "\n"
    if fault == "corrupt":
        cut = draw(st.integers(0, len(text)))
        text = text[:cut] + draw(st.sampled_from(["[", "\x00", '"', "]]", "é", "=\n"])) \
            + text[cut:]
    return text


def np_eye(n: int) -> list[list[int]]:
    """The n x n identity as nested lists."""
    return [[int(i == j) for j in range(n)] for i in range(n)]


# -- the property ---------------------------------------------------------------------------
VALID = """name = "fuzz"
states = ["x1", "x2"]
inputs = ["u"]
[parameters]
k = 2
[model]
f = ["x2", "-k*sin(x1) - x2"]
A = [["0", "1"], ["-k*sinc(x1)", "-1"]]
B = [["0"], ["1"]]
[domain]
x1 = [-1, 1]
x2 = [-2, 2]
"""


@given(doc=documents(), outputs=st.sampled_from(["none", "json", "both", "link",
                                                 "dangling link"]))
@example(doc=VALID, outputs="both")
@example(doc=VALID.replace("[model]", "[definitions]\nd0 = \"x1\"\n" + "\n".join(
    f'd{i} = "d{i - 1}*d{i - 1} + d{i - 1}"' for i in range(1, 41)) + "\n[model]").replace(
    '"-k*sinc(x1)"', '"-k*sinc(x1) + 0*d40"'), outputs="link")
@example(doc=VALID.replace("[model]", "[definitions]\nd0 = \"x1\"\n" + "\n".join(
    f'd{i} = "sin(d{i - 1})"' for i in range(1, 1001)) + "\n[model]").replace(
    '"-k*sinc(x1)"', '"-k*sinc(x1) + 0*d1000"'), outputs="dangling link")
@example(doc=VALID.replace('"-1"]]', '"-1 + 0*x1"]]').replace("x2 = [-2, 2]", "x2 = [2, 3]"),
         outputs="json")
@example(doc=VALID.replace('"-k*sinc(x1)"', '"-k*sin(x1)"'), outputs="none")
@settings(max_examples=EXAMPLES, deadline=None, derandomize=not RANDOM,
          suppress_health_check=[HealthCheck.function_scoped_fixture,
                                 HealthCheck.too_slow, HealthCheck.data_too_large])
def test_any_file_gives_a_clean_exit(doc, outputs, capfd):
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        path = folder / "model.toml"
        path.write_text(doc, encoding="utf-8")
        named = {"none": [], "json": ["--json", folder / "out" / "r.json"],
                 "both": ["--json", folder / "r.json", "--markdown", folder / "r.md"],
                 "link": ["--json", folder / "link.json"],
                 "dangling link": ["--markdown", folder / "link.md"]}.get(outputs)
        targets = {}
        if outputs in ("link", "dangling link"):  # written through, the link kept
            link = named[1]
            target = folder / "targets" / ("t.json" if outputs == "link" else "t.md")
            target.parent.mkdir()
            if outputs == "link":
                target.write_text("old")
            link.symlink_to(target)
            targets[link] = target
        argv = ["check-sdc", str(path), "--time-limit", "8", "--samples", "3",
                "--max-boxes", "100", *map(str, named)]
        capfd.readouterr()
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
        out, err = capfd.readouterr()
        event(f"exit {code}")
        assert code in (0, 1, 2, 3), f"exit {code}\n{doc}\n--- stderr\n{err}\n--- stdout\n{out}"
        assert "Traceback" not in err and "Traceback" not in out, f"{doc}\n{err}{out}"
        if code == 2:
            assert err.count("\n") <= 1, f"{doc}\n{err}"
        else:
            assert not err, f"{doc}\n{err}"
        for link, target in targets.items():
            assert link.is_symlink(), f"the link {link.name} was replaced\n{doc}"
            if code in (0, 1, 3):
                assert target.read_text() != "old", f"the link's target was not written\n{doc}"
        allowed = {path} | {Path(p) for p in named[1::2]} | set(targets.values())
        allowed |= {p.parent for p in list(allowed)}
        written = {p for p in folder.rglob("*")}
        assert written <= allowed | {folder}, sorted(map(str, written - allowed))


# -- stopping a run at a random moment --------------------------------------------------
#: Runs stopped per test run (the same ones every run unless FUZZ_EXAMPLES is set).
STOPS = int(os.environ.get("FUZZ_STOPS", "4"))
#: A model whose search keeps two workers busy well past any of the delays below.
BUSY = VALID.replace('B = [["0"], ["1"]]', 'B = [["0"], ["x1**2 - 2*x1*x2 + x2**2 + 1e-9"]]')


@pytest.mark.skipif(not processes.AVAILABLE, reason="processes are listed through /proc")
@given(doc=st.one_of(st.just(BUSY), documents()),
       signum=st.sampled_from([signal.SIGINT, signal.SIGTERM, signal.SIGKILL]),
       delay=st.floats(0.0, 4.0), workers=st.sampled_from(["1", "2"]))
@settings(max_examples=STOPS, deadline=None, derandomize=not RANDOM,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
def test_a_run_stopped_at_any_moment_leaves_no_process(doc, signum, delay, workers):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "model.toml"
        path.write_text(doc, encoding="utf-8")
        with processes.Watch() as watch:
            proc = subprocess.Popen(
                [sys.executable, "-m", "vehicle_workbench.analysis.cli", "check-sdc",
                 str(path), "--workers", workers, "--time-limit", "60"],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                preexec_fn=processes.default_sigint)
            end = time.monotonic() + delay
            while time.monotonic() < end and proc.poll() is None:
                watch.poll()
                time.sleep(0.05)
            if proc.poll() is None:
                proc.send_signal(signum)
            out, err = proc.communicate(timeout=90)
            left = watch.orphans()
        event(f"exit {proc.returncode}")
        assert not left, f"left running after {signal.Signals(signum).name}: {left}\n{doc}"
        # a verdict, bad input, unknown; the signal handled (130, 143); or the process
        # ended by the signal itself (before its handlers were installed, or SIGKILL)
        assert proc.returncode in (0, 1, 2, 3, 130, 143, -signal.SIGINT, -signal.SIGTERM,
                                   -signal.SIGKILL), (proc.returncode, err)
        assert "Traceback" not in err, err


# -- valid models with sign, abs and exact constants --------------------------------------
#: The constructs that once ended in exit 4 (Coulomb friction sign(v), abs, exp(1), pi).
NONSMOOTH = ["sign(x1)", "sign(x2)", "abs(x1)", "abs(x2 - 1/3)", "exp(1)", "pi", "exp(1)/2",
             "exp(-1)", "pi/4 - abs(x2)", "sign(x1)*x2", "abs(x1)*exp(1)", "sqrt(2)", "pi**2",
             # constants arb cannot separate from 0 (exactly 0, or 1e-2606)
             "atan(2) + atan(3) - 3*pi/4", "tanh(3000) - 1"]
FACTORS = ["1", "2", "-1", "x1", "x2", "cos(x1)", "1/2"]


@st.composite
def nonsmooth_models(draw):
    """A two-state model with f = A x + b exactly, each matrix drawing from NONSMOOTH."""
    def entry():
        return (f"({draw(st.sampled_from(NONSMOOTH))})*({draw(st.sampled_from(FACTORS))})"
                if draw(st.booleans()) else draw(st.sampled_from(["0", "1", "-1"])))

    A = [[entry() for _ in range(2)] for _ in range(2)]
    B = [[entry()] for _ in range(2)]
    b = [draw(st.sampled_from(["0", "0", "c*sign(x2)", "abs(x1)*pi"])) for _ in range(2)]
    f = [f"({A[i][0]})*x1 + ({A[i][1]})*x2 + {b[i]}" for i in range(2)]
    quoted = lambda items: ", ".join(f'"{e}"' for e in items)  # noqa: E731
    return ('name = "nonsmooth"\nstates = ["x1", "x2"]\ninputs = ["u"]\n'
            "[parameters]\nc = 0.3\n[model]\n"
            f"f = [{quoted(f)}]\nB = [[{quoted(B[0])}], [{quoted(B[1])}]]\n"
            f"A = [[{quoted(A[0])}], [{quoted(A[1])}]]\nb = [{quoted(b)}]\n"
            "[domain]\nx1 = [-1, 1]\nx2 = [-1, 1]\n")


@given(doc=nonsmooth_models())
@settings(max_examples=max(EXAMPLES // 2, 10), deadline=None, derandomize=not RANDOM,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
def test_sign_abs_and_exact_constants_never_end_in_an_internal_error(doc, tmp_path_factory,
                                                                     capfd):
    path = tmp_path_factory.mktemp("nonsmooth") / "model.sdc.toml"
    path.write_text(doc, encoding="utf-8")
    capfd.readouterr()
    try:
        code = main(["check-sdc", str(path), "--time-limit", "8", "--samples", "3",
                     "--max-boxes", "200"])
    except SystemExit as exc:
        code = exc.code
    out, err = capfd.readouterr()
    event(f"exit {code}")
    # the model is well formed (f = A x + b by construction): a verdict, never exit 2 or 4
    assert code in (0, 1, 3), f"exit {code}\n{doc}\n--- stderr\n{err}\n--- stdout\n{out}"
    assert "Traceback" not in err + out and not err, f"{doc}\n{err}"
    assert "identity         proved" in out, f"{doc}\n{out}"
