"""The claims ledger: a registry of checks keyed by claim id, and the runner.

A check is a function ``check(ctx) -> Finding`` registered with ``@check("C4.x")``
in a module of :mod:`analysis.checks` (modules there are discovered, so a new check
is a new file).  Its status is *computed* from its result; the runner only adds
``pending`` for ids without a check and ``error`` for a check that raised.
"""
from __future__ import annotations

import fnmatch
import importlib
import pkgutil
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vehicle_workbench.analysis.ledger._claims import CLAIMS, Claim
from vehicle_workbench.proofs.options import Interpretation

__all__ = ["STATUSES", "Finding", "Result", "CheckContext", "check", "registered",
           "discover", "select", "run_claims", "LedgerError"]

#: The ledger's status words (``pending``: no check exists yet).
STATUSES = ("reproduced", "differs", "contradicted", "gap", "not-checkable", "error",
            "pending")


class LedgerError(ValueError):
    """A usage error of the ledger (unknown id, empty selection)."""


@dataclass
class Finding:
    """What a check found.

    Attributes
    ----------
    value :
        Number, string, or mapping of named numbers, as ``claims.md`` lists per id.
    status :
        One of :data:`STATUSES` but ``pending``/``error``, decided by the check's
        computation.
    method :
        How it was established ("symbolic identity (sympy)", "arb branch and bound",
        "sampled: 200 states", ...).  Sampled evidence is labelled as such.
    detail :
        Why the status is what it is, with numbers.
    figures :
        Paths (relative to the report directory) of figures the check made.
    """

    value: Any
    status: str
    method: str
    detail: str
    figures: list[str] = field(default_factory=list)

    def __post_init__(self):
        if self.status not in STATUSES or self.status in ("pending", "error"):
            raise ValueError(f"a check cannot return status {self.status!r}")


@dataclass
class Result:
    """One ledger row: the claim, what was found, and how long it took."""

    claim: Claim
    value: Any
    status: str
    method: str
    detail: str
    seconds: float
    figures: list[str] = field(default_factory=list)

    def as_json(self) -> dict[str, Any]:
        return {"id": self.claim.id, "chapter": self.claim.chapter,
                "source": self.claim.source, "statement": self.claim.statement,
                "thesis": self.claim.thesis, "value": self.value, "status": self.status,
                "method": self.method, "detail": self.detail,
                "seconds": round(self.seconds, 3), "figures": list(self.figures)}


@dataclass
class CheckContext:
    """What a check gets: the interpretation, and where to put figures (or None)."""

    interpretation: Interpretation
    report_dir: Path | None = None

    def save_figure(self, fig, name: str) -> str | None:
        """Save a matplotlib figure as ``figures/NAME.png`` in the report directory.

        Returns the relative path, or ``None`` when no report is being written (the
        figure is closed either way).
        """
        import matplotlib.pyplot as plt

        try:
            if self.report_dir is None:
                return None
            rel = Path("figures") / f"{name}.png"
            (self.report_dir / "figures").mkdir(parents=True, exist_ok=True)
            fig.savefig(self.report_dir / rel, dpi=110, bbox_inches="tight")
            return rel.as_posix()
        finally:
            plt.close(fig)


CheckFn = Callable[[CheckContext], Finding]
_CHECKS: dict[str, CheckFn] = {}


def check(claim_id: str) -> Callable[[CheckFn], CheckFn]:
    """Register ``fn`` as the check of ``claim_id`` (which must be in the table)."""
    if claim_id not in CLAIMS:
        raise LedgerError(f"no claim {claim_id!r} in vehicle_workbench.analysis.ledger._claims")

    def register(fn: CheckFn) -> CheckFn:
        if claim_id in _CHECKS and _CHECKS[claim_id] is not fn:
            raise LedgerError(f"two checks for {claim_id}: {_CHECKS[claim_id]} and {fn}")
        _CHECKS[claim_id] = fn
        return fn
    return register


def discover() -> None:
    """Import every module of :mod:`analysis.checks` (each registers its checks)."""
    import vehicle_workbench.analysis.checks as pkg

    for info in pkgutil.iter_modules(pkg.__path__):
        importlib.import_module(f"{pkg.__name__}.{info.name}")


def registered() -> dict[str, CheckFn]:
    """Claim id -> check function, after discovery."""
    discover()
    return dict(_CHECKS)


def select(patterns: Iterable[str] | None) -> list[Claim]:
    """Claims whose id matches any glob (all claims for ``None``), in table order."""
    claims = list(CLAIMS.values())
    if not patterns:
        return claims
    patterns = list(patterns)
    chosen = [c for c in claims if any(fnmatch.fnmatchcase(c.id, p) for p in patterns)]
    if not chosen:
        raise LedgerError(f"--only {' '.join(patterns)} matches no claim; valid ids: "
                          + ", ".join(CLAIMS))
    return chosen


def run_claims(claims: Iterable[Claim], ctx: CheckContext,
               on_result: Callable[[Result], None] | None = None) -> list[Result]:
    """Run the checks of ``claims`` in order; ``on_result`` sees each row as it comes."""
    checks = registered()
    results = []
    for claim in claims:
        start = time.perf_counter()
        fn = checks.get(claim.id)
        if fn is None:
            result = Result(claim, None, "pending", "", "no check implemented yet", 0.0)
        else:
            try:
                found = fn(ctx)
                if not isinstance(found, Finding):
                    raise TypeError(f"check returned {type(found).__name__}, not Finding")
                result = Result(claim, found.value, found.status, found.method,
                                found.detail, time.perf_counter() - start,
                                list(found.figures))
            except Exception as exc:  # a failing check is a bug: show it, never hide
                tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
                result = Result(claim, None, "error", "", f"check raised {tb}",
                                time.perf_counter() - start)
        results.append(result)
        if on_result is not None:
            on_result(result)
    return results
