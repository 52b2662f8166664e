r"""The side-slip bound of §4.2.2: equation (4.26), its closed form and its maximum.

The seed states that when :math:`\gamma \approx \gamma_d`, :math:`|\dot V| \approx 0`,
:math:`|\beta| \ll 1`, :math:`l_t\gamma_d/V \ll 1` and the tyre forces of the two sides
are equal, the side slip obeys the linear equation (4.26), which at :math:`V \equiv 30`
reads

.. math:: \dot\beta = -0.90\,\beta - \gamma_d + 0.90\,\delta ,

and that under the lane-change steering of §4.3 :math:`\max_t|\beta| = 0.3678` at about
:math:`t = 2.60`, with :math:`\max_t l_t\gamma_d/V = 0.016`.

This module derives (4.26) from the body equation of the spec's two-track model,

.. math:: m V(\dot\beta + \gamma) = \sum_i F_{xi}\sin(\delta_i - \beta)
          + f_{yi}\cos(\delta_i - \beta),

with equal longitudinal forces (:math:`F_{xi} = 0` net, as the seed assumes), linear
tyres :math:`f_{yi} = C\,\alpha_i` and the slip angles (4.7), linearised at
:math:`\beta = \gamma = \delta = 0`:

.. math:: \dot\beta = -\frac{2(C_f + C_r)}{mV}\beta
          + \Bigl(\frac{2(l_r C_r - l_f C_f)}{mV^2} - 1\Bigr)\gamma_d
          + \frac{2C_f}{mV}\delta .

It then solves the cascade of the reference filter (4.8),
:math:`\tau\dot\gamma_d = \gamma_{ss}\delta - \gamma_d`, and (4.26) in closed form for
the piecewise steering signal, proves the closed form by substitution, and encloses the
maximum of :math:`|\beta|` with interval branch and bound (:mod:`proofs.intervals._enclosure`).

Examples
--------
>>> float(gamma_ss_at(30))
12.0
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Literal

import sympy as sp

from vehicle_workbench.proofs.intervals import (
    ArbFunction,
    MaxEnclosure,
    bounds,
    enclose_max_1d,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

__all__ = [
    "time_speed_symbols",
    "gamma_ss_expr",
    "gamma_ss_at",
    "beta_equation_physical",
    "BetaCoefficients",
    "beta_coefficients",
    "side_slip_system",
    "steering_signal",
    "SteeringResponse",
    "steering_response",
    "BetaBound",
    "beta_bound",
    "lt_ratio_max",
]

Coefficients = Literal["printed", "physical"]


@cache
def time_speed_symbols() -> tuple[sp.Symbol, sp.Symbol]:
    """The real symbols ``(t, V)``: time (s) and speed (m/s) of this module's expressions."""
    return sp.symbols("t V", real=True)


@cache
def gamma_ss_expr() -> sp.Expr:
    r"""Steady-state yaw-rate gain (4.9).

    .. math:: \gamma_{ss} = \frac{2 V C_f C_r (l_f + l_r)}
              {2 C_f C_r (l_f + l_r)^2 - m V^2 (l_f C_f - l_r C_r)}
    """
    V = time_speed_symbols()[1]
    s = yaw_symbols()
    Cf, Cr, lf, lr, m = s["C_f"], s["C_r"], s["l_f"], s["l_r"], s["m"]
    return 2 * V * Cf * Cr * (lf + lr) / (2 * Cf * Cr * (lf + lr) ** 2
                                          - m * V ** 2 * (lf * Cf - lr * Cr))


def gamma_ss_at(speed) -> sp.Rational:
    """γss of (4.9) at a speed, with the seed's parameters, exactly."""
    V = time_speed_symbols()[1]
    return sp.nsimplify(gamma_ss_expr().subs(yaw_parameters()).subs(V, sp.Rational(speed)))


