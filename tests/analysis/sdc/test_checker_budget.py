"""check_sdc hands one budget down: every step's share ends by the whole check's deadline."""
from __future__ import annotations

import time

import sympy as sp

from vehicle_workbench.analysis.sdc import _checker, _pipeline
from vehicle_workbench.analysis.sdc._model import sdc_model

x1, x2, u = sp.symbols("x1 x2 u", real=True)


def _pendulum():
    return sdc_model("pendulum", [x1, x2], [u], f=[x2, -sp.sin(x1)], B=[[0], [1]],
                     A=[[0, 1], [-sp.sinc(x1), 0]], domain={x1: (-3, 3), x2: (-5, 5)})


def _spy(monkeypatch):
    seen = {}
    for name in ("controllability", "stabilizability", "detectability"):
        real = getattr(_pipeline, name)

        def spy(*args, real=real, name=name, **kwargs):
            seen[name] = kwargs["budget"]
            return real(*args, **kwargs)
        monkeypatch.setattr(_pipeline, name, spy)
    return seen


def test_every_share_ends_by_the_deadline_of_the_whole_check(monkeypatch):
    seen = _spy(monkeypatch)
    start = time.perf_counter()
    report = _checker.check_sdc(_pendulum(), time_limit=30.0, samples=4, max_boxes=700)
    assert report.verdict == "pass"
    end = start + 30.0
    assert set(seen) == {"controllability", "stabilizability", "detectability"}
    for budget in seen.values():
        assert budget.deadline is not None and budget.deadline <= end
        assert budget.parent is not None and budget.deadline <= budget.parent.deadline
    # each branch and bound gets the box budget of its own
    assert seen["controllability"].max_boxes == seen["detectability"].max_boxes == 700
    assert seen["stabilizability"].max_boxes is None


def test_without_a_time_limit_no_step_has_a_deadline(monkeypatch):
    seen = _spy(monkeypatch)
    _checker.check_sdc(_pendulum(), samples=4, max_boxes=700)
    assert all(b.deadline is None for b in seen.values())
