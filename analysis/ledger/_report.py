"""Ledger output: the terminal table, the JSON form and ``report.md``.

The JSON document (``workbench verify --json``, described by ``claims.schema.json``):
``{"schema": 1, "interpretation": {section: {option: value}}, "claims": [row, ...]}``
with one row per claim: ``id``, ``chapter``, ``source``, ``statement``, ``thesis``
(the printed value as JSON), ``value``, ``status``, ``method``, ``detail``, ``seconds``
and ``figures``.  Non-finite floats are written as strings.
"""

from __future__ import annotations

import json
import math
import shutil
from collections import Counter
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from vehicle_workbench.analysis.ledger._registry import LEDGER_STATUSES, Ledger, Result
from vehicle_workbench.proofs.infra.interpretation import Interpretation
from vehicle_workbench.proofs.infra.safe_io import atomic_write_text

__all__ = ["format_value", "table", "summary", "to_json", "write_json", "write_markdown"]

SCHEMA_VERSION = 1


def format_value(value: Any, width: int | None = None) -> str:
    """Compact text for a ledger value (6 significant digits for numbers).

    Parameters
    ----------
    value : Any
        ``None``, a bool, number, string, mapping or sequence (formatted recursively;
        a mapping inside a mapping in parentheses).
    width : int or None
        Cut to this many characters, ending in ``…``.

    Returns
    -------
    str
        The text; a float keeps more digits where 6 would print a non-integer as an
        integer.

    Examples
    --------
    >>> format_value({"J": 0.123456789, "ok": True}), format_value(0.99999981)
    ('J=0.123457, ok=true', '0.99999981')
    >>> format_value("a long statement", width=6)
    'a lon…'
    """
    if value is None:
        text = "-"
    elif isinstance(value, bool):
        text = str(value).lower()
    elif isinstance(value, int):
        text = str(value)
    elif isinstance(value, float):
        text = _short_float(value)
    elif isinstance(value, dict):
        text = ", ".join(
            f"{k}=({format_value(v)})" if isinstance(v, dict) and v else f"{k}={format_value(v)}"
            for k, v in value.items()
        )
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(format_value(v) for v in value) + "]"
    else:
        text = str(value)
    if width is not None and len(text) > width:
        text = text[: width - 1] + "…"
    return text


def _short_float(value: float) -> str:
    """6 significant digits, more where rounding would print a non-integer as an
    integer (0.99999981 must not read ``1``: it is a certified fraction below 1)."""
    if not math.isfinite(value):
        return str(value)
    for digits in (6, 9, 12, 17):
        text = f"{value:.{digits}g}"
        shown = float(text)
        if shown == value or shown != int(shown):
            return text
    return repr(value)


def _seed_says(result: Result) -> str:
    # the seed's own digits, not a re-formatted float
    printed = result.claim.printed
    if printed is None:
        return result.claim.statement
    if isinstance(printed, dict):
        return ", ".join(f"{k}={v}" for k, v in printed.items())
    return str(printed)


