r"""A local, scale-invariant PBH test at one state: the confirmation every refutation needs.

The rank tests of :mod:`~vehicle_workbench.proofs.controllability._pbh` measure the PBH
gap against a :class:`~vehicle_workbench.proofs.controllability._pbh.Scaling` of the
whole box.  That is the right yardstick for *finding* a state where a mode is lost (a
column of :math:`B` that vanishes at the state must look small), but not for
*confirming* it: where :math:`A(x)` is large somewhere else in the box (a stiff spring
:math:`e^{30x_1}`, a constant :math:`k = 10^{60}`), a healthy state looks rank deficient
against the box-wide scale.  Rank deficiency of :math:`[A - \lambda I,\ B]` is invariant
under :math:`A \to T^{-1}AT`, :math:`B \to T^{-1}BS` (diagonal :math:`T`, :math:`S`) and
:math:`(A, B) \to (cA, cB)`, so the confirmation uses only the state's own entries:

1. **Exact**, where the entries at the state are rational (a constant rational pair,
   a polynomial model at a float state): the Kalman decomposition over
   :math:`\mathbb{Q}` (:func:`~vehicle_workbench.proofs.controllability._pbh.exact_stabilizability`)
   decides it, whatever the scale.
2. Otherwise **numerically at** :data:`DPS` **digits**: an entry whose arb enclosure
   over the state's neighbourhood (each coordinate :math:`\pm 10^{-`:data:`STATE_DIGITS`
   :math:`}` times its box width: the precision a refuting state is given to) contains 0
   is 0; :math:`[A\ B]` is balanced by a diagonal similarity of powers of two (Osborne's
   iteration on the rows of :math:`[A\ B]` and the columns of :math:`A`) and each nonzero
   column of :math:`B` is scaled to the norm of the balanced :math:`A` (a zero column
   stays 0); then for every eigenvalue :math:`\lambda` of the balanced :math:`\hat A`
   the normalised gap

   .. math:: g(\lambda) = \frac{\sigma_n[\hat A - \lambda I,\ \hat B]}
             {\|\hat A\|_F + |\lambda| + \|\hat B\|_F}

   must be below :data:`LOCAL_TOL` for the mode to count as lost; it is *unstable* when
   :math:`\operatorname{Re}\lambda \ge -10^{-DPS/2}\rho(\hat A)` (:math:`\rho` the
   spectral radius; eigenvalues within :math:`10^{-DPS/5}\rho` are merged and tested at
   their mean, as a Jordan block scatters them).

A mode lost by the box-scaled test but not here is solver trouble, not a refutation.

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator
>>> x1, x2 = sp.symbols("x1 x2", real=True)
>>> stiff = PairEvaluator(sp.Matrix([[0, 1], [-sp.exp(30 * x1), 0]]), sp.Matrix([[0], [1]]),
...                       (x1, x2), [(-3, 3), (-5, 5)])
>>> local_pbh(stiff, [0.0, 0.0]).stabilizable           # healthy at its own scale
True
>>> lost = PairEvaluator(sp.Matrix([[1, 0], [0, -1]]), sp.Matrix([[0], [1]]),
...                      (x1, x2), [(-3, 3), (-5, 5)])
>>> check = local_pbh(lost, [0.0, 0.0])
>>> check.stabilizable, check.exact, check.how[-55:]
(False, True, 'uncontrollable part has characteristic polynomial s - 1')
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import flint
import mpmath
import sympy as sp

from vehicle_workbench.proofs.controllability._pbh import (
    DPS,
    cluster_means,
    eigenvalues,
    exact_stabilizability,
    stability_words,
)
from vehicle_workbench.proofs.intervals import RemovableQuotient, exact_ball

__all__ = ["LOCAL_TOL", "STATE_DIGITS", "LocalMode", "LocalPBH", "local_pbh", "balance"]

#: Normalised PBH gap below which a mode is lost at a state (relative to DPS digits).
LOCAL_TOL = mpmath.mpf(10) ** (-(3 * DPS // 5))
#: Digits (relative to the box width of each coordinate) a refuting state is given to.
STATE_DIGITS = DPS - 10


@dataclass(frozen=True)
class LocalMode:
    r"""An eigenvalue of the balanced :math:`\hat A` at a state and its normalised PBH gap.

    Attributes
    ----------
    eigenvalue : complex
        :math:`\lambda` (a similarity does not move it).
    gap : float
        :math:`\sigma_n[\hat A - \lambda I, \hat B]/(\|\hat A\|_F + |\lambda| + \|\hat B\|_F)`.
    controllable : bool
        ``gap >= LOCAL_TOL``.
    unstable : bool
        :math:`\operatorname{Re}\lambda \ge -10^{-DPS/2}\rho(\hat A)`.

    Examples
    --------
    >>> LocalMode(1 + 0j, 0.0, False, True).describe()
    'lambda = 1 (unstable, uncontrollable: normalised PBH gap 0)'
    """

    eigenvalue: complex
    gap: float
    controllable: bool
    unstable: bool

    def describe(self) -> str:
        """One line for a report.

        Returns
        -------
        str
            The eigenvalue, its stability and the normalised gap.
        """
        text, kind = stability_words(self.eigenvalue, self.unstable)
        return (
            f"lambda = {text} ({kind}, "
            f"{'controllable' if self.controllable else 'uncontrollable'}: "
            f"normalised PBH gap {self.gap:.2g})"
        )


@dataclass(frozen=True)
class LocalPBH:
    r"""The local verdict at one state: which modes are lost, exactly or at 50 digits.

    Attributes
    ----------
    controllable : bool
        No mode is lost.
    stabilizable : bool
        No mode with :math:`\operatorname{Re}\lambda \ge 0` is lost.
    exact : bool
        Decided over the rationals (a proof), not numerically.
    modes : tuple of LocalMode
        The modes of the numerical test (empty for an exact decision).
    how : str
        One sentence for a report.

    Examples
    --------
    >>> check = LocalPBH(True, True, False, (), "no mode lost")
    >>> check.lost(unstable_only=True) is None
    True
    """

    controllable: bool
    stabilizable: bool
    exact: bool
    modes: tuple[LocalMode, ...]
    how: str

    def lost(self, unstable_only: bool) -> LocalMode | None:
        """The lost mode of largest real part (unstable ones only, if asked), if any.

        Parameters
        ----------
        unstable_only : bool
            Only modes with :math:`\\operatorname{Re}\\lambda \\ge 0` count.

        Returns
        -------
        LocalMode or None
            None when no such mode is lost or the decision was exact.
        """
        lost = [
            md for md in self.modes if not md.controllable and (md.unstable or not unstable_only)
        ]
        return max(lost, key=lambda md: md.eigenvalue.real) if lost else None

    def refutes(self, unstable_only: bool) -> bool:
        """Whether the state is confirmed to lose a mode (an unstable one, if asked).

        Parameters
        ----------
        unstable_only : bool
            Stabilizability (True) rather than controllability (False).

        Returns
        -------
        bool
            ``not stabilizable`` or ``not controllable``.
        """
        return not (self.stabilizable if unstable_only else self.controllable)


def _rational(value) -> sp.Rational:
    if isinstance(value, mpmath.mpf):
        man, exp = value.man_exp
        return sp.Rational(int(man)) * sp.Rational(2) ** int(exp)
    return sp.Rational(value)


def _exact_at(A: sp.MatrixBase, B: sp.MatrixBase, symbols, point) -> tuple[bool, sp.Poly] | None:
    """exact_stabilizability of the pair at a rational point, or None (irrational entries)."""
    subs = {s: _rational(v) for s, v in zip(symbols, point, strict=True)}
    values = []
    for M in (A, B):
        M = sp.Matrix(M)
        # subs, not xreplace, where a removable quotient may sit at its root
        V = M.subs(subs) if M.has(RemovableQuotient) else M.xreplace(subs)
        if not all(sp.sympify(v).is_Rational for v in V):
            return None
        values.append(V)
    return exact_stabilizability(*values)


def _pow2(x: mpmath.mpf) -> mpmath.mpf:
    """The power of two nearest ``x > 0`` (exact scalings: no rounding is added)."""
    return mpmath.ldexp(1, int(mpmath.nint(mpmath.log(x, 2))))


def balance(
    A: mpmath.matrix, B: mpmath.matrix, sweeps: int = 64
) -> tuple[mpmath.matrix, mpmath.matrix]:
    r"""Balance :math:`[A\ B]` at one state: a diagonal similarity and input scaling.

    Osborne's iteration with powers of two: state :math:`i` is scaled so that the
    off-diagonal 2-norm of row :math:`i` of :math:`[A\ B]` matches that of column
    :math:`i` of :math:`A` (skipped where either is 0); each nonzero column of
    :math:`B` is scaled to :math:`\|\hat A\|_F` (to 1 when :math:`\hat A = 0`); a zero
    column stays 0.  Repeated until nothing moves (at most ``sweeps`` times).  The
    result is :math:`(T^{-1}AT,\ T^{-1}BS)`, so every PBH rank is unchanged.

    Parameters
    ----------
    A : mpmath.matrix
        ``n x n``.
    B : mpmath.matrix
        ``n x m``.
    sweeps : int
        The most passes over the states.

    Returns
    -------
    tuple of mpmath.matrix
        The balanced :math:`(\hat A, \hat B)`.

    Examples
    --------
    >>> import mpmath
    >>> Ah, Bh = balance(mpmath.matrix([[0, 1], [-2**100, 0]]), mpmath.matrix([[0], [1]]))
    >>> Ah[0, 1] == -Ah[1, 0] == 2**50, Bh[1, 0] == 2**50
    (True, True)
    """
    A, B = A.copy(), B.copy()
    n, m = A.rows, B.cols
    for _ in range(sweeps):
        moved = False
        for i in range(n):
            col = mpmath.sqrt(sum(abs(A[k, i]) ** 2 for k in range(n) if k != i))
            row = mpmath.sqrt(
                sum(abs(A[i, k]) ** 2 for k in range(n) if k != i)
                + sum(abs(B[i, j]) ** 2 for j in range(m))
            )
            if col == 0 or row == 0:
                continue
            f = _pow2(mpmath.sqrt(row / col))
            if f != 1 and (col * f) ** 2 + (row / f) ** 2 < mpmath.mpf("0.95") * (col**2 + row**2):
                for k in range(n):
                    A[k, i] *= f
                    A[i, k] /= f
                for j in range(m):
                    B[i, j] /= f
                moved = True
        size = mpmath.sqrt(sum(abs(v) ** 2 for v in A))
        target = size if size > 0 else mpmath.mpf(1)
        for j in range(m):
            norm = mpmath.sqrt(sum(abs(B[i, j]) ** 2 for i in range(n)))
            if norm == 0:
                continue
            if abs(mpmath.log(norm / target, 2)) > 1:  # more than a factor 2 off
                g = _pow2(target / norm)
                for i in range(n):
                    B[i, j] *= g
                moved = True
        if not moved:
            break
    return A, B


def _entries(at: Any, point: Sequence, widths: Sequence[float], dps: int) -> mpmath.matrix | None:
    """The matrix at ``point`` (midpoints at ``dps`` digits), with every entry whose
    enclosure over the state's neighbourhood contains 0 set to 0; None at a pole."""
    mids = at(point, dps=dps)
    if mids is None:
        return None
    with flint.ctx.workdps(dps):
        near = [
            flint.arb(exact_ball(v).mid(), flint.arb(10) ** (-STATE_DIGITS) * flint.arb(float(w)))
            for v, w in zip(point, widths, strict=True)
        ]
        balls = at.balls(near, dps)
    with mpmath.workdps(dps):
        out = mpmath.matrix(mids.rows, mids.cols)
        for i in range(mids.rows):
            for j in range(mids.cols):
                out[i, j] = 0 if balls[i][j].contains(0) else mids[i, j]
        return out


