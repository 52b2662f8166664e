"""The bounds and checks of ``check_sdc``'s arguments (the Python API and the CLI alike).

:func:`check_arguments` refuses, before any work, what the checker cannot do anything
sensible with: a model that is not an :class:`~analysis.sdc._model.SDCModel`, a time
limit that is not a positive finite number of seconds, a sample or box budget that is
not a positive integer up to :data:`MAX_SAMPLES` / :data:`MAX_BOXES` (an unbounded
budget is an unbounded run), and flags or callbacks of the wrong kind.  Every refusal is
an :class:`~vehicle_workbench.proofs.errors.InvalidArgument` (a :class:`ValueError`;
:class:`~vehicle_workbench.proofs.errors.InvalidArgumentType`, also a
:class:`TypeError`, for a wrong type) naming the argument and the value.  The CLI's
``--samples`` and ``--max-boxes`` use the same bounds.

Examples
--------
>>> check_arguments("model", samples=0)
Traceback (most recent call last):
...
vehicle_workbench.proofs.errors.InvalidArgumentType: model: expected an SDCModel ...
"""

from __future__ import annotations

import math
import numbers

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.proofs.errors import InvalidArgument, InvalidArgumentType

__all__ = [
    "MAX_SAMPLES",
    "MAX_BOXES",
    "MAX_WORKERS",
    "check_arguments",
    "check_count",
    "check_seconds",
]

#: Largest ``samples`` (Riccati sample states): each one is a CARE solve at 50 digits.
MAX_SAMPLES = 100_000
#: Largest ``max_boxes`` of one branch and bound.
MAX_BOXES = 10_000_000
#: Largest ``workers`` (local worker processes of the branch and bound).
MAX_WORKERS = 256


def _show(value) -> str:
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
    vehicle_workbench.proofs.errors.InvalidArgumentType: max_boxes: expected an integer ...
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InvalidArgumentType(
            argument, f"expected an integer in 1..{high}, got {type(value).__name__} {_show(value)}"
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
    vehicle_workbench.proofs.errors.InvalidArgument: time_limit: must be a positive, finite ...
    """
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgumentType(
            argument,
            f"expected {unit} (a number) or None, got {type(value).__name__} {_show(value)}",
        )
    seconds = float(value)
    if not (math.isfinite(seconds) and seconds > 0):
        raise InvalidArgument(
            argument, f"must be a positive, finite number of {unit}, got {_show(value)}"
        )
    return seconds


def check_arguments(
    model,
    *,
    time_limit=None,
    samples=64,
    max_boxes=20_000,
    lmi=False,
    on_progress=None,
    on_result=None,
    memory_limit=None,
) -> None:
    """Refuse the arguments of ``check_sdc`` that it cannot run with (module docstring).

    Parameters
    ----------
    model : object
        Must be an :class:`~analysis.sdc._model.SDCModel`.
    time_limit : object
        ``None`` or a positive finite number of seconds.
    samples : object
        An integer in ``1..MAX_SAMPLES``.
    max_boxes : object
        An integer in ``1..MAX_BOXES``.
    lmi : object
        A bool.
    on_progress, on_result : object
        ``None`` or callables.
    memory_limit : object
        ``None`` or a positive finite number of megabytes.

    Raises
    ------
    InvalidArgument
        Naming the argument and its value (:class:`InvalidArgumentType` for a wrong
        type).

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("m", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
    >>> check_arguments(model, time_limit=10, samples=8) is None
    True
    >>> check_arguments(model, time_limit=0)
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.errors.InvalidArgument: time_limit: must be a positive, ...
    """
    if not isinstance(model, SDCModel):
        raise InvalidArgumentType(
            "model",
            f"expected an SDCModel (from sdc_model, load_sdc "
            f"or loads_sdc), got {type(model).__name__} "
            f"{_show(model)}",
        )
    check_seconds(time_limit, "time_limit")
    check_count(samples, "samples", MAX_SAMPLES)
    check_count(max_boxes, "max_boxes", MAX_BOXES)
    if not isinstance(lmi, bool):
        raise InvalidArgumentType(
            "lmi", f"expected True or False, got {type(lmi).__name__} {_show(lmi)}"
        )
    for name, callback in (("on_progress", on_progress), ("on_result", on_result)):
        if callback is not None and not callable(callback):
            raise InvalidArgumentType(
                name,
                f"expected a callable or None, got {type(callback).__name__} {_show(callback)}",
            )
    check_seconds(memory_limit, "memory_limit", "megabytes")
