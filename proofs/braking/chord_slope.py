r"""Where the force slopes of the SDC factorisation vanish (the premise of Assumption 3.4).

The seed calls :math:`E_1, E_2, E_3` "three nonzero scalars".  Per unit load the chord
slope is :math:`D(\lambda, V) = [\mu(\lambda, V) - \mu(\lambda^*, V)]/(\lambda - \lambda^*)`
(:func:`proofs.braking.friction.chord_slope`), so :math:`E_\alpha = F_{z\alpha}D(\lambda_\alpha,
V_x)` vanishes wherever :math:`\mu(\lambda) = \mu(\lambda^*)` for a
:math:`\lambda \neq \lambda^*`, i.e. on the far side of the peak of the friction curve,
and at :math:`\lambda = \lambda^*` itself when the peak *is* :math:`\lambda^*`.  The peak
is :math:`\ln(c_1c_2/c_3)/c_2 \approx 0.1700`, not :math:`\lambda^* = 0.15`; under
``lambda_v`` it moves with speed and crosses :math:`\lambda^*` at
:math:`V_c = g'(\lambda^*)/(c_4 g(\lambda^*)) \approx 13.72` m/s
(:func:`proofs.braking.friction.v_critical`).

What is proved here, by interval arithmetic (arb):

- :func:`zero_set`: a branch-and-bound sign certificate of :math:`D` over
  :math:`[0, 1] \times [0.5, 35]`; :math:`D(0, V) > 0 > D(1, V)` on the two edges; and
  :math:`\partial_\lambda D < 0` on every box left undecided.  Together: for every speed
  there is exactly one :math:`\lambda_0(V) \in [0, 1]` with :math:`D = 0` (a zero with
  :math:`\partial_\lambda D < 0` is a down-crossing, and two down-crossings would need
  an up-crossing in between), and it lies in the undecided boxes.
- :func:`enclose_root`: at a given speed, an interval-Newton enclosure of
  :math:`\lambda_0(V)` (existence and uniqueness: :math:`N(X) \subset \mathrm{int}\,X`),
  to 50 digits, plus sign certificates on the rest of :math:`[0, 1]`.

The secant slope :math:`\mu/\lambda` is proved positive on the whole box.

Examples
--------
>>> root = enclose_root("v", 30)
>>> round(root.mid, 6), root.isolated
(0.193821, True)
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import flint
import numpy as np
import sympy as sp
from scipy.optimize import brentq

from vehicle_workbench.proofs.braking.friction import NUMPY_FUNCTIONS, force_slope, v_critical
from vehicle_workbench.proofs.braking.model import state_symbols
from vehicle_workbench.proofs.braking.parameters import (
    ENVELOPE,
    braking_parameters,
    braking_symbols,
)
from vehicle_workbench.proofs.intervals import (
    ArbFunction,
    SignCertificate,
    bounds,
    certify_sign,
    interval,
)

__all__ = ["slip_symbol", "slope_function", "RootEnclosure", "enclose_root", "ZeroSet",
           "zero_set", "REFERENCE_SPEEDS"]

@cache
def slip_symbol() -> sp.Symbol:
    """The real symbol λ (slip ratio) of :func:`slope_function`."""
    return sp.Symbol("lambda", real=True)


#: speeds at which the roots are enclosed for the report (m/s)
REFERENCE_SPEEDS = ("1/2", "30", "35")


@cache
def slope_function(friction: str, sdc_force: str = "chord") -> sp.Expr:
    r"""Slope per unit load :math:`E_\alpha/F_{z\alpha}` as a function of
    :math:`(\lambda, V_x)`, with the seed's parameter values (exact)."""
    slip = slip_symbol()
    ls = braking_symbols()["lambda_star"]
    Vx = state_symbols()[0]
    expr = force_slope(slip - ls, Vx, friction, sdc_force)
    return expr.xreplace(braking_parameters())


@cache
def _arb(friction: str, sdc_force: str) -> tuple[ArbFunction, ArbFunction]:
    slip = slip_symbol()
    expr = slope_function(friction, sdc_force)
    Vx = state_symbols()[0]
    return (ArbFunction(expr, (slip, Vx)),
            ArbFunction(sp.diff(expr, slip), (slip, Vx)))


