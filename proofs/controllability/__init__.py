r"""Controllability, stabilizability and Hurwitz certificates of a state-dependent pair.

Exact maximal minors of the Kalman matrix :math:`K = [B, AB, \dots, A^{n-1}B]`
(:class:`KalmanMinors`), a covering of a box by pieces each with one minor proved
nonzero (:func:`cover`), the rank certificate over a box (:func:`certify_controllable`),
pointwise PBH tests at 50 digits (:func:`uncontrollable_modes`), exact stabilizability of
a constant pair (:func:`exact_stabilizability`), a search for an uncontrollable mode
(:func:`find_uncontrollable_mode`) and the exact Routh–Hurwitz tests of a matrix
(:func:`is_hurwitz`) and of a polynomial (:func:`is_hurwitz_polynomial`); their float
counterpart is :func:`vehicle_workbench.sim.solvers.hurwitz_abscissa`.  Exact arb balls
of numbers are :func:`vehicle_workbench.proofs.intervals.exact_ball`.  Nothing here
knows of vehicles.
"""

from __future__ import annotations

from vehicle_workbench.proofs.controllability._block_forcing import (
    BlockForcingCertificate as BlockForcingCertificate,
)
from vehicle_workbench.proofs.controllability._block_forcing import (
    certify_block_forcing as certify_block_forcing,
)
from vehicle_workbench.proofs.controllability._faces import FaceState as FaceState
from vehicle_workbench.proofs.controllability._faces import face_refutation as face_refutation
from vehicle_workbench.proofs.controllability._hurwitz import (
    characteristic_coefficients as characteristic_coefficients,
)
from vehicle_workbench.proofs.controllability._hurwitz import (
    hurwitz_determinants as hurwitz_determinants,
)
from vehicle_workbench.proofs.controllability._hurwitz import hurwitz_minors as hurwitz_minors
from vehicle_workbench.proofs.controllability._hurwitz import is_hurwitz as is_hurwitz
from vehicle_workbench.proofs.controllability._hurwitz import (
    is_hurwitz_polynomial as is_hurwitz_polynomial,
)
from vehicle_workbench.proofs.controllability._interval_rank import (
    RegularityCertificate as RegularityCertificate,
)
from vehicle_workbench.proofs.controllability._interval_rank import (
    certify_regular as certify_regular,
)
from vehicle_workbench.proofs.controllability._interval_rank import (
    kalman_label as kalman_label,
)
from vehicle_workbench.proofs.controllability._invariant import HurwitzOnBox as HurwitzOnBox
from vehicle_workbench.proofs.controllability._invariant import InvariantSplit as InvariantSplit
from vehicle_workbench.proofs.controllability._invariant import (
    LeftNullSplit as LeftNullSplit,
)
from vehicle_workbench.proofs.controllability._invariant import (
    certify_hurwitz as certify_hurwitz,
)
from vehicle_workbench.proofs.controllability._invariant import (
    constant_invariant_split as constant_invariant_split,
)
from vehicle_workbench.proofs.controllability._invariant import (
    left_null_split as left_null_split,
)
from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors as KalmanMinors
from vehicle_workbench.proofs.controllability._kalman_minors import Minor as Minor
from vehicle_workbench.proofs.controllability._kalman_minors import (
    kalman_gram_det as kalman_gram_det,
)
from vehicle_workbench.proofs.controllability._local_pbh import LocalPBH as LocalPBH
from vehicle_workbench.proofs.controllability._local_pbh import local_pbh as local_pbh
from vehicle_workbench.proofs.controllability._minor_cover import Budget as Budget
from vehicle_workbench.proofs.controllability._minor_cover import Cover as Cover
from vehicle_workbench.proofs.controllability._minor_cover import cover as cover
from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator as PairEvaluator
from vehicle_workbench.proofs.controllability._mode_search import (
    UncontrollableMode as UncontrollableMode,
)
from vehicle_workbench.proofs.controllability._mode_search import (
    find_uncontrollable_mode as find_uncontrollable_mode,
)
from vehicle_workbench.proofs.controllability._pbh import DPS as DPS
from vehicle_workbench.proofs.controllability._pbh import RANK_TOL as RANK_TOL
from vehicle_workbench.proofs.controllability._pbh import MatrixAtPoint as MatrixAtPoint
from vehicle_workbench.proofs.controllability._pbh import Mode as Mode
from vehicle_workbench.proofs.controllability._pbh import Scaling as Scaling
from vehicle_workbench.proofs.controllability._pbh import exact_rank as exact_rank
from vehicle_workbench.proofs.controllability._pbh import (
    exact_stabilizability as exact_stabilizability,
)
from vehicle_workbench.proofs.controllability._pbh import kalman_gap as kalman_gap
from vehicle_workbench.proofs.controllability._pbh import (
    uncontrollable_modes as uncontrollable_modes,
)
from vehicle_workbench.proofs.controllability._rank_certificate import (
    RankCertificate as RankCertificate,
)
from vehicle_workbench.proofs.controllability._rank_certificate import (
    RankCounterexample as RankCounterexample,
)
from vehicle_workbench.proofs.controllability._rank_certificate import (
    certify_controllable as certify_controllable,
)
from vehicle_workbench.proofs.controllability._stabilizability import PBHDecision as PBHDecision
from vehicle_workbench.proofs.controllability._stabilizability import RankFacts as RankFacts
from vehicle_workbench.proofs.controllability._stabilizability import pbh_cascade as pbh_cascade
from vehicle_workbench.proofs.controllability._structural import (
    EntryClass as EntryClass,
)
from vehicle_workbench.proofs.controllability._structural import (
    Forcing as Forcing,
)
from vehicle_workbench.proofs.controllability._structural import (
    PatternWitness as PatternWitness,
)
from vehicle_workbench.proofs.controllability._structural import (
    StrongStructuralVerdict as StrongStructuralVerdict,
)
from vehicle_workbench.proofs.controllability._structural import (
    StructuralCertificate as StructuralCertificate,
)
from vehicle_workbench.proofs.controllability._structural import (
    ThreeValuedPattern as ThreeValuedPattern,
)
from vehicle_workbench.proofs.controllability._structural import (
    certify_structurally_controllable as certify_structurally_controllable,
)
from vehicle_workbench.proofs.controllability._structural import (
    strong_structural_controllability as strong_structural_controllability,
)
from vehicle_workbench.proofs.controllability._structural import (
    three_valued_pattern as three_valued_pattern,
)

