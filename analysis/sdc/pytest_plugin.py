"""A pytest plugin: every ``*.sdc.toml`` file is a test file, one item per property.

Installed with the package (entry point ``pytest11``), so a controller repository that
has ``vehicle-sdre-workbench`` in its test environment gets, with no glue::

    $ pytest models/ -v
    models/arm.sdc.toml::load PASSED
    models/arm.sdc.toml::identity PASSED
    models/arm.sdc.toml::controllability PASSED
    models/arm.sdc.toml::stabilizability FAILED
    ...

Every node id can be pasted back (``pytest "models/arm.sdc.toml::identity"``); every
item carries the marker ``sdc`` (``-m sdc``, ``-m "not sdc"``).  Each file is loaded
and checked once, in a child process bounded by ``--sdc-time-limit`` seconds (default
300), loading included: collection only reads the file's ``[check]`` table, so no file
can hold the session up, and the plugin imports nothing heavy until a file is checked.
Under pytest-xdist the workers share each file's result (the first to reach a file
checks it, the others wait for it and read it), so ``-n 4`` checks each file once; each
check then runs its branch and bound on ``--sdc-workers`` processes (default: one
under xdist, else one per core).

The first item, ``load``, passes when the file loads; the others report the properties:

* ``identity``, ``stabilizability``, ``detectability`` pass when proved, ``riccati``
  when sampled (it can never be proved), and fail otherwise; the failure's first line
  (the ``-ra`` summary) names the property, its status and why, the lines after it
  the counterexample and its 50-digit replay;
* ``controllability`` fails when not proved unless stabilizability is proved on the
  whole domain (then it is skipped with the reason: controllability is not needed);
* ``equilibrium`` is information: it passes, and its finding is shown with ``-rA``.

A file's ``[check]`` table (:mod:`analysis.sdc._check_table`) sets its own test:
``expect = "fail"`` (or ``"unknown"``) makes the properties that fall short expected
failures (``xfail``) and adds an item ``verdict`` that passes when the verdict is the one
expected (with ``expect = "pass"`` too); ``skip = [...]`` skips properties;
``time_limit`` replaces ``--sdc-time-limit`` for the file.

A file that cannot be loaded is one failing item, ``FILE::load``, with the loader's
message (the field it names); its property items are skipped.  Options:
``--sdc-time-limit SECONDS`` (default 300), ``--sdc-samples N`` (default 64),
``--sdc-max-boxes N`` (default 20000), ``--sdc-workers N``; a value out of range is a
usage error.

In CI, add the workbench to the test requirements and point pytest at the models::

    pip install path/to/vehicle-workbench    # a checkout of the workbench, or its wheel
    pytest models/ --sdc-time-limit 600

``-p no:vehicle_workbench`` switches the plugin off.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
import pickle
import tempfile
from pathlib import Path

import pytest

from vehicle_workbench.analysis.sdc._check_table import CheckTable, read_check_table
from vehicle_workbench.analysis.sdc._result import PROPERTIES
from vehicle_workbench.proofs.infra.errors import SDCAssertionError

__all__ = [
    "pytest_addoption",
    "pytest_configure",
    "pytest_collect_file",
    "SDCFile",
    "SDCItem",
    "ITEMS",
]

SUFFIX = ".sdc.toml"
#: As :data:`~analysis.sdc._assert.DEFAULT_TIME_LIMIT` (not imported: that would load
#: the checker into every pytest session).
DEFAULT_TIME_LIMIT = 300.0
#: The loader's bound on a file's size (bytes), as ``analysis.sdc._loader``'s.
MAX_FILE = 2_000_000
MARKER = "sdc"


def _bounded(kind: str, low_name: str):
    """An argparse type: a positive finite number (``"seconds"``) or an integer in
    1..the checker's bound (``"samples"``, ``"boxes"``, ``"workers"``); its limits are
    imported only when the option is given, so that the plugin costs a pytest session
    nothing."""

    def parse(text: str):
        import argparse

        from vehicle_workbench.analysis.sdc._request import MAX_BOXES, MAX_SAMPLES, MAX_WORKERS

        try:
            value = float(text) if kind == "seconds" else int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {low_name}, got {text!r}") from None
        high = {"samples": MAX_SAMPLES, "boxes": MAX_BOXES, "workers": MAX_WORKERS}.get(kind)
        if kind == "seconds" and not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"expected {low_name}, got {text!r}")
        if high is not None and not 1 <= value <= high:
            raise argparse.ArgumentTypeError(f"expected {low_name} (1..{high}), got {text!r}")
        return value

    parse.__name__ = kind
    return parse


def pytest_addoption(parser):
    """Add ``--sdc-time-limit``, ``--sdc-samples``, ``--sdc-max-boxes``, ``--sdc-workers``."""
    group = parser.getgroup("sdc", "SDC factorisation files (*.sdc.toml)")
    group.addoption(
        "--sdc-time-limit",
        type=_bounded("seconds", "a positive, finite number of seconds"),
        default=DEFAULT_TIME_LIMIT,
        metavar="SECONDS",
        help="bound on each *.sdc.toml file's check, loading included "
        f"(default {DEFAULT_TIME_LIMIT:g}; a file's [check] time_limit replaces it)",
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
    group.addoption(
        "--sdc-workers",
        type=_bounded("workers", "an integer"),
        default=None,
        metavar="N",
        help="processes of each file's branch and bound (default: 1 under pytest-xdist, "
        "else one per core)",
    )


def pytest_configure(config):
    """Register the ``sdc`` marker."""
    config.addinivalue_line("markers", f"{MARKER}: an item of a *.sdc.toml file (the SDC checker)")


def pytest_collect_file(parent, file_path: Path):
    """Collect ``*.sdc.toml`` files."""
    if file_path.name.endswith(SUFFIX):
        return SDCFile.from_parent(parent, path=file_path)
    return None


#: The items of a file: ``load``, then one per property (what the checker reports),
#: then ``verdict`` when the file's ``[check]`` table expects one.
ITEMS = ("load", *PROPERTIES)


def _xdist_run(config) -> str | None:
    """The test run's id shared by every pytest-xdist worker, or ``None`` outside xdist."""
    workerinput = getattr(config, "workerinput", None)
    return None if workerinput is None else str(workerinput.get("testrunuid", "")) or None


