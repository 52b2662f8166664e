"""``workbench check-sdc``: exit codes, messages, JSON (contract shape), Markdown, progress."""
from __future__ import annotations

import importlib.metadata
import io
import json
import subprocess
import sys
from decimal import Decimal
from pathlib import Path

import pytest

from vehicle_workbench.analysis.cli import main

EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"
SCHEMA = {
    "type": "object", "additionalProperties": False,
    "required": ["name", "verdict", "exit_code", "seconds", "time_limit", "domain",
                 "parameters", "version", "properties"],
    "properties": {
        "name": {"type": "string"},
        "verdict": {"enum": ["pass", "fail", "unknown"]},
        "exit_code": {"enum": [0, 1, 3]},
        "seconds": {"type": "number", "minimum": 0},
        "time_limit": {"oneOf": [{"type": "null"}, {"type": "number", "minimum": 0}]},
        "domain": {"type": "object", "additionalProperties": {
            "type": "array", "minItems": 2, "maxItems": 2,
            "items": {"type": ["number", "string"]}}},
        "parameters": {"type": "object", "additionalProperties": {
            "type": ["number", "string"]}},
        "version": {"type": "object", "additionalProperties": False, "required": ["package"],
                    "properties": {"package": {"type": "string"},
                                   "commit": {"type": "string",
                                              "pattern": "^[0-9a-f]{40}([0-9a-f]{24})?$"}}},
        "properties": {"type": "array", "minItems": 6, "maxItems": 6, "items": {
            "type": "object", "additionalProperties": False,
            "required": ["name", "status", "detail", "method", "counterexample",
                         "counterexample_exact", "certified_fraction", "seconds"],
            "properties": {
                "name": {"enum": ["identity", "equilibrium", "controllability",
                                  "stabilizability", "detectability", "riccati"]},
                "status": {"enum": ["proved", "refuted", "unknown", "sampled"]},
                "detail": {"type": "string"},
                "method": {"type": "string", "minLength": 1},
                "counterexample": {"oneOf": [{"type": "null"}, {
                    "type": "object", "additionalProperties": {"type": "number"}}]},
                "counterexample_exact": {"oneOf": [{"type": "null"}, {
                    "type": "object", "additionalProperties": {"type": "string"}}]},
                "certified_fraction": {"type": "number", "minimum": 0, "maximum": 1},
                "certificate": {"oneOf": [{"type": "null"}, {
                    "type": "object", "additionalProperties": False,
                    "required": ["path", "theorem", "data", "rechecked"],
                    "properties": {"path": {"type": "string", "minLength": 1},
                                   "theorem": {"type": "string", "minLength": 1},
                                   "data": {"type": "object"},
                                   "rechecked": {"type": "string", "minLength": 1}}}]},
                "defect": {"type": "string"},
                "counterexample_canonical": {"type": "object",
                                             "additionalProperties": {"type": "string"}},
                "seconds": {"type": "number", "minimum": 0}}}}}}

UNKNOWN_FILE = """
name = "abs"
states = ["x"]
inputs = ["u"]
[model]
f = ["abs(x)*x"]
A = [["x"]]
B = [["1"]]
[domain]
x = [0, 2]
"""

POINT_SINGULAR = """
name = "point"
states = ["x1", "x2"]
inputs = ["u", "v"]
[model]
f = ["0", "0"]
A = [["0", "0"], ["1", "0"]]
B = [["x1 - 0.125", "x2 - 0.375"], ["0", "0"]]
[domain]
x1 = [-3, 3]
x2 = [-2, 2]
"""


def _run(argv, capsys):
    try:
        code = main(["check-sdc", *map(str, argv)])
    except SystemExit as exc:  # argparse reports usage errors by exiting
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_pendulum_passes_with_json_and_markdown(tmp_path, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    code, out, err = _run([EXAMPLES / "pendulum.sdc.toml", "--json", tmp_path / "r.json",
                           "--markdown", tmp_path / "r.md", "--samples", "8"], capsys)
    assert code == 0 and not err
    assert "verdict: pass" in out and out.count("\n  ") >= 6
    doc = json.loads((tmp_path / "r.json").read_text())
    jsonschema.validate(doc, SCHEMA)
    assert doc["verdict"] == "pass" and doc["name"] == "pendulum"
    assert [p["status"] for p in doc["properties"]] == ["proved"] * 5 + ["sampled"]
    assert doc["exit_code"] == 0 and doc["time_limit"] == 600 and doc["seconds"] > 0
    assert doc["domain"] == {"x1": [-3, 3], "x2": [-5, 5]}
    assert doc["parameters"] == {"g": 9.81, "l": 1, "m": 1}
    assert doc["version"]["package"] == importlib.metadata.version("vehicle-sdre-workbench")
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=EXAMPLES, capture_output=True,
                          text=True, check=False)
    if head.returncode == 0:
        assert doc["version"]["commit"] == head.stdout.strip()
    ctrl = next(p for p in doc["properties"] if p["name"] == "controllability")
    assert ctrl["method"] and ctrl["method"] != doc["properties"][0]["method"]
    md = (tmp_path / "r.md").read_text()
    assert md.startswith("# check-sdc: pendulum") and "| riccati | **sampled**" in md


