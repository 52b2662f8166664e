r"""What a property of ``workbench check-sdc`` finds: :class:`PropertyResult` and its words.

One :class:`PropertyResult` per property: its status (one of :data:`PROPERTY_STATUSES`:
``proved`` symbolically or by rigorous interval arithmetic over the whole domain,
``refuted`` at a concrete state, ``unknown`` with the reason, ``sampled`` when it held
at every sample), computed by the property's function, never typed in; and the helpers
every property shares (a property cut short, the certified share of a domain).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from vehicle_workbench.proofs.infra.budget import Budget

__all__ = [
    "PropertyResult",
    "not_finished",
    "percent",
    "PROPERTY_STATUSES",
    "PROPERTIES",
    "REFUTED_BY_UNCONTROLLABLE_MODE",
    "TIME_LIMIT",
    "fmt_state",
    "float_of",
    "out_of_time",
    "timed",
]

#: The status words of a property result.
PROPERTY_STATUSES = ("proved", "refuted", "unknown", "sampled")
#: Property names, in report order.
PROPERTIES = (
    "identity",
    "equilibrium",
    "controllability",
    "stabilizability",
    "detectability",
    "riccati",
)
#: ``extra["cause"]`` of a riccati refutation by an unstable uncontrollable mode.
REFUTED_BY_UNCONTROLLABLE_MODE = "uncontrollable mode"
#: The reason a property is ``unknown`` when the run's deadline came first: the start of
#: its detail, so a report reads "unknown ... time limit: what was done".
TIME_LIMIT = "time limit"


@dataclass(frozen=True)
class PropertyResult:
    """One property's outcome.

    The constructor enforces the meaning of the statuses: a ``refuted`` result has a
    counterexample, a ``proved`` one is certified on the whole domain.

    Attributes
    ----------
    name : str
        The property (one of :data:`PROPERTIES`, or ``lmi``).
    status : str
        One of :data:`PROPERTY_STATUSES`.
    detail : str
        Why the status is what it is, with numbers.
    method : str
        How the status was established (symbolic / arb branch and bound / 50-digit
        numerics / sampled).
    counterexample : dict of str to float or None
        A concrete state for ``refuted``, else None.
    certified_fraction : float
        Share of the domain's volume on which the property is proved (1 for ``proved``).
    seconds : float
        Time the property took.
    exact_counterexample : dict of str to str or None
        The state as tested (up to 50-digit decimal strings) when it is not exactly
        the floats of ``counterexample``.
    boxes : int
        Boxes of the branch and bound (0 where there was none).
    extra : dict
        Property-specific numbers (e.g. ``worst_margin`` of ``riccati``).

    Examples
    --------
    >>> PropertyResult("identity", "proved", "simplifies to 0", "symbolic", None, 1.0).status
    'proved'
    >>> PropertyResult("identity", "refuted", "residual 1", "sampled")
    Traceback (most recent call last):
    ...
    ValueError: a refuted property needs a counterexample
    """

    name: str
    status: str
    detail: str
    method: str
    counterexample: dict[str, float] | None = None
    certified_fraction: float = 0.0
    seconds: float = 0.0
    exact_counterexample: dict[str, str] | None = None
    boxes: int = 0
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        if self.status not in PROPERTY_STATUSES:
            raise ValueError(f"bad status {self.status!r}")
        if self.status == "refuted" and self.counterexample is None:
            raise ValueError("a refuted property needs a counterexample")
        if self.status == "proved" and self.certified_fraction < 1.0:
            raise ValueError("proved means certified on the whole domain")
        if self.counterexample and self.exact_counterexample:
            # one state, two precisions: the floats are those of the state tested
            floats = dict(self.counterexample)
            for k, text in self.exact_counterexample.items():
                value = float_of(text)
                if k in floats and value is not None:
                    floats[k] = value
            object.__setattr__(self, "counterexample", floats)


def float_of(text: str) -> float | None:
    """The float nearest a decimal or ``p/q`` string, or None for any other text."""
    try:
        return float(Fraction(str(text).strip()))
    except (ValueError, ZeroDivisionError, OverflowError):
        return None


def timed(fn):
    def run(*args, **kwargs) -> PropertyResult:
        start = time.perf_counter()
        result = fn(*args, **kwargs)
        return dataclasses.replace(result, seconds=time.perf_counter() - start)

    run.__name__, run.__doc__ = fn.__name__, fn.__doc__
    return run


def not_finished(
    name: str, reason: str, what: str, method: str = "not finished", certified_fraction: float = 0.0
) -> PropertyResult:
    """An ``unknown`` result for a property stopped before it finished.

    Parameters
    ----------
    name : str
        The property.
    reason : str
        Why it stopped, first in the detail: :data:`TIME_LIMIT`, ``"memory limit"``, ...
    what : str
        What had been done by then.
    method : str
        How far it got (the method of the part that ran).
    certified_fraction : float
        Share of the domain certified before it stopped.

    Returns
    -------
    PropertyResult
        Status ``unknown``, detail ``"{reason}: {what}"``.

    Examples
    --------
    >>> not_finished("riccati", TIME_LIMIT, "3 of 65 sample states solved").detail
    'time limit: 3 of 65 sample states solved'
    """
    return PropertyResult(name, "unknown", f"{reason}: {what}", method, None, certified_fraction)


def out_of_time(budget: Budget | None) -> bool:
    return budget is not None and budget.out_of_time()


def percent(fraction: float, complete: bool = True) -> str:
    """A certified share for a report: never "100%" unless all of it is certified.

    Parameters
    ----------
    fraction : float
        The share of the domain's volume certified, 0..1.
    complete : bool
        False where some piece is undecided or a counterexample was found: the share
        then never reads "100%" (a volume of 1 left out a set of measure zero).

    Returns
    -------
    str
        For example ``"99.5000%"``.

    Examples
    --------
    >>> percent(1.0), percent(1.0, complete=False), percent(0.995)
    ('100%', '99.9999%', '99.5000%')
    """
    if fraction >= 1.0:
        return "100%" if complete else "99.9999%"
    if fraction <= 0.0:
        return "0%"
    text = f"{100 * fraction:.4f}"
    return (text if float(text) < 100 else "99.9999") + "%"


def fmt_state(point: dict[str, float]) -> str:
    return ", ".join(f"{k}={v:.10g}" for k, v in point.items())
