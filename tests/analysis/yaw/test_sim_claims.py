"""The C4.sim.* checks: what the workbench finds, that the statuses follow the computation,
that every option reading yields a status (never an exception), the calibration study
and the report's figures."""
from __future__ import annotations

import math

import pytest

from vehicle_workbench.analysis.checks import CLAIMS, c4_sim
from vehicle_workbench.analysis.ledger import CheckContext, agrees
from vehicle_workbench.analysis.yaw import sim_claims
from vehicle_workbench.analysis.yaw.calibration import calibration, disturbance_rho
from vehicle_workbench.analysis.yaw.sensitivity import format_table, one_at_a_time, sensitivity
from vehicle_workbench.analysis.yaw.sim_claims import CLAIM_FUNCTIONS, TRACKING_SHARE
from vehicle_workbench.analysis.yaw.sim_runs import RunKey, run_for
from vehicle_workbench.proofs.options import OPTIONS, default_interpretation
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound
from vehicle_workbench.proofs.yaw.disturbance import disturbance_proof

IDS = list(CLAIM_FUNCTIONS)


def _interp(*settings):
    interp = default_interpretation()
    for s in settings:
        interp = interp.with_setting(s)
    return interp


def _check(claim_id, *settings, report_dir=None):
    fn = getattr(c4_sim, claim_id.removeprefix("C4.sim."))
    return fn(CheckContext(_interp(*settings), report_dir))


def test_every_sim_claim_has_a_check():
    assert set(IDS) == {c for c in CLAIMS if c.startswith("C4.sim.")}


def test_default_reading_findings():
    """What the workbench finds under the defaults (rho = 7, percent_degree, physical)."""
    found = {cid: _check(cid) for cid in IDS}
    status = {cid: f.status for cid, f in found.items()}
    assert status == {"C4.sim.beta_within": "reproduced", "C4.sim.detect": "differs",
                      "C4.sim.speed": "differs", "C4.sim.sigma": "reproduced",
                      "C4.sim.residual": "reproduced", "C4.sim.controls_after_5": "differs",
                      "C4.sim.multi_fault": "differs"}
    beta = found["C4.sim.beta_within"].value
    assert beta["bound"] == beta_bound("printed", 30).value
    assert beta["max_abs_beta_RSMC"] == pytest.approx(0.29461, abs=1e-4)
    # the alarm 1.6 ms later than printed: outside the half-unit tolerance, by computation
    t_alarm = found["C4.sim.detect"].value
    assert t_alarm == pytest.approx(2.50757, abs=2e-5) and not agrees(t_alarm, "2.506")
    speed = found["C4.sim.speed"].value
    assert speed["RSMC"] == pytest.approx(24.5354, abs=1e-3)
    assert speed["SMC"] == pytest.approx(16.3522, abs=1e-3)
    assert not agrees(speed["RSMC"], "24.48")  # 0.055 off, tolerance 0.005
    assert "Best on this grid: rho = 7" in found["C4.sim.speed"].detail
    assert "Converged" in found["C4.sim.speed"].detail
    sigma = found["C4.sim.sigma"].value
    assert 2.5 < sigma["RSMC_back_in_layer_at"] < 2.6 and sigma["SMC_share_in_layer_after_5s"] < 0.9
    assert abs(found["C4.sim.residual"].value["r4_at_10s"]) < 1e-3
    controls = found["C4.sim.controls_after_5"].value
    # about 17 N m of disturbance rejection after 5.1 s: 7.6% of the lane-change effort
    assert 0.05 < controls["max_abs_T_after_5.1s"] / controls["max_abs_T_lane_change"] < 0.1
    multi = found["C4.sim.multi_fault"].value
    limit = TRACKING_SHARE * 0.584
    assert all(multi[c] < limit for c in ("two_staggered", "two_simultaneous", "three_staggered"))
    assert multi["three_simultaneous"] > limit  # the transient of three outages at once
    for f in found.values():
        assert "rho = 7" in f.detail and "disturbance bound alone" in f.detail
    # the default controller reading is the one the printed values support, computed
    assert "So continuous is supported by 3 of 4" in found["C4.sim.detect"].detail
    assert "yaw.controller=continuous (the supported reading)" in found["C4.sim.detect"].detail
    # rho is fitted to V(10 s): the detail says so, with the other claims across the fit
    speed_detail = found["C4.sim.speed"].detail
    assert "in-sample" in speed_detail and "Statuses that move with rho: sigma;" in speed_detail


def test_the_held_controller_reading():
    """The 1 kHz hold matches the printed alarm time but loses the sigma behaviour and
    the SMC's speed: the evidence for the continuous default."""
    readings = {r.controller: r for r in sim_claims.controller_readings(default_interpretation())}
    held, cont = readings["held"], readings["continuous"]
    assert agrees(held.alarm, "2.506") and not agrees(cont.alarm, "2.506")
    assert (held.sigma_status, cont.sigma_status) == ("differs", "reproduced")
    assert abs(cont.V_SMC - 16.3) < abs(held.V_SMC - 16.3)
    supported, votes = sim_claims.supported_controller(tuple(readings.values()))
    assert supported == OPTIONS["yaw"]["controller"].default == "continuous"
    assert votes["alarm 2.506 s"] == ["held"]
    assert _check("C4.sim.detect", "yaw.controller=held").status == "reproduced"


