"""Text, JSON and Markdown forms of a ``check-sdc`` report.

The JSON document (the form outside tools read; its keys are fixed)::

    {"name", "verdict": "pass"|"fail"|"unknown", "exit_code": 0|1|3, "seconds",
     "time_limit": seconds | null, "domain": {state: [low, high]},
     "parameters": {name: value}, "version": {"package", "commit"?},
     "properties": [{"name", "status": "proved"|"refuted"|"unknown"|"sampled", "detail",
                     "method", "counterexample": {state: value} | null,
                     "counterexample_exact": {state: "50-digit decimal"} | null,
                     "certified_fraction": 0..1, "seconds"}]}

``domain`` and ``parameters`` are the model's exact values as given: an integer or a
number a float holds exactly (``0.5``, ``-5.0``) as a JSON number, any other exact
constant (``"5/7"``, ``"pi/2"``) as its text.  ``version`` holds the package's version
and, where the package sits in a git checkout, its commit (the key is left out when
git cannot say).  ``method`` names how the status was established (the minor or
certificate used); ``counterexample_exact`` is the state as tested, to 50 digits.

``certified_fraction`` is the share of the domain's volume on which the property is
proved (1 for a symbolic proof, 0 for the sampled Riccati property; for the
equilibrium, a claim about one point, 1 when it is proved).

In the text and Markdown forms every name and detail is printed through
:func:`printable` (control characters escaped: a name could otherwise print a line of
its own, such as a forged verdict), and in Markdown the model's name is also escaped
as Markdown; the JSON escapes them itself.
"""

from __future__ import annotations

import functools
import importlib.metadata
import json
import math
import subprocess
from pathlib import Path
from typing import Any

import sympy as sp

from vehicle_workbench.analysis.sdc._properties import percent
from vehicle_workbench.analysis.sdc._report import SDCReport
from vehicle_workbench.proofs.infra.safe_io import atomic_write_text

__all__ = [
    "as_json",
    "json_text",
    "text",
    "markdown",
    "write_json",
    "write_markdown",
    "printable",
    "json_number",
    "version",
    "label",
    "evidence",
]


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
    return "".join(
        c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text
    )


def _md(value) -> str:
    """:func:`printable`, then Markdown's and HTML's special characters backslash-escaped."""
    return "".join("\\" + c if c in "\\`*_{}[]<>()#+!|&~" else c for c in printable(value))


def _share(value: float, complete: bool = True) -> float:
    """Rounded *down* to 6 digits: an incomplete certificate (``complete`` False: not
    proved) never reads 1."""
    if not math.isfinite(value) or value <= 0:
        return 0.0
    if value >= 1.0:
        return 1.0 if complete else 0.999999
    return math.floor(value * 1e6) / 1e6


#: The distribution whose version the JSON reports.
DISTRIBUTION = "vehicle-sdre-workbench"


def json_number(value) -> int | float | str:
    """An exact constant as JSON: a number where that is exact, else its text.

    Parameters
    ----------
    value : sympy.Expr
        An exact constant (a domain bound or a parameter).

    Returns
    -------
    int or float or str
        An integer as ``int``; a rational a float holds exactly and prints back to
        (``1/2``, ``1/10`` read from ``0.1``) as ``float``; anything else (``5/7``,
        ``pi/2``) as sympy's text of it.

    Examples
    --------
    >>> import sympy as sp
    >>> json_number(sp.Integer(-5)), json_number(sp.Rational(1, 10)), json_number(-sp.pi)
    (-5, 0.1, '-pi')
    >>> json_number(sp.Rational(5, 7))
    '5/7'
    """
    value = sp.sympify(value)
    if value.is_Integer:
        return int(value)
    if value.is_Rational:
        approx = float(value)
        if math.isfinite(approx) and sp.Rational(repr(approx)) == value:
            return approx
    return str(value)


@functools.lru_cache(maxsize=1)
def version() -> dict[str, str]:
    """The package's version and, where known, the git commit of its checkout.

    Returns
    -------
    dict of str to str
        ``{"package": version}`` (``"not installed"`` without package metadata), with
        ``"commit"`` (``git rev-parse HEAD`` in the package's folder) when git answers;
        the commit is silently left out otherwise.

    Examples
    --------
    >>> sorted(version())[-1], isinstance(version()["package"], str)
    ('package', True)
    """
    try:
        out = {"package": importlib.metadata.version(DISTRIBUTION)}
    except importlib.metadata.PackageNotFoundError:
        out = {"package": "not installed"}
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return out
    commit = head.stdout.strip()
    if (
        head.returncode == 0
        and len(commit) in (40, 64)
        and all(c in "0123456789abcdef" for c in commit)
    ):
        out["commit"] = commit
    return out


