"""The chapter-3 simulation claims in the ledger: what the workbench finds under the
default interpretation, and that the statuses are computed (they move with the data)."""
from __future__ import annotations

import json
import re
import sys
from dataclasses import replace
from decimal import Decimal
from pathlib import Path

import pytest

from vehicle_workbench.analysis.braking import sim_claims as bsc
from vehicle_workbench.analysis.checks import CLAIMS, LEDGER
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig

IDS = ["C3.reaching", "C3.sim.*", "C3.J", "C3.J.order", "C3.coupled"]

# every test of this module on one worker (make test: --dist loadgroup): the simulated
# claims under the perturbation family are computed once
pytestmark = pytest.mark.xdist_group("simulated_claims")


LEDGER_TESTS = Path(__file__).resolve().parents[1] / "ledger"
if str(LEDGER_TESTS) not in sys.path:
    sys.path.insert(0, str(LEDGER_TESTS))

from golden_ledger import GOLDEN, perturbed_claims, printed  # noqa: E402


@pytest.fixture(scope="module")
def all_rows():
    """Every simulated claim (chapters 3 and 4, each under the perturbation family) and
    C3.reaching: one run of them for this module (its tests share one xdist group)."""
    claims = [*perturbed_claims(), CLAIMS["C3.reaching"]]
    return {r.claim.id: r for r in LEDGER.run(claims, CheckContext(default_interpretation()))}


@pytest.fixture(scope="module")
def rows(all_rows):
    # the seed's own statements; the added C3.sim.actuators/saturated are tested apart
    return {c.id: all_rows[c.id] for c in LEDGER.select(IDS) if not c.added}


def test_every_simulated_claim_is_in_the_golden_file():
    assert {c.id for c in perturbed_claims()} == set(json.loads(GOLDEN.read_text()))


def test_statuses_and_printed_values_are_the_golden_ones(all_rows):
    # the same on every machine: each value carries only the digits the perturbation
    # family agrees on (a difference elsewhere is a reproducibility bug)
    golden = json.loads(GOLDEN.read_text())
    got = printed([all_rows[k] for k in golden])
    wrong = [f"{k}: golden {golden[k]} != {v}" for k, v in got.items() if golden[k] != v]
    assert not wrong, "\n".join(wrong)


def test_blas_threads_change_no_simulated_value():
    # why one BLAS thread is no member of the family: the loops' small products run on
    # one thread whatever the limit, so one and two threads give the same bits
    from threadpoolctl import threadpool_limits

    from vehicle_workbench.analysis.braking.sim_runs import _run, perturbed

    config = bsc.BrakingConfig()                 # to the stop: chaotic after 2.5 s
    values = []
    for threads in (1, 2):
        with threadpool_limits(limits=threads, user_api="blas"):
            run = _run.__wrapped__("SDRE+ISMC", perturbed(config, "nominal"), "nominal")
        values.append((run.J_cmd, run.x[-1].tolist()))
    assert values[0] == values[1]


def test_every_claim_has_a_computed_status_and_json_value(rows):
    assert set(rows) == {c.id for c in LEDGER.select(IDS) if not c.added}
    for claim_id, row in rows.items():
        assert row.status not in ("error", "pending"), (claim_id, row.detail)
        json.dumps(row.as_json(), allow_nan=True)
        assert row.method and row.detail


