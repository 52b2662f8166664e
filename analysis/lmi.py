r"""LMI certificates with cvxpy: common Lyapunov functions, stabilizability margins,
invariant-ellipsoid peak bounds.

Solver: Clarabel, the interior-point conic solver cvxpy installs by default and the
only installed one that handles semidefinite cones to high accuracy (SCS, also
installed, is a first-order method whose ~1e-4 residuals are too loose to bisect a
decay rate on); SCS is the fallback when Clarabel fails.  A solver verdict is *numerical
evidence*, not a proof: every feasible answer is re-checked here with numpy eigenvalues
of the returned matrices, and the margin of that check is reported.

Examples
--------
>>> import numpy as np
>>> res = peak_bound(np.array([[-2.0]]), np.array([[3.0]]), np.array([[1.0]]), 0.5)
>>> round(res.bound, 4)   # exact value b w / a = 0.75
0.75
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import numpy as np

__all__ = ["LMIResult", "common_lyapunov", "convex_combination_witness",
           "stabilizability_margin", "PeakBound", "peak_bound"]

_SOLVERS = ("CLARABEL", "SCS")


@dataclass(frozen=True)
class LMIResult:
    """Outcome of a bisection over a decay rate α.

    Attributes
    ----------
    status :
        ``"feasible"`` (a certificate P was found and re-checked), ``"infeasible"``
        (the LMI is infeasible even at the lowest α tried), or ``"solver_failed"``.
    alpha :
        The largest α for which a re-checked certificate exists (``None`` if none).
    P :
        That certificate.
    condition :
        Condition number of P.
    check_margin :
        Largest eigenvalue of the constraint matrix at P (≤ 0 up to tolerance means
        the certificate holds in floating point).
    detail :
        What the solver said.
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
                problem.solve(solver=solver)
        except cp.error.SolverError as exc:
            last = f"{solver}: {exc}"
            continue
        if problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE, cp.INFEASIBLE,
                              cp.INFEASIBLE_INACCURATE):
            return problem.status
        last = f"{solver}: {problem.status}"
    return f"failed ({last})"


def _sym(M):
    return (M + M.T) / 2


def _bisect(feasible, lo: float, hi: float, iters: int) -> tuple[float | None, object]:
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


def common_lyapunov(matrices: Sequence[np.ndarray], iters: int = 30,
                    tol: float = 1e-7) -> LMIResult:
    r"""Common quadratic Lyapunov function with the largest common decay rate.

    Finds :math:`P \succeq I` with :math:`A_i^T P + P A_i \preceq -2\alpha P` for every
    :math:`A_i`, maximising α by bisection (for fixed α the constraints are LMIs in P;
    :math:`P \succeq I` fixes the scale).  Then :math:`V = x^T P x` decays at least at
    rate α along every :math:`\dot x = A_i x` and every switching among them.  The
    problem is compiled once with α as a cvxpy parameter (DPP) and re-solved.
    """
    import cvxpy as cp

    mats = [np.asarray(A, dtype=float) for A in matrices]
    n = mats[0].shape[0]
    spectral = min(-np.linalg.eigvals(A).real.max() for A in mats)
    if spectral <= 0:
        return LMIResult("infeasible", None, None, None, None,
                         "a matrix of the family is not Hurwitz: no common decay")
    lo, hi = 0.0, spectral  # alpha = 0 with the strict tolerance: V merely decreases
    failures: list[str] = []
    P = cp.Variable((n, n), symmetric=True)
    alpha_p = cp.Parameter()
    cons = [P >> np.eye(n)]
    cons += [_sym(A.T @ P + P @ A + 2 * alpha_p * P) << -tol * np.eye(n) for A in mats]
    prob = cp.Problem(cp.Minimize(0), cons)

    def feasible(alpha):
        alpha_p.value = alpha
        if not _accept(_solve(prob), failures):
            return None
        Pv = _sym(P.value)
        margin = max(np.linalg.eigvalsh(_sym(A.T @ Pv + Pv @ A + 2 * alpha * Pv)).max()
                     for A in mats)
        if np.linalg.eigvalsh(Pv).min() <= 0 or margin > 1e-6 * np.abs(Pv).max():
            return None  # the solver's answer does not survive the re-check
        return Pv, margin

    alpha, cert = _bisect(feasible, lo, hi, iters)
    if alpha is None:
        status = "solver_failed" if failures else "infeasible"
        return LMIResult(status, None, None, None, None,
                         "; ".join(failures) or "no P >= I with A_i'P + P A_i < 0 for all i")
    Pv, margin = cert
    return LMIResult("feasible", alpha, Pv, float(np.linalg.cond(Pv)), float(margin),
                     f"{len(mats)} matrices of size {n}; bisection on alpha in "
                     f"[{lo:.3g}, {hi:.3g}]")


