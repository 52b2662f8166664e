r"""A falsification campaign: search a scenario space for a run that breaks a requirement.

:func:`run_campaign` runs the two searches of :mod:`analysis.falsify.search` in one
campaign, CMA-ES and the uniform random baseline, each up to ``budget`` runs, on a
:class:`System` (a closed loop that can simulate a batch of points and replay one).
Each search batch is cut into one chunk per worker and evaluated on the executor
(:func:`proofs.infra.parallel.local`: in process, local processes or a Dask cluster);
the chunks come back in order, and a run's result does not depend on the other runs of
its batch (the batched simulators are elementwise; a test holds it bit for bit), so the
campaign is the same with any number of workers.

The searches go in rounds: each round takes every running search's next batch and
evaluates them together (one batched simulation), then tells each search its own
results, so a search's sequence of batches is what it would be alone.  A search stops
at the first batch with a run of negative robustness that **holds**:
the run is replayed by :meth:`System.replay` (a second integrator at tight
tolerances) and kept only if the replayed robustness is below ``-margin``
(:data:`MARGIN`); its robustness is then also computed by rtamt's monitor, which must
agree with the workbench's (:meth:`analysis.falsify.stl.Requirement.cross_check`).
A negative run that does not hold on replay is recorded as ``unconfirmed`` and the
search goes on.

When nothing is found, the result says what was shown: the runs, the lowest
robustness and where, and the Clopper–Pearson upper bound on the probability of a
violation under the uniform distribution, from the random search's runs only (CMA-ES's
runs are not a sample of that distribution).

Examples
--------
>>> clopper_pearson_upper(0, 2995) < 1.001e-3
True
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from vehicle_workbench.analysis.falsify.search import CmaSearch, RandomSearch
from vehicle_workbench.analysis.falsify.space import Point, Space
from vehicle_workbench.analysis.falsify.stl import Requirement, parse_requirement
from vehicle_workbench.proofs.infra import parallel

__all__ = [
    "System",
    "Replay",
    "CampaignResult",
    "SearchResult",
    "run_campaign",
    "clopper_pearson_upper",
    "MARGIN",
    "CONFIDENCE",
    "evaluate",
]

#: a counterexample holds when its replayed robustness is below -MARGIN (the batched
#: simulators match the single-run ones to well within it: tests/sim/yaw/test_batch.py)
MARGIN = 1e-3
#: the confidence of the Clopper–Pearson bound
CONFIDENCE = 0.95


def clopper_pearson_upper(k: int, n: int, confidence: float = CONFIDENCE) -> float:
    r"""One-sided Clopper–Pearson upper bound on a probability from k successes in n trials.

    .. math:: p_{up} = B^{-1}(c;\ k + 1,\ n - k), \quad p_{up} = 1 - (1 - c)^{1/n}
              \text{ for } k = 0,

    B⁻¹ the beta quantile (scipy.stats.beta); 1 when k = n.
    """
    from scipy.stats import beta

    if n <= 0:
        return 1.0
    if k >= n:
        return 1.0
    return float(beta.ppf(confidence, k + 1, n - k))


@dataclass(frozen=True)
class Replay:
    """A run replayed by the single-run simulator: its signals on the grid and how."""

    signals: Mapping[str, np.ndarray]
    stop: str
    integrator: str
    extra: Mapping[str, Any] = field(default_factory=dict)


class System(Protocol):
    """A closed loop a campaign can search (see :mod:`analysis.yaw.falsify_loop`)."""

    name: str
    signals: tuple[str, ...]
    period: float
    horizon: float

    def space(self, spec: Mapping[str, Any]) -> Space: ...

    def traces(self, points: Sequence[Point]) -> tuple[dict[str, np.ndarray], list[str]]:
        """Batched runs: every signal as (B, n) on the grid, and each run's stop kind."""
        ...

    def replay(self, point: Point) -> Replay: ...


def evaluate(job) -> tuple[list[float], list[str]]:
    """Robustness and stop kind of every point of a chunk (the executor's work item)."""
    system, name, formula, points = job
    req = parse_requirement(
        name, formula, signals=system.signals, period=system.period, horizon=system.horizon
    )
    signals, stops = system.traces(points)
    return req.robustness(signals).tolist(), stops


