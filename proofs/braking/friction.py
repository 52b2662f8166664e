r"""The tyre friction curve of §3.3.2 and its two slopes (chord and secant).

Option ``friction_velocity`` (the seed leaves the speed argument open):

.. math::
    \mu(\lambda, V) = g(\lambda)\,h(\lambda, V), \qquad
    g(\lambda) = c_1(1 - e^{-c_2\lambda}) - c_3\lambda, \qquad
    h = e^{-c_4\lambda V}\ (\texttt{lambda\_v}) \ \text{ or } \ e^{-c_4 V}\ (\texttt{v}).

The SDC factorisations need two divided differences of :math:`\mu`, each removable at
one point.  Both are written here without a division by the state, through the entire
function

.. math:: \phi_n(x) = \int_0^1 s^n e^{xs}\,ds, \qquad
          \phi_0(x) = \frac{e^x - 1}{x},\ \phi_0(0) = 1,\qquad \phi_n' = \phi_{n+1} > 0

(:class:`exp_moment`), which carries its own rigorous arb rule (it is increasing, so an
interval maps to the hull of its endpoint values; near 0 a Taylor series with a bounded
remainder is used).  With :math:`e = \lambda - \lambda^*`, :math:`a = c_4 V`:

- chord slope (``sdc_force = chord``), :math:`E_\alpha = F_{z\alpha} D(e, V)`,

  .. math:: D = \frac{\mu(\lambda^*+e) - \mu(\lambda^*)}{e}
            = \bigl[c_1c_2e^{-c_2\lambda^*}\phi_0(-c_2e) - c_3\bigr] h(\lambda^*+e)
              - a\,g(\lambda^*)e^{-a\lambda^*}\phi_0(-ae)\quad(\texttt{lambda\_v}),

  :math:`D = [c_1c_2e^{-c_2\lambda^*}\phi_0(-c_2e) - c_3]\,e^{-c_4V}` (``v``), and
  :math:`D(0, V) = \partial\mu/\partial\lambda(\lambda^*, V)`;
- secant slope (``sdc_force = secant``), :math:`S_\alpha = F_{z\alpha}\,\mu/\lambda`,
  :math:`\mu/\lambda = [c_1c_2\phi_0(-c_2\lambda) - c_3]\,h`.

:func:`slope_identity_residual` proves :math:`e\,D = \mu(\lambda^*+e) - \mu(\lambda^*)`
and :math:`\lambda\,\mu/\lambda = \mu` symbolically.

Examples
--------
>>> import sympy as sp
>>> exp_moment(0, 0), exp_moment(1, 0)
(1, 1/2)
>>> round(float(exp_moment(0, sp.Rational(1, 3)).evalf()), 10)  # (e^(1/3) - 1) * 3
1.1868372753
"""
from __future__ import annotations

from functools import cache
from typing import Literal

import flint
import mpmath
import numpy as np
import sympy as sp

from vehicle_workbench.proofs.braking.parameters import braking_symbols

__all__ = ["Friction", "SdcForce", "exp_moment", "NUMPY_FUNCTIONS", "mu", "g_curve",
           "chord_slope", "secant_slope", "force_slope", "slope_identity_residual", "zero_test",
           "v_critical", "lambda_peak_v"]

Friction = Literal["lambda_v", "v"]
SdcForce = Literal["chord", "secant"]
FRICTIONS: tuple[str, ...] = ("lambda_v", "v")
SDC_FORCES: tuple[str, ...] = ("chord", "secant")


# ---------------------------------------------------------------------------
# phi_n(x) = int_0^1 s^n exp(x s) ds
# ---------------------------------------------------------------------------
def _arb_point(n: int, x: flint.arb) -> flint.arb:
    """phi_n at an exact arb point (rigorous)."""
    if x.abs_upper() <= flint.arb(0.5):
        # sum_k x^k / (k! (k+n+1)); successive terms shrink by <= |x| <= 1/2, so the
        # tail after the last term added is at most twice the next term
        eps = flint.arb(2) ** (-flint.ctx.prec - 8)
        total, power, k = flint.arb(0), flint.arb(1), 0  # power = x^k / k!
        while True:
            term = power / (k + n + 1)
            total += term
            k += 1
            power = power * x / k
            nxt = power / (k + n + 1)
            if nxt.abs_upper() < eps or k > 400:
                return total + flint.arb(0, 2 * nxt.abs_upper())
    value = x.expm1() / x
    for j in range(1, n + 1):
        value = (x.exp() - j * value) / x
    return value


