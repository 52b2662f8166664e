"""The chapter-4 proof checks of the ledger: statuses follow the computation."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.checks import c4_proofs
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.proofs.options import default_interpretation


def _finding(name, report_dir=None, **opts):
    interp = default_interpretation()
    for k, v in opts.items():
        interp = interp.with_setting(f"yaw.{k}={v}")
    return getattr(c4_proofs, name)(CheckContext(interp, report_dir))


def test_reldeg_is_a_gap_under_percent_units_and_reproduced_under_ratio_units():
    default = _finding("reldeg")
    assert default.value == "0" and default.status == "gap"
    assert "0.1198849726" in default.detail  # the peak slip where G vanishes
    ratio = _finding("reldeg", tyre_units="ratio_radian", mz_form="printed")
    assert ratio.value == "0" and ratio.status == "reproduced"


def test_pinv_is_proved():
    found = _finding("pinv")
    assert (found.value, found.status) == ("0", "reproduced")
    assert "k = 1" in found.detail


@pytest.mark.parametrize("rho", ["7", "2"])
def test_sliding_gap_inside_the_layer_with_a_nonnegative_sampled_margin(rho):
    found = _finding("sliding", rho=rho)
    assert found.status == "gap"
    assert found.value["worst_margin"] >= 0
    assert "sampled" in found.method
    # the in-layer minimum -eps (rho + eta) / 4 is reported and replayed
    assert f"{-0.1 * (float(rho) + 1) / 4:.4g}" in found.detail


def test_fdd_is_a_gap_for_time_varying_faults():
    found = _finding("fdd")
    assert found.status == "gap"
    assert found.value == "Eq(Derivative(r(t), t), -a*r(t) + (-T_act(t) + T_cmd(t))/J_w)"


@pytest.mark.parametrize("units, ratio", [("percent_degree", 6.1847), ("ratio_radian", 0.1079)])
def test_tyre_consistency_differs_under_both_units(units, ratio):
    found = _finding("tyre_consistency", tyre_units=units)
    assert found.status == "differs"
    assert found.value["ratio_to_seed"] == pytest.approx(ratio, abs=1e-4)


def test_report_figures_are_written(tmp_path):
    """Each figure comes with its caption, computed from the data drawn."""
    for name, stem in (("reldeg", "c4_gain_zero_set"), ("sliding", "c4_sliding_margin")):
        found = _finding(name, report_dir=tmp_path)
        [(path, caption)] = found.figures
        assert path == f"figures/{stem}.png" and (tmp_path / path).stat().st_size > 10_000
        assert caption and "\n" not in caption
    assert "at λ = ±0.1199" in _finding("reldeg", report_dir=tmp_path).figures[0][1]
    assert "lowest -0.2 at" in _finding("sliding", report_dir=tmp_path).figures[0][1]
    # no report, no figure (and nothing drawn)
    assert _finding("reldeg").figures == [] and _finding("sliding").figures == []


def test_the_gain_figure_is_the_notebooks_and_shows_all_four_gains(tmp_path, monkeypatch):
    """The check draws with the notebook's figure function (spied) from the shared data
    function; none of the four g_i is hidden: each line has its own colour, dash and
    marker, and the legend says which coincide."""
    import matplotlib.pyplot as plt

    from vehicle_workbench.analysis.yaw import sim_figures

    drawn = []
    real = sim_figures.fig_gain_zero_set

    def spy(*args):
        fig = real(*args)
        drawn.append(fig)
        return fig

    monkeypatch.setattr(sim_figures, "fig_gain_zero_set", spy)
    found = _finding("reldeg", report_dir=tmp_path)
    assert found.figures and len(drawn) == 1
    ax = drawn[0].axes[0]
    lines = [ln for ln in ax.get_lines() if ln.get_label() in ("$g_1$", "$g_2$", "$g_3$", "$g_4$")]
    assert [ln.get_label() for ln in lines] == ["$g_1$", "$g_2$", "$g_3$", "$g_4$"]
    styles = {(ln.get_color(), ln.get_linestyle(), ln.get_marker()) for ln in lines}
    assert len(styles) == 4 and all(ln.get_marker() not in ("", "None") for ln in lines)
    notes = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(n.startswith("g1 and g3 coincide") for n in notes)
    assert any(n.startswith("g2 and g4 coincide") for n in notes)
    plt.close(drawn[0])  # closed by the report already; the figure stays readable


def test_reldeg_facts_enclose_the_peak_slip_and_the_detail_shows_it():
    facts = c4_proofs.reldeg_facts("percent_degree", "physical")
    lo, hi = facts.peak
    assert lo <= 0.119884972626855 <= hi and hi - lo < 1e-11
    assert facts.proved and facts.no_u and facts.in_envelope and facts.zero_proved
    assert facts.slip_c1 and min(facts.lever_lower_bound) > 0.7
    assert c4_proofs.reldeg_status(facts) == "gap"
    text = c4_proofs.reldeg_detail(facts)
    assert f"lambda* in [{lo:.12f}, {hi:.12f}]" in text and "0.119884972627" in text


def test_sliding_facts_verdict_and_text():
    facts = c4_proofs.sliding_facts("percent_degree", "physical", 7.0)
    assert facts.proved and facts.closed_loop and facts.sampled_ok and facts.inside_fails
    rho, eta, eps = facts.rho, facts.eta, facts.epsilon
    assert facts.layer_min == pytest.approx(-eps * (rho + eta) / 4)
    assert facts.ultimate_bound == pytest.approx(rho * eps / (rho + eta))
    assert c4_proofs.sliding_status(facts) == "gap"
    text = c4_proofs.sliding_detail(facts)
    assert f"worst margin {facts.worst_margin:.4g}" in text
    assert f"= {facts.ultimate_bound:.4g} is attractive" in text


def test_fdd_and_tyre_facts():
    fdd = c4_proofs.fdd_facts()
    assert fdd.proved and not fdd.vanishes and c4_proofs.fdd_status(fdd) == "gap"
    assert f"amplitude {fdd.sinusoid_amplitude} and does not" in c4_proofs.fdd_detail(fdd)
    tyre = c4_proofs.tyre_consistency_facts("percent_degree")
    assert tyre.per_wheel == pytest.approx(54060.68, abs=0.01) and not tyre.agrees
    assert tyre.a_beta == pytest.approx(-5.545, abs=1e-3)
    assert "54060.7 N/rad per wheel" in c4_proofs.tyre_consistency_detail(tyre)