def test_what_the_workbench_finds_by_default(rows):
    status = {k: r.status for k, r in rows.items()}
    assert status["C3.reaching"] == "reproduced"
    for claim_id in ("C3.sim.vx_to_zero", "C3.sim.sdre1_lateral", "C3.sim.sdre1_lambda_rl",
                     "C3.sim.deltaS"):
        assert status[claim_id] == "reproduced", rows[claim_id].detail
    # the 1 kHz held boundary layer is lost at low speed
    layer = rows["C3.sim.in_layer"]
    assert layer.status == "differs" and 2.0 < layer.value["first_exit_s"] < 2.7
    assert "radius" in layer.detail
    # and the loss is the hold's: the exit speed falls with the hold, about as h^(1/2)
    study = layer.value["hold_study"]
    assert study["holds_s"] == sorted(study["holds_s"], reverse=True)
    speeds = study["exit_speed"]
    assert all(a > b for a, b in zip(speeds, speeds[1:])), speeds
    assert 0.3 < study["exponent"] < 0.7
    assert status["C3.J"] == "differs"
    assert rows["C3.J"].value["SDRE0"] == pytest.approx(9.2265e5, rel=2e-3)
    assert status["C3.J.order"] == "contradicted"
    assert rows["C3.J.order"].value["printed_order_holds_for_printed_numbers"] is False
    assert "FAILS" in rows["C3.coupled"].detail          # (P3) fails for the coupled Ds


def test_J_order_is_computed_from_the_printed_numbers(monkeypatch):
    claim = CLAIMS["C3.J"]
    fixed = replace(claim, printed={"SDRE1": "9.0e5", "SDRE0": "9.1e5", "SDRE+ISMC": "9.2e5"})
    monkeypatch.setattr(bsc, "CLAIMS", {**CLAIMS, "C3.J": fixed})
    finding = bsc.claim_J_order(BrakingConfig())
    assert finding.status == "reproduced"
    assert finding.value["printed_order_holds_for_printed_numbers"] is True


def test_J_reproduces_when_the_printed_values_are_the_simulated_ones(monkeypatch):
    found = bsc.claim_J(BrakingConfig()).value
    fixed = replace(CLAIMS["C3.J"], printed={k: f"{v:.6e}" for k, v in found.items()})
    monkeypatch.setattr(bsc, "CLAIMS", {**CLAIMS, "C3.J": fixed})
    assert bsc.claim_J(BrakingConfig()).status == "reproduced"


def test_criteria_decide_the_status(monkeypatch):
    """With a stricter 'much larger' the same runs fail the lateral claim: the status is
    the criterion applied to the numbers, not a constant."""
    ratio = min(_lateral_ratios().values())
    strict = dict(bsc.CRITERIA, much_larger=ratio * 1.01)
    monkeypatch.setattr(bsc, "CRITERIA", strict)
    assert bsc.claim_sdre1_lateral(BrakingConfig()).status == "differs"
    strict["much_larger"] = ratio * 0.99
    assert bsc.claim_sdre1_lateral(BrakingConfig()).status == "reproduced"


def _lateral_ratios() -> dict[str, float]:
    v = bsc.claim_sdre1_lateral(BrakingConfig()).value
    return {f"{q}/{o}": v[f"max_{q}_SDRE1"] / v[f"max_{q}_{o}"]
            for q in ("vy", "gamma", "delta") for o in ("SDRE0", "ISMC")}


def test_a_failed_run_makes_its_claims_differ():
    config = BrakingConfig(e1_0=(30, 60.0, 0, 0, -0.1, -0.1, -0.1))
    finding = bsc.claim_vx_to_zero(config)
    assert finding.status == "differs" and "FAILED RUNS" in finding.detail
    assert "blown_up" in finding.detail


def test_saturated_actuators_reach_every_run_of_the_claims():
    """braking.actuators=saturated: the configuration, every run and the claims' method."""
    from vehicle_workbench.analysis.braking.sim_runs import config_for, three_runs
    from vehicle_workbench.sim.braking.closed_loop import actuator_limits

    interp = default_interpretation().with_setting("braking.actuators=saturated")
    config = config_for(interp)
    lo, hi = actuator_limits()
    for run in three_runs(config).values():
        assert run.config.actuators == "saturated"
        assert (run.u >= lo).all() and (run.u <= hi).all()
    assert "saturated actuators" in bsc.claim_sdre1_lateral(config).method
    assert "saturated" not in bsc.claim_sdre1_lateral(BrakingConfig()).method


def test_each_simulated_check_declares_the_evidence_its_method_names(all_rows):
    from vehicle_workbench.analysis.ledger._markdown import method_class

    for cid, r in all_rows.items():
        assert r.evidence == method_class(r.method), (cid, r.evidence, r.method)
    assert {r.evidence for r in all_rows.values()} == {"simulated", "sampled"}


