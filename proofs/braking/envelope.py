r"""The rigorous controllability certificate of (A1, G1) over the operating envelope.

Envelope: :math:`V_x \in [0.5, 35]` m/s, :math:`\delta \in [-0.2, 0.2]` rad,
:math:`\lambda_f, \lambda_{rr}, \lambda_{rl} \in [0, 1]`; :math:`V_y, \gamma` are free
(no certified statement below depends on them, except the counterexample states, which
name them).

**Proof.** (A1, G1) is controllable wherever one of the four block-triangular
M-constructions has :math:`\det M_{12} \ne 0` (:func:`proofs.braking.controllability.
m12_determinants`).  Each determinant factors into a nonzero constant, a power of
:math:`V_x`, slopes :math:`E_\alpha = F_{z\alpha}D(\lambda_\alpha, V_x)` and
:math:`\sin\delta` or :math:`\cos\delta`; every factor is proved nonzero by branch and
bound over its own low-dimensional box (:func:`proofs.intervals._sign.certify_sign`):
:math:`D` over :math:`(\lambda, V_x)` (one certificate serves all three wheels: the
wheels differ by the constant :math:`F_{z\alpha} > 0`), :math:`\cos\delta` and
:math:`\mathrm{sinc}\,\delta` over δ (so :math:`\sin\delta = \delta\,\mathrm{sinc}\,\delta`
vanishes only on the null set δ = 0, which the seed's δ = 0 construction covers).  The
certified share of the envelope is the exact volume of the union over the
constructions of the intersections of the proved factor sets: with :math:`p(V)` the
proved share of slip ratios at speed :math:`V` (piecewise constant on the proved boxes),
the seed's M alone certifies :math:`\int p^3`, the four together
:math:`\int [p^3 + 3p^2(1-p)]` (any two nonzero slopes suffice).

**Counterexamples.** Where the slopes vanish, :func:`proofs.braking.controllability.
uncontrollable_families` gives the PBH families; each is instantiated at concrete
states with the slope zeros enclosed by interval Newton (:mod:`proofs.braking.chord_slope`), and
replayed at 50 digits: :math:`|w^T[A_1 - sI, G_1]|` at the state is reported.

Examples
--------
>>> cert = envelope_certificate("v", "secant", max_boxes=2000)
>>> cert.fraction, cert.counterexamples
(1.0, ())
"""
from __future__ import annotations

import bisect
import itertools
import time
from dataclasses import dataclass, field
from functools import cache

import flint
import sympy as sp

from vehicle_workbench.proofs.braking.chord_slope import (
    RootEnclosure,
    ZeroSet,
    enclose_root,
    slip_symbol,
    slope_function,
    zero_set,
)
from vehicle_workbench.proofs.braking.controllability import (
    chapter3_symbolic,
    uncontrollable_families,
)
from vehicle_workbench.proofs.braking.friction import v_critical
from vehicle_workbench.proofs.braking.model import WHEELS, braking_model
from vehicle_workbench.proofs.braking.parameters import (
    ENVELOPE,
    braking_parameters,
    braking_symbols,
)
from vehicle_workbench.proofs.intervals import ArbFunction, SignCertificate, bounds, certify_sign

__all__ = ["FactorCertificate", "Counterexample", "EnvelopeCertificate",
           "envelope_certificate", "certify_on_envelope", "replay_counterexample",
           "speed_profile", "union_fraction"]


@dataclass(frozen=True)
class FactorCertificate:
    """A sign certificate of one factor over the envelope variables it depends on."""

    name: str
    expr: sp.Expr
    variables: tuple[str, ...]
    certificate: SignCertificate

    @property
    def proved_nonzero(self) -> bool:
        return self.certificate.sign is not None


def _domain_of(sym: sp.Symbol) -> tuple[float, float]:
    name = str(sym)
    if name in ("V_x", "delta"):
        return ENVELOPE[name]
    if name in ("e5", "e6", "e7"):
        ls = float(braking_parameters()[braking_symbols()["lambda_star"]])
        lo, hi = ENVELOPE["lambda"]
        return lo - ls, hi - ls
    raise ValueError(f"{name} is not an envelope variable")


def certify_on_envelope(name: str, expr: sp.Expr, max_boxes: int = 4000) -> FactorCertificate:
    """Certify the sign of ``expr`` (states and parameters) over the envelope variables
    it contains (V_x, delta, e5..e7; seed parameters substituted)."""
    expr = sp.sympify(expr).xreplace(braking_parameters())
    syms = tuple(sorted(expr.free_symbols, key=str))
    cert = certify_sign(expr, syms, [_domain_of(s) for s in syms], max_boxes=max_boxes)
    return FactorCertificate(name, expr, tuple(map(str, syms)), cert)


