"""The chapter-4 figure captions say what the drawn data shows, and the report and the
notebooks draw each figure with one function.

Every caption function of :mod:`analysis.yaw.sim_figures` takes the inputs of its
figure function; here its numbers are checked against the data (the default runs,
cached for the process as the checks' are), and one other situation per caption reads
the other way (a different bound, a run with a false alarm, synthetic studies).

A simulation caption prints a number measured on a run to 3 significant digits (a
percentage to 2), the digits the ledger's perturbation family leaves alone; the expected
texts are recomputed here with :func:`_digits`, written independently of the module's
formatter, and :func:`test_no_simulated_caption_prints_more_than_three_digits` allows
more only for the seed's printed values, the certified bound of (4.26) and the inputs.
"""
from __future__ import annotations

import ast
import dataclasses
import re
from pathlib import Path
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vehicle_workbench.analysis.checks.claims import CLAIMS  # noqa: E402
from vehicle_workbench.analysis.yaw import sim_claims  # noqa: E402
from vehicle_workbench.analysis.yaw import sim_figures as figs  # noqa: E402
from vehicle_workbench.analysis.yaw.calibration import (  # noqa: E402
    Calibration,
    CalibrationRow,
    DisturbanceRho,
    figure_calibration,
    figure_grid,
    ledger_grid,
)
from vehicle_workbench.analysis.yaw.figure_data import (  # noqa: E402
    gain_zero_set_curves,
    sliding_margin_curves,
)
from vehicle_workbench.analysis.yaw.sim_beta import linear_comparison  # noqa: E402
from vehicle_workbench.analysis.yaw.sim_runs import RunKey, run_for  # noqa: E402
from vehicle_workbench.proofs.options import default_interpretation  # noqa: E402
from vehicle_workbench.proofs.yaw.beta_bound import beta_bound  # noqa: E402
from vehicle_workbench.sim.yaw.closed_loop import (  # noqa: E402
    ALARM_THRESHOLD,
    STEERING_CORNERS,
)
from vehicle_workbench.sim.yaw.rsmc_control import seed_gains  # noqa: E402
from vehicle_workbench.sim.yaw.scenarios import MULTI_FAULT  # noqa: E402

NOTEBOOKS = Path(__file__).resolve().parents[3] / "notebooks"


@pytest.fixture(scope="module")
def pair():
    interp = default_interpretation()
    return run_for(interp, "one_fault", "RSMC"), run_for(interp, "one_fault", "SMC")


@pytest.fixture(scope="module")
def bound():
    return beta_bound("printed", 30).value


@pytest.fixture(scope="module")
def multi():
    interp = default_interpretation()
    return {case: (run_for(interp, case, "RSMC"), run_for(interp, case, "SMC"))
            for case in MULTI_FAULT}


@pytest.fixture(scope="module")
def study():
    return figure_calibration(RunKey.of(default_interpretation(), "one_fault", "RSMC"))


def _digits(x: float, n: int = 3) -> str:
    """``x`` to ``n`` significant digits written out (trailing zeros dropped), with a true
    minus sign: what a caption prints for a simulated number (the test's own rounding)."""
    text = np.format_float_positional(abs(float(x)), precision=n, unique=False,
                                      fractional=False, trim="-")
    return ("−" if x < 0 else "") + text


def _range(values) -> str:
    lo, hi = _digits(min(values)), _digits(max(values))
    return lo if lo == hi else f"{lo}-{hi}"


def _plain(caption: str) -> None:
    """1-3 plain sentences: no line break, ends with a full stop."""
    assert caption and "\n" not in caption and caption.endswith(".")
    assert len(re.findall(r"[.:;] [A-Z(]", caption)) <= 6  # a few sentences, not a list


# --- one fault ---------------------------------------------------------------------------

