r"""The perturbation family: a simulated claim measured again under perturbations of the
computation, and printed with only what they leave alone.

A closed loop with a discontinuous control (the ISMC's switching once it leaves its
boundary layer, the RSMC's) amplifies a last-bit difference of one Riccati solve into
a different trajectory: another BLAS kernel, thread count or CARE algorithm, or
another integration step, gives other values of everything measured after that time.
So a claim whose check simulates (registered with ``check(id, perturbed=True)``) is
evaluated once per member of :data:`FAMILY` in the same run, and its row is the
*combination* (:func:`combine`):

* **status**: the members' common status; where they disagree, ``differs``, and the
  detail lists each member's status (the claim is not robust);
* **value**: each float to the digits its relative spread over the family allows
  (:func:`~vehicle_workbench.analysis.digits.robust`: 3 for a spread up to 1e-4;
  integers exact, else their range); beyond, the value is ``"chaotic"``: a
  few perturbed runs of a chattering loop sample a distribution, and their extremes
  are no more a property of the model than one run is;
* **detail**: the nominal text with every number replaced the same way (a chaotic one
  by ``chaotic (low to high over the family)``, the range labelled as this machine's),
  when the members' texts differ in their numbers only; otherwise the nominal text with
  a note that its wording depends on the perturbation.

The members are set by a context (:func:`under`); the simulations read it
(:func:`current`) and change their own configuration (the thesis's run caches key on
it).

Examples
--------
>>> from vehicle_workbench.analysis.ledger._registry import Finding
>>> a = Finding({"J": 1747632.0, "n": 3}, "reproduced", "sim", "J = 1747632 after 3 runs",
...             evidence="simulated", reason="J = 1747632 is within 1 %.")
>>> b = Finding({"J": 1747507.0, "n": 3}, "reproduced", "sim", "J = 1747507 after 3 runs",
...             evidence="simulated", reason="J = 1747507 is within 1 %.")
>>> row = combine({"nominal": a, "finer integration": b})
>>> row.value, row.status
({'J': 1750000.0, 'n': 3}, 'reproduced')
>>> row.detail.split(" Perturbation")[0]
'J = [1747507, 1747632] after 3 runs'
>>> row.reason
'J = [1747507, 1747632] is within 1 %.'
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import re
from collections.abc import Iterator, Mapping
from dataclasses import replace
from typing import Any

from vehicle_workbench.analysis.digits import robust

__all__ = ["FAMILY", "NOMINAL", "CHAOTIC", "current", "describe", "under", "combine"]

NOMINAL = "nominal"
#: The value of a number none of whose digits the family agrees on.
CHAOTIC = "chaotic"
#: The members, nominal first: what each changes is said in :func:`describe`.
#: BLAS thread counts are not a member: OpenBLAS computes the 7 x 7 and 11 x 11 products
#: of these loops on one thread whatever the limit (one and two threads give the same
#: bits, which tests/analysis/braking/test_sim_claims.py checks), so a member would
#: only repeat the nominal runs.
FAMILY = (NOMINAL, "finer integration", "other CARE backend")

_DESCRIPTION = {
    NOMINAL: "the interpretation's set-up",
    "finer integration": "largest integration step halved and tolerances / 10",
    "other CARE backend": "full CARE solves by scipy's QZ before slycot's Schur method",
}

_CURRENT: contextvars.ContextVar[str] = contextvars.ContextVar("perturbation", default=NOMINAL)


def current() -> str:
    """The member being evaluated (``"nominal"`` outside :func:`under`)."""
    return _CURRENT.get()


def describe() -> str:
    """One line naming every member and what it changes."""
    return "; ".join(f"{m} ({_DESCRIPTION[m]})" for m in FAMILY)


@contextlib.contextmanager
def under(member: str) -> Iterator[None]:
    """Evaluate the body as ``member`` of :data:`FAMILY`."""
    if member not in FAMILY:
        raise ValueError(f"unknown perturbation {member!r}; expected one of {FAMILY}")
    token = _CURRENT.set(member)
    try:
        yield
    finally:
        _CURRENT.reset(token)


# -- combining ------------------------------------------------------------------------------

#: a number in prose: not part of a name (``C3``, ``e5``, ``SDRE0``) nor of a longer token
_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d+|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.]*\w)")


def _is_integer_text(text: str) -> bool:
    return re.fullmatch(r"[-+]?\d+", text) is not None


def _number(values: list[float]) -> Any:
    """The combined number: an integer exact (else its range); a float to its robust
    digits even where the members agree exactly (another machine moves it where they do
    not), else chaotic."""
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return values[0] if min(values) == max(values) else f"[{min(values)}, {max(values)}]"
    text = robust([float(v) for v in values])
    return CHAOTIC if text is None else float(text)


def _value(values: list[Any]) -> Any:
    first = values[0]
    if all(isinstance(v, Mapping) for v in values) and all(set(v) == set(first) for v in values):
        return {k: _value([v[k] for v in values]) for k in first}
    if all(isinstance(v, (list, tuple)) for v in values) and all(
        len(v) == len(first) for v in values
    ):
        return [_value([v[i] for v in values]) for i in range(len(first))]
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        if all(math.isfinite(float(v)) for v in values):
            return _number(values)
    return first if all(v == first for v in values) else f"{first} (varies)"


def _token(texts: list[str]) -> str:
    if all(t == texts[0] for t in texts):
        return texts[0]
    if all(_is_integer_text(t) for t in texts):
        values = sorted(int(t) for t in texts)
        return f"[{values[0]}, {values[-1]}]"
    floats = [float(t) for t in texts]
    text = robust(floats)
    if text is not None:
        return text
    return f"{CHAOTIC} ({min(floats):.3g} to {max(floats):.3g} over the family)"


def _detail(details: list[str]) -> str:
    skeletons = [_NUMBER.sub("#", d) for d in details]
    if any(s != skeletons[0] for s in skeletons):
        return (
            details[0] + " [The wording of this detail depends on the perturbation "
            "(another member adds or drops a clause); its numbers are the nominal "
            "run's.]"
        )
    columns = list(zip(*[_NUMBER.findall(d) for d in details]))
    pieces = _NUMBER.split(details[0])
    out = [pieces[0]]
    for column, piece in zip(columns, pieces[1:]):
        out += [_token(list(column)), piece]
    return "".join(out)


def combine(findings: Mapping[str, Any]):
    """One ledger finding from the family's findings (module docstring).

    Parameters
    ----------
    findings : mapping of str to Finding
        Member name -> its finding, nominal first.

    Returns
    -------
    Finding
        The combined finding; its figures are the nominal member's.
    """
    members = list(findings)
    rows = [findings[m] for m in members]
    nominal = rows[0]
    statuses = [r.status for r in rows]
    if all(s == statuses[0] for s in statuses):
        status, note = statuses[0], f"all {len(rows)} give {statuses[0]}"
        reason = _detail([r.reason for r in rows])
    else:
        status = "differs"
        disagree = ", ".join(f"{m} {s}" for m, s in zip(members, statuses))
        note = "NOT ROBUST, so differs: " + disagree
        reason = f"The members of the perturbation family disagree ({disagree}): not robust."
    detail = (
        _detail([r.detail for r in rows]) + f" Perturbation family ({', '.join(members)}"
        f"; numbers carry only the digits their spread over the members allows): {note}."
    )
    return replace(
        nominal, value=_value([r.value for r in rows]), status=status, detail=detail, reason=reason
    )