def local_pbh(
    pair: Any, point: Sequence, *, exact_point: bool = False, dps: int = DPS
) -> LocalPBH | None:
    r"""The local, scale-invariant PBH verdict of ``pair`` at ``point`` (module docstring).

    Parameters
    ----------
    pair : PairEvaluator
        The pair (:class:`~vehicle_workbench.proofs.controllability._mode_search.PairEvaluator`
        or a subclass): its sympy ``A``, ``B``, ``symbols``, 50-digit ``A_at``, ``B_at``
        and box widths ``scale`` are used.
    point : sequence of number
        The state (floats, decimal strings, ``mpmath.mpf``).
    exact_point : bool
        The state is meant exactly (a sample state), not as the 50-digit approximation
        of a singular state (a refined or bisected one).  Then the exact test is
        decisive whenever the entries are rational; otherwise (and for a pair that is
        not constant) only an exactly lost unstable mode is, and anything else falls
        through to the numerical test.
    dps : int
        Working precision of the numerical test, decimal digits.

    Returns
    -------
    LocalPBH or None
        None when A or B is not finite at the state.

    Examples
    --------
    A constant pair with :math:`k = 10^{60}`: controllable whatever the scale.

    >>> import sympy as sp
    >>> from vehicle_workbench.proofs.controllability._mode_search import PairEvaluator
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> pair = PairEvaluator(sp.Matrix([[0, 1], [-sp.Integer(10) ** 60, 0]]),
    ...                      sp.Matrix([[0], [1]]), (x1, x2), [(-3, 3), (-5, 5)])
    >>> local_pbh(pair, [0.0, 0.0], exact_point=True).how
    'exact over the rationals: every mode is controllable'
    """
    decided = _exact_at(pair.A, pair.B, pair.symbols, point)
    if decided is not None:
        ok, poly = decided
        # at an approximate state only a lost unstable mode is decisive: the exact pair
        # there is merely near the singular one the state approximates
        if not ok or exact_point or not (pair.A.free_symbols | pair.B.free_symbols):
            how = "exact over the rationals: " + (
                f"the uncontrollable part has characteristic polynomial {poly.as_expr()}"
                if poly.degree() > 0
                else "every mode is controllable"
            )
            return LocalPBH(poly.degree() == 0, ok, True, (), how)
    with mpmath.workdps(dps):
        A = _entries(pair.A_at, point, pair.scale, dps)
        B = _entries(pair.B_at, point, pair.scale, dps)
        if A is None or B is None:
            return None
        modes = _modes(*balance(A, B), dps)
    ctrl = all(md.controllable for md in modes)
    stab = all(md.controllable or not md.unstable for md in modes)
    worst = min(modes, key=lambda md: md.gap) if modes else None
    how = f"balanced PBH at {dps} digits: " + (
        worst.describe() if worst is not None else "no modes"
    )
    return LocalPBH(ctrl, stab, False, tuple(modes), how)


