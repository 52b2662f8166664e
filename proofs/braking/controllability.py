r"""Assumption 3.4 by machine: the matrix M, M21, det(M12), the δ = 0 construction, PBH.

The seed (§3.3.2) builds :math:`M \in \mathbb R^{7\times7}` from the four columns of
:math:`G_1` and the :math:`T_f, T_{rr}, T_{rl}` columns of :math:`A_1G_1`, finds

.. math:: M = \begin{pmatrix} 0_{3\times4} & M_{12} \\ M_{21} & * \end{pmatrix},\quad
          M_{21} = \mathrm{diag}\Bigl[\frac1\tau, \frac{R_w}{J_wV_x}, \frac{R_w}{J_wV_x},
          \frac{R_w}{J_wV_x}\Bigr],\quad
          \det M_{12} = -\frac{2E_1E_2E_3R_w^3l_3\sin\delta}{J_w^3J_vm^2V_x^3},

and for :math:`\delta = 0` replaces the fifth column by the first column of
:math:`A_1^2G_1`.  Everything here is computed on the *abstract* slopes ``E1, E2, E3``
(the model's :math:`A_1` before the friction curve is substituted), with Berkowitz
determinants and ``factor``: no ``simplify`` of a large expression is needed.

Beyond the seed: the block argument is a PBH argument.  If :math:`w^TG_1 = 0` then
:math:`w` is supported on :math:`(V_x, V_y, \gamma)`, and :math:`w^TA_1 = sw^T` forces
:math:`w^TA_1[0{:}3, 3{:}7] = 0`.  So :math:`(A_1, G_1)` is controllable wherever the
3×4 block :math:`A_{12} = A_1[0{:}3, 3{:}7]` has rank 3, i.e. wherever one of its four
3×3 minors (one per choice of three :math:`A_1G_1` columns, :func:`m12_determinants`)
is nonzero — and where all vanish, :func:`uncontrollable_families` solves the PBH
equations for the uncontrollable modes.

Examples
--------
>>> st = m_structure("lambda_v", "chord")
>>> st.zero_block.is_zero_matrix, st.det_M12
(True, -2*E1*E2*E3*R_w**3*l_3*sin(delta)/(J_v*J_w**3*V_x**3*m**2))
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cache

import sympy as sp

from vehicle_workbench.proofs.braking.model import IdentityProof, braking_model, sdc_identity
from vehicle_workbench.proofs.braking.parameters import (
    braking_parameters,
    braking_symbols,
    seed_weights,
)
from vehicle_workbench.proofs.infra.symbolic_cache import disk_cache
from vehicle_workbench.proofs.intervals import ArbFunction

__all__ = ["MStructure", "m_structure", "Delta0Construction", "delta0_construction",
           "seed_bracket_delta0", "m12_determinants", "UncontrollableFamily",
           "uncontrollable_families", "StabilizabilityStructure",
           "stabilizability_structure", "INPUT_NAMES", "Chapter3Symbolic",
           "chapter3_symbolic"]

INPUT_NAMES = ("delta_S", "T_f", "T_rr", "T_rl")


def _det(matrix: sp.Matrix) -> sp.Expr:
    return sp.factor(sp.cancel(matrix.det(method="berkowitz")))


@dataclass(frozen=True)
class MStructure:
    """The seed's M and its blocks (abstract slopes ``E1, E2, E3``)."""

    M: sp.Matrix
    zero_block: sp.Matrix
    M21: sp.Matrix
    M12: sp.Matrix
    det_M12: sp.Expr


@cache
def m_structure(friction_velocity: str, sdc_force: str) -> MStructure:
    r"""M = [G1, (A1 G1)[:, T_f, T_rr, T_rl]] and :math:`\det M_{12}` (Berkowitz, factored)."""
    model = braking_model(friction_velocity, sdc_force)
    AG = model.A1_abstract * model.G1
    M = sp.Matrix.hstack(model.G1, AG[:, 1:4])
    M12 = M[0:3, 4:7]
    return MStructure(M, M[0:3, 0:4], M[3:7, 0:4], M12, _det(M12))


@dataclass(frozen=True)
class Delta0Construction:
    r"""The seed's :math:`\delta = 0` variant: column 5 of M ← first column of :math:`A_1^2G_1`.

    ``det_at_zero`` is :math:`\det M_{12}` at :math:`\delta = 0`, factored;
    ``det_general`` the same determinant for any δ; ``speed_factor`` the factor of
    ``det_at_zero`` that is neither a slope nor a monomial (a polynomial in
    :math:`V_x`), ``slopes`` the slope symbols it contains.
    """

    M: sp.Matrix
    zero_block: sp.Matrix
    det_at_zero: sp.Expr
    det_general: sp.Expr
    speed_factor: sp.Expr
    slopes: tuple[sp.Symbol, ...]


