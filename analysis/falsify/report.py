r"""What a campaign writes: ``campaign.json``, ``report.md``, figures, the scenario file.

* ``campaign.json``: :meth:`analysis.falsify.campaign.CampaignResult.as_dict`;
* ``report.md``: the requirement, the space, per search the runs, the lowest robustness
  and where, the counterexample (with its replay) or the Clopper–Pearson bound;
* ``figures/convergence.png``: the lowest robustness so far against runs, CMA-ES and
  random;
* ``figures/map_<cell>.png``: robustness over two parameters of a cell (the sampled
  points of both searches, coloured by robustness: samples, not a grid);
* ``figures/best_run.png``: the replayed signals of the requirement along the best run
  (the counterexample, else the lowest-robustness run), with the constants the formula
  compares them with;
* ``counterexample.toml``: a scenario file for ``workbench falsify --replay``.

Robustness is printed to 4 significant digits: the batched and the replayed runs agree
far closer than that (:data:`analysis.falsify.campaign.MARGIN`), so the printed digits
are the same on every machine.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from vehicle_workbench.analysis.falsify.campaign import CampaignResult, Replay
from vehicle_workbench.analysis.falsify.requirements import scenario_text
from vehicle_workbench.analysis.falsify.stl import Requirement
from vehicle_workbench.proofs.infra.safe_io import atomic_write_text

__all__ = ["write_outputs", "markdown", "fmt"]


def fmt(x) -> str:
    """A robustness or bound to 4 significant digits ('n/a' for None)."""
    if x is None or (isinstance(x, float) and math.isinf(x)):
        return "n/a"
    return f"{float(x):.4g}"


def _point(d: dict | None) -> str:
    if d is None:
        return "n/a"
    return ", ".join(
        f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}" for k, v in d.items()
    )


def markdown(result: CampaignResult, figures: list[str]) -> str:
    """The campaign's report."""
    d = result.as_dict()
    lines = [
        f"# Falsification of `{result.requirement}` on the {result.system} loop",
        "",
        f"Requirement: `{result.formula}` (discrete time on the runs' recording grid; "
        f"an excursion between two samples is not seen).",
        "",
        f"Space: {len(result.space.cells)} cells ({', '.join(d['cells'])}); "
        f"budget {result.budget} runs per search; seed {result.seed}.",
        "",
    ]
    ce = result.counterexample
    if ce is not None:
        lines += [
            "## Verdict: **falsified**",
            "",
            f"A counterexample holds on replay ({ce['replay_integrator']}): robustness "
            f"{fmt(ce['replayed_robustness'])} (batched {fmt(ce['batch_robustness'])}, "
            f"rtamt {fmt(ce['rtamt_robustness'])}; kept below -{ce['margin']:g}).",
            "",
            f"Scenario: {_point(ce['scenario'])}. It is written to `counterexample.toml`; "
            f"`workbench falsify --replay counterexample.toml` re-runs it.",
            "",
        ]
    else:
        lines += [
            "## Verdict: **not falsified** (sampled evidence, not a proof)",
            "",
            f"{d['runs']} runs; lowest robustness {fmt(d['lowest_robustness'])} at "
            f"{_point(d['lowest_at'])}.",
            "",
        ]
        if d["violation_probability_bound"] is not None:
            lines += [
                f"Uniform random runs: {d['random_runs']}, violations "
                f"{d['random_violations']}: the probability of a violation under the "
                f"uniform distribution of the space is at most "
                f"{fmt(d['violation_probability_bound'])} at "
                f"{100 * d['bound_confidence']:g} % (Clopper-Pearson).",
                "",
            ]
    lines += [
        "## Searches",
        "",
        "| search | runs | batches | lowest robustness | runs to falsify | unconfirmed | stops |",
        "|---|---|---|---|---|---|---|",
    ]
    for s in d["searches"].values():
        lines.append(
            f"| {s['search']} | {s['runs']} | {s['batches']} | "
            f"{fmt(s['lowest_robustness'])} | {s['runs_to_falsify'] or '-'} | "
            f"{len(s['unconfirmed'])} | "
            f"{', '.join(f'{k} {v}' for k, v in s['stops'].items())} |"
        )
    lines.append("")
    for f in figures:
        lines += [f"![{Path(f).stem}](figures/{Path(f).name})", ""]
    return "\n".join(lines)