@dataclass
class SearchResult:
    """What one search did: runs, the best point, the counterexample if one held."""

    search: str
    runs: int = 0
    batches: int = 0
    seconds: float = 0.0
    best: float = math.inf
    best_point: Point | None = None
    history: list = field(default_factory=list)  # (run index, robustness, point) per run
    counterexample: dict | None = None
    counterexample_point: Point | None = None
    runs_to_falsify: int | None = None
    unconfirmed: list = field(default_factory=list)
    stops: dict = field(default_factory=dict)
    #: the counterexample's replay (its signals, for the report's figure; not in the JSON)
    counterexample_replay: Replay | None = field(default=None, repr=False, compare=False)

    def as_dict(self) -> dict:
        return {
            "search": self.search,
            "runs": self.runs,
            "batches": self.batches,
            "lowest_robustness": None if math.isinf(self.best) else self.best,
            "lowest_at": None if self.best_point is None else self.best_point.as_dict(),
            "runs_to_falsify": self.runs_to_falsify,
            "counterexample": self.counterexample,
            "unconfirmed": self.unconfirmed,
            "stops": dict(sorted(self.stops.items())),
        }


@dataclass
class CampaignResult:
    """A whole campaign: the requirement, the space, both searches."""

    system: str
    requirement: str
    formula: str
    space: Space
    budget: int
    seed: int
    searches: dict[str, SearchResult]
    violations_random: int
    bound: float | None

    @property
    def falsified_by(self) -> SearchResult | None:
        """The first search (in the campaign's order) whose counterexample holds."""
        return next((s for s in self.searches.values() if s.counterexample is not None), None)

    @property
    def counterexample(self) -> dict | None:
        s = self.falsified_by
        return None if s is None else s.counterexample

    @property
    def counterexample_point(self) -> Point | None:
        s = self.falsified_by
        return None if s is None else s.counterexample_point

    @property
    def counterexample_replay(self) -> Replay | None:
        s = self.falsified_by
        return None if s is None else s.counterexample_replay

    @property
    def lowest(self) -> tuple[float, Point | None]:
        best = min(self.searches.values(), key=lambda s: s.best)
        return best.best, best.best_point

    def as_dict(self) -> dict:
        lowest, at = self.lowest
        return {
            "system": self.system,
            "requirement": self.requirement,
            "formula": self.formula,
            "budget_per_search": self.budget,
            "seed": self.seed,
            "runs": sum(s.runs for s in self.searches.values()),
            "lowest_robustness": None if math.isinf(lowest) else lowest,
            "lowest_at": None if at is None else at.as_dict(),
            "counterexample": self.counterexample,
            "violation_probability_bound": self.bound,
            "bound_confidence": CONFIDENCE,
            "random_runs": self.searches["random"].runs if "random" in self.searches else 0,
            "random_violations": self.violations_random,
            "searches": {k: s.as_dict() for k, s in self.searches.items()},
            "cells": [c.name for c in self.space.cells],
        }


