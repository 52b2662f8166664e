"""One checkable claim of a source: its id, source, statement and printed value.

A project's claims table (a mapping ``id -> Claim``) is part of the :class:`Ledger` it
hands the engine; the thesis's is :data:`analysis.checks.CLAIMS`.  ``printed`` keeps the
source's digits as text, because the tolerance of "reproduced" is half a unit of the
last printed digit.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["Claim"]


@dataclass(frozen=True)
class Claim:
    """One checkable statement of the seed.

    Attributes
    ----------
    id : str
        Stable id (``C3.*`` chapter 3, ``C4.*`` chapter 4).
    chapter : int
        The seed's chapter (3 or 4).
    source : str
        Where the seed states it (section, equation, figure).
    statement : str
        What the seed says, in words.
    printed : str, Mapping[str, str] or None
        The seed's printed value(s) as text (``None`` where it prints none): a string,
        or a mapping of named strings.
    added : bool
        ``True`` for a finding the workbench adds beyond the seed's own statements;
        such claims form a section of their own, after the two chapters.
    printed_by_seed : bool
        ``False`` where the seed prints no value and ``printed`` is the value the check
        finds when the statement holds (``"0"``: the residual of an identity); the
        report then says so instead of "the seed prints".

    Examples
    --------
    >>> claim = Claim("C3.J", 3, "Table 3.3", "J of the runs", {"SDRE0": "9.2265e5"})
    >>> claim.chapter, claim.printed["SDRE0"], claim.thesis["SDRE0"]
    (3, '9.2265e5', 922650.0)
    """

    id: str
    chapter: int
    source: str
    statement: str
    printed: Any = None
    added: bool = False
    printed_by_seed: bool = True

    @property
    def thesis(self) -> Any:
        """The printed value as JSON (numbers where the text is a number)."""
        return _as_json(self.printed)


def _as_json(printed: Any) -> Any:
    if printed is None:
        return None
    if isinstance(printed, Mapping):
        return {k: _as_json(v) for k, v in printed.items()}
    if isinstance(printed, (list, tuple)):
        return [_as_json(v) for v in printed]
    try:
        return float(printed)
    except (TypeError, ValueError):
        return printed
