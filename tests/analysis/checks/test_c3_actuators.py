"""C3.sim.actuators and C3.sim.saturated: facts, verdicts and details, separately."""
from __future__ import annotations

import dataclasses

import pytest

from vehicle_workbench.analysis.braking.sim_claims import SIM_CLAIMS
from vehicle_workbench.analysis.braking.sim_runs import config_for
from vehicle_workbench.analysis.checks import c3_actuators as ca
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.proofs.options import default_interpretation

SATURATED = default_interpretation().with_setting("braking.actuators=saturated")


@pytest.fixture(scope="module")
def facts():
    return ca.actuator_facts(default_interpretation())


@pytest.fixture(scope="module")
def saturated():
    return ca.saturated_facts(default_interpretation())


def test_the_seeds_runs_command_drive_torques_and_steering_beyond_the_envelope(facts):
    value = facts.value
    assert list(value) == ["SDRE0", "SDRE1", "SDRE+ISMC"]
    assert set(value["SDRE1"]) == {"min_T_Nm", "max_T_Nm", "max_abs_dS_rad"}
    assert value["SDRE1"]["max_abs_dS_rad"] > 5.5          # about 6 rad of steering command
    assert value["SDRE+ISMC"]["min_T_Nm"] < 0              # the ISMC drives a wheel
    assert value["SDRE0"]["min_T_Nm"] > 0 and value["SDRE1"]["min_T_Nm"] > 0
    assert facts.violations()["SDRE+ISMC"] == ["drive torque", "steering"]
    assert ca.actuator_status(facts) == "gap"
    detail = ca.actuator_detail(facts)
    assert "negative (drive)" in detail and "C3.sim.saturated" in detail


def test_the_verdict_follows_the_facts(facts):
    physical = tuple(dataclasses.replace(c, min_T=max(c.min_T, 0.0),
                                         max_abs_dS=min(c.max_abs_dS, 0.2))
                     for c in facts.cases)
    assert ca.actuator_status(dataclasses.replace(facts, cases=physical)) == "reproduced"
    one = (dataclasses.replace(physical[0], min_T=-1e-3),) + physical[1:]
    assert ca.actuator_status(dataclasses.replace(facts, cases=one)) == "gap"


def test_saturated_runs_are_physical_by_construction():
    found = ca.actuators_check(CheckContext(SATURATED))
    assert found.status == "reproduced"
    for case in found.value.values():
        assert case["min_T_Nm"] >= 0 and case["max_abs_dS_rad"] <= 0.2
    assert "cut on" in found.detail


def test_the_option_re_runs_every_c3_sim_claim_saturated():
    config = config_for(SATURATED)
    assert config.actuators == "saturated"
    finding = SIM_CLAIMS["C3.sim.deltaS"](config)
    assert "saturated actuators" in finding.method
    assert finding.value["max_dS_SDRE1"] <= 0.2     # SDRE1's 6 rad command is cut


def test_saturation_loses_claims_that_need_the_non_physical_actuation(saturated):
    assert set(saturated.holding) | set(saturated.failing) == set(ca.SIM_IDS)
    assert not set(saturated.holding) & set(saturated.failing)
    assert saturated.value == {"holding": saturated.holding, "failing": saturated.failing}
    # SDRE1's delta_S is cut to the envelope, so it is no longer much larger than ISMC's
    assert "C3.sim.deltaS" in saturated.lost
    assert all(saturated.ideal[c] == "reproduced" for c in saturated.lost)
    assert ca.saturated_status(saturated) == "gap"
    detail = ca.saturated_detail(saturated)
    assert "Lost to saturation" in detail and "rule:" in detail


def test_the_saturated_rule(saturated):
    """gap only for a claim lost to saturation; a claim failing both ways does not count."""
    ideal = dict.fromkeys(ca.SIM_IDS, "differs")
    ideal["C3.sim.vx_to_zero"] = "reproduced"
    kept = dict(ideal)
    same = dataclasses.replace(saturated, ideal=ideal, saturated=kept)
    assert same.lost == [] and ca.saturated_status(same) == "reproduced"
    gained = dataclasses.replace(same, saturated={**kept, "C3.sim.in_layer": "reproduced"})
    assert gained.gained == ["C3.sim.in_layer"] and ca.saturated_status(gained) == "reproduced"
    lost = dataclasses.replace(same, saturated={**kept, "C3.sim.vx_to_zero": "differs"})
    assert lost.lost == ["C3.sim.vx_to_zero"] and ca.saturated_status(lost) == "gap"
