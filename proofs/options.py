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
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from vehicle_workbench.proofs.errors import OptionError

__all__ = ["Option", "OPTIONS", "Interpretation", "OptionError", "default_interpretation"]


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


@dataclass(frozen=True)
class Option:
    """One interpretation option.

    Parameters
    ----------
    default :
        The value used when nothing is set.
    choices :
        The allowed string values, or ``None`` for a numeric option.
    parse :
        For a numeric option, converts the text of ``--set`` to a value (raises
        ``ValueError`` with the rule on a bad value).
    rule :
        Human-readable statement of the allowed values, for error messages.
    doc :
        What the option means and where the seed is silent.
    """

    default: Any
    choices: tuple[str, ...] | None
    parse: Callable[[str], Any] | None
    rule: str
    doc: str

    def convert(self, text: str) -> Any:
        if self.choices is not None:
            if text not in self.choices:
                raise ValueError(f"must be one of {', '.join(self.choices)}")
            return text
        assert self.parse is not None
        return self.parse(text)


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


class Interpretation(Mapping[str, Mapping[str, Any]]):
    """An immutable, hashable choice of every option (usable as a cache key)."""

    def __init__(self, values: Mapping[str, Mapping[str, Any]]):
        frozen = {}
        for section, options in OPTIONS.items():
            given = dict(values.get(section, {}))
            unknown = set(given) - set(options)
            if unknown:
                raise OptionError(_unknown_key_message(f"{section}.{sorted(unknown)[0]}"))
            frozen[section] = MappingProxyType(
                {name: given.get(name, opt.default) for name, opt in options.items()})
        unknown_sections = set(values) - set(OPTIONS)
        if unknown_sections:
            raise OptionError(_unknown_key_message(sorted(unknown_sections)[0]))
        self._values = MappingProxyType(frozen)

    def __getitem__(self, section: str) -> Mapping[str, Any]:
        return self._values[section]

    def __iter__(self):
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def _key(self) -> tuple:
        return tuple((s, tuple(sorted(v.items()))) for s, v in self._values.items())

    def __hash__(self) -> int:
        return hash(self._key())

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Interpretation) and self._key() == other._key()

    def __repr__(self) -> str:
        return f"Interpretation({self.as_dict()!r})"

    def as_dict(self) -> dict[str, dict[str, Any]]:
        """Plain nested dict (the JSON ``interpretation`` field)."""
        return {s: dict(v) for s, v in self._values.items()}

    def with_setting(self, setting: str) -> Interpretation:
        """Return a copy with one ``section.option=value`` setting applied.

        Raises
        ------
        OptionError
            With one line naming the valid keys or values.
        """
        key, sep, text = setting.partition("=")
        if not sep:
            raise OptionError(f"--set expects section.option=value, got {setting!r}; "
                              f"valid keys: {', '.join(valid_keys())}")
        section, dot, name = key.strip().partition(".")
        if not dot or section not in OPTIONS or name not in OPTIONS[section]:
            raise OptionError(_unknown_key_message(key.strip()))
        option = OPTIONS[section][name]
        try:
            value = option.convert(text.strip())
        except ValueError as exc:
            raise OptionError(f"invalid value {text.strip()!r} for {section}.{name}: "
                              f"{option.rule}") from exc
        values = self.as_dict()
        values[section][name] = value
        return Interpretation(values)


def valid_keys() -> list[str]:
    """All ``section.option`` keys, sorted."""
    return sorted(f"{s}.{n}" for s, opts in OPTIONS.items() for n in opts)


def _unknown_key_message(key: str) -> str:
    return f"unknown option {key!r}; valid keys: {', '.join(valid_keys())}"


def default_interpretation() -> Interpretation:
    """Every option at its default."""
    return Interpretation({})