@cache
def delta0_construction(friction_velocity: str, sdc_force: str) -> Delta0Construction:
    """Build the δ = 0 construction exactly as the seed describes it."""
    model = braking_model(friction_velocity, sdc_force)
    delta = model.states[3]
    st = m_structure(friction_velocity, sdc_force)
    M = st.M.copy()
    M[:, 4] = model.A1_abstract * (model.A1_abstract * model.G1[:, 0])
    at_zero = _det(M[0:3, 4:7].xreplace({delta: 0}))
    general = _det(M[0:3, 4:7])
    _, factors = sp.factor_list(sp.numer(at_zero))
    Vx = model.states[0]
    speed = [f for f, _ in factors if f.has(Vx) and not f.is_Symbol and not f.is_Pow
             and f.free_symbols.isdisjoint(model.E)]
    slopes = tuple(e for e in model.E if at_zero.has(e))
    return Delta0Construction(M, M[0:3, 0:4], at_zero, general,
                              sp.Mul(*speed) if speed else sp.Integer(1), slopes)


def seed_bracket_delta0(friction_velocity: str = "lambda_v",
                        sdc_force: str = "chord") -> sp.Expr:
    r"""The seed's bracket for δ = 0 as the spec reads it:
    :math:`(1-\lambda_f)(1 + R_w^2/J_w)E_1^2 + (1-\lambda_{rr})E_1E_2 + (1-\lambda_{rl})E_1E_3`.

    The factor printed as "(1 + RJ2w w)" is garbled; it is read as :math:`1 + R_w^2/J_w`
    (dimensionally odd: :math:`R_w^2/J_w` is in 1/kg).  The comparisons made with it
    (:func:`proofs.braking.envelope` and the ledger) do not depend on that factor.
    """
    model = braking_model(friction_velocity, sdc_force)
    s = braking_symbols()
    E1, E2, E3 = model.E
    lam = [s["lambda_star"] + e for e in model.states[4:]]
    return ((1 - lam[0]) * (1 + s["R_w"] ** 2 / s["J_w"]) * E1**2 + (1 - lam[1]) * E1 * E2
            + (1 - lam[2]) * E1 * E3)


@cache
def m12_determinants(friction_velocity: str, sdc_force: str) -> dict[str, sp.Expr]:
    r"""The four M-type constructions: :math:`M = [G_1, \text{three columns of } A_1G_1]`.

    Keyed by the input whose :math:`A_1G_1` column is left out (``delta_S`` is the
    seed's M).  Each M is block triangular like the seed's, so (A1, G1) is
    controllable where any of the four :math:`\det M_{12}` is nonzero.
    """
    model = braking_model(friction_velocity, sdc_force)
    AG = model.A1_abstract * model.G1
    out = {}
    for drop in range(4):
        cols = [k for k in range(4) if k != drop]
        out[INPUT_NAMES[drop]] = sp.trigsimp(_det(AG[0:3, cols]))
    return out


@dataclass(frozen=True)
class UncontrollableFamily:
    r"""States where (A1, G1) is *not* controllable, solved from PBH at δ = 0.

    Attributes
    ----------
    zero_slopes :
        Indices (0 = f, 1 = rr, 2 = rl) of the slopes that vanish.
    w :
        Left vector (1×7) with :math:`w^TG_1 = 0` and :math:`w^TA_1 = s\,w^T`.
    eigenvalue :
        The uncontrollable eigenvalue :math:`s` (parameters symbolic).
    conditions :
        Values of :math:`V_x`, γ fixed by the PBH equations (δ = 0); a state variable
        not listed is free.
    residual :
        :math:`w^T[A_1 - sI,\ G_1]` under the conditions, with the seed's parameters
        (exact radicals): the zero row is the proof.
    stabilizable :
        Whether the eigenvalue is < 0 with the seed's parameters (then the pair is
        still stabilizable at these states; at :math:`s = 0` it is not).
    """

    zero_slopes: tuple[int, ...]
    w: sp.Matrix
    eigenvalue: sp.Expr
    conditions: dict
    residual: sp.Matrix
    stabilizable: bool

    @property
    def name(self) -> str:
        return "=".join(f"E{k + 1}" for k in self.zero_slopes) + "=0"


def _positive_at_seed(expr) -> bool:
    """``expr > 0`` with the seed's parameters, decided by an arb enclosure (a constant
    whose enclosure straddles 0 counts as not positive)."""
    value = sp.sympify(expr).xreplace(braking_parameters())
    return bool(ArbFunction(value, ())([]) > 0)


