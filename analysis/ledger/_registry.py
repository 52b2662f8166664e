"""The claims ledger: a project's claims, the registry of their checks, and the runner.

A project hands the engine one :class:`Ledger`: its claims table, the package whose
modules hold its checks (discovered, so a new check is a new file), its option table,
and what its report says about chapters and notebooks.  A check is a function
``check(ctx) -> Finding`` registered with ``@ledger.check("C4.x")``.  Its status is
*computed* from its result; the runner only adds ``pending`` for ids without a check and
``error`` for a check that raised.  The engine knows no project: the thesis's ledger is
:data:`analysis.checks.LEDGER`.
"""

from __future__ import annotations

import enum
import fnmatch
import importlib
import pkgutil
import time
import traceback
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vehicle_workbench.analysis.ledger._claims import Claim
from vehicle_workbench.proofs.infra.errors import LedgerError
from vehicle_workbench.proofs.infra.interpretation import Interpretation, Option

__all__ = [
    "LEDGER_STATUSES",
    "EVIDENCE",
    "Status",
    "Evidence",
    "Finding",
    "Result",
    "CheckContext",
    "Ledger",
    "LedgerError",
]


class Status(enum.StrEnum):
    """A ledger status (``spec/claims.md``); a :class:`str`, so it is its word in JSON.

    ``pending``: no check exists yet; ``error``: the check raised.  A check returns one
    of the others, decided by its computation.

    Attributes
    ----------
    value : str
        The status word.

    Examples
    --------
    >>> Status("not-checkable") is Status.NOT_CHECKABLE, Status.GAP == "gap"
    (True, True)
    """

    REPRODUCED = "reproduced"
    DIFFERS = "differs"
    CONTRADICTED = "contradicted"
    GAP = "gap"
    NOT_CHECKABLE = "not-checkable"
    ERROR = "error"
    PENDING = "pending"

    def __repr__(self) -> str:  # printed as its word, as in the JSON report
        return repr(self.value)


class Evidence(enum.StrEnum):
    """The evidence class a check declares for its finding, strongest first.

    ``proved``: a symbolic identity or rigorous intervals over the stated domain;
    ``computed``: an exact evaluation at given values or a numerical solve (no statement
    over a set); ``sampled``: evidence at finitely many states; ``simulated``: a
    re-simulation.

    Attributes
    ----------
    value : str
        The evidence word.

    Examples
    --------
    >>> [e.value for e in Evidence] == list(EVIDENCE), f"{Evidence.SAMPLED}"
    (True, 'sampled')
    """

    PROVED = "proved"
    COMPUTED = "computed"
    SAMPLED = "sampled"
    SIMULATED = "simulated"

    def __repr__(self) -> str:  # printed as its word, as in the JSON report
        return repr(self.value)


#: The ledger's status words, in the order of :class:`Status`.
LEDGER_STATUSES = tuple(s.value for s in Status)
#: The evidence words, strongest first (:class:`Evidence`).
EVIDENCE = tuple(e.value for e in Evidence)