@contextlib.contextmanager
def _locked(path: Path):
    """Hold an exclusive lock on ``path`` (POSIX ``flock``; elsewhere, no lock: each
    worker then checks the file itself)."""
    try:
        import fcntl
    except ImportError:
        yield
        return
    with open(path, "a+b") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


class SDCFile(pytest.File):
    """One factorisation file: loaded and checked once, in a child process, on the first
    item that runs (never during collection, which has no time limit)."""

    _outcome = None
    table: CheckTable | None = None

    def collect(self):
        # only the [check] table is read here (tomllib, size-bounded); a file that does
        # not parse gets the default items, and its load item says why
        self.table = read_check_table(self.path, MAX_FILE) or CheckTable()
        names = ITEMS + (("verdict",) if self.table.expect is not None else ())
        for name in names:
            item = SDCItem.from_parent(self, name=name)
            item.add_marker(MARKER)
            yield item

    def request(self):
        """The check's :class:`~analysis.sdc._request.CheckRequest` from the options."""
        from vehicle_workbench.analysis.sdc._request import CheckRequest

        config = self.config
        workers = config.getoption("sdc_workers")
        if workers is None and _xdist_run(config) is not None:
            workers = 1  # the xdist workers already use the cores
        table = self.table or CheckTable()
        return CheckRequest(
            time_limit=table.time_limit or config.getoption("sdc_time_limit"),
            samples=config.getoption("sdc_samples"),
            max_boxes=config.getoption("sdc_max_boxes"),
            workers=workers,
            isolate=True,
        )

    def outcome(self):
        """The isolated run (the report, or the loader's message), computed once: once
        per session, and once across pytest-xdist workers (module docstring)."""
        if self._outcome is None:
            from vehicle_workbench.analysis.sdc._runner import run_check

            request = self.request()
            run = _xdist_run(self.config)
            if run is None:
                self._outcome = run_check(self.path, request)
            else:
                self._outcome = self._shared(run, request, run_check)
        return self._outcome

    def _shared(self, run: str, request, run_check):
        """The outcome through a folder private to this test run: the first worker to
        get the lock checks the file and leaves the outcome there, the others read it."""
        folder = (
            Path(tempfile.gettempdir())
            / f"sdc-plugin-{os.getuid() if hasattr(os, 'getuid') else 0}-{run}"
        )
        folder.mkdir(mode=0o700, exist_ok=True)
        if folder.is_symlink() or (hasattr(os, "getuid") and folder.stat().st_uid != os.getuid()):
            return run_check(self.path, request)  # not ours: check it here
        key = hashlib.sha256(
            repr((str(self.path.resolve()), request)).encode()
            + (self.path.read_bytes() if self.path.is_file() else b"")
        ).hexdigest()
        done = folder / f"{key}.pickle"
        with _locked(folder / f"{key}.lock"):
            if done.is_file():
                with open(done, "rb") as fh:
                    return pickle.load(fh)  # written by a worker of this run, above
            outcome = run_check(self.path, request)
            tmp = done.with_suffix(".tmp")
            try:
                with open(tmp, "wb") as fh:
                    pickle.dump(outcome, fh)
                os.replace(tmp, done)
            except (OSError, pickle.PicklingError, TypeError, AttributeError):
                pass  # the others check it themselves
            return outcome


