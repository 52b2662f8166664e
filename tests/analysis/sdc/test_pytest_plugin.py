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
    from vehicle_workbench.analysis.sdc import _loader

    assert pytest_plugin.MAX_FILE == _loader._MAX_FILE
    assert pytest_plugin.DEFAULT_TIME_LIMIT == _assert.DEFAULT_TIME_LIMIT


# -- in a user's CI: node ids, the summary line, per-file settings, xdist ---------------------

CHECK = '\n[check]\n{}\n'


def _run(pytester, *args):
    return pytester.runpytest_subprocess("-p", "no:cacheprovider", "--sdc-time-limit", "120",
                                         "--sdc-samples", "4", "--sdc-max-boxes", "500", *args)


def test_node_ids_paste_back_and_the_summary_line_names_the_status_and_why(pytester):
    pytester.makefile(".sdc.toml", good=GOOD, typo=TYPO)
    result = _run(pytester, "-v", "-ra")
    out = result.stdout.str()
    assert "good.sdc.toml::identity PASSED" in out and "good::sdc::toml" not in out
    line = next(x for x in result.stdout.lines if x.startswith("FAILED typo.sdc.toml::identity"))
    assert " - identity: refuted: " in line
    again = _run(pytester, "good.sdc.toml::identity")
    again.assert_outcomes(passed=1)


def test_a_file_expected_to_fail_passes_and_its_verdict_is_checked(pytester):
    pytester.makefile(".sdc.toml", typo=TYPO + CHECK.format('expect = "fail"'))
    result = _run(pytester, "-rA")
    assert result.ret == 0
    result.assert_outcomes(passed=7, xfailed=1)  # load, 5 properties, verdict; identity
    assert "PASSED typo.sdc.toml::verdict" in result.stdout.str()
    pytester.makefile(".sdc.toml", typo=TYPO + CHECK.format('expect = "pass"'))
    result = _run(pytester, "-ra")
    result.assert_outcomes(passed=6, failed=2)  # identity, and the verdict: fail, not pass
    assert "verdict: fail, the file's [check] table expects pass" in result.stdout.str()


def test_skip_and_time_limit_of_the_check_table_and_a_bad_table(pytester):
    pytester.makefile(".sdc.toml", good=GOOD + CHECK.format('skip = ["riccati"]\ntime_limit = 60'))
    result = _run(pytester, "-rs")
    result.assert_outcomes(passed=6, skipped=1)
    assert "riccati: skipped by the file's [check] table" in result.stdout.str()
    pytester.makefile(".sdc.toml", good=GOOD + CHECK.format('expect = "maybe"'))
    result = _run(pytester)
    result.assert_outcomes(failed=1, skipped=6)
    assert "check.expect: expected one of pass, fail, unknown" in result.stdout.str()


def test_the_sdc_marker_selects_the_files_items(pytester):
    pytester.makefile(".sdc.toml", good=GOOD)
    pytester.makepyfile(test_other="def test_other():\n    pass\n")
    _run(pytester, "-m", "not sdc").assert_outcomes(passed=1, deselected=7)
    _run(pytester, "-m", "sdc", "--strict-markers").assert_outcomes(passed=7, deselected=1)


def test_under_xdist_each_file_is_checked_once(pytester):
    pytester.makefile(".sdc.toml", good=GOOD, typo=TYPO)
    log = pytester.path / "checks.log"
    pytester.makeconftest(f"""
import vehicle_workbench.analysis.sdc._runner as runner

real = runner.run_check

def counted(source, request, **kwargs):
    with open({str(log)!r}, "a") as fh:
        fh.write(f"{{source.name}} workers={{request.workers}}\\n")
    return real(source, request, **kwargs)

runner.run_check = counted
""")
    result = _run(pytester, "-n", "2")
    result.assert_outcomes(passed=13, failed=1)
    lines = sorted(log.read_text().splitlines())
    assert lines == ["good.sdc.toml workers=1", "typo.sdc.toml workers=1"], lines


def test_sdc_workers_is_checked_like_the_other_options(pytester):
    pytester.makefile(".sdc.toml", good=GOOD)
    result = _run(pytester, "--sdc-workers", "0")
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    assert "--sdc-workers" in result.stderr.str()


def test_the_plugin_imports_nothing_heavy_until_a_file_is_checked():
    import subprocess
    import sys

    code = ("import sys, pytest\n"
            "import vehicle_workbench.analysis.sdc.pytest_plugin\n"
            "heavy = {'sympy', 'numpy', 'mpmath', 'flint', 'scipy'} & set(sys.modules)\n"
            "assert not heavy, heavy\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_an_assert_sdc_failure_shows_the_properties_not_the_function(pytester):
    path = pytester.makefile(".toml", typo=TYPO)
    pytester.makepyfile(test_model=f"""
from vehicle_workbench.analysis.sdc import assert_sdc

def test_model():
    assert_sdc({str(path)!r}, properties=["identity"], samples=8, time_limit=120)
""")
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    result.assert_outcomes(failed=1)
    out = result.stdout.str()
    assert "typo: identity: refuted" in out
    assert "Check a factorisation and raise" not in out and "def assert_sdc" not in out