def _exact_state(p) -> dict[str, str] | None:
    """The counterexample as tested, as 50-digit strings (the floats' own values if none)."""
    if p.counterexample is None:
        return None
    exact = p.exact_counterexample or {}
    return {
        k: str(exact[k]) if k in exact else str(sp.Float(float(v), 50))
        for k, v in p.counterexample.items()
    }


def as_json(report: SDCReport) -> dict[str, Any]:
    """The JSON document of a report (module docstring).

    Parameters
    ----------
    report : SDCReport
        From :func:`~analysis.sdc._checker.check_sdc`.

    Returns
    -------
    dict
        The document: verdict, exit code, timing, domain, parameters and version at the
        top level, then one entry per property.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._checker import check_sdc
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]],
    ...                   domain={x: (-1, sp.Rational(5, 7))})
    >>> doc = as_json(check_sdc(model, samples=4, max_boxes=50))
    >>> doc["verdict"], doc["exit_code"], doc["domain"], doc["properties"][0]["method"]
    ('pass', 0, {'x': [-1, '5/7']}, 'symbolic identity (sympy)')
    """
    model = report.model
    return {
        "name": model.name,
        "verdict": report.verdict,
        "exit_code": report.exit_code,
        "seconds": round(report.seconds, 3),
        "time_limit": report.time_limit,
        "domain": {
            name: [json_number(lo), json_number(hi)]
            for name, (lo, hi) in zip(model.names, model.domain, strict=False)
        },
        "parameters": {k: json_number(v) for k, v in model.parameters.items()},
        "version": version(),
        "properties": [
            {
                "name": p.name,
                "status": p.status,
                "detail": p.detail,
                "method": p.method,
                "counterexample": None
                if p.counterexample is None
                else {k: float(v) for k, v in p.counterexample.items()},
                "counterexample_exact": _exact_state(p),
                "certified_fraction": _share(p.certified_fraction, p.status == "proved"),
                "certificate": p.extra.get("certificate_json"),
                **(
                    {"counterexample_canonical": p.extra["exact_state"]}
                    if "exact_state" in p.extra
                    else {}
                ),
                **({"defect": p.extra["defect"]} if "defect" in p.extra else {}),
                "seconds": round(p.seconds, 3),
            }
            for p in report.properties
        ],
    }


def _count(k: int, noun: str) -> str:
    return f"{k} {noun}" if k == 1 else f"{k} {noun}s"


def _bound(v) -> str:
    """A domain bound as it is: a decimal that is the rational exactly (``2.5``), else
    the fraction (``355/113``, not its six-digit rounding, which would read as pi), else
    a long fraction's 17 digits marked as approximate; a constant by name (``pi/2``)."""
    if not v.is_Rational:
        return printable(v)
    decimal = repr(float(v))
    if sp.Rational(decimal) == v and len(decimal) <= 20:
        return decimal.removesuffix(".0")
    fraction = f"{v.p}/{v.q}"
    return fraction if len(fraction) <= 30 else f"≈{float(v):.17g}"


def _domain(report: SDCReport) -> str:
    bound = _bound
    return ", ".join(
        f"{printable(name)} ∈ [{bound(lo)}, {bound(hi)}]"
        for name, (lo, hi) in zip(report.model.names, report.model.domain, strict=False)
    )


def _why(report: SDCReport) -> str:
    decisive = ("identity", "stabilizability", "detectability", "riccati")
    if report.verdict == "fail":
        return "refuted: " + ", ".join(
            p.name for p in report.properties if p.name in decisive and p.status == "refuted"
        )
    if report.verdict == "pass":
        return "identity, stabilizability and detectability proved, riccati sampled"
    return "not proved: " + ", ".join(
        p.name
        for p in report.properties
        if p.name in decisive and p.status not in ("proved", "sampled")
    )


def label(p) -> str:
    """A property's name in the text and Markdown tables: a refuted ``equilibrium`` reads
    ``equilibrium (information)``, since it never enters the verdict.

    Parameters
    ----------
    p : PropertyResult
        One property of a report.

    Returns
    -------
    str
        The name, with the note where it applies.

    Examples
    --------
    >>> from vehicle_workbench.analysis.sdc._properties import PropertyResult
    >>> label(PropertyResult("equilibrium", "refuted", "f(0) = 1", "symbolic", {"x": 0.0}))
    'equilibrium (information)'
    """
    if p.name == "equilibrium" and p.status == "refuted":
        return "equilibrium (information)"
    return p.name


