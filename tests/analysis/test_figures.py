"""Every figure function draws a readable figure.

For each figure function of :mod:`analysis.braking.figures`,
:mod:`analysis.braking.sim_figures` and :mod:`analysis.yaw.sim_figures`, on cheap
synthetic inputs of the right shape (no simulation, no proof): the figure is at least 100
dpi with a layout engine, every visible axes (insets too) has an x and a y label, no panel
slot is empty, and every reference line (``axhline``/``axvline``: drawn in axes
coordinates along one direction) has a label that a legend of its axes, subfigure or
figure shows.  The checker itself is tested on a figure that breaks each rule.
"""
from __future__ import annotations

from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from vehicle_workbench.analysis.braking import figures as brk  # noqa: E402
from vehicle_workbench.analysis.braking import sim_figures as brk_sim  # noqa: E402
from vehicle_workbench.analysis.yaw import sim_figures as yaw  # noqa: E402
from vehicle_workbench.sim.yaw.faults import Fault  # noqa: E402
from vehicle_workbench.sim.yaw.run import SIGNALS, STATE_NAMES, YawRun  # noqa: E402
from vehicle_workbench.sim.yaw.scenarios import YawScenario  # noqa: E402

# --- the checker --------------------------------------------------------------------------

def _figures(fig):
    yield fig
    for sub in getattr(fig, "subfigs", []):
        yield from _figures(sub)


def _axes(fig):
    for f in _figures(fig):
        for ax in f.axes if f is fig else f.get_axes():
            yield ax
            yield from ax.child_axes


def _legend_texts(fig, ax) -> set[str]:
    texts = set()
    legends = [leg for f in _figures(fig) for leg in f.legends]
    legends += [a.get_legend() for a in _axes(fig)]
    for leg in legends:
        if leg is not None:
            texts |= {t.get_text() for t in leg.get_texts()}
    return texts


def _is_reference(ax, line) -> bool:
    """axhline / axvline: drawn in a blended (axes x data) transform, not in data."""
    return line.get_transform() != ax.transData and line.get_transform() != ax.transAxes


def problems(fig) -> list[str]:
    """What is wrong with a figure, as readable strings (empty: nothing)."""
    out = []
    if fig.dpi < 100:
        out.append(f"dpi {fig.dpi} < 100")
    if fig.get_layout_engine() is None:
        out.append("no layout engine (use layout='constrained')")
    seen = {id(a) for a in _axes(fig)}
    for ax in _axes(fig):
        if not ax.get_visible():
            out.append("an invisible (empty) panel slot")
            continue
        if not ax.axison or ax.get_label() == "<colorbar>" or hasattr(ax, "_colorbar"):
            continue
        name = ax.get_title() or ax.get_ylabel() or repr(ax)
        if not ax.get_xlabel().strip():
            out.append(f"{name}: no x label")
        if not ax.get_ylabel().strip():
            out.append(f"{name}: no y label")
        if not (ax.has_data() or ax.tables or ax.images):
            out.append(f"{name}: empty panel")
        texts = _legend_texts(fig, ax)
        for line in ax.get_lines():
            if _is_reference(ax, line):
                label = line.get_label()
                if label.startswith("_") or label not in texts:
                    out.append(f"{name}: reference line without a legend entry ({label!r})")
    assert seen  # at least one axes
    return out


def assert_readable(fig) -> None:
    try:
        found = problems(fig)
    finally:
        plt.close(fig)
    assert not found, found


def test_the_checker_catches_each_rule():
    fig, (a, b) = plt.subplots(1, 2, dpi=72)
    a.plot([0, 1], [0, 1])
    a.axhline(0.5)
    b.set_visible(False)
    found = problems(fig)
    plt.close(fig)
    assert any("dpi" in p for p in found)
    assert any("layout" in p for p in found)
    assert any("no x label" in p for p in found) and any("no y label" in p for p in found)
    assert any("reference line" in p for p in found)
    assert any("invisible" in p for p in found)


# --- synthetic chapter-3 runs ---------------------------------------------------------

