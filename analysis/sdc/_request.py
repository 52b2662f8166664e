"""What one check is asked to do, validated once: :class:`CheckRequest`.

Every front end (the Python API :func:`~analysis.sdc._checker.check_sdc`,
:func:`~analysis.sdc._assert.assert_sdc`, the pytest plugin and ``workbench check-sdc``)
builds one request; the runner (:func:`~analysis.sdc._runner.run_check`), the child
process and the pipeline read their options from it and from nowhere else.  Building it
refuses, before any work, what the checker cannot do anything sensible with: a time
limit that is not a positive finite number of seconds, a sample or box budget that is
not a positive integer up to :data:`MAX_SAMPLES` / :data:`MAX_BOXES` (an unbounded budget
is an unbounded run), a worker count outside 1..\\ :data:`MAX_WORKERS`, a malformed
scheduler address, flags of the wrong kind.  Every refusal is an
:class:`~vehicle_workbench.proofs.infra.errors.InvalidArgument` (a :class:`ValueError`;
:class:`~vehicle_workbench.proofs.infra.errors.InvalidArgumentType`, also a
:class:`TypeError`, for a wrong type) naming the argument and the value.

The module imports the standard library and the error types only: the parent of an
isolated check builds its request before the child imports the checker.

Examples
--------
>>> CheckRequest(time_limit=30, samples=8).time_limit
30.0
>>> CheckRequest(samples=0)
Traceback (most recent call last):
...
vehicle_workbench.proofs.infra.errors.InvalidArgument: samples: must be an integer in ..., got 0
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass

from vehicle_workbench.proofs.infra.errors import InvalidArgument, InvalidArgumentType
from vehicle_workbench.proofs.infra.parallel import address_problem

__all__ = [
    "MAX_SAMPLES",
    "MAX_BOXES",
    "MAX_WORKERS",
    "CheckRequest",
    "check_count",
    "check_seconds",
    "shown_value",
]

#: Largest ``samples`` (Riccati sample states): each one is a CARE solve at 50 digits.
MAX_SAMPLES = 100_000
#: Largest ``max_boxes`` of one branch and bound.
MAX_BOXES = 10_000_000
#: Largest ``workers`` (local worker processes of the branch and bound).
MAX_WORKERS = 256


def shown_value(value) -> str:
    """``repr(value)`` for a message, at most 60 characters, whatever ``__repr__`` does."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a hostile __repr__
        text = f"<{type(value).__name__}>"
    return text if len(text) <= 60 else text[:57] + "..."


def check_count(value, argument: str, high: int) -> int:
    """``value`` if it is an integer in ``1..high``, else :class:`InvalidArgument`.

    Parameters
    ----------
    value : object
        The argument's value (a bool is not an integer here; a numpy integer is).
    argument : str
        Its name, for the message.
    high : int
        The largest value accepted.

    Returns
    -------
    int
        The value as a Python int.

    Examples
    --------
    >>> check_count(64, "samples", MAX_SAMPLES)
    64
    >>> check_count(2.5, "max_boxes", MAX_BOXES)
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.InvalidArgumentType: max_boxes: expected an integer ...
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InvalidArgumentType(
            argument,
            f"expected an integer in 1..{high}, got {type(value).__name__} {shown_value(value)}",
        )
    count = int(value)  # an Integral is its int (numpy integers included)
    if not 1 <= count <= high:
        raise InvalidArgument(argument, f"must be an integer in 1..{high}, got {value}")
    return count


def check_seconds(value, argument: str, unit: str = "seconds") -> float | None:
    """``value`` if it is ``None`` or a positive finite number (of seconds).

    Parameters
    ----------
    value : object
        The argument's value.
    argument : str
        Its name, for the message.
    unit : str
        What the number counts, for the message.

    Returns
    -------
    float or None
        The value as a float, or ``None``.

    Examples
    --------
    >>> check_seconds(None, "time_limit") is None, check_seconds(5, "time_limit")
    (True, 5.0)
    >>> check_seconds(-10, "time_limit")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.InvalidArgument: time_limit: must be a positive, ...
    """
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgumentType(
            argument,
            f"expected {unit} (a number) or None, got {type(value).__name__} {shown_value(value)}",
        )
    seconds = float(value)
    if not (math.isfinite(seconds) and seconds > 0):
        raise InvalidArgument(
            argument, f"must be a positive, finite number of {unit}, got {shown_value(value)}"
        )
    return seconds


def _check_flag(value, argument: str) -> bool:
    if not isinstance(value, bool):
        raise InvalidArgumentType(
            argument, f"expected True or False, got {type(value).__name__} {shown_value(value)}"
        )
    return value


@dataclass(frozen=True)
class CheckRequest:
    """The options of one check, each validated (and normalised) when the request is made.

    Attributes
    ----------
    time_limit : float or None
        Seconds for the whole check (loading included where the runner loads a file);
        ``None``: no limit (the box budget bounds the work).
    samples : int
        Sobol states of the Riccati property (and the identity's fallback), 1..\\
        :data:`MAX_SAMPLES`.
    max_boxes : int
        Box budget of each branch and bound, 1..\\ :data:`MAX_BOXES`.
    lmi : bool
        Also the sampled ``lmi`` evidence (never in the verdict).
    isolate : bool
        Run in a child process under a hard deadline and ``memory_limit``
        (:mod:`analysis.sdc._isolated`).
    memory_limit : float or None
        Megabytes of address space of the child (``None``: the runner's default).
    workers : int or None
        Local worker processes of the branch and bound, 1..\\ :data:`MAX_WORKERS`;
        ``None``: one per core.
    scheduler : str or None
        A Dask scheduler address ``scheme://host:port`` (then ``workers`` is ignored).

    Raises
    ------
    InvalidArgument
        Naming the option and its value (:class:`InvalidArgumentType` for a wrong type).

    Examples
    --------
    >>> request = CheckRequest(samples=4, max_boxes=50)
    >>> request.with_time_limit(2.5).time_limit, request.in_process().isolate
    (2.5, False)
    >>> CheckRequest(scheduler="foo")
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.InvalidArgument: scheduler: expected a Dask scheduler ...
    """

    time_limit: float | None = None
    samples: int = 64
    max_boxes: int = 20_000
    lmi: bool = False
    isolate: bool = False
    memory_limit: float | None = None
    workers: int | None = None
    scheduler: str | None = None

    def __post_init__(self) -> None:
        def put(name: str, value) -> None:
            object.__setattr__(self, name, value)  # frozen: set once, here

        put("time_limit", check_seconds(self.time_limit, "time_limit"))
        put("samples", check_count(self.samples, "samples", MAX_SAMPLES))
        put("max_boxes", check_count(self.max_boxes, "max_boxes", MAX_BOXES))
        put("lmi", _check_flag(self.lmi, "lmi"))
        put("isolate", _check_flag(self.isolate, "isolate"))
        put("memory_limit", check_seconds(self.memory_limit, "memory_limit", "megabytes"))
        if self.workers is not None:
            put("workers", check_count(self.workers, "workers", MAX_WORKERS))
        if self.scheduler is not None and (problem := address_problem(self.scheduler)):
            raise InvalidArgument("scheduler", problem)

    def with_time_limit(self, seconds: float | None) -> CheckRequest:
        """The same request with another time limit (what is left of it, in a child)."""
        return dataclasses.replace(self, time_limit=seconds)

    def in_process(self) -> CheckRequest:
        """The same request run in this process (what a child runs, or the fallback)."""
        return dataclasses.replace(self, isolate=False)
