r"""Figures of the chapter-3 simulation, laid out like the seed's Figs. 3.2-3.9.

Each function takes ``{case: BrakingRun}`` (or one SDRE+ISMC run) and returns a
matplotlib figure: the first four states, the three slip errors, the four sliding
variables :math:`w = (D_sG_1)^T\sigma` with the boundary layer, and the four controls
(Trl as the *actual* torque for the uncertain plant, as the seed plots it).

**Figure numbers.**  The titles follow the seed's *captions* (3.2 states, 3.3 slips,
3.4 sliding variables, 3.5 controls; 3.6-3.9 the same for the coupled :math:`D_s`).  The
seed's body text of §3.3.3 numbers the decoupled set one lower ("Figs. 3.1-3.4": its
"Fig. 3.3" is the sliding variables, its "Fig. 3.4" the controls); for 3.6-3.9 body
and captions agree.  :data:`BODY_NUMBER` maps caption to body-text numbers.

Where the SDRE+ISMC run leaves its boundary layer (the chattering tail at low speed,
:func:`analysis.braking.sim_runs.first_exit`), the tail is shaded and the scale is not
cut: the sliding variables are drawn on a symmetric-log axis, linear within the layer,
and the slips and controls get zoom panels of their own on the time before the exit
(:func:`analysis.figure_style.transient_zoom`).

**Captions.**  Next to each figure function is a caption function of the same inputs
(``slips_caption(runs)`` for ``slips_figure(runs)``, ...): one to three sentences on what
to see in the figure, every number computed from the runs the figure draws, every word
("settles", "holds", "chatters", "leaves") decided by those numbers.  The report
(:mod:`analysis.checks.c3_sim`) and the notebooks print the same text.
"""
from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from vehicle_workbench.analysis.braking.sim_runs import CRITERIA
from vehicle_workbench.analysis.figure_style import (
    figure,
    figure_legend,
    legend,
    mosaic,
    pm_lines,
    symlog_y,
    tail_span,
    transient_zoom,
)
from vehicle_workbench.analysis.figure_style import hline as _hline
from vehicle_workbench.analysis.figure_style import vline as _vline
from vehicle_workbench.sim.braking.run import BrakingRun

__all__ = ["states_figure", "slips_figure", "sliding_figure", "controls_figure",
           "states_caption", "slips_caption", "sliding_caption", "controls_caption",
           "zoom_end", "layer_radius_figure", "abscissa_figure", "COLOURS", "STYLES",
           "BODY_NUMBER", "ZOOM_GAP", "CHATTER"]

COLOURS = {"SDRE0": "k", "SDRE1": "tab:red", "SDRE+ISMC": "tab:blue"}
#: line style per case: SDRE0 and SDRE+ISMC nearly coincide, so they differ in dash too
STYLES = {"SDRE0": "-", "SDRE1": "--", "SDRE+ISMC": "-."}
#: seed caption number -> the number the body text of §3.3.3 uses for the same figure
BODY_NUMBER: Mapping[str, str] = {"3.2": "3.1", "3.3": "3.2", "3.4": "3.3", "3.5": "3.4",
                                  "3.6": "3.6", "3.7": "3.7", "3.8": "3.8", "3.9": "3.9"}
_STATE_LABELS = (r"$V_x$ [m/s]", r"$V_y$ [m/s]", r"$\gamma$ [rad/s]", r"$\delta$ [rad]")
_SLIP_LABELS = (r"$e_5 = \lambda_f - \lambda^*$ [-]", r"$e_6 = \lambda_{rr} - \lambda^*$ [-]",
                r"$e_7 = \lambda_{rl} - \lambda^*$ [-]")
#: units of w = (Ds G1)^T sigma: sigma_1 in rad times 1/tau; slips times R_w/(J_w V_x)
_W_UNITS = ("[rad/s]", "[1/(N m s)]", "[1/(N m s)]", "[1/(N m s)]")
_INPUT_LABELS = (r"$\delta_S$ [rad]", r"$T_f$ [N m]", r"$T_{rr}$ [N m]",
                 r"$T_{rl}$ (actual torque) [N m]")
