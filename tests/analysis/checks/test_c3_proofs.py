"""The chapter-3 proof checks: facts computed once, verdicts and text from them."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.checks import c3_proofs


def test_identity_facts_are_zero_residuals_for_both_factorisations():
    facts = c3_proofs.identity_facts("lambda_v", "chord")
    assert facts.residual == 0 and facts.other_residual == 0
    assert all(r == 0 for r in facts.structural + facts.force_residuals + facts.augmented)
    assert c3_proofs.identity_status(facts) == "reproduced"
    assert "The other factorisation (secant) gives residual 0" in c3_proofs.identity_detail(facts)


def test_e_nonzero_facts_find_the_slope_zero_and_the_friction_peak():
    facts = c3_proofs.e_nonzero_facts("lambda_v", "chord")
    assert facts.friction_peak == pytest.approx(0.170008, abs=1e-6)
    assert facts.zeros.has_zeros and not facts.other_force.has_zeros
    value = facts.value
    assert value["lambda_zero"] == pytest.approx(0.1209958223, abs=1e-9)
    assert value["v_critical"] == pytest.approx(13.7249713224, abs=1e-9)
    assert c3_proofs.e_nonzero_status(facts) == "gap"
    text = c3_proofs.e_nonzero_detail(facts)
    assert "ln(c1c2/c3)/c2 = 0.170008" in text
    assert "V_x = 30: lambda_0 in [0.120995822302266" in text
    assert "secant factorisation: no zero" in text


def test_det_delta0_facts_refute_the_seeds_bracket():
    facts = c3_proofs.det_delta0_facts("lambda_v", "chord")
    assert facts.slopes == ("E2", "E3") and facts.speed_proved
    assert not facts.proportional and facts.bracket_at_lock == 0 and facts.locked_nonzero
    assert c3_proofs.det_delta0_status(facts) == "differs"
    assert "the bracket is 0 while" in c3_proofs.det_delta0_detail(facts)


def test_controllable_and_stabilizable_share_the_envelope_certificate():
    ctrl = c3_proofs.controllable_facts("lambda_v", "chord")
    stab = c3_proofs.stabilizable_facts("lambda_v", "chord", "cancel")
    assert ctrl.counterexamples == 5 == len(stab.counterexamples)
    assert stab.counterexamples is ctrl.certificate.counterexamples  # one cached certificate
    assert ctrl.secant.fraction == 1.0 and not ctrl.secant.counterexamples
    assert ctrl.transient_crosses_zero and ctrl.start_root.mid == pytest.approx(0.120996, abs=1e-6)
    assert c3_proofs.controllable_status(ctrl) == "gap"
    text = c3_proofs.controllable_detail(ctrl)
    assert f"all four constructions certify {ctrl.certificate.fraction:.9f}" in text
    assert "Certified counterexamples (5)" in text
    # four states have the eigenvalue 0; the first is the SDRE's target at V_c
    assert len(stab.failing) == 4 and "V_c" in stab.failing[0].note
    assert stab.block_ok and stab.observable
    assert c3_proofs.stabilizable_status(stab) == "gap"
    assert "lambda_f=0.15, lambda_rr=0.15" in c3_proofs.stabilizable_value(stab)
    assert "1 of them have a stable uncontrollable mode" in c3_proofs.stabilizable_detail(stab)
