r"""``report.md``: the claims ledger for a reader who never opens the code.

The report, in order: a summary of the findings (every claim whose status is
``contradicted``, ``gap`` or ``differs``, with its statement, value and why), a legend
of the status words and the method classes, the provenance of the run (commit, date,
package versions, command line, interpretation options), a table of contents, one
table per chapter and one for the claims the workbench added, each followed by a
section per claim (value, why this status, method, detail, figures with captions), the
claim × option matrix (or one line saying it was not computed), and the notebooks.

Everything in it is computed from the :class:`Result` rows: nothing is typed in.

* **Method class**: the evidence class each check declares (``Finding.evidence``, one
  of :data:`~analysis.ledger.EVIDENCE`), never read from the method text.
  :func:`method_class` reads the class a method text names (the weakest: *simulated*,
  else *sampled*, else *proved*, else *computed*; a ``cross-checked by ...`` clause
  ignored); the suite uses it only to hold each declaration against its check's words.
* **Relative deviation** (:func:`relative_deviation`): ``|value - printed| / |printed|``
  when the printed value and the value are both single numbers, or named numbers with
  the same names (one deviation per name; the table shows the largest).
* **Why this status** (:func:`why_status`): the reason the check states with its
  finding (``Finding.reason``, built from the facts that decided the status), never
  mined from the detail text.
* **Anchors** (:func:`github_anchor`): GitHub's rule (lower case, punctuation removed,
  spaces to hyphens, ``-1``, ``-2`` for repeats), so every link resolves on GitHub.

Examples
--------
>>> method_class("closed form (sympy, proved by substitution) + arb branch and bound "
...              "(rigorous); cross-checked by a Radau integration")
'proved'
>>> relative_deviation({"a": "2.0", "b": "4"}, {"a": 2.5, "b": 4.0})
{'a': 0.25, 'b': 0.0}
"""

from __future__ import annotations

import functools
import importlib.metadata
import math
import os
import platform
import re
import shlex
import subprocess
import sys
import textwrap
from collections import Counter
from collections.abc import Iterable, Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from vehicle_workbench.analysis.ledger._registry import LEDGER_STATUSES, Ledger, Result
from vehicle_workbench.proofs.infra.interpretation import Interpretation

if TYPE_CHECKING:
    from vehicle_workbench.analysis.ledger._matrix import OptionMatrix

__all__ = [
    "STATUS_MEANING",
    "METHOD_CLASSES",
    "method_class",
    "relative_deviation",
    "why_status",
    "github_anchor",
    "provenance",
    "render_markdown",
]

#: What each status word means (the legend), in the order of ``LEDGER_STATUSES``.
STATUS_MEANING = {
    "reproduced": "the workbench's own result agrees with the seed (a printed number within "
    "half a unit of its last printed digit, unless the claim says otherwise)",
    "differs": "under the documented interpretation the result is different; the section "
    "says by how much",
    "contradicted": "the seed is inconsistent with itself here; the section says how",
    "gap": "the seed's argument misses a case that the workbench found; the section gives the case",
    "not-checkable": "the seed lacks what a check needs; the section says what",
    "error": "the check itself failed to run (a bug in the workbench, shown, never hidden)",
    "pending": "no check is implemented yet",
}
assert tuple(STATUS_MEANING) == LEDGER_STATUSES

#: The method classes: what each means and the words of the method text that select it.
METHOD_CLASSES = {
    "proved": (
        "a symbolic identity, derivation or substitution (sympy), or a rigorous "
        "enclosure (arb interval arithmetic, branch and bound, certificates): holds "
        "for every state it covers",
        (
            "symbolic",
            "identity",
            "derivation",
            "substitution",
            "proved",
            "proof",
            "rigorous",
            "certified",
            "certificate",
            "arb",
            "interval",
            "enclosure",
            "branch and bound",
            "sign argument",
        ),
    ),
    "sampled": (
        "evidence at finitely many states: Hypothesis, deterministic samples, Sobol "
        "points or grids; a counterexample is real, a pass is not a proof",
        ("sampled", "sample", "sobol", "hypothesis", "grid", "monte carlo"),
    ),
    "simulated": (
        "a re-simulation of the seed's scenario (numerical integration); its "
        "criteria for the seed's qualitative words are stated in the section",
        ("simulation", "simulated", "closed-loop", "integration"),
    ),
    "computed": (
        "an exact evaluation at the given values (sympy), or a numerical solve "
        "(an LMI, a root): a number, no statement over a set",
        (),
    ),
}
_CLASS_ORDER = ("simulated", "sampled", "proved")  # the weakest evidence named decides

#: The statuses the summary lists claim by claim, worst first.
FINDING_STATUSES = ("contradicted", "gap", "differs")
_PACKAGES = (
    ("the workbench", "vehicle-sdre-workbench"),
    ("sympy", "sympy"),
    ("numpy", "numpy"),
    ("scipy", "scipy"),
    ("control", "control"),
    ("cvxpy", "cvxpy"),
    ("python-flint", "python-flint"),
)
_CELL = 36  # characters of a table cell before it moves into the section


