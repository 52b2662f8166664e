"""``report.md``: summary, legend, provenance, anchors, captions, deviations, added claims,
the option matrix -- on hand-made rows, no check runs."""
from __future__ import annotations

import re
from dataclasses import replace

import pytest

from vehicle_workbench.analysis.checks import LEDGER
from vehicle_workbench.analysis.ledger import (
    LEDGER_STATUSES,
    Claim,
    Finding,
    Ledger,
    OptionMatrix,
    Result,
    alternatives,
    option_matrix,
    write_markdown,
)
from vehicle_workbench.analysis.ledger._markdown import (
    METHOD_CLASSES,
    STATUS_MEANING,
    method_class,
    relative_deviation,
    why_status,
)
from vehicle_workbench.proofs.options import default_interpretation

RELDEG = Claim("C4.reldeg", 4, "§4.2.1, eq. (4.10)", "y = gamma has relative degree 2", "0",
               printed_by_seed=False)
SPEED = Claim("C4.sim.speed", 4, "§4.3.1, Fig. 4.2(a)",
              "V falls from 30 to 24.48 (RSMC) and to 16.3 (SMC)",
              {"RSMC": "24.48", "SMC": "16.3"})
BETA = Claim("C4.beta_bound", 4, "§4.3.1, eq. (4.26)", "max_t |beta| = 0.3678", "0.3678")
SLIDING = Claim("C4.sliding", 4, "§4.2.1, eq. (4.25)",
                "sigma sigma_dot <= -eta |sigma| under Assumption 4.1")
DET = Claim("C3.detM12", 3, "§3.3.2, Assumption 3.4", "det(M12) = -2 E1 E2 E3 ...",
            "-2*E1*E2*E3*R_w**3*l_3*sin(delta)/(J_w**3*J_v*m**2*V_x**3)")
ORDER = Claim("C3.J.order", 3, "§3.3.3", "J_SDRE1 < J_SDRE0 < J_SDRE+ISMC, as printed",
              "J_SDRE1 < J_SDRE0 < J_SDRE+ISMC")
ADDED = Claim("C4.scenario.adhesion", 4, "§4.3.1",
              "the demanded lane change is within the tyre-road adhesion limit", added=True)
TODO = Claim("C4.beta_bound.assumptions", 4, "§4.3.1", "the assumptions hold", added=True)

FORMULA = "-2*E1*E2*E3*R_w**3*l_3*sin(delta)/(J_v*J_w**3*V_x**3*m**2)"
SIM = "closed-loop simulation (LSODA, rtol = atol = 1e-8; recorded on a 5 ms grid)"


def _rows() -> list[Result]:
    return [
        Result(DET, FORMULA, "reproduced", "symbolic (sympy): Berkowitz determinant",
               "det(M12) = the printed one (identical).", 0.01, evidence="proved",
               reason="det(M12) = the printed one (identical)."),
        Result(ORDER, {"printed_order_holds_for_printed_numbers": False,
                       "simulated_order_holds_commanded": False}, "contradicted",
               "exact comparison of the printed numbers; simulation for the simulated order",
               "printed: J_SDRE1 < J_SDRE0. The printed numbers are ordered J_SDRE1 > J_SDRE0, "
               "the reverse of the printed chain.", 0.0, evidence="simulated",
               reason="The printed numbers are ordered J_SDRE1 > J_SDRE0, the reverse of the "
                      "printed chain."),
        Result(RELDEG, "0", "gap", "structural derivation (sympy); arb enclosure (rigorous)",
               "d(gamma_dot)/dT_i = (0, 0, 0, 0) (gamma_dot has no u). G at x(0) is nonzero. "
               "Zero set of G: each g_i vanishes at peak slip, so the relative degree is not "
               "defined there.", 2.9,
               [("figures/c4_gain_zero_set.png", "g_1 to g_4 against the slip: all four vanish "
                 "at the peak slip ±0.12.")], evidence="proved",
               reason="Zero set of G: each g_i vanishes at peak slip, so the relative degree "
                      "is not defined there."),
        Result(SLIDING, {"worst_margin": 0.0106}, "gap",
               "symbolic substitution (sympy) outside the layer; sampled: 3000 states",
               "Outside the layer the margin is >= 0 (proved). Sampled: worst margin 0.0106 "
               "(no violation beyond rounding). Inside the layer (4.25) fails: margin -0.2.",
               0.7, evidence="sampled", reason="Inside the layer (4.25) fails: margin -0.2."),
        Result(BETA, {"max_abs_beta": 0.36782}, "reproduced",
               "closed form (sympy, proved by substitution) + arb branch and bound "
               "(rigorous); cross-checked by a Radau integration",
               "max |beta| in [0.367820, 0.367821] (certified).", 1.2,
               [("figures/c4_beta_bound.png", "The certified bound of (4.26); read its peak.")],
               evidence="proved", reason="max |beta| in [0.367820, 0.367821] (certified)."),
        Result(SPEED, {"RSMC": 24.5354, "SMC": 16.3522}, "differs", SIM,
               "V(10 s): RSMC 24.5354 (printed 24.48: +0.23%), SMC 16.3522 (+0.32%).", 12.4,
               [("figures/c4_sim_fig4_2.png", "RSMC ends at V(10 s) = 24.54 m/s, SMC at 16.35.")],
               evidence="simulated",
               reason="V(10 s) of RSMC is 24.5354, +0.23% from the printed 24.48."),
        Result(ADDED, {"demand": 18.0, "limit": 9.70}, "gap",
               "closed form (sympy) + arb branch and bound (rigorous)",
               "The demand is 18 m/s^2. It exceeds the limit for 2.55 s.", 0.07,
               evidence="proved", reason="The demand of 18 m/s^2 exceeds the limit for 2.55 s."),
        Result(TODO, None, "pending", "", "no check implemented yet", 0.0,
               reason="No check is implemented yet."),
    ]


