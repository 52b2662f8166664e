r"""Dormand–Prince 5(4) with error control, for the plant inside one controller hold.

Inside a hold the control is constant and the right-hand side smooth, so an explicit
embedded pair (the method of MATLAB's ``ode45``) integrates it with a controlled local
error: a step is accepted when

.. math:: \Bigl\|\frac{y_5 - y_4}{a + r\max(|y|, |y_5|)}\Bigr\|_{\mathrm{rms}} \le 1,

and the next step is :math:`0.9\,\mathrm{err}^{-1/5}` times the current one (clipped to
[0.2, 5]).  The hold end is always hit exactly.  A step that would fall below
``min_step`` raises :class:`IntegrationFailure` (the simulator records it: the model has
become too stiff to trust, it does not carry on with a wrong answer).

Examples
--------
>>> import numpy as np
>>> y, dt = hold(lambda t, y: -y, 0.0, 1.0, np.array([1.0]), 0.1, rtol=1e-10, atol=1e-12)
>>> bool(abs(y[0] - np.exp(-1)) < 1e-9)
True
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from vehicle_workbench.proofs.infra.errors import IntegrationFailure

__all__ = ["hold", "IntegrationFailure", "Counter"]

_C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1])
_A = [
    np.array(row)
    for row in [
        [],
        [1 / 5],
        [3 / 40, 9 / 40],
        [44 / 45, -56 / 15, 32 / 9],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
        [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
    ]
]
_B5 = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
_B4 = np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])
_E = _B5 - _B4


class Counter:
    """Accepted and rejected steps (for the run's statistics).

    Pass one to :func:`hold` as ``counter``; it is incremented in place, so one
    counter can accumulate the steps of every hold of a simulation.

    Attributes
    ----------
    accepted : int
        Steps whose error estimate was at most 1 (the solution advanced).
    rejected : int
        Steps retried with a smaller step size.

    Examples
    --------
    >>> import numpy as np
    >>> steps = Counter()
    >>> y, _ = hold(lambda t, y: -y, 0.0, 1.0, np.array([1.0]), 0.1, rtol=1e-10,
    ...             atol=1e-12, counter=steps)
    >>> steps.accepted, steps.rejected
    (27, 1)
    """

    def __init__(self):
        self.accepted = 0
        self.rejected = 0


def hold(
    f: Callable[[float, np.ndarray], np.ndarray],
    t0: float,
    h: float,
    y0: np.ndarray,
    dt: float,
    rtol: float = 1e-8,
    atol: float | np.ndarray = 1e-10,
    min_step: float = 1e-10,
    counter: Counter | None = None,
) -> tuple[np.ndarray, float]:
    r"""Integrate ``y' = f(t, y)`` from ``t0`` to ``t0 + h``; return ``(y, next step)``.

    ``dt`` is the first trial step (the suggestion of the previous hold), capped at h.

    Dormand–Prince 5(4) with local extrapolation (the 5th-order solution is kept) and
    the FSAL property (six new evaluations of ``f`` per step).  A step is accepted when
    the RMS norm of :math:`(y_5 - y_4)/(\mathrm{atol} + \mathrm{rtol}\max(|y|, |y_5|))`
    is at most 1; the step size is then multiplied by
    :math:`0.9\,\mathrm{err}^{-1/5}` clipped to [0.2, 5].  The last step is shortened
    so that ``t0 + h`` is hit exactly (the controller's next sample).  The error
    control is local, per step: it bounds the error committed in each step, not the
    global error.

    Parameters
    ----------
    f : callable
        ``f(t, y) -> dy/dt``, a 1-d array like ``y0``; smooth inside the hold (the
        control is constant there).
    t0 : float
        Start time of the hold.
    h : float
        Length of the hold (> 0).
    y0 : numpy.ndarray
        The state at ``t0`` (1-d).
    dt : float
        First trial step; typically the value returned by the previous hold.
    rtol : float
        Relative tolerance of the local error.
    atol : float or numpy.ndarray
        Absolute tolerance, a scalar or one per state.
    min_step : float
        A step size below this raises :class:`IntegrationFailure`.
    counter : Counter or None
        Incremented with the accepted and rejected steps.

    Returns
    -------
    y : numpy.ndarray
        The state at ``t0 + h``.
    dt : float
        The suggested first step of the next hold.

    Raises
    ------
    IntegrationFailure
        When the step size falls below ``min_step`` (the model became too stiff).

    Examples
    --------
    A harmonic oscillator over one 1 ms hold, and :math:`y' = -y` over 1 s:

    >>> import numpy as np
    >>> y, dt = hold(lambda t, y: np.array([y[1], -y[0]]), 0.0, 0.001,
    ...              np.array([1.0, 0.0]), 0.01)
    >>> bool(np.allclose(y, [np.cos(0.001), -np.sin(0.001)], rtol=0, atol=1e-12)), dt
    (True, 0.005)
    >>> y, dt = hold(lambda t, y: -y, 0.0, 1.0, np.array([1.0]), 0.1, rtol=1e-10,
    ...              atol=1e-12)
    >>> float(abs(y[0] - np.exp(-1))) < 1e-10
    True
    >>> hold(lambda t, y: -1e12 * y, 0.0, 1.0, np.array([1.0]), 0.1, min_step=1e-6)
    Traceback (most recent call last):
    ...
    vehicle_workbench.proofs.infra.errors.IntegrationFailure: step ... s below 1e-06 s at t = 0.0...
    """
    t, t_end, y = t0, t0 + h, y0
    k = np.empty((7, y0.size))
    k[0] = f(t, y)
    dt = min(dt, h)
    while t_end - t > 1e-15 * max(1.0, abs(t_end)):
        last = dt >= t_end - t
        step = t_end - t if last else dt
        for i in range(1, 7):
            k[i] = f(t + _C[i] * step, y + step * (_A[i] @ k[:i]))
        y5 = y + step * (_B5 @ k)
        scale = atol + rtol * np.maximum(np.abs(y), np.abs(y5))
        err = float(np.sqrt(np.mean((step * (_E @ k) / scale) ** 2)))
        if not np.isfinite(err):
            err = 1e10
        if err <= 1.0:
            t = t_end if last else t + step
            y = y5
            k[0] = k[6]  # first same as last
            if counter is not None:
                counter.accepted += 1
        elif counter is not None:
            counter.rejected += 1
        factor = 5.0 if err == 0 else min(5.0, max(0.2, 0.9 * err**-0.2))
        dt = step * factor if (err > 1.0 or not last) else max(dt, step * factor)
        if dt < min_step:
            raise IntegrationFailure(f"step {dt:.3g} s below {min_step:g} s at t = {t:.6f}")
    return y, dt
