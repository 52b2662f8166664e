r"""LMI certificates with cvxpy: common Lyapunov functions, stabilizability margins, peaks.

Every answer of a semidefinite solver is numerical evidence, re-checked here with numpy
eigenvalues of the returned matrices (the margin of that check is reported); none of
it knows of vehicles.

Public surface
--------------
:func:`common_lyapunov`, :func:`convex_combination_witness`
    A common :math:`P \succeq I` with :math:`A_i^TP + PA_i \preceq -2\alpha P` for a
    family of matrices, and an unstable convex combination that proves none exists.
:func:`stabilizability_margin`, :func:`riccati_margin`, :func:`certify_margin`
    The margin :math:`\alpha^*(A, B) = \sup\{\alpha : \exists P \succeq I,\;
    AP + PA^T - BB^T \preceq -2\alpha P\}` by LMI bisection, by a Riccati equation,
    and one LMI solve certifying a value.
:func:`peak_bound`
    The smallest invariant ellipsoid of :math:`\dot x = Ax + Bw`,
    :math:`|w| \le \bar w`, and the bound on :math:`|Cx|` it gives.
:class:`LMIResult`, :class:`PeakBound`
    Their results.

Examples
--------
>>> import numpy as np
>>> A, B = np.array([[1.0]]), np.array([[2.0]])   # unstable, controllable: margin 1
>>> round(riccati_margin(A, B), 6), certify_margin(A, B, 0.99).status
(1.0, 'feasible')
"""

from __future__ import annotations

from vehicle_workbench.analysis.lmi._certificates import LMIResult as LMIResult
from vehicle_workbench.analysis.lmi._certificates import PeakBound as PeakBound
from vehicle_workbench.analysis.lmi._certificates import certify_margin as certify_margin
from vehicle_workbench.analysis.lmi._certificates import common_lyapunov as common_lyapunov
from vehicle_workbench.analysis.lmi._certificates import (
    convex_combination_witness as convex_combination_witness,
)
from vehicle_workbench.analysis.lmi._certificates import peak_bound as peak_bound
from vehicle_workbench.analysis.lmi._certificates import riccati_margin as riccati_margin
from vehicle_workbench.analysis.lmi._certificates import solvers as solvers
from vehicle_workbench.analysis.lmi._certificates import (
    stabilizability_margin as stabilizability_margin,
)

__all__ = [
    "solvers",
    "LMIResult",
    "common_lyapunov",
    "convex_combination_witness",
    "stabilizability_margin",
    "riccati_margin",
    "certify_margin",
    "PeakBound",
    "peak_bound",
]