def _braking_run(name: str, n: int = 400, tail: bool = False):
    t = np.linspace(0, 2.7, n)
    x = np.column_stack([30 - 11 * t, 0.2 * np.sin(t), 0.02 * np.sin(2 * t), 0.004 * t,
                         -0.1 * np.exp(-8 * t), -0.1 * np.exp(-8 * t), -0.1 * np.exp(-5 * t)])
    u = np.column_stack([0.1 * np.sin(t), 300 + 0 * t, 350 + 10 * t, 380 + 0 * t])
    w = np.column_stack([0 * t, 1e-3 * np.sin(9 * t), 1e-5 * t, -1e-3 + 0 * t])
    if tail:
        k = int(0.9 * n)
        w[k:, 1] = 0.2 * (-1) ** np.arange(n - k)
        u[k:, 1] = 1300 * (-1) ** np.arange(n - k)
        x[k:, 4] = 0.4 * (-1) ** np.arange(n - k)
    return SimpleNamespace(t=t, x=x, u=u, u_actual=u * [1, 1, 1, 0.6], w=w,
                           abscissa=-1 - 0.1 * t, stop=SimpleNamespace(kind="v_stop"),
                           t_stop=float(t[-1]), config=SimpleNamespace(eps=5e-3, hold=1e-3),
                           scenario=SimpleNamespace(name=name))


@pytest.fixture(scope="module")
def braking_runs():
    return {"SDRE0": _braking_run("SDRE0"), "SDRE1": _braking_run("SDRE1"),
            "SDRE+ISMC": _braking_run("SDRE+ISMC", tail=True)}


@pytest.mark.parametrize("make", [
    lambda r: brk_sim.states_figure(r),
    lambda r: brk_sim.slips_figure(r),
    lambda r: brk_sim.controls_figure(r),
    lambda r: brk_sim.sliding_figure(r["SDRE+ISMC"]),
    lambda r: brk_sim.states_figure(r, "Fig. 3.6: first four states, coupled Ds"),
    lambda r: brk_sim.sliding_figure(r["SDRE+ISMC"], "Fig. 3.8: sliding variables, coupled"),
    lambda r: brk_sim.layer_radius_figure(r["SDRE+ISMC"], np.linspace(0.5, 3, len(r["SDRE0"].t))),
    lambda r: brk_sim.abscissa_figure({"chord": r["SDRE0"], "secant": r["SDRE1"]}, 13.725),
], ids=["states", "slips", "controls", "sliding", "states_coupled", "sliding_coupled",
        "layer_radius", "abscissa"])
def test_braking_simulation_figures(braking_runs, make):
    assert_readable(make(braking_runs))


def test_the_sliding_figure_names_w_and_does_not_clip(braking_runs):
    run = braking_runs["SDRE+ISMC"]
    fig = brk_sim.sliding_figure(run)
    try:
        assert "(D_sG_1)^T" in fig.get_suptitle()
        for ax in fig.axes[:4]:
            lo, hi = ax.get_ylim()
            k = fig.axes.index(ax)
            assert lo <= run.w[:, k].min() and run.w[:, k].max() <= hi
    finally:
        plt.close(fig)


def test_the_body_text_numbering_is_noted(braking_runs):
    fig = brk_sim.controls_figure(braking_runs)
    try:
        assert "body text calls it Fig. 3.4" in fig.get_suptitle()
    finally:
        plt.close(fig)


# --- chapter-3 proof figures ----------------------------------------------------------

def _certificate(force: str, counterexamples: int):
    box = SimpleNamespace(lows=(0.0, 0.5), highs=(0.5, 35.0))
    box2 = SimpleNamespace(lows=(0.5, 0.5), highs=(1.0, 35.0))
    root = SimpleNamespace(mid=0.15, speed=13.7)
    sc = SimpleNamespace(proved_boxes=[(box, 1), (box2, -1)], undecided=[box])
    cx = [SimpleNamespace(roots=[root], state={"V_x": 13.7})] * counterexamples
    return SimpleNamespace(slope=SimpleNamespace(certificate=sc, roots=[root]),
                           counterexamples=cx, fraction=0.99, sdc_force=force,
                           friction="lambda_v")


def test_envelope_figure():
    assert_readable(brk.envelope_figure(_certificate("chord", 2), _certificate("secant", 0)))


def test_friction_figure():
    assert_readable(brk.friction_figure("lambda_v"))


def test_margins_figure():
    v = np.linspace(1, 35, 20)
    assert_readable(brk.margins_figure({"V_x": v, "chord": 1 / v, "secant": 2 / v}, 13.725))


def test_margin_map_figure_uses_the_whole_colour_range():
    speeds, slips = np.linspace(1, 35, 12), np.linspace(0, 0.3, 13)
    alpha = np.outer(np.linspace(0.0, 0.02, 13), np.ones(12))
    alpha[:, speeds > 26] = -0.15
    mm = SimpleNamespace(speeds=speeds, slips=slips, alpha=alpha, sdc_force="chord")
    fig = brk.margin_map_figure(mm, roots=0.15 + 0 * speeds, v_crit=26.05)
    norm = fig.axes[0].collections[0].norm
    assert norm.vmin <= -0.15 and norm.vmax >= 0.02
    assert_readable(fig)


# --- synthetic chapter-4 runs ---------------------------------------------------------