@dataclass
class Finding:
    """What a check found.

    Attributes
    ----------
    value : Any
        Number, string, or mapping of named numbers: the workbench's value of the
        claim, in the form of the claim's printed value.
    status : str
        One of :data:`LEDGER_STATUSES` but ``pending``/``error``, decided by the check's
        computation.
    method : str
        How it was established ("symbolic identity (sympy)", "arb branch and bound",
        "sampled: 200 states", ...).  Sampled evidence is labelled as such.
    detail : str
        Why the status is what it is, with numbers.
    figures : list of (str, str)
        ``(path, caption)`` of every figure the check made (path relative to the report
        directory).  The caption is the check's, built from the data the figure draws:
        what it shows and what to see in it.  The ledger refuses a figure without one
        (:class:`Result`): the report derives no caption from a file name.
    evidence : Evidence
        Declared by the check (a word of :data:`EVIDENCE` is made its
        :class:`Evidence`): the weakest kind of evidence the status rests on (a proof
        cross-checked by sampling is ``proved``; a proof whose premises are only
        sampled is ``sampled``).  The report's method class is this value, never read
        from the method text.
    reason : str
        Why the status is what it is, in a sentence the check builds from the facts
        that decided it (the criterion and the computed quantity it was applied to).
        The report's *why* is this value; nothing is mined from ``detail``.

    Examples
    --------
    >>> f = Finding(0.36782, "reproduced", "closed form", "within half a unit of 0.3678",
    ...             evidence="proved", reason="0.36782 is within half a unit of 0.3678.")
    >>> f.status is Status.REPRODUCED, f.evidence is Evidence.PROVED, f.status == "reproduced"
    (True, True, True)
    >>> Finding(1.0, "gap", "m", "d", [("figures/a.png", "the margin; read its sign")],
    ...         evidence="sampled", reason="The margin is negative.").figures
    [('figures/a.png', 'the margin; read its sign')]
    >>> Finding(1.0, "pending", "", "", evidence="proved", reason="r")
    Traceback (most recent call last):
    ...
    ValueError: a check cannot return status 'pending'
    >>> Finding(1.0, "gap", "m", "d", reason="r")
    Traceback (most recent call last):
    ...
    ValueError: a finding declares its evidence, one of proved, computed, sampled, simulated
    >>> Finding(1.0, "gap", "m", "d", evidence="sampled")
    Traceback (most recent call last):
    ...
    ValueError: a finding states its reason: why its status is 'gap'
    """

    value: Any
    status: Status
    method: str
    detail: str
    figures: list[str] = field(default_factory=list)
    evidence: Evidence | str = ""
    reason: str = ""

    def __post_init__(self):
        if self.status not in LEDGER_STATUSES or self.status in ("pending", "error"):
            raise ValueError(f"a check cannot return status {self.status!r}")
        if self.evidence not in EVIDENCE:
            raise ValueError("a finding declares its evidence, one of " + ", ".join(EVIDENCE))
        self.status = Status(self.status)
        self.evidence = Evidence(self.evidence)
        if not isinstance(self.reason, str) or not self.reason.strip():
            raise ValueError(f"a finding states its reason: why its status is {str(self.status)!r}")


@dataclass
class Result:
    """One ledger row: the claim, what was found, and how long it took.

    Made by :func:`run_claims` from a check's :class:`Finding` (or ``pending`` /
    ``error``).

    Attributes
    ----------
    claim : Claim
        The claim of the row.
    value : Any
        The value found (``None`` for ``pending`` and ``error``).
    status : str
        One of :data:`LEDGER_STATUSES`.
    method : str
        How it was established.
    detail : str
        Why the status is what it is.
    seconds : float
        Time the check took.
    figures : list of str
        Figures of the check, relative to the report directory (the ``(path, caption)``
        pairs given here or by the check are split into ``figures`` and ``captions``; a
        bare path is refused unless ``captions`` already holds its caption).
    captions : dict of str to str
        Figure path -> caption, for every figure.
    evidence : str
        The finding's :data:`EVIDENCE` class; ``""`` for ``pending`` and ``error`` rows.
    reason : str
        Why the row has its status: the finding's :attr:`Finding.reason`, or the
        runner's for ``pending`` and ``error`` rows.

    Examples
    --------
    >>> claim = Claim("X.demo", 3, "§0", "a statement", "1.0")
    >>> row = Result(claim, 1.02, "reproduced", "closed form", "1.02 vs 1.0", 0.5)
    >>> row.as_json()["id"], row.as_json()["thesis"], row.as_json()["value"]
    ('X.demo', 1.0, 1.02)
    >>> row = Result(claim, 1.0, "gap", "", "", 0.1, [("figures/a.png", "what it shows")])
    >>> row.figures, row.captions
    (['figures/a.png'], {'figures/a.png': 'what it shows'})
    """

    claim: Claim
    value: Any
    status: str
    method: str
    detail: str
    seconds: float
    figures: list[str] = field(default_factory=list)
    captions: dict[str, str] = field(default_factory=dict)
    evidence: str = ""
    reason: str = ""

    def __post_init__(self):
        paths = []
        for fig in self.figures:
            if isinstance(fig, (tuple, list)):
                path, caption = fig
                self.captions[str(path)] = str(caption)
                fig = path
            paths.append(str(fig))
            if not self.captions.get(str(fig), "").strip():
                raise ValueError(f"a figure states what to see in it: {fig} has no caption")
        self.figures = paths

    def as_json(self) -> dict[str, Any]:
        """The row as the ``claims`` entry of the JSON report (:func:`to_json`)."""
        return {
            "id": self.claim.id,
            "chapter": self.claim.chapter,
            "source": self.claim.source,
            "statement": self.claim.statement,
            "thesis": self.claim.thesis,
            "value": self.value,
            "status": self.status,
            "method": self.method,
            "detail": self.detail,
            "seconds": round(self.seconds, 3),
            "figures": list(self.figures),
        }


