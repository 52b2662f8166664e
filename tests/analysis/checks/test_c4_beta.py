"""The side-slip checks of the ledger: facts, verdicts and detail text, separately."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.checks import c4_beta


def test_gamma_ss_facts_are_exact_and_inside_the_implied_range():
    facts = c4_beta.gamma_ss_facts()
    assert facts.gamma_ss == 12 and facts.value == 12.0
    assert facts.implied_lo < 12 < facts.implied_hi
    assert str(facts.neutral) == "V/(2*l_f)"
    assert c4_beta.gamma_ss_status(facts) == "reproduced"
    text = c4_beta.gamma_ss_detail(facts)
    assert text.startswith("gamma_ss = 12 1/s per rad at V = 30")
    assert "[11.62, 12.38]" in text


def test_lt_ratio_facts_enclose_the_printed_value():
    facts = c4_beta.lt_ratio_facts()
    assert facts.lo <= 0.01599998026075 <= facts.hi and facts.hi - facts.lo < 1e-12
    assert facts.agrees
    assert "[0.0159999802607, 0.0159999802608]" in c4_beta.lt_ratio_detail(facts)


def test_beta_coeffs_facts_locate_the_misprinted_delta_coefficient():
    facts = c4_beta.beta_coeffs_facts()
    assert (facts.beta_ok, facts.gamma_ok, facts.delta_ok) == (True, True, False)
    assert facts.beta_coeff == pytest.approx(2 * facts.delta_coeff)
    assert c4_beta.beta_coeffs_status(facts) == "differs"
    assert "2Cf/(mV) = 0.4483 for delta" in c4_beta.beta_coeffs_detail(facts)


def test_beta_bound_facts_enclose_the_peak_and_the_detail_shows_it():
    facts = c4_beta.beta_bound_facts("printed")
    lo, hi = facts.enclosure
    # the enclosure is 0.3678208247 to ten digits (its width is below 1e-12)
    assert round(lo, 10) == round(hi, 10) == 0.3678208247 and hi - lo < 1e-12
    assert facts.t_peak[0] <= 2.59422 <= facts.t_peak[1] and facts.sign == -1
    assert facts.tail_bound < lo
    assert facts.ode_max == pytest.approx(facts.max_abs_beta, abs=1e-6)
    assert c4_beta.beta_bound_status(facts) == "reproduced"
    text = c4_beta.beta_bound_detail(facts)
    assert f"[{lo:.12f}, {hi:.12f}]" in text and "0.367820824701" in text
    assert "agrees / agrees" in text
    # the verdict follows the facts, not the text
    worse = c4_beta.BetaBoundFacts(**{**facts.__dict__, "time_ok": False})
    assert c4_beta.beta_bound_status(worse) == "differs"


def test_the_bound_figure_is_the_notebooks_with_a_caption_from_its_data(tmp_path, monkeypatch):
    """The check draws the closed form with the notebook's figure function (spied) and
    captions it from the same curves: the certified maxima and the peak times."""
    import numpy as np

    from vehicle_workbench.analysis.ledger import CheckContext
    from vehicle_workbench.analysis.yaw.figure_data import beta_bound_curves
    from vehicle_workbench.proofs.options import default_interpretation

    drawn = []
    real = c4_beta.fig_beta_bound

    def spy(*args):
        drawn.append(args)
        return real(*args)

    monkeypatch.setattr(c4_beta, "fig_beta_bound", spy)
    found = c4_beta.beta_bound_claim(CheckContext(default_interpretation(), tmp_path))
    [(path, caption)] = found.figures
    assert path == "figures/c4_beta_bound.png" and (tmp_path / path).stat().st_size > 10_000
    [(curves, bounds, seed)] = drawn
    assert set(curves) == {"printed", "physical"} and seed == 0.3678
    expected = beta_bound_curves()
    assert bounds == expected.bounds
    for which, (t, beta) in curves.items():
        k = int(np.argmax(np.abs(beta)))
        assert f"with the {which} coefficients |β| peaks at {abs(beta[k]):.4f} rad at " \
               f"t = {t[k]:.2f} s (certified maximum {bounds[which]:.4f}" in caption
    assert "the seed's 0.3678 to its printed digits" in caption  # printed coefficients
    assert f"{100 * (bounds['physical'] / 0.3678 - 1):.1f}% above" in caption
    assert "under-estimates the peak with the physical coefficients" in caption
    assert c4_beta.beta_bound_claim(CheckContext(default_interpretation())).figures == []
