"""``check-sdc --lmi``: sampled LMI evidence, never ``proved``, never in the verdict."""
from __future__ import annotations

import json

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._loader import load_sdc

STABLE = """
name = "two masses"
states = ["x1", "x2"]
inputs = ["u"]
[parameters]
k = 2.0
[model]
f = ["-x1 + x2", "-k*x2"]
B = [["0"], ["1"]]
A = [["-1", "1"], ["0", "-k"]]
[domain]
x1 = [-1.0, 1.0]
x2 = [-1.0, 1.0]
"""


def test_constant_stable_pair_is_sampled_evidence(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text(STABLE)
    report = check_sdc(load_sdc(path), samples=8, lmi=True)
    lmi = report["lmi"]
    assert lmi.status == "sampled"
    assert lmi.extra["common_lyapunov"] == "feasible" and lmi.extra["alpha"] > 0
    assert lmi.extra["min_stabilizability_margin"] > 0
    assert report.verdict == "pass"


def test_lmi_never_changes_the_verdict_or_exit_code(tmp_path):
    from pathlib import Path

    root = Path(__file__).resolve().parents[3]
    example = root / "analysis" / "sdc" / "examples" / "pendulum.sdc.toml"
    out = tmp_path / "p.json"
    plain = main(["check-sdc", str(example), "--samples", "8"])
    with_lmi = main(["check-sdc", str(example), "--samples", "8", "--lmi", "--json", str(out)])
    assert plain == with_lmi == 0
    doc = json.loads(out.read_text())
    lmi = [p for p in doc["properties"] if p["name"] == "lmi"]
    assert lmi and lmi[0]["status"] in ("sampled", "unknown", "refuted")
    assert doc["verdict"] == "pass"
