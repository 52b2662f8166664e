"""C3.critical_speed: facts, verdict and detail text, separately."""
from __future__ import annotations

import dataclasses
import math

import pytest
import sympy as sp

from vehicle_workbench.analysis.checks import c3_physics
from vehicle_workbench.proofs.braking.oversteer import (
    critical_speed,
    textbook_critical_speed,
    textbook_identity,
)
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols


@pytest.fixture(scope="module")
def facts():
    return c3_physics.critical_speed_facts()


def test_the_model_root_is_the_textbook_critical_speed():
    assert textbook_identity() == 0
    # and the same number at the seed's parameters, exactly
    p = braking_parameters()
    exact = sp.nsimplify(textbook_critical_speed().xreplace(p))
    assert sp.simplify(exact - critical_speed().value) == 0
    assert critical_speed().value == 18000 * sp.sqrt(32018773213) / 123624607


def test_the_identity_is_not_vacuous():
    # a wrong "textbook" formula (Cr l2 - Cf l1 swapped into a sum) leaves a residual
    s = braking_symbols()
    kappa = sp.Symbol("kappa", positive=True)
    Cr = s["C_rr"] + s["C_rl"]
    wrong = (s["l_1"] + s["l_2"]) * sp.sqrt(
        s["C_f"] * Cr / (s["m"] * (s["C_f"] * s["l_1"] + Cr * s["l_2"])))
    on_domain = {s["C_f"]: (Cr * s["l_2"] + kappa) / s["l_1"]}
    assert sp.simplify((critical_speed().speed - wrong).subs(on_domain)) != 0


def test_facts_critical_speed_start_speed_and_unstable_mode(facts):
    assert facts.front_moment == sp.Rational(108003, 20) and facts.rear_moment == 4941
    assert facts.oversteer and facts.above
    assert facts.value == {"critical_speed": pytest.approx(26.05373102, abs=1e-8),
                           "start_speed": 30.0}
    assert round(facts.value["critical_speed"], 2) == 26.05
    assert facts.start_delta == sp.Rational(1, 10000)
    # one positive real eigenvalue, one negative, at Vx = 30
    lo, hi = facts.eigenvalues_straight
    assert lo == pytest.approx(-3.153721070, abs=1e-8)
    assert hi == pytest.approx(0.2004215784, abs=1e-9)
    assert facts.unstable_rate == pytest.approx(0.2004215367, abs=1e-9)


def test_the_lateral_determinant_changes_sign_at_the_critical_speed():
    crit = critical_speed()
    Vx = next(iter(x for x in crit.determinant.free_symbols if x.name == "V_x"))
    det = crit.determinant.xreplace(braking_parameters())
    v = float(crit.value)
    assert det.subs(Vx, sp.Rational(v) - sp.Rational(1, 100)) > 0
    assert det.subs(Vx, sp.Rational(v) + sp.Rational(1, 100)) < 0
    assert det.subs(Vx, 30) < 0


def test_status_is_gap_and_the_detail_says_why(facts):
    assert c3_physics.critical_speed_status(facts) == "gap"
    text = c3_physics.critical_speed_detail(facts)
    assert "V_crit = 26.0537 m/s" in text and "Vx(0) = 30 m/s, above it" in text
    assert "symbolic identity, sympy" in text and "+0.200422" in text
    assert f"doubles every {math.log(2) / facts.unstable_rate:.3g} s" in text
    assert "open-loop-unstable lateral mode" in text and "Assumption 3.4" in text


def test_the_verdict_follows_the_facts_not_the_text(facts):
    below = dataclasses.replace(facts, start_speed=sp.Integer(20))
    assert c3_physics.critical_speed_status(below) == "differs"
    assert "not above it" in c3_physics.critical_speed_detail(below)
    under = dataclasses.replace(facts, oversteer=False, critical=sp.oo)
    assert c3_physics.critical_speed_status(under) == "differs"
    assert "does not oversteer" in c3_physics.critical_speed_detail(under)


def test_ledger_row():
    from vehicle_workbench.analysis.checks import LEDGER

    (row,) = LEDGER.run(LEDGER.select(["C3.critical_speed"]), LEDGER.context())
    assert row.status == "gap" and row.value["start_speed"] == 30.0