def speed_profile(cert: SignCertificate) -> tuple[tuple[float, float, float], ...]:
    """``(v_lo, v_hi, p)``: the share p of slip ratios proved, per speed cell.

    ``cert`` is over ``(lambda, V_x)``; the cells are the common refinement of the
    proved boxes' speed intervals, so p is exact on each cell.
    """
    v_lo, v_hi = cert.domain.lows[1], cert.domain.highs[1]
    lam_width = cert.domain.highs[0] - cert.domain.lows[0]
    cuts = sorted({v_lo, v_hi, *(b.lows[1] for b, _ in cert.proved_boxes),
                   *(b.highs[1] for b, _ in cert.proved_boxes)})
    acc = [0.0] * len(cuts)
    for box, _ in cert.proved_boxes:
        w = box.highs[0] - box.lows[0]
        acc[bisect.bisect_left(cuts, box.lows[1])] += w
        acc[bisect.bisect_left(cuts, box.highs[1])] -= w
    out, running = [], 0.0
    for k in range(len(cuts) - 1):
        running += acc[k]
        out.append((cuts[k], cuts[k + 1], min(running / lam_width, 1.0)))
    return tuple(out)


def union_fraction(profile, requirements: list[frozenset[int]]) -> float:
    """Share of the (V, λf, λrr, λrl) box where, for some requirement set S, every
    slope in S is proved nonzero (the λ's independent, each proved with share p(V))."""
    total = profile[-1][1] - profile[0][0]
    acc = 0.0
    for lo, hi, p in profile:
        prob = 0.0
        for pattern in itertools.product((0, 1), repeat=3):
            proved = frozenset(k for k in range(3) if pattern[k])
            if any(req <= proved for req in requirements):
                prob += p ** len(proved) * (1 - p) ** (3 - len(proved))
        acc += (hi - lo) * prob
    return acc / total


@dataclass(frozen=True)
class Counterexample:
    r"""A concrete state in the envelope where (A1, G1) is not controllable.

    ``state`` maps the state names to exact numbers or 50-digit Floats (the slip
    errors :math:`e = \lambda_0 - \lambda^*` of the enclosed slope zeros); ``roots`` the
    enclosures of those zeros; ``eigenvalue`` the uncontrollable mode, ``stabilizable``
    whether it is stable; ``residual`` the 50-digit upper bound of
    :math:`\max|w^T[A_1 - sI, G_1]|` at the state (0 up to the root's 50 digits).
    """

    family: str
    note: str
    state: dict
    eigenvalue: float
    stabilizable: bool
    roots: tuple[RootEnclosure, ...]
    residual: float

    def as_floats(self) -> dict[str, float]:
        return {k: float(v) for k, v in self.state.items()}


@dataclass(frozen=True)
class EnvelopeCertificate:
    """The outcome of :func:`envelope_certificate` (see the module docstring).

    ``fraction`` (any of the four M-constructions) and ``fraction_seed`` (the seed's M
    alone) are certified shares of the 5-D envelope; ``requirements`` lists, per
    construction, the slopes that must be nonzero; ``det_zero_states`` are states where
    the seed's :math:`\\det M_{12} = 0` but another construction proves controllability;
    ``slope_range`` a rigorous enclosure of the slope per unit load over the envelope
    (hull over every box of the slope certificate).
    """

    friction: str
    sdc_force: str
    slope: ZeroSet
    factors: dict
    requirements: dict
    profile: tuple
    fraction_seed: float
    fraction: float
    delta0_speed_factor: FactorCertificate
    bias_first_row: FactorCertificate
    det_zero_states: tuple
    counterexamples: tuple[Counterexample, ...]
    slope_range: tuple[float, float]
    boxes: int
    seconds: float = field(compare=False, default=0.0)