def test_a_refutation_exits_1_with_its_counterexample_in_json(tmp_path, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    path = tmp_path / "point.toml"
    path.write_text(POINT_SINGULAR)
    code, out, _ = _run([path, "--json", tmp_path / "r.json", "--samples", "8",
                         "--max-boxes", "3000"], capsys)
    assert code == 1 and "verdict: fail" in out and "counterexample" in out
    doc = json.loads((tmp_path / "r.json").read_text())
    jsonschema.validate(doc, SCHEMA)
    stab = next(p for p in doc["properties"] if p["name"] == "stabilizability")
    assert stab["status"] == "refuted"
    assert stab["counterexample"] == pytest.approx({"x1": 0.125, "x2": 0.375}, abs=1e-9)
    exact = stab["counterexample_exact"]
    assert set(exact) == {"x1", "x2"} and all(isinstance(v, str) for v in exact.values())
    assert Decimal(exact["x1"]) == Decimal("0.125") and Decimal(exact["x2"]) == Decimal("0.375")
    assert doc["exit_code"] == 1


def test_json_gives_exact_constants_as_text_and_the_time_limit(tmp_path, capsys):
    path = tmp_path / "exact.toml"
    path.write_text(POINT_SINGULAR.replace("x1 = [-3, 3]", "x1 = [-3, 2.5]"))
    code, _, _ = _run([path, "--json", tmp_path / "r.json", "--samples", "8",
                       "--max-boxes", "3000", "--time-limit", "120"], capsys)
    doc = json.loads((tmp_path / "r.json").read_text())
    assert code == doc["exit_code"] == 1 and doc["time_limit"] == 120
    assert doc["domain"] == {"x1": [-3, 2.5], "x2": [-2, 2]} and doc["parameters"] == {}
    ok = [p for p in doc["properties"] if p["counterexample"] is None]
    assert ok and all(p["counterexample_exact"] is None for p in ok)


def test_unknown_exits_3(tmp_path, capsys):
    path = tmp_path / "abs.toml"
    path.write_text(UNKNOWN_FILE)
    code, out, _ = _run([path, "--samples", "8"], capsys)
    assert code == 3 and "verdict: unknown" in out and "identity" in out


@pytest.mark.parametrize("text, field", [
    ("states = [", "file"),
    (POINT_SINGULAR.replace('"x1 - 0.125"', '"__import__(\'os\')"'), "model.B[0][0]"),
    (POINT_SINGULAR.replace("x2 = [-2, 2]", ""), "domain.x2"),
    (POINT_SINGULAR.replace("x2 = [-2, 2]", "x2 = [nan, 2]"), "domain.x2"),
    (POINT_SINGULAR.replace('["0", "0"]]\n[domain]', '["0"]]\n[domain]'), "model.B[1]"),
    (POINT_SINGULAR.replace('f = ["0", "0"]', 'f = ["y", "0"]'), "model.f[0]"),
])
def test_bad_files_exit_2_with_one_line(tmp_path, capsys, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    code, out, err = _run([path], capsys)
    assert code == 2 and not out
    assert err.count("\n") == 1 and field in err and "Traceback" not in err
    assert err.startswith("workbench check-sdc: error: ")


def test_usage_errors_exit_2(tmp_path, capsys):
    for argv in ([tmp_path / "missing.toml"], [EXAMPLES / "pendulum.sdc.toml", "--time-limit", "0"],
                 [EXAMPLES / "pendulum.sdc.toml", "--samples", "x"]):
        code, _, err = _run(argv, capsys)
        assert code == 2 and "error" in err


def test_help_documents_format_and_exit_codes():
    out = subprocess.run([sys.executable, "-m", "vehicle_workbench.analysis.cli", "check-sdc",
                          "--help"],
                         capture_output=True, text=True, check=True).stdout
    for needle in ("exit codes: 0 pass, 1 fail, 2 bad input", "3 unknown", "[domain]",
                   "sin cos tan exp log sqrt atan sinc abs sign tanh", "--time-limit",
                   "--json", "--markdown"):
        assert needle in out


def test_time_limit_is_honoured_as_unknown_not_proved(tmp_path, capsys):
    path = tmp_path / "point.toml"
    path.write_text(POINT_SINGULAR.replace("x1 - 0.125", "x1 - 1/7"))
    code, out, _ = _run([path, "--time-limit", "0.2", "--samples", "4",
                         "--max-boxes", "10000000"], capsys)
    assert code in (1, 3) and "time limit 0.2 s" in out
    assert "controllability  proved" not in out


def test_progress_bar_only_on_a_terminal(tmp_path, capsys, monkeypatch):
    path = tmp_path / "point.toml"
    path.write_text(POINT_SINGULAR)

    class Terminal(io.StringIO):
        def isatty(self):
            return True
    fake = Terminal()
    monkeypatch.setattr(sys, "stderr", fake)
    code = main(["check-sdc", str(path), "--samples", "4", "--max-boxes", "3000"])
    assert code == 1 and "controllability" in fake.getvalue() and "box" in fake.getvalue()
    monkeypatch.undo()
    code, _, err = _run([path, "--samples", "4", "--max-boxes", "3000"], capsys)
    assert code == 1 and err == ""