@dataclass
class CheckContext:
    """What a check gets: the interpretation, and where to put figures (or None).

    Attributes
    ----------
    interpretation : Interpretation
        The interpretation options every claim is computed under.
    report_dir : pathlib.Path or None
        The report directory, where :meth:`save_figure` writes; ``None`` when no report
        is being written.

    Examples
    --------
    >>> table = {"loop": {"gain": Option(1.0, None, float, "a number", "the gain")}}
    >>> ctx = CheckContext(Interpretation({}, table))
    >>> ctx.report_dir is None, ctx.interpretation["loop"]["gain"]
    (True, 1.0)
    """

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


@dataclass(eq=False)
class Ledger:
    """One project's claims ledger: what the engine is handed, and its check registry.

    Parameters
    ----------
    name : str
        What the claims are of, for messages ("the thesis").
    claims : mapping of str to Claim
        The claims table, in report order; ids are a fixed interface.
    checks : str
        The package whose modules register the checks (:meth:`discover` imports each).
    options : mapping of str to mapping of str to Option
        The option table every claim is computed under (``section -> name -> Option``).
    introduction : str
        The report's opening paragraph: what the claims are of.
    chapters : mapping of int to str
        Chapter -> the title of its section of the report.
    section_chapter : mapping of str to int
        Option section -> the chapter whose claims it can change (the option matrix).
    numeric_alternatives : mapping of str to tuple
        ``section.option`` -> the values a numeric option is varied to in the matrix.
    notebooks : mapping of str to (str, tuple of str)
        Notebook name -> (what it shows, the claim ids it covers).
    notebook_dir : pathlib.Path or None
        Where the notebooks are (report links are relative to it); ``None``: none.

    Attributes
    ----------
    _registry : dict of str to callable
        Claim id -> its check, filled by :meth:`check` (private: read
        :meth:`registered`).
    _perturbed : set of str
        The ids registered with ``perturbed=True`` (private: read :meth:`perturbed`).

    Examples
    --------
    >>> table = {"loop": {"gain": Option(1.0, None, float, "a number", "the gain")}}
    >>> demo = Ledger("a demo", {"X.one": Claim("X.one", 1, "§1", "one is one", "1")},
    ...               "no.such.package", table)
    >>> @demo.check("X.one")
    ... def one(ctx):
    ...     return Finding(1.0, "reproduced", "exact", "1 = 1", evidence="proved",
    ...                    reason="1 = 1 exactly.")
    >>> [(r.claim.id, r.status) for r in demo.run(demo.select(None), demo.context())]
    [('X.one', 'reproduced')]
    >>> demo.check("X.two")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.LedgerError: no claim 'X.two' in the claims of a demo
    """

    name: str
    claims: Mapping[str, Claim]
    checks: str
    options: Mapping[str, Mapping[str, Option]]
    introduction: str = ""
    chapters: Mapping[int, str] = field(default_factory=dict)
    section_chapter: Mapping[str, int] = field(default_factory=dict)
    numeric_alternatives: Mapping[str, tuple] = field(default_factory=dict)
    notebooks: Mapping[str, tuple[str, tuple[str, ...]]] = field(default_factory=dict)
    notebook_dir: Path | None = None
    _registry: dict[str, CheckFn] = field(default_factory=dict, init=False, repr=False)
    #: Claim ids whose check simulates: evaluated under the perturbation family.
    _perturbed: set[str] = field(default_factory=set, init=False, repr=False)

    def default_interpretation(self) -> Interpretation:
        """Every option of :attr:`options` at its default."""
        return Interpretation({}, self.options)

    def context(
        self, interpretation: Interpretation | None = None, report_dir: Path | None = None
    ) -> CheckContext:
        """A :class:`CheckContext` (the default interpretation for ``None``)."""
        return CheckContext(
            interpretation if interpretation is not None else self.default_interpretation(),
            report_dir,
        )

    def check(self, claim_id: str, perturbed: bool = False) -> Callable[[CheckFn], CheckFn]:
        """A decorator registering ``fn`` as the check of ``claim_id``.

        Used as ``@check("C4.reldeg")`` above ``def reldeg(ctx: CheckContext) -> Finding``
        in a module of the :attr:`checks` package.

        Parameters
        ----------
        claim_id : str
            An id of :attr:`claims`.
        perturbed : bool
            The check simulates: :meth:`run` evaluates it under every member of the
            perturbation family (:mod:`analysis.ledger.perturbation`) and reports the
            combination, with only the digits all members agree on.

        Returns
        -------
        callable
            The decorator; it returns ``fn`` unchanged.

        Raises
        ------
        LedgerError
            If ``claim_id`` is not in the table, or (from the decorator) a different
            function is already registered for it.
        """
        if claim_id not in self.claims:
            raise LedgerError(f"no claim {claim_id!r} in the claims of {self.name}")

        def register(fn: CheckFn) -> CheckFn:
            if claim_id in self._registry and self._registry[claim_id] is not fn:
                raise LedgerError(f"two checks for {claim_id}: {self._registry[claim_id]} and {fn}")
            self._registry[claim_id] = fn
            if perturbed:
                self._perturbed.add(claim_id)
            return fn

        return register

    def discover(self) -> None:
        """Import every module of the :attr:`checks` package (each registers its checks).

        Importing a module twice does nothing, so calling this again is cheap; a package
        that does not exist has no checks.
        """
        try:
            pkg = importlib.import_module(self.checks)
        except ModuleNotFoundError as exc:
            if exc.name is not None and self.checks.startswith(exc.name):
                return
            raise
        for info in pkgutil.iter_modules(getattr(pkg, "__path__", [])):
            importlib.import_module(f"{pkg.__name__}.{info.name}")

    def registered(self) -> dict[str, CheckFn]:
        """Claim id -> check function, after discovery (a copy; ids without a check are
        absent)."""
        self.discover()
        return dict(self._registry)

    def perturbed(self) -> frozenset[str]:
        """The ids registered with ``perturbed=True``, after discovery."""
        self.discover()
        return frozenset(self._perturbed)

    def select(self, patterns: Iterable[str] | None) -> list[Claim]:
        """Claims whose id matches any glob (all claims for ``None``), in table order.

        Parameters
        ----------
        patterns : iterable of str or None
            ``fnmatch`` globs on the claim ids (case-sensitive), e.g. ``C4.sim.*``.

        Returns
        -------
        list of Claim
            The matching claims in the order of :attr:`claims`.

        Raises
        ------
        LedgerError
            If some patterns are given and none matches.
        """
        claims = list(self.claims.values())
        if not patterns:
            return claims
        patterns = list(patterns)
        chosen = [c for c in claims if any(fnmatch.fnmatchcase(c.id, p) for p in patterns)]
        if not chosen:
            raise LedgerError(
                f"--only {' '.join(patterns)} matches no claim; valid ids: "
                + ", ".join(self.claims)
            )
        return chosen

    def run(
        self,
        claims: Iterable[Claim],
        ctx: CheckContext,
        on_result: Callable[[Result], None] | None = None,
    ) -> list[Result]:
        """Run the checks of ``claims`` in order; ``on_result`` sees each row as it comes.

        A claim without a check is ``pending``; a check that raises is an ``error`` row
        with the exception in ``detail`` (never hidden, never fatal to the run).

        Parameters
        ----------
        claims : iterable of Claim
            The claims to run (e.g. from :meth:`select`).
        ctx : CheckContext
            What each check gets.
        on_result : callable or None
            Called with each :class:`Result` as soon as it is made.

        Returns
        -------
        list of Result
            One row per claim, in order.
        """
        checks = self.registered()
        results = []
        for claim in claims:
            start = time.perf_counter()
            fn = checks.get(claim.id)
            if fn is None:
                why = "No check is implemented yet."
                result = Result(
                    claim, None, "pending", "", "no check implemented yet", 0.0, reason=why
                )
            else:
                try:
                    found = self._evaluate(claim.id, fn, ctx)
                    result = Result(
                        claim,
                        found.value,
                        found.status,
                        found.method,
                        found.detail,
                        time.perf_counter() - start,
                        list(found.figures),
                        evidence=found.evidence,
                        reason=found.reason,
                    )
                except Exception as exc:  # a failing check is a bug: show it, never hide
                    tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
                    result = Result(
                        claim,
                        None,
                        "error",
                        "",
                        f"check raised {tb}",
                        time.perf_counter() - start,
                        reason=f"The check raised {tb}.",
                    )
            results.append(result)
            if on_result is not None:
                on_result(result)
        return results

    def _evaluate(self, claim_id: str, fn: CheckFn, ctx: CheckContext) -> Finding:
        """The check's finding; for a perturbed claim the family's combination (figures
        from the nominal member only)."""
        if claim_id not in self._perturbed:
            return _finding(fn(ctx))
        from dataclasses import replace

        from vehicle_workbench.analysis.ledger.perturbation import FAMILY, NOMINAL, combine, under

        found = {}
        for member in FAMILY:
            with under(member):
                found[member] = _finding(
                    fn(ctx if member == NOMINAL else replace(ctx, report_dir=None))
                )
        return combine(found)


def _finding(found) -> Finding:
    if not isinstance(found, Finding):
        raise TypeError(f"check returned {type(found).__name__}, not Finding")
    return found
