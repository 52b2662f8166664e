"""Random small SDC models for the soundness fuzzer, and the exact grid they are judged on.

One vocabulary, two drivers: :func:`build_model` draws every choice through a
:class:`Chooser` (a single primitive, ``integer(lo, hi)``), so the hypothesis strategy
:func:`models` and the seeded :func:`random_model` of the standalone runner produce models
of the same families.

A model is ``x' = A(x) x + B(x) u`` with ``f = A x`` (so the identity holds and b = 0),
Q diagonal with entries in {0, 1, 2}, R = I.  Entries are zero about half the time, so
that uncontrollable and undetectable pairs are common, and some models get a planted
structure: a frozen state (``x_k' = 0``, not actuated), an isolated mode
(``x_k' = c x_k``), an unactuated oscillator (``x_a' = w x_b``, ``x_b' = -w x_a``) or a
mode hidden from Q (column k of A zero off the diagonal, ``Q_kk = 0``).
"""
from __future__ import annotations

import dataclasses
import itertools
import random
from collections.abc import Sequence
from typing import Protocol, TypeVar

import sympy as sp
from hypothesis import strategies as st

T = TypeVar("T")

#: Constant entries.
CONSTANTS = (1, -1, 2, -3)
#: Polynomial entry kinds over the polynomial states (x: one state, y: another).
POLYNOMIAL = ("x", "-x", "1 + x**2", "x*y", "x - 1")
#: Trigonometric entry kinds over the trig states (domain [-pi, pi]).
TRIGONOMETRIC = ("sin(x)", "cos(x)", "1 - cos(x)")
#: Grid values per state.
POLY_GRID = tuple(sp.Integer(v) for v in (-2, -1, 0, 1, 2))
TRIG_GRID = (-sp.pi, -sp.pi / 2, sp.Integer(0), sp.pi / 2, sp.pi)
#: The most grid points judged per model.
GRID_LIMIT = 625


class Chooser(Protocol):
    """Where the random choices come from."""

    def integer(self, lo: int, hi: int) -> int:
        """An integer in ``[lo, hi]``."""


class DrawChooser:
    """Choices from a hypothesis ``draw``."""

    def __init__(self, draw):
        self.draw = draw

    def integer(self, lo: int, hi: int) -> int:
        """An integer in ``[lo, hi]`` (shrinks towards ``lo``)."""
        return self.draw(st.integers(lo, hi))


class RandomChooser:
    """Choices from a seeded :class:`random.Random`."""

    def __init__(self, rng: random.Random):
        self.rng = rng

    def integer(self, lo: int, hi: int) -> int:
        """An integer in ``[lo, hi]``."""
        return self.rng.randint(lo, hi)


def weighted(ch: Chooser, options: Sequence[tuple[T, int]]) -> T:
    """One of ``options`` (value, weight) with probability proportional to the weight."""
    options = [(v, w) for v, w in options if w > 0]
    k = ch.integer(0, sum(w for _, w in options) - 1)
    for value, w in options:
        if k < w:
            return value
        k -= w
    raise AssertionError("unreachable")


def pick(ch: Chooser, items: Sequence[T]) -> T:
    """One of ``items``, uniformly."""
    return items[ch.integer(0, len(items) - 1)]


@dataclasses.dataclass(frozen=True)
class SoundnessModel:
    """A drawn model: the sympy pieces and how it was made.

    Attributes
    ----------
    name : str
        A model name for the checker.
    states, inputs : tuple of sympy.Symbol
        ``x1..xn`` and ``u1..um`` (real).
    A, B, Q, R : sympy.ImmutableMatrix
        The factorisation and the weights.
    domain : tuple of (lo, hi)
        Exact bounds per state (ints, or ``-pi, pi`` for the trig states).
    trig_states : tuple of sympy.Symbol
        The states whose entries are trigonometric.
    family : str
        The planted structure and the B family, for the reports.
    """

    name: str
    states: tuple
    inputs: tuple
    A: sp.ImmutableMatrix
    B: sp.ImmutableMatrix
    Q: sp.ImmutableMatrix
    R: sp.ImmutableMatrix
    domain: tuple
    trig_states: tuple
    family: str

    @property
    def f(self) -> sp.Matrix:
        """The drift ``A(x) x``."""
        return sp.Matrix(self.A) * sp.Matrix(self.states)

    def domain_dict(self) -> dict:
        """``{state: (lo, hi)}``."""
        return dict(zip(self.states, self.domain))

    def describe(self) -> dict:
        """A JSON-able description (strings)."""
        return {
            "name": self.name,
            "family": self.family,
            "states": [s.name for s in self.states],
            "inputs": [u.name for u in self.inputs],
            "A": [[str(e) for e in self.A.row(i)] for i in range(self.A.rows)],
            "B": [[str(e) for e in self.B.row(i)] for i in range(self.B.rows)],
            "Q_diag": [str(self.Q[i, i]) for i in range(self.Q.rows)],
            "domain": {s.name: [str(lo), str(hi)] for s, (lo, hi) in
                       zip(self.states, self.domain)},
        }

    def __str__(self) -> str:
        d = self.describe()
        return (f"{d['name']} [{d['family']}]: A={d['A']} B={d['B']} Q=diag{d['Q_diag']} "
                f"domain={d['domain']}")


def _entry(ch: Chooser, poly_states: Sequence, trig_states: Sequence,
           zero_weight: int = 10) -> sp.Expr:
    """One matrix entry from the vocabulary (zero about half the time)."""
    kind = weighted(ch, [("zero", zero_weight), ("constant", 4),
                         ("polynomial", 4 if poly_states else 0),
                         ("trig", 4 if trig_states else 0)])
    if kind == "zero":
        return sp.Integer(0)
    if kind == "constant":
        return sp.Integer(pick(ch, CONSTANTS))
    if kind == "polynomial":
        form = pick(ch, POLYNOMIAL)
        x = pick(ch, poly_states)
        y = pick(ch, poly_states)
        return sp.sympify(form, locals={"x": x, "y": y})
    form = pick(ch, TRIGONOMETRIC)
    return sp.sympify(form, locals={"x": pick(ch, trig_states)})