@dataclass(frozen=True)
class RootEnclosure:
    r"""The unique zero :math:`\lambda_0` of the slope at one speed.

    ``lo <= lambda_0 <= hi`` rigorously (interval Newton), ``digits`` its 50-digit
    ball; ``isolated`` is True when the slope is proved nonzero on the rest of [0, 1].
    """

    speed: float
    speed_expr: sp.Expr
    lo: float
    hi: float
    digits: str
    isolated: bool

    @property
    def mid(self) -> float:
        return (self.lo + self.hi) / 2

    @property
    def value(self) -> sp.Float:
        """The root as a 50-digit sympy Float (the centre of the 50-digit ball)."""
        return sp.Float(self.digits.strip("[]").split("+/-")[0].strip(), 50)


def _newton(f: ArbFunction, df: ArbFunction, X, V) -> tuple[object, object] | None:
    r"""Interval Newton on ``X`` at speed ball ``V``.

    Returns ``(domain, root)``: a ball ``domain`` in which the root is unique (the
    first ``X`` with :math:`N(X) \subset \mathrm{int}\,X`) and a tight ball ``root``
    containing it; ``None`` when existence/uniqueness could not be shown.
    """
    domain = root = None
    for _ in range(200):
        m = flint.arb(X.mid())
        slope = df([X, V])
        if slope.contains(0):
            break
        N = m - f([m, V]) / slope
        if domain is None:
            if not X.contains_interior(N):
                return None
            domain = X
        if not X.overlaps(N):
            break
        new = N.intersection(X)
        root = new
        if new.rad() >= X.rad():
            break
        X = new
    return None if domain is None else (domain, root)


def enclose_root(friction: str, speed, sdc_force: str = "chord", dps: int = 50
                 ) -> RootEnclosure | None:
    """Enclose the zero of the slope in [0, 1] at ``speed`` (a number or exact expression).

    A float root finder (Brent) locates the sign change; interval Newton then proves a
    unique root in a small ball around it, refined at ``dps`` digits; the slope is
    proved nonzero on the rest of [0, 1] by :func:`proofs.intervals._sign.certify_sign`.
    Returns ``None`` when the slope has no sign change on [0, 1].
    """
    slip = slip_symbol()
    speed = sp.nsimplify(speed) if not isinstance(speed, sp.Basic) else speed
    expr = slope_function(friction, sdc_force)
    Vx = state_symbols()[0]
    num = sp.lambdify((slip, Vx), expr, modules=[NUMPY_FUNCTIONS, "numpy"])
    v_float = float(speed)
    lo_val, hi_val = float(num(0.0, v_float)), float(num(1.0, v_float))
    if np.sign(lo_val) == np.sign(hi_val):
        return None
    guess = brentq(lambda x: float(num(x, v_float)), 0.0, 1.0, xtol=1e-15)
    with flint.ctx.workdps(dps + 10):
        # compiled inside the context, so that the constants carry dps digits
        f = ArbFunction(expr, (slip, Vx))
        df = ArbFunction(sp.diff(expr, slip), (slip, Vx))
        V = ArbFunction(speed, ())([])
        width = 1e-6
        found = _newton(f, df, interval(max(guess - width, 0.0), min(guess + width, 1.0)), V)
        if found is None:
            return None
        domain, ball = found
        lo, hi = bounds(ball)
        digits = ball.str(dps, radius=True)
        dom_lo, dom_hi = bounds(domain)
    at_speed = expr.xreplace({Vx: speed})
    rest = [certify_sign(at_speed, (slip,), [dom], max_boxes=4000)
            for dom in ((0.0, max(dom_lo, 0.0)), (min(dom_hi, 1.0), 1.0))]
    isolated = all(c.sign is not None for c in rest)
    return RootEnclosure(v_float, speed, lo, hi, digits, isolated)


