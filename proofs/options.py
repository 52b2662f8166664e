"""Interpretation options: every choice the seed leaves open, with its default.

The seed is a garbled extract: where it does not pin a choice down (a missing
equation, an unstated parameter, a printed value at odds with physics) the choice is
named.  Each one is an option here, grouped by section (``braking``, ``yaw``); every claim
is computed under an explicit :class:`Interpretation`, and the ledger records which one.

Examples
--------
>>> interp = default_interpretation().with_setting("yaw.rho=2")
>>> interp["yaw"]["rho"]
2.0
>>> interp["braking"]["sdc_force"]
'chord'
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from types import MappingProxyType

from vehicle_workbench.proofs.infra.errors import OptionError
from vehicle_workbench.proofs.infra.interpretation import (
    Interpretation,
    Option,
    valid_keys,
)

__all__ = ["Option", "OPTIONS", "Interpretation", "OptionError", "default_interpretation",
           "valid_keys"]


def _positive_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or value <= 0:
        raise ValueError("must be a finite number > 0")
    return value


def _nonnegative_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or value < 0:
        raise ValueError("must be a finite number >= 0")
    return value


def _unit_interval_open(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or not 0 <= value < 1:
        raise ValueError("must be a number in [0, 1)")
    return value


def _choice(default: str, choices: tuple[str, ...], doc: str) -> Option:
    return Option(default, choices, None, "one of " + ", ".join(choices), doc)


def _number(default: float, parse: Callable[[str], float], rule: str, doc: str) -> Option:
    return Option(default, None, parse, rule, doc)


OPTIONS: Mapping[str, Mapping[str, Option]] = MappingProxyType({
    "braking": MappingProxyType({
        "friction_velocity": _choice(
            "lambda_v", ("lambda_v", "v"),
            "mu(lambda, V) = [c1(1-exp(-c2 lambda)) - c3 lambda] * exp(-c4 lambda V) "
            "(lambda_v, Burckhardt/Kiencke) or * exp(-c4 V) (v)."),
        "sdc_force": _choice(
            "chord", ("chord", "secant"),
            "SDC factorisation of the braking force: chord slope E_alpha about "
            "lambda* (the form det(M12) implies) or the secant mu/lambda."),
        "bias": _choice(
            "cancel", ("cancel", "augment"),
            "Bias b(e1) handling in the SDRE: cancelled in the delta/slip rows, or an "
            "augmented decaying state e8 (the literal reading of k1)."),
        "ds_coupling": _number(
            0.0, _unit_interval_open, "a number in [0, 1)",
            "Off-diagonal c of the coupled sliding matrix D (0 = decoupled Ds)."),
        "eps": _number(
            5e-3, _positive_float, "a finite number > 0",
            "ISMC boundary-layer width epsilon (seed: 5e-3)."),
        "actuators": _choice(
            "ideal", ("ideal", "saturated"),
            "Actuators of the chapter-3 runs: ideal (the seed's reading: every command is "
            "delivered, a negative brake torque included) or saturated (each brake torque "
            "clipped to [0, 1.5 c1 Fz Rw], the steering command to |delta_S| <= 0.2 rad)."),
    }),
    "yaw": MappingProxyType({
        "tyre_units": _choice(
            "percent_degree", ("percent_degree", "ratio_radian"),
            "Magic Formula argument: 100*lambda and alpha in degrees (Pacejka-89), "
            "or the ratio and radians."),
        "mz_form": _choice(
            "physical", ("physical", "printed"),
            "Yaw moment of each wheel: the physical two-track form, or (4.3) exactly "
            "as printed (cross terms of opposite sign)."),
        "rho": _number(
            7.0, _nonnegative_float, "a finite number >= 0",
            "Switching gain rho of (4.24); not given in the seed (calibrated default)."),
        "beta_coeffs": _choice(
            "printed", ("printed", "physical"),
            "Coefficients of the side-slip equation (4.26) at V = 30: as printed "
            "(-0.90 beta - gamma_d + 0.90 delta) or derived from the parameters."),
        "controller": _choice(
            "continuous", ("continuous", "held"),
            "The RSMC/SMC control of chapter 4: evaluated continuously along the run, or "
            "held for 1 ms by a 1 kHz controller (observer and plant continuous)."),
    }),
})


def default_interpretation() -> Interpretation:
    """Every option at its default."""
    return Interpretation({}, OPTIONS)