@cache
def beta_equation_physical() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    r"""Coefficients ``(a_beta, a_gamma, a_delta)`` of the linearised (4.26).

    Derived, not typed in: the lateral body equation of the two-track model with
    linear tyres on the slip angles (4.7) is differentiated at the straight-running
    point :math:`\beta = \gamma = \delta = 0`.
    """
    V = time_speed_symbols()[1]
    s = yaw_symbols()
    m, Cf, Cr, lf, lr = s["m"], s["C_f"], s["C_r"], s["l_f"], s["l_r"]
    beta, gamma, delta = sp.symbols("beta gamma delta", real=True)
    # slip angles (4.7): front wheels i = 1, 2 steered by delta; rear i = 3, 4
    alpha_front = -sp.atan((lf * gamma + V * sp.sin(beta)) / (V * sp.cos(beta))) + delta
    alpha_rear = sp.atan((lr * gamma - V * sp.sin(beta)) / (V * sp.cos(beta)))
    fy = [Cf * alpha_front] * 2 + [Cr * alpha_rear] * 2
    steer = [delta, delta, 0, 0]
    lateral = sum(f * sp.cos(d - beta) for f, d in zip(fy, steer))
    beta_dot = lateral / (m * V) - gamma
    at0 = {beta: 0, gamma: 0, delta: 0}
    return tuple(sp.simplify(sp.diff(beta_dot, v).subs(at0)) for v in (beta, gamma, delta))


@dataclass(frozen=True)
class BetaCoefficients:
    """Coefficients of β̇ = a_beta β + a_gamma γd + a_delta δ at one speed."""

    a_beta: sp.Rational
    a_gamma: sp.Rational
    a_delta: sp.Rational
    source: str


def beta_coefficients(which: Coefficients, speed=30) -> BetaCoefficients:
    """The printed coefficients (−0.90, −1, 0.90) or the physically derived ones."""
    V = time_speed_symbols()[1]
    if which == "printed":
        return BetaCoefficients(sp.Rational("-0.90"), sp.Integer(-1), sp.Rational("0.90"),
                                "printed in §4.3.1")
    if which == "physical":
        subs = dict(yaw_parameters())
        subs[V] = sp.Rational(speed)
        a_b, a_g, a_d = (sp.nsimplify(c.subs(subs)) for c in beta_equation_physical())
        return BetaCoefficients(a_b, a_g, a_d, "derived from the two-track model")
    raise ValueError(f"unknown coefficients {which!r}")


@cache
def side_slip_system(which: Coefficients = "printed", speed=30
                     ) -> tuple[sp.Matrix, sp.Matrix, BetaCoefficients]:
    r"""The linear cascade :math:`\dot z = A z + B\,\delta`, :math:`z = (\beta, \gamma_d)`.

    .. math:: A = \begin{pmatrix} a_\beta & a_\gamma \\ 0 & -1/\tau \end{pmatrix},\quad
              B = \begin{pmatrix} a_\delta \\ \gamma_{ss}/\tau \end{pmatrix}

    (4.26) with γ ≈ γd, and the reference filter (4.8).  The simulator integrates this
    very pair (:mod:`sim.yaw.side_slip`).
    """
    p = yaw_parameters()
    coeffs = beta_coefficients(which, speed)
    tau = p[yaw_symbols()["tau"]]
    A = sp.Matrix([[coeffs.a_beta, coeffs.a_gamma], [0, -1 / tau]])
    Bv = sp.Matrix([coeffs.a_delta, gamma_ss_at(speed) / tau])
    return A, Bv, coeffs


@cache
def steering_signal() -> sp.Piecewise:
    """The lane-change steering δ(t) of §4.3 (rad)."""
    t = time_speed_symbols()[0]
    p = yaw_parameters()
    s = yaw_symbols()
    delta0, omega = p[s["delta_amp"]], p[s["omega_steer"]]
    return sp.Piecewise((delta0 * sp.sin(omega * (t - 1)), (t >= 1) & (t <= 5)), (0, True))


