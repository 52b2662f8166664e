"""A pytest plugin: every ``*.sdc.toml`` file is a test file, one item per property.

Installed with the package (entry point ``pytest11``), so a controller repository that
has ``vehicle-sdre-workbench`` in its test environment gets, with no glue::

    $ pytest models/
    models/arm.sdc.toml::identity PASSED
    models/arm.sdc.toml::controllability PASSED
    models/arm.sdc.toml::stabilizability FAILED
    ...

Each file is loaded and checked once (in a child process bounded by
``--sdc-time-limit`` seconds, loading included); its items then report the properties:

* ``identity``, ``stabilizability``, ``detectability`` pass when proved, ``riccati``
  when sampled (it can never be proved), and fail otherwise, printing the status, the
  reason, the counterexample and its 50-digit replay;
* ``controllability`` fails when not proved unless stabilizability is proved on the
  whole domain (then it is skipped with the reason: controllability is not needed);
* ``equilibrium`` is information: it passes, and its finding is shown with ``-rA``.

A file that cannot be loaded is one failing item, ``FILE::load``, with the loader's
message (the field it names).  Options: ``--sdc-time-limit SECONDS`` (default 300),
``--sdc-samples N`` (default 64), ``--sdc-max-boxes N`` (default 20000).

In CI, add the workbench to the test requirements and point pytest at the models::

    pip install vehicle-sdre-workbench
    pytest models/ --sdc-time-limit 600

``-p no:vehicle_workbench`` switches the plugin off.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from vehicle_workbench.proofs.errors import SDCAssertionError

__all__ = ["pytest_addoption", "pytest_collect_file", "SDCFile", "SDCItem"]

SUFFIX = ".sdc.toml"


def pytest_addoption(parser):
    """Add ``--sdc-time-limit``, ``--sdc-samples`` and ``--sdc-max-boxes``."""
    group = parser.getgroup("sdc", "SDC factorisation files (*.sdc.toml)")
    group.addoption("--sdc-time-limit", type=float, default=300.0, metavar="SECONDS",
                    help="bound on each *.sdc.toml file's check, loading included")
    group.addoption("--sdc-samples", type=int, default=64, metavar="N",
                    help="Sobol states of the Riccati property (and identity sampling)")
    group.addoption("--sdc-max-boxes", type=int, default=20_000, metavar="N",
                    help="box budget of each branch and bound")


def pytest_collect_file(parent, file_path: Path):
    """Collect ``*.sdc.toml`` files."""
    if file_path.name.endswith(SUFFIX):
        return SDCFile.from_parent(parent, path=file_path)
    return None


class SDCFile(pytest.File):
    """One factorisation file: loads and checks it once, on the first item that runs."""

    _model = None
    _report = None
    _load_error: str | None = None

    def collect(self):
        from vehicle_workbench.analysis.sdc._loader import load_sdc
        from vehicle_workbench.analysis.sdc._properties import PROPERTIES
        from vehicle_workbench.proofs.errors import WorkbenchError

        try:
            self._model = load_sdc(self.path)
        except WorkbenchError as exc:
            self._load_error = str(exc)
            yield SDCItem.from_parent(self, name="load")
            return
        for name in PROPERTIES:
            yield SDCItem.from_parent(self, name=name)

    def report(self):
        """The check's report (or the load error), computed once per file."""
        if self._report is None and self._model is not None:
            from vehicle_workbench.analysis.sdc._checker import check_sdc

            config = self.config
            self._report = check_sdc(
                self._model, time_limit=config.getoption("sdc_time_limit"),
                samples=config.getoption("sdc_samples"),
                max_boxes=config.getoption("sdc_max_boxes"), isolate=True)
        return self._report, self._load_error


class SDCItem(pytest.Item):
    """One property of one file (``arm.sdc.toml::controllability``)."""

    def runtest(self):
        """Raise :class:`SDCAssertionError` when the property falls short."""
        from vehicle_workbench.analysis.sdc._assert import property_problem

        report, load_error = self.parent.report()
        if load_error is not None:
            raise SDCAssertionError(f"{self.parent.path.name} cannot be loaded: {load_error}")
        result = report[self.name]
        self.user_properties.append((self.name, f"{result.status}: {result.detail}"))
        if (self.name == "controllability" and result.status != "proved"
                and report["stabilizability"].status == "proved"):
            pytest.skip(f"controllability {result.status}, not needed: stabilizability "
                        f"is proved on the whole domain")
        problem = property_problem(report, self.name)
        if problem:
            raise SDCAssertionError(problem)

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, SDCAssertionError):
            return f"{self.parent.path.name}::{self.name}\n{excinfo.value}"
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        return self.path, None, f"{self.path.name}::{self.name}"
