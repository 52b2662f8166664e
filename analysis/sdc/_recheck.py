r"""Proof-carrying results: every ``proved`` is rechecked, and cross-checked exactly.

The provers of :mod:`analysis.sdc._properties` (structural controllability, Kalman
minors and covers, slices of the Kalman determinant, exact decompositions of constant
pairs) are long and clever; a bug in one of them once read "stabilizability proved"
for :math:`\dot x_1 = x_1` with no input reaching it.  So no ``proved`` leaves the
checker on the prover's word.  :func:`gate` runs on every result, in report order,
before it is reported:

1. **A certificate** (:class:`Certificate`): what the proof used (the path, the theorem,
   the data a recheck needs), built from the result.
2. **A recheck** (:meth:`Certificate.recheck`), written apart from the provers: it shares
   sympy, arb (:class:`~vehicle_workbench.proofs.intervals.ArbFunction`,
   :func:`~vehicle_workbench.proofs.intervals.certify_sign` for the sign of one
   expression on a box) and nothing else with them.  Per path:

   ``identity``
       the residual :math:`A x + b - f` recomputed; each row zero by sympy's
       ``simplify`` (after ``sinc`` to ``sin(a)/a`` and trigonometric functions to
       exponentials), else, for a row too large to rewrite, 0 within 50-digit arb at
       the corners, the centre and 16 Sobol states (a necessary condition, said so).
   ``structural``
       the pattern of :math:`(A(x), B(x))` read again: an entry is ``0`` only where
       ``simplify`` gives 0, ``*`` only where ``certify_sign`` proves it nonzero on the
       box, ``?`` otherwise; then the colour change (zero forcing) run again on
       :math:`[P_A\ P_B]` and :math:`[P_A^\times\ P_B]` by its own code (the lemma and
       theorem of :mod:`proofs.controllability._structural`: Hershkowitz-Schneider;
       Jarczyk-Svaricek-Alt).  A reading more conservative than the prover's can only
       fail the recheck, never pass a false one.
   ``minors``
       each minor the prover used recomputed as a plain sympy determinant of the named
       Kalman columns; the quotient of its numerator by the prover's factors (to their
       multiplicities, found by division) must be a constant proved nonzero; then the
       box is covered (its own bisection) by pieces on each of which every factor of
       one minor is proved nonzero by arb.
   ``constant-pair``, ``slices``
       exact algebra of its own: the uncontrollable part's characteristic polynomial
       from the *left* null space of :math:`K` (:math:`LA = \bar A L`), strict
       Hurwitz by the Hurwitz determinants (not the Routh array of the prover); for
       slices, :math:`g = \det K` (or :math:`\det KK^\top`) recomputed, shown not
       identically 0 by its exact value at a rational state, factored, every factor of
       constant sign on the box or a polynomial in one state whose real roots in the
       box (counted by Sturm sequences) are the rational slices, each slice constant
       and exactly stabilizable.
   ``implication``
       stabilizability from controllability: the controllability result's own recheck.
   ``positive-definite-Q``
       Sylvester's criterion on :math:`Q` (every leading principal minor > 0), exactly.
   ``dual-…``
       detectability: the same rechecks on the dual pair :math:`(A^\top, C^\top)`,
       :math:`C` a rational basis of the row space of :math:`Q` (rank checked).

   A recheck that fails makes the check an internal error (:class:`RecheckFailed`,
   exit 4, one line): a prover bug is never a proof.
3. **An exact cross-check** (:func:`cross_check`): before a ``proved``
   controllability, stabilizability or detectability is reported, the property is
   decided exactly at a deterministic set of rational states of the box (the corners,
   the centre, the quarter points and integers of each side, a rational Sobol set, and
   the states the prover found hardest, snapped to short rationals), wherever the
   entries there are rational: exact Kalman rank over :math:`\mathbb Q`, the exact
   stabilizability above.  A state that contradicts the proof turns the property into
   ``refuted`` at that exact state, with the contradiction logged as a defect
   (``extra["defect"]``).

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.analysis.sdc._model import sdc_model
>>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
>>> A = sp.Matrix([[1, 0], [x1, -1]]); B = sp.Matrix([[0], [1]])
>>> model = sdc_model("unreached", [x1, x2], [u], f=A * sp.Matrix([x1, x2]), B=B, A=A,
...                   domain={x1: (-2, 2), x2: (-2, 2)})
>>> cross_check(model, "stabilizability")         # x1' = x1 is lost everywhere
{'x1': '-2', 'x2': '-2'}
>>> exact_stabilizable(sp.Matrix([[0, 0], [0, -1]]), sp.Matrix([[0], [1]]))   # λ = 0 lost
False
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import flint
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from vehicle_workbench.proofs.controllability import kalman_gram_det
from vehicle_workbench.proofs.infra.errors import RecheckFailed, WorkbenchError
from vehicle_workbench.proofs.intervals import (
    ArbFunction,
    RemovableQuotient,
    certify_sign,
    constant_sign,
    inward_rational,
    regularize,
)

__all__ = [
    "Certificate",
    "RecheckFailed",
    "certificate_of",
    "cross_check",
    "gate",
    "exact_stabilizable",
    "exact_controllable",
    "canonical_refutation",
    "exact_rank_deficient_state",
]

#: The most rational states of the cross-check (fewer for large pairs: see
#: :func:`cross_check_states`).
CROSS_CHECK_STATES = 256
#: Pieces of the recheck's own cover of the box by minors.
RECHECK_PIECES = 4096
#: Boxes of one sign proof in a recheck.
RECHECK_BOXES = 4000
#: The largest expression (sympy operations) a recheck rewrites symbolically; larger
#: ones are compared by 50-digit arb at rational states instead (said so).
REWRITE_OPS = 120


# -- exact algebra, independent of proofs.controllability ------------------------------------


def _rational(M: sp.MatrixBase) -> DomainMatrix | None:
    if not all(sp.sympify(v).is_Rational for v in M):
        return None
    return DomainMatrix.from_Matrix(sp.Matrix(M)).convert_to(sp.QQ)


def _kalman(A: DomainMatrix, B: DomainMatrix) -> DomainMatrix:
    n = A.shape[0]
    blocks, current = [B], B
    for _ in range(n - 1):
        current = A * current
        blocks.append(current)
    return DomainMatrix.hstack(*blocks) if B.shape[1] else DomainMatrix.zeros((n, 0), sp.QQ)


def exact_controllable(A: sp.MatrixBase, B: sp.MatrixBase) -> bool | None:
    """Exact Kalman rank test over the rationals; None when an entry is not rational.

    Examples
    --------
    >>> import sympy as sp
    >>> exact_controllable(sp.Matrix([[0, 1], [0, 0]]), sp.Matrix([[0], [1]]))
    True
    """
    a, b = _rational(A), _rational(B)
    if a is None or b is None:
        return None
    return b.shape[1] > 0 and _kalman(a, b).rank() == a.shape[0]


def _hurwitz(coeffs: list) -> bool:
    """Strict Hurwitz test by the Hurwitz determinants (leading coefficient made > 0)."""
    c = [sp.Rational(v) for v in coeffs]
    while c and c[0] == 0:
        c.pop(0)
    if len(c) <= 1:
        return True
    if c[0] < 0:
        c = [-v for v in c]
    if any(v <= 0 for v in c):
        return False  # a strictly Hurwitz real polynomial has positive coefficients
    d = len(c) - 1

    def a(k):
        return c[k] if 0 <= k <= d else sp.Integer(0)

    H = sp.Matrix(d, d, lambda i, j: a(2 * j - i + 1))
    return all(H[:k, :k].det() > 0 for k in range(1, d + 1))


def exact_stabilizable(A: sp.MatrixBase, B: sp.MatrixBase) -> bool | None:
    r"""Exact stabilizability of a rational pair from the left null space of K.

    With :math:`L` a basis of :math:`\{w : w^\top K = 0\}` (rows), :math:`LA = \bar A L`
    has a unique solution (the left null space is A-invariant, Cayley-Hamilton) and
    :math:`\chi_{\bar A}` is the uncontrollable part's characteristic polynomial; the
    pair is stabilizable iff it is strictly Hurwitz (a root at 0 or on the imaginary
    axis counts as lost).  None when an entry is not rational.

    Examples
    --------
    >>> import sympy as sp
    >>> exact_stabilizable(sp.Matrix([[1, 0], [0, -1]]), sp.Matrix([[0], [1]]))
    False
    >>> exact_stabilizable(sp.Matrix([[-1, 0], [0, 2]]), sp.Matrix([[0], [1]]))
    True
    """
    a, b = _rational(A), _rational(B)
    if a is None or b is None:
        return None
    n = a.shape[0]
    K = _kalman(a, b)
    left = K.transpose().nullspace()  # rows w with w K = 0 ... as rows of K^T's null space
    if left.shape[0] == 0 or (K.shape[1] and K.rank() == n):
        return True
    L = left.to_Matrix()
    Lt = L.T
    Abar = L * A * Lt * (L * Lt).inv()
    if L * A != Abar * L:
        raise RecheckFailed("the left null space of K is not A-invariant")
    return _hurwitz(Abar.charpoly().all_coeffs())


def _is_zero(value: sp.Expr) -> bool:
    """Whether a constant is 0, proved: sympy simplifies it to 0 (never a guess: a zero
    sympy cannot show stays "not shown 0", which can only lose a refutation)."""
    value = sp.sympify(value)
    return value == 0 or (value.is_number and sp.simplify(value) == 0)


def _constant_lost_mode(A: sp.MatrixBase, B: sp.MatrixBase, Q, name: str) -> str | None:
    """:func:`_lost_mode_of_constants`, None where sympy cannot take a step (an entry
    with a ``CRootOf``, a singular Gram matrix): an exact decision or none at all."""
    try:
        return _lost_mode_of_constants(A, B, Q, name)
    except (NotImplementedError, ValueError, TypeError, ZeroDivisionError):
        return None


def _lost_mode_of_constants(A: sp.MatrixBase, B: sp.MatrixBase, Q, name: str) -> str | None:
    r"""At a state where ``A`` and ``B`` are exact constants (``e``, ``pi``, ``sqrt 2``,
    not all rational), a mode with :math:`\operatorname{Re}\lambda \ge 0` that the input
    cannot reach, proved exactly; else None.

    Rows :math:`w` with :math:`w^\top [B, AB, \dots] = 0` are found by sympy and each
    product checked to be 0 (:func:`_is_zero`); their span :math:`L` must satisfy
    :math:`LA = \bar A L` (checked the same way), so every eigenvalue of :math:`\bar A`
    is an uncontrollable mode (PBH).  :math:`\chi_{\bar A}` then has a root with
    :math:`\operatorname{Re}\lambda \ge 0` when it is not strictly Hurwitz: a Hurwitz
    determinant shown 0, or of negative sign by an arb enclosure.
    """
    if name == "detectability":
        C = _output_rows(Q)
        A, B = sp.Matrix(A).T, C.T
    A, B = sp.Matrix(A), sp.Matrix(B)
    if A.free_symbols or B.free_symbols or _symbolic_size(A, B) > CONSTANT_OPS:
        return None  # exact symbolic algebra only on small constant pairs
    n = A.shape[0]
    K = sp.Matrix.hstack(*[A**k * B for k in range(n)]) if B.shape[1] else sp.zeros(n, 0)
    try:
        left = K.T.nullspace(simplify=True)
    except (NotImplementedError, ValueError, TypeError):
        return None
    if not left:
        return None
    L = sp.Matrix.hstack(*left).T
    if not all(_is_zero(v) for v in L * K):
        return None
    try:
        Abar = sp.simplify(L * A * L.T * (L * L.T).inv())
    except (ValueError, ZeroDivisionError, NotImplementedError):
        return None
    if not all(_is_zero(v) for v in L * A - Abar * L):
        return None
    if name == "controllability":
        return f"exact: {L.shape[0]} left null vector(s) of the Kalman matrix, w K = 0 shown"
    coeffs = [sp.simplify(c) for c in Abar.charpoly().all_coeffs()]
    failed = _not_hurwitz(coeffs)
    if failed is None:
        return None
    # the polynomial itself is not printed: its constants (pi, E) would read as states
    # of the same names
    return (
        f"exact: the uncontrollable part, of dimension {len(coeffs) - 1}, has a mode "
        f"with Re λ ≥ 0: its characteristic polynomial's {failed.removeprefix('whose ')}"
    )


#: The largest constant pair (n times the operations of its entries) decided with exact
#: constants (sympy simplification is slow on large exponential entries).
CONSTANT_OPS = 200


def _not_hurwitz(coeffs: list) -> str | None:
    """Why a polynomial with exact constant coefficients has a root with Re >= 0 (a
    coefficient or Hurwitz determinant shown 0, or proved negative), or None."""
    c = list(coeffs)
    while c and _is_zero(c[0]):
        c.pop(0)
    if len(c) <= 1:
        return None
    sign = constant_sign(c[0])
    if sign not in (1, -1):
        return None
    c = [sign * v for v in c]
    d = len(c) - 1
    for k, v in enumerate(c):
        if _is_zero(v):
            return f"whose coefficient of s^{d - k} is exactly 0"
        if constant_sign(v) == -1:
            return f"whose coefficient of s^{d - k} is negative"

    def a(k):
        return c[k] if 0 <= k <= d else sp.Integer(0)

    H = sp.Matrix(d, d, lambda i, j: a(2 * j - i + 1))
    for k in range(1, d + 1):
        minor = sp.simplify(H[:k, :k].det())
        if _is_zero(minor):
            return f"whose Hurwitz determinant {k} is exactly 0"
        if constant_sign(minor) == -1:
            return f"whose Hurwitz determinant {k} is negative"
    return None


def _output_rows(Q: sp.MatrixBase) -> sp.Matrix:
    rows = sp.Matrix(Q).rowspace()
    return sp.Matrix.vstack(*rows) if rows else sp.zeros(0, Q.shape[0])


def _exact_property(name: str, A: sp.MatrixBase, B: sp.MatrixBase, Q: sp.MatrixBase) -> bool | None:
    if name == "controllability":
        return exact_controllable(A, B)
    if name == "stabilizability":
        return exact_stabilizable(A, B)
    C = _output_rows(Q)
    if C.shape[0] == 0:  # nothing observed: detectable iff A is Hurwitz
        a = _rational(A)
        if a is None:
            return None
        return _hurwitz(sp.Matrix(A).charpoly().all_coeffs())
    return exact_stabilizable(sp.Matrix(A).T, C.T)


# -- the cross-check -------------------------------------------------------------------------


def _short_rational(value: float, lo: sp.Expr, hi: sp.Expr) -> sp.Rational | None:
    try:
        r = sp.nsimplify(value, tolerance=1e-9, rational=True)
    except (ValueError, TypeError):
        return None
    return r if r.is_Rational and bool(lo <= r) and bool(r <= hi) else None


def _side_values(lo: sp.Expr, hi: sp.Expr) -> list[sp.Expr]:
    values = [lo, hi, (lo + hi) / 2, (3 * lo + hi) / 4, (lo + 3 * hi) / 4]
    flo, fhi = float(lo), float(hi)
    if fhi - flo <= 8:
        values += [sp.Integer(k) for k in range(int(sp.ceiling(lo)), int(sp.floor(hi)) + 1)]
    out: list[sp.Expr] = []
    for v in values:
        v = sp.nsimplify(v) if not v.is_Rational else v
        if v not in out:
            out.append(v)
    return out


def cross_check_states(model, hard: Sequence[dict[str, float]] = ()) -> list[tuple]:
    """The deterministic exact states of the cross-check (module docstring, item 3).

    The product of each side's corners, centre, quarter points and integers when it is
    small, else the corners (at most 64), the centre and the same grid along each axis
    through the centre; then 16 rational Sobol states and the ``hard`` states snapped
    to short rationals.  At most ``max(16, CROSS_CHECK_STATES // n)`` states in all.
    """
    n = model.n
    cap = max(16, CROSS_CHECK_STATES // max(1, n))
    sides = [_side_values(lo, hi) for lo, hi in model.domain]
    centre = tuple((lo + hi) / 2 for lo, hi in model.domain)
    states: list[tuple] = []

    def add(state):
        if state not in states and len(states) < cap:
            states.append(state)

    size = 1
    for s in sides:
        size *= len(s)
    if size <= cap:
        for state in itertools.product(*sides):
            add(tuple(state))
    else:
        for corner in itertools.islice(
            itertools.product(*[(lo, hi) for lo, hi in model.domain]), 64
        ):
            add(tuple(corner))
        add(centre)
        for k, side in enumerate(sides):
            for v in side:
                add(centre[:k] + (v,) + centre[k + 1 :])
    from scipy.stats import qmc

    unit = qmc.Sobol(d=n, scramble=False).random_base2(4)  # dyadic rationals, exact
    for u in unit:
        add(tuple(lo + (hi - lo) * sp.Rational(float(q)) for q, (lo, hi) in zip(u, model.domain)))
    for point in hard:
        snapped = []
        for name, (lo, hi) in zip(model.names, model.domain):
            r = _short_rational(float(point[name]), lo, hi)
            if r is None:
                break
            snapped.append(r)
        else:
            add(tuple(snapped))
    return states


def cross_check(model, name: str, hard: Sequence[dict[str, float]] = ()) -> dict[str, str] | None:
    """The first exact state of :func:`cross_check_states` where ``name`` fails, or None.

    Parameters
    ----------
    model : SDCModel
        The model.
    name : str
        ``"controllability"``, ``"stabilizability"`` or ``"detectability"``.
    hard : sequence of dict
        States the prover found hardest (floats by state name).

    Returns
    -------
    dict of str to str or None
        The state (exact, as sympy prints it: ``'-2'``, ``'1/2'``, ``'pi/2'``), or None
        when the property holds exactly at every state whose entries are rational.
    """
    for state in cross_check_states(model, hard):
        subs = dict(zip(model.states, state))
        A = sp.Matrix(
            model.A.shape[0],
            model.A.shape[1],
            lambda i, j, subs=subs: regularize(model.A[i, j]).subs(subs),
        )
        B = sp.Matrix(
            model.B.shape[0],
            model.B.shape[1],
            lambda i, j, subs=subs: regularize(model.B[i, j]).subs(subs),
        )
        if not all(v.is_Rational for v in (*A, *B)):
            continue
        holds = _exact_property(name, A, B, model.Q)
        if holds is False:
            return {k: str(v) for k, v in zip(model.names, state)}
    return None


# -- certificates ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Certificate:
    """What a proof used: its path, the theorem, and the data its recheck needs.

    Attributes
    ----------
    property : str
        The property proved.
    path : str
        ``identity``, ``structural``, ``block-forcing``, ``interval``, ``minors``,
        ``constant-pair``, ``slices``, ``implication``, ``positive-definite-Q``
        (``dual-`` before the pair's paths of detectability).
    theorem : str
        The theorem applied, in words.
    data : dict
        JSON-able data (minor columns and factors, slices, ...).
    rechecked : str
        How the recheck confirmed it (set by :meth:`recheck`).
    """

    property: str
    path: str
    theorem: str
    data: dict[str, Any] = field(default_factory=dict)
    rechecked: str = ""

    def to_json(self) -> dict[str, Any]:
        """The certificate as the JSON of a property (``certificate``)."""
        return {
            "path": self.path,
            "theorem": self.theorem,
            "data": {
                k: v for k, v in self.data.items() if not k.startswith("_") and k != "pattern"
            },
            "rechecked": self.rechecked,
        }

    def recheck(self, model, earlier: dict[str, Certificate]) -> Certificate:
        """Recheck the proof apart from the prover; raise :class:`RecheckFailed` if not.

        Parameters
        ----------
        model : SDCModel
            The model the proof is about.
        earlier : dict of str to Certificate
            Rechecked certificates of the properties before it (an implication reads
            its premise's).

        Returns
        -------
        Certificate
            This certificate with ``rechecked`` saying how.
        """
        how = _RECHECKS[self.path.removeprefix("dual-")](self, model, earlier)
        return Certificate(self.property, self.path, self.theorem, self.data, how)


_THEOREMS = {
    "identity": "A(x) x + b(x) - f(x) is the zero expression",
    "structural": "strong structural controllability of the zero pattern (colour change; "
    "Jarczyk-Svaricek-Alt 2011): every realisation is controllable",
    "minors": "rank K(x) = n where a maximal minor of K is nonzero; its factors are "
    "nonzero on (pieces covering) the box",
    "constant-pair": "PBH via the Kalman decomposition: stabilizable iff the "
    "uncontrollable part is Hurwitz",
    "slices": "controllable where det K != 0; the zero set of det K lies in slices "
    "x_j = r, on each of which the pair is constant and stabilizable",
    "implication": "controllable at every state implies stabilizable at every state",
    "interval": "rank K(x) = n where n Kalman columns form a regular interval matrix "
    "(every matrix in it nonsingular: Rump's criterion or interval Gaussian elimination) "
    "on each box of a cover",
    "block-forcing": "PBH: [A - lI, B] has full row rank for every l when colour change, "
    "each force by a nonzero entry or by a square block proved nonsingular on the box "
    "(the other white rows 0 in its columns), blackens every row at l = 0 and l != 0",
    "left-null": "where rank K(x) = r < n at every state (an r x r block M of r Kalman "
    "columns nonsingular on the box, N = [-K_r[J] M^-1 | I] with N K = 0 identically), the "
    "uncontrollable modes at x are the eigenvalues of (N A)[:, J]; stabilizable iff it is "
    "Hurwitz (Routh-Hurwitz determinants positive on the box)",
    "invariant-split": "PBH in the basis T = [V, W]: V (constant) contains B(x) and is "
    "invariant under A(x) at every state, so the pair is stabilizable iff the part A22(x) "
    "on the quotient is Hurwitz (Routh-Hurwitz determinants positive on the box) and the "
    "reduced pair (A11(x), B1(x)) is stabilizable; it is proved controllable",
    "positive-definite-Q": "Q positive definite: (A, Q^1/2) observable, hence detectable",
}


def _pair(model, dual: bool) -> tuple[sp.Matrix, sp.Matrix]:
    if not dual:
        return sp.Matrix(model.A), sp.Matrix(model.B)
    return sp.Matrix(model.A).T, _output_rows(model.Q).T


def certificate_of(result, model) -> Certificate:
    """The certificate of a ``proved`` result, from what its prover recorded.

    Raises
    ------
    RecheckFailed
        When the result does not say how it was proved (no path is known for it).
    """
    name, extra = result.name, result.extra
    if name == "identity":
        return Certificate(name, "identity", _THEOREMS["identity"], {"rows": model.n})
    dual = name == "detectability"
    path = extra.get("path")
    if path is None and name == "controllability":
        path = "minors"
    if path is None and "implies it" in result.detail:
        path = "implication"
    if path is None:
        raise RecheckFailed(f"{name} reads proved without a certificate path")
    data: dict[str, Any] = {}
    core = path.removeprefix("dual-")
    if core == "minors":
        cert = extra.get("certificate")
        if cert is None:
            raise RecheckFailed(f"{name}: proved by minors without a rank certificate")
        if not cert.minors:  # a constant pair, decided at once
            return Certificate(
                name,
                ("dual-" if dual else "") + "constant-rank",
                "a constant pair: rank K = n, exactly",
                {},
            )
        data["minors"] = [
            {"columns": list(m.columns), "factors": [str(f) for f in m.factors]}
            for m in cert.minors
        ]
        data["_minors"] = cert.minors
    if core == "structural":
        data["pattern"] = extra.get("structural")
    if core == "interval":
        regularity = extra.get("regularity")
        if regularity is None or regularity.status != "proved":
            raise RecheckFailed(f"{name}: proved by intervals without a regularity certificate")
        data["columns"] = [
            [
                _kalman_label(c, model.B.shape[1] if not dual else _output_rows(model.Q).shape[0])
                for c in cols
            ]
            for cols in regularity.columns_used()
        ]
        data["leaves"] = regularity.leaves
        data["_tree"] = regularity.tree
    if core == "slices":
        m = model.B.shape[1] if not dual else _output_rows(model.Q).shape[0]
        data["slice_splits"] = {
            f"{x} = {r}": {
                "columns": [_kalman_label(c, m) for c in split.columns],
                "rows": list(split.rows),
            }
            for (x, r), split in extra.get("slice_splits", {}).items()
        }
    if core == "left-null":
        split = extra.get("left_null")
        if split is None:
            raise RecheckFailed(f"{name}: proved by a left null basis without it")
        m = model.B.shape[1] if not dual else _output_rows(model.Q).shape[0]
        data["columns"] = [_kalman_label(c, m) for c in split.columns]
        data["rows"] = list(split.rows)
    if core == "invariant-split":
        split, reduced = extra.get("split"), extra.get("reduced_rank")
        if split is None or reduced is None or reduced.status != "proved":
            raise RecheckFailed(f"{name}: proved by a split without its reduced pair's proof")
        data["T"] = [[str(v) for v in split.T.row(i)] for i in range(split.T.rows)]
        data["rank"] = split.rank
        data["reduced_path"] = reduced.extra.get("path", "minors")
        data["_reduced"] = reduced
    if core == "block-forcing":
        blocks = extra.get("blocks")
        if blocks is None or blocks.status != "controllable":
            raise RecheckFailed(f"{name}: proved by block forcing without its runs")
        runs = (blocks.at_zero, blocks.at_nonzero)
        data["runs"] = [
            {"matrix": r.name, "steps": [[list(s.rows), list(s.cols)] for s in r.steps]}
            for r in runs
        ]
        data["_runs"] = [
            (
                r.name,
                [
                    (s.rows, s.cols, None if s.regularity is None else s.regularity.tree)
                    for s in r.steps
                ],
            )
            for r in runs
        ]
    if dual and core not in ("positive-definite-Q",):
        path = "dual-" + core if not path.startswith("dual-") else path
    return Certificate(name, path, _THEOREMS[core], data)


# -- the rechecks ----------------------------------------------------------------------------


def _rewrite_zero(expr: sp.Expr) -> bool:
    expr = expr.xreplace({s: sp.sin(s.args[0]) / s.args[0] for s in expr.atoms(sp.sinc)})
    if sp.count_ops(expr) > REWRITE_OPS:
        return False
    for form in (expr, expr.rewrite(sp.exp)):
        try:
            if sp.simplify(form) == 0:
                return True
        except (TypeError, ValueError, NotImplementedError, RecursionError):
            continue
    return False


def _evaluation_states(model) -> list[list]:
    corners = list(itertools.islice(itertools.product(*model.domain), 32))
    centre = [tuple((lo + hi) / 2 for lo, hi in model.domain)]
    from scipy.stats import qmc

    unit = qmc.Sobol(d=model.n, scramble=False).random_base2(4)
    sobol = [
        tuple(lo + (hi - lo) * sp.Rational(float(q)) for q, (lo, hi) in zip(u, model.domain))
        for u in unit
    ]
    return [list(s) for s in corners + centre + sobol]


def _recheck_identity(cert, model, earlier) -> str:
    residual = (
        sp.Matrix(model.A) * sp.Matrix(model.states) + sp.Matrix(model.b) - sp.Matrix(model.f)
    )
    rewritten, evaluated = 0, 0
    for i in range(model.n):
        row = residual[i]
        if row == 0 or _rewrite_zero(row):
            rewritten += 1
            continue
        fn = ArbFunction(regularize(row), tuple(model.states))
        import flint

        old = flint.ctx.prec
        flint.ctx.prec = 170
        try:
            for state in _evaluation_states(model):
                balls = [flint.arb(sp.N(v, 60).__str__()) for v in state]
                ball = fn(balls)
                if ball.is_finite() and not ball.contains(0):
                    raise RecheckFailed(f"identity: row {i} is {ball.str(5)} at {state}, not 0")
        finally:
            flint.ctx.prec = old
        evaluated += 1
    if evaluated:
        return (
            f"{rewritten} rows simplify to 0 again; {evaluated} rows too large to "
            "rewrite are 0 within 50-digit arb at the corners, centre and 16 Sobol "
            "states (a necessary condition)"
        )
    return (
        f"all {rewritten} rows simplify to 0 again (sympy simplify; trigonometric "
        "functions as exponentials)"
    )


class _RecheckTimeout(WorkbenchError):
    """The recheck ran out of its time (the property is then not reported proved)."""


#: The deadline (``time.monotonic()``) of the recheck running now, or None.
_DEADLINE: list[float | None] = [None]


def _left() -> float | None:
    import time

    if _DEADLINE[0] is None:
        return None
    left = _DEADLINE[0] - time.monotonic()
    if left <= 0:
        raise _RecheckTimeout
    return left


def _proved_nonzero(expr: sp.Expr, model, box=None) -> bool:
    expr = regularize(sp.sympify(expr))
    if expr.is_number:
        return constant_sign(expr) in (1, -1)
    own = [s for s in model.states if s in expr.free_symbols]
    domain = box if box is not None else model.float_domain()
    sub = [domain[list(model.states).index(s)] for s in own]
    cert = certify_sign(expr, own, sub, max_boxes=RECHECK_BOXES, min_width=1e-9, time_limit=_left())
    if cert.sign not in (1, -1):
        _left()  # a sign proof stopped by the deadline is no disproof
    return cert.sign in (1, -1)


def _colour_change(P: list[list[str]]) -> bool:
    """Whether zero forcing blackens every row of the pattern ``P`` (rows x columns)."""
    rows = len(P)
    white = set(range(rows))
    changed = True
    while changed and white:
        changed = False
        for j in range(len(P[0]) if P else 0):
            hits = [i for i in white if P[i][j] != "0"]
            if len(hits) == 1 and P[hits[0]][j] == "*":
                white.discard(hits[0])
                changed = True
    return not white


def _recheck_structural(cert, model, earlier) -> str:
    dual = cert.path.startswith("dual-")
    A, B = _pair(model, dual)
    n = A.shape[0]
    PA, PB, PAx = _read_pattern(A, B, model)
    if not (
        _colour_change([PA[i] + PB[i] for i in range(n)])
        and _colour_change([PAx[i] + PB[i] for i in range(n)])
    ):
        raise RecheckFailed(
            f"{cert.property}: the zero pattern read again is not strongly "
            "structurally controllable"
        )
    stars = sum(v == "*" for row in PA + PB for v in row)
    return (
        f"pattern read again ({stars} entries proved nonzero by arb, zeros by "
        "simplify); colour change blackens every row of [A B] and [A^x B]"
    )


_LABEL = re.compile(r"^(?:A(?:\^(\d+))? )?B\[:,(\d+)\]$")


def _column(A: sp.Matrix, B: sp.Matrix, label: str) -> sp.Matrix:
    m = _LABEL.match(label)
    if m is None:
        raise RecheckFailed(f"unknown Kalman column {label!r}")
    level = 0 if m.group(0).startswith("B") else int(m.group(1) or 1)
    col = B[:, int(m.group(2))]
    for _ in range(level):
        col = A * col
    return col


def _multiplicity_quotient(num: sp.Expr, factors: Sequence[sp.Expr]) -> sp.Expr:
    rest = num
    for f in factors:
        for _ in range(64):
            q = sp.cancel(rest / f)
            if sp.fraction(q)[1].free_symbols & f.free_symbols and sp.fraction(q)[1] != 1:
                break
            if sp.fraction(sp.cancel(rest / f))[1] != 1:
                break
            rest = q
    return rest


def _recheck_minors(cert, model, earlier) -> str:
    dual = cert.path.startswith("dual-")
    A, B = _pair(model, dual)
    minors = cert.data["_minors"]
    checked, symbolic = [], 0
    for minor in minors:
        M = sp.Matrix.hstack(*[_column(A, B, c) for c in minor.columns])
        if sum(sp.count_ops(v) for v in M) <= REWRITE_OPS:
            det = M.det(method="berkowitz")
            num, den = sp.fraction(sp.cancel(sp.together(det)))
            factors = [sp.fraction(sp.together(f))[0] for f in minor.numerator_factors]
            rest = _multiplicity_quotient(sp.expand(num), factors)
            if rest.free_symbols & set(model.states) or constant_sign(rest) not in (1, -1):
                # not shown by division (e.g. an identity modulo sin^2 + cos^2 = 1): the
                # determinant must then equal the prover's expression at the evaluation
                # states, as for a minor too large to expand
                _same_value(M, minor.expression, model, cert.property)
            else:
                symbolic += 1
        else:
            _same_value(M, minor.expression, model, cert.property)
        checked.append((minor, None))
    # cover the box by pieces on which every factor of one minor is proved nonzero
    box = [tuple(iv) for iv in model.float_domain()]
    queue, pieces = [box], 0
    while queue:
        _left()
        piece = queue.pop()
        pieces += 1
        if pieces > RECHECK_PIECES:
            raise RecheckFailed(
                f"{cert.property}: the recheck's cover by the prover's "
                f"minors did not close in {RECHECK_PIECES} pieces"
            )
        if any(
            all(_proved_nonzero(f, model, piece) for f in minor.factors) for minor, _ in checked
        ):
            continue
        k = max(range(len(piece)), key=lambda i: piece[i][1] - piece[i][0])
        lo, hi = piece[k]
        if hi - lo < 1e-6:
            raise RecheckFailed(
                f"{cert.property}: no minor is proved nonzero near "
                f"{[(a + b) / 2 for a, b in piece]}"
            )
        mid = 0.5 * (lo + hi)
        queue += [
            piece[:k] + [(lo, mid)] + piece[k + 1 :],
            piece[:k] + [(mid, hi)] + piece[k + 1 :],
        ]
    large = len(checked) - symbolic
    return (
        f"{symbolic} minor(s) recomputed as plain determinants, equal to a nonzero "
        "constant times their factors"
        + (
            f"; {large} too large to expand, their determinants equal to the prover's "
            "expression within 50-digit arb at the corners, centre and 16 Sobol states "
            "(a necessary condition)"
            if large
            else ""
        )
        + f"; the box covered by {pieces} piece(s) on which one minor's factors are "
        "proved nonzero by arb"
    )


def _same_value(M: sp.Matrix, expression: sp.Expr, model, name: str) -> None:
    """The determinant of ``M`` (by arb, unexpanded) and ``expression`` agree at the
    evaluation states wherever both are finite: a necessary condition."""
    import flint

    symbols = tuple(model.states)
    entries = [
        [ArbFunction(regularize(M[i, j]), symbols) for j in range(M.shape[1])]
        for i in range(M.shape[0])
    ]
    value = ArbFunction(regularize(expression), symbols)
    old = flint.ctx.prec
    flint.ctx.prec = 170
    try:
        for state in _evaluation_states(model):
            balls = [flint.arb(str(sp.N(v, 60))) for v in state]
            det = flint.arb_mat([[e(balls) for e in row] for row in entries]).det()
            ref = value(balls)
            if det.is_finite() and ref.is_finite() and not (det - ref).contains(0):
                raise RecheckFailed(
                    f"{name}: the prover's minor {expression} is not the "
                    f"determinant of its columns at {state}"
                )
    finally:
        flint.ctx.prec = old


def _recheck_constant_rank(cert, model, earlier) -> str:
    A, B = _pair(model, cert.path.startswith("dual-"))
    if A.free_symbols or B.free_symbols:
        raise RecheckFailed(f"{cert.property}: the pair is not constant")
    ok = exact_controllable(A, B)
    if ok is None:  # irrational constants: det K K^T, a constant, decided by arb
        K = sp.Matrix.hstack(*[A**k * B for k in range(A.shape[0])])
        ok = constant_sign((K * K.T).det(method="berkowitz")) in (1, -1)
    if not ok:
        raise RecheckFailed(f"{cert.property}: the constant pair is not controllable")
    return "a constant pair: the Kalman rank recomputed (exact, or det KKᵀ by arb)"


def _recheck_constant(cert, model, earlier) -> str:
    A, B = _pair(model, cert.path.startswith("dual-"))
    if A.free_symbols or B.free_symbols:
        raise RecheckFailed(f"{cert.property}: the pair is not constant")
    ok = exact_stabilizable(A, B)
    if ok is None:  # exact constants (pi, e, surds), not rationals
        ok = _constant_stabilizable(A, B)
    if ok is not True:
        raise RecheckFailed(
            f"{cert.property}: the constant pair is not exactly "
            "stabilizable (left null space, Hurwitz determinants)"
        )
    return "exact: uncontrollable part from the left null space of K, Hurwitz determinants"


def _constant_stabilizable(A: sp.Matrix, B: sp.Matrix) -> bool | None:
    """:func:`_stabilizable_constants`, None where sympy cannot take a step."""
    try:
        return _stabilizable_constants(A, B)
    except (NotImplementedError, ValueError, TypeError, ZeroDivisionError):
        return None


def _stabilizable_constants(A: sp.Matrix, B: sp.Matrix) -> bool | None:
    """Stabilizability of a constant pair of exact constants, proved: the left null
    space L of K (w K = 0 shown), complete (a minor of K of size n - dim L proved
    nonzero by arb), L A = Abar L shown, and every Hurwitz determinant of Abar's
    characteristic polynomial proved > 0.  None when a step is not shown."""
    A, B = sp.Matrix(A), sp.Matrix(B)
    n = A.shape[0]
    if _symbolic_size(A, B) > CONSTANT_OPS:
        return None
    K = sp.Matrix.hstack(*[A**k * B for k in range(n)]) if B.shape[1] else sp.zeros(n, 0)
    left = K.T.nullspace(simplify=True)
    r = n - len(left)
    if r and not any(
        constant_sign(sp.simplify(K.extract(list(rows), list(cols)).det())) in (1, -1)
        for rows in itertools.combinations(range(n), r)
        for cols in itertools.combinations(range(K.shape[1]), r)
    ):
        return None  # the rank is not shown to be n - dim L
    if not left:
        return True
    L = sp.Matrix.hstack(*left).T
    if not all(_is_zero(v) for v in L * K):
        return None
    Abar = sp.simplify(L * A * L.T * (L * L.T).inv())
    if not all(_is_zero(v) for v in L * A - Abar * L):
        return None
    coeffs = [sp.simplify(c) for c in Abar.charpoly().all_coeffs()]
    if _not_hurwitz(coeffs) is not None:
        return False
    lead = constant_sign(coeffs[0])
    c = [lead * v for v in coeffs]
    d = len(c) - 1
    H = sp.Matrix(d, d, lambda i, j: c[2 * j - i + 1] if 0 <= 2 * j - i + 1 <= d else 0)
    return all(constant_sign(sp.simplify(H[:k, :k].det())) == 1 for k in range(1, d + 1))


def _recheck_slices(cert, model, earlier) -> str:
    A, B = _pair(model, cert.path.startswith("dual-"))
    n, m = B.shape
    if _symbolic_size(A, B) > 20 * CANONICAL_OPS:
        raise RecheckFailed(f"{cert.property}: the pair is too large for the slices recheck")
    K = sp.Matrix.hstack(*[A**k * B for k in range(n)])
    g = (K if m == 1 else K * K.T).det(method="berkowitz")
    num, den = sp.fraction(sp.cancel(sp.together(g)))
    if den.free_symbols & set(model.states):
        raise RecheckFailed(f"{cert.property}: det K has a state-dependent denominator")
    centre = {s: (lo + hi) / 2 for s, (lo, hi) in zip(model.states, model.domain)}
    probe = [centre] + [dict(zip(model.states, st)) for st in cross_check_states(model)[:8]]
    if all(constant_sign(num.subs(p)) in (0, None) for p in probe):
        raise RecheckFailed(
            f"{cert.property}: det K vanishes at every probe state: no "
            "proof that it is not identically 0"
        )
    content, factors = sp.factor_list(sp.expand(num))
    slices = []
    for f, _ in factors:
        free = f.free_symbols & set(model.states)
        if not free:
            if constant_sign(f) not in (1, -1):
                raise RecheckFailed(f"{cert.property}: a constant factor is not nonzero")
            continue
        if len(free) == 1 and f.is_polynomial(*free):
            (x,) = free
            lo, hi = model.domain[list(model.states).index(x)]
            poly = sp.Poly(f, x)
            roots = [r for r in poly.real_roots() if bool(lo <= r) and bool(r <= hi)]
            if poly.count_roots(lo, hi) != len(set(roots)) or not all(r.is_Rational for r in roots):
                raise RecheckFailed(f"{cert.property}: a factor's roots are not rational")
            slices += [(x, r) for r in set(roots)]
            continue
        if not _proved_nonzero(f, model):
            raise RecheckFailed(f"{cert.property}: factor {f} not proved of one sign")
    split_slices = cert.data.get("slice_splits", {})
    for x, r in slices:
        A_r, B_r = A.subs(x, r), B.subs(x, r)
        key = f"{x} = {r}"
        if (A_r.free_symbols | B_r.free_symbols) and key in split_slices:
            # the prover's left null columns and rows for this slice, checked again on the
            # slice (the box with x = r) by the left-null recheck
            floats = [
                (float(r), float(r)) if s == x else iv
                for s, iv in zip(model.states, model.float_domain())
            ]
            on_slice = _OwnPair(A_r, B_r, model, floats)
            part = Certificate(cert.property, "left-null", "", split_slices[key])
            _recheck_left_null(part, on_slice, earlier)
            continue
        ok = exact_stabilizable(A_r, B_r)
        if ok is not True:
            raise RecheckFailed(
                f"{cert.property}: the slice {x} = {r} is not constant and exactly stabilizable"
            )
    return (
        f"det K recomputed, not identically 0, zero only on {len(slices)} slice(s), "
        "each constant and exactly stabilizable (left null space, Hurwitz determinants)"
        + (
            f", {len(split_slices)} of them by their left null basis checked again"
            if split_slices
            else ""
        )
    )


def _recheck_implication(cert, model, earlier) -> str:
    premise = "controllability" if cert.property == "stabilizability" else "observability"
    if premise == "observability":
        raise RecheckFailed("detectability by implication needs the observability certificate")
    if premise not in earlier:
        raise RecheckFailed(f"{cert.property}: implied by {premise}, which was not proved")
    return f"implied by controllability, whose certificate rechecked: {earlier[premise].rechecked}"


def _recheck_q(cert, model, earlier) -> str:
    Q = sp.Matrix(model.Q)
    if Q != Q.T or not all(Q[:k, :k].det() > 0 for k in range(1, Q.shape[0] + 1)):
        raise RecheckFailed("detectability: Q is not positive definite (Sylvester)")
    return "Q positive definite by Sylvester's criterion (exact leading principal minors)"


def _interval_entries(M: sp.Matrix, model) -> list[list]:
    """The entries of ``M`` as arb extensions (exact balls for constants), each brought
    to one cancelled fraction when small (fewer repeated occurrences of a variable)."""
    out = []
    for i in range(M.rows):
        row = []
        for j in range(M.cols):
            e = written = sp.sympify(M[i, j])
            if e.free_symbols and sp.count_ops(e) <= 4 * REWRITE_OPS:
                try:
                    e = sp.cancel(sp.together(e))
                except (sp.PolynomialError, NotImplementedError, TypeError, ValueError):
                    pass
            e = regularize(e)
            entry: Any
            if e.free_symbols:
                # the cancelled fraction, and the entry as written (a square kept whole
                # encloses tighter than its expansion): their intersection
                entry = _Centred(e, tuple(model.states), regularize(written))
            elif e == 0:
                entry = flint.arb(0)
            else:  # a nonzero constant: its 50-digit ball
                entry = ArbFunction(e, tuple(model.states))
            row.append(entry)
        out.append(row)
    return out


#: Functions through which the recheck's mean-value form is taken (analytic wherever
#: the entry is defined; ``Abs``, ``sign``, ``Piecewise`` are not differentiable there).
_SMOOTH = (sp.sin, sp.cos, sp.exp, sp.sinc, sp.tanh, sp.atan, sp.log)


class _Centred:
    r"""An entry's enclosure on a box: the natural interval extension, intersected with
    the mean-value form :math:`f(c) + \sum_k \partial_k f(X)\,(X_k - c_k)` where ``f``
    is smooth (built here, apart from the prover's centred forms)."""

    def __init__(self, e: sp.Expr, states: tuple, other: sp.Expr | None = None):
        self.natural = ArbFunction(e, states)
        self.other = ArbFunction(other, states) if other is not None and other != e else None
        self.slopes: list[tuple[int, ArbFunction]] = []
        smooth = all(
            isinstance(f, (*_SMOOTH, RemovableQuotient)) for f in e.atoms(sp.Function)
        ) and all(p.exp.is_Integer for p in e.atoms(sp.Pow))
        if smooth:
            try:
                self.slopes = [
                    (k, ArbFunction(regularize(sp.diff(e, s)), states))
                    for k, s in enumerate(states)
                    if s in e.free_symbols
                ]
            except (TypeError, ValueError, NotImplementedError):
                self.slopes = []

    def __call__(self, balls):
        value = self.natural(balls)
        if self.other is not None:
            alt = self.other(balls)
            if alt.is_finite():
                value = alt if not value.is_finite() else value.intersection(alt)
        if not self.slopes:
            return value
        centre = [flint.arb(b.mid()) for b in balls]
        form = self.natural(centre)
        for k, slope in self.slopes:
            form += slope(balls) * (balls[k] - centre[k])
        if not form.is_finite():
            return value
        return form if not value.is_finite() else value.intersection(form)


def _interval_kalman(A, B, labels: Sequence[str], balls) -> list[list]:
    """The named Kalman columns over the box, by the recheck's own interval products."""

    def value(e):
        return e(balls) if isinstance(e, (ArbFunction, _Centred)) else e

    a = [[value(e) for e in row] for row in A]
    b = [[value(e) for e in row] for row in B]
    n = len(a)
    columns = []
    for label in labels:
        found = _LABEL.match(label)
        if found is None:
            raise RecheckFailed(f"controllability: unknown Kalman column {label!r}")
        power, j = int(found.group(1) or (1 if label.startswith("A ") else 0)), int(found.group(2))
        v = [b[i][j] for i in range(n)]
        for _ in range(power):
            v = [sum((a[i][k] * v[k] for k in range(n)), flint.arb(0)) for i in range(n)]
        columns.append(v)
    return columns


def _regular_by_pivots(columns: list[list], pivots) -> bool:
    """Interval elimination in the prover's pivot order: every pivot excludes 0."""
    n = len(columns)
    M = [[columns[j][i] for j in range(n)] for i in range(n)]
    if sorted(p for p, _ in pivots) != list(range(n)) or sorted(q for _, q in pivots) != list(
        range(n)
    ):
        return False
    left = set(range(n))
    for p, q in pivots:
        pivot = M[p][q]
        if not pivot.is_finite() or pivot.contains(0):
            return False
        left.discard(p)
        for i in left:
            if M[i][q] == 0:
                continue
            factor = M[i][q] / pivot
            M[i] = [M[i][j] - factor * M[p][j] for j in range(n)]
    return True


def _regular_by_inverse(columns: list[list]) -> bool:
    r""":math:`\|I - C\mathbf S\|_\infty < 1` with :math:`C` the exact rational inverse
    of the midpoint matrix (fmpq), the products in arb."""
    n = len(columns)
    S = [[columns[j][i] for j in range(n)] for i in range(n)]
    if not all(e.is_finite() for row in S for e in row):
        return False
    try:
        C = flint.fmpq_mat(
            [[flint.fmpq(*float(e.mid()).as_integer_ratio()) for e in row] for row in S]
        ).inv()
    except ZeroDivisionError:
        return False
    for i in range(n):
        total = flint.arb(0)
        for j in range(n):
            entry = sum((flint.arb(C[i, k]) * S[k][j] for k in range(n)), flint.arb(0))
            total += abs((1 if i == j else 0) - entry)
        if not total < 1:
            return False
    return True


def _replay_tree(prop: str, a, b, m: int, tree, depends, domain) -> tuple[int, int]:
    """Replay a regularity tree from ``domain``: on each leaf the named Kalman columns of
    the interval pair ``(a, b)``, enclosed again here and split further where needed, are
    shown regular; returns (leaves, pieces)."""
    widths = [hi - lo for lo, hi in domain]
    pieces = leaves = 0
    stack = [(tree, list(domain))]
    while stack:
        _left()
        node, box = stack.pop()
        if node[0] == "split":
            _, k, mid, lower, upper = node
            lo, hi = box[k]
            if not lo < mid < hi:
                raise RecheckFailed(f"{prop}: a split at {mid} outside {box[k]}")
            stack += [
                (upper, box[:k] + [(mid, hi)] + box[k + 1 :]),
                (lower, box[:k] + [(lo, mid)] + box[k + 1 :]),
            ]
            continue
        if node[0] != "leaf":
            raise RecheckFailed(f"{prop}: the interval cover has an open piece")
        leaves += 1
        _, chosen, test, pivots = node
        labels = [_kalman_label(c, m) for c in chosen]
        queue = [box]
        while queue:  # the leaf, split further by the recheck where its enclosures are wider
            piece = queue.pop()
            pieces += 1
            if pieces > RECHECK_PIECES:
                raise RecheckFailed(
                    f"{prop}: the interval recheck did not close in {RECHECK_PIECES} pieces"
                )
            balls = [_ball(lo, hi) for lo, hi in piece]
            cols = _interval_kalman(a, b, labels, balls)
            if (test == "elimination" and _regular_by_pivots(cols, pivots)) or _regular_by_inverse(
                cols
            ):
                continue
            if not depends:
                raise RecheckFailed(f"{prop}: the constant columns {labels} are not regular")
            k = max(
                depends, key=lambda i: (piece[i][1] - piece[i][0]) / widths[i] if widths[i] else 0.0
            )
            lo, hi = piece[k]
            if hi - lo <= 1e-9 * max(widths[k], 1e-300):
                raise RecheckFailed(
                    f"{prop}: the Kalman columns {labels} are not "
                    f"shown regular near {[(x + y) / 2 for x, y in piece]}"
                )
            mid = (lo + hi) / 2
            queue += [
                piece[:k] + [(lo, mid)] + piece[k + 1 :],
                piece[:k] + [(mid, hi)] + piece[k + 1 :],
            ]
    return leaves, pieces


def _depends(model, entries) -> list[int]:
    """The indices of the states the entries depend on."""
    return sorted(
        {list(model.states).index(s) for e in entries for s in sp.sympify(e).free_symbols}
    )


def _recheck_interval(cert, model, earlier) -> str:
    dual = cert.path.startswith("dual-")
    A, B = _pair(model, dual)
    a, b = _interval_entries(A, model), _interval_entries(B, model)
    domain = [tuple(iv) for iv in model.float_domain()]
    leaves, pieces = _replay_tree(
        cert.property,
        a,
        b,
        B.shape[1],
        cert.data["_tree"],
        _depends(model, list(A) + list(B)),
        domain,
    )
    return (
        f"the prover's tree replayed from the domain ({leaves} leaves); on each, the "
        "named Kalman columns enclosed again by natural interval products and shown "
        f"regular by elimination in the prover's pivot order or by an exact rational "
        f"preconditioner ({pieces} pieces)"
    )


def _read_pattern(A: sp.Matrix, B: sp.Matrix, model) -> tuple[list, list, list]:
    """The zero pattern read again, of A, B and of A - lI (l != 0): ``0`` by expand or
    simplify, ``*`` by the recheck's own arb sign proof, ``?`` otherwise."""
    n = A.shape[0]

    def read(e):
        e = sp.sympify(e)
        if e == 0 or _expands_to_zero(e) or (sp.count_ops(e) <= 400 and sp.simplify(e) == 0):
            return "0"
        return "*" if _proved_nonzero(e, model) else "?"

    PA = [[read(A[i, j]) for j in range(n)] for i in range(n)]
    PB = [[read(B[i, j]) for j in range(B.shape[1])] for i in range(n)]
    flip = {"0": "*", "*": "?", "?": "?"}  # the diagonal of A - lI, l != 0
    PAx = [[flip[PA[i][j]] if i == j else PA[i][j] for j in range(n)] for i in range(n)]
    return PA, PB, PAx


class _OwnPair:
    """A pair on the model's states and box, built by the recheck (the reduced pair of a
    split): what the rechecks of the pair's paths read."""

    def __init__(self, A: sp.Matrix, B: sp.Matrix, model, floats=None):
        self.A, self.B = A, B
        self.states = tuple(model.states)
        self.names = tuple(str(s) for s in self.states)
        self._floats = [tuple(iv) for iv in (floats or model.float_domain())]
        self.domain = tuple((sp.Rational(lo), sp.Rational(hi)) for lo, hi in self._floats)
        self.n = A.shape[0]

    def float_domain(self) -> list[tuple[float, float]]:
        return list(self._floats)


#: Operation count up to which an entry is expanded to test it for 0.
EXPAND_OPS = 20_000


def _expands_to_zero(e: sp.Expr) -> bool:
    """Whether ``e`` expands (or cancels over one denominator) to 0: a polynomial
    identity written out, ``(a + b)^6 - <its expansion>``."""
    if sp.count_ops(e) > EXPAND_OPS:
        return False
    try:
        return sp.expand(e) == 0 or sp.cancel(sp.together(e)) == 0
    except (sp.PolynomialError, TypeError, ValueError, RecursionError):
        return False


def _zero_function(e: sp.Expr) -> bool:
    e = sp.sympify(e)
    if e == 0:
        return True
    if sp.count_ops(e) > 4 * REWRITE_OPS:
        return False
    return sp.expand(e) == 0 or _rewrite_zero(e)


def _own_hurwitz_determinants(M: sp.Matrix) -> list[sp.Expr]:
    """Hurwitz determinants of det(sI - M), written here again (Hurwitz matrix
    H[i, j] = a[2 j - i + 1], 0-based, a[0] = 1)."""
    s = sp.Dummy("s")
    k = M.rows
    p = sp.Poly(sp.expand((s * sp.eye(k) - M).det(method="berkowitz")), s)
    a = p.all_coeffs()
    H = sp.Matrix(k, k, lambda i, j: a[2 * j - i + 1] if 0 <= 2 * j - i + 1 <= k else 0)
    return [H[:d, :d].det(method="berkowitz") for d in range(1, k + 1)]


def _positive_on_box(e: sp.Expr, model) -> bool:
    """Positive at every state: nonzero on the (connected) box by the recheck's own arb
    proof and positive at its centre (at 30 digits, a ball excluding 0)."""
    e = regularize(sp.sympify(e))
    if e.is_number:
        return constant_sign(e) == 1
    if not _proved_nonzero(e, model):
        return False
    centre = {
        s: sp.Rational((lo + hi) / 2) for s, (lo, hi) in zip(model.states, model.float_domain())
    }
    value = sp.N(e.xreplace(centre), 30)
    return bool(value.is_real and value > 0)


def _recheck_split(cert, model, earlier) -> str:
    dual = cert.path.startswith("dual-")
    A, B = _pair(model, dual)
    T = sp.Matrix([[sp.Rational(v) for v in row] for row in cert.data["T"]])
    n, r = A.shape[0], int(cert.data["rank"])
    if T.shape != (n, n) or T.det() == 0 or not 0 <= r < n:
        raise RecheckFailed(f"{cert.property}: the split's basis T is not an invertible n x n")
    Ti = T.inv()
    At, Bt = Ti * A * T, Ti * B
    for e in list(At[r:, :r]) + list(Bt[r:, :]):
        if not _zero_function(e):
            raise RecheckFailed(
                f"{cert.property}: T^-1 A T or T^-1 B is not block triangular ({e} is not 0)"
            )
    deltas = _own_hurwitz_determinants(At[r:, r:])
    for k, delta in enumerate(deltas, start=1):
        if not _positive_on_box(delta, model):
            raise RecheckFailed(
                f"{cert.property}: the Hurwitz determinant {k} of A22 is not shown positive"
            )
    reduced = _OwnPair(At[:r, :r], Bt[:r, :], model)
    sub = certificate_of(cert.data["_reduced"], reduced).recheck(reduced, {})
    return (
        f"T^-1 A T and T^-1 B block triangular (zeros by expand/simplify); {len(deltas)} "
        "Hurwitz determinant(s) of A22 positive on the box (own arb proof); the reduced "
        f"pair's {sub.path} proof rechecked on the recheck's own (A11, B1): {sub.rechecked}"
    )


def _recheck_left_null(cert, model, earlier) -> str:
    dual = cert.path.startswith("dual-")
    A, B = _pair(model, dual)
    n, m = A.shape[0], B.shape[1]
    rows = [int(i) for i in cert.data["rows"]]
    Kr = sp.Matrix.hstack(*(_column(A, B, label) for label in cert.data["columns"]))
    r = Kr.shape[1]
    if sorted(set(rows)) != sorted(rows) or len(rows) != r or not 0 < r < n:
        raise RecheckFailed(f"{cert.property}: the left null block is not r x r with r < n")
    M = Kr.extract(rows, list(range(r)))
    det = sp.cancel(M.det(method="berkowitz"))
    if not _proved_nonzero(det, model):
        raise RecheckFailed(f"{cert.property}: det M = {det} is not shown nonzero on the box")
    J = [i for i in range(n) if i not in rows]
    X = -Kr.extract(J, list(range(r))) * M.inv(method="ADJ")
    N = sp.zeros(len(J), n)
    for a, i in enumerate(rows):
        N[:, i] = X[:, a]
    for b, j in enumerate(J):
        N[b, j] = 1
    K = sp.Matrix.hstack(*(_column(A, B, _kalman_label(c, m)) for c in range(n * m)))
    for e in N * K:
        if not _zero_function(sp.cancel(sp.together(e))):
            raise RecheckFailed(f"{cert.property}: a row of N does not annihilate K ({e})")
    lost = (N * A).extract(list(range(len(J))), J).applyfunc(lambda e: sp.cancel(sp.together(e)))
    deltas = _own_hurwitz_determinants(lost)
    for k, delta in enumerate(deltas, start=1):
        if not _positive_on_box(sp.cancel(sp.together(delta)), model):
            raise RecheckFailed(
                f"{cert.property}: the Hurwitz determinant {k} of the lost part is not shown "
                "positive"
            )
    return (
        f"K_r from the named columns, det M nonzero on the box (own arb proof), N K = 0 "
        f"(cancel/simplify), {len(deltas)} Hurwitz determinant(s) of (N A)[:, J] positive"
    )


def _recheck_blocks(cert, model, earlier) -> str:
    r"""Replay both block-forcing runs on the pattern read again: each step's rows white,
    the other white rows 0 in its columns, a single force on a ``*`` entry, a block
    without a diagonal entry of A in the run at :math:`\lambda \ne 0`, proved regular
    by the recheck's own interval enclosures; every row black at the end."""
    dual = cert.path.startswith("dual-")
    A, B = _pair(model, dual)
    n = A.shape[0]
    PA, PB, PAx = _read_pattern(A, B, model)
    M = A.row_join(B)
    domain = [tuple(iv) for iv in model.float_domain()]
    blocks = pieces = 0
    for run, P in zip(
        cert.data["_runs"], ([PA[i] + PB[i] for i in range(n)], [PAx[i] + PB[i] for i in range(n)])
    ):
        name, steps = run
        lam_free = name == "[A B]"
        white = set(range(n))
        for rows, cols, tree in steps:
            if len(rows) != len(cols) or not set(rows) <= white:
                raise RecheckFailed(f"{cert.property}: a step of {name} forces a black row")
            for i in white - set(rows):
                for j in cols:
                    if P[i][j] != "0":
                        raise RecheckFailed(
                            f"{cert.property}: in {name}, white row {i} is not 0 in column {j}"
                        )
            if len(rows) == 1 and tree is None:
                if P[rows[0]][cols[0]] != "*":
                    raise RecheckFailed(
                        f"{cert.property}: in {name}, entry ({rows[0]}, {cols[0]}) is not "
                        "proved nonzero again"
                    )
            else:
                if not lam_free and any(j < n and j in rows for j in cols):
                    raise RecheckFailed(
                        f"{cert.property}: a block of {name} holds a diagonal entry of A"
                    )
                block = sp.Matrix([[M[i, j] for j in cols] for i in rows])
                k = len(rows)
                zero = [[flint.arb(0)] * k for _ in range(k)]
                _, got = _replay_tree(
                    cert.property,
                    zero,
                    _interval_entries(block, model),
                    k,
                    tree,
                    _depends(model, list(block)),
                    domain,
                )
                pieces += got
                blocks += 1
            white -= set(rows)
        if white:
            raise RecheckFailed(f"{cert.property}: block forcing on {name} leaves rows white")
    return (
        f"pattern read again; both runs replayed step by step, {blocks} block(s) shown "
        f"regular on the domain by the recheck's own interval enclosures ({pieces} pieces)"
    )


def _kalman_label(index: int, m: int) -> str:
    # the certificate's column names, written here again: the recheck shares sympy and
    # arb with the provers and nothing else (it parses the names back with _LABEL)
    power, j = divmod(index, m)
    return ("" if power == 0 else "A " if power == 1 else f"A^{power} ") + f"B[:,{j}]"


def _ball(lo: float, hi: float):
    """The arb ball of the closed interval [lo, hi] (floats taken exactly)."""
    mid = flint.arb(lo) / 2 + flint.arb(hi) / 2
    return mid.union(flint.arb(lo)).union(flint.arb(hi))


_RECHECKS = {
    "identity": _recheck_identity,
    "interval": _recheck_interval,
    "structural": _recheck_structural,
    "block-forcing": _recheck_blocks,
    "invariant-split": _recheck_split,
    "left-null": _recheck_left_null,
    "constant-rank": _recheck_constant_rank,
    "minors": _recheck_minors,
    "constant-pair": _recheck_constant,
    "slices": _recheck_slices,
    "implication": _recheck_implication,
    "positive-definite-Q": _recheck_q,
}


def gate(
    result,
    model,
    earlier: dict[str, Certificate],
    seconds: float = 5.0,
    recheck_seconds: float | None = None,
):
    """The result as it may be reported: rechecked, cross-checked, with its certificate.

    A ``proved`` result gets its :class:`Certificate`, rechecked (a recheck that fails
    leaves the property ``unknown``, with ``extra["defect"]`` saying why); for
    controllability, stabilizability and detectability the exact cross-check then runs,
    and a contradicting state makes the result ``refuted`` there (``extra["defect"]``
    says so).  Other statuses pass unchanged.

    Parameters
    ----------
    result : PropertyResult
        The property as its prover finished it.
    model : SDCModel
        The model.
    earlier : dict of str to Certificate
        The rechecked certificates so far; a new one is added.
    seconds : float
        Time for moving a refutation to an exact state (:func:`canonical_refutation`).
    recheck_seconds : float or None
        Time for the recheck (None: no limit); a recheck stopped by it leaves the
        property ``unknown`` (time limit), never ``proved``.

    Returns
    -------
    PropertyResult
        ``result`` with ``extra["certificate"]``, or its refuted form.
    """
    import dataclasses

    if result.status == "refuted":
        outside = _outside_domain(result, model)
        if outside is not None:
            return _unconfirmed(result, outside)
        return canonical_refutation(result, model, seconds)
    if result.status != "proved" or result.name not in (
        "identity",
        "controllability",
        "stabilizability",
        "detectability",
    ):
        return result
    import time

    _DEADLINE[0] = None if recheck_seconds is None else time.monotonic() + recheck_seconds
    try:
        cert = certificate_of(result, model).recheck(model, earlier)
    except _RecheckTimeout:
        return dataclasses.replace(
            result,
            status="unknown",
            certified_fraction=0.0,
            detail=f"time limit: the proof ({result.detail}) was not rechecked before the "
            "deadline, so it is not reported",
            extra={**result.extra},
        )
    except RecheckFailed as failed:
        # the provers and the recheck disagree (a prover's defect, or a recheck weaker
        # than the prover on this model): never a proof, never a crash of the whole run
        return dataclasses.replace(
            result,
            status="unknown",
            certified_fraction=0.0,
            detail=f"the independent recheck did not confirm the proof ({failed}), so it is "
            f"not reported (please report this model); the prover said: {result.detail}",
            extra={**result.extra, "defect": f"recheck failed: {failed}"},
        )
    finally:
        _DEADLINE[0] = None
    # identity needs no state; Q > 0 holds at every state; an implication's premise
    # (controllability) was cross-checked itself, and implies the property state by state
    if cert.path not in ("identity", "positive-definite-Q", "implication"):
        rank = result.extra.get("certificate")
        hard = getattr(rank, "hard_states", ()) if rank is not None else ()
        state = cross_check(model, result.name, hard)
        if state is not None:
            floats = {k: float(sp.sympify(v)) for k, v in state.items()}
            where = ", ".join(f"{k} = {v}" for k, v in state.items())
            return dataclasses.replace(
                result,
                status="refuted",
                counterexample=floats,
                exact_counterexample=state,
                certified_fraction=0.0,
                detail=f"the exact test at the rational state {where} contradicts the proof "
                f"({result.detail}): {result.name} fails there (exact arithmetic)",
                method="exact cross-check at rational states (Kalman rank / left null "
                "space + Hurwitz determinants over Q)",
                extra={
                    **result.extra,
                    "defect": f"the {cert.path} proof of {result.name} "
                    f"was contradicted by the exact test at {where}",
                },
            )
    earlier[result.name] = cert
    return dataclasses.replace(
        result,
        extra={**result.extra, "certificate_object": cert, "certificate_json": cert.to_json()},
    )


# -- canonical counterexamples ---------------------------------------------------------------


def _outside_domain(result, model) -> str | None:
    """Why the refuting state (as tested) lies outside the exact domain, or None.

    A state reached through the floats' outward-rounded box (``-pi`` as a float lies
    outside ``[-pi, pi]``) refutes nothing about the domain; such a refutation is
    withdrawn, never reported.
    """
    if result.counterexample is None:
        return None
    exact = result.exact_counterexample or {}
    for name, (lo, hi) in zip(model.names, model.domain):
        if name not in result.counterexample:
            continue
        text = exact.get(name, repr(float(result.counterexample[name])))
        try:
            value = sp.Rational(text) if not isinstance(text, sp.Expr) else text
        except (TypeError, ValueError):
            value = sp.sympify(text, rational=True)
        if bool(value < lo) or bool(value > hi):
            return f"its state {name} = {text} lies outside the domain [{lo}, {hi}]"
    return None


def exact_rank_deficient_state(
    model, name: str, point: dict[str, float], seconds: float = 5.0
) -> dict[sp.Symbol, sp.Expr] | None:
    r"""An exact state near ``point`` where the pair of ``name`` loses rank, or None.

    The other coordinates are snapped to short rationals and, along each coordinate
    :math:`x_j` in turn, the numerator of :math:`g = \det K` (one input) or
    :math:`\det KK^\top` is a polynomial with rational coefficients: its real root in
    the box nearest ``point`` (a rational, or sympy's exact ``CRootOf``) is a state
    where :math:`\operatorname{rank} K < n` exactly (:math:`g = 0` there, and
    :math:`KK^\top \succeq 0`).  For detectability the pair is the dual one.
    The search stops after about ``seconds`` (checked between its sympy steps).
    """
    import time

    deadline = time.monotonic() + seconds
    A, B = _pair(model, name == "detectability")
    if B.shape[1] == 0 or _symbolic_size(A, B) > CANONICAL_OPS:
        return None  # sympy's steps cannot be interrupted: only small pairs
    names, states = model.names, list(model.states)
    snapped = {}
    for s, (lo, hi) in zip(states, model.domain):
        value = float(point[str(s)])
        r = _short_rational(value, lo, hi)
        if r is None:  # not a short rational: the nearest with a denominator <= 10^6
            r = sp.Rational(value).limit_denominator(10**6)
            if bool(r < lo):  # past a bound by the floats' rounding: just inside it
                r = inward_rational(lo, +1)
            elif bool(r > hi):
                r = inward_rational(hi, -1)
        snapped[s] = r
    candidates = [dict(snapped)]
    for j, x in enumerate(states):
        if time.monotonic() > deadline:
            break
        others = {s: v for s, v in snapped.items() if s != x}
        try:
            Aj = A.subs(others).applyfunc(regularize)
            Bj = B.subs(others).applyfunc(regularize)
            if (Aj.free_symbols | Bj.free_symbols) - {x}:
                continue
            if not all(_rational_in(e, x) for e in (*Aj, *Bj)):
                # a function of x or a transcendental constant (sin(1/2)): the root
                # below needs rational coefficients, and each such atom would be one
                # more variable of the determinant's ring (minutes for 8 states)
                continue
            g = sp.cancel(sp.together(kalman_gram_det(Aj, Bj)))
            num = sp.fraction(g)[0]
            if not num.is_polynomial(x) or not all(
                c.is_Rational for c in sp.Poly(num, x).all_coeffs()
            ):
                continue
            lo, hi = model.domain[j]
            roots = [r for r in sp.Poly(num, x).real_roots() if bool(lo <= r) and bool(r <= hi)]
        except (sp.PolynomialError, NotImplementedError, ValueError, TypeError):
            continue
        if roots:
            best = min(roots, key=lambda r: abs(float(r) - float(point[names[j]])))
            if abs(float(best) - float(point[names[j]])) < _NEAR:
                candidates.append({**others, x: best})
    if len(candidates) == 1 and B.shape[1] > 1:
        # several inputs: the rank drops where all maximal minors vanish, a set of
        # codimension 2 at least, which no line through the snapped state meets
        two = (
            _two_coordinate_zero(A, B, model, snapped, point, deadline)
            if time.monotonic() < deadline
            else None
        )
        if two is not None:
            candidates.append(two)
    for k, state in enumerate(candidates):
        A_s = A.subs(state).applyfunc(regularize)
        B_s = B.subs(state).applyfunc(regularize)
        if A_s.free_symbols or B_s.free_symbols:
            continue
        if all(v.is_Rational for v in (*A_s, *B_s)):
            if exact_controllable(A_s, B_s) is False:
                return state
            continue
        if k == 0:
            # the snapped state itself is no root by construction: with transcendental
            # entries there (cos(p1 + p2) at rational p) it counts only where det K (or
            # det KK^T) is proved exactly 0
            try:
                if constant_sign(kalman_gram_det(A_s, B_s)) == 0:
                    return state
            except (TypeError, ValueError, NotImplementedError, sp.PolynomialError):
                pass
            continue
        # an algebraic coordinate: g vanishes there by construction of the root
        return state
    return None


#: The largest pair (sympy operations in A and B, times n) whose refuting state is
#: moved to an exact root symbolically.
CANONICAL_OPS = 400


def _rational_in(e: sp.Expr, x: sp.Symbol) -> bool:
    """Whether ``e`` is a rational function of ``x`` with rational coefficients."""
    e = sp.sympify(e)
    return (
        not e.atoms(sp.Function)
        and all(p.exp.is_Integer for p in e.atoms(sp.Pow))
        and all(a.is_Rational for a in e.atoms(sp.Number))
        and not (e.atoms(sp.NumberSymbol) or e.has(sp.E))
    )


def _symbolic_size(A: sp.Matrix, B: sp.Matrix) -> int:
    return A.shape[0] * sum(sp.count_ops(v) for v in (*A, *B))


#: How far (in each coordinate) an exact state may be from the prover's.
_NEAR = 1e-4
#: Bounds of the exact common-zero solve of :func:`_two_coordinate_zero`.
_MAX_MINORS, _MAX_DEGREE = 36, 8


def _shape_solutions(
    basis: list, xi: sp.Symbol, xj: sp.Symbol, near: dict, deadline: float
) -> list[tuple]:
    r"""The real common zeros of a lex Groebner basis in shape position, near ``near``.

    The basis' polynomial in :math:`x_j` alone gives the candidates :math:`x_j` (its
    real roots, exact: rationals or ``CRootOf``, within :data:`_NEAR` of ``near``); a
    basis polynomial :math:`c\,x_i - h(x_j)` with a nonzero constant :math:`c` gives
    :math:`x_i = h(x_j)/c`, and every basis polynomial must vanish there (decided
    exactly).  Bases not in shape position give nothing: sympy's general solver
    (radicals, ``simplify``) can take minutes and cannot be interrupted.
    """
    import time

    univariate = [sp.Poly(g, xj) for g in basis if not g.has(xi) and g.has(xj)]
    linear = [g for g in basis if sp.Poly(g, xi).degree() == 1 and sp.Poly(g, xi).LC().is_Rational]
    if not univariate or not linear:
        return []
    out = []
    for vj in univariate[0].real_roots():
        if time.monotonic() > deadline:
            break
        if abs(float(vj) - near[xj]) >= _NEAR:
            continue
        c = sp.Poly(linear[0], xi)
        vi = -c.nth(0).subs(xj, vj) / c.LC()
        vi = sp.nsimplify(vi) if vj.is_Rational else vi
        if abs(float(vi) - near[xi]) >= _NEAR:
            continue
        if all(constant_sign(sp.expand(g.subs({xi: vi, xj: vj}))) == 0 for g in basis):
            out.append((vi, vj))
    return out


def _two_coordinate_zero(A, B, model, snapped, point, deadline: float) -> dict | None:
    r"""An exact state where every maximal minor of K vanishes, in two free coordinates.

    The other coordinates keep their short rationals; the maximal minors' numerators
    are then polynomials in :math:`(x_i, x_j)` with rational coefficients, and a lex
    Groebner basis of them triangularises their common zeros, solved exactly
    (``solve_poly_system``): a real solution in the box within :math:`10^{-6}` of
    ``point`` is a state where :math:`\operatorname{rank} K < n` exactly.  None when
    the polynomials are too large (:data:`_MAX_MINORS`, :data:`_MAX_DEGREE`) or nothing
    is found.
    """
    states = list(model.states)
    n = A.shape[0]
    near = {s: float(point[str(s)]) for s in states}
    import time

    for xi, xj in itertools.combinations(states, 2):
        if time.monotonic() > deadline:
            return None
        others = {s: v for s, v in snapped.items() if s not in (xi, xj)}
        try:
            Ak = A.subs(others).applyfunc(regularize)
            Bk = B.subs(others).applyfunc(regularize)
            if (Ak.free_symbols | Bk.free_symbols) - {xi, xj}:
                continue
            K = sp.Matrix.hstack(*[Ak**k * Bk for k in range(n)])
            subsets = list(
                itertools.islice(itertools.combinations(range(K.shape[1]), n), _MAX_MINORS + 1)
            )
            if len(subsets) > _MAX_MINORS:
                continue
            polys: list[sp.Expr] = []
            too_large = False
            for cols in subsets:
                if time.monotonic() > deadline:
                    return None
                num = sp.fraction(sp.cancel(sp.together(K[:, list(cols)].det())))[0]
                num = sp.expand(num)
                if num == 0:
                    continue
                poly = sp.Poly(num, xi, xj)
                if poly.total_degree() > _MAX_DEGREE or not all(
                    c.is_Rational for c in poly.coeffs()
                ):
                    too_large = True
                    break
                polys.append(poly.as_expr())
            if too_large or not polys:
                continue
            basis = sp.groebner(polys, xi, xj, order="lex")
            if list(basis) == [1]:
                continue
            solutions = _shape_solutions(list(basis), xi, xj, near, deadline)
        except (
            sp.PolynomialError,
            NotImplementedError,
            ValueError,
            TypeError,
            sp.polys.polyerrors.CoercionFailed,
        ):
            continue
        best = None
        for vi, vj in solutions:
            if not (vi.is_real and vj.is_real):
                continue
            (li, hi_), (lj, hj) = (model.domain[states.index(xi)], model.domain[states.index(xj)])
            if not (bool(li <= vi <= hi_) and bool(lj <= vj <= hj)):
                continue
            dist = max(abs(float(vi) - near[xi]), abs(float(vj) - near[xj]))
            if dist < _NEAR and (best is None or dist < best[0]):
                best = (dist, vi, vj)
        if best is not None:
            return {**others, xi: best[1], xj: best[2]}
    return None


#: A lost mode with |Re λ| below this (at 50 digits) is marginal: its sign is decided
#: exactly, or the refutation is not made.
MARGINAL = 1e-30


def _unconfirmed(result, why: str):
    """A 50-digit refutation that exact arithmetic does not confirm: ``unknown``."""
    import dataclasses

    return dataclasses.replace(
        result,
        status="unknown",
        counterexample=None,
        exact_counterexample=None,
        detail=f"not refuted: the 50-digit search found {result.detail}; but {why}",
        method=result.method + "; not confirmed exactly",
        extra={**result.extra, "withdrawn": result.detail},
    )


def _exact_constants_state(model, name: str, point: dict[str, float]) -> dict | None:
    """The state with each coordinate recognised as a short exact constant (a rational
    or a rational multiple of pi, or a quadratic surd, to 1e-12), where the property
    fails exactly (rational entries there), else None."""
    state = []
    for s, (lo, hi) in zip(model.states, model.domain):
        value = float(point[str(s)])
        try:
            exact = sp.nsimplify(value, [sp.pi], tolerance=1e-12)
            if abs(float(exact) - value) >= 1e-9 or sp.count_ops(exact) > 12:
                exact = sp.nsimplify(value, [sp.E], tolerance=1e-12)
        except (ValueError, TypeError):
            return None
        if not (exact.is_real and abs(float(exact) - value) < 1e-9):
            return None
        exact = sp.Max(lo, sp.Min(hi, exact)) if not (bool(lo <= exact <= hi)) else exact
        state.append(exact)
    subs = dict(zip(model.states, state))
    A = model.A.subs(subs).applyfunc(regularize)
    B = model.B.subs(subs).applyfunc(regularize)
    if not all(v.is_Rational for v in (*A, *B)):
        # exact constants (e, pi, surds): the property fails there when a lost mode is
        # proved exactly (a rank drop alone for controllability)
        lost = _constant_lost_mode(A, B, model.Q, name)
        return {k: str(v) for k, v in zip(model.names, state)} if lost else None
    if _exact_property(name, A, B, model.Q) is False:
        return {k: str(v) for k, v in zip(model.names, state)}
    return None


#: Seconds of hard limit (:func:`proofs.infra.alarm.interrupt_after`) on the exact steps
#: of :func:`canonical_refutation`, beyond its search time: one sympy step (a determinant
#: over transcendental constants, a characteristic polynomial of algebraic numbers) can
#: otherwise run for hours in the calling process.
CANONICAL_GRACE = 1.0


def canonical_refutation(result, model, seconds: float = 5.0):
    """A refuted controllability, stabilizability or detectability moved to an exact state.

    Where the prover's state is a float or 50-digit search point, the state of
    :func:`exact_rank_deficient_state` replaces it when the property still fails there:
    exactly (rational entries: the exact tests above), or, at an algebraic coordinate,
    rank-deficient exactly with the lost mode's sign as the prover found it.  The
    result is unchanged when no such state is found.  The exact steps stop after
    ``2 seconds +`` :data:`CANONICAL_GRACE`; a search stopped so has found no exact
    state, and the result is what it is then (a pair small enough for exact arithmetic
    is left ``unknown``: its 50-digit point alone is evidence, not a counterexample).
    """
    from vehicle_workbench.proofs.infra.alarm import OutOfTime, interrupt_after

    try:
        with interrupt_after(2 * max(0.0, seconds) + CANONICAL_GRACE):
            return _canonical_refutation(result, model, seconds)
    except OutOfTime:
        if _exact_reaches(result, model):
            return _unconfirmed(
                result,
                "the exact confirmation of its state ran past its time limit "
                f"({2 * max(0.0, seconds) + CANONICAL_GRACE:g} s); a 50-digit point "
                "alone is evidence, not a counterexample",
            )
        return result


def _exact_reaches(result, model) -> bool:
    """Whether exact arithmetic reaches the pair of a refutation (it is small enough), so
    that a 50-digit point without an exact state is evidence, not a counterexample (a
    controllability refuted by a certified rank is a counterexample anyway)."""
    small = _symbolic_size(*_pair(model, result.name == "detectability")) <= CANONICAL_OPS
    rank = result.extra.get("certificate")
    certified = getattr(getattr(rank, "counterexample", None), "certified", False)
    return small and not (result.name == "controllability" and certified)


def _canonical_refutation(result, model, seconds: float):
    import dataclasses

    if result.status != "refuted" or result.name not in (
        "controllability",
        "stabilizability",
        "detectability",
    ):
        return result
    exact = result.exact_counterexample or {k: repr(v) for k, v in result.counterexample.items()}
    try:
        state_now = {s: sp.Rational(exact[str(s)]) for s in model.states}
    except (TypeError, ValueError):
        state_now = None
    if state_now is not None:
        A_s = model.A.subs(state_now).applyfunc(regularize)
        B_s = model.B.subs(state_now).applyfunc(regularize)
        if (
            all(v.is_Rational for v in (*A_s, *B_s))
            and _exact_property(result.name, A_s, B_s, model.Q) is False
        ):
            return result  # already exact
    # first the fixed exact states of the cross-check (and the prover's, snapped):
    # where the property fails exactly at one of them, that is the counterexample
    grid = cross_check(model, result.name, [result.counterexample]) if seconds > 0 else None
    if grid is None:  # the prover's state read as exact constants (pi/2, sqrt(2)/3, ...)
        grid = _exact_constants_state(model, result.name, result.counterexample)
    state: dict[sp.Symbol, sp.Expr] | None
    if grid is not None:
        state = {s: sp.sympify(grid[str(s)], rational=True) for s in model.states}
    else:
        state = (
            exact_rank_deficient_state(model, result.name, result.counterexample, seconds)
            if seconds > 0
            else None
        )
    eigenvalue = result.extra.get("eigenvalue")
    # a marginal mode is decided exactly where exact arithmetic can reach the pair; on a
    # pair too large for it the 50-digit confirmation stands (the detail says so)
    small = _symbolic_size(*_pair(model, result.name == "detectability")) <= CANONICAL_OPS
    marginal = small and eigenvalue is not None and abs(complex(eigenvalue).real) < MARGINAL
    if state is None:
        if marginal and result.name != "controllability":
            return _unconfirmed(
                result,
                f"its lost mode λ = {complex(eigenvalue):.3g} is "
                "marginal to 50 digits and no exact state confirms it",
            )
        if _exact_reaches(result, model):
            # exact arithmetic reaches this pair, and found no state where the property
            # fails: a 50-digit search point is evidence, not a counterexample
            return _unconfirmed(
                result,
                "no exact state where it fails was found near the "
                "50-digit one (exact cross-check states, exact constants, "
                "exact roots in one or two coordinates)",
            )
        return result
    A_s = model.A.subs(state).applyfunc(regularize)
    B_s = model.B.subs(state).applyfunc(regularize)
    rational = all(v.is_Rational for v in (*A_s, *B_s))
    if rational and _exact_property(result.name, A_s, B_s, model.Q) is not False:
        if result.name == "controllability":
            return result
        where = ", ".join(f"{k} = {v}" for k, v in state.items())
        return _unconfirmed(
            result,
            f"at the nearest exact state where the rank drops "
            f"({where}) every lost mode is stable, exactly",
        )
    if not rational and result.name != "controllability":
        lost = _constant_lost_mode(A_s, B_s, model.Q, result.name)
        if lost is not None:
            text = {str(s): str(v) for s, v in state.items()}
            return dataclasses.replace(
                result,
                detail=f"{result.detail}; at the exact state "
                + ", ".join(f"{k} = {v}" for k, v in text.items())
                + f" ({lost})",
                extra={**result.extra, "exact_state": text},
            )
    if not rational and marginal and result.name != "controllability":
        return _unconfirmed(
            result,
            f"its lost mode λ = {complex(eigenvalue):.3g} is "
            "marginal to 50 digits and the exact state found is algebraic",
        )
    text = {str(s): str(v) for s, v in state.items()}
    how = (
        "exact: the property fails there over the rationals"
        if rational
        else "exact rank deficiency at an exact real root of the rank condition"
    )
    # exact_counterexample stays decimal (50 digits: what the replays read); the exact
    # state itself is extra["exact_state"] and the JSON's counterexample_canonical
    return dataclasses.replace(
        result,
        counterexample={str(k): float(v) for k, v in state.items()},
        exact_counterexample={
            str(k): str(sp.N(v, 50)) if not v.is_Integer else str(v) for k, v in state.items()
        },
        extra={**result.extra, "exact_state": text},
        detail=f"{result.detail}; at the exact state "
        + ", ".join(f"{k} = {v}" for k, v in text.items())
        + f" ({how})",
    )