def table(results: Iterable[Result]) -> str:
    """The ledger as a fixed-width text table, as wide as the terminal.

    Parameters
    ----------
    results : iterable of Result
        The rows, in order; the workbench's added claims get a section line.

    Returns
    -------
    str
        A header, a rule and one line per row (id, the seed says, the workbench finds,
        status, seconds).

    Examples
    --------
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> claim = Claim("X.demo", 3, "§0", "a statement", "1.0")
    >>> lines = table([Result(claim, 1.02, "reproduced", "", "", 0.5)]).splitlines()
    >>> lines[0].split()[:2], lines[2].split()
    (['id', 'the'], ['X.demo', '1.0', '1.02', 'reproduced', '0.50'])
    """
    cols = shutil.get_terminal_size((140, 24)).columns
    seed_w = max(20, min(44, (cols - 50) // 2))
    find_w = max(20, cols - 50 - seed_w)
    head = (
        f"{'id':<24} {'the seed says':<{seed_w}} {'the workbench finds':<{find_w}} "
        f"{'status':<13} {'s':>6}"
    )
    lines = [head, "-" * len(head)]
    for r in results:
        if r.claim.added and _ADDED_TITLE not in lines:
            lines.append(_ADDED_TITLE)
        lines.append(
            f"{r.claim.id:<24} {format_value(_seed_says(r), seed_w):<{seed_w}} "
            f"{format_value(r.value, find_w):<{find_w}} {r.status:<13} "
            f"{r.seconds:6.2f}"
        )
    return "\n".join(lines)


_ADDED_TITLE = "-- added by the workbench: findings beyond the seed's own statements --"


def summary(results: list[Result]) -> str:
    """One line of counts by status, e.g. ``3 reproduced, 1 differs, 30 pending``.

    Parameters
    ----------
    results : list of Result
        The rows.

    Returns
    -------
    str
        The counts in the order of :data:`LEDGER_STATUSES`, zeros left out.

    Examples
    --------
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> claim = Claim("X.demo", 3, "§0", "a statement")
    >>> summary([Result(claim, 1, "reproduced", "", "", 0.1),
    ...          Result(claim, None, "pending", "", "", 0.0)])
    '2 claims: 1 reproduced, 1 pending (pending: no check implemented yet)'
    """
    counts = Counter(r.status for r in results)
    parts = [f"{counts[s]} {s}" for s in LEDGER_STATUSES if counts[s]]
    line = f"{len(results)} claims: " + ", ".join(parts)
    if counts["pending"]:
        line += " (pending: no check implemented yet)"
    return line


def to_json(results: Iterable[Result], interpretation: Interpretation) -> dict[str, Any]:
    """The JSON document of a ledger run (the form of the module docstring).

    Parameters
    ----------
    results : iterable of Result
        The rows.
    interpretation : Interpretation
        The options the run was computed under.

    Returns
    -------
    dict
        ``{"schema": 1, "interpretation": ..., "claims": [...]}`` (non-finite floats
        are left as they are; :func:`write_json` writes them as strings).

    Examples
    --------
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> from vehicle_workbench.proofs.infra.interpretation import Interpretation, Option
    >>> table = {"loop": {"gain": Option(1.0, None, float, "a number", "the gain")}}
    >>> claim = Claim("X.demo", 3, "§0", "a statement")
    >>> doc = to_json([Result(claim, 2.0, "gap", "", "", 0.1)], Interpretation({}, table))
    >>> doc["schema"], doc["interpretation"], doc["claims"][0]["status"]
    (1, {'loop': {'gain': 1.0}}, 'gap')
    """
    return {
        "schema": SCHEMA_VERSION,
        "interpretation": interpretation.as_dict(),
        "claims": [r.as_json() for r in results],
    }


def _finite(obj: Any) -> Any:
    # JSON has no NaN/inf: write them as strings rather than emit invalid JSON
    if isinstance(obj, float) and not math.isfinite(obj):
        return str(obj)
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    return obj


def write_json(path: Path, results: Iterable[Result], interpretation: Interpretation) -> None:
    """Write :func:`to_json` to ``path`` (parent directories made), valid JSON.

    Parameters
    ----------
    path : pathlib.Path or str
        The file.
    results : iterable of Result
        The rows.
    interpretation : Interpretation
        The options the run was computed under.

    Examples
    --------
    >>> import json, tempfile
    >>> from pathlib import Path
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> from vehicle_workbench.proofs.infra.interpretation import Interpretation
    >>> claim = Claim("X.demo", 3, "§0", "a statement")
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write_json(Path(tmp) / "out" / "claims.json",
    ...                [Result(claim, float("nan"), "gap", "", "", 0.1)],
    ...                Interpretation({}, {}))
    ...     json.loads((Path(tmp) / "out" / "claims.json").read_text())["claims"][0]["value"]
    'nan'
    """
    atomic_write_text(
        Path(path),
        json.dumps(_finite(to_json(results, interpretation)), indent=1, allow_nan=False) + "\n",
    )


def write_markdown(
    ledger: Ledger,
    report_dir: Path,
    results: list[Result],
    interpretation: Interpretation,
    total: int | None = None,
    matrix: Any = None,
) -> Path:
    """Write ``report.md`` for a reader who never opens the code.

    The layout (:mod:`analysis.ledger._markdown`): a summary of the findings, a legend
    of the status words and method classes, the provenance of the run, a table of
    contents, one table per chapter and one for the claims the workbench added (short
    cells, relative deviation, method class; each id links to its section), a section
    per claim (why this status, method, detail, figures with captions), the claim ×
    option matrix (or a line saying it was not computed) and links to the notebooks.
    Called after every claim, so a long run leaves a readable partial report.

    Parameters
    ----------
    ledger : Ledger
        The ledger of the run (its introduction, chapters and notebooks).
    report_dir : pathlib.Path or str
        The report directory (made if missing); figures are relative to it.
    results : list of Result
        The rows so far.
    interpretation : Interpretation
        The options the run was computed under.
    total : int or None
        The number of claims the run will have (a partial report says so).
    matrix : OptionMatrix or None
        The claim × option matrix of :func:`analysis.ledger._matrix.option_matrix`, or
        ``None`` when it was not computed.

    Returns
    -------
    pathlib.Path
        ``report_dir / "report.md"``.

    Examples
    --------
    >>> import tempfile
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> claim = Claim("X.demo", 3, "§0", "a statement")
    >>> demo = Ledger("a demo", {claim.id: claim}, "no.such.package", {})
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = write_markdown(demo, tmp, [Result(claim, 1, "reproduced", "", "ok", 0.1)],
    ...                           demo.default_interpretation(), total=2)
    ...     path.read_text().splitlines()[2]
    '*In progress: 1 of 2 claims done.*'
    """
    from vehicle_workbench.analysis.ledger._markdown import render_markdown

    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    path = report_dir / "report.md"
    atomic_write_text(
        path, render_markdown(ledger, results, interpretation, total, matrix, report_dir)
    )
    return path