def convex_combination_witness(matrices: Sequence[np.ndarray], thetas: int = 19
                               ) -> tuple[float, int, int, float]:
    r"""Search for an unstable convex combination :math:`\theta A_i + (1-\theta)A_j`.

    If a common P exists, :math:`A_i^TP + PA_i \prec 0` for all i makes every convex
    combination Hurwitz; one unstable combination therefore *proves* that no common
    quadratic Lyapunov function exists (up to the floating-point eigenvalue, whose
    value is returned so its margin can be judged).  Returns the largest real part
    found and ``(i, j, theta)``.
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
def _margin_problem(n: int, tol: float):
    """The margin LMI compiled once per size, with A, BB^T and α as parameters."""
    import cvxpy as cp

    P = cp.Variable((n, n), symmetric=True)
    A = cp.Parameter((n, n))
    BBt = cp.Parameter((n, n), symmetric=True)
    alpha = cp.Parameter()
    cons = [P >> np.eye(n), _sym(A @ P + P @ A.T - BBt + 2 * alpha * P) << -tol * np.eye(n)]
    return cp.Problem(cp.Minimize(0), cons), P, A, BBt, alpha


def stabilizability_margin(A: np.ndarray, B: np.ndarray, iters: int = 30,
                           tol: float = 1e-7) -> LMIResult:
    r"""Stabilizability margin of (A, B).

    .. math:: \alpha^*(A, B) = \sup\{\alpha : \exists P \succeq I,\;
              A P + P A^T - B B^T \preceq -2\alpha P\}.

    With :math:`K = -\tfrac12 B^T P^{-1}`, :math:`A + BK` then has every eigenvalue with
    real part ≤ −α, so α* > 0 certifies stabilizability.  The normalisation
    :math:`P \succeq I` bounds the gain (:math:`\|K\| \le \|B\|/2`), which makes α*
    finite and continuous in (A, B): near an uncontrollable point it tends to the decay
    rate of the uncontrollable mode instead of jumping like a rank test.  It is not
    scale-invariant: pass the pair in meaningful units.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n = A.shape[0]
    prob, P, A_p, BBt_p, alpha_p = _margin_problem(n, tol)
    A_p.value = A
    BBt = _sym(B @ B.T)
    BBt_p.value = BBt
    lo = -np.linalg.eigvals(A).real.max() - 1.0
    hi = lo + 2.0
    failures: list[str] = []

    def feasible(alpha):
        alpha_p.value = alpha
        if not _accept(_solve(prob), failures):
            return None
        Pv = _sym(P.value)
        margin = np.linalg.eigvalsh(_sym(A @ Pv + Pv @ A.T - BBt + 2 * alpha * Pv)).max()
        if np.linalg.eigvalsh(Pv).min() <= 0 or margin > 1e-6 * max(1.0, np.abs(Pv).max()):
            return None
        return Pv, margin

    # grow the upper end until infeasible (alpha* is finite under P >= I)
    while feasible(hi) is not None and hi < 1e6:
        lo, hi = hi, 2 * hi + 1
    alpha, cert = _bisect(feasible, lo, hi, iters)
    if alpha is None:
        status = "solver_failed" if failures else "infeasible"
        return LMIResult(status, None, None, None, None, "; ".join(failures) or "infeasible")
    Pv, margin = cert
    return LMIResult("feasible", alpha, Pv, float(np.linalg.cond(Pv)), float(margin),
                     f"bisection on alpha in [{lo:.3g}, {hi:.3g}]")


@dataclass(frozen=True)
class PeakBound:
    """Invariant-ellipsoid bound on ``|C x|`` for every bounded input.

    ``bound``: guaranteed ``sup_t |C x(t)|`` from ``x(0) = 0`` (or inside the
    ellipsoid); ``alpha``: the S-procedure multiplier at the optimum; ``Q``: the
    ellipsoid ``{x : x^T Q^{-1} x <= 1}``.
    """

    status: str
    bound: float | None
    alpha: float | None
    Q: np.ndarray | None
    detail: str


def peak_bound(A: np.ndarray, B: np.ndarray, C: np.ndarray, w_max: float,
               n_alpha: int = 40) -> PeakBound:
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
        lmi = cp.bmat([[A @ Q + Q @ A.T + alpha * Q, B],
                       [B.T, np.array([[-alpha / w_max**2]])]])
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
    opt = minimize_scalar(lambda a: solve(a)[0], bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-6 * decay})
    alpha = float(opt.x) if opt.fun <= values[k] else float(grid[k])
    bound, Q = solve(alpha)
    return PeakBound("feasible", bound, alpha, Q,
                     f"alpha grid of {n_alpha} on (0, {2 * decay:.3g}) + golden section")
