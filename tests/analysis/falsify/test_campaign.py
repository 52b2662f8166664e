"""The campaign engine on a loop with a known answer (tests/analysis/falsify/toy.py)."""
import numpy as np
import pytest

from vehicle_workbench.analysis.falsify.campaign import (
    MARGIN,
    clopper_pearson_upper,
    run_campaign,
)
from vehicle_workbench.analysis.falsify.stl import parse_requirement

from .toy import Toy


def _req(threshold=0.95):
    toy = Toy()
    return parse_requirement("peak", f"always[0,2] (x <= {threshold})", signals=toy.signals,
                             period=toy.period, horizon=toy.horizon)


def test_clopper_pearson_is_the_textbook_bound():
    assert clopper_pearson_upper(0, 2995) == pytest.approx(1 - 0.05 ** (1 / 2995))
    assert clopper_pearson_upper(0, 2995) == pytest.approx(1.0e-3, rel=1e-3)
    # k = 3 of n = 100 (the one-sided 95 % bound of the beta quantile), and its edges
    assert clopper_pearson_upper(3, 100) == pytest.approx(0.0757, abs=5e-4)
    assert clopper_pearson_upper(5, 5) == 1.0 and clopper_pearson_upper(0, 0) == 1.0


def test_a_counterexample_holds_on_replay_and_the_search_stops_there():
    toy = Toy()
    res = run_campaign(toy, _req(), toy.space({}), budget=400, seed=2, random_batch=20)
    for name in ("cma-es", "random"):
        s = res.searches[name]
        ce = s.counterexample
        assert ce is not None and ce["replayed_robustness"] < -MARGIN
        a, w = ce["scenario"]["a"], ce["scenario"]["w"]
        assert a > 0.95 + MARGIN and a * np.sin(w * np.arange(21) * 0.1).max() > 0.95
        assert s.runs_to_falsify <= s.runs <= 400
        assert s.history[s.runs_to_falsify - 1][1] < 0
        assert all(r >= 0 for _, r, _ in s.history[: s.runs_to_falsify - 1]) or s.unconfirmed
    assert res.bound is None and res.as_dict()["counterexample"] is not None


def test_nothing_found_gives_the_runs_the_lowest_and_the_bound():
    toy = Toy()
    res = run_campaign(toy, _req(1.5), toy.space({}), budget=60, seed=0, random_batch=30)
    d = res.as_dict()
    assert d["counterexample"] is None and d["runs"] == 120
    assert d["random_runs"] == 60 and d["random_violations"] == 0
    assert d["violation_probability_bound"] == pytest.approx(1 - 0.05 ** (1 / 60))
    # the lowest robustness is the best point's, and it is at most 1.5 - 0 in every run
    assert d["lowest_robustness"] == min(r for s in res.searches.values()
                                         for _, r, _ in s.history)


def test_a_negative_batch_run_that_does_not_hold_on_replay_is_not_a_counterexample():
    toy = Toy(replay_shift=-10.0)       # every replay lies far inside the requirement
    res = run_campaign(toy, _req(0.5), toy.space({}), budget=100, seed=2, random_batch=50,
                       searches=("random",))
    s = res.searches["random"]
    assert s.counterexample is None and s.unconfirmed
    assert all(u["replayed_robustness"] > 0 > u["batch_robustness"] for u in s.unconfirmed)
    assert s.runs == 100


def test_the_same_seed_gives_the_same_campaign_and_workers_change_nothing():
    toy = Toy()
    one = run_campaign(toy, _req(), toy.space({}), budget=80, seed=5, random_batch=20,
                       workers=1).as_dict()
    again = run_campaign(toy, _req(), toy.space({}), budget=80, seed=5, random_batch=20,
                         workers=1).as_dict()
    two = run_campaign(toy, _req(), toy.space({}), budget=80, seed=5, random_batch=20,
                       workers=2).as_dict()
    assert one == again == two
    other = run_campaign(toy, _req(), toy.space({}), budget=80, seed=6, random_batch=20,
                         workers=1).as_dict()
    assert other != one