def build_model(ch: Chooser, name: str = "soundness") -> SoundnessModel:
    """A random model, every choice taken from ``ch``.

    Parameters
    ----------
    ch : Chooser
        The source of choices.
    name : str
        The model's name.

    Returns
    -------
    SoundnessModel
        The drawn model.
    """
    n = weighted(ch, [(2, 4), (3, 4), (1, 1), (4, 1)])
    m = weighted(ch, [(1, 7), (2, 3)])
    states = tuple(sp.Symbol(f"x{i + 1}", real=True) for i in range(n))
    inputs = tuple(sp.Symbol(f"u{j + 1}", real=True) for j in range(m))
    trig_flags = [False] * n
    if weighted(ch, [(False, 7), (True, 3)]):
        trig_flags = [bool(ch.integer(0, 1)) for _ in range(n)]
        if not any(trig_flags):
            trig_flags[ch.integer(0, n - 1)] = True
    trig = [s for s, t in zip(states, trig_flags) if t]
    poly = [s for s, t in zip(states, trig_flags) if not t]

    A = sp.Matrix(n, n, lambda i, j: _entry(ch, poly, trig))
    b_family = weighted(ch, [("constant B", 5), ("state B", 4), ("zero B", 1)])
    if b_family == "constant B":
        B = sp.Matrix(n, m, lambda i, j: _entry(ch, (), (), zero_weight=2))
    elif b_family == "state B":
        B = sp.Matrix(n, m, lambda i, j: _entry(ch, poly, trig, zero_weight=4))
    else:
        B = sp.zeros(n, m)
    Q = [weighted(ch, [(1, 2), (0, 2), (2, 1)]) for _ in range(n)]
    if weighted(ch, [(False, 9), (True, 1)]):
        Q = [0] * n

    structure = weighted(ch, [("none", 8), ("frozen", 1), ("isolated", 2),
                              ("oscillator", 1 if n >= 2 else 0), ("hidden", 2)])
    if structure in ("frozen", "isolated"):
        k = ch.integer(0, n - 1)
        A[k, :] = sp.zeros(1, n)
        B[k, :] = sp.zeros(1, m)
        if structure == "isolated":
            A[k, k] = _entry(ch, poly, trig, zero_weight=2)
    elif structure == "oscillator":
        a = ch.integer(0, n - 1)
        b = (a + ch.integer(1, n - 1)) % n
        w = weighted(ch, [(sp.Integer(1), 3), (sp.Integer(2), 1),
                          (1 + pick(ch, poly) ** 2 if poly else sp.Integer(1), 1 if poly else 0),
                          (2 - sp.cos(pick(ch, trig)) if trig else sp.Integer(1),
                           1 if trig else 0)])
        for r in (a, b):
            A[r, :] = sp.zeros(1, n)
            B[r, :] = sp.zeros(1, m)
        A[a, b] = w
        A[b, a] = -w
    elif structure == "hidden":
        k = ch.integer(0, n - 1)
        A[:, k] = sp.zeros(n, 1)
        A[k, k] = _entry(ch, poly, trig, zero_weight=2)
        Q[k] = 0

    pi = sp.pi
    domain = tuple((-pi, pi) if t else (-2, 2) for t in trig_flags)
    family = f"{structure}, {b_family}" + (", trig" if trig else "")
    return SoundnessModel(
        name=name, states=states, inputs=inputs, A=sp.ImmutableMatrix(A),
        B=sp.ImmutableMatrix(B), Q=sp.ImmutableMatrix(sp.diag(*Q)),
        R=sp.ImmutableMatrix(sp.eye(m)), domain=domain, trig_states=tuple(trig),
        family=family)


@st.composite
def models(draw) -> SoundnessModel:
    """Hypothesis strategy: a random :class:`SoundnessModel`."""
    return build_model(DrawChooser(draw))


def random_model(rng: random.Random, name: str = "soundness") -> SoundnessModel:
    """A random :class:`SoundnessModel` from a seeded generator (for the runner)."""
    return build_model(RandomChooser(rng), name=name)


def grid_points(model: SoundnessModel) -> list[dict]:
    """The exact grid the oracle judges a proof on.

    ``{-2, -1, 0, 1, 2}`` per polynomial state, ``{-pi, -pi/2, 0, pi/2, pi}`` per trig
    state; the full product when it has at most 625 points, otherwise a deterministic
    subset of 625 that keeps every corner and the centre.

    Parameters
    ----------
    model : SoundnessModel
        The model.

    Returns
    -------
    list of dict
        ``{state: exact value}`` per point.
    """
    axes = [TRIG_GRID if s in model.trig_states else POLY_GRID for s in model.states]
    n = len(axes)
    total = 5 ** n
    if total <= GRID_LIMIT:
        return [dict(zip(model.states, p)) for p in itertools.product(*axes)]
    wanted = {tuple(c) for c in itertools.product((0, 4), repeat=n)} | {(2,) * n}
    step = (total - 1) / (GRID_LIMIT - len(wanted) - 1)
    k = 0
    while len(wanted) < GRID_LIMIT:
        index = round(k * step) % total
        digits = []
        for _ in range(n):
            index, d = divmod(index, 5)
            digits.append(d)
        wanted.add(tuple(digits))
        k += 1
    return [dict(zip(model.states, (axes[i][d] for i, d in enumerate(p))))
            for p in sorted(wanted)]