def _requirements(friction: str, sdc_force: str, factors: dict) -> dict:
    """Per M-construction: the slope indices its determinant needs nonzero, or None
    when one of its δ-factors is not proved nonzero a.e. (read off ``factor_list``).

    Also checks what the combination rests on: every other factor is a power of
    :math:`V_x > 0` or a nonzero constant, and each model slope is exactly
    :math:`F_{z\alpha}` times the certified slope function.
    """
    slip = slip_symbol()
    sym = chapter3_symbolic(friction, sdc_force)
    model = braking_model(friction, sdc_force)
    delta, Vx = model.states[3], model.states[0]
    params = braking_parameters()
    ls = braking_symbols()["lambda_star"]
    for a, E in enumerate(model.E):
        load = braking_symbols()[f"F_z{WHEELS[a]}"]
        per_load = (model.slope_values[E] / load).xreplace({model.states[4 + a]: slip - ls})
        if sp.simplify(per_load.xreplace(params) - slope_function(friction, sdc_force)) != 0:
            raise ArithmeticError(f"E{a + 1} is not F_z times the certified slope")
    out = {}
    for name, det in sym.determinants.items():
        num, den = sp.fraction(det.xreplace(params))
        needs, ok = set(), True
        (c_num, f_num), (c_den, f_den) = sp.factor_list(num), sp.factor_list(den)
        if c_num == 0 or c_den == 0:
            raise ArithmeticError(f"det M12 ({name}) has a zero constant factor")
        for f, _ in f_num + f_den:
            if f in model.E:
                needs.add(model.E.index(f))
            elif f == sp.sin(delta):
                ok &= factors["sinc(delta)"].proved_nonzero  # sin = delta sinc: 0 only at 0
            elif f == sp.cos(delta):
                ok &= factors["cos(delta)"].proved_nonzero
            elif f != Vx:
                raise ArithmeticError(f"unexpected factor {f} of det M12 ({name})")
        out[name] = frozenset(needs) if ok else None
    return out


def replay_counterexample(friction: str, sdc_force: str, family_name: str,
                          state: dict, dps: int = 50, bias: str = "cancel") -> float:
    r"""Upper bound of the largest entry of the PBH residual at ``state``, in arb at
    ``dps`` digits, with the family's :math:`w, s` and the explicit model.

    ``cancel``: :math:`w^T[A_1 - sI, G_1]`.  ``augment``: the pair
    :math:`(A, B)` of the extra state :math:`e_8` (at :math:`e_8 = 1`), with the left
    vector :math:`[w, w_8]`, :math:`w_8 = w^Tb/(e_8(k_1 + s))`: the mode stays
    uncontrollable in the augmented pair.
    """
    model = braking_model(friction, sdc_force)
    fam = next(f for f in uncontrollable_families(friction, sdc_force) if f.name == family_name)
    sub = {s: sp.nsimplify(state[str(s)]) if isinstance(state[str(s)], float)
           else state[str(s)] for s in model.states}
    s = fam.eigenvalue
    if bias == "cancel":
        row = fam.w * sp.Matrix.hstack(model.A1 - s * sp.eye(7), model.G1)
    elif bias == "augment":
        k1 = braking_symbols()["k_1"]
        w8 = (fam.w * model.b)[0, 0] / (model.e8 * (k1 + s))
        row = sp.Matrix.hstack(fam.w, sp.Matrix([[w8]])) * sp.Matrix.hstack(
            model.A_aug - s * sp.eye(8), model.B_aug)
        sub[model.e8] = sp.Integer(1)
    else:
        raise ValueError(f"unknown bias option {bias!r}")
    row = row.xreplace(braking_parameters())
    worst = 0.0
    with flint.ctx.workdps(dps + 10):
        for entry in row:
            if entry == 0:
                continue
            ball = ArbFunction(entry.xreplace(sub), ())([])
            worst = max(worst, float(ball.abs_upper()))
    return worst


def _speeds(friction: str, fam, slope: ZeroSet) -> list[tuple[sp.Expr, str, bool]]:
    """Representative speeds of a family: ``(speed, why, root_is_lambda_star)``."""
    params = braking_parameters()
    Vx = braking_model().states[0]
    if Vx in fam.conditions:
        return [(sp.nsimplify(fam.conditions[Vx].xreplace(params)), "speed fixed by PBH",
                 False)]
    out = [(sp.Integer(30), "the seed's initial speed", False)]
    if slope.v_critical is not None:
        out.insert(0, (v_critical().xreplace(params),
                       "V_c, every wheel at lambda* (the SDRE's target slip)", True))
    return out