def _arb_exp_moment(n_ball: flint.arb, x: flint.arb) -> flint.arb:
    if not (n_ball.is_exact() and n_ball.is_integer()):
        raise ValueError("exp_moment: the order n must be an exact integer")
    n = int(n_ball.unique_fmpz())
    if x.is_exact():
        return _arb_point(n, x)
    # phi_n is increasing (phi_n' = phi_{n+1} > 0): the hull of the endpoint values
    return _arb_point(n, x.lower()).union(_arb_point(n, x.upper()))


def _mp_exp_moment(n: int, x):
    if abs(x) <= 0.5:
        total, power, k = mpmath.mpf(0), mpmath.mpf(1), 0
        eps = mpmath.mpf(2) ** (-mpmath.mp.prec - 8)
        while abs(power) > eps:
            total += power / (k + n + 1)
            k += 1
            power = power * x / k
        return total
    value = mpmath.expm1(x) / x
    for j in range(1, n + 1):
        value = (mpmath.exp(x) - j * value) / x
    return value


class exp_moment(sp.Function):
    r""":math:`\phi_n(x) = \int_0^1 s^n e^{xs}\,ds` (entire; :math:`\phi_0(x) = (e^x-1)/x`).

    ``exp_moment(n, x)`` with an integer ``n >= 0``.  Increasing in ``x``,
    :math:`\phi_n(0) = 1/(n+1)`, :math:`\partial_x\phi_n = \phi_{n+1}`; rewrite with
    ``.rewrite(sp.exp)`` to get the closed form (removable singularity at 0).
    """

    is_real = True

    @classmethod
    def eval(cls, n, x):
        if not (n.is_Integer and n >= 0):
            raise ValueError(f"exp_moment: order must be an integer >= 0, got {n}")
        if x.is_zero:
            return sp.Rational(1, int(n) + 1)

    def fdiff(self, argindex=2):
        if argindex != 2:
            raise sp.ArgumentIndexError(self, argindex)
        n, x = self.args
        return exp_moment(n + 1, x)

    def _eval_is_positive(self):
        return self.args[1].is_real

    def _eval_rewrite_as_exp(self, n, x, **kwargs):
        value = (sp.exp(x) - 1) / x
        for j in range(1, int(n) + 1):
            value = (sp.exp(x) - j * value) / x
        return value

    def _eval_evalf(self, prec):
        n, x = self.args
        xv = x.evalf(prec)
        if not xv.is_Number:
            return None
        with mpmath.workprec(prec + 20 + 8 * int(n)):
            val = _mp_exp_moment(int(n), mpmath.mpf(xv._to_mpmath(prec + 20)))
        return sp.Float._new(val._mpf_, prec)

    def _arb_compile(self, compile_, index):
        """The rigorous rule of :mod:`proofs.intervals._enclosure`: enclose φ_n over the
        argument's ball."""
        args = [compile_(a, index) for a in self.args]
        return lambda xs: _arb_exp_moment(*(a(xs) for a in args))


def _np_exp_moment(n, x):
    """numpy ``phi_n`` (``n`` an integer): series for |x| < 1/2, recurrence elsewhere."""
    x = np.asarray(x, dtype=float)
    n = int(n)
    if n == 0:
        from scipy.special import exprel
        return exprel(x)
    small = np.abs(x) < 0.5
    xs = np.where(small, x, 0.0)
    total, power = np.zeros_like(xs), np.ones_like(xs)
    for k in range(18):  # tail < 0.5**18 / 18! ~ 6e-22
        total = total + power / (k + n + 1)
        power = power * xs / (k + 1)
    xl = np.where(small, 1.0, x)
    value = np.expm1(xl) / xl
    for j in range(1, n + 1):
        value = (np.exp(xl) - j * value) / xl
    return np.where(small, total, value)


#: ``sympy.lambdify`` modules entry for the functions defined here
NUMPY_FUNCTIONS = {"exp_moment": _np_exp_moment}


# ---------------------------------------------------------------------------
# the friction curve and its slopes
# ---------------------------------------------------------------------------
def _check(friction: str) -> None:
    if friction not in FRICTIONS:
        raise ValueError(f"unknown friction_velocity {friction!r}; one of {FRICTIONS}")


def g_curve(lam) -> sp.Expr:
    r""":math:`g(\lambda) = c_1(1 - e^{-c_2\lambda}) - c_3\lambda` (the dry-road curve)."""
    s = braking_symbols()
    return s["c_1"] * (1 - sp.exp(-s["c_2"] * lam)) - s["c_3"] * lam


def _h(lam, V, friction: str) -> sp.Expr:
    _check(friction)
    c4 = braking_symbols()["c_4"]
    return sp.exp(-c4 * lam * V) if friction == "lambda_v" else sp.exp(-c4 * V)


