"""The ``analysis/sdc/examples/*.sdc.toml`` files give the verdict their top comment states."""
from __future__ import annotations

import functools
from math import pi
from pathlib import Path

import pytest

from vehicle_workbench.analysis.sdc import check_sdc, load_sdc
from vehicle_workbench.analysis.sdc._recheck import Certificate, certificate_of
from vehicle_workbench.proofs.infra.errors import RecheckFailed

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
                                  "quadrotor_hover", "mixed_actuator_chain20"])
def test_passes(name):
    rep = report(name)
    assert rep.verdict == "pass"
    for prop in ("identity", "controllability", "stabilizability", "detectability"):
        assert status(rep, prop) == "proved", prop
    assert status(rep, "riccati") == "sampled"


@pytest.mark.parametrize("name", ["cart_pole_textbook", "two_link_arm_coriolis", "quadrotor_hover",
                                  "mixed_actuator_chain20"])
def test_dense_plants_are_proved_by_block_forcing_and_say_so(name):
    """No exact minor of these fits the size limit and no single entry starts the colour
    change: a block of entries proved nonsingular on the box does (an inertia or
    allocation block), and the detail and the certificate name the path; the recheck
    refuses the certificate without its last step."""
    rep = report(name)
    rank = next(p for p in rep.properties if p.name == "controllability")
    assert rank.extra["path"] == "block-forcing"
    assert "block forcing blackens all" in rank.detail
    cert = rank.extra["certificate_json"]
    assert cert["path"] == "block-forcing" and "replayed step by step" in cert["rechecked"]
    model = load_sdc(EXAMPLES / f"{name}.sdc.toml")
    full = certificate_of(rank, model)
    name_, steps = full.data["_runs"][0]
    cut = Certificate(full.property, full.path, full.theorem,
                      {**full.data, "_runs": [(name_, steps[:-1]), full.data["_runs"][1]]})
    with pytest.raises(RecheckFailed, match="leaves rows white"):
        cut.recheck(model, {})
