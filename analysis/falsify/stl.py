r"""Requirements in signal temporal logic: parsed by rtamt, evaluated twice.

A requirement is an STL formula over named signals of a run, e.g.
``always[0,10] (abs(beta) <= 0.3678)``.  It is parsed by rtamt's own grammar (ANTLR;
nothing of the text is ever evaluated as Python) and checked against a fragment that
both evaluators below implement exactly:

* predicates ``e1 <= e2``, ``<``, ``>=``, ``>`` over arithmetic terms: signals,
  constants, ``+ - * /`` and ``abs``; the robustness of ``e1 <= e2`` is ``e2 - e1``,
  of ``e1 >= e2`` ``e1 - e2`` (strict and non-strict alike, as rtamt);
* ``not``, ``and``, ``or``, ``implies`` (``-ρ``, min, max, ``max(-ρ1, ρ2)``);
* ``always[a,b]``, ``eventually[a,b]`` and their untimed forms (min and max over the
  window).

``until``, ``next`` and the past operators are refused with a message: rtamt has open
correctness reports on dense ``until`` and on discrete ``next``, and no requirement of
the workbench needs them.

**Discrete time, at the recording grid.**  Runs are monitored on the uniform grid
:math:`t_k = kh` on which both simulators record (h = ``period``, 5 ms for the
chapter-4 loop); the robustness of ``always[a,b] φ`` at :math:`t_k` is the minimum of
φ's over the samples :math:`t_j \in [t_k + a, t_k + b]`.  Chosen over dense time
because it is exact on what the simulators give (no interpolation between samples to
disagree about, where dense-time monitors differ), and because the batched simulator
holds its law on the 1 kHz tick, so the grid is the controller's own clock: an
excursion shorter than h between two samples is not seen, which the report states.
A formula must look no further than the run: its horizon (the sum of the upper
bounds along any path) is checked against the run's length when it is parsed.

The robustness at t = 0 is computed two ways, and :meth:`Requirement.robustness`
gives the workbench's own evaluator over rtamt's parse tree (vectorised over a batch
of runs, numpy), :meth:`Requirement.rtamt_robustness` rtamt's discrete-time monitor on
one run; the campaign evaluates every run with the first and every reported run with
both, and refuses a disagreement (:class:`RobustnessMismatch`).

Examples
--------
>>> req = parse_requirement("beta_bound", "always[0,1] (abs(beta) <= 0.3)",
...                         signals=("beta",), period=0.25, horizon=1.0)
>>> import numpy as np
>>> beta = np.array([[0.0, 0.1, -0.35, 0.2, 0.0]])
>>> round(float(req.robustness({"beta": beta})[0]), 12)
-0.05
>>> round(req.rtamt_robustness({"beta": beta[0]}), 12)
-0.05
"""

from __future__ import annotations

import contextlib
import io
import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from vehicle_workbench.proofs.infra.errors import FalsifyInputError, RobustnessMismatch

__all__ = [
    "Requirement",
    "parse_requirement",
    "RobustnessMismatch",
    "MATCH_TOLERANCE",
    "MAX_FORMULA_CHARS",
]