@dataclass(frozen=True)
class SteeringResponse:
    r"""Closed-form response of the filter (4.8) and (4.26) to the lane change.

    Attributes
    ----------
    beta_on, gamma_d_on :
        β(t), γd(t) for :math:`1 \le t \le 5` (expressions in ``t``).
    beta_tail :
        β(t) for :math:`t \ge 5` written as ``c1*exp(a_beta*(t-5)) +
        c2*exp(-(t-5)/tau)``; ``tail_coeffs = (c1, c2)``.
    residuals :
        After simplification: the two ODE residuals of the closed form on [1, 5],
        the jump of β at t = 5 and |z(1)|.  ``(0, 0, 0, 0)`` is the proof that the
        piecewise closed form solves the initial-value problem.
    """

    coefficients: BetaCoefficients
    beta_on: sp.Expr
    gamma_d_on: sp.Expr
    beta_tail: sp.Expr
    tail_coeffs: tuple[sp.Expr, sp.Expr]
    residuals: tuple[sp.Expr, ...]
    speed: sp.Rational


@cache
def steering_response(which: Coefficients = "printed", speed=30) -> SteeringResponse:
    r"""Solve :math:`\dot z = A z + B\,\delta(t)`, :math:`z = (\beta, \gamma_d)`, exactly.

    With :math:`\delta(t) = \delta_0 \sin(\omega (t - 1))` on :math:`[1, 5]` and zero
    elsewhere, :math:`z \equiv 0` for :math:`t < 1`.  On :math:`[1, 5]` the solution is a
    particular sinusoid plus :math:`e^{A(t-1)}` times the initial mismatch; for
    :math:`t > 5` it is :math:`e^{A(t-5)} z(5)`.  Every constant is an exact rational.
    """
    t = time_speed_symbols()[0]
    A, Bv, coeffs = side_slip_system(which, speed)
    p = yaw_parameters()
    s = yaw_symbols()
    tau = p[s["tau"]]
    gss = gamma_ss_at(speed)
    delta0, omega = p[s["delta_amp"]], p[s["omega_steer"]]
    u = sp.Symbol("u", real=True)  # time since the steering started
    # particular solution z_p = P sin(w u) + Q cos(w u): A z_p + B delta0 sin = z_p'
    P = sp.Matrix(sp.symbols("P0 P1"))
    Q = sp.Matrix(sp.symbols("Q0 Q1"))
    zp = P * sp.sin(omega * u) + Q * sp.cos(omega * u)
    eqs = (A * zp + Bv * delta0 * sp.sin(omega * u) - zp.diff(u)).expand()
    conds = [c.coeff(f) for c in eqs for f in (sp.sin(omega * u), sp.cos(omega * u))]
    sol = sp.solve(conds, list(P) + list(Q), dict=True)[0]
    zp = zp.subs(sol)
    z_on = zp + (A * u).exp() * (-zp.subs(u, 0))
    z_on = sp.Matrix([sp.expand(z) for z in z_on])
    beta_on = z_on[0].subs(u, t - 1)
    gamma_on = z_on[1].subs(u, t - 1)
    z5 = z_on.subs(u, 4)
    z_tail = ((A * u).exp() * z5).applyfunc(sp.expand)
    c1 = sp.nsimplify(z_tail[0].coeff(sp.exp(coeffs.a_beta * u)))
    c2 = sp.nsimplify(z_tail[0].coeff(sp.exp(-u / tau)))
    tail_check = sp.simplify(z_tail[0] - (c1 * sp.exp(coeffs.a_beta * u) + c2 * sp.exp(-u / tau)))
    if tail_check != 0:  # the split must be exact, or the tail bound is not a proof
        raise ArithmeticError(f"tail of beta is not c1 e^(a u) + c2 e^(-u/tau): {tail_check}")
    beta_tail = (c1 * sp.exp(coeffs.a_beta * u) + c2 * sp.exp(-u / tau)).subs(u, t - 5)
    delta_t = delta0 * sp.sin(omega * (t - 1))
    res_beta = sp.simplify(sp.diff(beta_on, t) - (coeffs.a_beta * beta_on
                                                  + coeffs.a_gamma * gamma_on
                                                  + coeffs.a_delta * delta_t))
    res_gamma = sp.simplify(sp.diff(gamma_on, t) - (gss * delta_t - gamma_on) / tau)
    # the tail z(t) = exp(A (t-5)) z(5) solves the free equation by construction;
    # continuity at t = 5 closes the piecewise solution
    jump = sp.simplify(beta_tail.subs(t, 5) - beta_on.subs(t, 5))
    start = sp.simplify(sp.Abs(beta_on.subs(t, 1)) + sp.Abs(gamma_on.subs(t, 1)))
    return SteeringResponse(coeffs, beta_on, gamma_on, beta_tail, (c1, c2),
                            (res_beta, res_gamma, jump, start), sp.Rational(speed))