def _counterexamples(friction: str, sdc_force: str, slope: ZeroSet) -> tuple:
    slip = slip_symbol()
    if not slope.has_zeros:
        return ()
    model = braking_model(friction, sdc_force)
    params = braking_parameters()
    ls = params[braking_symbols()["lambda_star"]]
    v_lo, v_hi = ENVELOPE["V_x"]
    gamma = model.states[2]
    out = []
    for fam in uncontrollable_families(friction, sdc_force):
        for speed, why, at_target in _speeds(friction, fam, slope):
            if not v_lo <= float(speed) <= v_hi:
                continue
            root = enclose_root(friction, speed, sdc_force)
            if root is None:
                continue
            if at_target:  # exact: D(lambda*, V_c) = d mu/d lambda (lambda*, V_c) = 0
                exact = slope_function(friction, sdc_force).xreplace(
                    {slip: ls, model.states[0]: speed})
                if sp.simplify(exact) != 0 or not root.lo <= ls <= root.hi:
                    raise ArithmeticError("the slope does not vanish at (lambda*, V_c)")
                e_zero = sp.Integer(0)
            else:
                e_zero = root.value - ls
            state = {str(s): sp.Integer(0) for s in model.states}
            state["V_x"] = speed
            state["gamma"] = sp.nsimplify(fam.conditions.get(gamma, 0)).xreplace(params)
            for k in fam.zero_slopes:
                state[f"e{5 + k}"] = e_zero
            residual = replay_counterexample(friction, sdc_force, fam.name, state)
            out.append(Counterexample(
                fam.name, f"{why}; slopes of {', '.join(WHEELS[k] for k in fam.zero_slopes)} "
                f"at their zero lambda_0 = {root.mid:.12g}", state,
                float(fam.eigenvalue.xreplace(params)), fam.stabilizable, (root,), residual))
    return tuple(out)


def envelope_certificate(friction: str = "lambda_v", sdc_force: str = "chord",
                         max_boxes: int = 20_000) -> EnvelopeCertificate:
    """Certify controllability of (A1, G1) over the envelope (see the module docstring).

    ``max_boxes`` is the budget of the slope certificate (the only factor with zeros);
    the result is deterministic for a given budget and memoised.
    """
    return _envelope_certificate(friction, sdc_force, int(max_boxes))


@cache
def _envelope_certificate(friction: str, sdc_force: str, max_boxes: int
                          ) -> EnvelopeCertificate:
    start = time.perf_counter()
    slope = zero_set(friction, sdc_force, max_boxes)
    delta = braking_model(friction, sdc_force).states[3]
    factors = {"sinc(delta)": certify_on_envelope("sinc(delta)", sp.sinc(delta)),
               "cos(delta)": certify_on_envelope("cos(delta)", sp.cos(delta))}
    sym = chapter3_symbolic(friction, sdc_force)
    speed_factor = certify_on_envelope("delta=0 construction: speed factor",
                                       sym.delta0.speed_factor)
    bias = certify_on_envelope("b_1 (V_x row of the bias)", sym.stabilizability.b_first)
    requirements = _requirements(friction, sdc_force, factors)
    if slope.certificate.sign is not None:
        v_lo, v_hi = ENVELOPE["V_x"]
        profile = ((v_lo, v_hi, 1.0),)
    else:
        profile = speed_profile(slope.certificate)
    usable = [r for r in requirements.values() if r is not None]
    seed = requirements["delta_S"]
    fraction_seed = union_fraction(profile, [seed]) if seed is not None else 0.0
    fraction = union_fraction(profile, usable) if usable else 0.0
    det_zero = tuple({"V_x": r.speed, "lambda_f": r.mid, "why": "E1 = 0 (seed's det M12 = 0)"}
                     for r in slope.roots)
    boxes = (slope.certificate.boxes + sum(f.certificate.boxes for f in factors.values())
             + speed_factor.certificate.boxes + bias.certificate.boxes)
    cex = _counterexamples(friction, sdc_force, slope)
    return EnvelopeCertificate(
        friction, sdc_force, slope, factors, requirements, profile, fraction_seed, fraction,
        speed_factor, bias, det_zero, cex, _slope_range(friction, sdc_force, slope), boxes,
        time.perf_counter() - start)


def _slope_range(friction: str, sdc_force: str, slope: ZeroSet) -> tuple[float, float]:
    slip = slip_symbol()
    f = ArbFunction(slope_function(friction, sdc_force),
                    (slip, braking_model().states[0]))
    lo, hi = float("inf"), -float("inf")
    boxes = [b for b, _ in slope.certificate.proved_boxes] + list(slope.certificate.undecided)
    for box in boxes:
        b_lo, b_hi = bounds(f(box.balls()))
        lo, hi = min(lo, b_lo), max(hi, b_hi)
    return lo, hi

