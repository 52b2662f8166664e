"""The braking run's configuration: the option table's fields, defaults and rules."""
from __future__ import annotations

import dataclasses

import pytest

from vehicle_workbench.proofs.infra.errors import OptionError
from vehicle_workbench.proofs.options import OPTIONS, default_interpretation
from vehicle_workbench.sim.braking.config import BrakingConfig


def test_the_first_fields_are_the_option_table_in_its_order_with_its_defaults():
    fields = [f.name for f in dataclasses.fields(BrakingConfig)]
    table = OPTIONS["braking"]
    assert fields[:len(table)] == list(table)
    config = BrakingConfig()
    assert all(getattr(config, name) == option.default for name, option in table.items())


@pytest.mark.parametrize("setting", ["braking.bias=augment", "braking.eps=0.01",
                                     "braking.ds_coupling=0.5", "braking.actuators=saturated"])
def test_from_interpretation_takes_every_option(setting):
    interp = default_interpretation().with_setting(setting)
    config = BrakingConfig.from_interpretation(interp, t_end=0.5)
    name = setting.split("=")[0].split(".")[1]
    assert getattr(config, name) == interp["braking"][name] and config.t_end == 0.5


@pytest.mark.parametrize("change", [{"bias": "ignore"}, {"sdc_force": "tangent"},
                                    {"eps": 0.0}, {"eps": float("nan")},
                                    {"ds_coupling": 1.0}, {"actuators": "limp"}])
def test_an_invalid_option_is_refused_when_the_configuration_is_made(change):
    (name,) = change
    with pytest.raises(OptionError, match=f"braking.{name}"):
        BrakingConfig(**change)
