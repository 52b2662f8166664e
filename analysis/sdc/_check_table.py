"""The optional ``[check]`` table of a model file: what its check is expected to give.

A file's own test settings, read by the pytest plugin (and validated by the loader, so
that ``workbench check-sdc`` refuses a bad one too; the command line otherwise ignores
it)::

    [check]
    expect = "fail"             # the verdict the file is meant to get: pass, fail, unknown
    skip = ["riccati"]          # properties not to report (skipped items)
    time_limit = 60             # seconds for this file (instead of --sdc-time-limit)

A file meant to fail (a gallery example of a wrong factorisation) says ``expect =
"fail"``: its properties that fall short are expected failures, and an item
``verdict`` checks that the verdict is the one expected.

The module imports the standard library, the error types and the property names
only: the plugin reads the table while collecting, before anything heavy is imported.

Examples
--------
>>> check_table({"check": {"expect": "fail", "skip": ["riccati"]}})
CheckTable(expect='fail', skip=('riccati',), time_limit=None)
>>> check_table({}).expect is None
True
>>> check_table({"check": {"expect": "maybe"}})
Traceback (most recent call last):
...
vehicle_workbench.proofs.infra.errors.SDCFileError: check.expect: expected one of pass, ...
"""

from __future__ import annotations

import math
import numbers
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vehicle_workbench.analysis.sdc._result import PROPERTIES
from vehicle_workbench.proofs.infra.errors import SDCFileError
from vehicle_workbench.proofs.infra.safe_io import read_regular

__all__ = ["CheckTable", "VERDICTS", "check_table", "read_check_table"]

#: The verdicts a file can expect.
VERDICTS = ("pass", "fail", "unknown")
_KEYS = ("expect", "skip", "time_limit")


@dataclass(frozen=True)
class CheckTable:
    """A file's ``[check]`` table, validated (module docstring).

    Attributes
    ----------
    expect : str or None
        The verdict the file is meant to get (``None``: not said; ``pass`` is required).
    skip : tuple of str
        Properties whose items are skipped.
    time_limit : float or None
        Seconds for this file's check (``None``: the session's limit).

    Examples
    --------
    >>> CheckTable().skip, CheckTable(expect="unknown").expect
    ((), 'unknown')
    """

    expect: str | None = None
    skip: tuple[str, ...] = ()
    time_limit: float | None = None


def check_table(doc: Mapping[str, Any]) -> CheckTable:
    """The ``[check]`` table of a parsed file, or :class:`SDCFileError` naming the field.

    Parameters
    ----------
    doc : mapping
        The file as :mod:`tomllib` parsed it.

    Returns
    -------
    CheckTable
        The table's settings (all defaults when the file has none).

    Raises
    ------
    SDCFileError
        For a table that is not one, an unknown key, a verdict or property that does
        not exist, or a time limit that is not a positive, finite number.

    Examples
    --------
    >>> check_table({"check": {"time_limit": 30}}).time_limit
    30.0
    >>> check_table({"check": {"skip": ["lyapunov"]}})
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.SDCFileError: check.skip[0]: 'lyapunov' is not ...
    """
    table = doc.get("check")
    if table is None:
        return CheckTable()
    if not isinstance(table, dict):
        raise SDCFileError("check", "expected a table ([check])")
    extra = sorted(set(table) - set(_KEYS))
    if extra:
        raise SDCFileError(f"check.{extra[0]}", "unknown key (expected " + ", ".join(_KEYS) + ")")
    expect = table.get("expect")
    if expect is not None and expect not in VERDICTS:
        raise SDCFileError(
            "check.expect", "expected one of " + ", ".join(VERDICTS) + f", got {expect!r}"
        )
    skip = table.get("skip", [])
    if not isinstance(skip, list):
        raise SDCFileError("check.skip", "expected a list of property names")
    for i, name in enumerate(skip):
        if name not in PROPERTIES:
            raise SDCFileError(
                f"check.skip[{i}]",
                f"{name!r} is not a property (the properties: {', '.join(PROPERTIES)})",
            )
    limit = table.get("time_limit")
    if limit is not None:
        if isinstance(limit, bool) or not isinstance(limit, numbers.Real):
            raise SDCFileError("check.time_limit", "expected a number of seconds")
        limit = float(limit)
        if not (math.isfinite(limit) and limit > 0):
            raise SDCFileError("check.time_limit", "must be a positive, finite number of seconds")
    return CheckTable(expect, tuple(skip), limit)


def read_check_table(path: Path, limit: int) -> CheckTable | None:
    """The ``[check]`` table of the file at ``path``, or ``None`` when the file cannot be
    read or parsed here (its ``load`` item then reports why) or the table is invalid.

    Parameters
    ----------
    path : Path
        The model file (read only if it is a regular file of at most ``limit`` bytes).
    limit : int
        The loader's size bound.

    Returns
    -------
    CheckTable or None
        The table; ``None`` for anything the loader will report.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = Path(folder) / "m.sdc.toml"
    ...     _ = path.write_text('[check]\\nexpect = "fail"\\n')
    ...     read_check_table(path, 10_000).expect
    'fail'
    """
    try:
        raw = read_regular(Path(path), limit)
        if raw is None:
            return None
        return check_table(tomllib.loads(raw.decode("utf-8")))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError, MemoryError):
        return None  # the loader reports it, in the child, as the file's load item