def _slug(text: str) -> str:
    """GitHub's heading anchor, written independently of the report module."""
    text = re.sub(r"[^a-z0-9_\- ]", "", text.lower())
    return text.replace(" ", "-")


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> str:
    folder = tmp_path_factory.mktemp("report")
    return write_markdown(LEDGER, folder, _rows(), default_interpretation()).read_text()


def _flat(text: str) -> str:
    """The text with its prose line breaks (wrapping at 100 columns) undone."""
    return re.sub(r" *\n(?=[^\n|#!`-])\s*", " ", text)


def _section(text: str, heading: str) -> str:
    start = text.index(heading)
    end = text.find("\n## ", start + len(heading))
    return text[start:] if end < 0 else text[start:end]


def test_summary_lists_the_findings_worst_first_with_statement_value_and_why(report):
    summary = _flat(_section(report, "## Summary of the findings"))
    assert "8 claims: 2 reproduced, 1 differs, 1 contradicted, 3 gap, 1 pending" in summary
    order = [summary.index(f"[{cid}](") for cid in
             ("C3.J.order", "C4.reldeg", "C4.sliding", "C4.scenario.adhesion", "C4.sim.speed")]
    assert order == sorted(order)
    assert "C3.detM12](" not in summary and "C4.beta_bound](" not in summary
    assert "y = gamma has relative degree 2" in summary
    assert "`RSMC=24.5354, SMC=16.3522`" in summary
    assert "the relative degree is not defined there" in summary
    assert re.search(r"\*\*pending\*\* \(1, .*\[C4\.beta_bound\.assumptions\]", summary)
    # a differs within 1 % of every printed number is listed as narrow
    assert re.search(r"\*Narrowly\* \(every printed number matched within 1 %\):\s+- "
                     r"\[C4\.sim\.speed\]", summary)
    assert "*Materially*" not in summary
    # flags are raw facts: the reason says what they mean, no "Found:" of them
    order = summary[summary.index("[C3.J.order]("):summary.index("[C4.reldeg](")]
    assert "Found:" not in order and "printed_order_holds" not in order


def test_a_differs_beyond_one_percent_is_material():
    from vehicle_workbench.analysis.ledger._markdown import _by_size

    far = replace(_rows()[5], value={"RSMC": 26.0, "SMC": 16.3522})
    groups = dict((title.split(" ")[0], rows) for title, rows in _by_size([_rows()[5], far]))
    assert [r.value for r in groups["*Materially*"]] == [far.value]
    assert [r.value for r in groups["*Narrowly*"]] == [_rows()[5].value]


def test_a_claim_the_seed_prints_no_value_for_says_what_holds(report):
    reldeg = _section(report, "### C4.reldeg: gap").split("\n### ")[0]
    assert "**Holds when it finds**: `0`" in reldeg and "The seed prints" not in reldeg
    row = next(line for line in report.splitlines() if line.startswith("| [C4.reldeg]"))
    assert "— (holds: 0)" in row


