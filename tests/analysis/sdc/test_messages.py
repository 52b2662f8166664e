"""Messages a reader understands: readable expressions, exact wording, honest shares."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
import sympy as sp

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._loader import load_sdc, loads_sdc
from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._output import markdown, text
from vehicle_workbench.analysis.sdc._properties import PropertyResult, percent
from vehicle_workbench.proofs.controllability._rank_certificate import certify_controllable
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.infra.errors import SDCFileError

x1, x2, u = sp.symbols("x1 x2 u", real=True)


def test_removable_quotients_print_as_quotients():
    q = (sp.cos(x2) - 1) / x2 ** 2
    model = sdc_model("rq", [x1, x2], [u], f=[x2, (sp.cos(x2) - 1)], B=[[0], [q]],
                      A=[[0, 1], [0, (sp.cos(x2) - 1) / x2]], domain={x1: (-1, 1), x2: (-7, 7)})
    report = check_sdc(model, samples=8, max_boxes=300, workers=1)
    details = " ".join(p.detail for p in report.properties)
    assert "RemovableQuotient" not in details + text(report) + markdown(report)
    assert "(cos(x2) - 1)**2/x2**4" in report["controllability"].detail


def test_det_k_changes_sign_only_where_it_does():
    A = sp.Matrix([[0, 1], [0, 0]])
    square = certify_controllable(A, sp.Matrix([[0], [x1 - sp.Rational(1, 3)]]), (x1, x2),
                                  [(-1, 1), (-1, 1)], budget=Budget(5.0, max_boxes=200))
    assert square.status == "refuted"
    assert "det K changes sign" not in square.counterexample.how
    assert "without changing sign" in square.counterexample.how
    odd = certify_controllable(sp.Matrix([[1, 0], [0, 2]]),
                               sp.Matrix([[1], [x1 - sp.Rational(1, 3)]]), (x1, x2),
                               [(-1, 1), (-1, 1)], budget=Budget(5.0, max_boxes=200))
    assert odd.status == "refuted" and "det K changes sign" in odd.counterexample.how


def test_detectability_speaks_of_observability_and_no_full_share_beside_a_refutation():
    g = sp.Rational(981, 100)
    model = sdc_model("pendulum", [x1, x2], [u], f=[x2, -g * sp.sin(x1)], B=[[0], [1]],
                      A=[[0, 1], [-g * sp.sinc(x1), 0]], Q=[[0, 0], [0, 1]],
                      domain={x1: (-4, 4), x2: (-5, 5)})
    report = check_sdc(model, samples=8, max_boxes=300, workers=1)
    det = report["detectability"]
    assert det.status == "refuted" and abs(abs(det.counterexample["x1"]) - 3.14159265) < 1e-6
    assert "observability of (A, Q^½)" in det.detail and "det O" in det.detail
    assert "det K" not in det.detail and "uncontrollable" not in det.detail
    assert "Kalman" not in det.detail and "unobservable" in det.detail
    for line in text(report).splitlines():
        if "refuted" in line or "unknown" in line:
            assert "100%" not in line, line
    assert percent(1.0, complete=False) == "99.9999%" and percent(1.0) == "100%"


def test_a_refuted_equilibrium_under_a_pass_reads_information():
    x = sp.Symbol("x", real=True)
    model = sdc_model("offset", [x], [u], f=[1 - x], B=[[1]], A=[[-1]], b=[1],
                      domain={x: (-1, 1)})
    report = check_sdc(model, samples=4, max_boxes=50, workers=1)
    assert report.verdict == "pass" and report["equilibrium"].status == "refuted"
    assert "equilibrium (information) refuted" in text(report)
    assert "| equilibrium (information) | **refuted**" in markdown(report)


def test_samples_help_names_everything_it_controls(capsys):
    try:
        main(["check-sdc", "--help"])
    except SystemExit:
        pass
    out = " ".join(capsys.readouterr().out.split())
    start = out.index("--samples N deterministic")
    help_text = out[start:start + 400]
    assert "riccati" in help_text and "identity" in help_text and "--lmi" in help_text


# -- round three of hostile inputs: messages that say what is wrong -----------------------
PENDULUM = (Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"
            / "pendulum.sdc.toml")


def test_a_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + PENDULUM.read_bytes())
    assert load_sdc(path).names == ("x1", "x2")


@pytest.mark.parametrize(("value", "needle"), [
    ("1e-320", "too small"), ("-1e-310", "too small"), ("1e400", "too large"),
    ("9" * 5000, "more than 4300 digits"),
    ("1." + "3" * 200, "more than 100 significant digits")])
def test_numbers_out_of_range_say_which_way(value, needle):
    with pytest.raises(SDCFileError) as err:
        loads_sdc(PENDULUM.read_text().replace("g = 9.81", f"g = {value}"))
    assert needle in str(err.value)
    assert "sys." not in str(err.value) and "set_int_max_str_digits" not in str(err.value)


def test_the_header_prints_each_bound_as_it_is():
    model = loads_sdc(PENDULUM.read_text().replace("x1 = [-3.0, 3.0]",
                                                   'x1 = ["-355/113", "pi"]'))
    report = check_sdc(model, samples=2, max_boxes=50)
    header = text(report).splitlines()[0]
    assert "x1 ∈ [-355/113, pi]" in header and "x2 ∈ [-5, 5]" in header
    assert "2 states, 1 input," in header


def test_abs_or_sign_in_f_leaves_the_equilibrium_unknown_not_an_internal_error(tmp_path,
                                                                               capsys):
    doc = PENDULUM.read_text().replace('"-g/l*sin(x1)"', '"-g/l*sin(x1) - sign(x2)"').replace(
        '["-g/l*sinc(x1)", "0"]', '["-g/l*sinc(x1)", "-sign(x2)/x2"]')
    path = tmp_path / "coulomb.toml"
    path.write_text(doc)
    code = main(["check-sdc", str(path), "--samples", "4", "--max-boxes", "200"])
    out, err = capsys.readouterr()
    assert code in (0, 1, 3) and not err
    assert "equilibrium      unknown" in out and "abs or sign" in out


def test_a_counterexample_prints_the_floats_of_the_state_tested():
    result = PropertyResult("controllability", "refuted", "rank drops", "exact",
                            {"x1": 0.1, "x2": 0.2},
                            exact_counterexample={"x1": "1/3", "x2": "0.25"})
    assert result.counterexample == {"x1": 1 / 3, "x2": 0.25}


def test_a_path_with_a_newline_prints_on_one_line(tmp_path, capsys):
    path = tmp_path / "bad\nname.toml"
    path.write_text("states = [")
    assert main(["check-sdc", str(path)]) == 2
    _, err = capsys.readouterr()
    assert err.count("\n") == 1 and "bad\\nname.toml" in err


@pytest.mark.parametrize("definition", ["(3 - pi)**x1", "(1 - E)**(x1**2)",
                                        "(sqrt(2) - 2)**sin(x1)"])
@pytest.mark.parametrize("use", ["d", "0*d", "x2*d"])
def test_a_definition_the_whitelist_refuses_is_named_by_the_definition(definition, use):
    text = PENDULUM.read_text().replace(
        "[model]", f'[definitions]\nd = "{definition}"\n[model]').replace(
        '"-g/l*sin(x1)"', f'"-g/l*sin(x1) + {use}"')
    with pytest.raises(SDCFileError) as err:
        loads_sdc(text.replace("E)", "e)"))
    assert err.value.field == "definitions.d", str(err.value)


def test_a_refuted_rank_gives_its_share_as_the_ranks_and_no_witness_of_another_matrix():
    """A refutation leads with where the rank is lost; the colour-change witness (a
    rational realisation of the zero pattern, not the user's matrix) is left out of every
    detail, and a decided rank carries no sentence about the pattern."""
    half = sdc_model("half", [x1, x2], [u], f=[x2, sp.Abs(x1) * x2],
                     B=[[0], [sp.Abs(x1) - sp.Rational(1, 2)]], A=[[0, 1], [0, sp.Abs(x1)]],
                     domain={x1: (-1, 1), x2: (-1, 1)})
    refuted = check_sdc(half, samples=8, max_boxes=300, workers=1)["controllability"]
    assert refuted.status == "refuted" and abs(abs(refuted.counterexample["x1"]) - 0.5) < 1e-9
    assert "; certified on" not in refuted.detail
    assert "full rank certified on 99.9999% of the domain" in refuted.detail
    assert "lost at the state below" in refuted.detail
    # a rank proved by minors, as check-sdc writes it (test_golden.py checks it still does)
    golden = json.loads((Path(__file__).resolve().parent / "golden"
                         / "braking_secant.sdc.json").read_text())
    proved = next(p for p in golden["properties"] if p["name"] == "controllability")
    assert proved["status"] == "proved" and "certified on 100%" in proved["detail"]
    for detail in (refuted.detail, proved["detail"]):
        assert "rational realisation" not in detail and "witness" not in detail
        assert "zero pattern" not in detail  # said only where nothing decided


def test_a_reserved_name_says_what_it_means_in_the_expressions():
    for name, meaning in (("E", "Euler's number"), ("I", "imaginary unit"), ("pi", "3.14159")):
        with pytest.raises(SDCFileError) as info:
            loads_sdc(f'name = "m"\nstates = ["x"]\ninputs = ["u"]\n[parameters]\n{name} = 2\n'
                      '[model]\nf = ["-x"]\nB = [["1"]]\nA = [["-1"]]\n[domain]\nx = [-1, 1]\n')
        assert info.value.field == f"parameters.{name}"
        assert meaning in info.value.message and f"'{name}_'" in info.value.message
