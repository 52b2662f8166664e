r"""Refute controllability at once where the structure points: a coupling that vanishes on
a face or at a corner of the box.

A chain of masses whose spring :math:`k_c(1 - (p_j - p_{j+1})^2)` breaks at the corner
:math:`p_j = \tfrac12,\ p_{j+1} = -\tfrac12` is uncontrollable there and nowhere near
the centre, where a search for a rank-deficient state starts.  Before any search,
:func:`face_refutation` reads every entry of :math:`A(x)` and :math:`B(x)` that depends
on a few states, evaluates it *exactly* at the corners of the box of those states (and
at 0 where 0 lies inside), and, where it is exactly 0, tries the state made of those
values and the rational midpoint (or 0) in every other state: the exact Kalman rank
over :math:`\mathbb Q` there (:func:`~vehicle_workbench.proofs.controllability.exact_rank`)
is a proof.  The cost is a few exact ranks, whatever the size of the chain.

Examples
--------
>>> import sympy as sp
>>> p1, p2, v = sp.symbols("p1 p2 v", real=True)
>>> A = sp.Matrix([[0, 0, 1], [0, 0, 0], [0, 1 - (p1 - p2) ** 2, 0]])
>>> B = sp.Matrix([[0], [1], [0]])
>>> state = face_refutation(A, B, (p1, p2, v), [(-0.5, 0.5), (-0.5, 0.5), (-1, 1)])
>>> state.point, state.rank
({'p1': '-1/2', 'p2': '1/2', 'v': '0'}, 1)
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from vehicle_workbench.proofs.controllability._pbh import exact_rank
from vehicle_workbench.proofs.intervals import regularize

__all__ = ["FaceState", "face_refutation", "MAX_ENTRY_STATES", "MAX_TRIALS"]

#: An entry is read on its corners only when it depends on at most this many states.
MAX_ENTRY_STATES = 3
#: Exact ranks tried at most (one per distinct candidate state).
MAX_TRIALS = 64


@dataclass(frozen=True)
class FaceState:
    """A rational state of the box where the exact Kalman rank is below ``n``.

    Attributes
    ----------
    point : dict of str to str
        The state, exactly (fractions as strings).
    rank : int
        The exact rank of the Kalman matrix there.
    entry : str
        Which entry vanishes there (``A[i,j]`` or ``B[i,j]``), the structure that
        pointed at it.
    where : str
        Where that is: ``"at a corner of the box"``, ``"on a face of the box"`` or
        ``"at 0 inside the box"`` (in the entry's own states).

    Examples
    --------
    >>> FaceState({"x1": "1/2"}, 0, "B[0,0]").point["x1"]
    '1/2'
    """

    point: dict[str, str]
    rank: int
    entry: str
    where: str = ""


def _values(lo: sp.Expr, hi: sp.Expr) -> list[sp.Rational]:
    """The rational corners of an interval, and 0 when it lies strictly inside (an
    irrational bound such as -pi is no state an exact rank can be taken at)."""
    out = [v for v in (lo, hi) if v.is_Rational]
    if lo < 0 < hi:
        out.append(sp.Integer(0))
    return out


def _where(own, at, box, symbols) -> str:
    """Where the entry's own states sit: all on bounds, some, or none (all 0)."""
    bounds = [at[s] in box[symbols.index(s)] for s in own]
    if all(bounds):
        return "at a corner of the box" if len(own) > 1 else "on a face of the box"
    return "on a face of the box" if any(bounds) else "at 0 inside the box"


def _exact(value) -> sp.Expr:
    """A bound as the exact number it is: a float as its binary rational."""
    value = sp.sympify(value)
    return sp.Rational(value) if isinstance(value, sp.Float) else value


def _inside(lo: sp.Expr, hi: sp.Expr) -> sp.Rational | None:
    """0 when it lies in the interval, else a rational near its midpoint inside it."""
    if lo <= 0 <= hi:
        return sp.Integer(0)
    mid = sp.Rational(float((lo + hi) / 2))
    return mid if lo <= mid <= hi else None


def face_refutation(
    A: sp.MatrixBase,
    B: sp.MatrixBase,
    symbols: Sequence[sp.Symbol],
    domain: Sequence[tuple],
) -> FaceState | None:
    r"""A rational state on a face or corner of the box where an entry of ``A`` or ``B``
    vanishes exactly and the Kalman rank drops, or None.

    Parameters
    ----------
    A, B : sympy.Matrix
        The pair, ``n x n`` and ``n x m``, in ``symbols``.
    symbols : sequence of sympy.Symbol
        The states, in the order of ``domain``.
    domain : sequence of (number, number)
        The box, each bound taken as the exact number it is (a float as its binary
        rational; an irrational bound such as ``-pi`` gives no corner).

    Returns
    -------
    FaceState or None
        The first state (in the order of the entries, row by row, A then B) with an
        exact rank below ``n``; None when no candidate state has one.

    Examples
    --------
    An input gain that vanishes at the upper corner of its state, and one that never
    vanishes on a face (the probe does not search inside the box):

    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2", real=True)
    >>> A = sp.Matrix([[0, 1], [0, 0]])
    >>> face_refutation(A, sp.Matrix([[0], [1 - x1]]), (x1, x2), [(-1, 1), (-1, 1)]).point
    {'x1': '1', 'x2': '0'}
    >>> face_refutation(A, sp.Matrix([[0], [x1 - sp.Rational(1, 3)]]), (x1, x2),
    ...                 [(-1, 1), (-1, 1)]) is None
    True
    """
    symbols = tuple(symbols)
    box = [(_exact(lo), _exact(hi)) for lo, hi in domain]
    rest = {s: _inside(lo, hi) for s, (lo, hi) in zip(symbols, box)}
    if any(v is None for v in rest.values()):
        return None
    n = A.shape[0]
    tried: set[tuple] = set()
    for name, M in (("A", A), ("B", B)):
        for i, j in itertools.product(range(M.rows), range(M.cols)):
            entry = regularize(sp.sympify(M[i, j]))
            own = [s for s in symbols if s in entry.free_symbols]
            if not own or len(own) > MAX_ENTRY_STATES:
                continue
            ranges = [_values(*box[symbols.index(s)]) for s in own]
            for values in itertools.product(*ranges):
                at = dict(zip(own, values))
                if entry.subs(at) != 0:
                    continue
                state = {**rest, **at}
                key = tuple(state[s] for s in symbols)
                if key in tried:
                    continue
                tried.add(key)
                if len(tried) > MAX_TRIALS:
                    return None
                rank = exact_rank(A, B, symbols, list(key))
                if rank is not None and rank < n:
                    return FaceState(
                        {str(s): str(state[s]) for s in symbols},
                        rank,
                        f"{name}[{i},{j}]",
                        _where(own, at, box, symbols),
                    )
    return None
