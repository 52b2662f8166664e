r"""A scenario space: discrete cells, each with a box of continuous parameters.

Falsification searches a space with both kinds of choice: which wheels fail is
discrete, when and how badly is continuous.  A :class:`Space` is a list of
:class:`Cell` s, one per combination of the discrete choices (enumerated, so each gets
its own continuous search), each with a box of named continuous parameters, its
*active* ones: a single fault has one onset and one κ, three faults three of each.
A point of the space is a :class:`Point`: the cell and the values of its parameters.

The uniform distribution of the space (the random baseline, and the probability that
the Clopper–Pearson bound speaks of) picks a cell with probability proportional to its
``weight`` (1 each: every discrete combination equally likely), then every parameter
uniformly in its range.

Examples
--------
>>> space = Space((Cell("a", (Parameter("t", 1.0, 8.0),)), Cell("b", ())))
>>> import numpy as np
>>> p = space.point(0, np.array([0.5]))
>>> p.cell, p.values
('a', {'t': 4.5})
>>> [q.cell for q in space.uniform(np.random.default_rng(0), 3)]
['b', 'a', 'a']
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from vehicle_workbench.proofs.infra.errors import FalsifyInputError

__all__ = ["Parameter", "Cell", "Point", "Space"]


@dataclass(frozen=True)
class Parameter:
    """A continuous parameter, uniform on [lo, hi] (lo = hi: fixed)."""

    name: str
    lo: float
    hi: float

    def __post_init__(self):
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo <= self.hi):
            raise FalsifyInputError(
                f"parameter {self.name}: the range must be finite with "
                f"lo <= hi, got [{self.lo}, {self.hi}]"
            )

    def at(self, u: float) -> float:
        """The value at the unit coordinate u ∈ [0, 1] (clipped)."""
        return float(self.lo + min(1.0, max(0.0, float(u))) * (self.hi - self.lo))


@dataclass(frozen=True)
class Cell:
    """One combination of the discrete choices, with its active continuous parameters.

    ``fixed`` holds the discrete choices themselves (e.g. ``{"wheels": [2, 4]}``), for
    the system that turns a point into a run and for the report.
    """

    name: str
    parameters: tuple[Parameter, ...]
    fixed: Mapping[str, Any] = field(default_factory=dict)
    weight: float = 1.0

    @property
    def dim(self) -> int:
        return len(self.parameters)


@dataclass(frozen=True)
class Point:
    """A point of the space: the cell's name and choices, and parameter values."""

    cell: str
    fixed: Mapping[str, Any]
    values: Mapping[str, float]

    def as_dict(self) -> dict:
        return {
            "cell": self.cell,
            **{k: v for k, v in self.fixed.items()},
            **{k: float(v) for k, v in self.values.items()},
        }


@dataclass(frozen=True)
class Space:
    """The cells of a scenario space."""

    cells: tuple[Cell, ...]

    def __post_init__(self):
        if not self.cells:
            raise FalsifyInputError("the scenario space has no cell")
        names = [c.name for c in self.cells]
        if len(set(names)) != len(names):
            raise FalsifyInputError(f"duplicate cells in the scenario space: {names}")

    def point(self, index: int, u: Sequence[float] | np.ndarray) -> Point:
        """The point of cell ``index`` at unit coordinates ``u`` (one per parameter)."""
        cell = self.cells[index]
        if len(u) != cell.dim:
            raise FalsifyInputError(f"cell {cell.name} has {cell.dim} parameters, got {len(u)}")
        return Point(
            cell.name, dict(cell.fixed), {p.name: p.at(v) for p, v in zip(cell.parameters, u)}
        )

    def uniform(self, rng: np.random.Generator, n: int) -> list[Point]:
        """``n`` points of the uniform distribution (cell by weight, then each parameter)."""
        w = np.array([c.weight for c in self.cells], dtype=float)
        out = []
        for _ in range(n):
            k = int(rng.choice(len(self.cells), p=w / w.sum()))
            out.append(self.point(k, rng.random(self.cells[k].dim)))
        return out

    def unit(self, point: Point) -> tuple[int, np.ndarray]:
        """The cell index and unit coordinates of a point (inverse of :meth:`point`)."""
        k = next(i for i, c in enumerate(self.cells) if c.name == point.cell)
        cell = self.cells[k]
        u = [
            (point.values[p.name] - p.lo) / (p.hi - p.lo) if p.hi > p.lo else 0.0
            for p in cell.parameters
        ]
        return k, np.array(u, dtype=float)