def test_fig_4_2_caption_carries_the_runs_numbers(pair, bound):
    R, S = pair
    caption = figs.caption_4_2(R, S, bound)
    _plain(caption)
    assert f"V = {_digits(R.final('V'))} m/s and the SMC at {_digits(S.final('V'))} m/s" \
        in caption
    assert "the SMC brakes the car harder" in caption
    assert f"until the first alarm at {_digits(R.alarms[4])} s" in caption
    for run, scheme in ((R, "RSMC"), (S, "SMC")):
        k = int(np.argmax(np.abs(run.beta)))
        assert f"at {_digits(abs(run.beta[k]))} rad at {_digits(run.t[k])} s for the {scheme}" \
            in caption
    assert "both within the bound" in caption
    assert f"the bound ±{bound:.4f} of (4.26)" in caption  # the certified bound: 4 decimals
    e_R, e_S = sim_claims.max_abs_error(R, 2.5), sim_claims.max_abs_error(S, 2.5)
    assert f"{_digits(e_R)} rad/s for the RSMC and {_digits(e_S)} rad/s for the SMC" in caption
    assert f"= {_digits(sim_claims.tracking_limit(R))} rad/s" in caption
    assert "the RSMC is within it, the SMC beyond" in caption


def test_fig_4_2_caption_reads_the_other_way_under_a_tighter_bound(pair):
    R, S = pair
    peaks = sorted(float(np.abs(r.beta).max()) for r in (R, S))
    between = figs.caption_4_2(R, S, (peaks[0] + peaks[1]) / 2)
    assert "the RSMC within and the SMC beyond the bound" in between
    assert "both beyond the bound ±0.1000" in figs.caption_4_2(R, S, 0.1)


def test_wheel_speed_residual_torque_and_sigma_captions(pair):
    R, S = pair
    c43 = figs.caption_4_3(R, S)
    assert f"the RSMC's ω_i are {_range(R.omega[-1])} rad/s and the SMC's " \
           f"{_range(S.omega[-1])} rad/s (V = {_digits(R.final('V'))} against " \
           f"{_digits(S.final('V'))} m/s)" in c43
    assert "the SMC's wheels end slower" in c43
    res = figs.caption_4_4_residuals(R, S)
    delay = 1e3 * (R.alarms[4] - 2.5)
    assert f"r4 crosses it at {_digits(R.alarms[4])} s, {_digits(delay)} ms after T4 " \
           f"fails" in res
    assert "(in both schemes); false alarms: none" in res
    assert "the RSMC stops commanding T4" in res and "the SMC keeps commanding it" in res
    assert f"its r4 is {_digits(R.signals['r_4'][-1])} rad/s at 10 s" in res
    after = S.t >= R.alarms[4]
    k = int(np.argmax(np.abs(S.signals["r_4"][after])))
    assert f"|r4| reaches {_digits(abs(S.signals['r_4'][after][k]))} rad/s at " \
           f"{_digits(S.t[after][k])} s" in res
    torques = figs.caption_4_4_torques(R, S)
    value = sim_claims.controls_after_5(default_interpretation()).value
    late, lane = value["max_abs_T_after_5.1s"], value["max_abs_T_lane_change"]
    assert f"stay <= {_digits(late)} N m, {_digits(100 * late / lane, 2)}% of its largest " \
           f"command on [1.1, 5) s ({_digits(lane)} N m)" in torques
    assert f"After the alarm at {_digits(R.alarms[4])} s the RSMC commands T4 = 0" in torques
    assert "T1 coincides with T3" in torques and "T2 with T4" in torques
    layer = figs.caption_4_5(R, S)
    found = sim_claims.sigma(default_interpretation()).value
    assert f"back in it for good from {_digits(found['RSMC_back_in_layer_at'])} s" in layer
    assert f"inside {_digits(100 * found['SMC_share_in_layer_after_5s'], 2)}% of [5, 10] s" \
        in layer
    assert f"σ start at {_digits(R.signals['sigma'][0])} against the boundary layer " \
           f"±ε = ±0.1" in layer
    for caption in (c43, res, torques, layer):
        _plain(caption)


def test_the_residual_caption_names_a_false_alarm(pair):
    R, S = pair
    noisy = dataclasses.replace(R, alarms={**R.alarms, 2: 3.0})
    assert "false alarms: wheel 2" in figs.caption_4_4_residuals(noisy, S)


def test_the_sigma_caption_when_a_run_never_returns_to_the_layer(pair):
    R, S = pair
    stuck = dataclasses.replace(S, signals={**S.signals, "sigma": np.full_like(S.t, 0.5)})
    caption = figs.caption_4_5(R, stuck)
    assert "the RSMC's σ starts at −2.26 and enters it at" in caption
    assert "the SMC's at 0.5 and never enters it" in caption
    assert "the SMC's σ is outside the layer (peak |σ| = 0.5 at 2.5 s) and is inside it only " \
           "0% of [5, 10] s" in caption


