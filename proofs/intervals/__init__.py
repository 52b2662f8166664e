"""Rigorous interval arithmetic with python-flint ``arb`` balls, knowing nothing of vehicles.

A number becomes an exact arb ball (:func:`exact_ball`, the one conversion every engine
uses); an expression of sympy is compiled to a ball function (:class:`ArbFunction`); its
range over a box is enclosed (:func:`bounds`, with the mean-value form
:func:`mean_value_form` that :class:`Enclosure` and :func:`enclose_max_1d` share); its
sign over a box is proved by branch and bound (:func:`certify_sign`); removable
singularities such as ``sin(x)/x`` stay removable (:func:`removable_quotient`,
:func:`regularize`); and
:func:`undefined_conditions` lists where a matrix of expressions may be undefined.
"""

from __future__ import annotations

from vehicle_workbench.proofs.intervals._constants import constant_sign as constant_sign
from vehicle_workbench.proofs.intervals._constants import inward_rational as inward_rational
from vehicle_workbench.proofs.intervals._definedness import Condition as Condition
from vehicle_workbench.proofs.intervals._definedness import (
    undefined_conditions as undefined_conditions,
)
from vehicle_workbench.proofs.intervals._enclosure import ArbFunction as ArbFunction
from vehicle_workbench.proofs.intervals._enclosure import MaxEnclosure as MaxEnclosure
from vehicle_workbench.proofs.intervals._enclosure import bounds as bounds
from vehicle_workbench.proofs.intervals._enclosure import enclose_max_1d as enclose_max_1d
from vehicle_workbench.proofs.intervals._enclosure import exact_ball as exact_ball
from vehicle_workbench.proofs.intervals._enclosure import (
    high_precision_value as high_precision_value,
)
from vehicle_workbench.proofs.intervals._enclosure import hull as hull
from vehicle_workbench.proofs.intervals._enclosure import interval as interval
from vehicle_workbench.proofs.intervals._enclosure import mean_value_form as mean_value_form
from vehicle_workbench.proofs.intervals._removable import RemovableQuotient as RemovableQuotient
from vehicle_workbench.proofs.intervals._removable import is_identically_zero as is_identically_zero
from vehicle_workbench.proofs.intervals._removable import is_pythagorean_zero as is_pythagorean_zero
from vehicle_workbench.proofs.intervals._removable import readable as readable
from vehicle_workbench.proofs.intervals._removable import regularize as regularize
from vehicle_workbench.proofs.intervals._removable import removable_quotient as removable_quotient
from vehicle_workbench.proofs.intervals._sign import Box as Box
from vehicle_workbench.proofs.intervals._sign import Enclosure as Enclosure
from vehicle_workbench.proofs.intervals._sign import SignCertificate as SignCertificate
from vehicle_workbench.proofs.intervals._sign import Zero as Zero
from vehicle_workbench.proofs.intervals._sign import certify_sign as certify_sign

__all__ = [
    "constant_sign",
    "inward_rational",
    "exact_ball",
    "ArbFunction",
    "interval",
    "hull",
    "bounds",
    "mean_value_form",
    "MaxEnclosure",
    "enclose_max_1d",
    "high_precision_value",
    "Box",
    "Zero",
    "SignCertificate",
    "Enclosure",
    "certify_sign",
    "RemovableQuotient",
    "removable_quotient",
    "regularize",
    "is_identically_zero",
    "Condition",
    "undefined_conditions",
    "is_pythagorean_zero",
    "readable",
]
