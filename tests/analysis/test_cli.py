"""``workbench verify``: outputs checked before any claim runs, Ctrl-C, atomic writes."""
from __future__ import annotations

import json

import pytest

from vehicle_workbench.analysis import cli
from vehicle_workbench.analysis.checks import LEDGER


@pytest.fixture
def no_claims_may_run(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a claim ran before the outputs were checked")
    monkeypatch.setattr(LEDGER, "run", refuse)


@pytest.mark.parametrize("flag, target, needle", [
    ("--json", "{regular}/x.json", "is not a folder"),
    ("--json", "{folder}", "is not a regular file"),
    ("--report", "{regular}", "is not a folder"),
    ("--report", "{regular}/deeper/still", "is not a folder"),
])
def test_unwritable_outputs_are_usage_errors_before_any_claim(
        flag, target, needle, tmp_path, capsys, no_claims_may_run):
    regular = tmp_path / "file.txt"
    regular.write_text("x")
    path = target.format(regular=regular, folder=tmp_path)
    assert cli.main(["verify", "--only", "C4.gamma_ss", flag, path]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_ctrl_c_is_one_line_and_exit_130(monkeypatch, tmp_path, capsys):
    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(LEDGER, "run", interrupt)
    out = tmp_path / "claims.json"
    assert cli.main(["verify", "--only", "C4.gamma_ss", "--json", str(out)]) == 130
    err = capsys.readouterr().err
    assert err.strip() == "workbench: interrupted"
    assert not out.exists()


def test_json_is_written_whole_through_a_rename(tmp_path, capsys):
    out = tmp_path / "claims.json"
    out.write_text("stale")
    assert cli.main(["verify", "--only", "C4.gamma_ss", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert [c["id"] for c in doc["claims"]] == ["C4.gamma_ss"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["claims.json"]  # no temporary left
