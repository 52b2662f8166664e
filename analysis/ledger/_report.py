"""Ledger output: the terminal table, the JSON form (``claims.md``) and ``report.md``."""
from __future__ import annotations

import json
import math
import shutil
import textwrap
from collections import Counter
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from vehicle_workbench.analysis.ledger._registry import STATUSES, Result
from vehicle_workbench.proofs.options import Interpretation

__all__ = ["format_value", "table", "summary", "to_json", "write_json", "write_markdown"]

SCHEMA_VERSION = 1


def format_value(value: Any, width: int | None = None) -> str:
    """Compact text for a ledger value (6 significant digits for numbers)."""
    if value is None:
        text = "-"
    elif isinstance(value, bool):
        text = str(value).lower()
    elif isinstance(value, int):
        text = str(value)
    elif isinstance(value, float):
        text = _short_float(value)
    elif isinstance(value, dict):
        text = ", ".join(f"{k}={format_value(v)}" for k, v in value.items())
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
    """The ledger as a fixed-width text table."""
    cols = shutil.get_terminal_size((140, 24)).columns
    seed_w = max(20, min(44, (cols - 50) // 2))
    find_w = max(20, cols - 50 - seed_w)
    head = f"{'id':<24} {'the seed says':<{seed_w}} {'the workbench finds':<{find_w}} " \
           f"{'status':<13} {'s':>6}"
    lines = [head, "-" * len(head)]
    for r in results:
        if r.claim.added and _ADDED_TITLE not in lines:
            lines.append(_ADDED_TITLE)
        lines.append(f"{r.claim.id:<24} {format_value(_seed_says(r), seed_w):<{seed_w}} "
                     f"{format_value(r.value, find_w):<{find_w}} {r.status:<13} "
                     f"{r.seconds:6.2f}")
    return "\n".join(lines)


_ADDED_TITLE = "-- added by the workbench: findings beyond the seed's own statements --"


def summary(results: list[Result]) -> str:
    """One line of counts by status, e.g. ``3 reproduced, 1 differs, 30 pending``."""
    counts = Counter(r.status for r in results)
    parts = [f"{counts[s]} {s}" for s in STATUSES if counts[s]]
    line = f"{len(results)} claims: " + ", ".join(parts)
    if counts["pending"]:
        line += " (pending: no check implemented yet)"
    return line


def to_json(results: Iterable[Result], interpretation: Interpretation) -> dict[str, Any]:
    """The machine form of ``shared/spec/claims.md``."""
    return {"schema": SCHEMA_VERSION, "interpretation": interpretation.as_dict(),
            "claims": [r.as_json() for r in results]}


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
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_finite(to_json(results, interpretation)), indent=1,
                               allow_nan=False) + "\n")


def write_markdown(report_dir: Path, results: list[Result], interpretation: Interpretation,
                   total: int | None = None) -> Path:
    """Write ``report.md``: the table, then one section per claim with its figures.

    Called after every claim, so a long run leaves a readable partial report;
    ``total`` is the number of claims the run will have.
    """
    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    out = ["# Claims ledger report", ""]
    if total is not None and len(results) < total:
        out += [f"*In progress: {len(results)} of {total} claims done.*", ""]
    added_started = False
    out += ["Interpretation: " + "; ".join(
        f"{sec}: " + ", ".join(f"{k}={v}" for k, v in opts.items())
        for sec, opts in interpretation.as_dict().items()), "", summary(results), "",
        "| id | the seed says | the workbench finds | status | s |",
        "|---|---|---|---|---|"]
    for r in results:
        if r.claim.added and not added_started:
            added_started = True
            out.append("| *added by the workbench* | | | | |")
        out.append(f"| {r.claim.id} | {_md(format_value(_seed_says(r)))} | "
                   f"{_md(format_value(r.value))} | **{r.status}** | {r.seconds:.2f} |")
    out.append("")
    added_started = False
    for r in results:
        if r.claim.added and not added_started:
            added_started = True
            out += ["# Added by the workbench", "",
                    "Findings beyond the seed's own statements: each statement says what "
                    "the workbench tested.", ""]
        out += [f"## {r.claim.id}: {r.status}", "",
                f"*{r.claim.source}.* The seed: {r.claim.statement}.", ""]
        if r.method:
            out += [f"Method: {r.method}.", ""]
        out += [textwrap.fill(r.detail, 100), ""]
        out += [f"![{r.claim.id}]({fig})" for fig in r.figures]
        if r.figures:
            out.append("")
    path = report_dir / "report.md"
    path.write_text("\n".join(out))
    return path


def _md(text: str) -> str:
    return text.replace("|", "\\|")