def test_legend_names_every_status_word_and_method_class(report):
    legend = _section(report, "## Legend")
    for status in LEDGER_STATUSES:
        assert f"| **{status}** |" in legend
    for name in METHOD_CLASSES:
        assert f"| **{name}** |" in legend
    assert set(STATUS_MEANING) == set(LEDGER_STATUSES)


def test_provenance_has_commit_date_versions_command_and_options(report):
    prov = _flat(_section(report, "## Provenance"))
    assert re.search(r"- Commit: `([0-9a-f]{40}|unknown)", prov)
    assert re.search(r"- Written: \d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\+00:00", prov)
    for name in ("python", "the workbench", "sympy", "numpy", "scipy", "control", "cvxpy",
                 "python-flint"):
        assert f"{name} " in prov
    assert "- Command: `" in prov
    assert "| yaw.rho | `7.0` | `7.0` |" in prov
    assert "| braking.sdc_force | `chord` | `chord` |" in prov


def test_every_link_resolves_to_a_heading(report):
    headings = re.findall(r"^#{1,6} (.+)$", report, flags=re.M)
    anchors = {_slug(h) for h in headings}
    assert len(anchors) == len(headings), "headings must be unique"
    links = re.findall(r"\]\(#([^)]*)\)", report)
    assert links and set(links) <= anchors, set(links) - anchors
    toc = _section(report, "## Table of contents")
    for heading in ("Summary of the findings", "Legend", "Provenance", "Added by the workbench",
                    "Notebooks"):
        assert f"- [{heading}](#{_slug(heading)})" in toc
    # each claim id of a table links to its own section
    for row in _rows():
        target = _slug(f"{row.claim.id}: {row.status}")
        assert f"| [{row.claim.id}](#{target}) |" in report
        assert f"### {row.claim.id}: {row.status}" in report


def test_every_figure_has_a_caption(report):
    paragraphs = report.split("\n\n")
    figures = [(re.fullmatch(r"!\[[^\]]*\]\(([^)]+)\)", p)[1], paragraphs[i + 1].replace("\n", " "))
               for i, p in enumerate(paragraphs) if p.startswith("![")]
    assert [f for f, _ in figures] == ["figures/c4_gain_zero_set.png",
                                       "figures/c4_beta_bound.png", "figures/c4_sim_fig4_2.png"]
    captions = {}
    for n, (path, text) in enumerate(figures, start=1):
        head = f"**Figure {n}** (`{path.rsplit('/', 1)[1]}`). "
        assert text.startswith(head), text
        captions[path] = text[len(head):]
    # each caption is the check's own, word for word: nothing derived from a file name
    assert captions == {"figures/c4_gain_zero_set.png": "g_1 to g_4 against the slip: all four "
                        "vanish at the peak slip ±0.12.",
                        "figures/c4_beta_bound.png":
                            "The certified bound of (4.26); read its peak.",
                        "figures/c4_sim_fig4_2.png": "RSMC ends at V(10 s) = 24.54 m/s, SMC at "
                        "16.35."}


def test_table_cells_are_short_with_deviation_and_method_class(report):
    rows = {line.split("](")[0][3:]: line for line in report.splitlines()
            if line.startswith("| [C")}
    cells = [c.strip() for c in rows["C4.sim.speed"].strip("|").split(" | ")]
    assert cells[2:] == ["RSMC=24.48, SMC=16.3", "RSMC=24.5354, SMC=16.3522", "max 0.32%",
                         "**differs**", "simulated", "12.40"]
    # the seed prints no value for C4.reldeg: "0" is what its check finds when it holds
    assert [c.strip() for c in rows["C4.reldeg"].strip("|").split(" | ")][2:6] == [
        "— (holds: 0)", "0", "", "**gap** †"]
    assert "formula ↓" in rows["C3.detM12"] and FORMULA not in rows["C3.detM12"]
    assert "simulated" in rows["C3.J.order"]
    assert all(len(c) < 120 for row in rows.values() for c in row.split(" | "))
    det = _section(report, "### C3.detM12: reproduced")
    assert f"```text\n{FORMULA}\n```" in det


