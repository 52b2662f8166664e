r"""The SDC checker: is a state-dependent factorisation fit for an SDRE controller?

``check_sdc(model)`` checks a plant :math:`\dot x = f(x) + B(x)u` and a factorisation
:math:`f(x) = A(x)x + b(x)` over a box of states: identity, equilibrium, controllability,
stabilizability, detectability and Riccati solvability, each proved, refuted at a
concrete state, unknown with its reason, or sampled.  Models come from a TOML file
(:func:`load_sdc`, :func:`loads_sdc`) or from sympy objects (:func:`sdc_model`).
The checker knows nothing of vehicles.
"""
from __future__ import annotations

from vehicle_workbench.analysis.sdc._checker import EXIT_CODES as EXIT_CODES
from vehicle_workbench.analysis.sdc._checker import SDCReport as SDCReport
from vehicle_workbench.analysis.sdc._checker import check_sdc as check_sdc
from vehicle_workbench.analysis.sdc._checker import verdict as verdict
from vehicle_workbench.analysis.sdc._loader import MAX_DEPTH as MAX_DEPTH
from vehicle_workbench.analysis.sdc._loader import MAX_NODES as MAX_NODES
from vehicle_workbench.analysis.sdc._loader import MAX_TEXT as MAX_TEXT
from vehicle_workbench.analysis.sdc._loader import load_sdc as load_sdc
from vehicle_workbench.analysis.sdc._loader import loads_sdc as loads_sdc
from vehicle_workbench.analysis.sdc._loader import parse_expression as parse_expression
from vehicle_workbench.analysis.sdc._model import FUNCTIONS as FUNCTIONS
from vehicle_workbench.analysis.sdc._model import SDCFileError as SDCFileError
from vehicle_workbench.analysis.sdc._model import SDCModel as SDCModel
from vehicle_workbench.analysis.sdc._model import float_box as float_box
from vehicle_workbench.analysis.sdc._model import sdc_model as sdc_model
from vehicle_workbench.analysis.sdc._model import to_rational as to_rational

__all__ = [
    "SDCFileError",
    "SDCModel",
    "sdc_model",
    "FUNCTIONS",
    "to_rational",
    "float_box",
    "load_sdc",
    "loads_sdc",
    "parse_expression",
    "MAX_TEXT",
    "MAX_NODES",
    "MAX_DEPTH",
    "SDCReport",
    "check_sdc",
    "verdict",
    "EXIT_CODES",
]