def test_the_notebooks_closing_notes_agree_with_the_ledger(all_rows):
    from vehicle_workbench.analysis.braking.notes import braking_notes, render

    notes = braking_notes(default_interpretation())
    text = render(notes)
    rows = all_rows  # the ledger's rows, under the perturbation family
    assert notes.lateral_status == rows["C3.sim.sdre1_lateral"].status
    assert notes.order_status == rows["C3.J.order"].status
    assert f"is {rows['C3.J.order'].status} by the runs" in text \
        or rows["C3.J.order"].status == "reproduced"
    # the actuation caveat is there exactly when the ledger finds the limits left
    caveat = "only with ideal actuators" in text
    assert caveat == (rows["C3.sim.actuators"].status != "reproduced")
    left = [case for case, limits in notes.violations.items() if limits]
    assert all(case in rows["C3.sim.actuators"].reason for case in left)
    assert ("leaves its boundary layer" in text) == (rows["C3.sim.in_layer"].status != "reproduced")


# --- the README's findings -------------------------------------------------------------

#: a number in prose: digits, thousands separated by a space ("54 061"), decimals
_NUMBER = r"(?<![\w.])\d+(?: \d{3})*(?:\.\d+)?(?![\w])"
#: references, not results: equation numbers "(4.26)", "Assumption 3.4", "Fig. 3.3", ...
_REFERENCE = r"\(\d\.\d+\)|Assumption \d\.\d|[Cc]hapter[- ]\d|Fig\. \d\.\d"


def _numbers(text: str) -> list[Decimal]:
    return [Decimal(n.replace(" ", "")) for n in re.findall(_NUMBER, text)]


def _agrees(readme: Decimal, ledger: Decimal) -> bool:
    """The README's number is the ledger's to its printed digits (one unit in the last
    place, for an outward-rounded enclosure), and prints no digit the ledger does not."""
    exponent = readme.as_tuple().exponent
    assert isinstance(exponent, int)
    return abs(ledger - readme) <= Decimal(1).scaleb(exponent) and \
        int(ledger.as_tuple().exponent) <= exponent


def test_the_readme_findings_print_only_the_ledgers_numbers(all_rows):
    """Every number in the README's "findings a designer should know" is one the ledger
    computes (a row's value, detail or reason), one the seed prints (the claims table), or
    an option's default, at no more digits than the ledger prints: a result that moves, or
    a digit the perturbation family does not carry, fails here until the README follows."""
    from vehicle_workbench.proofs.options import OPTIONS

    readme = (Path(__file__).resolve().parents[3] / "README.md").read_text()
    findings = readme.split("The findings a designer should know:")[1].split("\n## ")[0]
    # the falsification campaigns (minutes each) are left out: the findings state none of
    # their numbers, so no number of theirs can be needed here (tests/analysis/checks/
    # test_c4_falsify.py runs them)
    campaigns = {c for c in LEDGER.registered() if ".falsify." in c}
    rest = [c for c in LEDGER.select(["C3.*", "C4.*"])
            if c.id in LEDGER.registered() and c.id not in all_rows and c.id not in campaigns]
    rows = [*all_rows.values(), *LEDGER.run(rest, CheckContext(default_interpretation()))]
    assert {r.claim.id for r in rows} == set(LEDGER.registered()) - campaigns
    texts = [f"{json.dumps(r.value, ensure_ascii=False)} {r.detail} {r.reason}" for r in rows]
    texts += [f"{c.printed} {c.statement}" for c in CLAIMS.values()]
    texts += [str(o.default) for section in OPTIONS.values() for o in section.values()]
    known = [n for t in texts for n in _numbers(re.sub(r"\d[eE][-+]?\d+", " ", t))]
    stated = _numbers(re.sub(_REFERENCE, " ", " ".join(findings.split())))
    assert len(stated) >= 30
    assert [n for n in stated if not any(_agrees(n, k) for k in known)] == []
