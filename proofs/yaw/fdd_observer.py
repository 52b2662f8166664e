r"""The fault observer (4.27)-(4.28): residual ODE, its solution and the diagnosis error.

Wheel :math:`J_w\dot\omega = R_wf_x - T_{act}` (4.2) with the *actual* torque; the
observer (4.27) uses the *commanded* one,
:math:`\dot\zeta = (R_wf_x - T_{cmd})/J_w + a(\omega - \zeta)`, and :math:`r = \omega - \zeta`
(4.28), :math:`\zeta(0) = \omega(0)`.  Then

.. math:: \dot r = \frac{T_{cmd} - T_{act}}{J_w} - a r, \qquad
          r(t) = \frac{1}{J_w}\int_0^t e^{-a(t-s)}\,\Delta T(s)\,ds,
          \quad \Delta T = T_{cmd} - T_{act}.

The diagnosis :math:`\hat u = T_{cmd} - aJ_wr` has error :math:`e_u = \hat u - T_{act}`
with :math:`\dot e_u = \dot{\Delta T} - a e_u`, hence

.. math:: |e_u(t)| \le |e_u(t_0)|e^{-a(t-t_0)}
          + \frac{\sup|\dot{\Delta T}|}{a}\bigl(1 - e^{-a(t-t_0)}\bigr):

exactly exponential at rate a while ΔT is constant (an outage, a fixed degradation),
but only ultimately bounded by :math:`\sup|\dot{\Delta T}|/a` for a time-varying fault.
The bound is variation of constants for :math:`\dot e_u = \dot{\Delta T} - ae_u` (the
same formula as for r, checked by substitution) and
:math:`|\int_{t_0}^t e^{-a(t-s)}\dot{\Delta T}(s)ds| \le \sup|\dot{\Delta T}|(1 - e^{-a(t-t_0)})/a`;
the majorant itself is checked to solve :math:`b' = L - ab`, :math:`b(t_0) = |e_u(t_0)|`.

Examples
--------
>>> obs = residual_derivation()
>>> obs.residuals["ode"]
0
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from types import MappingProxyType

import sympy as sp

from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

__all__ = ["ResidualDerivation", "residual_derivation", "alarm_delay"]


@dataclass(frozen=True)
class ResidualDerivation:
    r"""Everything derived about the residual.

    Attributes
    ----------
    ode :
        ``Eq(r'(t), (T_cmd − T_act)/J_w − a r)``, derived from (4.2), (4.27), (4.28).
    solution :
        The variation-of-constants solution with r(0) = 0.
    diagnosis, error_ode :
        :math:`\hat u = T_{cmd} - aJ_wr` and ``Eq(e_u'(t), ΔT'(t) − a e_u)``.
    step_error :
        :math:`e_u(t)` after a constant fault ΔT from :math:`t_0` with :math:`r(t_0) = r_0`:
        :math:`(\Delta T - aJ_wr_0)e^{-a(t - t_0)}`.
    sinusoid_amplitude :
        Steady-state amplitude of :math:`e_u` for :math:`\Delta T = T_0\sin\Omega t`:
        :math:`T_0\Omega/\sqrt{a^2+\Omega^2} \ne 0` (no convergence to zero).
    residuals :
        ``ode``, ``solution``, ``error_ode``, ``step`` (solution and initial value of
        the step case), ``bound`` (the comparison solution of the bound): all ``0``.
    """

    ode: sp.Eq
    solution: sp.Expr
    diagnosis: sp.Expr
    error_ode: sp.Eq
    step_error: sp.Expr
    sinusoid_amplitude: sp.Expr
    symbols: Mapping[str, sp.Basic]
    residuals: Mapping[str, sp.Expr]

    @property
    def proved(self) -> bool:
        return all(v == 0 for v in self.residuals.values())


@cache
def residual_derivation() -> ResidualDerivation:
    """Derive the residual ODE, solve it and bound the diagnosis error (cached)."""
    s = yaw_symbols()
    J_w, R_w = s["J_w"], s["R_w"]
    a = sp.Symbol("a", positive=True)
    t, tau, t0 = sp.symbols("t tau t_0", real=True)
    omega, zeta, fx, r = (sp.Function(n, real=True) for n in ("omega", "zeta", "f_x", "r"))
    T_cmd, T_act = sp.Function("T_cmd", real=True), sp.Function("T_act", real=True)
    omega_dot = (R_w * fx(t) - T_act(t)) / J_w                               # (4.2)
    zeta_dot = (R_w * fx(t) - T_cmd(t)) / J_w + a * (omega(t) - zeta(t))    # (4.27)
    r_dot = omega_dot - zeta_dot                                            # (4.28)
    rhs = (T_cmd(t) - T_act(t)) / J_w - a * r(t)
    res_ode = sp.simplify(r_dot.subs(omega(t), r(t) + zeta(t)) - rhs)
    dT = T_cmd(t) - T_act(t)
    solution = sp.Integral(sp.exp(-a * (t - tau)) * dT.subs(t, tau), (tau, 0, t)) / J_w
    res_solution = sp.simplify(sp.diff(solution, t) - rhs.subs(r(t), solution))
    res_initial = solution.subs(t, 0).doit()
    diagnosis = T_cmd(t) - a * J_w * r(t)
    e_u = diagnosis - T_act(t)
    e_dot = sp.diff(e_u, t).subs(sp.Derivative(r(t), t), rhs)
    error_rhs = sp.diff(dT, t) - a * e_u
    res_error = sp.simplify(e_dot - error_rhs)
    # constant fault Delta_T from t0, r(t0) = r0: closed-form r, then e_u
    DT, r0 = sp.symbols("Delta_T r_0", real=True)
    r_step = DT / (a * J_w) + (r0 - DT / (a * J_w)) * sp.exp(-a * (t - t0))
    step_error = sp.simplify(DT - a * J_w * r_step)
    res_step = sp.simplify(sp.diff(r_step, t) - (DT / J_w - a * r_step)) + sp.simplify(
        r_step.subs(t, t0) - r0)
    res_step_error = sp.simplify(step_error - (DT - a * J_w * r0) * sp.exp(-a * (t - t0)))
    # the bound: b' = L - a b, b(t0) = |e0| majorises |e_u| when |Delta_T'| <= L
    L, e0 = sp.symbols("L e_0", nonnegative=True)
    bound = e0 * sp.exp(-a * (t - t0)) + L / a * (1 - sp.exp(-a * (t - t0)))
    res_bound = (sp.simplify(sp.diff(bound, t) - (L - a * bound))
                 + sp.simplify(bound.subs(t, t0) - e0))
    # a time-varying fault Delta_T = T0 sin(W t): steady state of e' = T0 W cos(W t) - a e
    T0, W = sp.symbols("T_0 Omega", positive=True)
    A, B = sp.symbols("A B", real=True)
    e_ss = A * sp.cos(W * t) + B * sp.sin(W * t)
    eqs = sp.expand(sp.diff(e_ss, t) - (T0 * W * sp.cos(W * t) - a * e_ss))
    coeffs = sp.solve([eqs.coeff(sp.cos(W * t)), eqs.coeff(sp.sin(W * t))], [A, B], dict=True)[0]
    amplitude = sp.simplify(sp.sqrt(coeffs[A] ** 2 + coeffs[B] ** 2))
    symbols = {"a": a, "t": t, "t_0": t0, "r": r, "T_cmd": T_cmd, "T_act": T_act,
               "Delta_T": DT, "r_0": r0, "T_0": T0, "Omega": W, "J_w": J_w}
    residuals = {"ode": res_ode, "solution": res_solution, "initial": res_initial,
                 "error_ode": res_error, "step": res_step, "step_error": res_step_error,
                 "bound": res_bound}
    return ResidualDerivation(sp.Eq(sp.Derivative(r(t), t), rhs), solution, diagnosis,
                              sp.Eq(sp.Derivative(sp.Function("e_u")(t), t),
                                    error_rhs.subs(e_u, sp.Function("e_u")(t))),
                              step_error, amplitude, MappingProxyType(symbols),
                              MappingProxyType(residuals))


def alarm_delay(delta_T, a=1, J_w=None, threshold=1):
    r"""Time from a constant fault ΔT (r = 0 before) until :math:`|r| > \text{threshold}`.

    :math:`r(t) = \frac{\Delta T}{aJ_w}(1 - e^{-at})` crosses the threshold at
    :math:`t = -\ln(1 - aJ_w\,\text{threshold}/|\Delta T|)/a`; never (``sympy.oo``) when
    :math:`|\Delta T| \le aJ_w\,\text{threshold}`.

    >>> float(alarm_delay(100))  # a = 1, J_w = 0.6: about 6 ms for a 100 N m outage
    0.006018...
    """
    if J_w is None:
        J_w = yaw_parameters()[yaw_symbols()["J_w"]]
    ratio = sp.Rational(a) * J_w * threshold / abs(sp.Rational(delta_T))
    if ratio >= 1:
        return sp.oo
    return -sp.log(1 - ratio) / a