_ZOOM_LABELS = (r"$\delta_S$ [rad]", r"$T_f$ [N m]", r"$T_{rr}$ [N m]", r"$T_{rl}$ (actual) [N m]")
#: the zoom panels end this long (s) before the SDRE+ISMC exit: the last ticks before it
#: already chatter
ZOOM_GAP = 0.02
#: a signal *chatters* when at least this share of its successive tick increments
#: change sign (a tick-to-tick oscillation; a smooth transient has a few per cent)
CHATTER = 0.5
#: slip error -> (wheel, input column of its brake torque)
_WHEELS = (("front", 1), ("rear-right", 2), ("rear-left", 3))


def _title(title: str) -> str:
    """Add the body-text number when the seed's text numbers the figure differently."""
    for caption, body in BODY_NUMBER.items():
        if title.startswith(f"Fig. {caption}") and body != caption:
            return f"{title} (seed caption {caption}; the body text calls it Fig. {body})"
    return title


def _first_exit(run: BrakingRun) -> int | None:
    out = np.linalg.norm(run.w, axis=1) > run.config.eps
    return int(np.argmax(out)) if out.any() else None


def _ismc(runs) -> BrakingRun | None:
    """The SDRE+ISMC run of ``runs`` (a mapping of cases or that one run), if it has ticks."""
    run = runs.get("SDRE+ISMC") if isinstance(runs, Mapping) else runs
    return run if run is not None and len(run.t) else None


def _exit_time(runs) -> float | None:
    """When the SDRE+ISMC run first leaves its boundary layer (None: it never does)."""
    run = _ismc(runs)
    k = None if run is None else _first_exit(run)
    return None if k is None else float(run.t[k])


def zoom_end(runs) -> float | None:
    """The end of the zoom panels: :data:`ZOOM_GAP` before the SDRE+ISMC run leaves its
    boundary layer; ``None`` when it never does (or leaves before any other tick).

    Parameters
    ----------
    runs : dict of str to BrakingRun
        The cases of a figure (or the SDRE+ISMC run alone).

    Returns
    -------
    float or None
        The window's end ``t_exit - ZOOM_GAP`` (s).
    """
    t_exit = _exit_time(runs)
    if t_exit is None:
        return None
    t0 = min(float(r.t[0]) for r in (runs.values() if isinstance(runs, Mapping) else [runs])
             if len(r.t))
    return t_exit - ZOOM_GAP if t_exit - ZOOM_GAP > t0 else None


def _mark_tail(ax, runs) -> float | None:
    """Shade the SDRE+ISMC tail after it first leaves the boundary layer; its start."""
    run = _ismc(runs)
    t_exit = _exit_time(runs)
    if run is None or t_exit is None:
        return None
    tail_span(ax, t_exit, run.t[-1], f"SDRE+ISMC outside its layer (t ≥ {t_exit:.3f} s)")
    return t_exit


# --- what the captions say: measured on the runs the figures draw ----------------------

def _f(value: float, digits: int | str = 2) -> str:
    """A number of a caption to ``digits`` significant digits, with a true minus sign.

    Two digits by default: the captions describe the nominal run, and a simulated number
    keeps about two digits across the perturbation family (other BLAS kernels, another
    CARE backend, a finer integration: :mod:`analysis.ledger.perturbation`); one for a
    chattering tail.

    >>> _f(2.7024), _f(-709.3), _f(1186.0, 1), _f(0.0153)
    ('2.7', '−710', '1000', '0.015')
    """
    if isinstance(digits, str):  # an explicit format (kept for the callers' fixed specs)
        return format(value, digits).replace("-", "\u2212")
    if not math.isfinite(value) or value == 0:
        return format(value, "g").replace("-", "\u2212")
    rounded = round(value, digits - 1 - math.floor(math.log10(abs(value))))
    return format(rounded, "g" if abs(rounded) < 1e6 else ".2e").replace("-", "\u2212")


def _share(value: float) -> str:
    """A share as a caption writes it: ``0.6`` -> ``60 %``."""
    return f"{100 * value:.0f} %"


def _span(values) -> str:
    """``1.5 to 3`` (or ``2`` when all are equal at three digits)."""
    lo, hi = _f(min(values)), _f(max(values))
    return lo if lo == hi else f"{lo} to {hi}"


def _names(items) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    items = list(items)
    return ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else "".join(items)


