r"""Controllability, stabilizability and Hurwitz certificates of a state-dependent pair.

Exact maximal minors of the Kalman matrix :math:`K = [B, AB, \dots, A^{n-1}B]`
(:class:`KalmanMinors`), a covering of a box by pieces each with one minor proved
nonzero (:func:`cover`), the rank certificate over a box (:func:`certify_controllable`),
pointwise PBH tests at 50 digits (:func:`uncontrollable_modes`), a search for an
uncontrollable mode (:func:`find_uncontrollable_mode`) and the exact Routh–Hurwitz test
(:func:`is_hurwitz`) beside the float :func:`hurwitz_abscissa`.  Nothing here knows of
vehicles.
"""
from __future__ import annotations

from vehicle_workbench.proofs.controllability._hurwitz import (
    characteristic_coefficients as characteristic_coefficients,
)
from vehicle_workbench.proofs.controllability._hurwitz import hurwitz_minors as hurwitz_minors
from vehicle_workbench.proofs.controllability._hurwitz import is_hurwitz as is_hurwitz
from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors as KalmanMinors
from vehicle_workbench.proofs.controllability._kalman_minors import Minor as Minor
from vehicle_workbench.proofs.controllability._kalman_minors import subsets_at as subsets_at
from vehicle_workbench.proofs.controllability._minor_cover import Budget as Budget
from vehicle_workbench.proofs.controllability._minor_cover import Cover as Cover
from vehicle_workbench.proofs.controllability._minor_cover import FactorEnclosure as FactorEnclosure
from vehicle_workbench.proofs.controllability._minor_cover import cover as cover
from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator as PairEvaluator
from vehicle_workbench.proofs.controllability._mode_search import (
    UncontrollableMode as UncontrollableMode,
)
from vehicle_workbench.proofs.controllability._mode_search import (
    find_uncontrollable_mode as find_uncontrollable_mode,
)
from vehicle_workbench.proofs.controllability._mode_search import (
    float_kalman_gap as float_kalman_gap,
)
from vehicle_workbench.proofs.controllability._mode_search import (
    float_matrix_function as float_matrix_function,
)
from vehicle_workbench.proofs.controllability._pbh import DPS as DPS
from vehicle_workbench.proofs.controllability._pbh import RANK_TOL as RANK_TOL
from vehicle_workbench.proofs.controllability._pbh import MatrixAtPoint as MatrixAtPoint
from vehicle_workbench.proofs.controllability._pbh import Mode as Mode
from vehicle_workbench.proofs.controllability._pbh import Scaling as Scaling
from vehicle_workbench.proofs.controllability._pbh import exact as exact
from vehicle_workbench.proofs.controllability._pbh import exact_rank as exact_rank
from vehicle_workbench.proofs.controllability._pbh import (
    exact_stabilizability as exact_stabilizability,
)
from vehicle_workbench.proofs.controllability._pbh import kalman_gap as kalman_gap
from vehicle_workbench.proofs.controllability._pbh import routh_hurwitz as routh_hurwitz
from vehicle_workbench.proofs.controllability._pbh import scaled_krylov as scaled_krylov
from vehicle_workbench.proofs.controllability._pbh import to_mpf as to_mpf
from vehicle_workbench.proofs.controllability._pbh import (
    uncontrollable_modes as uncontrollable_modes,
)
from vehicle_workbench.proofs.controllability._rank_certificate import Minor as Minor
from vehicle_workbench.proofs.controllability._rank_certificate import (
    RankCertificate as RankCertificate,
)
from vehicle_workbench.proofs.controllability._rank_certificate import (
    RankCounterexample as RankCounterexample,
)
from vehicle_workbench.proofs.controllability._rank_certificate import (
    certify_controllable as certify_controllable,
)

__all__ = [
    "characteristic_coefficients",
    "hurwitz_minors",
    "is_hurwitz",
    "Minor",
    "KalmanMinors",
    "subsets_at",
    "Budget",
    "FactorEnclosure",
    "Cover",
    "cover",
    "PairEvaluator",
    "UncontrollableMode",
    "find_uncontrollable_mode",
    "float_matrix_function",
    "float_kalman_gap",
    "RANK_TOL",
    "MatrixAtPoint",
    "Scaling",
    "exact",
    "to_mpf",
    "kalman_gap",
    "scaled_krylov",
    "Mode",
    "uncontrollable_modes",
    "exact_rank",
    "DPS",
    "routh_hurwitz",
    "exact_stabilizability",
    "Minor",
    "RankCounterexample",
    "RankCertificate",
    "certify_controllable",
]
