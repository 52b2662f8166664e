"""Interpretation options: named choices, grouped by section, each with a default.

An :class:`Option` is one choice a model leaves open (a reading of a garbled equation, a
parameter the source does not state); an option table maps ``section -> name -> Option``;
an :class:`Interpretation` is an immutable, hashable choice of every option of a table,
so that every result can be computed under, and keyed by, an explicit one.  The tables
themselves belong to the models that have them (the thesis's: :mod:`proofs.options`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from vehicle_workbench.proofs.infra.errors import OptionError

__all__ = ["Option", "Interpretation", "OptionError", "valid_keys"]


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


class Interpretation(Mapping[str, Mapping[str, Any]]):
    """An immutable, hashable choice of every option of a table (usable as a cache key).

    Parameters
    ----------
    values : mapping of str to mapping of str to Any
        ``section -> option -> value`` for the options set; the others take their
        default.
    table : mapping of str to mapping of str to Option
        The option table: ``section -> option name -> Option``.

    Raises
    ------
    OptionError
        For a section or an option the table does not have.

    Examples
    --------
    >>> table = {"loop": {"gain": Option(1.0, None, float, "a number", "the gain")}}
    >>> Interpretation({}, table)["loop"]["gain"]
    1.0
    >>> Interpretation({}, table).with_setting("loop.gain=2")["loop"]["gain"]
    2.0
    """

    def __init__(
        self, values: Mapping[str, Mapping[str, Any]], table: Mapping[str, Mapping[str, Option]]
    ):
        self._table = table
        frozen = {}
        for section, options in table.items():
            given = dict(values.get(section, {}))
            unknown = set(given) - set(options)
            if unknown:
                raise OptionError(_unknown_key_message(f"{section}.{sorted(unknown)[0]}", table))
            frozen[section] = MappingProxyType(
                {name: given.get(name, opt.default) for name, opt in options.items()}
            )
        unknown_sections = set(values) - set(table)
        if unknown_sections:
            raise OptionError(_unknown_key_message(sorted(unknown_sections)[0], table))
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

    @property
    def table(self) -> Mapping[str, Mapping[str, Option]]:
        """The option table the values are a choice of."""
        return self._table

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
            raise OptionError(
                f"--set expects section.option=value, got {setting!r}; "
                f"valid keys: {', '.join(valid_keys(self._table))}"
            )
        section, dot, name = key.strip().partition(".")
        if not dot or section not in self._table or name not in self._table[section]:
            raise OptionError(_unknown_key_message(key.strip(), self._table))
        option = self._table[section][name]
        try:
            value = option.convert(text.strip())
        except ValueError as exc:
            raise OptionError(
                f"invalid value {text.strip()!r} for {section}.{name}: {option.rule}"
            ) from exc
        values = self.as_dict()
        values[section][name] = value
        return Interpretation(values, self._table)


def valid_keys(table: Mapping[str, Mapping[str, Option]]) -> list[str]:
    """All ``section.option`` keys of an option table, sorted."""
    return sorted(f"{s}.{n}" for s, opts in table.items() for n in opts)


def _unknown_key_message(key: str, table: Mapping[str, Mapping[str, Option]]) -> str:
    return f"unknown option {key!r}; valid keys: {', '.join(valid_keys(table))}"