def _coupling(runs) -> str:
    """`` (SDRE+ISMC with the coupled D_s, c = 0.5)`` when its sliding matrix is coupled."""
    run = _ismc(runs)
    c = 0.0 if run is None else float(run.config.ds_coupling)
    return f" (SDRE+ISMC with the coupled D_s, c = {c:g})" if c else ""


def _end(run: BrakingRun) -> str:
    """How a run ends: ``it stops (v_stop) at 2.717 s`` or ``the run ends in blown_up ...``."""
    if run.stop.ok:
        return f"it stops ({run.stop.kind}) at {_f(run.t_stop)} s"
    return f"the run ends in {run.stop.kind} at {_f(run.t_stop)} s"


def _chatters(values: np.ndarray) -> bool:
    """At least :data:`CHATTER` of the successive tick increments change sign."""
    step = np.sign(np.diff(np.asarray(values, dtype=float)))
    return step.size > 1 and float(np.mean(step[1:] != step[:-1])) >= CHATTER


def _window(run: BrakingRun, t_end: float | None) -> int:
    """The number of ticks of ``run`` before ``t_end`` (all of them for ``None``)."""
    return len(run.t) if t_end is None else int(np.searchsorted(run.t, t_end))


def _settle_time(t: np.ndarray, e: np.ndarray) -> float | None:
    """The first tick from which ``|e|`` stays within CRITERIA['settle'] of ``|e(0)|`` to
    the end of ``e``; ``None`` when the last tick is outside (a NaN is outside)."""
    tol = CRITERIA["settle"] * abs(float(e[0]))
    out = np.nonzero(~(np.abs(e) <= tol))[0]
    if not out.size:
        return float(t[0])
    return None if out[-1] + 1 >= len(e) else float(t[out[-1] + 1])


def _applied_share(run: BrakingRun, column: int, n: int | None = None) -> float | None:
    """The median share of the commanded input ``column`` the plant received (over the
    first ``n`` ticks), or ``None`` when it received the command."""
    u, ua = run.u[:n, column], run.u_actual[:n, column]
    ok = np.isfinite(u) & np.isfinite(ua) & (np.abs(u) > 1e-9)
    if not ok.any():
        return None
    share = float(np.median(ua[ok] / u[ok]))
    return None if abs(share - 1.0) < 1e-3 else share


def _zoom_words(t_end: float | None, where: str) -> str:
    """The caption's words for the zoom panels (empty without them)."""
    if t_end is None:
        return ""
    return (f"; {where}: the same on t < {_f(t_end)} s, inside the SDRE+ISMC boundary layer, "
            f"at their own scale")


def _plot_cases(ax, runs, values) -> None:
    for case, run in runs.items():
        ends = f"{case} ({run.stop.kind} at {run.t_stop:.3f} s)"
        ax.plot(run.t, values(run), color=COLOURS[case], ls=STYLES[case], lw=0.9, label=ends)


def states_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.2: first four states"):
    """V_x, V_y, gamma, delta of the three cases."""
    fig, axes = figure(2, 2, figsize=(10, 5.6))
    fig.suptitle(_title(title), fontsize=10)
    for k, ax in enumerate(axes.flat):
        _plot_cases(ax, runs, lambda r, k=k: r.x[:, k])
        ax.set_ylabel(_STATE_LABELS[k])
        ax.set_xlabel("t [s]")
    legend(axes[0, 0])
    return fig


