r"""The 7-DOF yaw model of chapter 4 (the seed's model, completed where garbled), symbolic
and cached.

State :math:`x = [V, \beta, \gamma, \omega_1, \dots, \omega_4]`, input
:math:`u = [T_1, \dots, T_4]` (T > 0 brakes), known signals δ and δ̇; wheels 1 front-right,
2 front-left, 3 rear-right, 4 rear-left; :math:`\delta_{1,2} = \delta`, :math:`\delta_{3,4} = 0`,
lateral offsets :math:`l_x = (-l_t, l_t, -l_t, l_t)`, longitudinal
:math:`l_y = (l_f, l_f, -l_r, -l_r)`.

.. math::
   m\dot V &= \textstyle\sum_i F_{xi}\cos(\delta_i - \beta) - f_{yi}\sin(\delta_i - \beta)\\
   mV(\dot\beta + \gamma) &= \textstyle\sum_i F_{xi}\sin(\delta_i - \beta)
                             + f_{yi}\cos(\delta_i - \beta)\\
   J_v\dot\gamma &= \textstyle\sum_i M_{zi}, \qquad
   J_w\dot\omega_i = R_w f_{xi} - T_i \quad (4.2)

with :math:`F_{xi} = -f_{xi}`, :math:`f_{xi} = f_x(\lambda_i)`, :math:`f_{yi} = f_y(\alpha_i)`,
the slip ratio (4.6) :math:`\lambda_i = (V - R_w\omega_i)/\max\{V, R_w\omega_i\}` and the
slip angles (4.7) as printed.  The yaw moment follows the option ``mz_form``:

* ``physical``: :math:`M_{zi} = l_{yi}(F_{xi}s\delta_i + f_{yi}c\delta_i) -
  l_{xi}(F_{xi}c\delta_i - f_{yi}s\delta_i)`;
* ``printed`` (4.3): :math:`M_{zi} = l_{xi}(f_{xi}c\delta_i - f_{yi}s\delta_i) +
  l_{yi}(f_{xi}s\delta_i + f_{yi}c\delta_i)`.

The tyre forces are kept *abstract* (sympy functions ``f_x``, ``f_y`` whose derivatives
are the functions ``f_x'``, ``f_y'``) so that differentiating along the dynamics stays
small; :meth:`YawModel.concrete` substitutes the Magic Formula of
:mod:`proofs.yaw.magic_formula` (and, by default, the seed's parameter values).

The slip ratio is the ``Piecewise`` of its braking branch (:math:`V \ge R_w\omega`,
:math:`\lambda = 1 - R_w\omega/V`) and driving branch (:math:`\lambda = V/(R_w\omega) - 1`);
:func:`slip_switch_smoothness` proves the branches agree to first order on the switch
:math:`V = R_w\omega` (λ is C¹ there) and differ in the second derivative (not C²).

Examples
--------
>>> model = yaw_model("percent_degree", "physical")
>>> [str(s) for s in model.x]
['V', 'beta', 'gamma', 'omega_1', 'omega_2', 'omega_3', 'omega_4']
>>> model.rhs.has(*model.u), model.rhs[2].has(*model.u)
(True, False)
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from types import MappingProxyType
from typing import Literal

import sympy as sp

from vehicle_workbench.proofs.yaw.magic_formula import (
    TyreCurves,
    TyreUnits,
    numeric_tyre_curves,
    tyre_curves,
)
from vehicle_workbench.proofs.yaw.parameters import yaw_parameters, yaw_symbols

__all__ = [
    "MzForm",
    "ForceFunctions",
    "force_functions",
    "slip_ratio",
    "slip_switch_smoothness",
    "YawModel",
    "yaw_model",
    "YawEnvelope",
    "ENVELOPE",
    "wheel_speed",
]

MzForm = Literal["physical", "printed"]
MZ_FORMS = ("physical", "printed")
N_WHEELS = 4


@dataclass(frozen=True)
class ForceFunctions:
    """Abstract tyre-force functions: ``fx``, ``fy`` and their derivatives ``dfx``, ``dfy``.

    ``sympy.diff(fx(z), z)`` is ``dfx(z)`` (a function application, not a ``Subs``).
    """

    fx: type
    fy: type
    dfx: type
    dfy: type


def _abstract_force(name: str) -> tuple[type, type]:
    slope = type(f"{name}'", (sp.Function,), {"nargs": 1})

    def fdiff(self, argindex=1):
        return slope(self.args[0])
    force = type(name, (sp.Function,), {"nargs": 1, "fdiff": fdiff})
    return force, slope


@cache
def force_functions() -> ForceFunctions:
    """The abstract force functions (one set per process, so expressions compare equal)."""
    fx, dfx = _abstract_force("f_x")
    fy, dfy = _abstract_force("f_y")
    return ForceFunctions(fx, fy, dfx, dfy)


def slip_ratio(V: sp.Expr, omega: sp.Expr, R_w: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Piecewise]:
    r"""Slip ratio (4.6): ``(braking, driving, piecewise)``.

    .. math:: \lambda = \frac{V - R_w\omega}{\max\{V, R_w\omega\}} =
              \begin{cases} (V - R_w\omega)/V & V \ge R_w\omega \text{ (braking, } \lambda \ge 0)\\
              (V - R_w\omega)/(R_w\omega) & V < R_w\omega \text{ (driving, } \lambda < 0)\end{cases}

    The switch point takes the braking branch (both give λ = 0 there).
    """
    braking = (V - R_w * omega) / V
    driving = (V - R_w * omega) / (R_w * omega)
    return braking, driving, sp.Piecewise((braking, V >= R_w * omega), (driving, True))


@cache
def slip_switch_smoothness() -> Mapping[str, sp.Expr]:
    r"""Jumps of λ and its derivatives across the switch :math:`V = R_w\omega` (4.6).

    Returns the simplified (driving − braking) difference, evaluated at
    :math:`\omega = V/R_w`, of λ, ∂λ/∂V, ∂λ/∂ω, ∂²λ/∂ω², ∂²λ/∂V∂ω and ∂²λ/∂V².  The first
    three are ``0`` (λ is C¹: driving − braking is
    :math:`(V - R_w\omega)^2/(V R_w\omega)`, of second order), the second-order ones
    are not (λ is not C²).  Hence γ̈, which needs only first derivatives of λ, is
    continuous across the switch; φ and G are not differentiable there.
    """
    V, omega = sp.symbols("V omega", positive=True)
    R_w = yaw_symbols()["R_w"]
    braking, driving, _ = slip_ratio(V, omega, R_w)
    on_switch = {omega: V / R_w}
    jumps = {
        "lambda": driving - braking,
        "d/dV": sp.diff(driving - braking, V),
        "d/domega": sp.diff(driving - braking, omega),
        "d2/domega2": sp.diff(driving - braking, omega, 2),
        "d2/dVdomega": sp.diff(driving - braking, V, omega),
        "d2/dV2": sp.diff(driving - braking, V, 2),
    }
    out = {k: sp.simplify(v.subs(on_switch)) for k, v in jumps.items()}
    out["branch_difference"] = sp.factor(driving - braking)
    return MappingProxyType(out)


@dataclass(frozen=True)
class YawModel:
    r"""The symbolic 7-DOF model under one choice of ``tyre_units`` and ``mz_form``.

    Attributes
    ----------
    x, u :
        State and input symbols (shapes (7,) and (4,)).
    delta, delta_dot :
        The steering angle and its derivative (known signals).
    slip, slip_angle :
        λ_i (4.6, ``Piecewise``) and α_i (4.7) as expressions in ``x`` and δ.
    fx, fy :
        The abstract tyre forces :math:`f_x(\lambda_i)`, :math:`f_y(\alpha_i)`.
    yaw_moment :
        :math:`M_{zi}` in terms of the abstract forces.
    rhs :
        ẋ as a 7×1 matrix, abstract forces.
    """

    tyre_units: str
    mz_form: str
    x: tuple[sp.Symbol, ...]
    u: tuple[sp.Symbol, ...]
    delta: sp.Symbol
    delta_dot: sp.Symbol
    steer: tuple[sp.Expr, ...]
    lx: tuple[sp.Expr, ...]
    ly: tuple[sp.Expr, ...]
    slip: tuple[sp.Expr, ...]
    slip_angle: tuple[sp.Expr, ...]
    fx: tuple[sp.Expr, ...]
    fy: tuple[sp.Expr, ...]
    yaw_moment: tuple[sp.Expr, ...]
    rhs: sp.Matrix
    forces: ForceFunctions
    curves: TyreCurves

    @property
    def V(self) -> sp.Symbol:
        return self.x[0]

    @property
    def omega(self) -> tuple[sp.Symbol, ...]:
        return self.x[3:]

    def concrete(self, expr, parameters: bool = True, road=None):
        r"""Substitute the Magic Formula for the abstract forces (and the seed's values).

        With ``parameters`` the seed's values go in first, into the small abstract
        expression and into the tyre curves separately, which is much cheaper than
        substituting them into the expanded result.  ``road`` (a number or a symbol
        μ) scales every curve, :math:`f \to \mu f` (the peaks :math:`D_x`, :math:`D_y` of
        (4.4), (4.5) times μ: a road of μ times the seed's adhesion); ``None`` is the
        seed's road.
        """
        if isinstance(expr, (list, tuple)):
            return type(expr)(self.concrete(e, parameters, road) for e in expr)
        f = self.forces
        out = sp.sympify(expr)
        c = self.curves
        if parameters:
            out = out.xreplace(dict(yaw_parameters()))
            c = numeric_tyre_curves(self.tyre_units)
        curves = (c.fx_slope, c.fy_slope, c.fx, c.fy)
        if road is not None:
            curves = tuple(sp.Lambda(k.variables, road * k.expr) for k in curves)
        for fn, curve in zip((f.dfx, f.dfy, f.fx, f.fy), curves):
            out = out.replace(fn, curve)
        return out


@cache
def yaw_model(tyre_units: TyreUnits = "percent_degree",
              mz_form: MzForm = "physical") -> YawModel:
    """Build the model (cached per option pair); see the module docstring for the maths."""
    if mz_form not in MZ_FORMS:
        raise ValueError(f"unknown mz_form {mz_form!r}; one of {', '.join(MZ_FORMS)}")
    curves = tyre_curves(tyre_units)
    s = yaw_symbols()
    m, J_v, J_w = s["m"], s["J_v"], s["J_w"]
    l_f, l_r, l_t, R_w = s["l_f"], s["l_r"], s["l_t"], s["R_w"]
    V = sp.Symbol("V", positive=True)
    beta, gamma = sp.symbols("beta gamma", real=True)
    omega = sp.symbols("omega_1:5", positive=True)
    T = sp.symbols("T_1:5", real=True)
    delta, delta_dot = sp.symbols("delta delta_dot", real=True)
    steer = (delta, delta, sp.Integer(0), sp.Integer(0))
    lx = (-l_t, l_t, -l_t, l_t)
    ly = (l_f, l_f, -l_r, -l_r)
    slip = tuple(slip_ratio(V, w, R_w)[2] for w in omega)
    # (4.7) as printed: the lateral offsets l_t are neglected in the slip angles
    alpha_front = -sp.atan((l_f * gamma + V * sp.sin(beta)) / (V * sp.cos(beta))) + delta
    alpha_rear = sp.atan((l_r * gamma - V * sp.sin(beta)) / (V * sp.cos(beta)))
    alpha = (alpha_front, alpha_front, alpha_rear, alpha_rear)
    forces = force_functions()
    fx = tuple(forces.fx(lam) for lam in slip)
    fy = tuple(forces.fy(a) for a in alpha)
    Fx = tuple(-f for f in fx)  # forward force: f_x > 0 under braking slip acts rearward
    if mz_form == "physical":
        Mz = tuple(ly[i] * (Fx[i] * sp.sin(steer[i]) + fy[i] * sp.cos(steer[i]))
                   - lx[i] * (Fx[i] * sp.cos(steer[i]) - fy[i] * sp.sin(steer[i]))
                   for i in range(N_WHEELS))
    else:  # (4.3) exactly as printed, in the magnitudes f_xi
        Mz = tuple(lx[i] * (fx[i] * sp.cos(steer[i]) - fy[i] * sp.sin(steer[i]))
                   + ly[i] * (fx[i] * sp.sin(steer[i]) + fy[i] * sp.cos(steer[i]))
                   for i in range(N_WHEELS))
    longitudinal = sum(Fx[i] * sp.cos(steer[i] - beta) - fy[i] * sp.sin(steer[i] - beta)
                       for i in range(N_WHEELS))
    lateral = sum(Fx[i] * sp.sin(steer[i] - beta) + fy[i] * sp.cos(steer[i] - beta)
                  for i in range(N_WHEELS))
    rhs = sp.Matrix([longitudinal / m, lateral / (m * V) - gamma, sum(Mz) / J_v]
                    + [(R_w * fx[i] - T[i]) / J_w for i in range(N_WHEELS)])
    return YawModel(tyre_units, mz_form, (V, beta, gamma, *omega), T, delta, delta_dot,
                    steer, lx, ly, slip, alpha, fx, fy, Mz, rhs, forces, curves)


@dataclass(frozen=True)
class YawEnvelope:
    """The operating envelope of the chapter-4 checks.

    V in m/s, β in rad, γ in rad/s, wheel slip ratios, δ and δ̇ bounded by the seed's
    lane change (amplitude 0.05 rad at 1.5708 rad/s).
    """

    V: tuple[float, float] = (5.0, 40.0)
    beta: float = 0.3
    gamma: float = 1.0
    slip: float = 0.2
    delta: float = 0.05
    delta_dot: float = 0.05 * 1.5708


#: the envelope used by the property tests and the ledger's sampled evidence
ENVELOPE = YawEnvelope()


def wheel_speed(V, slip, R_w=None):
    r"""Inverse of (4.6): the ω with slip ratio λ at speed V.

    :math:`\omega = V(1 - \lambda)/R_w` for λ ≥ 0 (braking), :math:`V/(R_w(1 + \lambda))`
    for λ < 0 (driving).  Works on numbers and sympy expressions.

    >>> wheel_speed(30, 0)
    100
    """
    if R_w is None:
        R_w = yaw_parameters()[yaw_symbols()["R_w"]]
    if slip >= 0:
        return V * (1 - slip) / R_w
    return V / (R_w * (1 + slip))
