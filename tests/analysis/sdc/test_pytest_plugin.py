"""The pytest plugin: ``*.sdc.toml`` files are collected, one item per property."""
from __future__ import annotations

import pytest

from vehicle_workbench.analysis.sdc import assert_sdc
from vehicle_workbench.proofs.infra.errors import SDCAssertionError

pytest_plugins = ["pytester"]

PENDULUM = """
name = "pendulum"
states = ["x1", "x2"]
inputs = ["u"]
[parameters]
g = 9.81
[model]
f = ["x2", "-g*sin(x1)"]
B = [["0"], ["1"]]
A = [["0", "1"], ["{a21}", "0"]]
[domain]
x1 = [-3.0, 3.0]
x2 = [-5.0, 5.0]
"""
GOOD = PENDULUM.format(a21="-g*sinc(x1)")
TYPO = PENDULUM.format(a21="-g*sinc(x1)*2").replace("pendulum", "typo")


def test_a_passing_and_a_failing_file(pytester):
    pytester.makefile(".sdc.toml", good=GOOD, typo=TYPO)
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-rA",
                                           "--sdc-time-limit", "120", "--sdc-samples", "8")
    assert result.ret == 1
    result.assert_outcomes(passed=13, failed=1)  # two loads; only the typo's identity fails
    out = result.stdout.str()
    assert "typo.sdc.toml::identity" in out and "FAILED" in out
    assert "replay at x1 = " in out and "residual of A x + b - f" in out
    assert "good.sdc.toml::identity PASSED" in out or "PASSED good.sdc.toml::identity" in out


def test_a_file_that_cannot_be_loaded_is_one_failing_item(pytester):
    pytester.makefile(".sdc.toml", broken='name = "x"\nstates = ["x1"]\n')
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    assert result.ret == 1
    result.assert_outcomes(failed=1, skipped=6)  # the load; the properties not checked
    assert "broken.sdc.toml::load" in result.stdout.str()


def test_other_toml_files_are_not_collected(pytester):
    pytester.makefile(".toml", pendulum=GOOD)
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    assert result.ret == pytest.ExitCode.NO_TESTS_COLLECTED


def test_assert_sdc_names_the_property_and_replays(tmp_path):
    path = tmp_path / "typo.sdc.toml"
    path.write_text(TYPO)
    with pytest.raises(SDCAssertionError) as err:
        assert_sdc(path, properties=["identity"], samples=8, time_limit=120)
    text = str(err.value)
    assert text.startswith("typo: identity: refuted") and "replay at" in text
    good = tmp_path / "good.sdc.toml"
    good.write_text(GOOD)
    assert assert_sdc(good, samples=8, time_limit=120).verdict == "pass"


def test_the_plugins_copies_are_the_checkers_values():
    """The plugin writes out what it must not import (the checker's cost)."""
    from vehicle_workbench.analysis.sdc import PROPERTIES, _assert, pytest_plugin

    assert pytest_plugin.ITEMS == ("load", *PROPERTIES)
    assert pytest_plugin.DEFAULT_TIME_LIMIT == _assert.DEFAULT_TIME_LIMIT
