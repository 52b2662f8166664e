"""The yaw run's configuration: the option table's fields, defaults and rules."""
from __future__ import annotations

import dataclasses

import pytest

from vehicle_workbench.analysis.yaw.sim_runs import RunKey
from vehicle_workbench.proofs.infra.errors import OptionError
from vehicle_workbench.proofs.options import OPTIONS, default_interpretation
from vehicle_workbench.sim.yaw.config import CONTROLLERS, LOOP_OPTIONS, YawConfig


def test_the_loop_options_follow_the_scheme_in_the_table_order_with_its_defaults():
    fields = [f.name for f in dataclasses.fields(YawConfig)]
    table = OPTIONS["yaw"]
    assert fields[1:1 + len(LOOP_OPTIONS)] == [n for n in table if n in LOOP_OPTIONS]
    config = YawConfig()
    assert all(getattr(config, n) == table[n].default for n in LOOP_OPTIONS)
    assert CONTROLLERS == table["controller"].choices
    # the one yaw option the loop does not read is the linear bound's
    assert set(table) - set(LOOP_OPTIONS) == {"beta_coeffs"}


@pytest.mark.parametrize("setting", ["yaw.rho=2", "yaw.tyre_units=ratio_radian",
                                     "yaw.mz_form=printed", "yaw.controller=held"])
def test_from_interpretation_takes_every_loop_option_and_the_run_key_keeps_it(setting):
    interp = default_interpretation().with_setting(setting)
    name = setting.split("=")[0].split(".")[1]
    config = YawConfig.from_interpretation(interp, scheme="SMC", t_end=0.5)
    assert getattr(config, name) == interp["yaw"][name] and config.t_end == 0.5
    key = RunKey.of(interp, "one_fault", "RSMC")
    assert getattr(key.config, name) == interp["yaw"][name] and key.config.scheme == "RSMC"
    assert key != RunKey.of(default_interpretation(), "one_fault", "RSMC")  # a cache key


@pytest.mark.parametrize("change", [{"rho": -1.0}, {"rho": float("nan")},
                                    {"tyre_units": "percent"}, {"mz_form": "seed"},
                                    {"controller": "sampled"}])
def test_an_invalid_option_is_refused_when_the_configuration_is_made(change):
    (name,) = change
    with pytest.raises(OptionError, match=f"yaw.{name}"):
        YawConfig(**change)


def test_an_unknown_scheme_is_refused_and_rho_is_held_as_a_float():
    with pytest.raises(OptionError, match="scheme"):
        YawConfig(scheme="LQR")
    assert YawConfig(rho=2).rho == 2.0 and isinstance(YawConfig(rho=2).rho, float)
    assert RunKey.of(default_interpretation(), "one_fault", "RSMC").with_(rho=3).config.rho == 3.0