def test_relative_deviation_and_method_class_rules():
    assert relative_deviation("2.0", 2.1) == pytest.approx(0.05)
    assert relative_deviation({"a": "4", "b": "2"}, {"a": 5.0, "b": 2.0}) == {"a": 0.25,
                                                                           "b": 0.0}
    assert relative_deviation({"a": "4"}, {"b": 4.0}) is None
    assert relative_deviation("0", 0.1) is None and relative_deviation("x", 1.0) is None
    assert relative_deviation("1", True) is None
    assert method_class("sampled: 127 Sobol states; CARE; LMI (numerical)") == "sampled"
    assert method_class("invariant-ellipsoid LMI (cvxpy, Clarabel; numerical)") == "computed"
    assert method_class("simulation (sampled evidence): 1 kHz held SDRE") == "simulated"


def test_why_this_status_explains_rows_that_look_contradictory(report):
    reldeg = _section(report, "### C4.reldeg: gap")
    assert ("**Why this status (gap):** Zero set of G: each g_i vanishes at peak slip, so the "
            "relative degree is not defined there.") in reldeg.replace("\n", " ")
    sliding = _section(report, "### C4.sliding: gap")
    assert "Inside the layer (4.25) fails" in sliding
    speed = _section(report, "### C4.sim.speed")
    # the check's reason, a sentence the detail does not contain: shown, not mined
    assert "**Why this status (differs):** V(10 s) of RSMC is 24.5354, +0.23% from the " \
        "printed 24.48." in speed.replace("\n", " ")
    rows = _rows()
    assert [why_status(r) for r in rows] == [r.reason for r in rows]
    assert why_status(rows[0], 20) == "det(M12) = the …"


def test_added_claims_have_a_section_and_table_of_their_own(report):
    added = _section(report, "## Added by the workbench")
    assert "| id | claim |" in added
    assert "| [C4.scenario.adhesion](#c4scenarioadhesion-gap) |" in added
    assert "### C4.scenario.adhesion: gap" in added
    assert "### C4.beta_bound.assumptions: pending" in added
    chapter4 = _section(report, "## Yaw, chapter 4")
    assert "C4.scenario.adhesion" not in chapter4
    assert report.index("## Yaw, chapter 4") < report.index("## Added by the workbench")
    assert report.count("## C") == len(_rows())  # the claim headings only


def test_notebook_links(report):
    reldeg = _flat(_section(report, "### C4.reldeg: gap"))
    assert re.search(r"notebook: \[yaw_rsmc\]\([./\w]*notebooks/yaw_rsmc\.ipynb\)", reldeg)
    notebooks = _section(report, "## Notebooks")
    for name in ("braking_sdc", "braking_sim", "yaw_rsmc", "yaw_sim", "beta_bound",
                 "check_sdc"):
        assert f"[{name}](" in notebooks and f"notebooks/{name}.ipynb)" in notebooks


def test_notebook_links_are_relative_to_out(tmp_path):
    from vehicle_workbench.analysis.ledger import _markdown

    out = _markdown.Path(_markdown.__file__).resolve().parents[2] / "out"
    assert _markdown._notebook_dir(LEDGER, out) == "../notebooks"


def test_option_matrix_not_computed_is_one_line(report):
    matrix = _section(report, "## Statuses under other interpretation options")
    assert "not computed in this run" in matrix
    assert len([par for par in matrix.split("\n\n")[1:] if par.strip()]) == 1


def test_option_matrix_in_the_report(tmp_path):
    rows = _rows()
    matrix = OptionMatrix(
        settings={4: ["yaw.tyre_units=ratio_radian", "yaw.rho=2"]},
        baseline={r.claim.id: r.status for r in rows},
        statuses={"C4.reldeg": {"yaw.tyre_units=ratio_radian": "reproduced",
                                "yaw.rho=2": "gap"},
                  "C4.beta_bound": {"yaw.tyre_units=ratio_radian": "reproduced",
                                    "yaw.rho=2": "reproduced"}},
        skipped={"C4.sim.speed": "took 12.4 s > 5 s"},
        seconds={"yaw.tyre_units=ratio_radian": 3.0, "yaw.rho=2": 2.5})
    text = write_markdown(LEDGER, tmp_path, rows, default_interpretation(),
                          matrix=matrix).read_text()
    section = _section(text, "## Statuses under other interpretation options")
    assert "not computed" not in section
    assert "| claim | this run | `tyre_units=ratio_radian` | `rho=2` |" in section
    assert "| [C4.reldeg](#c4reldeg-gap) | gap | **reproduced** | · |" in section
    assert "| [C4.beta_bound](#c4beta_bound-reproduced) | reproduced | · | · |" in section
    assert "- C4.reldeg: gap → **reproduced** under `yaw.tyre_units=ratio_radian`" in section
    assert "Not re-run: C4.sim.speed (took 12.4 s > 5 s)" in section