def states_caption(runs: dict[str, BrakingRun]) -> str:
    """What :func:`states_figure` shows, with its numbers: how each run ends and which
    case has the largest lateral motion (peak ``|V_y|``, ``|gamma|``, ``|delta|``).

    Parameters
    ----------
    runs : dict of str to BrakingRun
        The cases of the figure.

    Returns
    -------
    str
        Two or three sentences of markdown, no line breaks.
    """
    cases = list(runs)
    text = f"First four states V_x, V_y, γ, δ of {_names(cases)}{_coupling(runs)}."
    starts = {round(float(r.x[0, 0]), 9) for r in runs.values() if len(r.t)}
    start = f"From V_x = {_f(starts.pop())} m/s" if len(starts) == 1 else "From their starts"
    kinds = {r.stop.kind for r in runs.values()}
    if kinds == {"v_stop"}:
        speeds = {float(r.config.v_stop) for r in runs.values()}
        below = f" below V_x = {speeds.pop():g} m/s" if len(speeds) == 1 else ""
        text += (f" {start} every run brakes{below} (v_stop): "
                 + _names(f"{c} at {_f(r.t_stop)} s" for c, r in runs.items()) + ".")
    else:
        text += (f" {start} the runs end: "
                 + "; ".join(f"{c} {r.stop.kind} at {_f(r.t_stop)} s" for c, r in runs.items())
                 + ".")
    units = (("V_y", "m/s"), ("γ", "rad/s"), ("δ", "rad"))
    peak = {c: [float(np.nanmax(np.abs(r.x[:, 1 + j]))) if len(r.t) else float("nan")
                for j in range(3)] for c, r in runs.items()}
    tops = [max(cases, key=lambda c, j=j: np.nan_to_num(peak[c][j], nan=-1.0))
            for j in range(3)]
    if len(cases) > 1 and len(set(tops)) == 1:
        top = tops[0]
        ratios = [peak[top][j] / peak[o][j] if peak[o][j] > 0 else float("inf")
                  for j in range(3) for o in cases if o != top]
        text += (f" {top} has the largest lateral motion: peak "
                 + ", ".join(f"|{n}| = {_f(peak[top][j])} {u}" for j, (n, u) in enumerate(units))
                 + f", {_span(ratios)} times the other runs' peaks.")
    elif len(cases) > 1:
        text += (" The largest lateral peaks: "
                 + ", ".join(f"|{n}| = {_f(peak[tops[j]][j])} {u} ({tops[j]})"
                             for j, (n, u) in enumerate(units)) + ".")
    return text


def slips_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.3: slip errors"):
    """e5, e6, e7 = lambda - lambda* of the three cases.

    Top row: the whole runs; bottom row (when the SDRE+ISMC run leaves its layer): the
    same lines on ``t <`` :func:`zoom_end`, at their own scale."""
    t_end = zoom_end(runs)
    rows = 1 if t_end is None else 2
    fig, axes = figure(rows, 3, figsize=(11, 0.6 + 3.0 * rows))
    fig.suptitle(_title(title), fontsize=10)
    for k, ax in enumerate(axes[0]):
        _plot_cases(ax, runs, lambda r, k=k: r.x[:, 4 + k])
        _hline(ax, 0.0, r"target $\lambda = \lambda^* = 0.15$", lw=0.6)
        ax.set_ylabel(_SLIP_LABELS[k])
        ax.set_xlabel("t [s]")
        _mark_tail(ax, runs)
        if t_end is not None:
            transient_zoom(ax, axes[1, k], t_end, _SLIP_LABELS[k].split(" =")[0] + "$ [-]",
                           "inside the layer")
    figure_legend(fig, *axes[0], ncol=3)
    return fig


