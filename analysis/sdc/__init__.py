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
>>> x, u = sp.symbols("x u", real=True)
>>> model = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
>>> report = check_sdc(model, samples=4, max_boxes=50)
>>> report.verdict, EXIT_CODES[report.verdict]
('pass', 0)
"""

from __future__ import annotations

from vehicle_workbench.analysis.sdc._assert import assert_sdc as assert_sdc
from vehicle_workbench.analysis.sdc._checker import EXIT_CODES as EXIT_CODES
from vehicle_workbench.analysis.sdc._checker import SDCReport as SDCReport
from vehicle_workbench.analysis.sdc._checker import check_sdc as check_sdc
from vehicle_workbench.analysis.sdc._command import add_parser as add_parser
from vehicle_workbench.analysis.sdc._command import run_command as run_command
from vehicle_workbench.analysis.sdc._loader import load_sdc as load_sdc
from vehicle_workbench.analysis.sdc._loader import loads_sdc as loads_sdc
from vehicle_workbench.analysis.sdc._model import SDCModel as SDCModel
from vehicle_workbench.analysis.sdc._model import sdc_model as sdc_model
from vehicle_workbench.analysis.sdc._properties import PROPERTIES as PROPERTIES
from vehicle_workbench.analysis.sdc._properties import (
    PROPERTY_STATUSES as PROPERTY_STATUSES,
)
from vehicle_workbench.analysis.sdc._properties import PropertyResult as PropertyResult
from vehicle_workbench.proofs.infra.errors import InvalidArgument as InvalidArgument
from vehicle_workbench.proofs.infra.errors import (
    InvalidArgumentType as InvalidArgumentType,
)
from vehicle_workbench.proofs.infra.errors import SDCAssertionError as SDCAssertionError
from vehicle_workbench.proofs.infra.errors import SDCFileError as SDCFileError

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
