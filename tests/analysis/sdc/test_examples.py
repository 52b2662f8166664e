"""The ``analysis/sdc/examples/*.sdc.toml`` files give the verdict their top comment states."""
from __future__ import annotations

import functools
from math import pi
from pathlib import Path

import pytest

from vehicle_workbench.analysis.sdc import check_sdc, load_sdc

EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"


@functools.cache
def report(name: str):
    return check_sdc(load_sdc(EXAMPLES / f"{name}.sdc.toml"), time_limit=60, samples=16)


def status(rep, prop: str) -> str:
    return next(p for p in rep.properties if p.name == prop).status


def test_ball_and_beam_fails_at_th_pi():
    rep = report("ball_and_beam")
    assert rep.verdict == "fail"
    # and the file says so, for the pytest plugin
    from vehicle_workbench.analysis.sdc._check_table import read_check_table

    assert read_check_table(EXAMPLES / "ball_and_beam.sdc.toml", 10**6).expect == rep.verdict
    assert status(rep, "identity") == "proved"
    for prop in ("controllability", "stabilizability"):
        result = next(p for p in rep.properties if p.name == prop)
        assert result.status == "refuted"
        state = result.counterexample
        assert abs(abs(float(state["th"])) - pi) < 1e-6


@pytest.mark.parametrize("name", ["cart_pole", "two_link_arm", "planar_quadrotor", "attitude",
                                  "cart_pole_textbook", "two_link_arm_coriolis",
                                  "quadrotor_hover"])
def test_passes(name):
    rep = report(name)
    assert rep.verdict == "pass"
    for prop in ("identity", "controllability", "stabilizability", "detectability"):
        assert status(rep, prop) == "proved", prop
    assert status(rep, "riccati") == "sampled"


@pytest.mark.parametrize("name", ["cart_pole_textbook", "two_link_arm_coriolis", "quadrotor_hover"])
def test_dense_plants_are_proved_by_interval_regularity_and_say_so(name):
    """No exact minor of these fits the size limit: the interval path decides them, and
    the detail and the certificate name it."""
    rep = report(name)
    rank = next(p for p in rep.properties if p.name == "controllability")
    assert rank.extra["path"] == "interval"
    assert "nonsingular on all of the domain" in rank.detail
    cert = rank.extra["certificate_json"]
    assert cert["path"] == "interval" and "replayed" in cert["rechecked"]