def test_option_matrix_reruns_quick_claims_of_the_section():
    rows = _rows()
    seen = []

    def fake(claims, interp):
        seen.append((interp, [c.id for c in claims]))
        flip = interp["yaw"]["tyre_units"] == "ratio_radian"
        return [Result(c, None, "reproduced" if flip else next(
            r.status for r in rows if r.claim is c), "", "", 0.0) for c in claims]

    m = option_matrix(LEDGER, rows, default_interpretation(), run=fake)
    assert m.settings == {3: [s for s in alternatives(LEDGER, default_interpretation())
                              if s.startswith("braking.")],
                          4: [s for s in alternatives(LEDGER, default_interpretation())
                              if s.startswith("yaw.")]}
    assert m.skipped == {"C4.sim.speed": "took 12.4 s > 5 s",
                         "C4.beta_bound.assumptions": "no check to re-run"}
    c4 = [ids for interp, ids in seen if interp["yaw"]["rho"] == 2]
    assert c4 == [["C4.reldeg"], ["C4.sliding"], ["C4.beta_bound"], ["C4.scenario.adhesion"]]
    assert ("C4.reldeg", "yaw.tyre_units=ratio_radian", "gap", "reproduced") in m.changes()
    assert all(s.startswith("braking.") for s in m.statuses["C3.detM12"])
    assert m.cut == {}


def test_option_matrix_budget_cuts_the_rest_of_an_option_value(tmp_path):
    rows = _rows()

    def fake(claims, interp):
        return [Result(c, None, "reproduced", "", "", 0.0) for c in claims]

    m = option_matrix(LEDGER, rows, default_interpretation(), run=fake, budget=-1.0)
    assert m.statuses == {} and m.cut["yaw.rho=2"] == ["C4.reldeg", "C4.sliding",
                                                      "C4.beta_bound", "C4.scenario.adhesion"]
    m.statuses = {"C4.reldeg": {"yaw.mz_form=printed": "gap"}}
    text = write_markdown(LEDGER, tmp_path, rows, default_interpretation(), matrix=m).read_text()
    assert "| [C4.reldeg](#c4reldeg-gap) | gap | *n/r* | · |" in text
    assert "Budget spent under `yaw.rho=2`: not re-run C4.reldeg, C4.sliding" in text


def test_a_figure_without_a_caption_is_refused_and_its_check_is_an_error_row():
    found = Finding(1.0, "gap", "m", "d", [("figures/b.png", "B shows x")],
                    evidence="sampled", reason="r")
    row = Result(RELDEG, found.value, found.status, found.method, found.detail, 0.1,
                 list(found.figures))
    assert row.figures == ["figures/b.png"] and row.captions == {"figures/b.png": "B shows x"}
    assert row.as_json()["figures"] == ["figures/b.png"]
    for bare in (["figures/a.png"], [("figures/a.png", "  ")]):
        with pytest.raises(ValueError, match="figures/a.png has no caption"):
            Result(RELDEG, 1.0, "gap", "m", "d", 0.1, bare)

    ledger = Ledger("a test", {"X.fig": Claim("X.fig", 4, "§0", "a figure", None)},
                    "no.such.package", {})

    @ledger.check("X.fig")
    def uncaptioned(ctx):
        return Finding(1.0, "gap", "m", "d", ["figures/a.png"], evidence="sampled", reason="r")

    (row,) = ledger.run(ledger.select(["X.fig"]), ledger.context())
    assert row.status == "error" and "has no caption" in row.reason


def test_cli_option_matrix_flag(tmp_path, capsys):
    from vehicle_workbench.analysis.cli import main

    assert main(["verify", "--only", "C4.gamma_ss", "--option-matrix", "--report",
                 str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "option matrix: 1 claims re-run under" in out
    text = (tmp_path / "report.md").read_text()
    section = _section(text, "## Statuses under other interpretation options")
    assert "| [C4.gamma_ss](#c4gamma_ss-reproduced) | reproduced |" in section
    assert "`yaw.rho=2`" in section and "not computed" not in section
