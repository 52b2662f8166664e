"""Messages a reader understands: readable expressions, exact wording, honest shares."""
from __future__ import annotations

import sympy as sp

from vehicle_workbench.analysis.cli import main
from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._output import markdown, text
from vehicle_workbench.analysis.sdc._properties import percent
from vehicle_workbench.proofs.budget import Budget
from vehicle_workbench.proofs.controllability._rank_certificate import certify_controllable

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
