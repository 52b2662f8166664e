"""The claims ledger: completeness against the spec, statuses, JSON schema, the CLI."""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import jsonschema
import pytest

from vehicle_workbench.analysis.checks import CLAIMS, LEDGER
from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.ledger import (
    CheckContext,
    Evidence,
    Finding,
    LedgerError,
    Status,
    agrees,
    half_unit,
)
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
    checks = LEDGER.registered()
    assert set(checks) <= set(CLAIMS)
    assert {"C4.beta_bound", "C4.beta_coeffs", "C4.gamma_ss", "C4.lt_ratio"} <= set(checks)


def test_a_check_cannot_type_in_pending_or_error():
    for status in ("pending", "error", "proved", "ok"):
        with pytest.raises(ValueError):
            Finding(1.0, status, "m", "d", evidence="proved", reason="r")


def test_missing_check_is_pending_and_raising_check_is_error(monkeypatch):
    def boom(ctx):
        raise ZeroDivisionError("on purpose")
    monkeypatch.setattr(LEDGER, "registered", lambda: {"C3.J": boom})
    rows = LEDGER.run([CLAIMS["C3.J"], CLAIMS["C3.M21"]], CheckContext(default_interpretation()))
    assert [r.status for r in rows] == ["error", "pending"]
    assert "ZeroDivisionError" in rows[0].detail


def test_error_makes_exit_code_1(monkeypatch, capsys):
    monkeypatch.setattr(LEDGER, "registered", lambda: {"C3.J": lambda ctx: 1 / 0})
    assert main(["verify", "--only", "C3.J"]) == 1
    assert "error in C3.J" in capsys.readouterr().err


def test_select_globs():
    assert [c.id for c in LEDGER.select(["C4.beta_*"])] == ["C4.beta_coeffs", "C4.beta_bound",
                                                     "C4.beta_bound.assumptions"]
    with pytest.raises(LedgerError, match="valid ids"):
        LEDGER.select(["nothing*"])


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
    assert ids == [c.id for c in LEDGER.select(only)] and "C3.critical_speed" in ids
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
    from vehicle_workbench.analysis.ledger import format_value

    assert format_value(0.99999981) == "0.99999981"  # a certified fraction below 1
    assert format_value(1.0) == "1" and format_value(0.367821) == "0.367821"
    assert format_value({"x": 2.0, "y": None}) == "x=2, y=-"


# -- the engine knows no project ----------------------------------------------------------

def _demo_project(tmp_path, monkeypatch):
    """A project of its own: two claims, a checks package with one module, an option."""
    from vehicle_workbench.analysis.ledger import Claim, Ledger
    from vehicle_workbench.proofs.infra.interpretation import Option

    claims = {"P1.gain": Claim("P1.gain", 1, "eq. (1)", "the gain is 2", "2"),
              "P1.open": Claim("P1.open", 1, "eq. (2)", "nobody checks this")}
    table = {"plant": {"gain": Option(2.0, None, float, "a number", "the gain"),
                       "form": Option("a", ("a", "b"), None, "a or b", "the form")}}
    demo = Ledger("the demo plant", claims, "demo_checks", table,
                  introduction="The claims of a demo plant.",
                  chapters={1: "The plant, chapter 1"}, section_chapter={"plant": 1},
                  numeric_alternatives={"plant.gain": (3.0,)},
                  notebooks={"plant_nb": ("the plant by hand", ("P1.gain",))})
    package = tmp_path / "demo_checks"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "gain.py").write_text(
        "from vehicle_workbench.analysis.ledger import Finding\n"
        "from demo_ledger_holder import DEMO\n\n"
        "@DEMO.check('P1.gain')\n"
        "def gain(ctx):\n"
        "    value = ctx.interpretation['plant']['gain']\n"
        "    return Finding(value, 'reproduced' if value == 2 else 'differs', 'exact',\n"
        "                   f'the gain is {value}', evidence='computed',\n"
        "                   reason=f'the gain is {value}, the seed says 2')\n")
    holder = type(sys)("demo_ledger_holder")
    holder.DEMO = demo
    monkeypatch.setitem(sys.modules, "demo_ledger_holder", holder)
    for name in ("demo_checks", "demo_checks.gain"):  # a fresh import registers afresh
        monkeypatch.delitem(sys.modules, name, raising=False)
    monkeypatch.syspath_prepend(str(tmp_path))
    return demo


