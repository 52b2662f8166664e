"""Chapter-4 parameters (seed §4.3) as sympy symbols with their printed values.

Values are exact rationals of the printed decimals, so every derived number can be
traced to the seed's digits.  A lookup of a symbol that has no value raises
``KeyError``; nothing is silently filled in.

Examples
--------
>>> p = yaw_parameters()
>>> p[yaw_symbols()["m"]]
1300
"""
from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from types import MappingProxyType

import sympy as sp

__all__ = ["yaw_symbols", "yaw_parameters", "SEED_VALUES"]

#: name -> (printed value, unit, where the seed states it)
SEED_VALUES: Mapping[str, tuple[str, str, str]] = MappingProxyType({
    "m": ("1300", "kg", "§4.3"),
    "J_v": ("2000", "kg m^2", "§4.3"),
    "J_w": ("0.6", "kg m^2", "§4.3"),
    "l_f": ("1.25", "m", "§4.3"),
    "l_r": ("1.25", "m", "§4.3"),
    "l_t": ("0.8", "m", "§4.3"),
    "R_w": ("0.3", "m", "§4.3"),
    "F_z": ("3188", "N", "§4.3 (per wheel)"),
    "C_f": ("8741", "N/rad", "§4.3"),
    "C_r": ("8741", "N/rad", "§4.3"),
    "tau": ("1e-3", "s", "§4.3, filter (4.8)"),
    "k_2": ("1", "1/s", "§4.3, surface (4.22)"),
    "eta": ("1", "1/s^2", "§4.3, law (4.24)"),
    "epsilon": ("0.1", "1/s^2", "§4.3, boundary layer"),
    "a_obs": ("1", "1/s", "§4.3, observer gain a_i (4.27)"),
    "B_x": ("0.1664", "", "§4.3, Magic Formula (4.4)"),
    "C_x": ("1.65", "", "§4.3, Magic Formula (4.4)"),
    "D_x": ("3579.4", "N", "§4.3, Magic Formula (4.4)"),
    "E_x": ("0.6645", "", "§4.3, Magic Formula (4.4)"),
    "B_y": ("0.2302", "", "§4.3, Magic Formula (4.5)"),
    "C_y": ("1.3", "", "§4.3, Magic Formula (4.5)"),
    "D_y": ("3152.9", "N", "§4.3, Magic Formula (4.5)"),
    "E_y": ("-0.0412", "", "§4.3, Magic Formula (4.5)"),
    "delta_amp": ("0.05", "rad", "§4.3, steering amplitude"),
    "omega_steer": ("1.5708", "rad/s", "§4.3, steering frequency (pi/2 to 5 digits)"),
    "V_0": ("30", "m/s", "§4.3, x(0)"),
})


@cache
def yaw_symbols() -> Mapping[str, sp.Symbol]:
    """The parameter symbols, keyed by name (all real and, but E_y, positive)."""
    out = {}
    for name, (text, _, _) in SEED_VALUES.items():
        positive = not text.startswith("-")
        out[name] = sp.Symbol(name, real=True, positive=positive or None)
    return MappingProxyType(out)


@cache
def yaw_parameters() -> Mapping[sp.Symbol, sp.Rational]:
    """Exact seed values keyed by symbol."""
    syms = yaw_symbols()
    return MappingProxyType({syms[n]: sp.Rational(v[0]) for n, v in SEED_VALUES.items()})
