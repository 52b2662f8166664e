r"""Numeric chapter-3 model: f1, G1, A1, b generated from :mod:`proofs.braking.model`.

Every function here is ``sympy.lambdify(..., cse=True)`` of the very matrices the
proofs check (the SDC identity, M, det(M12)), with the removable singularities of the
slopes evaluated through :class:`proofs.braking.friction.exp_moment` (``scipy.special.exprel``),
so :math:`A_1(e_1)` is finite at :math:`e_\alpha = 0` and :math:`\lambda_\alpha = 0`.
The normal loads are expressed through :math:`m, g, l_1, l_2`, so a parameter vector
holds only the seed's printed parameters (:data:`proofs.braking.parameters.SEED_VALUES`).

Argument order follows python-control: ``rhs(t, x, u, params)``; the others take
``(x, params)``; ``params=None`` means the seed's values.

Examples
--------
>>> fn = braking_functions()
>>> x = [30, 0, 0, 1e-4, -0.1, -0.1, -0.1]
>>> bool(abs(fn.A1(x) @ x + fn.b(x) - fn.f1(x)).max() < 1e-9)
True
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.braking.friction import NUMPY_FUNCTIONS
from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import (
    DERIVED,
    SEED_VALUES,
    braking_parameters,
    braking_symbols,
)

__all__ = ["BrakingFunctions", "braking_functions", "PARAMETER_NAMES", "seed_parameters"]

#: the parameter vector's order
PARAMETER_NAMES: tuple[str, ...] = tuple(SEED_VALUES)


def seed_parameters() -> dict[str, float]:
    """The seed's parameter values by name (floats)."""
    values = braking_parameters()
    syms = braking_symbols()
    return {n: float(values[syms[n]]) for n in PARAMETER_NAMES}


@dataclass(frozen=True)
class BrakingFunctions:
    """Generated numeric functions of one interpretation (``friction_velocity``,
    ``sdc_force``).  All return new float arrays."""

    friction_velocity: str
    sdc_force: str
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    parameter_names: tuple[str, ...]
    default: np.ndarray
    _f1: Callable
    _G1: Callable
    _A1: Callable
    _b: Callable
    _A_aug: Callable
    _slopes: Callable

    def pack(self, values: Mapping[str, float]) -> np.ndarray:
        """Parameter vector from a complete name -> value mapping.

        Raises
        ------
        KeyError
            On a missing or an unknown name (nothing is filled in).
        """
        missing = [n for n in self.parameter_names if n not in values]
        unknown = sorted(set(values) - set(self.parameter_names))
        if missing or unknown:
            raise KeyError(f"parameters missing: {missing}, unknown: {unknown}")
        return np.array([float(values[n]) for n in self.parameter_names])

    def _p(self, params) -> np.ndarray:
        if params is None:
            return self.default
        p = np.asarray(params, dtype=float)
        if p.shape != self.default.shape:
            raise ValueError(f"params must have shape {self.default.shape} (use pack())")
        return p

    def f1(self, x, params=None) -> np.ndarray:
        """Drift :math:`f_1(e_1)` (7,)."""
        return np.asarray(self._f1(x, self._p(params)), dtype=float).reshape(7)

    def G1(self, x, params=None) -> np.ndarray:
        """Input matrix :math:`G_1(e_1)` (7, 4)."""
        return np.asarray(self._G1(x, self._p(params)), dtype=float)

    def A1(self, x, params=None) -> np.ndarray:
        """SDC matrix :math:`A_1(e_1)` (7, 7)."""
        return np.asarray(self._A1(x, self._p(params)), dtype=float)

    def b(self, x, params=None) -> np.ndarray:
        """Bias :math:`b(e_1)` (7,)."""
        return np.asarray(self._b(x, self._p(params)), dtype=float).reshape(7)

    def slopes(self, x, params=None) -> np.ndarray:
        """The slopes :math:`E_1, E_2, E_3` (N per unit slip) at the state (3,)."""
        return np.asarray(self._slopes(x, self._p(params)), dtype=float).reshape(3)

    def rhs(self, t, x, u, params=None) -> np.ndarray:
        """:math:`\\dot e_1 = f_1(e_1) + G_1(e_1)u` (nominal plant; ``t`` unused)."""
        p = self._p(params)
        return self.f1(x, p) + self.G1(x, p) @ np.asarray(u, dtype=float)

    def pair(self, x, bias: str = "cancel", params=None) -> tuple[np.ndarray, np.ndarray]:
        """The SDRE pair at a state: ``(A1, G1)`` (``cancel``, x has 7 entries) or the
        augmented ``(A, B)`` (``augment``, x has 8 entries: e1 and e8)."""
        p = self._p(params)
        if bias == "cancel":
            return self.A1(x, p), self.G1(x, p)
        if bias == "augment":
            x = np.asarray(x, dtype=float)
            A = np.asarray(self._A_aug(x[:7], x[7], p), dtype=float)
            return A, np.vstack([self.G1(x[:7], p), np.zeros((1, 4))])
        raise ValueError(f"unknown bias option {bias!r}")


@cache
def braking_functions(friction_velocity: str = "lambda_v", sdc_force: str = "chord"
                      ) -> BrakingFunctions:
    """Generate the numeric functions of :func:`proofs.braking.model.braking_model`."""
    model = braking_model(friction_velocity, sdc_force)
    syms = braking_symbols()
    loads = {syms[n]: sp.sympify(f, locals=dict(syms)) for n, (f, _) in DERIVED.items()}
    params = tuple(syms[n] for n in PARAMETER_NAMES)
    x = model.states
    modules = [NUMPY_FUNCTIONS, "numpy"]

    def gen(expr, args=(x, params)):
        return sp.lambdify(args, expr.xreplace(loads), modules=modules, cse=True)

    slopes = sp.Matrix([model.slope_values[e] for e in model.E])
    default = np.array([float(braking_parameters()[s]) for s in params])
    return BrakingFunctions(
        friction_velocity, sdc_force, tuple(map(str, x)), tuple(map(str, model.inputs)),
        PARAMETER_NAMES, default, gen(model.f1), gen(model.G1), gen(model.A1), gen(model.b),
        gen(model.A_aug, (x, model.e8, params)), gen(slopes))