def _modes(A: mpmath.matrix, B: mpmath.matrix, dps: int) -> list[LocalMode]:
    n, m = A.rows, B.cols
    size_a = mpmath.sqrt(sum(abs(v) ** 2 for v in A))
    size_b = mpmath.sqrt(sum(abs(v) ** 2 for v in B))
    eig = eigenvalues(A)
    # relative to the spectral radius, not to the norm: a balanced A may still be far
    # from normal (a large coupling between two modes 1 and -1 must not merge them)
    radius = max([abs(e) for e in eig] + [mpmath.mpf(0)])
    tol = mpmath.mpf(10) ** (-(dps // 2)) * radius
    modes = []
    for ev in cluster_means(eig, mpmath.mpf(10) ** (-(dps // 5)) * radius):
        M = mpmath.matrix(n, n + m)
        for i in range(n):
            for j in range(n):
                M[i, j] = A[i, j] - (ev if i == j else 0)
            for j in range(m):
                M[i, n + j] = B[i, j]
        denominator = size_a + abs(ev) + size_b
        if denominator == 0:
            gap = mpmath.mpf(0)
        else:
            complex_ = isinstance(ev, mpmath.mpc) and mpmath.im(ev) != 0
            s = (mpmath.svd_c if complex_ else mpmath.svd_r)(
                M if complex_ else _real(M), compute_uv=False
            )
            s = sorted((abs(s[i]) for i in range(len(s))), reverse=True)
            gap = s[n - 1] / denominator
        modes.append(LocalMode(complex(ev), float(gap), gap >= LOCAL_TOL, mpmath.re(ev) >= -tol))
    return modes


def _real(M: mpmath.matrix) -> mpmath.matrix:
    out = mpmath.matrix(M.rows, M.cols)
    for i in range(M.rows):
        for j in range(M.cols):
            out[i, j] = mpmath.re(M[i, j])
    return out