@cache
def uncontrollable_families(friction_velocity: str, sdc_force: str
                            ) -> tuple[UncontrollableFamily, ...]:
    r"""Every way :math:`A_{12}` can lose rank (at least two slopes zero), solved for the
    PBH eigen-conditions at δ = 0.

    For each set of vanishing slopes, every left null vector :math:`w` of
    :math:`A_{12}` (a basis of the null space) is tested: :math:`w^TA_{11} = s\,w^T` is
    solved for :math:`(s, V_x, \gamma)`; solutions with :math:`V_x \le 0` are dropped,
    and one already found for fewer vanishing slopes is not repeated.  Whether a slope
    can vanish at all is :mod:`proofs.braking.chord_slope`'s business: these are conditional
    families.
    """
    model = braking_model(friction_velocity, sdc_force)
    A = model.A1_abstract
    Vx, _, gamma, delta = model.states[:4]
    s = sp.Symbol("s")
    A11 = A[0:3, 0:3].xreplace({delta: 0})
    A12 = A[0:3, 3:7].xreplace({delta: 0})
    seen, out = set(), []
    for size in (2, 3):
        for zero in itertools.combinations(range(3), size):
            sub = {model.E[k]: 0 for k in zero}
            for vec in A12.xreplace(sub).T.nullspace():
                w = (vec.T / next(x for x in reversed(vec) if x != 0)).applyfunc(sp.cancel)
                eqs = [sp.numer(sp.together(x)) for x in (w * A11 - s * w)]
                for sol in sp.solve([q for q in eqs if q != 0], [s, Vx, gamma], dict=True):
                    if Vx in sol and not _positive_at_seed(sol[Vx]):
                        continue
                    key = (tuple(w), tuple(sorted((str(k), str(v)) for k, v in sol.items())))
                    if key in seen:
                        continue
                    seen.add(key)
                    out.append(_family(model, zero, w, sol, s))
    return tuple(out)


def _family(model, zero, w, sol, s) -> UncontrollableFamily:
    delta = model.states[3]
    w7 = sp.Matrix.hstack(w, sp.zeros(1, 4))
    eig = sol[s]
    cond = {k: v for k, v in sol.items() if k != s}
    sub = {model.E[k]: 0 for k in zero} | {delta: 0} | cond
    pencil = sp.Matrix.hstack(model.A1_abstract - eig * sp.eye(7), model.G1)
    # exact at the seed's parameters (the radicals of the conditions simplify there)
    residual = (w7 * pencil).xreplace(sub).xreplace(braking_parameters()).applyfunc(
        lambda x: sp.radsimp(sp.cancel(x)))
    return UncontrollableFamily(zero, w7, eig, cond, residual, _positive_at_seed(-eig))


@dataclass(frozen=True)
class StabilizabilityStructure:
    r"""Why (A, B) is stabilizable when (A1, G1) is, and why (A, Q^½) is observable.

    ``augment``: the last row of :math:`A` is :math:`[0, -k_1]` and the last row of
    :math:`B` is 0, so for :math:`\mathrm{Re}\,s \ge 0` (where :math:`-k_1 - s \ne 0`)
    :math:`\mathrm{rank}[A - sI, B] = 1 + \mathrm{rank}[A_1 - sI, G_1]`; the extra mode
    :math:`-k_1 < 0` is stable.  ``cancel``: :math:`(A, B) = (A_1, G_1)`.
    Observability: ``cancel`` has :math:`Q \succ 0` (diagonal, positive), so
    :math:`Q^{1/2}` is invertible.  ``augment`` has :math:`Q_{aug} = \mathrm{diag}(Q, 0)`,
    singular: its only candidate unobservable mode is :math:`e_8`, observable iff
    :math:`b \ne 0`; ``b_first`` is :math:`b_1` (the :math:`V_x` row), whose sign the
    envelope module proves.
    """

    last_row_A: sp.Matrix
    last_row_B: sp.Matrix
    k1_positive: bool
    q_positive: bool
    b_first: sp.Expr


@cache
def stabilizability_structure(friction_velocity: str, sdc_force: str
                              ) -> StabilizabilityStructure:
    """Read the block structure of the augmented pair off the model."""
    model = braking_model(friction_velocity, sdc_force)
    Q, _ = seed_weights()
    k1 = braking_symbols()["k_1"]
    return StabilizabilityStructure(
        model.A_aug[7, :], model.B_aug[7, :], bool(braking_parameters()[k1] > 0),
        all(Q[i, i] > 0 for i in range(7)) and Q.is_diagonal(), model.b[0])


@dataclass(frozen=True)
class Chapter3Symbolic:
    """Every symbolic result of chapter 3 for one interpretation (one cache entry)."""

    identity: IdentityProof
    structure: MStructure
    delta0: Delta0Construction
    determinants: dict
    families: tuple[UncontrollableFamily, ...]
    stabilizability: StabilizabilityStructure


@disk_cache("vehicle_workbench.proofs.braking.model", "vehicle_workbench.proofs.braking.friction",
            "vehicle_workbench.proofs.braking.parameters", returns=Chapter3Symbolic)
def chapter3_symbolic(friction_velocity: str = "lambda_v", sdc_force: str = "chord"
                      ) -> Chapter3Symbolic:
    """The chapter-3 symbolic pipeline: (3.4), M, det(M12), δ = 0, minors, PBH families.

    Content-keyed on disk (:mod:`proofs.infra.symbolic_cache`): warm, it is one unpickle.
    """
    return Chapter3Symbolic(
        sdc_identity(friction_velocity, sdc_force),
        m_structure(friction_velocity, sdc_force),
        delta0_construction(friction_velocity, sdc_force),
        m12_determinants(friction_velocity, sdc_force),
        uncontrollable_families(friction_velocity, sdc_force),
        stabilizability_structure(friction_velocity, sdc_force))