def test_a_project_of_its_own_runs_reports_and_varies_options(tmp_path, monkeypatch):
    from vehicle_workbench.analysis.ledger import option_matrix, to_json, write_markdown

    demo = _demo_project(tmp_path, monkeypatch)
    rows = demo.run(demo.select(None), demo.context())
    assert [(r.claim.id, r.status) for r in rows] == [("P1.gain", "reproduced"),
                                                      ("P1.open", "pending")]
    assert set(demo.registered()) == {"P1.gain"} and not set(demo.registered()) & set(CLAIMS)
    matrix = option_matrix(demo, rows, demo.default_interpretation())
    assert matrix.changes() == [("P1.gain", "plant.gain=3", "reproduced", "differs")]
    assert to_json(rows, demo.default_interpretation())["interpretation"] == {
        "plant": {"gain": 2.0, "form": "a"}}
    text = write_markdown(demo, tmp_path / "report", rows, demo.default_interpretation(),
                          matrix=matrix).read_text()
    assert "The claims of a demo plant." in text and "## The plant, chapter 1" in text
    assert "plant options for chapter 1" in text and "[plant_nb](" in text
    for word in ("thesis", "braking", "yaw", "SDRE", "ISMC", "chapter 3", "chapter 4"):
        assert not re.search(rf"\b{word}\b", text, flags=re.IGNORECASE), word


def test_the_thesis_ledger_and_a_project_keep_their_checks_apart(tmp_path, monkeypatch):
    demo = _demo_project(tmp_path, monkeypatch)
    with pytest.raises(LedgerError, match="the demo plant"):
        demo.check("C4.reldeg")
    with pytest.raises(LedgerError, match="the thesis"):
        LEDGER.check("P1.gain")
    assert "P1.gain" not in LEDGER.registered()


def test_a_finding_declares_its_evidence_and_the_report_shows_that_declaration():
    from vehicle_workbench.analysis.ledger import EVIDENCE

    with pytest.raises(ValueError, match="declares its evidence"):
        Finding(1.0, "gap", "sampled: 3 states", "d", reason="r")
    with pytest.raises(ValueError, match="declares its evidence"):
        Finding(1.0, "gap", "m", "d", evidence="rigorous", reason="r")
    with pytest.raises(ValueError, match="states its reason"):
        Finding(1.0, "gap", "m", "d", evidence="proved", reason="  ")
    found = Finding(1.0, "gap", "m", "d", evidence="sampled", reason="r")
    assert isinstance(found.status, Status) and isinstance(found.evidence, Evidence)
    assert EVIDENCE == ("proved", "computed", "sampled", "simulated")


def test_each_check_declares_the_evidence_its_method_names(tmp_path):
    """The report's class is the declaration; the method text must not say otherwise
    (the words are read here only, as a cross-check of the declarations)."""
    from vehicle_workbench.analysis.ledger._markdown import method_class

    quick = ["C3.identity", "C3.M*", "C3.detM12", "C3.critical_speed", "C4.reldeg",
             "C4.pinv", "C4.sliding", "C4.fdd", "C4.gamma_ss", "C4.lt_ratio",
             "C4.beta_coeffs", "C4.tyre_consistency", "C4.scenario.adhesion"]
    rows = LEDGER.run(LEDGER.select(quick), LEDGER.context())
    assert {r.evidence for r in rows} == {"proved", "computed", "sampled"}
    for r in rows:
        assert r.evidence == method_class(r.method), (r.claim.id, r.evidence, r.method)
