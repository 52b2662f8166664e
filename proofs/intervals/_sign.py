r"""Rigorous sign certificates for a scalar expression over a box (branch and bound).

Given a real expression :math:`f(x)` and a box :math:`X = \prod_i [a_i, b_i]`,
:func:`certify_sign` splits :math:`X` until on every leaf either the arb enclosure of
:math:`f` excludes zero (the leaf is *proved* positive or negative) or the budget is
spent (the leaf is *undecided*).  On undecided leaves it looks for a **certified sign
change**: two exact points :math:`p, q` in the leaf with :math:`f(p) > 0 > f(q)`, both
proved with arb.  Where :math:`f` is continuous on the segment (the enclosure over the
leaf is finite and ``f`` has no ``sign``), the intermediate value theorem puts a zero on
:math:`[p, q]`; the segment is bisected to a concrete point, which is confirmed at
50 digits.  A point where the arb value is the exact ball 0 is a zero as it stands.

The chapter-3 controllability certificate and ``workbench check-sdc`` both use this
engine.  Enclosures use the natural interval extension intersected with the
mean-value form :math:`f(m) + \nabla f(X)\cdot(X - m)`.

Examples
--------
>>> import sympy as sp
>>> x, y = sp.symbols("x y", real=True)
>>> cert = certify_sign(x**2 + y**2 + 1, (x, y), [(-1, 1), (-1, 1)])
>>> cert.sign, cert.certified_fraction
(1, 1.0)
>>> cert = certify_sign(x - y, (x, y), [(-1, 1), (-1, 1)], max_boxes=2000)
>>> cert.sign is None and len(cert.zeros) > 0
True
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import flint
import sympy as sp

from vehicle_workbench.proofs.infra import parallel
from vehicle_workbench.proofs.intervals._enclosure import (
    ArbFunction,
    bounds,
    exact_ball,
    interval,
    mean_value_form,
)

__all__ = ["Box", "Zero", "SignCertificate", "Enclosure", "certify_sign"]


@dataclass(frozen=True)
class Box:
    r"""An axis-aligned box :math:`X = \prod_i [\mathrm{lows}_i, \mathrm{highs}_i]`.

    The endpoints are floats taken exactly (as the binary rationals they are), so a
    claim proved on the balls of a box holds on the whole closed box.

    Attributes
    ----------
    lows : tuple of float
        The lower corner, one entry per dimension.
    highs : tuple of float
        The upper corner (``highs[i] >= lows[i]``; equal for a degenerate dimension).

    Examples
    --------
    >>> box = Box((0.0, -1.0), (1.0, 1.0))
    >>> box.volume(), box.midpoint()
    (2.0, (0.5, 0.0))
    >>> box.split((1.0, 1.0))                       # y is widest relative to scale
    (Box(lows=(0.0, -1.0), highs=(1.0, 0.0)), Box(lows=(0.0, 0.0), highs=(1.0, 1.0)))
    >>> box.as_dict(("x", "y"))
    {'x': [0.0, 1.0], 'y': [-1.0, 1.0]}
    >>> [b.contains(0) for b in box.balls()]
    [True, True]
    """

    lows: tuple[float, ...]
    highs: tuple[float, ...]

    def balls(self) -> list:
        """One arb ball per dimension, each containing ``[lows[i], highs[i]]``.

        Returns
        -------
        list of flint.arb
            The box as arguments for :class:`ArbFunction`.
        """
        return [interval(lo, hi) for lo, hi in zip(self.lows, self.highs)]

    def volume(self) -> float:
        """The float volume :math:`\\prod_i (\\mathrm{highs}_i - \\mathrm{lows}_i)`.

        Returns
        -------
        float
            The volume (0 when a dimension is degenerate).
        """
        return math.prod(hi - lo for lo, hi in zip(self.lows, self.highs))

    def midpoint(self) -> tuple[float, ...]:
        """The centre of the box, a concrete point inside it.

        Returns
        -------
        tuple of float
            ``(lows[i] + highs[i]) / 2`` per dimension.
        """
        return tuple((lo + hi) / 2 for lo, hi in zip(self.lows, self.highs))

    def split(self, scale: Sequence[float]) -> tuple[Box, Box]:
        """Halve along the dimension widest relative to ``scale``."""
        k = max(
            range(len(self.lows)),
            key=lambda i: (self.highs[i] - self.lows[i]) / scale[i] if scale[i] else 0,
        )
        mid = (self.lows[k] + self.highs[k]) / 2
        left = Box(self.lows, self.highs[:k] + (mid,) + self.highs[k + 1 :])
        right = Box(self.lows[:k] + (mid,) + self.lows[k + 1 :], self.highs)
        return left, right

    def as_dict(self, names: Sequence[str]) -> dict[str, list[float]]:
        """``{name: [low, high]}``, the box for a report (one name per dimension).

        Parameters
        ----------
        names : sequence of str
            The variable names, in the order of the dimensions.

        Returns
        -------
        dict
            ``{name: [low, high]}``.
        """
        return {n: [lo, hi] for n, lo, hi in zip(names, self.lows, self.highs)}


@dataclass(frozen=True)
class Zero:
    r"""A certified zero of ``f`` (or a sign change localised to a tiny segment).

    Either ``f(point)`` is the exact ball 0 (``bracket`` is None), or ``bracket`` holds
    two points :math:`p, q` with arb-proved :math:`f(p) > 0 > f(q)`; for continuous
    :math:`f` the intermediate value theorem then puts a zero on the segment
    :math:`[p, q]`, of which ``point`` is the midpoint.  Either way the zero is a
    replayable counterexample to "``f`` has one sign on the box".

    Attributes
    ----------
    point : dict of str to float
        ``{name: value}``, a concrete state at (or next to) the zero.
    value : str
        The 50-digit arb enclosure of ``f(point)``, as text.
    bracket : tuple of two dicts, or None
        The two points of opposite certified sign, or None when ``f(point)`` is
        exactly 0.
    box : Box
        The undecided leaf of the branch and bound in which it was found.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> zero = certify_sign(x - sp.Rational(1, 2), (x,), [(0, 1)], max_boxes=50).zeros[0]
    >>> zero.point, zero.value, zero.bracket
    ({'x': 0.5}, '0', None)
    """

    point: dict[str, float]
    value: str
    bracket: tuple[dict[str, float], dict[str, float]] | None
    box: Box


@dataclass(frozen=True)
class SignCertificate:
    r"""The outcome of :func:`certify_sign`.

    ``sign == 1`` is a proof that :math:`f(x) > 0` for every :math:`x` of the closed
    box (every leaf of the branch and bound has an arb enclosure of :math:`f` with a
    positive lower bound), and likewise ``-1``.  Otherwise the volumes say how much
    of the box was proved of each sign, and ``zeros`` hold certified zeros, if any.

    Attributes
    ----------
    names : tuple of str
        The variable names, in the order of the box's dimensions.
    domain : Box
        The box examined.
    sign : int or None
        ``+1``/``-1`` when the whole box is proved positive/negative, else ``None``.
    positive_volume, negative_volume : float
        Volumes proved of each sign (measured in the non-degenerate dimensions).
    undecided : tuple of Box
        The leaves proved of neither sign (too small to split, or left when the
        budget ran out).
    zeros : tuple of Zero
        Certified zeros found (each a replayable concrete point).
    boxes : int
        Box evaluations made.
    seconds : float
        Wall-clock time of the search.
    complete : bool
        False when the time or box budget stopped the search.
    proved_boxes : tuple of (Box, int)
        Every proved leaf with its sign, for replay or plotting.
    total_volume : float
        The volume of ``domain`` (non-degenerate dimensions).

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> cert = certify_sign(x + 1, (x,), [(0, 1)])
    >>> cert.sign, cert.complete, cert.boxes, cert.certified_fraction
    (1, True, 1, 1.0)
    >>> cert.boxes_per_second > 0
    True
    >>> cert = certify_sign(x - sp.Rational(1, 2), (x,), [(0, 1)], max_boxes=50)
    >>> cert.sign, cert.complete, cert.certified_fraction > 0.999   # budget spent
    (None, False, True)
    >>> cert.zeros[0].point
    {'x': 0.5}
    """

    names: tuple[str, ...]
    domain: Box
    sign: int | None
    positive_volume: float
    negative_volume: float
    undecided: tuple[Box, ...]
    zeros: tuple[Zero, ...]
    boxes: int
    seconds: float
    complete: bool
    proved_boxes: tuple[tuple[Box, int], ...] = field(repr=False, default=())

    total_volume: float = 1.0

    @property
    def certified_fraction(self) -> float:
        """(positive + negative volume) / box volume: the share of the box proved."""
        return (self.positive_volume + self.negative_volume) / self.total_volume

    @property
    def boxes_per_second(self) -> float:
        """Throughput of the search (infinite when it took no measurable time)."""
        return self.boxes / self.seconds if self.seconds > 0 else float("inf")


class Enclosure:
    r"""Natural extension ∩ mean-value form of an expression on boxes.

    On a box :math:`X` with midpoint :math:`m` the range of :math:`f` is enclosed by
    :math:`F(X) \cap \big(f(m) + \nabla f(X)\cdot(X - m)\big)`, the natural interval
    extension :math:`F` intersected with the mean-value form
    (:func:`~vehicle_workbench.proofs.intervals._enclosure.mean_value_form`; used only
    when it is finite, and only for an expression without ``Abs`` or ``sign``, which
    need not be differentiable).

    Parameters
    ----------
    expr : sympy.Expr
        The expression (functions as in :class:`ArbFunction`).
    symbols : tuple of sympy.Symbol
        Its arguments, in the order of the box's dimensions.
    mean_value : bool
        Whether to intersect with the mean-value form.

    Attributes
    ----------
    f : ArbFunction
        The natural extension.
    grad : list of ArbFunction or None
        The partial derivatives, or None when the mean-value form is not used.

    Examples
    --------
    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> box = Box((0.9, 0.9), (1.1, 1.1))          # x (y - 1) ranges over [-0.11, 0.11]
    >>> [round(v, 6) for v in Enclosure(x * y - x, (x, y), mean_value=False).box(box)]
    [-0.31, 0.31]
    >>> enc = Enclosure(x * y - x, (x, y), mean_value=True)
    >>> [round(v, 6) for v in enc.box(box)]
    [-0.12, 0.12]
    >>> enc.point((1.0, 1.0))
    0
    """

    def __init__(self, expr: sp.Expr, symbols: tuple[sp.Symbol, ...], mean_value: bool):
        self.expr, self.symbols, self.mean_value = expr, tuple(symbols), mean_value
        self.f = ArbFunction(expr, symbols)
        # the mean-value form needs f differentiable on the box: not with |.| or sign
        smooth = not expr.has(sp.Abs, sp.sign)
        self.grad = (
            [ArbFunction(sp.diff(expr, s), symbols) for s in symbols]
            if mean_value and smooth
            else None
        )

    def point(self, pt: Sequence[float]):
        """The ball of ``f`` at a point (its coordinates taken exactly).

        Parameters
        ----------
        pt : sequence of float
            The point.

        Returns
        -------
        flint.arb
            A ball containing ``f(pt)``.
        """
        return self.f([exact_ball(v) for v in pt])

    def box(self, box: Box) -> tuple[float, float]:
        """Outward-rounded float bounds of ``f`` over a box.

        Parameters
        ----------
        box : Box
            The box.

        Returns
        -------
        tuple of float
            ``(lo, hi)`` with ``lo <= f(x) <= hi`` for every ``x`` in the box.
        """
        balls = box.balls()
        lo, hi = bounds(self.f(balls))
        if self.grad is not None:
            _, mv = mean_value_form(self.f, self.grad, balls, box.midpoint())
            mlo, mhi = bounds(mv)
            if math.isfinite(mlo) and math.isfinite(mhi):
                lo, hi = max(lo, mlo), min(hi, mhi)
        return lo, hi


def _sign_at(enc: Enclosure, pt) -> int | None:
    val = enc.point(pt)
    if val > 0:
        return 1
    if val < 0:
        return -1
    if val.is_zero():
        return 0
    return None


def _probe_points(box: Box) -> list[tuple[float, ...]]:
    mid = box.midpoint()
    pts = [mid]
    n = len(mid)
    for i in range(n):
        for end in (box.lows[i], box.highs[i]):
            pts.append(mid[:i] + (end,) + mid[i + 1 :])
    if n <= 4:  # all corners for small dimension
        for k in range(2**n):
            pts.append(tuple(box.highs[i] if k >> i & 1 else box.lows[i] for i in range(n)))
    return pts


def _find_zero(enc: Enclosure, expr, symbols, names, box: Box, continuous: bool) -> Zero | None:
    signs = []
    for pt in _probe_points(box):
        s = _sign_at(enc, pt)
        if s == 0:
            return _confirm(expr, symbols, names, pt, None, box)
        if s is not None:
            signs.append((s, pt))
    if not continuous:
        return None
    pos = next((pt for s, pt in signs if s > 0), None)
    neg = next((pt for s, pt in signs if s < 0), None)
    if pos is None or neg is None:
        return None
    a, b = pos, neg
    for _ in range(60):  # bisect the segment to a concrete near-zero point
        mid = tuple((x + y) / 2 for x, y in zip(a, b))
        if mid == a or mid == b:
            break
        s = _sign_at(enc, mid)
        if s == 0:
            return _confirm(expr, symbols, names, mid, None, box)
        if s is None:
            break
        a, b = (mid, b) if s > 0 else (a, mid)
    point = tuple((x + y) / 2 for x, y in zip(a, b))
    return _confirm(expr, symbols, names, point, (a, b), box)


def _confirm(expr, symbols, names, pt, bracket, box) -> Zero:
    with flint.ctx.workdps(50):
        val = ArbFunction(expr, symbols)([exact_ball(v) for v in pt])
        text = val.str(20, radius=True)
    as_dict = lambda p: {n: float(v) for n, v in zip(names, p)}  # noqa: E731
    return Zero(
        as_dict(pt),
        text,
        None if bracket is None else (as_dict(bracket[0]), as_dict(bracket[1])),
        box,
    )


def certify_sign(
    expr: sp.Expr,
    symbols: Sequence[sp.Symbol],
    domain: Sequence[tuple[float, float]],
    *,
    max_boxes: int = 20_000,
    min_width: float = 1e-9,
    time_limit: float | None = None,
    mean_value: bool = True,
    max_zeros: int = 5,
    on_progress: Callable[[int, float], None] | None = None,
    executor: parallel.Executor | None = None,
) -> SignCertificate:
    r"""Prove the sign of ``expr`` over ``domain`` or localise where it vanishes.

    Three steps: branch and bound splits the box, largest piece first, until each leaf
    is proved of one sign (its enclosure excludes 0) or is too small to split, or the
    budget is spent (:class:`_Search`); the largest undecided leaves are searched for
    certified sign changes (:func:`_sign_changes`); and the leaves decide the overall
    sign (:func:`_overall_sign`): :math:`f > 0` (or :math:`< 0`) on the whole box iff
    every leaf was proved with that sign.

    Parameters
    ----------
    expr : sympy.Expr
        Real expression in ``symbols`` (functions as in :class:`ArbFunction`).
    symbols : sequence of sympy.Symbol
        Its arguments, in the order of ``domain``.
    domain : sequence of (float, float)
        ``[(low, high), ...]``, one per symbol (a degenerate ``low == high`` is allowed).
    max_boxes : int
        Budget of box evaluations; leaves left when it runs out are undecided.
    min_width : float
        Leaves narrower than this fraction of the domain (in every direction) are not
        split further.
    time_limit : float or None
        Budget in seconds (None: no limit).
    mean_value : bool
        Intersect the natural extension with the mean-value form (:class:`Enclosure`).
    max_zeros : int
        Stop looking for sign changes after this many.
    on_progress : callable or None
        Called every 200 boxes with ``(boxes, certified_fraction)``.
    executor : Executor or None
        Where the enclosures of the boxes are computed
        (:mod:`~vehicle_workbench.proofs.infra.parallel`); ``None``: the context's
        (:func:`~vehicle_workbench.proofs.infra.parallel.current`, serial by default).  The
        certificate is the same on every executor, but for ``seconds`` (and, under a
        ``time_limit``, how far the search got).

    Returns
    -------
    SignCertificate
        The sign (or None), the volumes proved of each sign, the undecided leaves and
        the certified zeros.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", real=True)
    >>> cert = certify_sign(x**2 - 2, (x,), [(-1, 1)])
    >>> cert.sign, cert.complete
    (-1, True)
    >>> cert = certify_sign(x**2 - sp.Rational(1, 4), (x,), [(0, 1)], max_boxes=300)
    >>> cert.sign, 0.49 < cert.zeros[0].point["x"] < 0.51
    (None, True)
    """
    start = time.perf_counter()
    symbols = tuple(symbols)
    names = tuple(str(s) for s in symbols)
    enc = Enclosure(sp.sympify(expr), symbols, mean_value)
    continuous = not expr.has(sp.sign)
    search = _Search(
        Box(tuple(float(lo) for lo, _ in domain), tuple(float(hi) for _, hi in domain))
    )
    search.run(enc, max_boxes, min_width, start, time_limit, on_progress, executor)
    zeros = _sign_changes(enc, expr, symbols, names, search, continuous, max_zeros)
    sign, complete = _overall_sign(search, continuous)
    return SignCertificate(
        names,
        search.root,
        sign,
        search.pos_vol,
        search.neg_vol,
        tuple(search.leaves),
        tuple(zeros),
        search.boxes,
        time.perf_counter() - start,
        complete,
        tuple(search.proved),
        total_volume=search.total,
    )


class _Search:
    """The branch and bound of :func:`certify_sign`: a heap of boxes, largest first.

    Volumes are measured in the non-degenerate dimensions only (a dimension with
    ``low == high`` carries none); ``scale`` is the domain's width per dimension.
    """

    def __init__(self, root: Box):
        self.root = root
        self.scale = [hi - lo for lo, hi in zip(root.lows, root.highs, strict=True)]
        self.live = [i for i, w in enumerate(self.scale) if w > 0]
        self.total = self.volume(root)
        self.heap: list[tuple[float, int, Box]] = [(-self.total, 0, root)]
        self.counter = 1
        self.pos_vol = self.neg_vol = 0.0
        self.proved: list[tuple[Box, int]] = []
        self.leaves: list[Box] = []
        self.boxes = 0
        self.complete = True

    def volume(self, box: Box) -> float:
        return math.prod(box.highs[i] - box.lows[i] for i in self.live)

    def fraction(self) -> float:
        return (self.pos_vol + self.neg_vol) / self.total if self.total else 0.0

    def run(
        self,
        enc: Enclosure,
        max_boxes: int,
        min_width: float,
        start: float,
        time_limit: float | None,
        on_progress: Callable[[int, float], None] | None,
        executor: parallel.Executor | None = None,
    ) -> None:
        """Examine boxes until none is left or the budget is spent (the rest: leaves).

        With an executor of several workers, the enclosures of the next boxes to be
        popped are computed ahead, in parallel (:meth:`_ahead`); the boxes are still
        popped, proved or split one at a time in heap order, each with its precomputed
        enclosure (or one computed here, for a box that was not ahead), so the search is
        the same whatever the executor.
        """
        executor = parallel.current() if executor is None else executor
        ahead: dict[int, tuple[float, float]] = {}
        while self.heap:
            if self.boxes >= max_boxes or (
                time_limit is not None and time.perf_counter() - start > time_limit
            ):
                self.complete = False
                self.leaves.extend(b for _, _, b in self.heap)
                break
            if not ahead and parallel.offloads(executor):
                ahead = self._ahead(enc, executor, max_boxes - self.boxes, start, time_limit)
            _, counter, box = heapq.heappop(self.heap)
            self._examine(enc, box, min_width, ahead.pop(counter, None))
            if on_progress is not None and self.boxes % 200 == 0:
                on_progress(self.boxes, self.fraction())

    def _ahead(
        self,
        enc: Enclosure,
        executor: parallel.Executor,
        boxes_left: int,
        start: float,
        time_limit: float | None,
    ) -> dict[int, tuple[float, float]]:
        """Enclosures of the next boxes of the heap, ``{counter: (lo, hi)}``, in parallel.

        The batch is the ``min(boxes_left, AHEAD_BATCH)`` smallest heap entries (the next
        pops, unless a child of one of them comes first); none when it would have fewer
        than :data:`~vehicle_workbench.proofs.infra.parallel.MIN_PARALLEL_ITEMS` boxes (small
        searches run in process).  A box a worker did not reach before the deadline is
        left out.
        """
        k = min(len(self.heap), boxes_left, AHEAD_BATCH)
        if k < parallel.MIN_PARALLEL_ITEMS:
            return {}
        batch = heapq.nsmallest(k, self.heap)
        left = None if time_limit is None else time_limit - (time.perf_counter() - start)
        tasks = [
            (enc.expr, enc.symbols, enc.mean_value, [(b.lows, b.highs) for _, _, b in part], left)
            for part in parallel.chunks(batch, executor)
        ]
        results = executor.map(_enclose_boxes, tasks, timeout=None if left is None else left + 1.0)
        out: dict[int, tuple[float, float]] = {}
        for part, result in zip(parallel.chunks(batch, executor), results, strict=True):
            for (_, counter, _), lohi in zip(part, result or (None,) * len(part), strict=True):
                if lohi is not None:
                    out[counter] = lohi
        return out

    def _examine(
        self, enc: Enclosure, box: Box, min_width: float, lohi: tuple[float, float] | None = None
    ) -> None:
        """Prove the box of one sign, keep it as an undecided leaf, or split it (``lohi``:
        its enclosure when already computed)."""
        lo, hi = enc.box(box) if lohi is None else lohi
        self.boxes += 1
        if lo > 0 or hi < 0:
            sign = 1 if lo > 0 else -1
            if sign > 0:
                self.pos_vol += self.volume(box)
            else:
                self.neg_vol += self.volume(box)
            self.proved.append((box, sign))
        elif all(
            hi - lo <= min_width * s
            for lo, hi, s in zip(box.lows, box.highs, self.scale, strict=True)
        ):
            self.leaves.append(box)
        else:
            for child in box.split(self.scale):
                heapq.heappush(self.heap, (-self.volume(child), self.counter, child))
                self.counter += 1


#: The most boxes whose enclosures :meth:`_Search._ahead` computes in one parallel batch.
AHEAD_BATCH = 8192
_WORKER_ENCLOSURES: dict = {}


def _enclose_boxes(task) -> list[tuple[float, float] | None]:
    """Worker side of :meth:`_Search._ahead`: ``Enclosure.box`` on each box of the task,
    ``None`` for the boxes after its time is up (the enclosure is built once per process
    and expression)."""
    expr, symbols, mean_value, boxes, seconds = task
    key = (expr, symbols, mean_value)
    enc = _WORKER_ENCLOSURES.get(key)
    if enc is None:
        if len(_WORKER_ENCLOSURES) > 16:
            _WORKER_ENCLOSURES.clear()
        enc = _WORKER_ENCLOSURES[key] = Enclosure(expr, symbols, mean_value)
    stop = None if seconds is None else time.perf_counter() + seconds
    out: list[tuple[float, float] | None] = []
    for lows, highs in boxes:
        if stop is not None and time.perf_counter() > stop:
            out.append(None)
        else:
            out.append(enc.box(Box(lows, highs)))
    return out


def _sign_changes(
    enc: Enclosure, expr, symbols, names, search: _Search, continuous: bool, max_zeros: int
) -> list[Zero]:
    """Certified zeros in the undecided leaves, the largest leaves first."""
    zeros: list[Zero] = []
    for box in sorted(search.leaves, key=lambda b: -search.volume(b)):
        if len(zeros) >= max_zeros:
            break
        zero = _find_zero(enc, expr, symbols, names, box, continuous)
        if zero is not None:
            zeros.append(zero)
    return zeros


def _overall_sign(search: _Search, continuous: bool) -> tuple[int | None, bool]:
    """``(sign, complete)``: one sign iff every leaf was proved with it.

    Proved positive somewhere and negative elsewhere with no undecided leaf is
    impossible for a continuous f on a connected box; it is reported as incomplete.
    """
    if search.leaves:
        return None, search.complete
    signs = {s for _, s in search.proved}
    if len(signs) == 1:
        return signs.pop(), search.complete
    return None, search.complete and continuous
