"""Chapter-3 parameters (seed §3.3.2) as sympy symbols with their printed values.

Values are exact rationals of the printed decimals.  The static normal loads are
derived, not printed: :math:`F_{zf} = m g l_2/(l_1+l_2)` and
:math:`F_{zrr} = F_{zrl} = m g l_1/(2(l_1+l_2))` (static load split; not printed).  A lookup
of a symbol without a value raises ``KeyError``, and :func:`substitute` refuses to
leave a parameter symbol free: nothing is silently filled in.

Examples
--------
>>> s = braking_symbols()
>>> braking_parameters()[s["m"]]
40387/100
>>> braking_parameters()[s["F_zf"]]  # m g l2 / (l1 + l2)
2416798467/2000000
"""
from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from types import MappingProxyType

import sympy as sp

__all__ = ["SEED_VALUES", "DERIVED", "ENVELOPE", "braking_symbols", "braking_parameters",
           "substitute", "seed_weights", "initial_state"]

#: name -> (printed value, unit, where the seed states it)
SEED_VALUES: Mapping[str, tuple[str, str, str]] = MappingProxyType({
    "m": ("403.87", "kg", "§3.3.2"),
    "J_v": ("178.54", "kg m^2", "§3.3.2"),
    "l_1": ("1.39", "m", "§3.3.2 (CG to front axle)"),
    "l_2": ("0.61", "m", "§3.3.2 (CG to rear axle)"),
    "l_3": ("0.575", "m", "§3.3.2 (half rear track)"),
    "C_f": ("3885", "N/rad", "§3.3.2"),
    "C_rr": ("4050", "N/rad", "§3.3.2"),
    "C_rl": ("4050", "N/rad", "§3.3.2"),
    "R_w": ("0.21", "m", "§3.3.2"),
    "J_w": ("0.567", "kg m^2", "§3.3.2"),
    "tau": ("30", "s", "§3.3.2 (steering time constant)"),
    "k_1": ("1e-3", "1/s", "§3.3.2 (bias state decay, option bias=augment)"),
    "c_1": ("1.2801", "", "§3.3.2 (dry road)"),
    "c_2": ("23.99", "", "§3.3.2"),
    "c_3": ("0.52", "", "§3.3.2"),
    "c_4": ("0.02", "s/m", "§3.3.2"),
    "lambda_star": ("0.15", "", "§3.3.2 (all three wheels)"),
    "g": ("9.81", "m/s^2", "spec (not printed)"),
})

#: derived parameters: name -> (formula in the other names, unit)
DERIVED: Mapping[str, tuple[str, str]] = MappingProxyType({
    "F_zf": ("m*g*l_2/(l_1 + l_2)", "N"),
    "F_zrr": ("m*g*l_1/(2*(l_1 + l_2))", "N"),
    "F_zrl": ("m*g*l_1/(2*(l_1 + l_2))", "N"),
})

#: the operating envelope of the controllability certificate: speed (m/s),
#: steering angle (rad) and every wheel's slip ratio
ENVELOPE: Mapping[str, tuple[float, float]] = MappingProxyType({
    "V_x": (0.5, 35.0),
    "delta": (-0.2, 0.2),
    "lambda": (0.0, 1.0),
})


@cache
def braking_symbols() -> Mapping[str, sp.Symbol]:
    """The parameter symbols (all positive reals), keyed by name."""
    names = list(SEED_VALUES) + list(DERIVED)
    return MappingProxyType({n: sp.Symbol(n, positive=True) for n in names})


@cache
def braking_parameters() -> Mapping[sp.Symbol, sp.Rational]:
    """Exact values keyed by symbol: the seed's printed ones and the derived loads."""
    syms = braking_symbols()
    values = {syms[n]: sp.Rational(v[0]) for n, v in SEED_VALUES.items()}
    for name, (formula, _) in DERIVED.items():
        expr = sp.sympify(formula, locals=dict(syms))
        values[syms[name]] = sp.Rational(expr.subs(values))
    return MappingProxyType(values)


def substitute(expr, values: Mapping[sp.Symbol, object] | None = None):
    """Substitute parameter values; raise if a parameter symbol would stay free.

    Parameters
    ----------
    expr :
        A sympy expression or matrix in the parameter symbols (and states).
    values :
        Symbol -> value; default :func:`braking_parameters`.

    Raises
    ------
    KeyError
        Naming the parameters that have no value.
    """
    values = braking_parameters() if values is None else values
    params = set(braking_symbols().values())
    missing = sorted(str(s) for s in (expr.free_symbols & params) - set(values))
    if missing:
        raise KeyError(f"no value for parameter(s) {', '.join(missing)}")
    return expr.xreplace({k: sp.sympify(v) for k, v in values.items()})


@cache
def seed_weights() -> tuple[sp.Matrix, sp.Matrix]:
    """The SDRE weights of §3.3.2: Q = diag(1e-5, 1e-2 ×3, 1e6 ×3), R = diag(1e-1, 1 ×3)."""
    q = [sp.Rational("1e-5")] + [sp.Rational("1e-2")] * 3 + [sp.Integer(10) ** 6] * 3
    r = [sp.Rational("1e-1")] + [sp.Integer(1)] * 3
    return sp.diag(*q), sp.diag(*r)


@cache
def initial_state() -> tuple[sp.Rational, ...]:
    """e1(0) = [30, 0, 0, 1e-4, -0.1, -0.1, -0.1] (§3.3.2)."""
    return tuple(sp.Rational(v) for v in ("30", "0", "0", "1e-4", "-0.1", "-0.1", "-0.1"))