def _convergence(result: CampaignResult, path: Path) -> None:
    from vehicle_workbench.analysis.figure_style import figure, hline, legend

    fig, ax = figure(1, 1, figsize=(6, 3.2))
    ax = ax[0, 0]
    for name, s in result.searches.items():
        if s.history:
            n, r = np.array([h[0] for h in s.history]), np.array([h[1] for h in s.history])
            ax.step(n, np.minimum.accumulate(r), where="post", label=f"{name}: lowest so far")
    hline(ax, 0.0, "robustness 0 (violation below)")
    ax.set_xlabel("runs")
    ax.set_ylabel("robustness")
    ax.set_title(f"{result.requirement}: CMA-ES against uniform random")
    legend(ax)
    fig.savefig(path)
    import matplotlib.pyplot as plt

    plt.close(fig)


def _maps(result: CampaignResult, folder: Path) -> list[Path]:
    from vehicle_workbench.analysis.figure_style import figure

    out = []
    for cell in result.space.cells:
        if cell.dim < 2:
            continue
        a, b = cell.parameters[0], cell.parameters[1]
        pts = [
            (h[2].values[a.name], h[2].values[b.name], h[1])
            for s in result.searches.values()
            for h in s.history
            if h[2].cell == cell.name
        ]
        if len(pts) < 3:
            continue
        x, y, r = (np.array(v) for v in zip(*pts))
        fig, ax = figure(1, 1, figsize=(5, 3.6))
        ax = ax[0, 0]
        lim = max(abs(float(r.min())), abs(float(r.max())), 1e-12)
        sc = ax.scatter(x, y, c=r, cmap="RdBu", vmin=-lim, vmax=lim, s=14)
        fig.colorbar(sc, ax=ax, label="robustness (red: violated)")
        ax.set_xlabel(a.name)
        ax.set_ylabel(b.name)
        ax.set_title(f"{cell.name}: {len(pts)} sampled runs")
        path = folder / f"map_{cell.name.replace('+', '_')}.png"
        fig.savefig(path)
        import matplotlib.pyplot as plt

        plt.close(fig)
        out.append(path)
        if len(out) >= 4:
            break
    return out


def _constants(node, out: list) -> None:
    kind = type(node).__name__
    if kind == "Constant":
        out.append(float(node.val))
    for c in getattr(node, "children", []):
        _constants(c, out)


def _best_run(req: Requirement, replay: Replay, period: float, title: str, path: Path) -> None:
    from vehicle_workbench.analysis.figure_style import figure, hline, legend

    fig, ax = figure(1, 1, figsize=(6, 3.2))
    ax = ax[0, 0]
    for name in req.signals:
        v = np.asarray(replay.signals[name])
        ax.plot(np.arange(v.size) * period, v, label=name)
    consts: list[float] = []
    _constants(req._ast, consts)
    if "abs(" in req.formula:  # |s| <= c: both edges of the band
        consts += [-c for c in consts]
    for c in sorted(set(consts))[:4]:
        hline(ax, c, f"{c:g} (in the formula)")
    ax.set_xlabel("t (s)")
    ax.set_title(title)
    legend(ax)
    fig.savefig(path)
    import matplotlib.pyplot as plt

    plt.close(fig)


def write_outputs(
    result: CampaignResult,
    req: Requirement,
    system,
    folder: Path,
    *,
    figures: bool = True,
    scheme: str | None = None,
) -> dict[str, Path]:
    """Write the campaign's files into ``folder``; return them by kind."""
    folder.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}
    figs: list[Path] = []
    if figures:
        fdir = folder / "figures"
        fdir.mkdir(exist_ok=True)
        _convergence(result, fdir / "convergence.png")
        figs.append(fdir / "convergence.png")
        figs += _maps(result, fdir)
        ce = result.counterexample
        point = result.counterexample_point or result.lowest[1]
        if point is not None:
            # the campaign's replay of its counterexample, else the lowest run's, replayed
            rep = result.counterexample_replay if ce else None
            rep = system.replay(point) if rep is None else rep
            rho = req.cross_check(rep.signals)
            kind = "counterexample" if ce else "lowest-robustness run"
            _best_run(
                req,
                rep,
                system.period,
                f"{kind} (replayed): robustness {fmt(rho)}",
                fdir / "best_run.png",
            )
            figs.append(fdir / "best_run.png")
    d = result.as_dict()
    atomic_write_text(folder / "campaign.json", json.dumps(d, indent=1, sort_keys=True) + "\n")
    written["json"] = folder / "campaign.json"
    atomic_write_text(folder / "report.md", markdown(result, [str(f) for f in figs]))
    written["report"] = folder / "report.md"
    if result.counterexample is not None:
        text = scenario_text(
            result.system,
            scheme,
            system.horizon,
            result.requirement,
            result.formula,
            result.counterexample["scenario"],
            "a counterexample found by workbench falsify; re-run it with\n"
            "workbench falsify --replay THIS_FILE",
        )
        atomic_write_text(folder / "counterexample.toml", text)
        written["scenario"] = folder / "counterexample.toml"
    for f in figs:
        written[f.stem] = f
    return written