def test_beta_linear_caption(pair, bound):
    R, _ = pair
    lin = linear_comparison(R, "printed")
    caption = figs.caption_beta_linear(R, lin.beta_linear, bound, "printed")
    _plain(caption)
    peak = float(np.abs(R.beta).max())
    assert f"the simulated |β| peaks at {_digits(peak)} rad" in caption
    assert f"within the certified bound {bound:.4f} ({_digits(100 * peak / bound, 2)}% of it)" \
        in caption
    assert f"(4.26) at {_digits(lin.max_abs_linear)} rad" in caption
    assert f"differ by up to {_digits(lin.max_abs_difference)} rad at " \
           f"{_digits(lin.t_max_difference)} s, " \
           f"{_digits(100 * lin.max_abs_difference / peak, 2)}% of the simulated peak" in caption
    assert "beyond the certified bound 0.2000" in figs.caption_beta_linear(
        R, lin.beta_linear, 0.2, "printed")


# --- multi-fault -------------------------------------------------------------------------

def test_multi_fault_caption_follows_the_tracking_criterion(multi, bound):
    caption = figs.caption_multi_fault(multi, bound)
    _plain(caption)
    for case, (R, _) in multi.items():
        e_after, tracks = sim_claims.tracking(R, R.scenario.last_fault)
        assert f"{case} ({_digits(e_after)})" in caption
    assert "not in three_simultaneous" in caption  # the one case that does not track
    assert f"= {_digits(sim_claims.tracking_limit(multi['two_staggered'][0]))} rad/s" in caption
    assert "The SMC exceeds it in all 4 cases" in caption
    smc_e = [sim_claims.tracking(S, S.scenario.last_fault)[0] for _, S in multi.values()]
    assert f"(max|e| {_range(smc_e)} rad/s) and ends at V(10 s) = " \
           f"{_range([S.final('V') for _, S in multi.values()])} m/s against " \
           f"{_range([R.final('V') for R, _ in multi.values()])} m/s for the RSMC" in caption
    worst = max(float(np.abs(R.beta).max()) for R, _ in multi.values())
    assert f"(largest {_digits(worst)}, three_simultaneous)" in caption
    assert "|β| of the RSMC stays within the one-fault bound 0.3678 of (4.26) in every case" \
        in caption
    tight = figs.caption_multi_fault(multi, 0.2)
    assert "except in two_staggered, two_simultaneous, three_staggered and " \
           "three_simultaneous" in tight
    rsmc_only = {case: (R, None) for case, (R, _) in multi.items()}
    assert "SMC" not in figs.caption_multi_fault(rsmc_only).replace("RSMC", "")


def test_multi_fault_figure_is_signals_by_cases_with_one_legend(multi, bound):
    fig = figs.fig_multi_fault(multi, bound)
    try:
        grid = {(a.get_subplotspec().rowspan.start, a.get_subplotspec().colspan.start)
                for a in fig.axes}
        assert grid == {(i, j) for i in range(4) for j in range(len(multi))}
        titles = [a.get_title() for a in fig.axes if a.get_subplotspec().rowspan.start == 0]
        assert [t.split("\n")[0] for t in titles] == list(multi)
        assert len(fig.legends) == 1 and all(a.get_legend() is None for a in fig.axes)
        labels = [t.get_text() for t in fig.legends[0].get_texts()]
        assert len(labels) == len(set(labels))
        assert {"RSMC", "SMC", "fault onset", "RSMC alarm"} <= set(labels)
        assert any(lab.startswith("tracking limit") for lab in labels)
        width, height = fig.get_size_inches()
        assert width <= 14 and height <= 9  # readable at report width
        # each row shares its y axis across the cases
        for row in range(4):
            axes = [a for a in fig.axes if a.get_subplotspec().rowspan.start == row]
            assert len({a.get_ylim() for a in axes}) == 1
    finally:
        plt.close(fig)


# --- calibration and sensitivity ---------------------------------------------------------