# --- classification, deviation, why --------------------------------------------------------


def method_class(method: str) -> str:
    """The class of a method text: ``proved``, ``sampled``, ``simulated`` or ``computed``.

    Parameters
    ----------
    method : str
        The check's method text (``""`` for ``pending`` and ``error`` rows).

    Returns
    -------
    str
        The weakest evidence the text names (simulated, then sampled, then proved),
        ``computed`` when it names none of them, ``"-"`` for an empty text.

    Examples
    --------
    >>> method_class("symbolic identity (sympy) for all 15 splits")
    'proved'
    >>> method_class("symbolic substitution (sympy); sampled: 3000 states")
    'sampled'
    >>> method_class("closed-loop simulation (LSODA) against the certified bound")
    'simulated'
    >>> method_class("exact evaluation of (4.9) (sympy)"), method_class("")
    ('computed', '-')
    """
    text = re.sub(r"cross-check(ed)?\b[^;]*", "", method.lower())
    if not text.strip():
        return "-"
    for name in _CLASS_ORDER:
        if any(re.search(r"\b" + re.escape(word), text) for word in METHOD_CLASSES[name][1]):
            return name
    return "computed"


def _number(x: Any) -> float | None:
    if isinstance(x, bool) or x is None:
        return None
    if isinstance(x, (int, float)):
        value = float(x)
    elif isinstance(x, str):
        try:
            value = float(x)
        except ValueError:
            return None
    else:
        return None
    return value if math.isfinite(value) else None


def _one_deviation(printed: Any, value: Any) -> float | None:
    p, v = _number(printed), _number(value)
    if p is None or v is None:
        return None
    if p == 0:
        return 0.0 if v == 0 else None
    return abs(v - p) / abs(p)


def relative_deviation(printed: Any, value: Any) -> float | dict[str, float] | None:
    """``|value - printed| / |printed|`` of a numeric claim, or ``None``.

    Parameters
    ----------
    printed : Any
        The claim's printed value (text, or a mapping of named texts).
    value : Any
        The workbench's value.

    Returns
    -------
    float, dict of str to float, or None
        One number for a single number; one per name for named numbers with the same
        names; ``None`` when they are not comparable (text, different names, a printed 0
        against a nonzero value).

    Examples
    --------
    >>> round(relative_deviation("0.3678", 0.36782), 8), relative_deviation("0", "0")
    (5.438e-05, 0.0)
    >>> relative_deviation("0.3678", {"max": 0.3}), relative_deviation(None, 1.0) is None
    (None, True)
    """
    if isinstance(printed, Mapping) and isinstance(value, Mapping):
        if set(printed) != set(value):
            return None
        out: dict[str, float] = {}
        for k in printed:
            d = _one_deviation(printed[k], value[k])
            if d is None:
                return None
            out[k] = d
        return out
    if isinstance(printed, Mapping) or isinstance(value, Mapping):
        return None
    return _one_deviation(printed, value)


def _percent(d: float) -> str:
    return "0" if d == 0 else f"{100 * d:.2g}%"


def _deviation_cell(dev: float | dict[str, float] | None) -> str:
    if dev is None:
        return ""
    if isinstance(dev, dict):
        return (
            "max " + _percent(max(dev.values()))
            if len(dev) > 1
            else _percent(next(iter(dev.values())))
        )
    return _percent(dev)


def _clip(text: str, limit: int) -> str:
    if len(text) <= limit:
        return text
    cut = text[:limit].rsplit(" ", 1)[0].rstrip(",;:")
    return cut + " …"


def _around(sentence: str, match: re.Match, limit: int) -> str:
    """``sentence`` cut to ``limit``, keeping the ``;``-clause of ``match`` when it is far."""
    if len(sentence) <= limit or match.end() <= limit - 2:
        return _clip(sentence, limit)
    stop = sentence.find("; ", match.end())
    begin = sentence.rfind("; ", 0, match.start())
    begin = 0 if begin < 0 else begin + 2
    clause = sentence[begin:] if stop < 0 else sentence[begin:stop] + " …"
    return _clip(("… " if begin else "") + clause, limit)


def why_status(result: Result, limit: int = 400) -> str:
    """The row's reason (:attr:`Result.reason`, stated by its check), cut to ``limit``.

    Parameters
    ----------
    result : Result
        The row.
    limit : int
        Longer text is cut at a word, ending in ``…``.

    Returns
    -------
    str
        The reason as the check (or, for ``pending`` and ``error``, the runner) gave it:
        nothing is read from the detail text.

    Examples
    --------
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> claim = Claim("X.demo", 4, "§0", "a statement", "0")
    >>> why_status(Result(claim, "0", "gap", "", "The identity is 0 (eq. 4.1). "
    ...                   "It is not defined where G = 0.", 0.1,
    ...                   reason="It is not defined where G = 0."))
    'It is not defined where G = 0.'
    """
    return _clip(result.reason.strip(), limit)