def _slip_phrase(case: str, run: BrakingRun, n: int, t_end: float | None) -> str:
    """What one case's slips do over its first ``n`` ticks (those before ``t_end``, when
    given), for :func:`slips_caption`."""
    t, e = run.t[:n], run.x[:n, 4:7]
    head = case + (f", up to t = {_f(t_end)} s," if t_end is not None else "")
    if not run.stop.ok:
        head += f" (its run ends in {run.stop.kind} at {_f(run.t_stop)} s)"
    if n == 0:
        return head + " has no tick"
    settled: dict[int, float] = {}
    held, loose, brakes = [], {}, []
    for j in range(3):
        ts = _settle_time(t, e[:, j])
        if ts is not None:
            settled[j] = ts
            continue
        late = e[n // 2:, j]
        mean = float(np.nanmean(late))
        if float(np.nanmax(np.abs(late - mean))) <= 0.5 * abs(mean):
            held.append(f"holds e{5 + j} near {_f(mean)}")
        else:
            loose[j] = float(np.nanmax(np.abs(late)))
        wheel, column = _WHEELS[j]
        share = _applied_share(run, column, n)
        if share is not None:
            brakes.append(f"its {wheel} brake applies {_share(share)} of the commanded torque")
    parts = []
    if settled:
        which = ("every slip" if len(settled) == 3
                 else _names(f"e{5 + j}" for j in sorted(settled)))
        parts.append(f"settles {which} by t = {_f(max(settled.values()))} s")
    other = list(held)
    if loose:
        span = "the window" if t_end is not None else "its run"
        other.append(f"leaves {_names(f'e{5 + j}' for j in loose)} unsettled (up to |e| = "
                     f"{_names(_f(v) for v in loose.values())} over the second half of {span})")
    text = head + " " + " but ".join([*parts, *([_names(other)] if other else [])])
    return text + (f" while {_names(brakes)}" if brakes else "")


def slips_caption(runs: dict[str, BrakingRun]) -> str:
    """What :func:`slips_figure` shows, with its numbers: when each case's slips settle
    (within CRITERIA['settle'] of their initial error; SDRE+ISMC on the zoom window, inside
    its layer) or where they are held, and the SDRE+ISMC tail.

    Parameters
    ----------
    runs : dict of str to BrakingRun
        The cases of the figure.

    Returns
    -------
    str
        Two or three sentences of markdown, no line breaks.
    """
    t_end, t_exit, ismc = zoom_end(runs), _exit_time(runs), _ismc(runs)
    text = (f"Slip errors e5–e7 = λ − λ* of {_names(runs)}{_coupling(runs)}"
            + (f"{_zoom_words(t_end, 'bottom row')}." if t_end is not None
               else " over the whole runs."))
    phrases = [_slip_phrase(case, run, _window(run, t_end), t_end) if run is ismc
               else _slip_phrase(case, run, len(run.t), None) for case, run in runs.items()]
    text += (f" Within {_share(CRITERIA['settle'])} of the initial slip error: "
             + "; ".join(phrases) + ".")
    if ismc is not None and t_exit is not None:
        k = _first_exit(ismc)
        tail = ismc.x[k:, 4:7]
        verb = "chatter" if all(_chatters(tail[:, j]) for j in range(3)) else "swing"
        text += (f" SDRE+ISMC leaves its boundary layer at t = {_f(t_exit)} s (V_x = "
                 f"{_f(float(ismc.x[k, 0]))} m/s); its slips then {verb} up to |e| = "
                 f"{_f(float(np.nanmax(np.abs(tail))), 1)} until {_end(ismc)} (grey band).")
    elif ismc is not None:
        text += f" SDRE+ISMC stays in its boundary layer to the end: {_end(ismc)}."
    return text


def sliding_figure(run: BrakingRun, title: str = "Fig. 3.4: sliding variables (SDRE+ISMC)"):
    r"""The four components of :math:`w = (D_sG_1)^T\sigma` with :math:`\pm\varepsilon`
    (symmetric-log axis, linear within :math:`\pm\varepsilon`), and :math:`\|w\|/\varepsilon`."""
    eps = run.config.eps
    fig, axd = mosaic([["w1", "w2"], ["w3", "w4"], ["n", "n"]], figsize=(10, 7.6))
    fig.suptitle(_title(title) + r": $w = (D_sG_1)^T\sigma$, the switching variable of "
                 r"$u_1$ (not $\sigma$ itself)", fontsize=10)
    colour = COLOURS.get(run.scenario.name, "tab:blue")
    for k in range(4):
        ax = axd[f"w{k + 1}"]
        ax.plot(run.t, run.w[:, k], color=colour, lw=0.8, label=f"$w_{k + 1}$")
        pm_lines(ax, eps, rf"boundary layer $\pm\varepsilon = \pm${eps:g}")
        symlog_y(ax, eps, run.w[:, k])
        _mark_tail(ax, run)
        ax.set_ylabel(f"$w_{k + 1}$ {_W_UNITS[k]} (symlog)", fontsize=8)
        ax.set_xlabel("t [s]")
        legend(ax, loc="upper left")
    ax = axd["n"]
    # from the first tick on: sigma(0) = 0 exactly, which a log axis cannot show
    ax.semilogy(run.t[1:], np.linalg.norm(run.w[1:], axis=1) / eps, "k", lw=0.8,
                label=r"$\|w\|/\varepsilon$ (from $t = h$; $\sigma(0) = 0$)")
    _hline(ax, 1.0, r"layer edge $\|w\| = \varepsilon$", color="grey")
    _mark_tail(ax, run)
    ax.set_ylabel(r"$\|w\|/\varepsilon$ [-]")
    ax.set_xlabel("t [s]")
    legend(ax, loc="upper left")
    return fig


def sliding_caption(run: BrakingRun) -> str:
    """What :func:`sliding_figure` shows, with its numbers: how far inside its boundary
    layer ``w`` stays, when it leaves it and how far out it goes.

    Parameters
    ----------
    run : BrakingRun
        The SDRE+ISMC run of the figure.

    Returns
    -------
    str
        Two sentences of markdown, no line breaks.
    """
    eps = float(run.config.eps)
    text = (f"The four components of w = (D_s G_1)ᵀσ of the {run.scenario.name} run"
            f"{_coupling(run).replace(' (SDRE+ISMC with', ' (with')} against its boundary "
            f"layer ±ε = ±{eps:g} (symmetric-log axes, linear within ±ε), and ‖w‖/ε below.")
    ratio = np.linalg.norm(run.w, axis=1) / eps
    k = _first_exit(run)
    if k is None:
        most = float(np.nanmax(ratio)) if ratio.size else float("nan")
        return text + (f" ‖w‖ stays inside the layer for the whole run, at most {_f(most)} ε, "
                       f"until {_end(run)}.")
    big = int(np.argmax(np.abs(run.w[k])))
    exit_words = (f"until t = {_f(run.t[k])} s (V_x = {_f(float(run.x[k, 0]))} m/s), where "
                  f"it first exceeds ε (w{big + 1} the largest component, "
                  f"{_f(abs(float(run.w[k, big])) / eps)} ε)")
    inside = (f"‖w‖ stays inside the layer, at most {_f(float(ratio[:k].max()))} ε, "
              if k > 0 else "‖w‖ is outside the layer from the first tick ")
    verb = "chatters" if _chatters(ratio[k:]) else "rises"
    return text + (f" {inside}{exit_words}; after that it {verb} up to "
                   f"{_f(float(np.nanmax(ratio[k:])), 1)} ε until {_end(run)} (grey band), and "
                   f"{_share(float(np.mean(ratio <= 1)))} of the run's ticks are inside the "
                   f"layer.")


def controls_figure(runs: dict[str, BrakingRun], title: str = "Fig. 3.5: controls"):
    """delta_S, T_f, T_rr commanded; T_rl actual ((I + dG) u: 60 % for the uncertain plant).

    One row per input: the whole runs on the left and, when the SDRE+ISMC run leaves its
    layer, the same lines on ``t <`` :func:`zoom_end` on the right, at their own scale
    (without the tail: the four inputs in two rows)."""
    t_end = zoom_end(runs)
    if t_end is None:
        fig, grid = figure(2, 2, figsize=(10, 5.6))
        full, zooms = list(grid.flat), None
    else:
        fig, grid = figure(4, 2, figsize=(10, 10))
        full, zooms = list(grid[:, 0]), list(grid[:, 1])
    fig.suptitle(_title(title) + "; $T_{rl}$ as applied (60 % of the command for the "
                 "uncertain plant)", fontsize=10)
    for k, ax in enumerate(full):
        _plot_cases(ax, runs, lambda r, k=k: r.u_actual[:, k] if k == 3 else r.u[:, k])
        ax.set_ylabel(_INPUT_LABELS[k])
        ax.set_xlabel("t [s]")
        _mark_tail(ax, runs)
        if zooms is not None:
            transient_zoom(ax, zooms[k], t_end, _ZOOM_LABELS[k], "inside the layer")
    figure_legend(fig, *full)
    return fig


def _torques(run: BrakingRun, n: int | None = None) -> np.ndarray:
    """The torques the controls figure draws (T_f, T_rr commanded; T_rl applied)."""
    return np.column_stack([run.u[:n, 1], run.u[:n, 2], run.u_actual[:n, 3]])


def controls_caption(runs: dict[str, BrakingRun]) -> str:
    """What :func:`controls_figure` shows, with its numbers: which case steers hardest,
    the share of the rear-left command applied, the torques before the SDRE+ISMC exit
    and in its tail.

    Parameters
    ----------
    runs : dict of str to BrakingRun
        The cases of the figure.

    Returns
    -------
    str
        Two or three sentences of markdown, no line breaks.
    """
    cases = list(runs)
    t_end, t_exit, ismc = zoom_end(runs), _exit_time(runs), _ismc(runs)
    text = (f"Steering δ_S and brake torques T_f, T_rr as commanded and T_rl as applied, of "
            f"{_names(cases)}{_coupling(runs)}{_zoom_words(t_end, 'right column')}.")
    peak = {c: float(np.nanmax(np.abs(r.u[:, 0]))) if len(r.t) else float("nan")
            for c, r in runs.items()}
    top = max(cases, key=lambda c: np.nan_to_num(peak[c], nan=-1.0))
    steer = f"{top} steers hardest, up to |δ_S| = {_f(peak[top])} rad"
    if len(cases) > 1:
        steer += " against " + _names(f"{_f(peak[c])} rad ({c})" for c in cases if c != top)
    shares: dict[str, list[str]] = {}
    for c, r in runs.items():
        share = _applied_share(r, 3) if len(r.t) else None
        if share is not None:
            shares.setdefault(_share(share), []).append(c)
    applied = ("; the applied T_rl is " + "; ".join(f"{p} of the command for {_names(cs)}"
                                                    for p, cs in shares.items())
               if shares else "; every run applies the commanded T_rl")
    text += f" {steer}{applied}."
    before = [_torques(r, _window(r, t_end)) for r in runs.values()]
    before = np.concatenate([b for b in before if b.size] or [np.full((1, 3), np.nan)])
    lo, hi = float(np.nanmin(before)), float(np.nanmax(before))
    when = f"Before t = {_f(t_end)} s the" if t_end is not None else "The"
    text += f" {when} torques of every run are between {_f(lo)} and {_f(hi)} N m"
    if ismc is not None and t_exit is not None:
        tail = _torques(ismc)[_first_exit(ismc):]
        verb = "chatter" if all(_chatters(tail[:, j]) for j in range(3)) else "swing"
        text += (f"; after leaving its layer at t = {_f(t_exit)} s, SDRE+ISMC's torques {verb} "
                 f"between {_f(float(np.nanmin(tail)), 1)} and "
                 f"{_f(float(np.nanmax(tail)), 1)} N m until {_end(ismc)} (grey band).")
    elif ismc is not None:
        text += f"; SDRE+ISMC stays in its boundary layer to the end: {_end(ismc)}."
    else:
        text += "."
    return text


def layer_radius_figure(run: BrakingRun, radius: np.ndarray):
    r"""The spectral radius of the held boundary-layer map against :math:`\|w\|/\varepsilon`
    (:func:`analysis.braking.sim_runs.layer_radius`): above 1 the 1 kHz layer loop is unstable."""
    fig, axes = figure(1, 1, figsize=(8, 3.4))
    ax = axes[0, 0]
    ax.semilogy(run.t, radius, "k", lw=0.8, label="spectral radius of the held layer map")
    ax.semilogy(run.t[1:], np.linalg.norm(run.w[1:], axis=1) / run.config.eps,
                color="tab:blue", lw=0.6, label=r"$\|w\|/\varepsilon$ (from $t = h$)")
    _hline(ax, 1.0, "1 (contraction lost / layer edge)", color="grey")
    _mark_tail(ax, run)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("radius, $\\|w\\|/\\varepsilon$ [-]")
    ax.set_title("SDRE+ISMC: the sampled layer loop against the sliding variable", fontsize=9)
    legend(ax, loc="lower left")
    return fig


def abscissa_figure(runs: Mapping[str, BrakingRun], v_c: float):
    """Closed-loop stability margin −max Re eig(A − BK) along each run, against V_x.

    ``runs`` maps a label (e.g. the SDC force ``chord`` / ``secant``) to a run."""
    fig, axes = figure(1, 1, figsize=(8, 3.4))
    ax = axes[0, 0]
    for (label, run), ls in zip(runs.items(), ("-", "--", "-.", ":"), strict=False):
        ax.semilogy(run.x[:, 0], -run.abscissa, ls=ls,
                    label=f"{label}: $-\\max\\,$Re eig$(A - BK)$")
    _vline(ax, v_c, f"$V_c$ = {v_c:.3f} m/s (chord slopes vanish at $\\lambda^*$)", color="grey")
    ax.set_xlabel("$V_x$ [m/s]")
    ax.set_ylabel("stability margin [1/s]")
    ax.invert_xaxis()
    ax.set_title("SDRE0 closed loop along the run (time runs right to left)", fontsize=9)
    legend(ax)
    return fig