def test_the_supported_reading_is_computed_from_the_votes():
    R = sim_claims.ControllerReading
    a = R("continuous", 2.5076, 24.53, 16.35, "reproduced")
    b = R("held", 2.5060, 24.48, 16.30, "differs")
    assert sim_claims.supported_controller((a, b))[0] == "held"        # 3 of 4
    tie = R("held", 2.5060, 24.48, 16.40, "differs")
    assert sim_claims.supported_controller((a, tie))[0] is None       # 2 against 2


def test_every_check_returns_a_status_with_the_physical_beta_coefficients():
    """The other readings are exercised by the sensitivity table (brief mode) below."""
    for cid in IDS:
        found = _check(cid, "yaw.beta_coeffs=physical")
        assert found.status in ("reproduced", "differs", "gap", "contradicted", "not-checkable")
    assert _check("C4.sim.beta_within", "yaw.beta_coeffs=physical").value["bound"] == \
        beta_bound("physical", 30).value


def test_ratio_radian_three_faults_are_a_gap_with_the_singular_stop():
    found = CLAIM_FUNCTIONS["C4.sim.multi_fault"](_interp("yaw.tyre_units=ratio_radian"),
                                                  brief=True)
    assert found.status == "gap"
    assert "numerically singular" in found.detail and "H = {1}" in found.detail
    run = run_for(_interp("yaw.tyre_units=ratio_radian"), "three_staggered", "RSMC")
    assert run.stop.kind == "singular_G_H"


def test_statuses_follow_the_computation_at_rho_2():
    """At rho = 2 the SMC no longer brakes harder: the speed claim's qualitative part fails."""
    found = _check("C4.sim.speed", "yaw.rho=2")
    assert found.status == "differs" and "does NOT decelerate more" in found.detail
    assert found.value["SMC"] > found.value["RSMC"]


def test_calibration_study():
    interp = default_interpretation()
    key = RunKey.of(interp, "one_fault", "RSMC")
    study = calibration(key)
    d = disturbance_rho(run_for(interp, "one_fault", "RSMC"))
    proof = disturbance_proof()
    assert d.triangle == pytest.approx(1.6 + d.max_damping * proof.sup_D[1])
    assert d.certified < d.triangle and d.sampled_delta <= d.triangle
    assert [r.rho for r in study.rows] == [round(d.triangle, 3), 4.0, 7.0, 10.0]
    assert study.best.rho == 7.0
    row = study.row(7.0)
    assert row.V_RSMC == run_for(interp, "one_fault", "RSMC").final("V")
    assert row.misfit == pytest.approx(max(abs(row.V_RSMC / 24.48 - 1), abs(row.V_SMC / 16.3 - 1)))
    # at the disturbance bound the SMC does not lose speed: the seed's contrast needs rho > it
    low = study.rows[0]
    assert low.V_SMC > low.V_RSMC and not math.isnan(low.misfit)


def test_one_at_a_time_sensitivity_table():
    rows = sensitivity(one_at_a_time(default_interpretation()))
    assert [r.label for r in rows] == ["as set", "tyre_units=ratio_radian", "mz_form=printed",
                                       "rho=2"]
    table = {r.label: r.statuses for r in rows}
    assert table["as set"]["C4.sim.beta_within"] == "reproduced"
    assert table["tyre_units=ratio_radian"]["C4.sim.beta_within"] == "differs"  # |beta| 1.12
    assert table["tyre_units=ratio_radian"]["C4.sim.multi_fault"] == "gap"
    assert "reading" in format_table(rows)


@pytest.mark.slow
def test_report_figures_are_written(tmp_path):
    """Every figure file of the report, each with the caption of its caption function."""
    names = {}
    for cid in IDS:
        found = _check(cid, report_dir=tmp_path)
        for path, caption in found.figures:  # every figure comes with its caption
            assert (tmp_path / path).stat().st_size > 10_000
            assert caption and "\n" not in caption
            names[path.removeprefix("figures/").removesuffix(".png")] = caption
    assert set(names) == {"c4_sim_beta_linear", "c4_sim_calibration", "c4_sim_fig4_2",
                          "c4_sim_fig4_3", "c4_sim_fig4_4ab", "c4_sim_fig4_4cd",
                          "c4_sim_fig4_5", "c4_sim_multi_fault", "c4_sim_sensitivity"}
    speed = _check("C4.sim.speed", report_dir=tmp_path)
    captions = dict(speed.figures)
    assert "Option sensitivity" in captions["figures/c4_sim_sensitivity.png"]
    # the figure's study is the notebook's finer grid, not the ledger's
    assert "at 11 values of ρ" in captions["figures/c4_sim_calibration.png"]
    R = run_for(default_interpretation(), "one_fault", "RSMC")
    v_end = float(f"{R.final('V'):.3g}")  # the caption's three significant digits
    assert f"V = {v_end:g} m/s" in captions["figures/c4_sim_fig4_2.png"]
    assert "not in three_simultaneous" in names["c4_sim_multi_fault"]
    # the report adds figures and captions, never text: the detail every member of the
    # perturbation family shares is the one written without a report
    assert speed.detail == _check("C4.sim.speed").detail
