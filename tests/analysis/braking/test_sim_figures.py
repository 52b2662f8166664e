"""The chapter-3 figures and their captions: zoom panels instead of insets, and captions
whose numbers are the numbers of the runs the figures draw.

The runs are the ledger's cached ones (:func:`analysis.braking.sim_runs.three_runs` under
the default interpretation, a few seconds once per process); the other situations a
caption has words for are these runs edited (``dataclasses.replace``), not simulated.
"""
from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vehicle_workbench.analysis.braking import sim_figures as sf  # noqa: E402
from vehicle_workbench.analysis.braking.figures import envelope_caption  # noqa: E402
from vehicle_workbench.analysis.braking.sim_runs import (  # noqa: E402
    config_for,
    first_exit,
    settle_index,
    three_runs,
)
from vehicle_workbench.analysis.checks import LEDGER, c3_proofs, c3_sim  # noqa: E402
from vehicle_workbench.analysis.ledger import CheckContext  # noqa: E402
from vehicle_workbench.proofs.options import default_interpretation  # noqa: E402
from vehicle_workbench.sim.braking.ismc import seed_delta_G  # noqa: E402
from vehicle_workbench.sim.stop import Stop  # noqa: E402


@pytest.fixture(scope="module")
def config():
    return config_for(default_interpretation())


@pytest.fixture(scope="module")
def runs(config):
    return three_runs(config)


@pytest.fixture(scope="module")
def coupled(config):
    return c3_sim._coupled(config)


def _two(value, digits=2):
    """The caption's rounding, written apart: ``digits`` significant digits, true minus."""
    value = float(value)
    exponent = math.floor(math.log10(abs(value))) if value else 0
    return f"{round(value, digits - 1 - exponent):g}".replace("-", "\u2212")


def _minus(text: str) -> str:
    """A number as the captions print it (a true minus sign)."""
    return text.replace("-", "\u2212")


def _in_layer(runs):
    """The runs with SDRE+ISMC's w set to 0: a run that never leaves its layer."""
    ismc = runs["SDRE+ISMC"]
    return {**runs, "SDRE+ISMC": replace(ismc, w=np.zeros_like(ismc.w))}


def _t_exit(run) -> float:
    k = first_exit(run)
    assert k is not None
    return float(run.t[k])


# --- zoom panels, not insets ------------------------------------------------------------

@pytest.mark.parametrize("make, zooms", [(sf.slips_figure, 3), (sf.controls_figure, 4)],
                         ids=["slips", "controls"])
def test_the_zoom_is_a_panel_of_its_own_ending_before_the_exit(runs, make, zooms):
    t_exit = _t_exit(runs["SDRE+ISMC"])
    fig = make(runs)
    try:
        assert all(not ax.child_axes for ax in fig.axes)            # no inset axes
        zoom = [ax for ax in fig.axes if ax.get_title().startswith("zoom")]
        full = [ax for ax in fig.axes if ax not in zoom]
        assert len(zoom) == zooms == len(full)
        assert len(fig.legends) == 1                                 # one legend per figure
        for ax, whole in zip(zoom, full, strict=True):
            assert ax.get_xlim()[1] == pytest.approx(t_exit - sf.ZOOM_GAP)
            assert ax.get_xlim()[1] < t_exit
            assert f"t < {t_exit - sf.ZOOM_GAP:.3f} s" in ax.get_title()
            assert ax.get_lines() and all(ln.get_xdata().max() < t_exit
                                          for ln in ax.get_lines() if len(ln.get_xdata()) > 2)
            # its own scale: never wider than the whole run's
            lo, hi = ax.get_ylim()
            w_lo, w_hi = whole.get_ylim()
            assert hi - lo <= w_hi - w_lo
    finally:
        plt.close(fig)


