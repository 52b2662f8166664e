r"""Pointwise rank tests at high precision: Kalman rank and Popov-Belevitch-Hautus (PBH).

At a concrete state :math:`x^*` the pair :math:`(A(x^*), B(x^*))` is a constant linear
system.  It is controllable iff the Kalman matrix :math:`K = [B, AB, \dots, A^{n-1}B]`
has rank :math:`n`, and stabilizable iff every eigenvalue :math:`\lambda` of :math:`A`
with :math:`\operatorname{Re}\lambda \ge 0` is controllable, i.e.
:math:`\operatorname{rank}[A - \lambda I,\ B] = n` (PBH test).

Everything here evaluates the matrices with arb at ``dps`` digits
(:class:`MatrixAtPoint`, through :mod:`proofs.intervals._enclosure`, so removable quotients are
fine) and decides ranks with singular values of *scaled* matrices in mpmath: the rank
of :math:`K` is unchanged by :math:`D^{-1} K`, by scaling each input column and by
:math:`A \to A/\rho`, which keeps the Krylov columns of one size (:class:`Scaling`:
constants of the box, never of the state).  A relative singular value
:math:`\sigma_n/\sigma_1` below :data:`RANK_TOL` at 50 digits is reported as rank
deficiency *confirmed at high precision*; it is numerical evidence at a point that is
itself a 50-digit number, not an interval proof (rank deficiency is not an open
condition).  Where the entries at the point are exact rationals, :func:`exact_rank`
decides it exactly.

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x", real=True)
>>> A = sp.Matrix([[0, 1], [-sp.sin(x)/x, 0]]); B = sp.Matrix([[0], [x]])
>>> at = MatrixAtPoint(A, (x,)), MatrixAtPoint(B, (x,))
>>> float(kalman_gap(at[0]([0]), at[1]([0]))) < 1e-40     # B(0) = 0
True
>>> float(kalman_gap(at[0](["1/2"]), at[1](["1/2"]))) > 0.1
True
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import flint
import mpmath
import sympy as sp

from vehicle_workbench.proofs.controllability._hurwitz import is_hurwitz_polynomial
from vehicle_workbench.proofs.infra.errors import WorkbenchError
from vehicle_workbench.proofs.intervals import ArbFunction, constant_sign, exact_ball, regularize

__all__ = [
    "RANK_TOL",
    "MatrixAtPoint",
    "Scaling",
    "to_mpf",
    "kalman_gap",
    "scaled_krylov",
    "Mode",
    "uncontrollable_modes",
    "exact_rank",
    "DPS",
    "exact_stabilizability",
]

#: Digits used for the pointwise tests.
DPS = 50
#: Relative singular value below which a matrix is called rank deficient at DPS digits.
RANK_TOL = mpmath.mpf("1e-30")


def to_mpf(ball: flint.arb) -> mpmath.mpf:
    """The midpoint of a ball as an mpmath number (exactly)."""
    man, exp = ball.mid().man_exp()
    return mpmath.mpf((int(man), int(exp)))


class MatrixAtPoint:
    """A sympy matrix of expressions in ``symbols``, evaluated at points with arb.

    Calling it on a point returns an ``mpmath.matrix`` of midpoints, or ``None`` when
    an entry is not finite there (a pole of the model).  Removable quotients are
    handled (:func:`proofs.intervals._removable.regularize` is applied to every entry).

    Each entry is an arb ball at ``dps`` digits around the exact value at the exact
    point (coordinates taken by
    :func:`~vehicle_workbench.proofs.intervals.exact_ball`); its midpoint is within the
    ball's radius, about :math:`10^{-dps}` relative, of the true entry.

    Parameters
    ----------
    M : sympy.Matrix
        The matrix of expressions.
    symbols : sequence of sympy.Symbol
        The variables, in the order of a point's coordinates.

    Attributes
    ----------
    shape : tuple of int
        The shape of ``M``.
    symbols : tuple of sympy.Symbol
        The variables.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> at = MatrixAtPoint(sp.Matrix([[sp.sin(x) / x, 1 / (x - 1)]]), (x,))
    >>> at([0])                                       # sin(x)/x is 1 at 0
    matrix(
    [['1.0', '-1.0']])
    >>> at([1]) is None                               # a pole
    True
    >>> at.balls(["1/2"], dps=15)[0][1]
    -2.00000000000000
    """

    def __init__(self, M: sp.MatrixBase, symbols: Sequence[sp.Symbol]):
        self.shape = M.shape
        self.symbols = tuple(symbols)
        self._exprs = [[regularize(M[i, j]) for j in range(M.shape[1])] for i in range(M.shape[0])]
        self._compiled: dict[int, list] = {}

    def _entries(self, dps: int) -> list:
        # the constants of an ArbFunction are rounded at the precision it is built with
        if dps not in self._compiled:
            with flint.ctx.workdps(dps):
                self._compiled[dps] = [
                    [ArbFunction(e, self.symbols) for e in row] for row in self._exprs
                ]
        return self._compiled[dps]

    def balls(self, point: Sequence, dps: int = DPS) -> list[list[flint.arb]]:
        """The entries at ``point`` as arb balls (rigorous enclosures).

        Parameters
        ----------
        point : sequence of number
            The coordinates, each taken by :func:`exact_ball` (floats, decimal strings,
            rationals).
        dps : int
            Working precision, decimal digits.

        Returns
        -------
        list of list of flint.arb
            Row-major balls, each containing the exact entry at the point.
        """
        entries = self._entries(dps)
        with flint.ctx.workdps(dps):
            xs = [exact_ball(v) for v in point]
            return [[f(xs) for f in row] for row in entries]

    def __call__(self, point: Sequence, dps: int = DPS) -> mpmath.matrix | None:
        balls = self.balls(point, dps)
        if not all(b.is_finite() for row in balls for b in row):
            return None
        with mpmath.workdps(dps):
            return mpmath.matrix([[to_mpf(b) for b in row] for row in balls])


@dataclass(frozen=True)
class Scaling:
    r"""Fixed scales for rank tests on one box: :math:`\hat A = D^{-1}AD/\rho`,
    :math:`\hat B = D^{-1}B\,\mathrm{diag}(1/\beta_j)`.

    They are constants of the *box*
    (:class:`proofs.controllability._mode_search.PairEvaluator` takes them from sample
    states), never of the state tested: normalising a column of B by its own norm at a
    state where it vanishes would turn rounding noise into a unit vector and hide the
    rank deficiency.

    The rank is unchanged: :math:`[\hat B, \hat A\hat B, \dots] =
    D^{-1} K\,\mathrm{diag}(\rho^{-k}\beta_j^{-1})`, a product of :math:`K` with
    invertible diagonal matrices; likewise for the PBH matrix.

    Attributes
    ----------
    rows : tuple of float
        :math:`D`, one scale per state (the box widths).
    inputs : tuple of float
        :math:`\beta_j`, one scale per input column.
    rate : float
        :math:`\rho > 0`, a typical spectral radius of :math:`D^{-1}AD` on the box.

    Examples
    --------
    >>> Scaling.unit(2, 1)                       # no scaling: the plain Kalman matrix
    Scaling(rows=(1.0, 1.0), inputs=(1.0,), rate=1.0)
    """

    rows: tuple[float, ...]
    inputs: tuple[float, ...]
    rate: float

    @staticmethod
    def unit(n: int, m: int) -> Scaling:
        """The identity scaling of ``n`` states and ``m`` inputs (all ones).

        Parameters
        ----------
        n, m : int
            State and input dimensions.

        Returns
        -------
        Scaling
            :math:`D = I`, :math:`\\beta = 1`, :math:`\\rho = 1`.
        """
        return Scaling((1.0,) * n, (1.0,) * m, 1.0)


def scaled_krylov(
    A: mpmath.matrix, B: mpmath.matrix, scaling: Scaling | None = None
) -> mpmath.matrix:
    r""":math:`[\hat B, \hat A \hat B, \dots, \hat A^{n-1}\hat B]`: the same rank as K."""
    n, m = B.rows, B.cols
    scaling = scaling or Scaling.unit(n, m)
    D = [mpmath.mpf(v) for v in scaling.rows]
    beta = [mpmath.mpf(v) for v in scaling.inputs]
    rate = mpmath.mpf(scaling.rate)
    Ah = mpmath.matrix(n, n)
    Bh = mpmath.matrix(n, m)
    for i in range(n):
        for j in range(n):
            Ah[i, j] = A[i, j] * D[j] / D[i] / rate
        for j in range(m):
            Bh[i, j] = B[i, j] / D[i] / beta[j]
    cols = [Bh]
    for _ in range(n - 1):
        cols.append(Ah * cols[-1])
    K = mpmath.matrix(n, n * m)
    for k, C in enumerate(cols):
        for i in range(n):
            for j in range(m):
                K[i, k * m + j] = C[i, j]
    return K


def _gap(M: mpmath.matrix) -> mpmath.mpf:
    """sigma_n / max(sigma_1, 1) of a scaled n x k matrix (0 when k < n).

    The scale is the box's (:class:`Scaling`), so a matrix that shrinks to 0 as a whole
    at a state -- B(x) = 0, say -- has a small gap there, as it should.
    """
    if M.cols < M.rows:
        return mpmath.mpf(0)
    values = [v for row in M.tolist() for v in row]
    complex_ = any(isinstance(v, mpmath.mpc) for v in values)
    s = (mpmath.svd_c if complex_ else mpmath.svd_r)(M, compute_uv=False)
    s = sorted((abs(s[i]) for i in range(len(s))), reverse=True)
    return s[M.rows - 1] / max(s[0], mpmath.mpf(1))


def kalman_gap(
    A: mpmath.matrix, B: mpmath.matrix, scaling: Scaling | None = None, dps: int = DPS
) -> mpmath.mpf:
    r"""Relative distance to rank deficiency, :math:`\sigma_n/\sigma_1` of the scaled Kalman matrix.

    Precisely :math:`\sigma_n(\hat K)/\max(\sigma_1(\hat K), 1)` for
    :math:`\hat K = [\hat B, \hat A\hat B, \dots, \hat A^{n-1}\hat B]` (box scaling,
    :class:`Scaling`), computed by an mpmath SVD at ``dps`` digits.  By the
    Eckart-Young theorem :math:`\sigma_n` is the distance (2-norm) of :math:`\hat K` to
    the nearest matrix of rank :math:`< n`.  A gap below :data:`RANK_TOL` is reported as
    rank deficiency confirmed at high precision (evidence, not proof).

    Parameters
    ----------
    A : mpmath.matrix
        The ``n x n`` state matrix at a point (e.g. from :class:`MatrixAtPoint`).
    B : mpmath.matrix
        The ``n x m`` input matrix at the point.
    scaling : Scaling or None
        The box scaling; None: :meth:`Scaling.unit`.
    dps : int
        Working precision, decimal digits.

    Returns
    -------
    mpmath.mpf
        The relative gap, in ``[0, 1]`` (0 when ``B`` vanishes or there are fewer
        than ``n`` columns).

    Examples
    --------
    >>> import mpmath
    >>> A = mpmath.matrix([[0, 1], [0, 0]])                   # a double integrator
    >>> kalman_gap(A, mpmath.matrix([[0], [1]]))              # force on the velocity
    mpf('1.0')
    >>> kalman_gap(A, mpmath.matrix([[1], [0]]))              # on the position only
    mpf('0.0')
    """
    with mpmath.workdps(dps):
        return _gap(scaled_krylov(A, B, scaling))


@dataclass(frozen=True)
class Mode:
    r"""An eigenvalue of A at a point and the PBH gap of ``[A - lambda I, B]``.

    By the Popov-Belevitch-Hautus test the mode :math:`\lambda` is controllable iff
    :math:`\operatorname{rank}[A - \lambda I,\ B] = n`; the pair is stabilizable iff
    every mode with :math:`\operatorname{Re}\lambda \ge 0` is.

    Attributes
    ----------
    eigenvalue : complex
        :math:`\lambda`, rounded from its 50-digit value.
    gap : float
        :math:`\sigma_n/\max(\sigma_1, 1)` of the scaled :math:`[A - \lambda I,\ B]`.
    controllable : bool
        ``gap >= RANK_TOL``.
    unstable : bool
        :math:`\operatorname{Re}\lambda \ge 0` to the precision of the test (a mode on
        the imaginary axis counts).

    Examples
    --------
    >>> Mode(-2 + 0j, 0.0, False, False).describe()
    'lambda = -2 (stable, uncontrollable: PBH gap 0)'
    """

    eigenvalue: complex
    gap: float
    controllable: bool
    unstable: bool  # Re(lambda) >= 0 (to the precision of the test)

    def describe(self) -> str:
        """One line for a report: the eigenvalue, its stability and PBH verdict.

        Returns
        -------
        str
            For example ``'lambda = 1 (unstable, controllable: PBH gap 0.33)'``.
        """
        ev = self.eigenvalue
        if abs(ev) < 1e-30:
            text, kind = f"0 to {DPS} digits (computed {abs(ev):.1e})", "marginal, Re λ ≥ 0"
        else:
            text, kind = stability_words(ev, self.unstable)
        return (
            f"lambda = {text} ({kind}, "
            f"{'controllable' if self.controllable else 'uncontrollable'}: PBH gap "
            f"{self.gap:.2g})"
        )


#: A real part this small against the modulus is 0 to the test's 50 digits: marginal.
MARGINAL = 1e-30


def stability_words(ev: complex, unstable: bool) -> tuple[str, str]:
    r"""The eigenvalue as a report prints it, and ``stable``, ``unstable`` or ``marginal``.

    A mode whose real part is 0 to the 50 digits of the test (a pure oscillation, or
    :math:`\operatorname{Re}\lambda \approx -10^{-51}` from rounding) is *marginal*:
    it counts against stabilizability (Re λ ≥ 0) but is not called unstable.

    >>> stability_words(complex(-1.7e-51, 1.0), True)
    ('0+1j', 'marginal, Re λ = 0 to 50 digits')
    >>> stability_words(complex(2.0, 0.0), True)
    ('2', 'unstable')
    """
    if unstable and abs(ev.real) <= MARGINAL * max(1.0, abs(ev)):
        imag = "" if abs(ev.imag) < 1e-300 else f"{ev.imag:+.6g}j"
        return f"0{imag}", f"marginal, Re λ = 0 to {DPS} digits"
    text = f"{ev.real:.6g}" if abs(ev.imag) < 1e-300 else f"{ev.real:.6g}{ev.imag:+.6g}j"
    return text, "unstable" if unstable else "stable"


class _Undecided(WorkbenchError):
    """A constant whose sign arb cannot decide (nor an exact rewriting show 0)."""


def _zero(value) -> bool:
    """Whether a constant is 0, decided (arb excludes 0, or it rewrites to 0)."""
    sign = constant_sign(sp.sympify(value))
    if sign is None:
        raise _Undecided
    return sign == 0


#: The largest constant pair (states) decided with exact constants.
CONSTANT_STATES = 6


def _constant_stabilizability(A: sp.Matrix, B: sp.Matrix) -> tuple[bool, sp.Poly] | None:
    r""":func:`exact_stabilizability` for a constant pair with entries such as
    :math:`\pi`, :math:`e` or :math:`\sqrt 2`: the same Kalman decomposition, every
    pivot and every sign decided by :func:`~vehicle_workbench.proofs.intervals.constant_sign`
    (an arb ball that excludes 0, or an exact rewriting to 0), so no rank is guessed;
    None when a sign stays undecided, or the pair is not constant or too large."""
    n = A.shape[0]
    if A.free_symbols or B.free_symbols or n > CONSTANT_STATES:
        return None
    s = sp.Symbol("s")
    try:
        K = sp.Matrix.hstack(*[A**k * B for k in range(n)])
        _, pivots = K.rref(iszerofunc=_zero, simplify=True)
        T = sp.Matrix.hstack(*[K[:, j] for j in pivots]) if pivots else sp.zeros(n, 0)
        r = T.shape[1]
        if r == n:
            return True, sp.Poly(1, s)
        for k in range(n):
            trial = sp.Matrix.hstack(T, sp.eye(n)[:, k])
            if len(trial.rref(iszerofunc=_zero, simplify=True)[1]) > T.shape[1]:
                T = trial
        block = sp.simplify((T.inv() * A * T)[r:, r:])
        p = block.charpoly(s)
        coeffs = [sp.simplify(c) for c in p.all_coeffs()]
        lead = constant_sign(coeffs[0])
        if lead not in (1, -1):
            return None
        coeffs = [lead * c for c in coeffs]
        d = len(coeffs) - 1

        def a(k):
            return coeffs[k] if 0 <= k <= d else sp.Integer(0)

        H = sp.Matrix(d, d, lambda i, j: a(2 * j - i + 1))
        signs = [constant_sign(sp.simplify(H[:k, :k].det())) for k in range(1, d + 1)]
    except (_Undecided, NotImplementedError, ValueError, TypeError, ZeroDivisionError):
        return None  # a sign not decided, or a step sympy cannot take: undecided
    if any(v in (0, -1) for v in signs):
        return False, p
    if all(v == 1 for v in signs):
        return True, p
    return None


def eigenvalues(A: mpmath.matrix) -> list:
    """The eigenvalues of a square mpmath matrix at the working precision (any size).

    ``mpmath.eig`` returns a tuple for a 1 x 1 matrix whatever its flags say; this does not.
    """
    return list(mpmath.eig(A, left=False, right=False)) if A.rows > 1 else [A[0, 0]]


def cluster_means(eig: Sequence, near) -> list:
    """The means of the clusters of eigenvalues closer than ``near``, by real part.

    A Jordan block of size k splits a multiple eigenvalue by about eps^(1/k): the mean of
    each cluster is accurate to eps, its scattered members are not.
    """
    clusters: list[list] = []
    for ev in sorted(eig, key=lambda z: (mpmath.re(z), mpmath.im(z))):
        for cluster in clusters:
            if abs(ev - cluster[0]) <= near:
                cluster.append(ev)
                break
        else:
            clusters.append([ev])
    return [sum(c) / len(c) for c in clusters]


def uncontrollable_modes(
    A: mpmath.matrix, B: mpmath.matrix, dps: int = DPS, scaling: Scaling | None = None
) -> list[Mode]:
    r"""Every eigenvalue of ``A`` with its PBH test :math:`\operatorname{rank}[A - \lambda I, B]`.

    The gap is that of :math:`[D^{-1}(A - \lambda I)D/\rho,\ D^{-1}B/\beta]` (box
    scaling, :class:`Scaling`).  A mode is *unstable* when
    :math:`\operatorname{Re}\lambda \ge -10^{-(dps/2)}\max(|\lambda|, 1)` (an
    eigenvalue on the imaginary axis to the working precision counts: PBH
    stabilizability needs every mode with :math:`\operatorname{Re}\lambda \ge 0`
    controllable), *uncontrollable* when the gap is below :data:`RANK_TOL`.

    Eigenvalues closer than :math:`10^{-dps/5}` (relative) are merged and tested at
    their mean, since a Jordan block of size :math:`k` scatters a multiple eigenvalue
    by about :math:`\varepsilon^{1/k}`.

    Parameters
    ----------
    A : mpmath.matrix
        The ``n x n`` state matrix at a point (``n >= 1``).
    B : mpmath.matrix
        The ``n x m`` input matrix at the point.
    dps : int
        Working precision, decimal digits.
    scaling : Scaling or None
        The box scaling; None: :meth:`Scaling.unit`.

    Returns
    -------
    list of Mode
        One per distinct eigenvalue, by increasing real part.

    Examples
    --------
    >>> import mpmath
    >>> A = mpmath.matrix([[1, 0], [0, -2]]); B = mpmath.matrix([[1], [0]])
    >>> for mode in uncontrollable_modes(A, B):
    ...     print(mode.describe())
    lambda = -2 (stable, uncontrollable: PBH gap 0)
    lambda = 1 (unstable, controllable: PBH gap 0.33)
    """
    with mpmath.workdps(dps):
        n, m = A.rows, B.cols
        scaling = scaling or Scaling.unit(n, m)
        D = [mpmath.mpf(v) for v in scaling.rows]
        beta = [mpmath.mpf(v) for v in scaling.inputs]
        rate = mpmath.mpf(scaling.rate)
        eig = eigenvalues(A)
        size = max([abs(e) for e in eig] + [mpmath.mpf(1)])
        tol = mpmath.mpf(10) ** (-(dps // 2)) * size
        modes = []
        for ev in cluster_means(eig, mpmath.mpf(10) ** (-(dps // 5)) * size):
            M = mpmath.matrix(n, n + m)
            for i in range(n):
                for j in range(n):
                    M[i, j] = (A[i, j] - (ev if i == j else 0)) * D[j] / D[i] / rate
                for j in range(m):
                    M[i, n + j] = B[i, j] / D[i] / beta[j]
            gap = _gap(M)
            modes.append(Mode(complex(ev), float(gap), gap >= RANK_TOL, mpmath.re(ev) >= -tol))
        return modes


def exact_rank(
    A: sp.MatrixBase, B: sp.MatrixBase, symbols: Sequence[sp.Symbol], point: Sequence
) -> int | None:
    """Exact rank of the Kalman matrix at a rational point (None unless A, B are rational there).

    The point's coordinates are made sympy Rationals (a float is taken as the binary
    rational it is), every entry is regularised and substituted, and the rank of
    :math:`[B, AB, \\dots, A^{n-1}B]` is computed over :math:`\\mathbb{Q}`: a proof, not
    a numerical test.

    Parameters
    ----------
    A : sympy.Matrix
        The ``n x n`` state matrix in ``symbols``.
    B : sympy.Matrix
        The ``n x m`` input matrix.
    symbols : sequence of sympy.Symbol
        The variables, in the order of ``point``.
    point : sequence of number
        The state (ints, floats, decimal or fraction strings).

    Returns
    -------
    int or None
        The exact rank, or None when an entry is not rational at the point (``sin 1``).

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> A = sp.Matrix([[0, 1], [0, 0]]); B = sp.Matrix([[0], [x1]])
    >>> exact_rank(A, B, (x1, x2), [0, 0]), exact_rank(A, B, (x1, x2), ["1/2", 0])
    (0, 2)
    >>> exact_rank(A, sp.Matrix([[0], [sp.cos(x1)]]), (x1, x2), [1, 0]) is None
    True
    """
    subs = dict(zip(symbols, (sp.Rational(p) for p in point)))
    values = []
    for M in (A, B):
        V = sp.Matrix(M.shape[0], M.shape[1], lambda i, j, M=M: regularize(M[i, j]).subs(subs))
        if not all(v.is_Rational for v in V):
            return None
        values.append(V)
    Av, Bv = values
    cols = [Bv]
    for _ in range(Av.shape[0] - 1):
        cols.append(Av * cols[-1])
    return sp.Matrix.hstack(*cols).rank()


def _is_rational_matrix(M: sp.MatrixBase) -> bool:
    return all(sp.sympify(v).is_Rational for v in M)


def exact_stabilizability(A: sp.MatrixBase, B: sp.MatrixBase) -> tuple[bool, sp.Poly] | None:
    r"""For constant rational (A, B): whether the pair is stabilizable, exactly.

    Kalman decomposition over the rationals: with :math:`T = [\text{basis of }
    \operatorname{range} K,\ \text{completion}]`, the uncontrollable block of
    :math:`T^{-1}AT` has characteristic polynomial ``p``; the pair is stabilizable iff
    ``p`` is Hurwitz (every root with :math:`\operatorname{Re} s < 0`), decided exactly
    by :func:`~vehicle_workbench.proofs.controllability._hurwitz.is_hurwitz_polynomial`.

    Parameters
    ----------
    A : sympy.Matrix
        The n x n state matrix (rational entries).
    B : sympy.Matrix
        The n x m input matrix (rational entries).

    Returns
    -------
    tuple of (bool, sympy.Poly) or None
        ``(stabilizable, p)`` (``p = 1`` for a controllable pair), or None when an entry
        is not rational.

    Examples
    --------
    >>> import sympy as sp
    >>> A = sp.Matrix([[1, 0], [0, -2]])
    >>> ok, p = exact_stabilizability(A, sp.Matrix([[1], [0]]))  # the mode at -2 is lost
    >>> ok, p.as_expr()
    (True, s + 2)
    >>> exact_stabilizability(A, sp.Matrix([[0], [1]]))[0]  # the mode at +1 is lost
    False
    """
    A, B = sp.Matrix(A), sp.Matrix(B)
    if not (_is_rational_matrix(A) and _is_rational_matrix(B)):
        return _constant_stabilizability(A, B)
    n = A.shape[0]
    cols = [B]
    for _ in range(n - 1):
        cols.append(A * cols[-1])
    basis = sp.Matrix.hstack(*cols).columnspace()
    s = sp.Symbol("s")
    if len(basis) == n:
        return True, sp.Poly(1, s)
    T = sp.Matrix.hstack(*basis) if basis else sp.zeros(n, 0)
    for k in range(n):
        trial = sp.Matrix.hstack(T, sp.eye(n)[:, k])
        if trial.rank() > T.shape[1]:
            T = trial
    r = len(basis)
    block = (T.inv() * A * T)[r:, r:]
    p = block.charpoly(s)
    return is_hurwitz_polynomial(p), p