class SDCItem(pytest.Item):
    """One property of one file (``arm.sdc.toml::controllability``), its ``load``, or
    the ``verdict`` its ``[check]`` table expects."""

    def runtest(self):
        """Raise :class:`SDCAssertionError` when the property falls short."""
        from vehicle_workbench.analysis.sdc._assert import property_problem

        table = self.parent.table or CheckTable()
        if self.name in table.skip:
            pytest.skip(f"{self.name}: skipped by the file's [check] table")
        outcome = self.parent.outcome()
        name = _escaped(self.parent.path.name)
        if outcome.bad_input is not None:
            if self.name == "load":
                raise SDCAssertionError(f"load: {name} cannot be loaded: {outcome.bad_input}")
            pytest.skip("not checked: the file cannot be loaded (see its load item)")
        if outcome.internal_error is not None:
            raise SDCAssertionError(
                f"{self.name}: internal error of the checker: {outcome.internal_error} "
                "(please report)"
            )
        report = outcome.report
        loaded = bool(report.model.names)  # else the stand-in of a file not loaded in time
        if self.name == "load":
            if not loaded:
                raise SDCAssertionError(f"load: {name} did not load: {report['identity'].detail}")
            return
        if not loaded:
            pytest.skip("not checked: the file did not finish loading (see its load item)")
        if self.name == "verdict":
            if report.verdict != table.expect:
                raise SDCAssertionError(
                    f"verdict: {report.verdict}, the file's [check] table expects {table.expect}"
                )
            return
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
        if problem and table.expect not in (None, "pass"):
            pytest.xfail(f"{problem.splitlines()[0]} (expected: [check] expect = {table.expect})")
        if problem:
            raise SDCAssertionError(problem)

    def repr_failure(self, excinfo, style=None):
        """The failure as text: its first line names the property, its status and why
        (what the ``-ra`` summary shows), the next lines the evidence."""
        if isinstance(excinfo.value, SDCAssertionError):
            return str(excinfo.value)
        return super().repr_failure(excinfo, style)

    def reportinfo(self):
        """The file and the item's name: pytest shows the node id as it is
        (``models/arm.sdc.toml::identity``), so it can be pasted back."""
        return self.path, None, self.name


def _escaped(text: str) -> str:
    """A file name for a one-line report: control characters (a newline) escaped."""
    return text if text.isprintable() else text.encode("unicode_escape").decode("ascii")