def mu(lam, V, friction: str = "lambda_v") -> sp.Expr:
    r"""Friction coefficient :math:`\mu(\lambda, V) = g(\lambda)\,h(\lambda, V)`."""
    return g_curve(lam) * _h(lam, V, friction)


def chord_slope(e, V, friction: str = "lambda_v") -> sp.Expr:
    r""":math:`D(e, V) = [\mu(\lambda^*+e, V) - \mu(\lambda^*, V)]/e`, written without the
    division (removable at :math:`e = 0`, where it equals :math:`\partial_\lambda\mu`)."""
    s = braking_symbols()
    c1, c2, c3, c4, ls = (s[k] for k in ("c_1", "c_2", "c_3", "c_4", "lambda_star"))
    _check(friction)
    dg = c1 * c2 * sp.exp(-c2 * ls) * exp_moment(0, -c2 * e) - c3
    if friction == "v":
        return dg * sp.exp(-c4 * V)
    a = c4 * V
    return dg * sp.exp(-a * (ls + e)) - a * g_curve(ls) * sp.exp(-a * ls) * exp_moment(0, -a * e)


def secant_slope(lam, V, friction: str = "lambda_v") -> sp.Expr:
    r""":math:`\mu(\lambda, V)/\lambda = [c_1c_2\phi_0(-c_2\lambda) - c_3]\,h(\lambda, V)`
    (removable at :math:`\lambda = 0`, where it is :math:`c_1c_2 - c_3`)."""
    s = braking_symbols()
    c1, c2, c3 = s["c_1"], s["c_2"], s["c_3"]
    return (c1 * c2 * exp_moment(0, -c2 * lam) - c3) * _h(lam, V, friction)


def force_slope(e, V, friction: str, sdc_force: str) -> sp.Expr:
    """Slope per unit load of the slip column of A1: ``chord_slope`` or ``secant_slope``
    (the latter at :math:`\\lambda = \\lambda^* + e`)."""
    if sdc_force == "chord":
        return chord_slope(e, V, friction)
    if sdc_force == "secant":
        return secant_slope(braking_symbols()["lambda_star"] + e, V, friction)
    raise ValueError(f"unknown sdc_force {sdc_force!r}; one of {SDC_FORCES}")


def zero_test(expr: sp.Expr) -> sp.Expr:
    """Rewrite :class:`exp_moment` in exponentials, expand and ``cancel`` (0 proves
    ``expr`` = 0)."""
    expr = sp.expand(expr.rewrite(sp.exp), power_exp=True)
    return sp.cancel(sp.expand(sp.powsimp(expr)))


@cache
def slope_identity_residual(friction: str, sdc_force: str) -> sp.Expr:
    r"""Residual of the scalar force identity the factorisation rests on:
    :math:`e\,D - [\mu(\lambda^*+e) - \mu(\lambda^*)]` (chord) or
    :math:`\lambda\cdot\mu/\lambda - \mu` (secant); ``0`` is the proof."""
    e, V = sp.symbols("e V_x", real=True)
    ls = braking_symbols()["lambda_star"]
    if sdc_force == "chord":
        res = e * chord_slope(e, V, friction) - (mu(ls + e, V, friction) - mu(ls, V, friction))
    else:
        res = (ls + e) * force_slope(e, V, friction, sdc_force) - mu(ls + e, V, friction)
    return zero_test(res)


@cache
def v_critical() -> sp.Expr:
    r"""Speed where :math:`\partial_\lambda\mu(\lambda^*, V) = 0` under ``lambda_v``:

    .. math:: V_c = \frac{g'(\lambda^*)}{c_4\,g(\lambda^*)}

    (:math:`\partial_\lambda\mu = (g' - c_4 V g)\,e^{-c_4\lambda V}`): above it the peak
    of :math:`\mu(\cdot, V)` lies below :math:`\lambda^*`."""
    s = braking_symbols()
    lam = sp.Symbol("lambda", real=True)
    g = g_curve(lam)
    return (sp.diff(g, lam) / (s["c_4"] * g)).subs(lam, s["lambda_star"])


@cache
def lambda_peak_v() -> sp.Expr:
    r"""Peak of :math:`\mu` under ``v``: :math:`\lambda_p = \ln(c_1c_2/c_3)/c_2`
    (from :math:`g' = c_1c_2e^{-c_2\lambda} - c_3 = 0`)."""
    s = braking_symbols()
    return sp.log(s["c_1"] * s["c_2"] / s["c_3"]) / s["c_2"]
