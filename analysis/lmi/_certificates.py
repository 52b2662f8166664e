r"""LMI certificates with cvxpy: common Lyapunov functions, stabilizability margins,
invariant-ellipsoid peak bounds.

Solver: Clarabel, the interior-point conic solver cvxpy installs by default and the
only installed one that handles semidefinite cones to high accuracy (SCS, also
installed, is a first-order method whose ~1e-4 residuals are too loose to bisect a
decay rate on); SCS is the fallback when Clarabel fails.  A solver verdict is *numerical
evidence*, not a proof: every feasible answer is re-checked here with numpy eigenvalues
of the returned matrices, and the margin of that check is reported.  Warm starts are
off: cvxpy's default warm start of a re-solved DPP problem made Clarabel's answers
depend on the order of the solves (a feasible margin LMI came back "infeasible" after
a few hundred earlier solves).

The stabilizability margin has a second, Riccati form (:func:`riccati_margin`, about
10 ms a point) used to bracket the LMI bisection and to draw dense maps, each value
then certified by one LMI solve (:func:`certify_margin`).

Examples
--------
>>> import numpy as np
>>> res = peak_bound(np.array([[-2.0]]), np.array([[3.0]]), np.array([[1.0]]), 0.5)
>>> round(res.bound, 4)   # exact value b w / a = 0.75
0.75
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import TypeVar

import numpy as np

__all__ = [
    "LMIResult",
    "common_lyapunov",
    "convex_combination_witness",
    "stabilizability_margin",
    "riccati_margin",
    "certify_margin",
    "PeakBound",
    "peak_bound",
    "solvers",
]

_SOLVERS: tuple[str, ...] = ("CLARABEL", "SCS")


@contextlib.contextmanager
def solvers(names: Sequence[str]) -> Iterator[None]:
    """Use only the cvxpy solvers ``names``, in order, inside the ``with`` block.

    The default is CLARABEL, then SCS where CLARABEL fails; the benchmarks time SCS
    alone against it.

    Parameters
    ----------
    names : sequence of str
        cvxpy solver names, tried in this order.

    Yields
    ------
    None
        The previous solvers are back when the block ends.

    Examples
    --------
    >>> import numpy as np
    >>> with solvers(("SCS",)):
    ...     result = common_lyapunov([np.diag([-1.0, -2.0])], iters=4)
    >>> result.status
    'feasible'
    >>> from vehicle_workbench.analysis.lmi import _certificates
    >>> _certificates._SOLVERS          # the default again after the block
    ('CLARABEL', 'SCS')
    """
    global _SOLVERS
    old = _SOLVERS
    _SOLVERS = tuple(names)
    try:
        yield
    finally:
        _SOLVERS = old


@dataclass(frozen=True)
class LMIResult:
    """Outcome of an LMI certificate search over a decay rate α.

    Returned by :func:`common_lyapunov`, :func:`stabilizability_margin` and
    :func:`certify_margin`.

    Attributes
    ----------
    status : str
        ``"feasible"`` (a certificate P was found and re-checked), ``"infeasible"``
        (the LMI is infeasible even at the lowest α tried), or ``"solver_failed"``.
    alpha : float or None
        The largest α for which a re-checked certificate exists (``None`` if none).
    P : numpy.ndarray or None
        That certificate.
    condition : float or None
        Condition number of P.
    check_margin : float or None
        Largest eigenvalue of the constraint matrix at P (≤ 0 up to tolerance means
        the certificate holds in floating point).
    detail : str
        What the solver said.

    Examples
    --------
    >>> import numpy as np
    >>> res = certify_margin(np.array([[1.0]]), np.array([[2.0]]), 0.5)
    >>> res.status, bool(res.alpha >= 0.5), res.P.shape
    ('feasible', True, (1, 1))
    """

    status: str
    alpha: float | None
    P: np.ndarray | None
    condition: float | None
    check_margin: float | None
    detail: str


def _solve(problem) -> str:
    import cvxpy as cp

    last = "no solver ran"
    for solver in _SOLVERS:
        try:
            with warnings.catch_warnings():
                # "solution may be inaccurate": the answer is re-checked by the caller
                warnings.filterwarnings("ignore", message="Solution may be inaccurate")
                problem.solve(solver=solver, warm_start=False)
        except cp.error.SolverError as exc:
            last = f"{solver}: {exc}"
            continue
        if problem.status in (
            cp.OPTIMAL,
            cp.OPTIMAL_INACCURATE,
            cp.INFEASIBLE,
            cp.INFEASIBLE_INACCURATE,
        ):
            return problem.status
        last = f"{solver}: {problem.status}"
    return f"failed ({last})"


def _sym(M):
    return (M + M.T) / 2


_Cert = TypeVar("_Cert")


def _bisect(
    feasible: Callable[[float], _Cert | None], lo: float, hi: float, iters: int
) -> tuple[float | None, _Cert | None]:
    """Largest α in [lo, hi] with ``feasible(α)`` returning a certificate (or None)."""
    best = feasible(lo)
    if best is None:
        return None, None
    best_alpha = lo
    top = feasible(hi)
    if top is not None:
        return hi, top
    for _ in range(iters):
        mid = (best_alpha + hi) / 2
        cert = feasible(mid)
        if cert is not None:
            best_alpha, best = mid, cert
        else:
            hi = mid
    return best_alpha, best


def _accept(status: str, failures: list[str]) -> bool:
    import cvxpy as cp

    if status.startswith("failed"):
        failures.append(status)
        return False
    return status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE)


def common_lyapunov(
    matrices: Sequence[np.ndarray], iters: int = 30, tol: float = 1e-7
) -> LMIResult:
    r"""Common quadratic Lyapunov function with the largest common decay rate.

    Finds :math:`P \succeq I` with :math:`A_i^T P + P A_i \preceq -2\alpha P` for every
    :math:`A_i`, maximising α by bisection (for fixed α the constraints are LMIs in P;
    :math:`P \succeq I` fixes the scale).  Then :math:`V = x^T P x` decays at least at
    rate α along every :math:`\dot x = A_i x` and every switching among them.  The
    problem is compiled once with α as a cvxpy parameter (DPP) and re-solved.

    Parameters
    ----------
    matrices : sequence of numpy.ndarray
        The family :math:`A_i`, all ``n x n``.
    iters : int
        Bisection steps on α over :math:`[0, \min_i(-\max\operatorname{Re}\lambda(A_i))]`.
    tol : float
        Strictness of the decay LMIs: :math:`\preceq -\mathrm{tol}\,I`.

    Returns
    -------
    LMIResult
        ``feasible`` with α and P, or ``infeasible`` (also at once when some
        :math:`A_i` is not Hurwitz), or ``solver_failed``.

    Examples
    --------
    >>> import numpy as np
    >>> res = common_lyapunov([np.array([[-1.0]]), np.array([[-3.0]])], iters=10)
    >>> res.status, round(float(res.alpha), 2)
    ('feasible', 1.0)
    >>> A1, A2 = np.array([[-1.0, 10.0], [0.0, -1.0]]), np.array([[-1.0, 0.0], [10.0, -1.0]])
    >>> common_lyapunov([A1, A2], iters=5).status
    'infeasible'
    """
    import cvxpy as cp

    mats = [np.asarray(A, dtype=float) for A in matrices]
    n = mats[0].shape[0]
    spectral = min(-np.linalg.eigvals(A).real.max() for A in mats)
    if spectral <= 0:
        return LMIResult(
            "infeasible",
            None,
            None,
            None,
            None,
            "a matrix of the family is not Hurwitz: no common decay",
        )
    lo, hi = 0.0, spectral  # alpha = 0 with the strict tolerance: V merely decreases
    failures: list[str] = []
    P = cp.Variable((n, n), symmetric=True)
    alpha_p = cp.Parameter()
    cons = [P >> np.eye(n)]
    cons += [_sym(A.T @ P + P @ A + 2 * alpha_p * P) << -tol * np.eye(n) for A in mats]
    prob = cp.Problem(cp.Minimize(0), cons)

    def feasible(alpha: float) -> tuple[np.ndarray, float] | None:
        alpha_p.value = alpha
        if not _accept(_solve(prob), failures):
            return None
        Pv = _sym(P.value)
        margin = max(
            np.linalg.eigvalsh(_sym(A.T @ Pv + Pv @ A + 2 * alpha * Pv)).max() for A in mats
        )
        if np.linalg.eigvalsh(Pv).min() <= 0 or margin > 1e-6 * np.abs(Pv).max():
            return None  # the solver's answer does not survive the re-check
        return Pv, margin

    alpha, cert = _bisect(feasible, lo, hi, iters)
    if alpha is None:
        status = "solver_failed" if failures else "infeasible"
        return LMIResult(
            status,
            None,
            None,
            None,
            None,
            "; ".join(failures) or "no P >= I with A_i'P + P A_i < 0 for all i",
        )
    assert cert is not None  # _bisect pairs a found alpha with its certificate
    Pv, margin = cert
    return LMIResult(
        "feasible",
        alpha,
        Pv,
        float(np.linalg.cond(Pv)),
        float(margin),
        f"{len(mats)} matrices of size {n}; bisection on alpha in [{lo:.3g}, {hi:.3g}]",
    )


def convex_combination_witness(
    matrices: Sequence[np.ndarray], thetas: int = 19
) -> tuple[float, int, int, float]:
    r"""Search for an unstable convex combination :math:`\theta A_i + (1-\theta)A_j`.

    If a common P exists, :math:`A_i^TP + PA_i \prec 0` for all i makes every convex
    combination Hurwitz; one unstable combination therefore *proves* that no common
    quadratic Lyapunov function exists (up to the floating-point eigenvalue, whose
    value is returned so its margin can be judged).

    Parameters
    ----------
    matrices : sequence of numpy.ndarray
        The family :math:`A_i`, all ``n x n``; every pair :math:`i < j` is tried.
    thetas : int
        Interior grid points :math:`\theta \in (0, 1)`, equally spaced.

    Returns
    -------
    tuple of (float, int, int, float)
        ``(worst, i, j, theta)``: the largest real part of an eigenvalue found and
        the combination where it is (``worst > 0``: an unstable combination).

    Examples
    --------
    >>> import numpy as np
    >>> A1, A2 = np.array([[-1.0, 10.0], [0.0, -1.0]]), np.array([[-1.0, 0.0], [10.0, -1.0]])
    >>> worst, i, j, theta = convex_combination_witness([A1, A2])
    >>> round(worst, 6), i, j, theta
    (4.0, 0, 1, 0.5)
    """
    mats = np.asarray(matrices, dtype=float)
    i, j = np.triu_indices(len(mats), k=1)
    best = (-np.inf, -1, -1, 0.0)
    for theta in np.linspace(0, 1, thetas + 2)[1:-1]:
        combo = theta * mats[i] + (1 - theta) * mats[j]
        worst = np.linalg.eigvals(combo).real.max(axis=1)
        k = int(np.argmax(worst))
        if worst[k] > best[0]:
            best = (float(worst[k]), int(i[k]), int(j[k]), float(theta))
    return best


@lru_cache(maxsize=8)
def _margin_problem(n: int):
    r"""The margin LMI at fixed α as a slack maximisation, compiled once per size.

    maximise t subject to :math:`P \succeq I`, :math:`A_\alpha P + PA_\alpha^T - BB^T
    \preceq -tI`, t ≤ 1.  It is always strictly feasible (t free below), which suits an
    interior-point solver far better than the bare feasibility problem near the
    boundary; the LMI at α holds iff t* ≥ 0.  A, BBᵀ and α are cvxpy parameters (DPP).
    """
    import cvxpy as cp

    P = cp.Variable((n, n), symmetric=True)
    t = cp.Variable()
    A = cp.Parameter((n, n))
    BBt = cp.Parameter((n, n), symmetric=True)
    alpha = cp.Parameter()
    cons = [P >> np.eye(n), _sym(A @ P + P @ A.T - BBt + 2 * alpha * P) << -t * np.eye(n), t <= 1]
    return cp.Problem(cp.Maximize(t), cons), P, A, BBt, alpha


def _certified(
    A: np.ndarray, BBt: np.ndarray, alpha: float, P: np.ndarray
) -> tuple[float, np.ndarray, float] | None:
    r"""Re-check a margin certificate in floating point and return the α it proves.

    :math:`P_c = P/\lambda_{min}(P) \succeq I` and :math:`v = \lambda_{max}(A_\alpha P_c
    + P_cA_\alpha^T - BB^T)`.  Changing α by ε adds :math:`2\varepsilon P_c`, with
    :math:`I \preceq P_c \preceq \lambda_{max}(P_c) I`, so the certified value is
    :math:`\alpha - v/2` when v > 0 (solver slack absorbed) and
    :math:`\alpha + |v|/(2\lambda_{max}(P_c))` when v ≤ 0.
    Returns ``(certified alpha, P_c, v)``, or ``None`` if P is not positive definite.
    """
    eig = np.linalg.eigvalsh(P)
    if not np.all(np.isfinite(eig)) or eig[0] <= 0:
        return None
    Pc = P / eig[0]
    Aa = A + alpha * np.eye(A.shape[0])
    v = float(np.linalg.eigvalsh(_sym(Aa @ Pc + Pc @ Aa.T - BBt)).max())
    certified = alpha - v / 2 if v > 0 else alpha - v / (2 * eig[-1] / eig[0])
    return certified, Pc, v


def _margin_at(
    A: np.ndarray, BBt: np.ndarray, alpha: float, failures: list[str]
) -> tuple[float, np.ndarray, float] | None:
    """Solve the slack LMI at α and re-check it; ``None`` if no usable certificate."""
    prob, P, A_p, BBt_p, alpha_p = _margin_problem(A.shape[0])
    A_p.value, BBt_p.value, alpha_p.value = A, BBt, alpha
    if not _accept(_solve(prob), failures) or P.value is None:
        return None
    return _certified(A, BBt, alpha, _sym(P.value))


def riccati_margin(
    A: np.ndarray, B: np.ndarray, xtol: float = 1e-12, hint: float | None = None
) -> float:
    r"""The margin α* of :func:`stabilizability_margin` through a Riccati equation.

    With :math:`Y = P^{-1}` the LMI :math:`A_\alpha P + PA_\alpha^T \preceq BB^T`,
    :math:`A_\alpha = A + \alpha I`, becomes :math:`A_\alpha^TY + YA_\alpha \preceq
    YBB^TY`.  Its smallest solution is the stabilizing solution :math:`Y_0(\alpha)
    \succeq 0` of :math:`A_\alpha^TY + YA_\alpha - YBB^TY = 0` (on the antistable part of
    :math:`A_\alpha` every feasible P lies below the Lyapunov solution
    :math:`Y_0^{-1}`, on the stable part P is free), so :math:`P \succeq I` is
    attainable iff :math:`\lambda_{max}(Y_0(\alpha)) \le 1`, and

    .. math:: \alpha^* = \sup\{\alpha : \lambda_{max}(Y_0(\alpha)) \le 1\},

    found by Brent's method on the nondecreasing :math:`\lambda_{max}(Y_0) - 1` (scipy's
    CARE with Q = 0).  Scalar check: :math:`\alpha^* = b^2/2 - a` for
    :math:`\dot x = ax + bu`.  A numerical value (about 1 ms per CARE), not a
    certificate: :func:`certify_margin` turns it into one with a single LMI solve, and
    the tests compare the two.  ``hint`` (e.g. the value at a neighbouring grid point)
    is tried first as a ±5 % bracket, which saves most of the bracketing solves.

    Parameters
    ----------
    A, B : numpy.ndarray
        The pair, ``n x n`` and ``n x m``.
    xtol : float
        Absolute tolerance of Brent's method (relative to ``max(1, |bracket end|)``).
    hint : float or None
        A guess of α* tried first as a ±5 % bracket.

    Returns
    -------
    float
        The margin α*.

    Raises
    ------
    ValueError
        If the margin exceeds 1e9 (a badly scaled B).

    Examples
    --------
    >>> import numpy as np
    >>> round(riccati_margin(np.array([[1.0]]), np.array([[2.0]])), 9)   # b^2/2 - a = 1
    1.0
    """
    from scipy.linalg import solve_continuous_are
    from scipy.optimize import brentq

    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, m = A.shape[0], B.shape[1]
    big = 1e12  # stands for "no stabilizing solution": an uncontrollable mode is unstable

    eig_re = np.linalg.eigvals(A).real
    scale = max(1.0, float(np.abs(eig_re).max()))

    def care(alpha):
        Aa = A + alpha * np.eye(n)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                Y = _sym(solve_continuous_are(Aa, B, np.zeros((n, n)), np.eye(m)))
        except (np.linalg.LinAlgError, ValueError):
            return None
        if not np.all(np.isfinite(Y)) or np.linalg.eigvals(Aa - B @ B.T @ Y).real.max() >= 0:
            return None
        return float(np.linalg.eigvalsh(Y).max() - 1.0)

    def excess(alpha):
        # the CARE has no solution when A + alpha I has an imaginary-axis eigenvalue;
        # Y0 is continuous there, so step off it (a failure further out means an
        # unstable uncontrollable mode: no P at all)
        if np.min(np.abs(eig_re + alpha)) < 1e-9 * scale:
            alpha += 1e-8 * scale
        value = care(alpha)
        return big if value is None else value

    if hint is not None and np.isfinite(hint):
        width = 0.05 * max(abs(hint), 1e-3)
        a, b = hint - width, hint + width
        fa, fb = excess(a), excess(b)
        if fa < 0 < fb:
            return float(brentq(excess, a, b, xtol=xtol * max(1.0, abs(a)), rtol=1e-12))
    lo = -eig_re.max() - 0.5 * scale  # A_alpha Hurwitz: Y0 = 0, excess -1
    step = 0.5 * scale
    hi = lo + 1.4142 * step  # an irrational-ish step keeps clear of the eigenvalues
    while excess(hi) < 0:
        lo, hi, step = hi, hi + 2.17 * step, 2.17 * step
        if hi > 1e9:
            raise ValueError("margin above 1e9: is B scaled sensibly?")
    return float(brentq(excess, lo, hi, xtol=xtol * max(1.0, abs(lo)), rtol=1e-12))


def certify_margin(A: np.ndarray, B: np.ndarray, alpha: float) -> LMIResult:
    r"""One LMI solve at α: a float-checked certificate that the margin is at least α.

    Solves the margin LMI of :func:`stabilizability_margin` at the given α (as a slack
    maximisation) and re-checks the answer in floating point: with
    :math:`P_c = P/\lambda_{min}(P) \succeq I` and
    :math:`v = \lambda_{max}(A_\alpha P_c + P_cA_\alpha^T - BB^T)`, the certified value
    is :math:`\alpha - v/2` for :math:`v > 0` and
    :math:`\alpha + |v|/(2\lambda_{max}(P_c))` otherwise.

    Parameters
    ----------
    A, B : numpy.ndarray
        The pair, ``n x n`` and ``n x m``.
    alpha : float
        The margin to certify (e.g. the value of :func:`riccati_margin`).

    Returns
    -------
    LMIResult
        ``feasible`` with the certified α (α itself up to the solver's slack), or
        ``infeasible`` / ``solver_failed``.

    Examples
    --------
    >>> import numpy as np
    >>> A, B = np.array([[1.0]]), np.array([[2.0]])   # margin b^2/2 - a = 1
    >>> certify_margin(A, B, 0.9).status, certify_margin(A, B, 1.5).status
    ('feasible', 'infeasible')
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    failures: list[str] = []
    cert = _margin_at(A, _sym(B @ B.T), alpha, failures)
    if cert is None:
        status = "solver_failed" if failures else "infeasible"
        return LMIResult(status, None, None, None, None, "; ".join(failures) or status)
    a, Pc, v = cert
    if a < alpha - 1e-6 * max(1.0, abs(alpha)):
        return LMIResult(
            "infeasible",
            a,
            Pc,
            float(np.linalg.cond(Pc)),
            v,
            f"the LMI at alpha = {alpha:.6g} fails (certified only {a:.6g})",
        )
    return LMIResult(
        "feasible", a, Pc, float(np.linalg.cond(Pc)), v, f"one LMI solve at alpha = {alpha:.6g}"
    )


def stabilizability_margin(A: np.ndarray, B: np.ndarray, iters: int = 12) -> LMIResult:
    r"""Stabilizability margin of (A, B).

    .. math:: \alpha^*(A, B) = \sup\{\alpha : \exists P \succeq I,\;
              A P + P A^T - B B^T \preceq -2\alpha P\}.

    With :math:`K = -\tfrac12 B^T P^{-1}`, :math:`A + BK` then has every eigenvalue with
    real part ≤ −α, so α* > 0 certifies stabilizability.  The normalisation
    :math:`P \succeq I` bounds the gain (:math:`\|K\| \le \|B\|/2`), which makes α*
    finite and continuous in (A, B): near an uncontrollable point it tends to the decay
    rate of the uncontrollable mode instead of jumping like a rank test.  It is not
    scale-invariant: pass the pair in meaningful units (scaled states, inputs in units
    of their budget).

    The bisection runs on the LMI (cvxpy, :func:`_margin_problem`), in a narrow bracket
    around the Riccati value of :func:`riccati_margin` (widened if the LMI disagrees).
    The reported α is the largest whose certificate survives the float re-check of
    :func:`_certified`; ``detail`` gives the Riccati value beside it.

    Parameters
    ----------
    A, B : numpy.ndarray
        The pair, ``n x n`` and ``n x m``.
    iters : int
        Bisection steps on α.

    Returns
    -------
    LMIResult
        ``feasible`` with α* and its certificate P, or ``infeasible`` /
        ``solver_failed``.

    Examples
    --------
    >>> import numpy as np
    >>> res = stabilizability_margin(np.array([[1.0]]), np.array([[2.0]]))
    >>> res.status, round(res.alpha, 4)   # scalar pair: b^2/2 - a = 1
    ('feasible', 1.0)
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    BBt = _sym(B @ B.T)
    failures: list[str] = []
    best: list = [None]  # (certified alpha, P, v) with the largest certified alpha

    def feasible(alpha):
        cert = _margin_at(A, BBt, alpha, failures)
        if cert is None:
            return None
        if best[0] is None or cert[0] > best[0][0]:
            best[0] = cert
        return cert if cert[0] >= alpha - 1e-9 * max(1.0, abs(alpha)) else None

    try:
        estimate = riccati_margin(A, B)
    except ValueError:
        estimate = None
    wide = -np.linalg.eigvals(A).real.max() - 1.0
    if estimate is not None:
        width = 0.02 * max(abs(estimate), 1e-3)
        lo, hi = estimate - width, estimate + width
    else:
        lo, hi = wide, wide + 2.0
    if feasible(lo) is None:  # the LMI disagrees with the Riccati bracket: go wide
        lo = wide
    step = max(hi - lo, 1.0)
    while feasible(hi) is not None and hi < 1e6:
        lo, hi, step = hi, hi + step, 2 * step
    _bisect(feasible, lo, hi, iters)
    if best[0] is None:
        status = "solver_failed" if failures else "infeasible"
        return LMIResult(status, None, None, None, None, "; ".join(failures) or "infeasible")
    alpha, Pv, v = best[0]
    ric = "none" if estimate is None else f"{estimate:.6g}"
    return LMIResult(
        "feasible",
        alpha,
        Pv,
        float(np.linalg.cond(Pv)),
        v,
        f"LMI bisection on alpha in [{lo:.6g}, {hi:.6g}]; Riccati value {ric}",
    )


@dataclass(frozen=True)
class PeakBound:
    r"""Invariant-ellipsoid bound on :math:`|Cx|` for every bounded input (:func:`peak_bound`).

    Attributes
    ----------
    status : str
        ``"feasible"``, ``"infeasible"`` (A not Hurwitz) or ``"solver_failed"``.
    bound : float or None
        Guaranteed :math:`\sup_t |Cx(t)|` from :math:`x(0) = 0` (or from inside the
        ellipsoid).
    alpha : float or None
        The S-procedure multiplier at the optimum.
    Q : numpy.ndarray or None
        The ellipsoid :math:`\{x : x^TQ^{-1}x \le 1\}`.
    detail : str
        How it was found.

    Examples
    --------
    >>> import numpy as np
    >>> res = peak_bound(np.array([[1.0]]), np.array([[1.0]]), np.array([[1.0]]), 1.0)
    >>> res.status, res.bound, res.detail
    ('infeasible', None, 'A is not Hurwitz: no bound')
    """

    status: str
    bound: float | None
    alpha: float | None
    Q: np.ndarray | None
    detail: str


def peak_bound(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, w_max: float, n_alpha: int = 40
) -> PeakBound:
    r"""Smallest invariant ellipsoid for :math:`\dot x = Ax + Bw`, :math:`|w| \le \bar w`.

    For a scalar input, :math:`\mathcal E = \{x : x^T Q^{-1} x \le 1\}` is invariant if for
    some α > 0

    .. math:: \begin{pmatrix} AQ + QA^T + \alpha Q & B \\ B^T & -\alpha/\bar w^2
              \end{pmatrix} \preceq 0 ,

    and then :math:`|Cx| \le \sqrt{C Q C^T}` on it.  For each α on a log grid over
    (0, 2·min(−Re λ(A))) the bound is minimised over Q (an SDP), and the grid is refined
    around the best α by golden-section search.  For a scalar system
    :math:`\dot x = -a x + b w` the optimum is α = a and the bound |b| w̄ / a, which is
    exact.

    Parameters
    ----------
    A : numpy.ndarray
        ``n x n``, Hurwitz.
    B : numpy.ndarray
        ``n x 1``: the input w is a scalar.
    C : numpy.ndarray
        ``1 x n``: the output bounded.
    w_max : float
        The input bound :math:`\bar w > 0`.
    n_alpha : int
        Points of the log grid of α.

    Returns
    -------
    PeakBound
        The bound, the optimal α and the ellipsoid.

    Raises
    ------
    ValueError
        If B has more than one column.

    Examples
    --------
    >>> import numpy as np
    >>> res = peak_bound(np.array([[-2.0]]), np.array([[3.0]]), np.array([[1.0]]), 0.5,
    ...                  n_alpha=8)
    >>> res.status, round(res.bound, 4), round(res.alpha, 3)   # b w / a = 0.75 at alpha = a
    ('feasible', 0.75, 2.0)
    """
    import cvxpy as cp
    from scipy.optimize import minimize_scalar

    A = np.atleast_2d(np.asarray(A, dtype=float))
    B = np.asarray(B, dtype=float).reshape(A.shape[0], -1)
    C = np.asarray(C, dtype=float).reshape(1, A.shape[0])
    if B.shape[1] != 1:
        raise ValueError("peak_bound handles a scalar input w")
    decay = -np.linalg.eigvals(A).real.max()
    if decay <= 0:
        return PeakBound("infeasible", None, None, None, "A is not Hurwitz: no bound")
    n = A.shape[0]

    def solve(alpha):
        Q = cp.Variable((n, n), symmetric=True)
        lmi = cp.bmat([[A @ Q + Q @ A.T + alpha * Q, B], [B.T, np.array([[-alpha / w_max**2]])]])
        prob = cp.Problem(cp.Minimize(C @ Q @ C.T), [_sym(lmi) << 0, Q >> 0])
        status = _solve(prob)
        if status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
            return float("inf"), None
        return float(np.sqrt(max(prob.value, 0.0))), _sym(Q.value)

    grid = np.geomspace(1e-3 * decay, 2 * decay * (1 - 1e-6), n_alpha)
    values = [solve(a)[0] for a in grid]
    k = int(np.argmin(values))
    if not np.isfinite(values[k]):
        return PeakBound("solver_failed", None, None, None, "no alpha gave a solution")
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    opt = minimize_scalar(
        lambda a: solve(a)[0], bounds=(lo, hi), method="bounded", options={"xatol": 1e-6 * decay}
    )
    alpha = float(opt.x) if opt.fun <= values[k] else float(grid[k])
    bound, Q = solve(alpha)
    return PeakBound(
        "feasible",
        bound,
        alpha,
        Q,
        f"alpha grid of {n_alpha} on (0, {2 * decay:.3g}) + golden section",
    )
