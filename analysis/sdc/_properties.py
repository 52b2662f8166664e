r"""The six properties of ``workbench check-sdc``, in report order, and where each lives.

Each function takes an :class:`~analysis.sdc._model.SDCModel` and returns a
:class:`~analysis.sdc._result.PropertyResult` whose status is computed, never typed in:

* :mod:`analysis.sdc._identity`: ``identity`` and ``equilibrium``, the factorisation;
* :mod:`analysis.sdc._pair`: ``controllability``, ``stabilizability`` and
  ``detectability``, the pair :math:`(A(x), B(x))` (and :math:`(A, Q^{1/2})`);
* :mod:`analysis.sdc._riccati`: ``riccati``, sampled at best;
* :mod:`analysis.sdc._result`: the result type, its status words and shared helpers.
"""

from __future__ import annotations

from vehicle_workbench.analysis.sdc._identity import equilibrium, identity
from vehicle_workbench.analysis.sdc._pair import controllability, detectability, stabilizability
from vehicle_workbench.analysis.sdc._result import (
    PROPERTIES,
    PROPERTY_STATUSES,
    REFUTED_BY_UNCONTROLLABLE_MODE,
    TIME_LIMIT,
    PropertyResult,
    not_finished,
    percent,
)
from vehicle_workbench.analysis.sdc._riccati import riccati

__all__ = [
    "PropertyResult",
    "PROPERTY_STATUSES",
    "PROPERTIES",
    "REFUTED_BY_UNCONTROLLABLE_MODE",
    "identity",
    "equilibrium",
    "controllability",
    "stabilizability",
    "detectability",
    "riccati",
    "percent",
    "TIME_LIMIT",
    "not_finished",
]
