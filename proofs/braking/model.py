r"""The chapter-3 braking model and its SDC factorisation (3.4)/(3.6), symbolically.

State :math:`e_1 = [V_x, V_y, \gamma, \delta, e_5, e_6, e_7]`,
:math:`e_{4+\alpha} = \lambda_\alpha - \lambda^*` (α = f, rr, rl), input
:math:`u = [\delta_S, T_f, T_{rr}, T_{rl}]`; :math:`\dot e_1 = f_1(e_1) + G_1(e_1)u`
with (the seed's (3.1)-(3.3), completed where the extract is garbled)

.. math::
    \dot V_x &= V_y\gamma + [-F_{xf}\cos\delta - F_{yf}\sin\delta - F_{xrr} - F_{xrl}]/m\\
    \dot V_y &= -V_x\gamma + [-F_{xf}\sin\delta + F_{yf}\cos\delta + F_{yrr} + F_{yrl}]/m\\
    \dot\gamma &= [l_1(-F_{xf}\sin\delta + F_{yf}\cos\delta) - l_2(F_{yrr} + F_{yrl})
                   + l_3(F_{xrl} - F_{xrr})]/J_v\\
    \dot\delta &= (\delta_S - \delta)/\tau, \qquad
    \dot\lambda_\alpha = \frac{-R_w^2F_{x\alpha} + R_wT_\alpha}{J_wV_x}
                         + (1 - \lambda_\alpha)\frac{\dot V_x}{V_x},

:math:`F_{x\alpha} = \mu(\lambda_\alpha, V_x)F_{z\alpha}`,
:math:`F_{yf} = C_f(\delta - (V_y + l_1\gamma)/V_x)`,
:math:`F_{y\alpha} = -C_\alpha(V_y - l_2\gamma)/V_x`.

**SDC factorisation** :math:`f_1(e_1) = A_1(e_1)e_1 + b(e_1)` on
:math:`V_x > 0`: each braking force is split as :math:`F_{x\alpha} = F^0_\alpha +
E_\alpha e_{4+\alpha}`, with ``sdc_force``

- ``chord``: :math:`F^0_\alpha = \mu(\lambda^*, V_x)F_{z\alpha}`,
  :math:`E_\alpha = F_{z\alpha}[\mu(\lambda_\alpha) - \mu(\lambda^*)]/e_{4+\alpha}`;
- ``secant``: :math:`E_\alpha = S_\alpha = F_{z\alpha}\mu(\lambda_\alpha)/\lambda_\alpha`,
  :math:`F^0_\alpha = S_\alpha\lambda^*`

(:mod:`proofs.braking.friction`; both are entire in the state).  Every force is a *linear form*
``row · e1 + bias``; the product :math:`V_y\gamma` goes to the :math:`V_y` column
(coefficient γ), :math:`-V_x\gamma` to the γ column (coefficient :math:`-V_x`),
:math:`F_{y}` by its linear dependence on :math:`V_y, \gamma, \delta`, the
:math:`F^0` parts to :math:`b`, and the slip rows are
:math:`(1 - e_{4+\alpha} - \lambda^*)/V_x` times the :math:`V_x` row plus
:math:`-R_w^2E_\alpha/(J_wV_x)` on the diagonal (Appendix 3.A's
":math:`a_{i3} = 1 - e_i - \lambda^*`").  The abstract symbols ``E1, E2, E3`` stand for
the slope of either factorisation, so the structural proofs hold for both.

:func:`sdc_identity` proves :math:`A_1e_1 + b \equiv f_1`; :mod:`proofs.braking.controllability`
works on M.

Examples
--------
>>> model = braking_model("lambda_v", "chord")
>>> model.G1.shape, model.A1_abstract.shape
((7, 4), (7, 7))
>>> model.A1_abstract[0, 4]
-E1*cos(delta)/m
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from types import MappingProxyType

import sympy as sp

from vehicle_workbench.proofs.braking.friction import force_slope, mu, zero_test
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols

__all__ = ["WHEELS", "BrakingModel", "IdentityProof", "state_symbols", "input_symbols",
           "braking_model", "augment", "sdc_identity"]

WHEELS = ("f", "rr", "rl")


@cache
def state_symbols() -> tuple[sp.Symbol, ...]:
    """``V_x, V_y, gamma, delta, e5, e6, e7`` (V_x positive, the others real)."""
    return (sp.Symbol("V_x", positive=True),) + sp.symbols(
        "V_y gamma delta e5 e6 e7", real=True)


@cache
def input_symbols() -> tuple[sp.Symbol, ...]:
    """``delta_S, T_f, T_rr, T_rl``."""
    return sp.symbols("delta_S T_f T_rr T_rl", real=True)


@dataclass(frozen=True)
class BrakingModel:
    r"""The model under one interpretation (see the module docstring).

    Attributes
    ----------
    states, inputs :
        :math:`e_1` and :math:`u` symbols.
    F_x, E, F0 :
        Abstract longitudinal forces, slopes (``E1, E2, E3``) and base forces per
        wheel (f, rr, rl).
    f1_forces, A1_abstract, b_abstract :
        :math:`f_1` in the abstract forces; :math:`A_1, b` in ``E`` and ``F0``.
    force_values, slope_values, base_values :
        The friction model: :math:`F_{x\alpha} = \mu F_{z\alpha}`, the slopes and base
        forces of the chosen factorisation (in the states and parameters).
    f1, G1, A1, b :
        The explicit matrices (parameters still symbols).
    e8, A_aug, B_aug :
        Option ``bias = augment``: :math:`A = [[A_1, b/e_8], [0, -k_1]]`,
        :math:`B = [G_1; 0]`.
    """

    friction: str
    sdc_force: str
    states: tuple[sp.Symbol, ...]
    inputs: tuple[sp.Symbol, ...]
    F_x: tuple[sp.Symbol, ...]
    E: tuple[sp.Symbol, ...]
    F0: tuple[sp.Symbol, ...]
    f1_forces: sp.Matrix
    G1: sp.Matrix
    A1_abstract: sp.Matrix
    b_abstract: sp.Matrix
    force_values: Mapping[sp.Symbol, sp.Expr]
    slope_values: Mapping[sp.Symbol, sp.Expr]
    base_values: Mapping[sp.Symbol, sp.Expr]
    f1: sp.Matrix
    A1: sp.Matrix
    b: sp.Matrix
    e8: sp.Symbol
    A_aug: sp.Matrix
    B_aug: sp.Matrix

    @property
    def parameters(self) -> Mapping[sp.Symbol, sp.Rational]:
        """Exact seed values of every parameter symbol."""
        return braking_parameters()

    def explicit(self, expr):
        """Replace the abstract slopes and base forces by the friction model."""
        base = {k: v.xreplace(self.slope_values) for k, v in self.base_values.items()}
        return expr.xreplace(base).xreplace(self.slope_values)

    def pair(self, bias: str) -> tuple[sp.Matrix, sp.Matrix]:
        """The SDRE pair of option ``bias``: ``(A1, G1)`` (cancel) or ``(A, B)`` (augment)."""
        if bias == "cancel":
            return self.A1, self.G1
        if bias == "augment":
            return self.A_aug, self.B_aug
        raise ValueError(f"unknown bias option {bias!r}")


class _Form:
    """An affine form ``row · e1 + bias`` (row: 1x7 matrix)."""

    def __init__(self, row, bias=0):
        self.row = sp.Matrix(row).reshape(1, 7)
        self.bias = sp.sympify(bias)

    def __add__(self, other: _Form) -> _Form:
        return _Form(self.row + other.row, self.bias + other.bias)

    def __sub__(self, other: _Form) -> _Form:
        return _Form(self.row - other.row, self.bias - other.bias)

    def __rmul__(self, c) -> _Form:
        return _Form(c * self.row, c * self.bias)

    def __mul__(self, c) -> _Form:
        return _Form(c * self.row, c * self.bias)


def _unit(k: int, coeff) -> list:
    row = [0] * 7
    row[k] = coeff
    return row


@cache
def braking_model(friction_velocity: str = "lambda_v", sdc_force: str = "chord"
                  ) -> BrakingModel:
    """Build the model for one choice of ``friction_velocity`` and ``sdc_force``.

    Nothing is simplified: every entry is assembled from the affine force forms, so
    the structure (zeros, the slip-row rule) is visible and the identity is proved
    separately by :func:`sdc_identity`.
    """
    s = braking_symbols()
    Vx, Vy, gamma, delta, *e = state_symbols()
    dS, *T = input_symbols()
    m, Jv, l1, l2, l3 = (s[k] for k in ("m", "J_v", "l_1", "l_2", "l_3"))
    Cf, Crr, Crl, Rw, Jw, tau = (s[k] for k in ("C_f", "C_rr", "C_rl", "R_w", "J_w", "tau"))
    ls = s["lambda_star"]
    Fz = [s[f"F_z{w}"] for w in WHEELS]
    Fx = sp.symbols("F_xf F_xrr F_xrl", real=True)
    E = sp.symbols("E1 E2 E3", real=True)
    F0 = sp.symbols("F0_f F0_rr F0_rl", real=True)
    c, sn = sp.cos(delta), sp.sin(delta)

    # --- the dynamics in the abstract forces --------------------------------
    Fyf = Cf * (delta - (Vy + l1 * gamma) / Vx)
    Fyrr = -Crr * (Vy - l2 * gamma) / Vx
    Fyrl = -Crl * (Vy - l2 * gamma) / Vx
    vx_dot = Vy * gamma + (-Fx[0] * c - Fyf * sn - Fx[1] - Fx[2]) / m
    vy_dot = -Vx * gamma + (-Fx[0] * sn + Fyf * c + Fyrr + Fyrl) / m
    yaw_dot = (l1 * (-Fx[0] * sn + Fyf * c) - l2 * (Fyrr + Fyrl) + l3 * (Fx[2] - Fx[1])) / Jv
    slip_dot = [-Rw**2 * Fx[a] / (Jw * Vx) + (1 - ls - e[a]) * vx_dot / Vx for a in range(3)]
    f1_forces = sp.Matrix([vx_dot, vy_dot, yaw_dot, -delta / tau] + slip_dot)
    G1 = sp.zeros(7, 4)
    G1[3, 0] = 1 / tau
    for a in range(3):
        G1[4 + a, 1 + a] = Rw / (Jw * Vx)

    # --- the factorisation: every force as an affine form in e1 -------------
    fx = [_Form(_unit(4 + a, E[a]), F0[a]) for a in range(3)]
    fyf = _Form([0, -Cf / Vx, -Cf * l1 / Vx, Cf, 0, 0, 0])
    fyr = [_Form([0, -C / Vx, C * l2 / Vx, 0, 0, 0, 0]) for C in (Crr, Crl)]
    row_vx = _Form(_unit(1, gamma)) + (1 / m) * (-c * fx[0] - sn * fyf - fx[1] - fx[2])
    row_vy = _Form(_unit(2, -Vx)) + (1 / m) * (-sn * fx[0] + c * fyf + fyr[0] + fyr[1])
    row_yaw = (1 / Jv) * (l1 * (-sn * fx[0] + c * fyf) - l2 * (fyr[0] + fyr[1])
                          + l3 * (fx[2] - fx[1]))
    row_delta = _Form(_unit(3, -1 / tau))
    rows = [row_vx, row_vy, row_yaw, row_delta]
    for a in range(3):
        diag = _Form(_unit(4 + a, -Rw**2 * E[a] / (Jw * Vx)), -Rw**2 * F0[a] / (Jw * Vx))
        rows.append(((1 - e[a] - ls) / Vx) * row_vx + diag)
    A1_abs = sp.Matrix.vstack(*[r.row for r in rows])
    b_abs = sp.Matrix([r.bias for r in rows])

    # --- the friction model ---------------------------------------------------
    force_values = {Fx[a]: mu(ls + e[a], Vx, friction_velocity) * Fz[a] for a in range(3)}
    slope_values = {E[a]: Fz[a] * force_slope(e[a], Vx, friction_velocity, sdc_force)
                    for a in range(3)}
    if sdc_force == "chord":
        base_values = {F0[a]: mu(ls, Vx, friction_velocity) * Fz[a] for a in range(3)}
    else:
        base_values = {F0[a]: E[a] * ls for a in range(3)}

    def explicit(expr):
        base = {k: v.xreplace(slope_values) for k, v in base_values.items()}
        return expr.xreplace(base).xreplace(slope_values)

    A1, b = explicit(A1_abs), explicit(b_abs)
    e8 = sp.Symbol("e8", positive=True)
    A_aug, B_aug = augment(A1, b, G1, e8)
    return BrakingModel(
        friction=friction_velocity, sdc_force=sdc_force, states=(Vx, Vy, gamma, delta, *e),
        inputs=(dS, *T), F_x=Fx, E=E, F0=F0, f1_forces=f1_forces, G1=G1,
        A1_abstract=A1_abs, b_abstract=b_abs, force_values=MappingProxyType(force_values),
        slope_values=MappingProxyType(slope_values),
        base_values=MappingProxyType(base_values), f1=f1_forces.xreplace(force_values),
        A1=A1, b=b, e8=e8, A_aug=A_aug, B_aug=B_aug)


def augment(A1: sp.Matrix, b: sp.Matrix, G1: sp.Matrix, e8: sp.Symbol
            ) -> tuple[sp.Matrix, sp.Matrix]:
    r"""Option ``bias = augment``: :math:`A = [[A_1, b/e_8], [0, -k_1]]`, :math:`B = [G_1; 0]`
    (the decaying state :math:`\dot e_8 = -k_1e_8`, :math:`e_8(0) = 1`, carries the bias)."""
    k1 = braking_symbols()["k_1"]
    A = sp.Matrix(sp.BlockMatrix([[A1, b / e8], [sp.zeros(1, 7), sp.Matrix([[-k1]])]]))
    return A, sp.Matrix.vstack(G1, sp.zeros(1, G1.shape[1]))


@dataclass(frozen=True)
class IdentityProof:
    r"""The proof of :math:`A_1e_1 + b \equiv f_1` (3.4), in two exact steps.

    ``structural``: :math:`A_1e_1 + b - f_1` with every force replaced by its split
    :math:`F^0_\alpha + E_\alpha e_{4+\alpha}` (abstract symbols), after ``cancel``.
    ``force``: the scalar identities :math:`F^0_\alpha + E_\alpha e_{4+\alpha} =
    \mu(\lambda_\alpha)F_{z\alpha}` of the factorisation (:mod:`proofs.braking.friction`).
    ``augmented``: :math:`A[e_1; e_8] - [f_1; -k_1e_8]` for option ``bias = augment``.
    All three are zero exactly when the identity is proved.
    """

    structural: sp.Matrix
    force: tuple[sp.Expr, ...]
    augmented: sp.Matrix

    @property
    def residual(self) -> sp.Expr:
        """``0`` when every part vanished, else the first nonzero part."""
        for part in (*self.structural, *self.force, *self.augmented):
            if part != 0:
                return part
        return sp.Integer(0)


@cache
def sdc_identity(friction_velocity: str = "lambda_v", sdc_force: str = "chord"
                 ) -> IdentityProof:
    """Prove (3.4) for one interpretation (see :class:`IdentityProof`).

    Uses ``cancel`` on polynomial-size expressions only: the abstract forces keep the
    structural step rational in the states, and the friction curve enters through one
    scalar identity per wheel, not through the 7x7 matrix.
    """
    model = braking_model(friction_velocity, sdc_force)
    e1 = sp.Matrix(model.states)
    split = {model.F_x[a]: model.F0[a] + model.E[a] * model.states[4 + a] for a in range(3)}
    residual = model.A1_abstract * e1 + model.b_abstract - model.f1_forces.xreplace(split)
    structural = residual.applyfunc(lambda r: sp.cancel(sp.expand(r)))
    # the per-wheel split F0 + E e = mu Fz (one scalar identity in (e_alpha, V_x))
    force = tuple(_force_residual(model, a) for a in range(3))
    k1 = braking_symbols()["k_1"]
    # the augmentation does not involve the friction model: prove it on the abstract pair
    A_abs, _ = augment(model.A1_abstract, model.b_abstract, model.G1, model.e8)
    x_aug = sp.Matrix([*model.states, model.e8])
    drift = sp.Matrix.vstack(model.A1_abstract * e1 + model.b_abstract,
                             sp.Matrix([[-k1 * model.e8]]))
    augmented = (A_abs * x_aug - drift).applyfunc(lambda r: sp.cancel(sp.expand(r)))
    return IdentityProof(structural, force, augmented)


def _force_residual(model: BrakingModel, a: int) -> sp.Expr:
    r"""Residual of :math:`F^0_\alpha + E_\alpha e_\alpha = \mu(\lambda_\alpha)F_{z\alpha}`
    (divided by the load, which must cancel), reduced by
    :func:`proofs.braking.friction.zero_test`."""
    Fz = braking_symbols()[f"F_z{WHEELS[a]}"]
    lhs = model.explicit(model.F0[a] + model.E[a] * model.states[4 + a])
    per_load = sp.expand((lhs - model.force_values[model.F_x[a]]) / Fz)
    return per_load if per_load.has(Fz) else zero_test(per_load)