def test_without_a_tail_there_are_only_the_full_panels(runs):
    calm = _in_layer(runs)
    assert sf.zoom_end(calm) is None
    for make, panels in ((sf.slips_figure, 3), (sf.controls_figure, 4)):
        fig = make(calm)
        try:
            assert len(fig.axes) == panels
            assert not any(ax.get_title().startswith("zoom") for ax in fig.axes)
        finally:
            plt.close(fig)


# --- the captions' numbers are the runs' ------------------------------------------------

def _one_line(text: str) -> None:
    assert text and "\n" not in text and text.count(". ") <= 2


def test_slips_caption(runs):
    text = sf.slips_caption(runs)
    _one_line(text)
    ismc, sdre0, sdre1 = runs["SDRE+ISMC"], runs["SDRE0"], runs["SDRE1"]
    t_exit = _t_exit(ismc)
    assert f"t < {_two(t_exit - sf.ZOOM_GAP)} s" in text
    assert (f"SDRE+ISMC leaves its boundary layer at t = {_two(t_exit)} s (V_x = "
            f"{_two(ismc.x[first_exit(ismc), 0])} m/s)") in text
    assert f"until it stops ({ismc.stop.kind}) at {_two(ismc.t_stop)} s (grey band)" in text
    assert "slips then chatter up to |e| = " + _minus(
        f"{_two(np.abs(ismc.x[first_exit(ismc):, 4:7]).max(), 1)}") in text
    # SDRE0 over its whole run: the settling index of sim_runs, slip by slip
    settled = max(sdre0.t[settle_index(sdre0, j)] for j in (4, 5, 6))
    assert f"SDRE0 settles every slip by t = {_two(settled)} s" in text
    # SDRE1's rear-left slip never settles: held near its mean, 60 % of the torque applied
    assert settle_index(sdre1, 6) == len(sdre1.t)
    mean = sdre1.x[len(sdre1.t) // 2:, 6].mean()
    share = 1 + seed_delta_G()[3, 3]
    assert (f"holds e7 near {_two(mean)} while its rear-left brake applies "
            f"{100 * share:.0f} % of the commanded torque") in text


def test_slips_caption_coupled_names_the_coupling_and_what_is_left_unsettled(coupled):
    text = sf.slips_caption(coupled)
    ismc = coupled["SDRE+ISMC"]
    assert f"coupled D_s, c = {ismc.config.ds_coupling:g}" in text
    assert f"leaves its boundary layer at t = {_two(_t_exit(ismc))} s" in text
    n = int(np.searchsorted(ismc.t, _t_exit(ismc) - sf.ZOOM_GAP))
    e7 = ismc.x[:n, 6]
    assert np.abs(e7[-1]) > 0.02 * abs(e7[0])   # e7 is not settled at the window's end
    assert "leaves e7 unsettled (up to |e| = " in text
    assert f"SDRE+ISMC, up to t = {_two(_t_exit(ismc) - sf.ZOOM_GAP)} s, settles e5 and e6" in text


def test_slips_caption_other_situations(runs):
    calm = _in_layer(runs)
    text = sf.slips_caption(calm)
    ismc = calm["SDRE+ISMC"]
    assert "over the whole runs" in text and "t <" not in text
    assert text.endswith(f"SDRE+ISMC stays in its boundary layer to the end: it stops "
                         f"({ismc.stop.kind}) at {_two(ismc.t_stop)} s.")
    assert "leaves its boundary layer" not in text
    # an SDRE1 whose brakes deliver the command: no word on the applied share
    sdre1 = runs["SDRE1"]
    whole = {**runs, "SDRE1": replace(sdre1, u_actual=sdre1.u.copy())}
    assert "brake applies" not in sf.slips_caption(whole)
    # a run that failed says so
    failed = replace(sdre1, stop=Stop.of("blown_up", 1.25, sdre1.x[-1], "left the box"),
                     t_stop=1.25)
    assert "SDRE1 (its run ends in blown_up at 1.2 s)" in sf.slips_caption(
        {**runs, "SDRE1": failed})


def test_states_caption(runs):
    text = sf.states_caption(runs)
    _one_line(text)
    for case, run in runs.items():
        assert f"{case} at {_two(run.t_stop)} s" in text
    v_stop = runs["SDRE0"].config.v_stop
    assert f"every run brakes below V_x = {v_stop:g} m/s (v_stop)" in text
    peak = {c: np.abs(r.x[:, 1:4]).max(axis=0) for c, r in runs.items()}
    top = max(peak, key=lambda c: peak[c][0])
    assert top == "SDRE1"
    assert (f"SDRE1 has the largest lateral motion: peak |V_y| = {_two(peak[top][0])} m/s, "
            f"|γ| = {_two(peak[top][1])} rad/s, |δ| = {_two(peak[top][2])} rad") in text
    ratios = [peak[top][j] / peak[o][j] for j in range(3) for o in ("SDRE0", "SDRE+ISMC")]
    assert f"{_two(min(ratios))} to {_two(max(ratios))} times" in text


def test_states_caption_other_situations(runs):
    sdre0 = runs["SDRE0"]
    x = sdre0.x.copy()
    x[:, 1] *= 100                         # SDRE0 now has the largest V_y, not gamma
    drifting = replace(sdre0, x=x, stop=Stop.of("horizon", 3.0, x[-1], "t_end"), t_stop=3.0)
    text = sf.states_caption({**runs, "SDRE0": drifting})
    assert "The largest lateral peaks: |V_y| = " in text and "(SDRE0)" in text
    assert "largest lateral motion" not in text
    assert "the runs end: SDRE0 horizon at 3 s; SDRE1 v_stop at" in text


def test_sliding_caption(runs, coupled):
    ismc = runs["SDRE+ISMC"]
    text = sf.sliding_caption(ismc)
    _one_line(text)
    ratio = np.linalg.norm(ismc.w, axis=1) / ismc.config.eps
    k = first_exit(ismc)
    assert f"±ε = ±{ismc.config.eps:g}" in text
    assert f"at most {_two(ratio[:k].max())} ε, until t = {_two(ismc.t[k])} s" in text
    assert f"chatters up to {_two(ratio[k:].max(), 1)} ε until it stops" in text
    assert f"{100 * np.mean(ratio <= 1):.0f} % of the run's ticks" in text
    assert "coupled D_s, c = 0.5" in sf.sliding_caption(coupled["SDRE+ISMC"])
    calm = _in_layer(runs)["SDRE+ISMC"]
    assert "stays inside the layer for the whole run, at most 0 ε" in sf.sliding_caption(calm)


def test_controls_caption(runs):
    text = sf.controls_caption(runs)
    _one_line(text)
    ismc = runs["SDRE+ISMC"]
    peak = {c: np.abs(r.u[:, 0]).max() for c, r in runs.items()}
    assert (f"SDRE1 steers hardest, up to |δ_S| = {_two(peak['SDRE1'])} rad against "
            f"{_two(peak['SDRE0'])} rad (SDRE0) and {_two(peak['SDRE+ISMC'])} rad "
            "(SDRE+ISMC)") in text
    share = 1 + seed_delta_G()[3, 3]
    assert f"T_rl is {100 * share:.0f} % of the command for SDRE1 and SDRE+ISMC" in text
    k, t_exit = first_exit(ismc), _t_exit(ismc)
    tail = np.column_stack([ismc.u[k:, 1], ismc.u[k:, 2], ismc.u_actual[k:, 3]])
    assert (f"after leaving its layer at t = {_two(t_exit)} s, SDRE+ISMC's torques chatter "
            f"between {_two(tail.min(), 1)} and {_two(tail.max(), 1)} N m") in text
    before = np.concatenate([np.column_stack([r.u[:, 1], r.u[:, 2], r.u_actual[:, 3]])[
        r.t < t_exit - sf.ZOOM_GAP] for r in runs.values()])
    assert (f"Before t = {_two(t_exit - sf.ZOOM_GAP)} s the torques of every run are between "
            f"{_two(before.min())} and {_two(before.max())} N m") in text


def test_controls_caption_other_situations(runs):
    ideal = {c: replace(r, u_actual=r.u.copy()) for c, r in _in_layer(runs).items()}
    text = sf.controls_caption(ideal)
    assert "every run applies the commanded T_rl" in text
    assert "stays in its boundary layer to the end" in text and "Before t =" not in text


# --- the envelope figure's caption -----------------------------------------------------

def _certificate(force: str, sign, counterexamples=()):
    """A certificate-like object with the fields the caption reads."""
    box = SimpleNamespace(lows=(0.0, 0.5), highs=(0.5, 35.0))
    cert = SimpleNamespace(sign=sign, proved_boxes=[(box, 1)], undecided=[box] * 3,
                           certified_fraction=0.75)
    roots = [SimpleNamespace(mid=0.2, speed=0.5), SimpleNamespace(mid=0.1, speed=35.0)]
    slope = SimpleNamespace(certificate=cert, roots=roots if sign is None else [],
                            v_critical=None)
    cx = [SimpleNamespace(state={"V_x": v}) for v in counterexamples]
    return SimpleNamespace(slope=slope, counterexamples=cx, fraction=0.5, sdc_force=force,
                           friction="v")


def test_envelope_caption_is_the_certificates():
    facts = c3_proofs.controllable_facts("lambda_v", "chord")
    chord, secant = facts.chord, facts.secant
    text = envelope_caption(chord, secant)
    _one_line(text)
    assert f"friction option {chord.friction}" in text
    assert f"{len(chord.counterexamples)} certified uncontrollable states" in text
    assert f"certified controllable: {chord.fraction:.7f}" in text
    assert f"{len(chord.slope.certificate.undecided)} undecided boxes" in text
    v_c = sum(chord.slope.v_critical) / 2
    assert f"V_c = {v_c:.3f} m/s" in text
    for c in chord.counterexamples:
        assert f"{round(float(c.state['V_x']), 3):g}" in text
    assert secant.slope.certificate.sign == 1 and not secant.counterexamples
    assert ("The secant slope is proved > 0 on the whole panel, with no uncontrollable state "
            f"(share of the 5-D envelope certified controllable: {secant.fraction:.7f})") in text


def test_envelope_caption_other_certificates():
    text = envelope_caption(_certificate("chord", None, (13.7,)), _certificate("secant", -1))
    assert "The chord slope changes sign along its zero λ_0(V) (dots), from λ = 0.2 at 0.5" in text
    assert "3 undecided boxes (red) cover a share 0.25" in text
    assert "1 certified uncontrollable state lies (crosses) at V_x = 13.7 m/s" in text
    assert "The secant slope is proved < 0 on the whole panel" in text
    assert "V_c" not in text


# --- the checks hand the report (path, caption) pairs -----------------------------------

def test_the_simulation_check_gives_each_figure_its_caption(tmp_path, runs):
    check = LEDGER.registered()["C3.sim.trl_actual"]
    found = check(CheckContext(default_interpretation(), tmp_path))
    assert found.figures == [("figures/c3_fig35_controls.png", sf.controls_caption(runs))]
    assert (tmp_path / "figures" / "c3_fig35_controls.png").stat().st_size > 10_000
    assert [name for name, *_ in c3_sim.FIGURES["C3.coupled"]] == [
        "c3_fig36_states_coupled", "c3_fig37_slips_coupled", "c3_fig38_sliding_coupled",
        "c3_fig39_controls_coupled"]


def test_the_controllability_check_gives_the_envelope_its_caption(tmp_path):
    found = c3_proofs.controllable(CheckContext(default_interpretation(), tmp_path))
    facts = c3_proofs.controllable_facts("lambda_v", "chord")
    assert found.figures == [("figures/c3_envelope.png",
                              envelope_caption(facts.chord, facts.secant))]
