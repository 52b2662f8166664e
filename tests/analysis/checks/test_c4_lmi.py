"""C4.lmi.beta_peak: the facts (LMI bounds, replayed input) and their detail text."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.checks import c4_lmi


def test_beta_peak_facts_match_the_closed_form_and_exceed_the_printed_bound():
    facts = c4_lmi.beta_peak_facts("printed")
    assert facts.lmi_bound == pytest.approx(float(facts.closed_form), rel=1e-6)
    assert facts.lmi_bound == pytest.approx(0.616667, abs=1e-6)
    # a concrete input gets within 0.1 % of the bound, far above the printed 0.3678
    assert facts.lmi_bound * 0.999 < facts.constant_input_reaches <= facts.lmi_bound
    assert facts.seed_signal_max == pytest.approx(float(facts.printed), abs=5e-5)
    assert float(facts.printed) < facts.constant_input_reaches
    assert not facts.holds and c4_lmi.beta_peak_status(facts) == "differs"
    text = c4_lmi.beta_peak_detail(facts)
    assert "bound of |beta| is 0.616667" in text and "(0.367821)" in text
    assert text.endswith("but not every steering input of that size.")
