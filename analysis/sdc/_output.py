"""Text, JSON and Markdown forms of a ``check-sdc`` report.

The JSON document (the form outside tools read; its keys are fixed)::

    {"name", "verdict": "pass"|"fail"|"unknown",
     "properties": [{"name", "status": "proved"|"refuted"|"unknown"|"sampled", "detail",
                     "counterexample": {state: value} | null, "certified_fraction": 0..1,
                     "seconds"}]}

``certified_fraction`` is the share of the domain's volume on which the property is
proved (1 for a symbolic proof, 0 for the sampled Riccati property; for the
equilibrium, a claim about one point, 1 when it is proved).

In the text and Markdown forms every name and detail is printed through
:func:`printable` (control characters escaped: a name could otherwise print a line of
its own, such as a forged verdict), and in Markdown the model's name is also escaped
as Markdown; the JSON escapes them itself.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from vehicle_workbench.analysis.sdc._checker import SDCReport
from vehicle_workbench.analysis.sdc._properties import percent
from vehicle_workbench.proofs.safe_io import atomic_write_text

__all__ = ["as_json", "text", "markdown", "write_json", "write_markdown", "printable"]


def printable(value) -> str:
    """``str(value)`` with every control or invisible character escaped (``\\n``, ``\\x1b``).

    Printable text (Unicode letters and symbols included) is unchanged.

    Parameters
    ----------
    value : object
        A name, a path or a detail.

    Returns
    -------
    str
        One line of printable text.

    Examples
    --------
    >>> printable("pendulum"), printable("p\\nverdict: pass")
    ('pendulum', 'p\\\\nverdict: pass')
    """
    text = str(value)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


def _md(value) -> str:
    """:func:`printable`, then Markdown's and HTML's special characters backslash-escaped."""
    return "".join("\\" + c if c in "\\`*_{}[]<>()#+!|&~" else c for c in printable(value))


def _share(value: float) -> float:
    """Rounded *down* to 6 digits: an incomplete certificate never reads 1."""
    if not math.isfinite(value) or value <= 0:
        return 0.0
    return 1.0 if value >= 1.0 else math.floor(value * 1e6) / 1e6


def as_json(report: SDCReport) -> dict[str, Any]:
    """The contract's JSON document of a report."""
    return {"name": report.model.name, "verdict": report.verdict,
            "properties": [{"name": p.name, "status": p.status, "detail": p.detail,
                            "counterexample": None if p.counterexample is None
                            else {k: float(v) for k, v in p.counterexample.items()},
                            "certified_fraction": _share(p.certified_fraction),
                            "seconds": round(p.seconds, 3)}
                           for p in report.properties]}


def _domain(report: SDCReport) -> str:
    return ", ".join(f"{printable(name)} ∈ [{float(lo):g}, {float(hi):g}]"
                     for name, (lo, hi) in zip(report.model.names, report.model.domain,
                                               strict=False))


def _why(report: SDCReport) -> str:
    decisive = ("identity", "stabilizability", "detectability", "riccati")
    if report.verdict == "fail":
        return "refuted: " + ", ".join(p.name for p in report.properties
                                       if p.name in decisive and p.status == "refuted")
    if report.verdict == "pass":
        return "identity, stabilizability and detectability proved, riccati sampled"
    return "not proved: " + ", ".join(p.name for p in report.properties
                                      if p.name in decisive
                                      and p.status not in ("proved", "sampled"))


def text(report: SDCReport) -> str:
    """One line per property (status, share certified, detail), counterexamples, verdict."""
    model = report.model
    lines = [f"check-sdc {printable(model.name)}: {model.n} states, {model.m} inputs, "
             "domain " + _domain(report)]
    for p in report.properties:
        share = f"{percent(p.certified_fraction):>9} certified"
        lines.append(f"  {p.name:<16} {p.status:<8} {share}  {p.seconds:6.2f} s  "
                     f"{printable(p.detail)}")
        if p.counterexample is not None:
            lines.append("      counterexample: " + ", ".join(
                f"{printable(k)} = {v!r}" for k, v in p.counterexample.items()))
            if p.exact_counterexample is not None:
                lines.append("      tested at (50 digits): " + ", ".join(
                    f"{printable(k)} = {printable(v)}"
                    for k, v in p.exact_counterexample.items()))
    limit = "" if report.time_limit is None else f", time limit {report.time_limit:g} s"
    lines.append(f"verdict: {report.verdict} ({_why(report)}); exit code {report.exit_code}; "
                 f"{report.seconds:.1f} s{limit}")
    return "\n".join(lines)


def markdown(report: SDCReport) -> str:
    """A Markdown report: verdict, a table of the properties, then each one in detail."""
    model = report.model
    out = [f"# check-sdc: {_md(model.name)}", "",
           f"**Verdict: {report.verdict}** ({_why(report)}); exit code {report.exit_code}; "
           f"{report.seconds:.1f} s.", "",
           f"Plant ẋ = f(x) + B(x)u with {model.n} states ({', '.join(map(_md, model.names))}) "
           f"and {model.m} inputs ({', '.join(map(_md, model.inputs))}); domain "
           f"{_domain(report)}.",
           "", "| property | status | certified | seconds | method |",
           "|---|---|---|---|---|"]
    for p in report.properties:
        out.append(f"| {p.name} | **{p.status}** | {percent(p.certified_fraction)} | "
                   f"{p.seconds:.2f} | {p.method} |")
    for p in report.properties:
        out += ["", f"## {p.name}: {p.status}", "", printable(p.detail)]
        if p.counterexample is not None:
            out += ["", "Counterexample (a state you can plug in):", "",
                    "| state | value | tested at |", "|---|---|---|"]
            exact = p.exact_counterexample or {}
            out += [f"| {_md(k)} | {v!r} | {printable(exact.get(k, repr(v)))} |"
                    for k, v in p.counterexample.items()]
    if model.parameters:
        out += ["", "## Parameters", "", ", ".join(f"{_md(k)} = {v}"
                                                  for k, v in model.parameters.items())]
    out += ["", "Statuses: proved = symbolic or rigorous interval arithmetic (arb) over the "
            "whole domain; refuted = a concrete counterexample; sampled = held at every "
            "sample (evidence, not a proof); unknown = neither (the detail says why).", ""]
    return "\n".join(out)


def write_json(path: Path, report: SDCReport) -> Path:
    """Write :func:`as_json` to ``path`` atomically (a temporary file, then a rename)."""
    path = Path(path)
    atomic_write_text(path, json.dumps(as_json(report), indent=1, ensure_ascii=False) + "\n")
    return path


def write_markdown(path: Path, report: SDCReport) -> Path:
    """Write :func:`markdown` to ``path`` atomically (a temporary file, then a rename)."""
    path = Path(path)
    atomic_write_text(path, markdown(report))
    return path
