r"""The spectral abscissa of a matrix, in floats: the float Hurwitz test.

:math:`\alpha(M) = \max_i \operatorname{Re}\lambda_i(M)`; :math:`M` is Hurwitz (every
solution of :math:`\dot x = Mx` decays) iff :math:`\alpha(M) < 0`, and
:math:`-\alpha(M)` is then the slowest decay rate.  The eigenvalues come from LAPACK's
``geev`` through numpy, so the sign of an abscissa within rounding of 0 is not
decided; the exact test of a matrix's float entries is
:func:`vehicle_workbench.proofs.controllability.is_hurwitz`.

Examples
--------
>>> hurwitz_abscissa([[-1.0, 10.0], [0.0, -2.0]])
-1.0
>>> hurwitz_abscissa([[0.0, 1.0], [-1.0, 0.0]]) < 0      # a centre: not Hurwitz
False
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["hurwitz_abscissa"]


def hurwitz_abscissa(M) -> float:
    r"""The largest real part of the eigenvalues of a square matrix.

    :math:`\alpha(M) = \max_i \operatorname{Re}\lambda_i(M)` (numpy's ``eigvals``,
    LAPACK ``geev`` without eigenvectors); test ``hurwitz_abscissa(M) < 0`` for a
    Hurwitz matrix.  A matrix with a non-finite entry, or one whose eigenvalue iteration
    does not converge, has abscissa NaN (so the test fails); a 0 x 0 matrix has
    :math:`-\infty`.

    Parameters
    ----------
    M : array_like
        The n x n matrix (floats).

    Returns
    -------
    float
        :math:`\alpha(M)`, or NaN.

    Examples
    --------
    >>> import numpy as np
    >>> hurwitz_abscissa(np.array([[-3.0, 1.0], [-1.0, -3.0]]))    # eigenvalues -3 ± i
    -3.0
    >>> math.isnan(hurwitz_abscissa([[float("inf"), 0.0], [0.0, -1.0]]))
    True
    """
    M = np.asarray(M, dtype=float)
    if M.size == 0:
        return -math.inf
    if not np.all(np.isfinite(M)):
        return math.nan
    try:
        return float(np.linalg.eigvals(M).real.max())
    except np.linalg.LinAlgError:  # the QR iteration did not converge
        return math.nan
