"""LMI certificates with cvxpy: common Lyapunov functions, stabilizability margins, peaks.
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
from vehicle_workbench.analysis.lmi._certificates import (
    stabilizability_margin as stabilizability_margin,
)

__all__ = [
    "LMIResult",
    "common_lyapunov",
    "convex_combination_witness",
    "stabilizability_margin",
    "riccati_margin",
    "certify_margin",
    "PeakBound",
    "peak_bound",
]