__all__ = [
    "characteristic_coefficients",
    "hurwitz_determinants",
    "hurwitz_minors",
    "is_hurwitz",
    "is_hurwitz_polynomial",
    "BlockForcingCertificate",
    "certify_block_forcing",
    "FaceState",
    "face_refutation",
    "InvariantSplit",
    "constant_invariant_split",
    "HurwitzOnBox",
    "certify_hurwitz",
    "LeftNullSplit",
    "left_null_split",
    "RegularityCertificate",
    "certify_regular",
    "kalman_label",
    "Minor",
    "KalmanMinors",
    "kalman_gram_det",
    "Budget",
    "Cover",
    "cover",
    "PairEvaluator",
    "UncontrollableMode",
    "find_uncontrollable_mode",
    "DPS",
    "RANK_TOL",
    "MatrixAtPoint",
    "Scaling",
    "kalman_gap",
    "Mode",
    "uncontrollable_modes",
    "exact_rank",
    "exact_stabilizability",
    "RankCounterexample",
    "RankCertificate",
    "certify_controllable",
    "EntryClass",
    "ThreeValuedPattern",
    "three_valued_pattern",
    "Forcing",
    "PatternWitness",
    "StrongStructuralVerdict",
    "strong_structural_controllability",
    "StructuralCertificate",
    "certify_structurally_controllable",
    "LocalPBH",
    "local_pbh",
    "RankFacts",
    "PBHDecision",
    "pbh_cascade",
]