@dataclass(frozen=True)
class ZeroSet:
    r"""The zero set of the slope over :math:`(\lambda, V_x) \in [0, 1] \times [0.5, 35]`.

    Attributes
    ----------
    certificate :
        Sign certificate of the slope over the box (proved boxes, undecided leaves,
        certified sign changes).
    edges :
        Sign certificates on :math:`\lambda = 0` and :math:`\lambda = 1` (all speeds).
    decreasing :
        :math:`\partial_\lambda D < 0` proved on every undecided leaf.
    one_root_per_speed :
        The conclusion above: exactly one zero :math:`\lambda_0(V)` for every speed.
    lambda_hull :
        Outer enclosure of :math:`\{\lambda_0(V)\}` (hull of the undecided leaves), or
        ``None`` when the slope is proved of one sign.
    roots :
        50-digit enclosures of :math:`\lambda_0` at :data:`REFERENCE_SPEEDS` (and at
        :math:`V_c`, where :math:`\lambda_0 = \lambda^*`, under ``lambda_v``).
    v_independent :
        The zero set does not depend on the speed (``v``: the speed factor
        :math:`e^{-c_4V}` splits off; checked symbolically).
    v_critical :
        Enclosure of :math:`V_c` (``lambda_v``), else ``None``.
    """

    friction: str
    sdc_force: str
    certificate: SignCertificate
    edges: tuple[SignCertificate, SignCertificate]
    decreasing: bool
    one_root_per_speed: bool
    lambda_hull: tuple[float, float] | None
    roots: tuple[RootEnclosure, ...]
    v_independent: bool
    v_critical: tuple[float, float] | None

    @property
    def has_zeros(self) -> bool:
        return self.certificate.sign is None


def _decreasing_on(leaves, friction: str, sdc_force: str) -> bool:
    """∂D/∂λ < 0 on every leaf (natural enclosure, refined by branch and bound)."""
    slip = slip_symbol()
    _, df = _arb(friction, sdc_force)
    dexpr = sp.diff(slope_function(friction, sdc_force), slip)
    Vx = state_symbols()[0]
    for box in leaves:
        if bounds(df(box.balls()))[1] < 0:
            continue
        sub = certify_sign(dexpr, (slip, Vx), list(zip(box.lows, box.highs)),
                           max_boxes=400)
        if sub.sign != -1:
            return False
    return True


def zero_set(friction: str, sdc_force: str = "chord", max_boxes: int = 20_000) -> ZeroSet:
    """Certify where the slope vanishes over the envelope (see :class:`ZeroSet`).

    ``max_boxes`` is the branch-and-bound budget; the result is deterministic for a
    given budget and memoised per ``(friction, sdc_force, max_boxes)``.
    """
    return _zero_set(friction, sdc_force, int(max_boxes))


@cache
def _zero_set(friction: str, sdc_force: str, max_boxes: int) -> ZeroSet:
    slip = slip_symbol()
    expr = slope_function(friction, sdc_force)
    Vx = state_symbols()[0]
    lam_dom, v_dom = ENVELOPE["lambda"], ENVELOPE["V_x"]
    cert = certify_sign(expr, (slip, Vx), [lam_dom, v_dom], max_boxes=max_boxes)
    edges = tuple(certify_sign(expr.xreplace({slip: sp.Rational(lam)}), (Vx,), [v_dom],
                               max_boxes=2000) for lam in lam_dom)
    c4 = braking_symbols()["c_4"]
    scaled = sp.expand(sp.powsimp(expr * sp.exp(braking_parameters()[c4] * Vx)))
    v_independent = not scaled.has(Vx)
    if cert.sign is not None:
        return ZeroSet(friction, sdc_force, cert, edges, True, False, None, (), v_independent,
                       None)
    decreasing = _decreasing_on(cert.undecided, friction, sdc_force)
    one_root = decreasing and edges[0].sign == 1 and edges[1].sign == -1
    hull = (min(b.lows[0] for b in cert.undecided), max(b.highs[0] for b in cert.undecided))
    speeds = [sp.Rational(v) for v in REFERENCE_SPEEDS]
    vc = None
    if friction == "lambda_v" and sdc_force == "chord":
        vc_expr = v_critical().xreplace(braking_parameters())
        vc = bounds(ArbFunction(vc_expr, ())([]))
        speeds.insert(1, vc_expr)
    roots = tuple(r for r in (enclose_root(friction, v, sdc_force) for v in speeds)
                  if r is not None)
    return ZeroSet(friction, sdc_force, cert, edges, decreasing, one_root, hull, roots,
                   v_independent, vc)
