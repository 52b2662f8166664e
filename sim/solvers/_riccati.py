r"""The per-step Riccati solve of the SDRE, fast: Newton–Kleinman warm started.

At every controller tick the SDRE needs the stabilizing solution :math:`P \succeq 0` of

.. math:: A^TP + PA - PBR^{-1}B^TP + Q = 0 \qquad (A = A(e), B = B(e)),

and the gain :math:`K = R^{-1}B^TP`.  Between two 1 ms ticks :math:`A, B` move little,
so the previous :math:`P` is an excellent guess.  Newton–Kleinman (Kleinman 1968)
iterates, from a gain :math:`K_k`,

.. math:: (A - BK_k)^TP_{k+1} + P_{k+1}(A - BK_k) = -(Q + K_k^TRK_k), \qquad
          K_{k+1} = R^{-1}B^TP_{k+1},

one Lyapunov solve per iteration (:func:`lyap`), quadratically convergent when
:math:`A - BK_0` is Hurwitz.  :class:`NewtonKleinmanCare` starts from the linear
extrapolation :math:`2P_{k-1} - P_{k-2}` of the last two solutions (then, if needed,
from :math:`P_{k-1}`), stops when the Riccati residual (:func:`care_residual`) is below
``rtol`` and then *verifies* the answer: residual small and :math:`A - BK` Hurwitz
(:func:`~vehicle_workbench.sim.solvers._abscissa.hurwitz_abscissa`).
Whenever that fails (no convergence, a non-finite iterate, a non-stabilizing gain) it
falls back to a full CARE solve (:func:`care`: python-control's ``care`` with
slycot and, if that is not verified either, ``scipy.linalg.solve_continuous_are``, a
different algorithm); each fallback is counted and recorded.  If no solver gives a
verified solution, :class:`RiccatiFailure` is raised: the simulator stops with that
reason, it never continues on an unverified gain.  :func:`care` is also the CARE of
the SDC checker (``workbench check-sdc``).

Examples
--------
>>> import numpy as np
>>> A = np.array([[0.0, 1.0], [0.0, 0.0]]); B = np.array([[0.0], [1.0]])
>>> care = NewtonKleinmanCare(np.eye(2), np.eye(1))
>>> P = care.solve(A, B)                      # first call: a full solve
>>> P2 = care.solve(A + 1e-3, B)              # warm started
>>> care.stats.full_solves, care.stats.fallbacks, care.stats.nk_solves
(1, 0, 1)
>>> bool(care_residual(A + 1e-3, B, np.eye(2), np.eye(1), P2) <= care.rtol)
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import NamedTuple

import numpy as np
import scipy.linalg
from scipy.linalg import lapack

from vehicle_workbench.proofs.infra.errors import RiccatiFailure
from vehicle_workbench.sim.solvers._abscissa import hurwitz_abscissa

__all__ = [
    "lyap",
    "care_residual",
    "newton_kleinman",
    "care",
    "CareSolution",
    "RiccatiFailure",
    "CareStats",
    "NewtonKleinmanCare",
]


@cache
def _lyap_operator(n: int) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    r"""The symmetric Lyapunov operator as a linear function of :math:`A`.

    With the unknowns :math:`x_k = X_{i_kj_k}` (:math:`i_k \le j_k`), the upper triangle of
    :math:`A^TX + XA` is :math:`M(A)x`, and :math:`M` is linear in :math:`A`:
    ``M = (T @ A.ravel()).reshape(m, m)``.  T is built once per n from the unit matrices.
    """
    iu = np.triu_indices(n)
    m = len(iu[0])
    T = np.zeros((m, m, n * n))
    for r in range(n):
        for s in range(n):
            A = np.zeros((n, n))
            A[r, s] = 1.0
            for k, (i, j) in enumerate(zip(*iu)):
                E = np.zeros((n, n))
                E[i, j] = E[j, i] = 1.0
                T[:, k, r * n + s] = (A.T @ E + E @ A)[iu]
    return T.reshape(m * m, n * n), iu


#: Largest n solved by the dense system of the :math:`n(n+1)/2` unknowns in :func:`lyap`
#: (the braking and yaw simulators' sizes); beyond it, Bartels–Stewart.
LYAP_DENSE_MAX = 8


def _bartels_stewart(Ac: np.ndarray, C: np.ndarray) -> np.ndarray:
    """:func:`lyap` by Schur forms (``scipy.linalg.solve_continuous_lyapunov``), O(n^3)."""
    C = np.triu(C) + np.triu(C, 1).T
    with np.errstate(all="ignore"):
        X = scipy.linalg.solve_continuous_lyapunov(Ac.T, -C)
    if not np.all(np.isfinite(X)):
        raise np.linalg.LinAlgError("singular Lyapunov operator (Bartels-Stewart)")
    return 0.5 * (X + X.T)


def lyap(Ac: np.ndarray, C: np.ndarray) -> np.ndarray:
    r"""Solve :math:`A_c^TX + XA_c + C = 0` for symmetric :math:`X` (C symmetric).

    For ``n <= LYAP_DENSE_MAX`` the :math:`n(n+1)/2` unknowns of the upper triangle solve
    one dense linear system (LU with partial pivoting); fast for the n = 7, 8 of the
    SDRE.  Larger ``n`` go to Bartels–Stewart (real Schur forms,
    ``scipy.linalg.solve_continuous_lyapunov``): :math:`O(n^3)` time and :math:`O(n^2)`
    memory, where the dense system would take :math:`O(n^6)` and :math:`O(n^4)`.  The solution is
    unique iff no two eigenvalues of :math:`A_c` sum to zero.  For Hurwitz
    :math:`A_c` and :math:`C \succeq 0` it is
    :math:`X = \int_0^\infty e^{A_c^Tt} C e^{A_ct}\,dt \succeq 0` (Lyapunov's theorem);
    in Newton–Kleinman, :math:`A_c = A - BK_k` and :math:`C = Q + K_k^TRK_k`.

    Parameters
    ----------
    Ac : numpy.ndarray
        The ``n x n`` matrix :math:`A_c` (the closed loop).
    C : numpy.ndarray
        The symmetric ``n x n`` right-hand side (only its upper triangle is read).

    Returns
    -------
    numpy.ndarray
        The symmetric ``n x n`` solution :math:`X`.

    Raises
    ------
    numpy.linalg.LinAlgError
        When the Lyapunov operator is singular (two eigenvalues of :math:`A_c` sum to
        zero).

    Examples
    --------
    >>> import numpy as np
    >>> lyap(np.array([[-1.0]]), np.array([[2.0]]))      # -x - x + 2 = 0
    array([[1.]])
    >>> X = lyap(np.array([[-1.0, 2.0], [0.0, -3.0]]), np.eye(2))
    >>> bool(np.allclose(np.array([[-1.0, 0], [2, -3]]) @ X + X @ [[-1, 2], [0, -3]], -np.eye(2)))
    True
    >>> A = -np.eye(30) + np.diag(np.ones(29), 1)          # Bartels-Stewart
    >>> bool(np.allclose(A.T @ lyap(A, np.eye(30)) + lyap(A, np.eye(30)) @ A, -np.eye(30)))
    True
    """
    n = Ac.shape[0]
    if n > LYAP_DENSE_MAX:
        return _bartels_stewart(Ac, C)
    T, iu = _lyap_operator(n)
    m = len(iu[0])
    M = (T @ Ac.ravel()).reshape(m, m)
    _, _, x, info = lapack.dgesv(M, -C[iu])
    if info != 0:
        raise np.linalg.LinAlgError(f"singular Lyapunov operator (dgesv info {info})")
    X = np.empty((n, n))
    X[iu] = x
    X.T[iu] = x
    return X


def care_residual(A, B, Q, R, P, Rinv=None) -> float:
    r"""Relative Riccati residual of a candidate solution P.

    :math:`\|A^TP + PA - PBR^{-1}B^TP + Q\|_F` divided by
    :math:`2\|A^TP\|_F + \|PBR^{-1}B^TP\|_F + \|Q\|_F`, a backward-error measure.

    Parameters
    ----------
    A, B, Q, R : numpy.ndarray
        The Riccati data (n x n, n x m, n x n, m x m).
    P : numpy.ndarray
        The candidate solution (n x n).
    Rinv : numpy.ndarray or None
        :math:`R^{-1}` if already computed.

    Returns
    -------
    float
        The relative residual (``inf`` for a non-finite P).

    Examples
    --------
    >>> import numpy as np
    >>> A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    >>> P = np.array([[3 ** 0.5, 1.0], [1.0, 3 ** 0.5]])
    >>> Q, R = np.eye(2), np.eye(1)
    >>> care_residual(A, B, Q, R, P) < 1e-15, care_residual(A, B, Q, R, 2 * P) > 0.1
    (True, True)
    """
    if not np.all(np.isfinite(P)):
        return float("inf")
    Rinv = np.linalg.inv(R) if Rinv is None else Rinv
    AtP = A.T @ P
    PB = P @ B
    quad = PB @ Rinv @ PB.T
    res = AtP + AtP.T - quad + Q
    scale = 2 * _fro(AtP) + _fro(quad) + _fro(Q)
    if not scale > 0:  # P = 0 and Q = 0: the residual is 0 exactly, relative 0
        return 0.0 if not _fro(res) > 0 else float("inf")
    return float(_fro(res) / scale)


def _fro(M: np.ndarray) -> float:
    v = M.ravel()
    return math.sqrt(v @ v)


def newton_kleinman(
    A, B, Q, R, P0, rtol: float = 1e-10, max_iter: int = 8, Rinv=None
) -> tuple[np.ndarray | None, str, int, float]:
    r"""Newton–Kleinman iteration for the CARE from ``P0`` (its gain :math:`K_0 = R^{-1}B^TP_0`).

    Each iteration solves :math:`(A - BK_k)^TP_{k+1} + P_{k+1}(A - BK_k) = -(Q +
    K_k^TRK_k)` (:func:`lyap`) and sets :math:`K_{k+1} = R^{-1}B^TP_{k+1}`; it stops at
    the first :math:`P` whose :func:`care_residual` is at most ``rtol``, which is
    accepted only if :math:`A - BK` is Hurwitz
    (:func:`~vehicle_workbench.sim.solvers._abscissa.hurwitz_abscissa` < 0).

    Parameters
    ----------
    A, B, Q, R : numpy.ndarray
        The Riccati data (n x n, n x m, n x n, m x m).
    P0 : numpy.ndarray
        The starting guess (n x n, symmetric).
    rtol : float
        The residual at which to stop.
    max_iter : int
        The most Lyapunov solves.
    Rinv : numpy.ndarray or None
        :math:`R^{-1}` if already computed.

    Returns
    -------
    tuple
        ``(P, "", iterations, abscissa)`` when verified (``abscissa`` the largest real
        part of the eigenvalues of :math:`A - BK`), else ``(None, reason, iterations,
        nan)``.

    Examples
    --------
    >>> import numpy as np
    >>> A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    >>> P0 = np.array([[2.0, 1.0], [1.0, 2.0]])          # K0 = [1, 2] is stabilizing
    >>> P, why, it, top = newton_kleinman(A, B, np.eye(2), np.eye(1), P0)
    >>> why, it <= 8, bool(np.allclose(P, [[3 ** 0.5, 1], [1, 3 ** 0.5]])), round(top, 6)
    ('', True, True, -0.866025)
    >>> newton_kleinman(A, B, np.eye(2), np.eye(1), np.zeros((2, 2)))[1]  # K0 = 0: A not Hurwitz
    'Lyapunov solve failed at iteration 1: singular Lyapunov operator (dgesv info ...)'
    """
    Rinv = np.linalg.inv(R) if Rinv is None else Rinv
    K = Rinv @ B.T @ P0
    res = float("inf")
    for it in range(1, max_iter + 1):
        try:
            P = lyap(A - B @ K, Q + K.T @ R @ K)
        except np.linalg.LinAlgError as exc:
            why = " ".join(str(exc).split())  # one line: LAPACK's messages carry newlines
            return None, f"Lyapunov solve failed at iteration {it}: {why}", it, math.nan
        res = care_residual(A, B, Q, R, P, Rinv)
        K = Rinv @ B.T @ P
        if res <= rtol:
            closed = A - B @ K
            top = hurwitz_abscissa(closed)
            # Hurwitz beyond the eigenvalues' rounding (about eps * ||A - BK||): at an
            # exactly unstabilizable state one BLAS kernel's rounding gave a "verified"
            # P of norm 3e15 with abscissa -4e-21, where another's raised
            margin = HURWITZ_MARGIN * max(1.0, float(np.abs(closed).max()))
            if not top < -margin:
                return (
                    None,
                    f"converged in {it} but A - BK not Hurwitz beyond rounding "
                    f"(max Re {top:.3g}, margin {margin:.3g})",
                    it,
                    math.nan,
                )
            return P, "", it, top
        if not np.isfinite(res):
            return None, f"non-finite iterate at iteration {it}", it, math.nan
    return (
        None,
        f"no convergence in {max_iter} iterations (residual {res:.3g})",
        max_iter,
        math.nan,
    )


class CareSolution(NamedTuple):
    """A verified stabilizing CARE solution, as :func:`care` returns it.

    Attributes
    ----------
    P : numpy.ndarray
        The stabilizing solution (symmetric, positive semidefinite).
    solver : str
        The backend whose answer was verified (``"slycot"`` or ``"scipy"``).
    abscissa : float
        The largest real part of the eigenvalues of :math:`A - BR^{-1}B^TP` (< 0).

    Examples
    --------
    >>> import numpy as np
    >>> sol = care(np.array([[0.0]]), np.array([[1.0]]), np.eye(1), np.eye(1))
    >>> sol.P, sol.solver, sol.abscissa
    (array([[1.]]), 'slycot', -1.0)
    """

    P: np.ndarray
    solver: str
    abscissa: float


def _slycot(A, B, Q, R) -> np.ndarray:
    """python-control's ``care``: slycot ``sb02md``, Laub's Schur method."""
    import control  # loaded on the first full solve only

    return np.asarray(control.care(A, B, Q, R)[0])


def _scipy(A, B, Q, R) -> np.ndarray:
    """``scipy.linalg.solve_continuous_are``: balanced QZ on the Hamiltonian pencil."""
    return scipy.linalg.solve_continuous_are(A, B, Q, R)


#: A closed loop counts as Hurwitz when its abscissa is below -HURWITZ_MARGIN times its
#: largest entry: 10^4 times the eigenvalues' rounding, so no kernel's rounding decides.
HURWITZ_MARGIN = 1e-12

#: The backends :func:`care` tries, in this order (the name is reported).
_BACKENDS: dict[str, Callable[..., np.ndarray]] = {"slycot": _slycot, "scipy": _scipy}

#: Relative tolerance of the symmetry and semidefiniteness checks of :func:`care`.
_PSD_TOL = 1e-8


def _not_semidefinite(P: np.ndarray) -> str:
    r"""Why a (polished) P fails the symmetry or semidefiniteness check, else ``""``.

    Symmetric: :math:`\max|P - P^T| \le 10^{-8}\max|P|`; positive semidefinite:
    :math:`\lambda_{\min}(P) \ge -10^{-8}\max(\lambda_{\max}(P), 0)` (rounding
    can take an exact 0 eigenvalue slightly below 0).
    """
    size = float(np.abs(P).max())
    if not float(np.abs(P - P.T).max()) <= _PSD_TOL * size:
        return f"P not symmetric (max |P - P'| {np.abs(P - P.T).max():.3g})"
    eig = np.linalg.eigvalsh((P + P.T) / 2)
    if not eig[0] >= -_PSD_TOL * max(float(eig[-1]), 0.0):
        return f"P not positive semidefinite (min eigenvalue {eig[0]:.3g})"
    return ""


def care(A, B, Q, R, rtol: float = 1e-10, backends: Sequence[str] | None = None) -> CareSolution:
    r"""The stabilizing solution of the continuous algebraic Riccati equation, verified.

    Solves

    .. math:: A^TP + PA - PBR^{-1}B^TP + Q = 0

    for the :math:`P \succeq 0` with :math:`A - BR^{-1}B^TP` Hurwitz, trying the
    backends in order: python-control's ``care`` (slycot ``sb02md``, Laub's Schur
    method), then ``scipy.linalg.solve_continuous_are`` (balanced QZ, a different
    algorithm).  A backend's answer is symmetrised and polished by at most 4
    Newton–Kleinman iterations (:func:`newton_kleinman`; a Schur-method solution of a
    badly scaled Q, 1e-5 ... 1e6, has a residual near 1e-8), and accepted only when
    *verified*: relative residual (:func:`care_residual`) at most ``rtol``, P symmetric
    and positive semidefinite, and the closed loop Hurwitz
    (:func:`~vehicle_workbench.sim.solvers._abscissa.hurwitz_abscissa` < 0).  A backend
    that raises or whose answer fails is a reason to try the next one.

    Parameters
    ----------
    A : numpy.ndarray
        The n x n state matrix.
    B : numpy.ndarray
        The n x m input matrix.
    Q : numpy.ndarray
        The n x n state weight (symmetric positive semidefinite).
    R : numpy.ndarray
        The m x m input weight (symmetric positive definite).
    rtol : float
        The largest accepted relative residual.
    backends : sequence of str or None
        The backends to try, in order (``"slycot"``, ``"scipy"``); None: both, slycot
        first.  The other order measures how much an answer depends on the algorithm.

    Returns
    -------
    CareSolution
        ``(P, solver, abscissa)``: the solution, the backend that gave it and the
        closed-loop abscissa.

    Raises
    ------
    RiccatiFailure
        When no backend gives a verified solution; the message names what each gave.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[0.0, 1.0], [0.0, 0.0]]); B = np.array([[0.0], [1.0]])
    >>> P, solver, abscissa = care(A, B, np.eye(2), np.eye(1))
    >>> bool(np.allclose(P, [[3 ** 0.5, 1], [1, 3 ** 0.5]])), solver, round(abscissa, 6)
    (True, 'slycot', -0.866025)
    >>> care(np.eye(2), np.zeros((2, 1)), np.eye(2), np.eye(1))   # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.RiccatiFailure: slycot: ...; scipy: ...
    """
    reasons = []
    for name in _BACKENDS if backends is None else backends:
        backend = _BACKENDS[name]
        try:
            P0 = np.asarray(backend(A, B, Q, R), dtype=float)
            if P0.shape != np.shape(A):
                raise ValueError(f"P of shape {P0.shape}, not {np.shape(A)}")
        except Exception as exc:  # any solver error is a reason to try the next one
            reasons.append(f"{name}: {type(exc).__name__}: " + " ".join(str(exc).split()))
            continue
        # an overflow in polishing a bad P0 is caught by the verification, not raised
        with np.errstate(all="ignore"):
            P, why, _, top = newton_kleinman(A, B, Q, R, (P0 + P0.T) / 2, rtol, max_iter=4)
            if P is not None:
                why = _not_semidefinite(P)
                if not why:
                    return CareSolution(P, name, top)
            residual = care_residual(A, B, Q, R, P0)
        reasons.append(f"{name} (residual {residual:.3g}), polished: {why}")
    raise RiccatiFailure("; ".join(reasons))


@dataclass
class CareStats:
    """What the solver did over a run.

    Each step is answered either by NK or by a full solve, so ``full_solves +
    nk_solves`` counts the steps, and ``full_solves == 1 + fallbacks`` unless the solver
    was :meth:`~NewtonKleinmanCare.reset`; a rising ``fallbacks`` means the warm start
    stops working (the pair moves fast, or :math:`A - BK` is losing stability).

    Attributes
    ----------
    full_solves : int
        Full CARE solves (the first step, and every fallback).
    nk_solves : int
        Steps answered by warm-started Newton–Kleinman.
    iterations : int
        Lyapunov solves spent by Newton (verified or not).
    max_iterations : int
        The most any one NK step needed.
    fallbacks : int
        Steps where NK was not verified and a full solve answered instead.
    fallback_log : list of (int, str)
        ``(step, reason)`` of each fallback (the simulator adds the time).
    solvers : dict of str to int
        How often each full solver answered (``scipy``, ``slycot``).

    Examples
    --------
    >>> import numpy as np
    >>> care = NewtonKleinmanCare(np.eye(1), np.eye(1))
    >>> P = care.solve(np.array([[1.0]]), np.array([[1.0]]))   # P = 1 + sqrt(2)
    >>> P = care.solve(np.array([[1.001]]), np.array([[1.0]]))
    >>> s = care.stats
    >>> s.full_solves, s.nk_solves, s.fallbacks, s.fallback_log
    (1, 1, 0, [])
    >>> CareStats()
    CareStats(full_solves=0, nk_solves=0, iterations=0, max_iterations=0, fallbacks=0,
              fallback_log=[], solvers={})
    """

    full_solves: int = 0
    nk_solves: int = 0
    iterations: int = 0
    max_iterations: int = 0
    fallbacks: int = 0
    fallback_log: list[tuple[int, str]] = field(default_factory=list)
    solvers: dict[str, int] = field(default_factory=dict)


class NewtonKleinmanCare:
    r"""Warm-started Newton–Kleinman CARE solver with a verified fallback.

    Parameters
    ----------
    Q, R : numpy.ndarray
        The weights (Q symmetric positive semidefinite, R positive definite).
    rtol : float
        Accept a P when :func:`care_residual` is at most ``rtol`` and A - BK is Hurwitz.
    max_iter : int
        Newton iterations before falling back to a full solve (:func:`care`).
    backends : sequence of str or None
        The full solve's backends in order (:func:`care`; None: slycot, then scipy).

    Notes
    -----
    ``solve`` is stateful: it starts from the P of the previous call (``reset`` forgets
    it).  The answer of every call is verified the same way, whichever solver gave it.

    Examples
    --------
    >>> import numpy as np
    >>> solver = NewtonKleinmanCare(np.eye(2), np.eye(1))
    >>> A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    >>> P = solver.solve(A, B)                          # a full solve (care)
    >>> P = solver.solve(A + 1e-3, B)                   # warm-started Newton
    >>> solver.stats.solvers, solver.stats.nk_solves, bool(solver.abscissa < 0)
    ({'slycot': 1}, 1, True)
    """

    def __init__(
        self, Q, R, rtol: float = 1e-10, max_iter: int = 8, backends: Sequence[str] | None = None
    ):
        self.backends = None if backends is None else tuple(backends)
        self.Q = np.asarray(Q, dtype=float)
        self.R = np.asarray(R, dtype=float)
        self.Rinv = np.linalg.inv(self.R)
        self.rtol = rtol
        self.max_iter = max_iter
        self.P: np.ndarray | None = None
        self._P_before: np.ndarray | None = None
        #: largest real part of the eigenvalues of A - BK at the last solution
        self.abscissa = math.nan
        self.stats = CareStats()
        self._step = 0

    def reset(self) -> None:
        """Forget the warm start (the next call is a full solve)."""
        self.P = None
        self._P_before = None

    def solve(self, A, B) -> np.ndarray:
        """The verified stabilizing solution at ``(A, B)``; see the class docstring.

        Newton starts from the linear extrapolation :math:`2P_{k-1} - P_{k-2}` of the last
        two solutions (one iteration usually suffices at 1 kHz), and from
        :math:`P_{k-1}` itself if that is not verified, before a full solve.

        Raises
        ------
        RiccatiFailure
            When neither NK nor a full solve is verified.
        """
        self._step += 1
        if self.P is not None:
            starts = [self.P] if self._P_before is None else [2 * self.P - self._P_before, self.P]
            why = []
            for P0 in starts:
                P, reason, it, top = newton_kleinman(
                    A, B, self.Q, self.R, P0, self.rtol, self.max_iter, self.Rinv
                )
                self.stats.iterations += it
                if P is not None:
                    self.stats.max_iterations = max(self.stats.max_iterations, it)
                    self.stats.nk_solves += 1
                    self._P_before, self.P = self.P, P
                    self.abscissa = top
                    return P
                why.append(reason)
            self.stats.fallbacks += 1
            self.stats.fallback_log.append((self._step - 1, "; ".join(why)))
        P, name, self.abscissa = care(A, B, self.Q, self.R, rtol=self.rtol, backends=self.backends)
        self.stats.full_solves += 1
        self.stats.solvers[name] = self.stats.solvers.get(name, 0) + 1
        self._P_before, self.P = None, P
        return P