def _study(rows, current=7.0):
    rows = tuple(CalibrationRow(rho, vr, vs, alarm, misfit, "") for rho, vr, vs, alarm, misfit
                 in rows)
    d = DisturbanceRho(rows[0].rho, 1.9, 0.3, 1.0, 0.1, 1.5, 2.6)
    return Calibration(rows, min(rows, key=lambda r: r.misfit), d, current)


def test_calibration_caption_from_the_study():
    study = _study([(2.07, 25.36, 26.04, 2.5087, 0.598), (4.0, 24.96, 16.35, 2.5080, 0.0197),
                    (7.0, 24.54, 16.35, 2.5076, 0.0032), (10.0, 24.29, 17.54, 2.5073, 0.0759)])
    caption = figs.caption_calibration(study)
    _plain(caption)
    assert "at 4 values of ρ from 2.07 (the disturbance bound) to 10" in caption
    assert "the SMC ends slower than the RSMC from ρ = 4 on, faster below it (V(10 s) 26 " \
           "against 25.4 m/s at ρ = 2.07)" in caption
    assert "The misfit to the printed 24.48 and 16.3 m/s" in caption  # the seed's digits
    assert "smallest at ρ = 7 (0.32%), the ρ in use" in caption
    # 2.5073 to 2.5087 s print alike; "later" is decided on the unrounded times
    assert "The alarm time is 2.51 s to 3 digits at every ρ of the grid, later than the " \
           "printed 2.506 s throughout" in caption
    other = _study([(2.0, 25.0, 26.0, 2.5050, 0.5), (5.0, 24.5, 25.0, 2.5055, 0.01),
                    (7.0, 24.4, 24.9, 2.5058, 0.2)])
    caption = figs.caption_calibration(other)
    assert "the SMC never ends slower than the RSMC on this grid" in caption
    assert "smallest at ρ = 5 (1%), while the ρ in use is 7 (misfit 20%)" in caption
    assert "moves only between 2.5 and 2.51 s over the grid, earlier than the printed 2.506 s " \
           "at every ρ" in caption
    around = _study([(2.1234, 25.0, 26.0, 2.5051, 0.5), (7.25, 24.4, 24.9, 2.5072, 0.2)], 7.25)
    caption = figs.caption_calibration(around)
    assert "from 2.12 (the disturbance bound) to 7.25" in caption  # measured ρ, input ρ
    assert "moves between 2.51 and 2.51 s" not in caption
    assert "The alarm time is 2.51 s to 3 digits at every ρ of the grid, around the printed " \
           "2.506 s." in caption


def test_the_figure_grid_is_the_notebooks_eleven_values_and_holds_the_ledgers():
    grid = figure_grid(2.073, 7.0)
    assert grid == (2.073, 3.0, 4.0, 5.0, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, 10.0)
    assert set(ledger_grid(2.073, 7.0)) <= set(grid)  # the ledger's runs are reused
    assert 7.25 in figure_grid(2.073, 7.25) and len(figure_grid(2.073, 7.25)) == 12


def test_sensitivity_caption_names_the_changes():
    ids = ["C4.sim.speed", "C4.sim.detect"]
    rows = [SimpleNamespace(label="as set", statuses={"C4.sim.speed": "differs",
                                                      "C4.sim.detect": "reproduced"}),
            SimpleNamespace(label="rho=2", statuses={"C4.sim.speed": "differs",
                                                     "C4.sim.detect": "differs"}),
            SimpleNamespace(label="mz_form=printed", statuses={"C4.sim.speed": "differs",
                                                               "C4.sim.detect": "reproduced"})]
    caption = figs.caption_sensitivity(rows, ids)
    _plain(caption)
    assert caption.startswith("Option sensitivity")
    assert "as set: 1 of 2 reproduced" in caption
    assert "rho=2 changes 1 (detect reproduced -> differs)" in caption
    assert "mz_form=printed changes none" in caption
    assert "All statuses: as set: speed differs, detect reproduced; rho=2:" in caption


# --- digits: only what survives a perturbation of the computation -----------------------

#: a number in prose, with a true minus sign; not part of a name (C4, T4, r4) or a longer token
_NUMBER = re.compile(r"(?<![\w.])−?(?:\d+\.\d+|\.\d+|\d+)(?:e[-+]?\d+)?(?![\w.]*\w)")


