r"""The SDC checker: is a state-dependent factorisation fit for an SDRE controller?

``check_sdc(model)`` checks a plant :math:`\dot x = f(x) + B(x)u` and a factorisation
:math:`f(x) = A(x)x + b(x)` over a box of states: identity, equilibrium, controllability,
stabilizability, detectability and Riccati solvability, each proved, refuted at a
concrete state, unknown with its reason, or sampled (:data:`PROPERTY_STATUSES`).
Models come from a TOML file (:func:`load_sdc`, :func:`loads_sdc`) or from sympy objects
(:func:`sdc_model`); a model that cannot be checked raises :class:`SDCFileError`.
The checker knows nothing of vehicles.

Public surface
--------------
:func:`check_sdc`, :class:`SDCReport`, :class:`PropertyResult`
    The check, its report and one property's outcome.
:func:`sdc_model`, :func:`load_sdc`, :func:`loads_sdc`, :class:`SDCModel`
    A model from sympy objects, from a file or from its text.
:class:`SDCFileError`
    The one error of a bad model (a :class:`ValueError`).
:class:`InvalidArgument`, :class:`InvalidArgumentType`
    A bad argument of :func:`check_sdc`, :func:`load_sdc` or :func:`loads_sdc` (a
    :class:`ValueError`; the second, for a wrong type, also a :class:`TypeError`).
:data:`PROPERTIES`, :data:`PROPERTY_STATUSES`, :data:`EXIT_CODES`
    The property names in report order, their status words, the CLI exit code of
    each verdict.

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.analysis.sdc import EXIT_CODES, check_sdc, sdc_model
>>> x, u = sp.symbols("x u", real=True)
>>> model = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
>>> report = check_sdc(model, samples=4, max_boxes=50)
>>> report.verdict, EXIT_CODES[report.verdict]
('pass', 0)
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

#: Where each public name lives.  The package imports nothing until a name is used
#: (PEP 562), so that the pytest plugin, which pytest loads into every session of an
#: environment where the workbench is installed, costs a session without ``*.sdc.toml``
#: files nothing: no sympy, mpmath or flint until a file is checked.
_WHERE = {
    "assert_sdc": "vehicle_workbench.analysis.sdc._assert",
    "EXIT_CODES": "vehicle_workbench.analysis.sdc._report",
    "SDCReport": "vehicle_workbench.analysis.sdc._report",
    "check_sdc": "vehicle_workbench.analysis.sdc._checker",
    "add_parser": "vehicle_workbench.analysis.sdc._command",
    "run_command": "vehicle_workbench.analysis.sdc._command",
    "load_sdc": "vehicle_workbench.analysis.sdc._loader",
    "loads_sdc": "vehicle_workbench.analysis.sdc._loader",
    "SDCModel": "vehicle_workbench.analysis.sdc._model",
    "sdc_model": "vehicle_workbench.analysis.sdc._model",
    "PROPERTIES": "vehicle_workbench.analysis.sdc._result",
    "PROPERTY_STATUSES": "vehicle_workbench.analysis.sdc._result",
    "PropertyResult": "vehicle_workbench.analysis.sdc._result",
    "InvalidArgument": "vehicle_workbench.proofs.infra.errors",
    "InvalidArgumentType": "vehicle_workbench.proofs.infra.errors",
    "SDCAssertionError": "vehicle_workbench.proofs.infra.errors",
    "SDCFileError": "vehicle_workbench.proofs.infra.errors",
}

if TYPE_CHECKING:  # what a type checker and an IDE see
    from vehicle_workbench.analysis.sdc._assert import assert_sdc as assert_sdc
    from vehicle_workbench.analysis.sdc._checker import check_sdc as check_sdc
    from vehicle_workbench.analysis.sdc._command import add_parser as add_parser
    from vehicle_workbench.analysis.sdc._command import run_command as run_command
    from vehicle_workbench.analysis.sdc._loader import load_sdc as load_sdc
    from vehicle_workbench.analysis.sdc._loader import loads_sdc as loads_sdc
    from vehicle_workbench.analysis.sdc._model import SDCModel as SDCModel
    from vehicle_workbench.analysis.sdc._model import sdc_model as sdc_model
    from vehicle_workbench.analysis.sdc._report import EXIT_CODES as EXIT_CODES
    from vehicle_workbench.analysis.sdc._report import SDCReport as SDCReport
    from vehicle_workbench.analysis.sdc._result import PROPERTIES as PROPERTIES
    from vehicle_workbench.analysis.sdc._result import (
        PROPERTY_STATUSES as PROPERTY_STATUSES,
    )
    from vehicle_workbench.analysis.sdc._result import PropertyResult as PropertyResult
    from vehicle_workbench.proofs.infra.errors import InvalidArgument as InvalidArgument
    from vehicle_workbench.proofs.infra.errors import InvalidArgumentType as InvalidArgumentType
    from vehicle_workbench.proofs.infra.errors import SDCAssertionError as SDCAssertionError
    from vehicle_workbench.proofs.infra.errors import SDCFileError as SDCFileError


def __getattr__(name: str) -> Any:
    """Import a public name's module on first use (module docstring)."""
    where = _WHERE.get(name)
    if where is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(where), name)
    globals()[name] = value  # the next lookup is a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


__all__ = [
    "check_sdc",
    "SDCReport",
    "PropertyResult",
    "sdc_model",
    "load_sdc",
    "loads_sdc",
    "SDCModel",
    "SDCFileError",
    "InvalidArgument",
    "InvalidArgumentType",
    "PROPERTIES",
    "PROPERTY_STATUSES",
    "EXIT_CODES",
    "assert_sdc",
    "SDCAssertionError",
    "add_parser",
    "run_command",
]
