r"""Requirements files and scenario files of ``workbench falsify``: TOML, read safely.

A **requirements file** names the loop, the requirement, the space and the search::

    system = "yaw"                 # the chapter-4 loop
    scheme = "RSMC"                # optional (RSMC or SMC)
    horizon = 10.0                 # optional: the runs' length (s)

    [requirement]
    name = "beta_bound"
    formula = "always[0,10] (abs(beta) <= 0.3678)"

    [space]                        # the system's keys, e.g. for "yaw":
    faults = [1, 3]
    onset = [1.0, 8.0]
    factor = [0.0, 1.2]

    [search]                       # optional
    budget = 300                   # runs per search (--budget overrides)
    seed = 0

A **scenario file** (what a campaign writes for a counterexample, what ``--replay``
reads) holds the same ``system``, ``scheme``, ``horizon`` and ``[requirement]``, and
a ``[scenario]`` table: the cell's name and every value of the point.

Parsing is :mod:`tomllib` (no code of the file runs; the formula goes to rtamt's
grammar), of a regular file of at most :data:`MAX_FILE_BYTES`; every unknown key,
wrong type or bad value is a :class:`~vehicle_workbench.proofs.infra.errors.FalsifyInputError`
naming the field.

Examples
--------
>>> text = 'system = "yaw"\n[requirement]\nname = "b"\nformula = "always[0,1] (beta <= 1)"\n'
>>> doc = parse_document(text, "x.toml")
>>> doc.system, doc.requirement_name, doc.space
('yaw', 'b', {})
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vehicle_workbench.proofs.infra.errors import FalsifyInputError
from vehicle_workbench.proofs.infra.safe_io import read_regular, regular_file_problem

__all__ = [
    "Document",
    "load_document",
    "parse_document",
    "MAX_FILE_BYTES",
    "scenario_text",
    "check_keys",
]

#: the largest requirements or scenario file read
MAX_FILE_BYTES = 64 * 1024
_TOP = {"system", "scheme", "horizon", "requirement", "space", "search", "scenario"}
_SEARCH = {"budget", "seed", "batch"}


@dataclass(frozen=True)
class Document:
    """A parsed requirements (or scenario) file."""

    path: str
    system: str
    scheme: str | None
    horizon: float | None
    requirement_name: str
    formula: str
    space: Mapping[str, Any]
    search: Mapping[str, int]
    scenario: Mapping[str, Any] | None = field(default=None)


def check_keys(table: Mapping[str, Any], known, where: str) -> None:
    """Refuse a key of ``table`` outside ``known`` (one message naming both)."""
    unknown = sorted(set(table) - set(known))
    if unknown:
        raise FalsifyInputError(f"{where}: unknown keys {unknown} (known: {', '.join(known)})")


def _number(
    value, where: str, *, integer: bool = False, lo: float = -math.inf, hi: float = math.inf
):
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or not math.isfinite(value) or not lo <= value <= hi:
        kind = "a whole number" if integer else "a finite number"
        raise FalsifyInputError(f"{where}: {kind} in [{lo:g}, {hi:g}], got {value!r}")
    return value


def _table(doc: Mapping, key: str, where: str) -> dict:
    value = doc.get(key, {})
    if not isinstance(value, dict):
        raise FalsifyInputError(f"{where}{key}: a table, got {type(value).__name__}")
    return value


def parse_document(text: str, path: str = "<string>", *, scenario: bool = False) -> Document:
    """Parse the text of a requirements file (``scenario``: of a scenario file)."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise FalsifyInputError(f"{path}: not valid TOML ({exc})") from None
    unknown = sorted(set(doc) - _TOP)
    if unknown:
        raise FalsifyInputError(
            f"{path}: unknown keys {unknown} (known: {', '.join(sorted(_TOP))})"
        )
    system = doc.get("system")
    if not isinstance(system, str) or not system:
        raise FalsifyInputError(f'{path}: system = "yaw" (the chapter-4 loop) is required')
    scheme = doc.get("scheme")
    if scheme is not None and not isinstance(scheme, str):
        raise FalsifyInputError(f"{path}: scheme must be a string")
    horizon = doc.get("horizon")
    if horizon is not None:
        horizon = float(_number(horizon, f"{path}: horizon", lo=1e-3, hi=60.0))
    req = _table(doc, "requirement", f"{path}: ")
    extra = sorted(set(req) - {"name", "formula"})
    if extra:
        raise FalsifyInputError(f"{path}: requirement: unknown keys {extra} (known: formula, name)")
    name, formula = req.get("name", "requirement"), req.get("formula")
    if not isinstance(name, str) or not name.isidentifier():
        raise FalsifyInputError(f"{path}: requirement.name must be an identifier, got {name!r}")
    if not isinstance(formula, str) or not formula.strip():
        raise FalsifyInputError(f"{path}: requirement.formula (an STL formula) is required")
    search = _table(doc, "search", f"{path}: ")
    extra = sorted(set(search) - _SEARCH)
    if extra:
        raise FalsifyInputError(
            f"{path}: search: unknown keys {extra} (known: {', '.join(sorted(_SEARCH))})"
        )
    checked = {}
    for key, value in search.items():
        checked[key] = int(
            _number(
                value,
                f"{path}: search.{key}",
                integer=True,
                lo=0 if key == "seed" else 1,
                hi=2**31 - 1 if key == "seed" else 10**6,
            )
        )
    sc = None
    if scenario:
        if "scenario" not in doc:
            raise FalsifyInputError(f"{path}: a scenario file needs a [scenario] table")
        sc = _table(doc, "scenario", f"{path}: ")
    elif "scenario" in doc:
        raise FalsifyInputError(f"{path}: [scenario] belongs in a scenario file (--replay)")
    return Document(
        path, system, scheme, horizon, name, formula, _table(doc, "space", f"{path}: "), checked, sc
    )


def load_document(path: Path, *, scenario: bool = False) -> Document:
    """Read and parse a file; one :class:`FalsifyInputError` for any problem."""
    problem = regular_file_problem(path, MAX_FILE_BYTES)
    raw = None if problem else read_regular(path, MAX_FILE_BYTES)
    if raw is None:
        raise FalsifyInputError(f"{path}: cannot read it ({problem or 'not a regular file'})")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise FalsifyInputError(f"{path}: not UTF-8 text") from None
    return parse_document(text, str(path), scenario=scenario)


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"no TOML form for {value!r}")


def scenario_text(
    system: str,
    scheme: str | None,
    horizon: float,
    name: str,
    formula: str,
    scenario: Mapping[str, Any],
    comment: str = "",
) -> str:
    """The TOML of a scenario file (floats written with :func:`repr`: they read back
    exactly)."""
    lines = [f"# {line}" for line in comment.splitlines()] + [f"system = {_toml_value(system)}"]
    if scheme is not None:
        lines.append(f"scheme = {_toml_value(scheme)}")
    lines += [
        f"horizon = {_toml_value(float(horizon))}",
        "",
        "[requirement]",
        f"name = {_toml_value(name)}",
        f"formula = {_toml_value(formula)}",
        "",
        "[scenario]",
    ]
    lines += [f"{k} = {_toml_value(v)}" for k, v in scenario.items()]
    return "\n".join(lines) + "\n"