def _significant(text: str) -> int:
    """Significant digits of a printed number (an integer's trailing zeros are not)."""
    mantissa = text.lstrip("−").split("e")[0]
    digits = mantissa.replace(".", "").lstrip("0")
    return len(digits if "." in mantissa else digits.rstrip("0"))


def _printed_by_seed() -> set[str]:
    values = set()
    for claim in CLAIMS.values():
        printed = claim.printed
        values |= set(printed.values()) if isinstance(printed, dict) else {printed}
    return {v for v in values if isinstance(v, str)}


def test_the_test_reads_numbers_as_a_reader_does():
    assert _NUMBER.findall("C4.sim.multi_fault: T4 at 2.5 s, 24.3-25.3 m/s, −0.000557, "
                           "(4.26), [1.1, 5) s, 1e-07.") == \
        ["2.5", "24.3", "25.3", "−0.000557", "4.26", "1.1", "5", "1e-07"]
    assert [_significant(t) for t in ("0.3678", "2.506", "1190", "7", "0.0500", "100", "0")] \
        == [4, 4, 3, 1, 3, 1, 0]
    assert [_digits(v) for v in (24.5354, 1186.2, 26.04, -0.000557213, 7.0)] == \
        ["24.5", "1190", "26", "−0.000557", "7"]


def test_no_simulated_caption_prints_more_than_three_digits(pair, bound, multi, study):
    """Every number of the default runs' simulation captions has at most 3 significant
    digits (a percentage at most 2), unless the seed prints it, it is the certified bound
    of (4.26), or it is an input (fault times, ρ, ε, thresholds, windows)."""
    R, S = pair
    lin = linear_comparison(R, "printed")
    captions = {"4.2": figs.caption_4_2(R, S, bound), "4.3": figs.caption_4_3(R, S),
                "4.4(a, b)": figs.caption_4_4_residuals(R, S),
                "4.4(c, d)": figs.caption_4_4_torques(R, S), "4.5": figs.caption_4_5(R, S),
                "beta_linear": figs.caption_beta_linear(R, lin.beta_linear, bound, "printed"),
                "multi_fault": figs.caption_multi_fault(multi, bound),
                "calibration": figs.caption_calibration(study)}
    runs = [R, S, *(run for both in multi.values() for run in both)]
    inputs = ({f"{f.time:g}" for run in runs for f in run.scenario.faults}
              | {f"{v:g}" for v in (ALARM_THRESHOLD, sim_claims.TRACKING_SHARE,
                                    seed_gains()["epsilon"], *STEERING_CORNERS,
                                    5 + sim_claims.SETTLE, 1 + sim_claims.SETTLE, 5, 10)}
              | {f"{r.rho:g}" for r in study.rows if r is not study.rows[0]}
              | {f"{study.current:g}"})
    allowed = _printed_by_seed() | {f"{bound:.4f}"} | inputs
    assert {"24.48", "16.3", "2.506", "0.3678"} <= allowed
    assert "2.073" not in allowed  # the disturbance bound is measured on the run
    for name, caption in captions.items():
        numbers = _NUMBER.findall(caption)
        assert numbers, name
        long = [n for n in numbers if _significant(n) > 3 and n not in allowed]
        assert not long, (name, long, caption)
        shares = re.findall(r"(?<![\w.])(−?[\d.]+)%", caption)
        assert all(_significant(n) <= 2 for n in shares), (name, shares)
    # the seed's numbers are quoted as printed, next to the simulated ones
    assert "the printed 24.48 and 16.3 m/s" in captions["calibration"]
    assert "the printed 2.506 s" in captions["calibration"]
    assert f"from {_digits(study.disturbance.triangle)} (the disturbance bound)" \
        in captions["calibration"]


def test_the_fault_free_residual_caption_prints_its_alarms_as_numbers(pair):
    R, S = pair
    calm = dataclasses.replace(R.scenario, faults=())
    noisy = dataclasses.replace(R, scenario=calm, alarms={2: 3.01234567})
    caption = figs.caption_4_4_residuals(noisy, dataclasses.replace(S, scenario=calm, alarms={}))
    _plain(caption)
    assert "alarms wheel 2 at 3.01 s (RSMC), none (SMC)." in caption
    peak = max(float(np.abs(run.wheels("r")).max()) for run in (R, S))
    assert f"max|r_i| = {_digits(peak)} rad/s" in caption