def evidence(p) -> str:
    """What stands behind a property's status, in a few words (the tables' column).

    ``proved``: the share certified (100%); ``refuted``: a counterexample (the share
    certified elsewhere says nothing about the verdict); ``sampled``: samples, never a
    certified share; ``unknown``: the share the search certified before it stopped.

    Parameters
    ----------
    p : PropertyResult
        One property of a report.

    Returns
    -------
    str
        The column's text.

    Examples
    --------
    >>> from vehicle_workbench.analysis.sdc._properties import PropertyResult
    >>> evidence(PropertyResult("riccati", "sampled", "held at 8 states", "sampled"))
    'at samples'
    >>> evidence(PropertyResult("identity", "refuted", "residual 1", "arb", {"x": 0.5}))
    'counterexample'
    """
    if p.status == "refuted":
        return "counterexample"
    if p.status == "sampled":
        return "at samples"
    if p.status == "unknown" and p.certified_fraction <= 0:
        return "-"
    return f"{percent(p.certified_fraction, p.status == 'proved')} certified"


def text(report: SDCReport) -> str:
    """One line per property (status, its evidence, detail), counterexamples, verdict."""
    model = report.model
    lines = [
        f"check-sdc {printable(model.name)}: {_count(model.n, 'state')}, "
        f"{_count(model.m, 'input')}, "
        "domain " + _domain(report)
    ]
    for p in report.properties:
        lines.append(
            f"  {label(p):<16} {p.status:<8} {evidence(p):>19}  {p.seconds:6.2f} s  "
            f"{printable(p.detail)}"
        )
        if p.counterexample is not None:
            lines.append(
                "      counterexample: "
                + ", ".join(f"{printable(k)} = {v!r}" for k, v in p.counterexample.items())
            )
            if p.exact_counterexample is not None:
                lines.append(
                    "      tested at (50 digits): "
                    + ", ".join(
                        f"{printable(k)} = {printable(v)}"
                        for k, v in p.exact_counterexample.items()
                    )
                )
    limit = "" if report.time_limit is None else f", time limit {report.time_limit:g} s"
    lines.append(
        f"verdict: {report.verdict} ({_why(report)}); exit code {report.exit_code}; "
        f"{report.seconds:.1f} s{limit}"
    )
    return "\n".join(lines)


def markdown(report: SDCReport) -> str:
    """A Markdown report: verdict, a table of the properties, then each one in detail."""
    model = report.model
    out = [
        f"# check-sdc: {_md(model.name)}",
        "",
        f"**Verdict: {report.verdict}** ({_why(report)}); exit code {report.exit_code}; "
        f"{report.seconds:.1f} s.",
        "",
        f"Plant ẋ = f(x) + B(x)u with {_count(model.n, 'state')} "
        f"({', '.join(map(_md, model.names))}) "
        f"and {_count(model.m, 'input')} ({', '.join(map(_md, model.inputs))}); domain "
        f"{_domain(report)}.",
        "",
        "| property | status | evidence | seconds | method |",
        "|---|---|---|---|---|",
    ]
    for p in report.properties:
        out.append(
            f"| {label(p)} | **{p.status}** | {evidence(p)} | {p.seconds:.2f} | {p.method} |"
        )
    for p in report.properties:
        out += ["", f"## {label(p)}: {p.status}", "", printable(p.detail)]
        if p.counterexample is not None:
            out += [
                "",
                "Counterexample (a state you can plug in):",
                "",
                "| state | value | tested at |",
                "|---|---|---|",
            ]
            exact = p.exact_counterexample or {}
            out += [
                f"| {_md(k)} | {v!r} | {printable(exact.get(k, repr(v)))} |"
                for k, v in p.counterexample.items()
            ]
    if model.parameters:
        out += [
            "",
            "## Parameters",
            "",
            ", ".join(f"{_md(k)} = {v}" for k, v in model.parameters.items()),
        ]
    out += [
        "",
        "Statuses: proved = symbolic or rigorous interval arithmetic (arb) over the "
        "whole domain; refuted = a concrete counterexample; sampled = held at every "
        "sample (evidence, not a proof); unknown = neither (the detail says why).",
        "",
    ]
    return "\n".join(out)


def json_text(report: SDCReport) -> str:
    """:func:`as_json` as the text ``--json`` writes (indented, UTF-8 kept)."""
    return json.dumps(as_json(report), indent=1, ensure_ascii=False) + "\n"


def write_json(path: Path, report: SDCReport) -> Path:
    """Write :func:`json_text` to ``path`` atomically (a temporary file, then a rename)."""
    path = Path(path)
    atomic_write_text(path, json_text(report))
    return path


def write_markdown(path: Path, report: SDCReport) -> Path:
    """Write :func:`markdown` to ``path`` atomically (a temporary file, then a rename)."""
    path = Path(path)
    atomic_write_text(path, markdown(report))
    return path