def _yaw_run(scheme: str, faults=None, n: int = 300):
    faults = (Fault(4, 2.5),) if faults is None else faults
    t = np.linspace(0, 10, n)
    z = np.zeros((n, len(STATE_NAMES)))
    z[:, 0] = 30 - 0.5 * t
    z[:, 1] = -0.3 * np.sin(t / 3)
    z[:, 2] = 0.5 * np.sin(t)
    z[:, 3:7] = 100 - t[:, None]
    z[:, 7] = 0.5 * np.sin(t)
    signals = {name: 0.1 * np.sin(t + k) for k, name in enumerate(SIGNALS)}
    signals["sigma"] = np.where(t < 0.3, -2.2, 0.05 * np.sin(20 * t))
    for i in (1, 3):
        signals[f"T_cmd_{i}"] = 200 * np.sin(t)
    for i in (2, 4):
        signals[f"T_cmd_{i}"] = -200 * np.sin(t)
    signals["r_4"] = np.where(t > 2.5, -np.exp(-(t - 2.5)), 0.0)
    scenario = YawScenario("case", tuple(faults))
    alarms = {f.wheel: f.time + 0.007 for f in faults}
    return YawRun(t, z, signals, np.ones((n, 4), bool), SimpleNamespace(scheme=scheme),
                  scenario, alarms, (), None, 0)


@pytest.fixture(scope="module")
def yaw_pair():
    return _yaw_run("RSMC"), _yaw_run("SMC")


@pytest.mark.parametrize("make", [
    lambda R, S: yaw.fig_4_1_vehicle(),
    lambda R, S: yaw.fig_4_2(R, S, 0.3678),
    lambda R, S: yaw.fig_4_3(R, S),
    lambda R, S: yaw.fig_4_4_residuals(R, S),
    lambda R, S: yaw.fig_4_4_torques(R, S),
    lambda R, S: yaw.fig_4_5(R, S),
    lambda R, S: yaw.fig_beta_linear(R, 0.9 * R.beta, 0.3678, "printed"),
    lambda R, S: yaw.fig_multi_fault({
        "two": (_yaw_run("RSMC", (Fault(4, 2.5), Fault(3, 3.5))),
                _yaw_run("SMC", (Fault(4, 2.5), Fault(3, 3.5)))),
        "three": (_yaw_run("RSMC", (Fault(4, 2.5), Fault(3, 2.5), Fault(2, 2.5))), None)},
        0.3678),
    lambda R, S: yaw.fig_gain_zero_set(np.linspace(-0.3, 0.3, 61),
                                       np.outer(np.sin(np.linspace(-3, 3, 61)), [1, -1, 1, -1]),
                                       0.12, "percent_degree"),
    lambda R, S: yaw.fig_beta_bound({"printed": (R.t, R.beta), "physical": (R.t, 1.04 * R.beta)},
                                    {"printed": 0.3678, "physical": 0.3835}),
], ids=["4_1", "4_2", "4_3", "4_4ab", "4_4cd", "4_5", "beta_linear", "multi_fault",
        "gain_zero_set", "beta_bound"])
def test_yaw_figures(yaw_pair, make):
    assert_readable(make(*yaw_pair))


def test_coinciding_torques_are_said_to_coincide(yaw_pair):
    fig = yaw.fig_4_4_torques(*yaw_pair)
    try:
        texts = {t.get_text() for ax in fig.axes if ax.get_legend()
                 for t in ax.get_legend().get_texts()}
        assert any(t.startswith("T1 and T3 coincide") for t in texts)
        assert any(t.startswith("T2 and T4 coincide") for t in texts)
    finally:
        plt.close(fig)


def test_fig_4_5_is_not_clipped(yaw_pair):
    R, S = yaw_pair
    fig = yaw.fig_4_5(R, S)
    try:
        lo, hi = fig.axes[0].get_ylim()
        assert lo <= R.signals["sigma"].min() and R.signals["sigma"].max() <= hi
    finally:
        plt.close(fig)


def test_calibration_and_sensitivity_figures():
    rows = [SimpleNamespace(rho=r, V_RSMC=24 + r / 10, V_SMC=16 + r / 5, alarm_RSMC=2.507)
            for r in (2.0, 5.0, 7.0)]
    study = SimpleNamespace(rows=rows, disturbance=SimpleNamespace(triangle=2.0), current=7.0)
    assert_readable(yaw.fig_calibration(study))
    table = [SimpleNamespace(label="defaults", statuses={"C4.sim.speed": "differs",
                                                        "C4.sim.detect": "reproduced"})]
    assert_readable(yaw.fig_sensitivity(table, ["C4.sim.speed", "C4.sim.detect"]))