# --- the proof figures -------------------------------------------------------------------

def test_gain_zero_set_caption_for_both_tyre_units():
    curves = gain_zero_set_curves("percent_degree", "physical")
    caption = figs.caption_gain_zero_set(*curves, "percent_degree")
    _plain(caption)
    assert "g1 = g3 and g2 = g4" in caption
    assert f"Every g_i changes sign at λ = ±{curves.peak:.4f}" in caption
    assert f"{np.abs(curves.g).max():.3g} rad/(s² N m)" in caption
    ratio = gain_zero_set_curves("ratio_radian", "printed")
    caption = figs.caption_gain_zero_set(*ratio, "ratio_radian")
    assert f"λ* = {ratio.peak:.4g} lies outside the drawn slips" in caption
    assert "no g_i vanishes on them" in caption


def test_sliding_margin_caption_and_its_branches():
    curves = sliding_margin_curves(7.0, 1.0, 0.1)
    caption = figs.caption_sliding_margin(curves)
    _plain(caption)
    assert "outside the boundary layer (|σ| ≥ ε) every curve stays ≥ 0" in caption
    low = float(curves.margin[np.abs(curves.s) < 1].min())
    assert low == pytest.approx(-0.1 * 8 / 4)  # -eps (rho + eta) / 4, the proof's
    assert f"lowest {low:.3g} at σ = -0.5ε with Δ = −ρ and σ = 0.5ε with Δ = ρ" in caption
    assert caption.endswith("so (4.25) holds outside the layer only.")
    assert "holds on every curve" in figs.caption_sliding_margin(
        sliding_margin_curves(7.0, 0.0, 0.1, thetas=(0.0,)))
    assert "fails outside the layer" in figs.caption_sliding_margin(
        sliding_margin_curves(7.0, 1.0, 0.1, thetas=(2.0,)))
    fig = figs.fig_sliding_margin(curves)
    try:
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        assert labels[:3] == [r"$\Delta = -\rho$", r"$\Delta = 0$", r"$\Delta = \rho$"]
    finally:
        plt.close(fig)


# --- the notebooks draw the report's figures with the report's captions -------------------

def _calls(path: Path) -> set[str]:
    """Names the notebook's code calls (``figs.fig_4_2`` -> ``fig_4_2``)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Call):
            f = node.func
            names.add(f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", ""))
    return names


@pytest.mark.parametrize("notebook, names", [
    ("yaw_rsmc", {"gain_zero_set_curves", "fig_gain_zero_set", "caption_gain_zero_set",
                  "sliding_margin_curves", "fig_sliding_margin", "caption_sliding_margin"}),
    ("beta_bound", {"beta_bound_curves", "fig_beta_bound", "caption_beta_bound"}),
    ("yaw_sim", {"figure_calibration", "fig_calibration", "caption_calibration",
                 "fig_multi_fault", "caption_multi_fault", "fig_4_2", "caption_4_2",
                 "fig_4_3", "caption_4_3", "fig_4_4_residuals", "caption_4_4_residuals",
                 "fig_4_4_torques", "caption_4_4_torques", "fig_4_5", "caption_4_5",
                 "fig_beta_linear", "caption_beta_linear", "fig_sensitivity",
                 "caption_sensitivity"}),
])
def test_the_notebooks_use_the_shared_data_figure_and_caption_functions(notebook, names):
    calls = _calls(NOTEBOOKS / f"{notebook}.py")
    assert names <= calls, sorted(names - calls)
    # no second drawing path: the notebook draws no figure of its own from raw data
    assert "subplots" not in calls and "plot" not in calls


def test_every_figure_function_has_a_caption_function_with_its_inputs():
    import inspect

    for name in figs.__all__:
        if not name.startswith("fig_") or name == "fig_4_1_vehicle":
            continue
        caption = getattr(figs, "caption_" + name.removeprefix("fig_"))
        assert list(inspect.signature(caption).parameters) == \
            list(inspect.signature(getattr(figs, name)).parameters), name
