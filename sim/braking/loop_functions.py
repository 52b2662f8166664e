r"""Fused scalar generated functions for the braking closed loop (one call per evaluation).

The simulator evaluates the plant at every Dormand–Prince stage and the SDC pair once
per controller tick, always at one state.  Separate numpy calls of
:mod:`sim.braking.functions` would repeat the common subexpressions (the friction curve)
and pay numpy's per-scalar overhead.  Here the same sympy matrices of
:func:`proofs.braking.model.braking_model` are lambdified *together* with ``cse=True``
into plain ``math`` code on Python floats (:math:`\phi_0(x) = \mathrm{expm1}(x)/x`,
the only ``exp_moment`` the model uses, in scalar form):

- ``plant(x, p)`` = :math:`[f_1(e_1);\ g]`, :math:`g = (G_{1,40}, G_{1,51}, G_{1,62},
  G_{1,73})` the only nonzero entries of :math:`G_1` (the structure C3.M.zero_block and
  C3.M21 prove: :math:`G_1[3{:}7, :] = \mathrm{diag}(g)`, zero elsewhere);
- ``pair(x, p)`` = :math:`[\mathrm{vec}\,A_1(e_1);\ b(e_1);\ g]`.

``tests/test_braking_sim.py`` checks both against :mod:`sim.braking.functions` and sympy.
Scalar ``math`` raises instead of returning inf/NaN (``OverflowError``,
``ZeroDivisionError``, ``ValueError``): the simulator records that as a non-finite stop.

Examples
--------
>>> import numpy as np
>>> lf = loop_functions("lambda_v", "chord")
>>> x = np.array([30, 0, 0, 1e-4, -0.1, -0.1, -0.1])
>>> f1, g = lf.plant(x)
>>> A1, b, g2 = lf.pair(x)
>>> bool(np.allclose(A1 @ x + b, f1) and np.array_equal(g, g2))
True
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from vehicle_workbench.proofs.braking.friction import exp_moment
from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import DERIVED, braking_symbols
from vehicle_workbench.sim.braking.functions import PARAMETER_NAMES, braking_functions

__all__ = ["LoopFunctions", "loop_functions", "G1_ENTRIES", "MATH_FUNCTIONS"]

#: the (row, column) of the nonzero entries of G1, in input order
G1_ENTRIES: tuple[tuple[int, int], ...] = ((3, 0), (4, 1), (5, 2), (6, 3))


def _phi0(n, x):
    """Scalar phi_0(x) = (e^x - 1)/x, phi_0(0) = 1 (the model only uses n = 0)."""
    if n != 0:
        raise ValueError("only exp_moment(0, x) is generated in scalar form")
    return math.expm1(x) / x if x != 0 else 1.0


#: ``sympy.lambdify`` modules entry for the scalar code
MATH_FUNCTIONS = {"exp_moment": _phi0}


@dataclass(frozen=True)
class LoopFunctions:
    """Fused generated functions of one (``friction_velocity``, ``sdc_force``).

    ``plant_list(x, p)`` and ``pair_list(x, p)`` take and return Python lists (the
    simulator's hot path); ``plant`` and ``pair`` wrap them in arrays.
    """

    friction_velocity: str
    sdc_force: str
    default: list
    plant_list: Callable
    pair_list: Callable

    def plant(self, x, p=None) -> tuple[np.ndarray, np.ndarray]:
        """``(f1 (7,), g (4,))`` at ``x``; ``G1 @ u = [0, 0, 0, g * u]``."""
        out = np.array(self.plant_list(np.asarray(x, float).tolist(),
                                       self.default if p is None else list(p)))
        return out[:7], out[7:]

    def pair(self, x, p=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(A1 (7, 7), b (7,), g (4,))`` at ``x``."""
        out = np.array(self.pair_list(np.asarray(x, float).tolist(),
                                      self.default if p is None else list(p)))
        return out[:49].reshape(7, 7), out[49:56], out[56:]


@cache
def loop_functions(friction_velocity: str = "lambda_v", sdc_force: str = "chord"
                   ) -> LoopFunctions:
    """Generate the fused functions (from the same expressions as
    :func:`sim.braking.functions.braking_functions`)."""
    model = braking_model(friction_velocity, sdc_force)
    syms = braking_symbols()
    loads = {syms[n]: sp.sympify(f, locals=dict(syms)) for n, (f, _) in DERIVED.items()}
    params = tuple(syms[n] for n in PARAMETER_NAMES)
    g = [model.G1[r, c] for r, c in G1_ENTRIES]
    rest = model.G1.copy()
    for r, c in G1_ENTRIES:
        rest[r, c] = 0
    if not rest.is_zero_matrix:
        raise ValueError("G1 has nonzero entries outside G1_ENTRIES")
    used = {a.args[0] for a in sp.Matrix.vstack(model.f1, model.A1.reshape(49, 1),
                                                 model.b).atoms(exp_moment)}
    if used - {0}:
        raise ValueError(f"the model uses exp_moment orders {sorted(used)}; only 0 is scalar")

    def gen(exprs):
        return sp.lambdify((model.states, params), [e.xreplace(loads) for e in exprs],
                           modules=[MATH_FUNCTIONS, "math"], cse=True)

    return LoopFunctions(friction_velocity, sdc_force,
                         braking_functions(friction_velocity, sdc_force).default.tolist(),
                         gen(list(model.f1) + g), gen(list(model.A1) + list(model.b) + g))