def test_cma_es_needs_fewer_runs_than_random_on_a_rare_corner():
    toy = Toy()
    req = _req(0.99)     # violated only for a > 0.99 with the peak inside the window
    cma_runs, random_runs = [], []
    for seed in range(6):
        res = run_campaign(toy, req, toy.space({}), budget=1500, seed=seed, random_batch=25)
        cma_runs.append(res.searches["cma-es"].runs_to_falsify or 1500)
        random_runs.append(res.searches["random"].runs_to_falsify or 1500)
    assert np.mean(cma_runs) < np.mean(random_runs)


def test_a_converged_cma_es_restarts_elsewhere():
    from vehicle_workbench.analysis.falsify.search import CmaSearch
    from vehicle_workbench.analysis.falsify.space import Cell, Parameter, Space

    space = Space((Cell("c", (Parameter("x", 0.0, 1.0), Parameter("y", 0.0, 1.0))),))
    search = CmaSearch(space, seed=4)
    starts = []
    for _ in range(400):
        batch = search.ask()
        if search.restarts > len(starts):
            starts.append((batch[0].values["x"], batch[0].values["y"]))
        # one basin, nothing below zero: CMA-ES converges to (0.3, 0.6) and must restart
        search.tell([(p.values["x"] - 0.3) ** 2 + (p.values["y"] - 0.6) ** 2 + 1 for p in batch])
    assert search.restarts >= 2
    # each CMA-ES converges before its best stalls: the basin is found to 1e-4
    assert search.best[0] == pytest.approx(1.0, abs=1e-4)


def test_a_cells_cma_es_does_not_depend_on_other_draws_from_numpys_global_generator():
    """cma draws from numpy's global generator unless told otherwise: two searches run
    side by side, with other code drawing from it in between, ask what each asks alone."""
    from vehicle_workbench.analysis.falsify.search import CmaSearch
    from vehicle_workbench.analysis.falsify.space import Cell, Parameter, Space

    space = Space(tuple(Cell(name, (Parameter("x", 0.0, 1.0), Parameter("y", 0.0, 1.0)))
                        for name in ("a", "b")))

    def f(p):
        return (p.values["x"] - 0.9) ** 2 + (p.values["y"] - 0.1) ** 2

    def rounds(search, other=None, n=15):
        seen = []
        for _ in range(n):
            batch = search.ask()
            seen.append([tuple(p.values.values()) for p in batch])
            search.tell([f(p) for p in batch])
            if other is not None:
                batch = other.ask()
                other.tell([f(p) for p in batch])
                np.random.standard_normal(7)
        return seen

    alone = rounds(CmaSearch(space, seed=3))
    np.random.seed(0)
    beside = rounds(CmaSearch(space, seed=3), other=CmaSearch(space, seed=4))
    assert alone == beside


def test_a_cell_whose_best_stops_improving_restarts():
    """A best that creeps down by less than STALL_SHARE of the first generation's spread
    (as on a minimum at the box's edge, where cma's step need not shrink) restarts the
    cell after STALL_GENERATIONS generations, not before."""
    from vehicle_workbench.analysis.falsify import search as searches
    from vehicle_workbench.analysis.falsify.space import Cell, Parameter, Space

    space = Space((Cell("c", (Parameter("x", 0.0, 1.0), Parameter("y", 0.0, 1.0))),))
    search = searches.CmaSearch(space, seed=2)
    batch = search.ask()
    search.tell([1.0 + j for j in range(len(batch))])          # spread len(batch) - 1
    for k in range(1, searches.STALL_GENERATIONS + 1):
        assert search.restarts == 0
        batch = search.ask()
        search.tell([1.0 - 1e-6 * k + 1e-9 * j for j in range(len(batch))])
    search.ask()
    assert search.restarts == 1