def worker_chunks(points: list, workers: int) -> list[list]:
    """``points`` cut into one consecutive chunk per worker (order kept)."""
    n = max(1, min(workers, len(points)))
    size = -(-len(points) // n)
    return [points[k : k + size] for k in range(0, len(points), size)]


def _confirm(
    system: System, req: Requirement, point: Point, robustness: float, margin: float
) -> tuple[bool, dict, Replay]:
    rep = system.replay(point)
    replayed, by_rtamt = req.both(rep.signals)
    info = {
        "scenario": point.as_dict(),
        "batch_robustness": robustness,
        "replayed_robustness": replayed,
        "rtamt_robustness": by_rtamt,
        "replay_integrator": rep.integrator,
        "replay_stop": rep.stop,
        "margin": margin,
        **dict(rep.extra),
    }
    return replayed < -margin, info, rep


def run_campaign(
    system: System,
    requirement: Requirement,
    space: Space,
    *,
    budget: int,
    seed: int = 0,
    searches: Sequence[str] = ("cma-es", "random"),
    workers: int | None = 1,
    scheduler: str | None = None,
    random_batch: int = 100,
    margin: float = MARGIN,
    stop_at_first: bool = True,
    progress: Callable[[str], None] | None = None,
) -> CampaignResult:
    """Run a campaign; see the module docstring.

    Parameters
    ----------
    system : System
        The closed loop.
    requirement : Requirement
        Parsed over ``system.signals`` at ``system.period``.
    space : Space
        Where to search (``system.space(spec)``).
    budget : int
        Most runs of each search.
    seed : int
        The campaign's seed (CMA-ES gets ``seed``, random ``seed + 1``).
    searches : sequence of str
        Which searches to run, from :data:`analysis.falsify.search.SEARCHES`.
    workers, scheduler :
        Where batches run (:func:`proofs.infra.parallel.local`).
    random_batch : int
        Points per batch of the random search.
    margin : float
        A counterexample holds when its replayed robustness is below ``-margin``.
    stop_at_first : bool
        Stop a search at its first confirmed counterexample (else run the budget out).
    progress : callable, optional
        Called with a line after every batch.

    Returns
    -------
    CampaignResult
    """
    out: dict[str, SearchResult] = {}
    executor = parallel.local(workers, scheduler)
    violations = 0
    running = []
    for name in searches:
        s_seed = seed if name == "cma-es" else seed + 1
        search = (
            CmaSearch(space, s_seed)
            if name == "cma-es"
            else RandomSearch(space, s_seed, batch=random_batch)
        )
        out[name] = SearchResult(name)
        running.append((name, search, out[name]))
    try:
        while running:
            # one round: every search's next batch, evaluated together (one batched
            # simulation for all; a run does not depend on its batch), told apart
            asked = [
                (name, search, res, search.ask()[: budget - res.runs])
                for name, search, res in running
            ]
            asked = [a for a in asked if a[3]]
            if not asked:
                break
            points = [p for *_, batch in asked for p in batch]
            t0 = time.perf_counter()
            jobs = [
                (system, requirement.name, requirement.formula, c)
                for c in worker_chunks(points, executor.workers)
            ]
            parts = executor.map(evaluate, jobs)
            rob_all = [r for part in parts for r in part[0]]
            stops_all = [k for part in parts for k in part[1]]
            share = (time.perf_counter() - t0) / len(points)
            first = 0
            for name, search, res, batch in asked:
                t1 = time.perf_counter()
                rob = rob_all[first : first + len(batch)]
                stops = stops_all[first : first + len(batch)]
                first += len(batch)
                search._pending = batch
                search.tell(rob)
                res.batches += 1
                found = None
                for i, (p, r, k) in enumerate(zip(batch, rob, stops)):
                    res.history.append((res.runs + i + 1, float(r), p))
                    res.stops[k] = res.stops.get(k, 0) + 1
                    if name == "random" and r < 0:
                        violations += 1
                    if r < res.best:
                        res.best, res.best_point = float(r), p
                for i in sorted(range(len(batch)), key=lambda i: (rob[i] >= 0, i)):
                    if rob[i] >= 0 or found is not None:
                        break
                    holds, info, rep = _confirm(system, requirement, batch[i], rob[i], margin)
                    if holds:
                        found = (i, info, batch[i], rep)
                    else:
                        res.unconfirmed.append(info)
                res.runs += len(batch)
                if progress is not None:
                    progress(f"{name}: {res.runs} runs, lowest robustness {res.best:.4g}")
                if found is not None and res.counterexample is None:
                    i, info, res.counterexample_point, res.counterexample_replay = found
                    res.counterexample = info
                    res.runs_to_falsify = res.runs - len(batch) + i + 1
                res.seconds += share * len(batch) + time.perf_counter() - t1
            running = [
                (name, search, res)
                for name, search, res, _ in asked
                if res.runs < budget and not (stop_at_first and res.counterexample is not None)
            ]
    finally:
        executor.close()
    bound = None
    if "random" in out and out["random"].counterexample is None:
        bound = clopper_pearson_upper(violations, out["random"].runs)
    return CampaignResult(
        system.name,
        requirement.name,
        requirement.formula,
        space,
        budget,
        seed,
        out,
        violations,
        bound,
    )