#: Largest formula accepted (characters).
MAX_FORMULA_CHARS = 2000
#: The two evaluators must agree to this (absolute) on every reported run.
MATCH_TOLERANCE = 1e-9
_UNITS = {"": 1.0, "s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}


def _rtamt():
    import warnings

    # imported when a requirement is parsed; rtamt's ANTLR 4.7 runtime imports typing.io,
    # deprecated since Python 3.8: the warning is the runtime's, not ours
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import rtamt

    return rtamt


def _spec(formula: str, signals: Sequence[str], period: float):
    rtamt = _rtamt()
    spec = rtamt.StlDiscreteTimeSpecification()
    for name in signals:
        spec.declare_var(name, "float")
    # rtamt takes the period in integral units; the grid is a whole number of us
    spec.set_sampling_period(int(round(period * 1e6)), "us", 0.1)
    spec.spec = formula
    return spec


def _bounds(node) -> tuple[float, float]:
    """A timed operator's window in seconds."""
    try:
        lo = float(node.begin) * _UNITS[str(node.begin_unit)]
        hi = float(node.end) * _UNITS[str(node.end_unit)]
    except KeyError as exc:
        raise FalsifyInputError(f"unknown time unit {exc.args[0]!r} in {node.name}") from None
    if not (0 <= lo <= hi and math.isfinite(hi)):
        raise FalsifyInputError(f"the window of {node.name} must be [a, b] with 0 <= a <= b")
    return lo, hi


_TEMPORAL = {
    "TimedAlways": "always",
    "TimedEventually": "eventually",
    "Always": "always",
    "Eventually": "eventually",
}
_BOOLEAN = {"Neg", "Conjunction", "Disjunction", "Implies"}
_ARITHMETIC = {"Addition", "Subtraction", "Multiplication", "Division", "Abs"}
_COMPARISON = {"LEQ": "<=", "LESS": "<", "GEQ": ">=", "GREATER": ">"}


def _check(node, horizon: float, used: set) -> float:
    """Check ``node`` is in the fragment; return how far ahead (s) it looks."""
    kind = type(node).__name__
    if kind in _TEMPORAL:
        reach = _bounds(node)[1] if kind.startswith("Timed") else math.inf
        return reach + _check(node.children[0], horizon, used)
    if kind in _BOOLEAN:
        return max(_check(c, horizon, used) for c in node.children)
    if kind == "Predicate":
        op = node.operator.name
        if op not in _COMPARISON:
            raise FalsifyInputError(
                f"comparison {node.name}: only <=, <, >=, > are supported (== and != have "
                f"no useful robustness over real signals)"
            )
        for c in node.children:
            _check_term(c, used)
        return 0.0
    raise FalsifyInputError(
        f"{node.name}: operator {kind} is not supported (supported: "
        f"always, eventually, not, and, or, implies, comparisons)"
    )


def _check_term(node, used: set) -> None:
    kind = type(node).__name__
    if kind == "Variable":
        used.add(node.var)
        return
    if kind == "Constant":
        if not math.isfinite(float(node.val)):
            raise FalsifyInputError(f"constant {node.name} is not finite")
        return
    if kind in _ARITHMETIC:
        for c in node.children:
            _check_term(c, used)
        return
    raise FalsifyInputError(
        f"{node.name}: {kind} is not supported inside a comparison "
        f"(supported: signals, numbers, + - * /, abs)"
    )


@dataclass(frozen=True)
class Requirement:
    """A parsed requirement over the signals of a run sampled every ``period`` seconds.

    Attributes
    ----------
    name, formula : str
        Its name and its STL text.
    signals : tuple of str
        The signals the formula reads (a subset of those declared).
    period : float
        The sampling period h (s) of the grid the runs are monitored on.
    reach : float
        How far ahead of t = 0 the formula looks (s): at most the run's horizon.
    """

    name: str
    formula: str
    signals: tuple[str, ...]
    period: float
    reach: float
    _declared: tuple[str, ...] = field(repr=False, default=())
    _ast: Any = field(repr=False, compare=False, default=None)

    # -- the workbench's evaluator ------------------------------------------------------
    def robustness(self, signals: Mapping[str, np.ndarray]) -> np.ndarray:
        """Robustness at t = 0 of a batch of runs: ``signals[name]`` is (B, n) on the
        grid t_k = k h; returns (B,)."""
        arrays = {k: np.atleast_2d(np.asarray(signals[k], dtype=float)) for k in self.signals}
        n = {a.shape[1] for a in arrays.values()}
        if len(n) != 1:
            raise FalsifyInputError(f"the signals of {self.name} have different lengths {n}")
        return self._rho(self._ast, arrays, n.pop())[:, 0]

    def _rho(self, node, s: Mapping[str, np.ndarray], n: int) -> np.ndarray:
        kind = type(node).__name__
        if kind in _TEMPORAL:
            inner = self._rho(node.children[0], s, n)
            lo, hi = _bounds(node) if kind.startswith("Timed") else (0.0, math.inf)
            return _window(inner, lo, hi, self.period, _TEMPORAL[kind] == "always")
        if kind == "Neg":
            return -self._rho(node.children[0], s, n)
        if kind in ("Conjunction", "Disjunction", "Implies"):
            a, b = (self._rho(c, s, n) for c in node.children)
            if kind == "Implies":
                a = -a
            return np.minimum(a, b) if kind == "Conjunction" else np.maximum(a, b)
        # a predicate
        left, right = (_term(c, s) for c in node.children)
        op = _COMPARISON[node.operator.name]
        diff = right - left if op in ("<=", "<") else left - right
        return np.broadcast_to(diff, (next(iter(s.values())).shape[0], n)).astype(float)

    # -- rtamt's monitor ----------------------------------------------------------------
    def rtamt_robustness(self, signals: Mapping[str, Any]) -> float:
        """rtamt's discrete-time robustness at t = 0 of one run (``signals[name]`` (n,))."""
        spec = _spec(self.formula, self._declared, self.period)
        spec.parse()
        data = {
            k: np.asarray(signals[k], dtype=float).tolist() for k in self._declared if k in signals
        }
        n = len(next(iter(data.values())))
        # rtamt reads times in the period's unit (us): integral stamps avoid rounding
        data["time"] = [k * int(round(self.period * 1e6)) for k in range(n)]
        for k in self._declared:
            data.setdefault(k, [0.0] * n)
        return float(spec.evaluate(data)[0][1])

    def both(self, signals: Mapping[str, Any]) -> tuple[float, float]:
        """The workbench's and rtamt's robustness of one run; raise
        :class:`RobustnessMismatch` unless they agree within :data:`MATCH_TOLERANCE`."""
        own = float(self.robustness({k: np.asarray(signals[k])[None, :] for k in self.signals})[0])
        theirs = self.rtamt_robustness(signals)
        if not abs(own - theirs) <= MATCH_TOLERANCE * max(1.0, abs(own)):
            raise RobustnessMismatch(
                f"{self.name}: rtamt's robustness {theirs!r} and the workbench's {own!r} differ"
            )
        return own, theirs

    def cross_check(self, signals: Mapping[str, Any]) -> float:
        """The workbench's robustness of one run, checked against rtamt's (:meth:`both`)."""
        return self.both(signals)[0]


def _term(node, s: Mapping[str, np.ndarray]):
    kind = type(node).__name__
    if kind == "Variable":
        return s[node.var]
    if kind == "Constant":
        return float(node.val)
    if kind == "Abs":
        return np.abs(_term(node.children[0], s))
    a, b = (_term(c, s) for c in node.children)
    with np.errstate(divide="ignore", invalid="ignore"):
        return {
            "Addition": np.add,
            "Subtraction": np.subtract,
            "Multiplication": np.multiply,
            "Division": np.divide,
        }[kind](a, b)


def _window(x: np.ndarray, lo: float, hi: float, h: float, always: bool) -> np.ndarray:
    r"""min (always) or max over samples j with t_j ∈ [t_k + lo, t_k + hi], for every k.

    Indices a = ⌈lo/h⌉, b = ⌊hi/h⌋ (1e-9 of a sample of slack for the grid's rounding);
    samples past the end of the run are absent (a window that holds none gives ±inf,
    as an empty min/max).  Computed by scipy's running extremum filter.
    """
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    n = x.shape[1]
    a = math.ceil(lo / h - 1e-9)
    b = n - 1 if math.isinf(hi) else math.floor(hi / h + 1e-9)
    b = min(b, a + n)  # no window needs more than the run's samples
    fill = np.inf if always else -np.inf
    shifted = np.full_like(x, fill)
    if a < n:
        shifted[:, : n - a] = x[:, a:]
    w = b - a + 1
    run = minimum_filter1d if always else maximum_filter1d
    # origin -(w // 2): the window of sample k is [k, k + w - 1]
    return run(shifted, size=w, axis=1, mode="constant", cval=fill, origin=-(w // 2))


def parse_requirement(
    name: str, formula: str, *, signals: Sequence[str], period: float, horizon: float
) -> Requirement:
    """Parse and check a requirement.

    Parameters
    ----------
    name : str
        Its name (reports, files).
    formula : str
        The STL text (rtamt's syntax, discrete time, bounds in seconds).
    signals : sequence of str
        The signals a run offers; the formula may read any of them.
    period : float
        The grid's sampling period h (s).
    horizon : float
        The runs' length (s): the formula may not look past it.

    Returns
    -------
    Requirement
        The requirement; :class:`~vehicle_workbench.proofs.infra.errors.FalsifyInputError`
        with one message when the text does not parse, reads an unknown signal, uses an
        operator outside the fragment or looks past the horizon.
    """
    if not isinstance(formula, str) or not formula.strip():
        raise FalsifyInputError(f"requirement {name!r}: the formula must be a non-empty string")
    if len(formula) > MAX_FORMULA_CHARS:
        raise FalsifyInputError(
            f"requirement {name!r}: the formula is longer than {MAX_FORMULA_CHARS} characters"
        )
    spec = _spec(formula, signals, period)
    antlr = io.StringIO()
    try:
        logging.disable(logging.WARNING)  # rtamt logs an undeclared name at the root logger
        with contextlib.redirect_stderr(antlr):  # ANTLR prints token errors to stderr
            spec.parse()
    except KeyError as exc:
        if antlr.getvalue().strip():  # a token ANTLR could not read came first
            first = antlr.getvalue().strip().splitlines()[0]
            raise FalsifyInputError(
                f"requirement {name!r} does not parse as STL: {first}"
            ) from None
        raise FalsifyInputError(
            f"requirement {name!r} reads unknown signal {exc.args[0]!r} "
            f"(signals: {', '.join(signals)})"
        ) from None
    except Exception as exc:  # rtamt raises its own exception types and ANTLR's  # noqa: BLE001
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise FalsifyInputError(
            f"requirement {name!r} does not parse as STL: {first} (signals: {', '.join(signals)})"
        ) from None
    finally:
        logging.disable(logging.NOTSET)
    if antlr.getvalue().strip():
        first = antlr.getvalue().strip().splitlines()[0]
        raise FalsifyInputError(f"requirement {name!r} does not parse as STL: {first}")
    roots = spec.ast.specs
    if len(roots) != 1:
        raise FalsifyInputError(f"requirement {name!r}: one formula, got {len(roots)}")
    used: set[str] = set()
    reach = _check(roots[0], horizon, used)
    unknown = sorted(used - set(signals))
    if unknown:
        raise FalsifyInputError(
            f"requirement {name!r} reads unknown signals {unknown} (signals: {', '.join(signals)})"
        )
    if reach > horizon + 1e-9:
        raise FalsifyInputError(
            f"requirement {name!r} looks {reach:g} s ahead but the runs "
            f"last {horizon:g} s (bound every always/eventually)"
        )
    return Requirement(
        name, formula, tuple(sorted(used)), float(period), float(reach), tuple(signals), roots[0]
    )
