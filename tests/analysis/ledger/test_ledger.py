"""The claims ledger: completeness against the spec, statuses, JSON schema, the CLI."""
from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import pytest

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.ledger import _registry as ledger
from vehicle_workbench.analysis.ledger._claims import CLAIMS
from vehicle_workbench.analysis.ledger._registry import CheckContext, Finding, run_claims, select
from vehicle_workbench.analysis.ledger._tolerance import agrees, half_unit
from vehicle_workbench.proofs.options import OptionError, default_interpretation

ROOT = Path(__file__).resolve().parents[3]
SPEC = ROOT.parent / "shared" / "spec" / "claims.md"
SCHEMA = json.loads((ROOT / "analysis" / "ledger" / "claims.schema.json").read_text())


def _spec_ids() -> list[str]:
    if not SPEC.exists():
        pytest.skip(f"spec not found at {SPEC}")
    return re.findall(r"^\| (C[34]\.[^ |]+) \|", SPEC.read_text(), flags=re.M)


def test_every_spec_id_is_in_the_ledger():
    ids = _spec_ids()
    assert len(ids) >= 30
    assert set(ids) <= set(CLAIMS), sorted(set(ids) - set(CLAIMS))


def test_added_claims_form_a_section_of_their_own():
    order = [CLAIMS[c].added for c in CLAIMS]
    assert order == sorted(order), "claims added by the workbench come after both chapters"
    assert sum(order) >= 7


def test_spec_order_is_kept():
    ids = _spec_ids()
    assert [c for c in CLAIMS if c in ids] == ids


def test_registered_checks_name_real_claims():
    checks = ledger.registered()
    assert set(checks) <= set(CLAIMS)
    assert {"C4.beta_bound", "C4.beta_coeffs", "C4.gamma_ss", "C4.lt_ratio"} <= set(checks)


def test_a_check_cannot_type_in_pending_or_error():
    for status in ("pending", "error", "proved", "ok"):
        with pytest.raises(ValueError):
            Finding(1.0, status, "m", "d")


def test_missing_check_is_pending_and_raising_check_is_error(monkeypatch):
    def boom(ctx):
        raise ZeroDivisionError("on purpose")
    monkeypatch.setattr(ledger, "registered", lambda: {"C3.J": boom})
    rows = run_claims([CLAIMS["C3.J"], CLAIMS["C3.M21"]], CheckContext(default_interpretation()))
    assert [r.status for r in rows] == ["error", "pending"]
    assert "ZeroDivisionError" in rows[0].detail


def test_error_makes_exit_code_1(monkeypatch, capsys):
    monkeypatch.setattr(ledger, "registered", lambda: {"C3.J": lambda ctx: 1 / 0})
    assert main(["verify", "--only", "C3.J"]) == 1
    assert "error in C3.J" in capsys.readouterr().err


def test_select_globs():
    assert [c.id for c in select(["C4.beta_*"])] == ["C4.beta_coeffs", "C4.beta_bound",
                                                     "C4.beta_bound.assumptions"]
    with pytest.raises(ledger.LedgerError, match="valid ids"):
        select(["nothing*"])


@pytest.mark.parametrize("argv, needle", [
    (["verify", "--set", "yaw.rhoo=2"], "valid keys"),
    (["verify", "--set", "yaw.rho=abc"], ">= 0"),
    (["verify", "--set", "braking.sdc_force=tangent"], "chord, secant"),
    (["verify", "--set", "rho"], "section.option=value"),
    (["verify", "--only", "C9.*"], "valid ids"),
    (["verify", "--frobnicate"], "unrecognized arguments"),
    (["explode"], "invalid choice"),
])
def test_bad_usage_is_one_line_and_exit_2(argv, needle, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse exits through .exit()
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err


def test_set_changes_the_interpretation():
    interp = default_interpretation().with_setting("yaw.beta_coeffs=physical")
    assert interp["yaw"]["beta_coeffs"] == "physical"
    assert interp != default_interpretation() and hash(interp) != hash(default_interpretation())
    with pytest.raises(OptionError):
        interp.with_setting("yaw.mz_form=sideways")


def test_json_matches_schema_and_report(tmp_path, capsys):
    out = tmp_path / "x.json"
    # seed claims of both chapters and an added one, none simulated (those are the
    # golden ledger's, tests/analysis/braking/test_sim_claims.py)
    only = ["C4.gamma_ss", "C3.M*", "C3.critical_speed"]
    code = main(["verify", *[a for o in only for a in ("--only", o)], "--json", str(out),
                 "--report", str(tmp_path / "rep")])
    assert code == 0
    doc = json.loads(out.read_text())
    jsonschema.validate(doc, SCHEMA)
    ids = [c["id"] for c in doc["claims"]]
    assert ids == [c.id for c in select(only)] and "C3.critical_speed" in ids
    seed_ids = [i for i in ids if not CLAIMS[i].added]
    assert seed_ids[-1] == "C4.gamma_ss" and all(
        i.startswith("C3.") for i in ids if i != "C4.gamma_ss")
    assert ids.index("C4.gamma_ss") < min(ids.index(i) for i in ids if CLAIMS[i].added)
    gamma = doc["claims"][ids.index("C4.gamma_ss")]
    assert gamma["status"] == "reproduced" and gamma["value"] == 12.0
    assert doc["interpretation"]["yaw"]["rho"] == 7.0
    text = capsys.readouterr().out
    # a claim without a check shows as pending (none left in C3 once its simulator exists)
    has_pending = any(c["status"] == "pending" for c in doc["claims"])
    assert ("pending" in text) == has_pending and "C4.gamma_ss" in text
    assert (tmp_path / "rep" / "report.md").read_text().count("## C") == len(ids)


def test_schema_rejects_a_bad_status():
    doc = {"schema": 1, "interpretation": {"braking": {}, "yaw": {}},
           "claims": [{"id": "C4.x", "chapter": 4, "source": "", "statement": "",
                       "thesis": None, "value": 1, "status": "fine", "method": "",
                       "detail": "", "seconds": 0}]}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(doc, SCHEMA)


@pytest.mark.parametrize("printed, unit", [("0.3678", 5e-5), ("16.3", 0.05), ("9.2539e5", 5.0),
                                           ("2.60", 0.005), ("8741", 0.5)])
def test_half_unit(printed, unit):
    assert half_unit(printed) == pytest.approx(unit)


def test_agrees_is_a_closed_band():
    assert agrees(0.36785, "0.3678") and not agrees(0.367851, "0.3678")


def test_values_never_round_to_a_misleading_integer():
    from vehicle_workbench.analysis.ledger._report import format_value

    assert format_value(0.99999981) == "0.99999981"  # a certified fraction below 1
    assert format_value(1.0) == "1" and format_value(0.367821) == "0.367821"
    assert format_value({"x": 2.0, "y": None}) == "x=2, y=-"