@dataclass(frozen=True)
class BetaBound:
    """Certified ``max_t |β(t)|`` and the time it is attained.

    ``enclosure`` is a rigorous interval for the maximum over all t ≥ 0;
    ``t_peak`` an interval that contains every maximiser on [1, 5]; ``tail_bound``
    a rigorous upper bound of |β| on t ≥ 5, shown to be below the maximum.
    """

    coefficients: BetaCoefficients
    value: float
    enclosure: tuple[float, float]
    t_peak: tuple[float, float]
    tail_bound: float
    boxes: int
    sign: int


def _max_abs_on(beta_expr: sp.Expr, lo, hi, tol) -> tuple[MaxEnclosure, int]:
    t = time_speed_symbols()[0]
    best = None
    for sign in (1, -1):
        f = ArbFunction(sign * beta_expr, (t,))
        df = ArbFunction(sp.diff(sign * beta_expr, t), (t,))
        enc = enclose_max_1d(f, df, lo, hi, tol=tol)
        if best is None or enc.lower > best[0].lower:
            best = (enc, sign)
    return best


@cache
def beta_bound(which: Coefficients = "printed", speed=30, tol: float = 1e-12) -> BetaBound:
    r"""Rigorous :math:`\max_{t \ge 0} |\beta(t)|` for the lane change.

    On :math:`t < 1`, β ≡ 0.  On :math:`[1, 5]` the closed form is bounded by branch and
    bound for both β and −β.  On :math:`t \ge 5`,
    :math:`|\beta| \le |c_1| + |c_2|` because both exponentials lie in (0, 1]
    (a_beta < 0 is checked); that bound must fall below the certified lower bound of
    the maximum, otherwise an ``ArithmeticError`` says the proof did not close.
    """
    resp = steering_response(which, speed)
    if not resp.coefficients.a_beta < 0:
        raise ArithmeticError("a_beta >= 0: (4.26) is not stable, no bound exists")
    enc, sign = _max_abs_on(resp.beta_on, 1, 5, tol)
    c1, c2 = resp.tail_coeffs
    tail = ArbFunction(sp.Abs(c1) + sp.Abs(c2), ())([])
    tail_hi = bounds(tail)[1]
    if not tail_hi < enc.lower:
        raise ArithmeticError(f"tail bound {tail_hi} does not exclude t > 5")
    mid = (enc.lower + enc.upper) / 2
    return BetaBound(resp.coefficients, mid, (enc.lower, enc.upper), enc.argmax,
                     tail_hi, enc.boxes, sign)


@cache
def lt_ratio_max(speed=30, tol: float = 1e-13) -> tuple[float, float]:
    r"""Rigorous enclosure of :math:`\max_t l_t\gamma_d(t)/V` at constant V.

    γd is the closed-form output of the filter (4.8); it does not depend on which
    (4.26) coefficients are used.  Its maximum lies on [1, 5] (γd decays after 5 s).
    """
    t = time_speed_symbols()[0]
    resp = steering_response("printed", speed)
    s = yaw_symbols()
    lt = yaw_parameters()[s["l_t"]]
    expr = lt * resp.gamma_d_on / resp.speed
    enc = enclose_max_1d(ArbFunction(expr, (t,)), ArbFunction(sp.diff(expr, t), (t,)),
                         1, 5, tol=tol)
    # after t = 5, gamma_d = gamma_d(5) exp(-(t-5)/tau) <= gamma_d(5): not larger
    at5 = bounds(ArbFunction(abs(expr.subs(t, 5)), ())([]))[1]
    if not at5 < enc.lower:
        raise ArithmeticError("gamma_d(5) is not below the maximum on [1, 5]")
    return enc.lower, enc.upper
