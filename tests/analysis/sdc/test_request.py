"""One request per check: its options validated once, read by every runner and front end."""
from __future__ import annotations

import dataclasses
import math

import pytest
import sympy as sp

from vehicle_workbench.analysis.sdc import InvalidArgument, InvalidArgumentType, assert_sdc
from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._model import sdc_model
from vehicle_workbench.analysis.sdc._report import build_report
from vehicle_workbench.analysis.sdc._request import MAX_BOXES, MAX_SAMPLES, CheckRequest
from vehicle_workbench.analysis.sdc._result import PROPERTIES, PropertyResult
from vehicle_workbench.analysis.sdc._runner import run_check

x, u = sp.symbols("x u", real=True)
MODEL = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})

#: One bad value per option, and the type of error it must raise.
BAD = [
    ({"time_limit": 0}, InvalidArgument), ({"time_limit": math.inf}, InvalidArgument),
    ({"time_limit": "10"}, InvalidArgumentType), ({"samples": 0}, InvalidArgument),
    ({"samples": MAX_SAMPLES + 1}, InvalidArgument), ({"samples": 2.0}, InvalidArgumentType),
    ({"max_boxes": MAX_BOXES + 1}, InvalidArgument), ({"max_boxes": True}, InvalidArgumentType),
    ({"lmi": 1}, InvalidArgumentType), ({"isolate": "yes"}, InvalidArgumentType),
    ({"memory_limit": -5}, InvalidArgument), ({"workers": 0}, InvalidArgument),
    ({"scheduler": "not an address"}, InvalidArgument),
]


@pytest.mark.parametrize("change, error", BAD, ids=[str(c) for c, _ in BAD])
def test_a_bad_option_is_refused_when_the_request_is_made(change, error):
    with pytest.raises(error, match=next(iter(change))):
        CheckRequest(**change)


@pytest.mark.parametrize("change, error", BAD[:6], ids=[str(c) for c, _ in BAD[:6]])
def test_the_api_and_assert_sdc_refuse_it_with_the_same_message_before_any_work(change, error):
    with pytest.raises(error) as made:
        CheckRequest(**change)
    with pytest.raises(error) as api:
        check_sdc(MODEL, **change)
    with pytest.raises(error) as asserted:
        assert_sdc(MODEL, **change)
    assert str(api.value) == str(asserted.value) == str(made.value)


def test_a_request_is_frozen_and_normalised():
    request = CheckRequest(time_limit=5, memory_limit=100, workers=2)
    assert request.time_limit == 5.0 and isinstance(request.time_limit, float)
    assert request.memory_limit == 100.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        request.samples = 3  # type: ignore[misc]
    assert request.with_time_limit(1.5).time_limit == 1.5
    assert CheckRequest(isolate=True).in_process().isolate is False


def test_both_runners_give_the_same_report_from_the_same_request():
    request = CheckRequest(samples=4, max_boxes=50, time_limit=60)
    here = run_check(MODEL, request)
    child = run_check(MODEL, dataclasses.replace(request, isolate=True))
    assert [(p.name, p.status) for p in here.report.properties] == \
        [(p.name, p.status) for p in child.report.properties]
    assert here.report.time_limit == child.report.time_limit == 60.0
    assert here.exit_code == child.exit_code == 0


def test_the_report_builder_marks_what_is_missing_and_keeps_lmi_out_of_the_verdict():
    found = [PropertyResult(n, "proved", "", "exact", None, 1.0) for n in
             ("identity", "equilibrium", "controllability", "stabilizability", "detectability")]
    found.append(PropertyResult("riccati", "sampled", "held", "sampled"))
    complete = build_report(None, found, lmi=True, seconds=1.0, time_limit=None,
                            reason="time limit", what="stopped")
    assert [p.name for p in complete.properties] == [*PROPERTIES, "lmi"]
    assert complete.verdict == "pass" and complete["lmi"].status == "unknown"
    partial = build_report(None, found[:2], lmi=False, seconds=1.0, time_limit=2.0,
                           reason="time limit", what="stopped")
    assert partial.verdict == "unknown"
    assert all(p.detail.startswith("time limit") for p in partial.properties[2:])
