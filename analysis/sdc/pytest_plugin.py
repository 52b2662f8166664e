"""A pytest plugin: every ``*.sdc.toml`` file is a test file, one item per property.

Installed with the package (entry point ``pytest11``), so a controller repository that
has ``vehicle-sdre-workbench`` in its test environment gets, with no glue::

    $ pytest models/
    models/arm.sdc.toml::identity PASSED
    models/arm.sdc.toml::controllability PASSED
    models/arm.sdc.toml::stabilizability FAILED
    ...

Each file is loaded and checked once, in a child process bounded by
``--sdc-time-limit`` seconds (default 300), loading included: collection only names the
items, so no file can hold the session up.  The first item, ``load``, passes when the
file loads; the others report the properties:

* ``identity``, ``stabilizability``, ``detectability`` pass when proved, ``riccati``
  when sampled (it can never be proved), and fail otherwise, printing the status, the
  reason, the counterexample and its 50-digit replay;
* ``controllability`` fails when not proved unless stabilizability is proved on the
  whole domain (then it is skipped with the reason: controllability is not needed);
* ``equilibrium`` is information: it passes, and its finding is shown with ``-rA``.

A file that cannot be loaded is one failing item, ``FILE::load``, with the loader's
message (the field it names); its property items are skipped.  Options:
``--sdc-time-limit SECONDS`` (default 300), ``--sdc-samples N`` (default 64),
``--sdc-max-boxes N`` (default 20000); a value out of range is a usage error.

In CI, add the workbench to the test requirements and point pytest at the models::

    pip install vehicle-sdre-workbench
    pytest models/ --sdc-time-limit 600

``-p no:vehicle_workbench`` switches the plugin off.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from vehicle_workbench.proofs.infra.errors import SDCAssertionError

__all__ = ["pytest_addoption", "pytest_collect_file", "SDCFile", "SDCItem", "ITEMS"]

SUFFIX = ".sdc.toml"
#: As :data:`~analysis.sdc._assert.DEFAULT_TIME_LIMIT` (not imported: that would load
#: the checker into every pytest session).
DEFAULT_TIME_LIMIT = 300.0


def _bounded(kind: str, low_name: str):
    """An argparse type: a positive finite number (``"seconds"``) or an integer in
    1..the checker's bound (``"samples"``, ``"boxes"``); its limits are imported only
    when the option is given, so that the plugin costs a pytest session nothing."""

    def parse(text: str):
        import argparse

        from vehicle_workbench.analysis.sdc._request import MAX_BOXES, MAX_SAMPLES

        try:
            value = float(text) if kind == "seconds" else int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {low_name}, got {text!r}") from None
        high = {"samples": MAX_SAMPLES, "boxes": MAX_BOXES}.get(kind)
        if kind == "seconds" and not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"expected {low_name}, got {text!r}")
        if high is not None and not 1 <= value <= high:
            raise argparse.ArgumentTypeError(f"expected {low_name} (1..{high}), got {text!r}")
        return value

    parse.__name__ = kind
    return parse


def pytest_addoption(parser):
    """Add ``--sdc-time-limit``, ``--sdc-samples`` and ``--sdc-max-boxes``."""
    group = parser.getgroup("sdc", "SDC factorisation files (*.sdc.toml)")
    group.addoption(
        "--sdc-time-limit",
        type=_bounded("seconds", "a positive, finite number of seconds"),
        default=DEFAULT_TIME_LIMIT,
        metavar="SECONDS",
        help="bound on each *.sdc.toml file's check, loading included "
        f"(default {DEFAULT_TIME_LIMIT:g})",
    )
    group.addoption(
        "--sdc-samples",
        type=_bounded("samples", "an integer"),
        default=64,
        metavar="N",
        help="Sobol states of the Riccati property (and identity sampling)",
    )
    group.addoption(
        "--sdc-max-boxes",
        type=_bounded("boxes", "an integer"),
        default=20_000,
        metavar="N",
        help="box budget of each branch and bound",
    )


def pytest_collect_file(parent, file_path: Path):
    """Collect ``*.sdc.toml`` files."""
    if file_path.name.endswith(SUFFIX):
        return SDCFile.from_parent(parent, path=file_path)
    return None


#: The items of a file: ``load``, then one per property (what the checker reports).
#: Written out, not built from ``PROPERTIES``: importing the checker would cost every
#: pytest session; ``test_pytest_plugin`` holds the two together.
ITEMS = (
    "load",
    "identity",
    "equilibrium",
    "controllability",
    "stabilizability",
    "detectability",
    "riccati",
)


class SDCFile(pytest.File):
    """One factorisation file: loaded and checked once, in a child process, on the first
    item that runs (never during collection, which has no time limit)."""

    _outcome = None

    def collect(self):
        for name in ITEMS:
            yield SDCItem.from_parent(self, name=name)

    def outcome(self):
        """The isolated run (the report, or the loader's message), computed once."""
        if self._outcome is None:
            from vehicle_workbench.analysis.sdc._request import CheckRequest
            from vehicle_workbench.analysis.sdc._runner import run_check

            config = self.config
            request = CheckRequest(
                time_limit=config.getoption("sdc_time_limit"),
                samples=config.getoption("sdc_samples"),
                max_boxes=config.getoption("sdc_max_boxes"),
                isolate=True,
            )
            self._outcome = run_check(self.path, request)
        return self._outcome


class SDCItem(pytest.Item):
    """One property of one file (``arm.sdc.toml::controllability``), or its ``load``."""

    def runtest(self):
        """Raise :class:`SDCAssertionError` when the property falls short."""
        from vehicle_workbench.analysis.sdc._assert import property_problem

        outcome = self.parent.outcome()
        if outcome.bad_input is not None:
            if self.name == "load":
                raise SDCAssertionError(
                    f"{_escaped(self.parent.path.name)} cannot be loaded: {outcome.bad_input}"
                )
            pytest.skip("not checked: the file cannot be loaded (see its load item)")
        if outcome.internal_error is not None:
            raise SDCAssertionError(
                f"internal error of the checker: {outcome.internal_error} (please report)"
            )
        report = outcome.report
        loaded = bool(report.model.names)  # else the stand-in of a file not loaded in time
        if self.name == "load":
            if not loaded:
                raise SDCAssertionError(
                    f"{_escaped(self.parent.path.name)} did not load: {report['identity'].detail}"
                )
            return
        if not loaded:
            pytest.skip("not checked: the file did not finish loading (see its load item)")
        result = report[self.name]
        self.user_properties.append((self.name, f"{result.status}: {result.detail}"))
        if (
            self.name == "controllability"
            and result.status != "proved"
            and report["stabilizability"].status == "proved"
        ):
            pytest.skip(
                f"controllability {result.status}, not needed: stabilizability "
                f"is proved on the whole domain"
            )
        problem = property_problem(report, self.name)
        if problem:
            raise SDCAssertionError(problem)

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, SDCAssertionError):
            return f"{_escaped(self.parent.path.name)}::{self.name}\n{excinfo.value}"
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, None, f"{_escaped(self.path.name)}::{self.name}"


def _escaped(text: str) -> str:
    """A file name for a one-line report: control characters (a newline) escaped."""
    return text if text.isprintable() else text.encode("unicode_escape").decode("ascii")
