"""The checks of what :func:`~analysis.sdc._checker.check_sdc` is given besides its options.

The options (time limit, budgets, where the check runs) are validated once, when their
:class:`~analysis.sdc._request.CheckRequest` is made; :func:`check_arguments` refuses the
rest before any work: a model that is not an :class:`~analysis.sdc._model.SDCModel` and
callbacks that are not callable.  Every refusal is an
:class:`~vehicle_workbench.proofs.infra.errors.InvalidArgumentType` (a :class:`ValueError` and a
:class:`TypeError`) naming the argument and the value.

Examples
--------
>>> check_arguments("model")
Traceback (most recent call last):
...
vehicle_workbench.proofs.infra.errors.InvalidArgumentType: model: expected an SDCModel ...
"""

from __future__ import annotations

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.analysis.sdc._request import (
    MAX_BOXES,
    MAX_SAMPLES,
    MAX_WORKERS,
    check_count,
    check_seconds,
    shown_value,
)
from vehicle_workbench.proofs.infra.errors import InvalidArgumentType

__all__ = [
    "MAX_SAMPLES",
    "MAX_BOXES",
    "MAX_WORKERS",
    "check_arguments",
    "check_count",
    "check_seconds",
]


def check_arguments(model, *, on_progress=None, on_result=None) -> None:
    """Refuse a model or callback that ``check_sdc`` cannot run with (module docstring).

    Parameters
    ----------
    model : object
        Must be an :class:`~analysis.sdc._model.SDCModel`.
    on_progress, on_result : object
        ``None`` or callables.

    Raises
    ------
    InvalidArgumentType
        Naming the argument and its value.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("m", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
    >>> check_arguments(model, on_result=print) is None
    True
    >>> check_arguments(model, on_progress=3)
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.InvalidArgumentType: on_progress: expected a callable ...
    """
    if not isinstance(model, SDCModel):
        raise InvalidArgumentType(
            "model",
            f"expected an SDCModel (from sdc_model, load_sdc "
            f"or loads_sdc), got {type(model).__name__} "
            f"{shown_value(model)}",
        )
    for name, callback in (("on_progress", on_progress), ("on_result", on_result)):
        if callback is not None and not callable(callback):
            raise InvalidArgumentType(
                name,
                f"expected a callable or None, got {type(callback).__name__} "
                f"{shown_value(callback)}",
            )