# --- provenance ----------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def _git() -> tuple[str, bool]:
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10
        )
        if head.returncode != 0:
            return "unknown", False
        dirty = subprocess.run(
            ["git", "--no-optional-locks", "status", "--porcelain", "--untracked-files=no"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=20,
        )
        return head.stdout.strip() or "unknown", bool(dirty.stdout.strip())
    except (OSError, subprocess.SubprocessError):
        return "unknown", False


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def provenance(argv: list[str] | None = None) -> dict[str, Any]:
    """Where a report comes from: commit, date, package versions, command line.

    Parameters
    ----------
    argv : list of str or None
        The command line (``sys.argv`` when ``None``).

    Returns
    -------
    dict
        ``commit`` (``git rev-parse HEAD`` or ``"unknown"``), ``dirty`` (uncommitted
        changes to tracked files), ``date`` (UTC, ISO 8601), ``versions`` (name ->
        version, python first) and ``command``.

    Examples
    --------
    >>> info = provenance(["/usr/bin/workbench", "verify", "--only", "C4.*"])
    >>> info["command"], list(info["versions"])[:2]
    ("workbench verify --only 'C4.*'", ['python', 'the workbench'])
    """
    argv = list(sys.argv if argv is None else argv)
    if argv:
        argv[0] = os.path.basename(argv[0])
    commit, dirty = _git()
    versions = {"python": platform.python_version()}
    versions.update({label: _version(dist) for label, dist in _PACKAGES})
    return {
        "commit": commit,
        "dirty": dirty,
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "versions": versions,
        "command": shlex.join(argv),
    }


# --- markdown pieces -----------------------------------------------------------------------


def github_anchor(text: str, used: dict[str, int] | None = None) -> str:
    """The anchor GitHub gives a heading, unique within ``used`` (updated).

    Parameters
    ----------
    text : str
        The heading's text (plain: no inline markup).
    used : dict of str to int or None
        The anchors given so far in the document (updated; GitHub's slugger state): a
        repeated heading gets ``-1``, ``-2``, ...

    Returns
    -------
    str
        Lower case, punctuation other than ``-`` and ``_`` removed, spaces to hyphens.

    Examples
    --------
    >>> used = {}
    >>> github_anchor("C4.sim.speed: differs", used), github_anchor("Legend", used)
    ('c4simspeed-differs', 'legend')
    >>> github_anchor("Legend", used)
    'legend-1'
    """
    base = re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")
    if used is None:
        return base
    slug = base
    while slug in used:
        used[base] += 1
        slug = f"{base}-{used[base]}"
    used[slug] = 0
    return slug


def _esc(text: str) -> str:
    """Text safe in markdown: no emphasis from ``*``, no HTML tag from ``<``."""
    text = text.replace("\\", "\\\\").replace("*", "\\*")
    return re.sub(r"<(?=[A-Za-z/!?])", "&lt;", text)


def _depth(text: str) -> tuple[int, int]:
    """(final, lowest) bracket depth of ``text`` read left to right."""
    depth = low = 0
    for c in text:
        depth += (c in "([") - (c in ")]")
        low = min(low, depth)
    return depth, low


def _balanced_core(run: str) -> str:
    """``run`` without trailing punctuation and unmatched closing brackets, if balanced."""
    core = run.rstrip(".,;:")
    while _depth(core)[0] < 0 and core.endswith((")", "]")):
        core = core[:-1]
    return core if _depth(core) == (0, 0) and "`" not in core else ""


def _prose(text: str) -> str:
    """Prose for markdown: formulas as code spans, the rest escaped.

    A formula grows from a word with a ``*`` next to a letter or digit, back and forth
    across spaces, until its brackets balance (at most 40 words each way).
    """
    words = re.split(r"(\s+)", text)  # words at even indices, spaces at odd ones
    spans: list[tuple[int, int, str]] = []
    i = 0
    while i < len(words):
        if i % 2 or not re.search(r"\w\*|\*\w", words[i]) or "`" in words[i]:
            i += 1
            continue
        core = _balanced_core(words[i])
        if core:  # the word alone is a formula (closing brackets of the prose cut off)
            spans.append((i, i, core))
            i += 1
            continue
        floor = spans[-1][1] + 2 if spans else 0
        a = b = i
        while _depth("".join(words[a : b + 1]))[1] < 0 and a - 2 >= floor and i - a < 80:
            a -= 2
        while _depth("".join(words[a : b + 1]))[0] > 0 and b + 2 < len(words) and b - i < 80:
            b += 2
        core = _balanced_core("".join(words[a : b + 1]))
        if core:
            spans.append((a, b, core))
            i = b + 1
        else:
            spans.append((i, i, ""))  # unbalanced: left as escaped text
            i += 1
    out, k = [], 0
    for a, b, core in spans:
        out.append(_esc("".join(words[k:a])))
        run = "".join(words[a : b + 1])
        out.append(_code(core) + _esc(run[len(core) :]) if core else _esc(run))
        k = b + 1
    out.append(_esc("".join(words[k:])))
    return "".join(out)


def _cell(text: str) -> str:
    return _esc(text).replace("|", "\\|").replace("\n", " ")


def _code(text: str) -> str:
    tick = "``" if "`" in text else "`"
    return f"{tick}{text}{tick}"


def _wrap(text: str, indent: str = "") -> list[str]:
    """Wrap prose at 100 characters without starting a line with markdown syntax."""
    lines = textwrap.wrap(
        text, 100, break_long_words=False, break_on_hyphens=False, subsequent_indent=indent
    )
    out: list[str] = []
    for line in lines:
        if out and re.match(r"\s*(?:[-+*>#=]|\d+[.)])(?:\s|$)", line):
            head, _, tail = line.strip().partition(" ")
            out[-1] += " " + head
            line = indent + tail if tail else ""
            if not line:
                continue
        out.append(line)
    return out


_PROSE = re.compile(r"[A-Za-z]{2,}[,;:]?\s+[A-Za-z]{2,}")
_FORMULA = re.compile(r"^[\w\s.*+\-/^(),=]+$")
_SYMPY_FUNCTIONS = (
    "sin",
    "cos",
    "tan",
    "exp",
    "log",
    "sqrt",
    "atan",
    "Abs",
    "diag",
    "Eq",
    "Derivative",
    "Integral",
    "Matrix",
)


def _is_formula(text: str) -> bool:
    return (
        bool(_FORMULA.match(text))
        and not _PROSE.search(text)
        and bool(re.search(r"[A-Za-z]", text))
        and bool(re.search(r"[*/^(]", text))
    )


@functools.lru_cache(maxsize=256)
def _latex(text: str) -> str | None:
    """The LaTeX of a sympy-printed formula, or ``None`` when it does not parse."""
    if not _is_formula(text):
        return None
    try:
        import sympy
        from sympy.parsing.sympy_parser import parse_expr

        names: dict[str, Any] = {}
        for m in re.finditer(r"\b([A-Za-z_]\w*)\b(\s*\()?", text):
            name, call = m.group(1), m.group(2)
            if call and name in _SYMPY_FUNCTIONS:
                names[name] = getattr(sympy, name)
            elif call:
                names[name] = sympy.Function(name)
            else:
                names[name] = sympy.Symbol(name)
        return sympy.latex(parse_expr(text, local_dict=names))
    except Exception:  # noqa: BLE001 - a display nicety: any failure means "no maths"
        return None


def _fmt(value: Any) -> str:
    from vehicle_workbench.analysis.ledger._report import format_value

    return format_value(value)


def _printed_text(printed: Any) -> str:
    if isinstance(printed, Mapping):
        return ", ".join(f"{k}={v}" for k, v in printed.items())
    return "" if printed is None else str(printed)


def _short_cell(text: str, link: str) -> str:
    """A table cell: the text when short, else a cut at an entry with a link below."""
    if not text:
        return "—"
    if len(text) <= _CELL:
        return _cell(text)
    if _is_formula(text):
        return f"[formula ↓]({link})"
    parts = text.split(", ")
    kept: list[str] = []
    for part in parts:
        if len(", ".join([*kept, part])) > _CELL - 2:
            break
        kept.append(part)
    if kept and "=" in kept[0]:
        return _cell(", ".join(kept)) + f", [… ↓]({link})"
    if "=" in parts[0] and "=" in parts[-1]:
        return f"[{len(parts)} values ↓]({link})"
    return _cell(_clip(text, _CELL)).replace(" …", f" [… ↓]({link})")


def _status_agrees(result: Result) -> bool:
    """The value equals the printed one to the printed digits, yet the status is a finding."""
    if result.status not in FINDING_STATUSES + ("not-checkable",):
        return False
    printed, value = result.claim.printed, result.value
    from vehicle_workbench.analysis.ledger._tolerance import agrees

    pairs = (
        [(printed[k], value[k]) for k in printed]
        if isinstance(printed, Mapping)
        and isinstance(value, Mapping)
        and set(printed) == set(value)
        else [(printed, value)]
    )
    try:
        return all(
            _number(p) is not None and (number := _number(v)) is not None and agrees(number, str(p))
            for p, v in pairs
        )
    except (ValueError, ArithmeticError):
        return False


class _Doc:
    """Lines of markdown with headings whose anchors are resolved once all are known."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.headings: list[tuple[int, str, str]] = []  # level, text, key

    def heading(self, level: int, text: str, key: str) -> None:
        self.headings.append((level, text, key))
        self.lines += ["#" * level + " " + text, ""]

    def add(self, *lines: str) -> None:
        self.lines += list(lines)

    @staticmethod
    def link(key: str) -> str:
        return f"#\x00{key}\x00"

    def render(self) -> str:
        used: dict[str, int] = {}
        anchors = {key: github_anchor(text, used) for _, text, key in self.headings}
        toc = [
            f"{'  ' * (level - 2)}- [{text}]({self.link(key)})"
            for level, text, key in self.headings
            if level == 2 and key != "toc"
        ]
        text = "\n".join(self.lines).replace("\x00TOC\x00", "\n".join(toc))
        text = re.sub(r"#\x00(.*?)\x00", lambda m: "#" + anchors.get(m.group(1), ""), text)
        out, fence = [], False
        for line in text.split("\n"):  # prose at 100 columns; tables, code, headings as is
            if line.startswith("```"):
                fence = not fence
            if (
                fence
                or line.startswith("```")
                or len(line) <= 100
                or line.startswith(("|", "#", "!["))
            ):
                out.append(line)
            else:
                out += _wrap(line, "  " if line.startswith("- ") else "")
        return "\n".join(out)


def _key(result: Result) -> str:
    return "claim:" + result.claim.id


def _notebook_dir(ledger: Ledger, report_dir: Path | None) -> str:
    nb = ledger.notebook_dir
    if report_dir is None or nb is None or not nb.is_dir():
        return "../notebooks"
    return Path(os.path.relpath(nb, Path(report_dir).resolve())).as_posix()


def _notebooks_of(ledger: Ledger, claim_id: str) -> list[str]:
    return [name for name, (_, ids) in ledger.notebooks.items() if claim_id in ids]


# --- sections ------------------------------------------------------------------------------


#: A ``differs`` whose largest relative deviation from the printed numbers is at most
#: this is listed as *narrowly*: the printed number is matched to within what an
#: unstated set-up (integrator, tolerances, parameters the seed does not print) moves a
#: re-simulation by; above it, *materially*.
NARROW_DEVIATION = 0.01


def _largest_deviation(result: Result) -> float | None:
    dev = _deviation(result)
    if isinstance(dev, dict):
        return max((abs(d) for d in dev.values()), default=None)
    return None if dev is None else abs(dev)


def _by_size(rows: list[Result]) -> list[tuple[str, list[Result]]]:
    """``differs`` rows split by the size of their deviation (:data:`NARROW_DEVIATION`);
    a row without a numeric deviation (a formula, a criterion) is *material*."""
    narrow = [r for r in rows if (d := _largest_deviation(r)) is not None and d <= NARROW_DEVIATION]
    material = [r for r in rows if r not in narrow]
    limit = f"{100 * NARROW_DEVIATION:g} %"
    groups = [
        (
            f"*Materially* (a deviation above {limit}, a formula or a criterion that fails):",
            material,
        ),
        (f"*Narrowly* (every printed number matched within {limit}):", narrow),
    ]
    return [(title, group) for title, group in groups if group]


def _found(result: Result) -> str:
    """The value for the summary when it reads as a finding (a number, a short text, named
    numbers); ``""`` for raw facts (flags, long structures), which the reason says."""
    value = result.value
    if isinstance(value, Mapping):
        if not value or not all(_number(v) is not None for v in value.values()):
            return ""
    elif isinstance(value, bool) or value is None:
        return ""
    text = _fmt(value)
    return text if len(text) <= 90 else ""


def _summary(doc: _Doc, results: list[Result]) -> None:
    from vehicle_workbench.analysis.ledger._report import summary

    doc.heading(2, "Summary of the findings", "summary")
    doc.add(summary(results) + ".", "")
    by_status: dict[str, list[Result]] = {}
    for r in results:
        by_status.setdefault(r.status, []).append(r)
    shown = [s for s in FINDING_STATUSES if s in by_status]
    if shown:
        names = [f"**{s}**" for s in shown]
        doc.add(
            "What a designer must know: every claim whose status is "
            + (", ".join(names[:-1]) + " or " if len(names) > 1 else "")
            + names[-1]
            + ", worst first, with the seed's statement, what the workbench finds and "
            "why.",
            "",
        )
    else:
        doc.add(
            "No claim of this run is "
            + ", ".join(FINDING_STATUSES[:-1])
            + " or "
            + FINDING_STATUSES[-1]
            + ".",
            "",
        )
    for status in shown:
        rows = by_status[status]
        doc.add(f"**{status}** ({len(rows)}) — {STATUS_MEANING[status]}:", "")
        groups = _by_size(rows) if status == "differs" else [("", rows)]
        for title, group in groups:
            if title:
                doc.add(title, "")
            for r in group:
                found = _found(r)
                doc.add(
                    *_wrap(
                        f"- [{r.claim.id}]({doc.link(_key(r))}): "
                        f"{_prose(r.claim.statement)}."
                        + (f" Found: {_code(found)}." if found else "")
                        + f" *Why:* {_prose(why_status(r, 900))}",
                        "  ",
                    )
                )
            doc.add("")
    for status in ("not-checkable", "error", "pending"):
        rows = by_status.get(status, [])
        if rows:
            ids = ", ".join(f"[{r.claim.id}]({doc.link(_key(r))})" for r in rows)
            doc.add(f"**{status}** ({len(rows)}, {STATUS_MEANING[status]}): {ids}.", "")


def _legend(doc: _Doc) -> None:
    doc.heading(2, "Legend", "legend")
    doc.add(
        "Status words (each is computed by the claim's check, never typed in):",
        "",
        "| status | meaning |",
        "|---|---|",
    )
    doc.add(*[f"| **{s}** | {_cell(m)} |" for s, m in STATUS_MEANING.items()])
    doc.add(
        "",
        "Method classes (column *method*): the evidence each check declares for its "
        "finding, the weakest kind its status rests on (a proof only cross-checked by "
        "sampling is proved; a proof whose premises are only sampled is sampled); "
        "— where no check ran.",
        "",
        "| class | what it means |",
        "|---|---|",
    )
    for name, (meaning, _) in METHOD_CLASSES.items():
        doc.add(f"| **{name}** | {_cell(meaning)} |")
    doc.add(
        "",
        "Columns: *the seed prints* is the seed's printed value (— where it prints "
        "none; the statement is then the claim); *rel. dev.* is |value − printed| / "
        "|printed| when both are single numbers or named numbers with the same "
        "names (the largest over the names; per name in the section); a cell too "
        "long for the table links (↓) to the claim's section, which has it in full. "
        "**†** marks a row whose value agrees with the printed one although its "
        "status is a finding: the status comes from something else the check "
        "found (its section says what, under *Why this status*).",
        "",
    )


def _provenance(doc: _Doc, interpretation: Interpretation, argv: list[str] | None) -> None:
    info = provenance(argv)
    doc.heading(2, "Provenance", "provenance")
    commit = info["commit"] + (
        " (with uncommitted changes to tracked files)" if info["dirty"] else ""
    )
    doc.add(
        f"- Commit: {_code(commit)}",
        f"- Written: {info['date']}",
        f"- Command: {_code(info['command'])}",
        "- Versions: " + ", ".join(f"{k} {v}" for k, v in info["versions"].items()),
        "",
        "Interpretation options (every claim is computed under these; "
        "`workbench verify --list-options` explains each, `--set section.option=value` "
        "switches one):",
        "",
        "| option | value | default |",
        "|---|---|---|",
    )
    for section, options in interpretation.table.items():
        for name, opt in options.items():
            value = interpretation[section][name]
            mark = "" if value == opt.default else " **(changed)**"
            doc.add(f"| {section}.{name} | {_code(str(value))}{mark} | {_code(str(opt.default))} |")
    doc.add("")


def _printed_cell(claim) -> str:
    """The table's "seed prints" cell: the printed value, or, where the seed prints none,
    the value that means the claim holds."""
    if claim.printed_by_seed:
        return _printed_text(claim.printed)
    return f"— (holds: {_printed_text(claim.printed)})"


def _deviation(result: Result) -> float | dict[str, float] | None:
    """:func:`relative_deviation` against a value the seed printed (else ``None``)."""
    if not result.claim.printed_by_seed:
        return None
    return relative_deviation(result.claim.printed, result.value)


def _table(doc: _Doc, rows: list[Result]) -> None:
    doc.add(
        "| id | claim | the seed prints | the workbench finds | rel. dev. | status | method | s |",
        "|---|---|---|---|---|---|---|---:|",
    )
    marked = False
    for r in rows:
        link = doc.link(_key(r))
        dagger = " †" if _status_agrees(r) else ""
        marked |= bool(dagger)
        doc.add(
            f"| [{r.claim.id}]({link}) | {_cell(_clip(r.claim.statement, 48))} | "
            f"{_short_cell(_printed_cell(r.claim), link)} | "
            f"{_short_cell(_fmt(r.value) if r.value is not None else '', link)} | "
            f"{_deviation_cell(_deviation(r))} | "
            f"**{r.status}**{dagger} | {r.evidence or '—'} | {r.seconds:.2f} |"
        )
    doc.add("")
    if marked:
        doc.add(
            "† the value agrees with the printed one (where the seed prints none, with the "
            "value that means the claim holds); the status comes from something else the "
            "check found (see *Why this status* in the section).",
            "",
        )


def _value_block(label: str, value: Any, printed: Any = None) -> list[str]:
    """``label`` and the value: inline when short, a code (and maths) block when long."""
    if isinstance(value, Mapping):
        dev = relative_deviation(printed, value)
        assert not isinstance(dev, float)  # a mapping value gets one deviation per name
        head = "| name | value |" + (" the seed prints | rel. dev. |" if dev else "")
        out = [f"{label}:", "", head, "|---|---|" + ("---|---|" if dev else "")]
        for k, v in value.items():
            row = f"| {_cell(str(k))} | {_code(_fmt(v)).replace('|', chr(92) + '|')} |"
            if dev:
                row += f" {_code(str(printed[k]))} | {_percent(dev[k])} |"
            out.append(row)
        return [*out, ""]
    text = _printed_text(value) if label.startswith("The seed") else _fmt(value)
    if len(text) <= 60 and not _is_formula(text):
        return [f"{label}: {_code(text)}", ""]
    if not _is_formula(text):
        return [f"{label}:", "", *[f"> {line}" for line in _wrap(_prose(text))], ""]
    out = [f"{label}:", "", "```text", *textwrap.wrap(text, 96, break_on_hyphens=False), "```", ""]
    latex = _latex(text)
    if latex is not None:
        out += ["```math", latex, "```", ""]
    return out


def _claim_section(
    doc: _Doc, ledger: Ledger, r: Result, figure_no: list[int], notebook_dir: str
) -> None:
    doc.heading(3, f"{r.claim.id}: {r.status}", _key(r))
    notebooks = _notebooks_of(ledger, r.claim.id)
    meta = [
        f"*{_esc(r.claim.source)}*",
        f"method: **{r.evidence or '—'}**",
        f"{r.seconds:.2f} s",
    ]
    if notebooks:
        meta.append("notebook: " + ", ".join(f"[{n}]({notebook_dir}/{n}.ipynb)" for n in notebooks))
    doc.add(" · ".join(meta), "")
    doc.add(*_wrap(f"**The seed:** {_prose(r.claim.statement)}."), "")
    dev = _deviation(r)
    if r.claim.printed is not None and not isinstance(dev, dict):  # else in the next table
        label = "**The seed prints**" if r.claim.printed_by_seed else "**Holds when it finds**"
        doc.add(*_value_block(label, r.claim.printed))
    if r.value is not None:
        doc.add(*_value_block("**The workbench finds**", r.value, r.claim.printed))
    if dev is not None and not isinstance(dev, dict):
        doc.add(f"**Relative deviation:** {_percent(dev)}.", "")
    why = why_status(r, 900)
    if why:
        doc.add(*_wrap(f"**Why this status ({r.status}):** {_prose(why)}"), "")
    if r.method:
        doc.add(*_wrap(f"**Method:** {_prose(r.method)}."), "")
    detail = r.detail
    if why and not why.endswith("…") and detail.startswith(why):
        detail = detail[len(why) :].strip()  # the reason is the detail's first sentence
    if detail:
        label = "More" if detail != r.detail else "Detail"
        doc.add(*_wrap(f"**{label}:** {_prose(detail)}"), "")
    for path in r.figures:
        figure_no[0] += 1
        caption = r.captions[path]  # the check's (Result refuses a figure without one)
        doc.add(
            f"![Figure {figure_no[0]}: {r.claim.id}, {Path(path).name}]({path})",
            "",
            *_wrap(f"**Figure {figure_no[0]}** ({_code(Path(path).name)}). {caption}"),
            "",
        )


def _matrix(doc: _Doc, ledger: Ledger, results: list[Result], matrix: OptionMatrix | None) -> None:
    doc.heading(2, "Statuses under other interpretation options", "matrix")
    if matrix is None:
        doc.add(
            "The claim × option matrix was not computed in this run "
            "(`workbench verify --option-matrix` computes it).",
            "",
        )
        return
    chapter_section = {c: s for s, c in ledger.section_chapter.items()}
    which = ", ".join(f"{s} options for chapter {c}" for s, c in ledger.section_chapter.items())
    doc.add(
        *_wrap(
            f"Each claim whose check took at most {matrix.max_seconds:g} s in this run "
            "was re-run with one option of its chapter's section switched at a time "
            f"({which}), each option "
            f"value within a budget of {matrix.budget:g} s. `·` = the status of this "
            "run; a status in bold = it changes; *n/r* = not re-run under that value "
            "(its budget was spent)."
        ),
        "",
    )
    by_id = {r.claim.id: r for r in results}
    for chapter in sorted(matrix.settings):
        settings = matrix.settings[chapter]
        ids = [
            cid for cid in matrix.statuses if by_id.get(cid) and by_id[cid].claim.chapter == chapter
        ]
        section = chapter_section.get(chapter, "")
        doc.add(
            f"Chapter {chapter} ({section} options):",
            "",
            "| claim | this run | "
            + " | ".join(_code(s.removeprefix(section + ".")) for s in settings)
            + " |",
            "|---|---|" + "---|" * len(settings),
        )
        for cid in ids:
            row = matrix.statuses[cid]
            cells = [
                "*n/r*"
                if s not in row
                else "·"
                if row[s] == matrix.baseline[cid]
                else f"**{row[s]}**"
                for s in settings
            ]
            doc.add(
                f"| [{cid}]({doc.link('claim:' + cid)}) | {matrix.baseline[cid]} | "
                + " | ".join(cells)
                + " |"
            )
        doc.add(
            "",
            "Time per setting: "
            + ", ".join(f"{_code(s)} {matrix.seconds.get(s, 0):.1f} s" for s in settings)
            + ".",
            "",
        )
    changes = matrix.changes()
    if changes:
        doc.add(f"Status changes ({len(changes)}):", "")
        doc.add(*[f"- {cid}: {old} → **{new}** under {_code(s)}" for cid, s, old, new in changes])
        doc.add("")
    else:
        doc.add("No status changes under any of these option values.", "")
    for setting, ids in matrix.cut.items():
        doc.add(f"Budget spent under {_code(setting)}: not re-run " + ", ".join(ids) + ".", "")
    if matrix.skipped:
        doc.add(
            "Not re-run: "
            + "; ".join(f"{cid} ({why})" for cid, why in matrix.skipped.items())
            + ".",
            "",
        )


def _notebooks(doc: _Doc, ledger: Ledger, results: list[Result], notebook_dir: str) -> None:
    doc.heading(2, "Notebooks", "notebooks")
    doc.add(
        "The maps and studies behind the claims, with the same functions the ledger "
        "runs (`make notebooks` re-executes them):",
        "",
    )
    present = {r.claim.id: r for r in results}
    for name, (what, ids) in ledger.notebooks.items():
        covered = [f"[{cid}]({doc.link('claim:' + cid)})" for cid in ids if cid in present]
        doc.add(
            *_wrap(
                f"- [{name}]({notebook_dir}/{name}.ipynb): {_esc(what)}."
                + (f" Claims: {', '.join(covered)}." if covered else ""),
                "  ",
            )
        )
    doc.add("")


def render_markdown(
    ledger: Ledger,
    results: Iterable[Result],
    interpretation: Interpretation,
    total: int | None = None,
    matrix: OptionMatrix | None = None,
    report_dir: Path | None = None,
    argv: list[str] | None = None,
) -> str:
    """The text of ``report.md`` (the layout of the module docstring).

    Parameters
    ----------
    ledger : Ledger
        The ledger of the run (its introduction, chapters and notebooks).
    results : iterable of Result
        The rows so far, in ledger order.
    interpretation : Interpretation
        The options the run was computed under.
    total : int or None
        The number of claims the run will have (a partial report says so).
    matrix : OptionMatrix or None
        The claim × option matrix, or ``None`` when not computed.
    report_dir : pathlib.Path or None
        Where the report goes (the notebook links are relative to it).
    argv : list of str or None
        The command line for the provenance (``sys.argv`` when ``None``).

    Returns
    -------
    str
        Markdown, GitHub flavour (tables, ```` ```math ```` blocks).

    Examples
    --------
    >>> from vehicle_workbench.analysis.ledger import Claim
    >>> claim = Claim("C4.demo", 4, "§4", "x is 1", "1.0")
    >>> demo = Ledger("a demo", {claim.id: claim}, "no.such.package", {})
    >>> text = render_markdown(demo, [Result(claim, 1.2, "differs", "exact evaluation",
    ...                                      "x = 1.2, not 1.", 0.1)],
    ...                        demo.default_interpretation())
    >>> "| [C4.demo](#c4demo-differs) |" in text, "| 20% |" in text
    (True, True)
    """
    results = list(results)
    doc = _Doc()
    notebook_dir = _notebook_dir(ledger, report_dir)
    doc.add("# Claims ledger report", "")
    if total is not None and len(results) < total:
        doc.add(f"*In progress: {len(results)} of {total} claims done.*", "")
    if ledger.introduction:
        doc.add(*_wrap(ledger.introduction), "")
    _summary(doc, results)
    _legend(doc)
    _provenance(doc, interpretation, argv)
    doc.heading(2, "Table of contents", "toc")
    doc.add("\x00TOC\x00", "")
    seed = [r for r in results if not r.claim.added]
    added = [r for r in results if r.claim.added]
    figure_no = [0]
    for chapter in sorted({r.claim.chapter for r in seed}):
        rows = [r for r in seed if r.claim.chapter == chapter]
        doc.heading(2, ledger.chapters.get(chapter, f"Chapter {chapter}"), f"ch{chapter}")
        doc.add(
            f"The seed's claims of chapter {chapter}: "
            + ", ".join(f"{n} {s}" for s, n in _counts(rows))
            + ".",
            "",
        )
        _table(doc, rows)
        for r in rows:
            _claim_section(doc, ledger, r, figure_no, notebook_dir)
    if added:
        doc.heading(2, "Added by the workbench", "added")
        doc.add(
            *_wrap(
                "Findings beyond the seed's own statements: the seed does not make "
                "these claims; each statement says what the workbench tested, and "
                "the status words keep their meaning (gap where the seed's results "
                "rest on something the check shows to fail). "
                + ", ".join(f"{n} {s}" for s, n in _counts(added))
                + "."
            ),
            "",
        )
        _table(doc, added)
        for r in added:
            _claim_section(doc, ledger, r, figure_no, notebook_dir)
    _matrix(doc, ledger, results, matrix)
    _notebooks(doc, ledger, results, notebook_dir)
    return doc.render()


def _counts(rows: list[Result]) -> list[tuple[str, int]]:
    counts = Counter(r.status for r in rows)
    return [(s, counts[s]) for s in LEDGER_STATUSES if counts[s]]
