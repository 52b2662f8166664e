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
from fractions import Fraction

import flint
import sympy as sp

from vehicle_workbench.proofs.intervals._enclosure import ArbFunction, bounds, interval

__all__ = ["Box", "Zero", "SignCertificate", "Enclosure", "certify_sign"]


@dataclass(frozen=True)
class Box:
    """An axis-aligned box ``[lows[i], highs[i]]`` (floats, taken exactly)."""

    lows: tuple[float, ...]
    highs: tuple[float, ...]

    def balls(self) -> list:
        return [interval(lo, hi) for lo, hi in zip(self.lows, self.highs)]

    def volume(self) -> float:
        return math.prod(hi - lo for lo, hi in zip(self.lows, self.highs))

    def midpoint(self) -> tuple[float, ...]:
        return tuple((lo + hi) / 2 for lo, hi in zip(self.lows, self.highs))

    def split(self, scale: Sequence[float]) -> tuple[Box, Box]:
        """Halve along the dimension widest relative to ``scale``."""
        k = max(range(len(self.lows)),
                key=lambda i: (self.highs[i] - self.lows[i]) / scale[i] if scale[i] else 0)
        mid = (self.lows[k] + self.highs[k]) / 2
        left = Box(self.lows, self.highs[:k] + (mid,) + self.highs[k + 1:])
        right = Box(self.lows[:k] + (mid,) + self.lows[k + 1:], self.highs)
        return left, right

    def as_dict(self, names: Sequence[str]) -> dict[str, list[float]]:
        return {n: [lo, hi] for n, lo, hi in zip(names, self.lows, self.highs)}


@dataclass(frozen=True)
class Zero:
    """A certified zero of ``f`` (or a sign change localised to a tiny segment).

    ``point`` is a concrete state; ``value`` the 50-digit enclosure of ``f`` there;
    ``bracket`` two points with certified opposite signs (``None`` when ``f(point)``
    is exactly 0); ``box`` the leaf it was found in.
    """

    point: dict[str, float]
    value: str
    bracket: tuple[dict[str, float], dict[str, float]] | None
    box: Box


@dataclass(frozen=True)
class SignCertificate:
    """The outcome of :func:`certify_sign`.

    Attributes
    ----------
    sign :
        ``+1``/``-1`` when the whole box is proved positive/negative, else ``None``.
    positive_volume, negative_volume, undecided :
        Volumes proved of each sign, and the undecided leaves.
    zeros :
        Certified zeros found (each a replayable concrete point).
    certified_fraction :
        (positive + negative volume) / box volume.
    complete :
        False when the time or box budget stopped the search.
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
        return (self.positive_volume + self.negative_volume) / self.total_volume

    @property
    def boxes_per_second(self) -> float:
        return self.boxes / self.seconds if self.seconds > 0 else float("inf")


def _exact(v: float):
    p, q = Fraction(v).as_integer_ratio()
    return flint.arb(flint.fmpq(p, q))


class _Enclosure:
    """Natural extension ∩ mean-value form of an expression on boxes."""

    def __init__(self, expr: sp.Expr, symbols: tuple[sp.Symbol, ...], mean_value: bool):
        self.f = ArbFunction(expr, symbols)
        # the mean-value form needs f differentiable on the box: not with |.| or sign
        smooth = not expr.has(sp.Abs, sp.sign)
        self.grad = ([ArbFunction(sp.diff(expr, s), symbols) for s in symbols]
                     if mean_value and smooth else None)

    def point(self, pt: Sequence[float]):
        return self.f([_exact(v) for v in pt])

    def box(self, box: Box) -> tuple[float, float]:
        balls = box.balls()
        lo, hi = bounds(self.f(balls))
        if self.grad is not None:
            mid = box.midpoint()
            mv = self.point(mid)
            for g, ball, m in zip(self.grad, balls, mid):
                mv = mv + g(balls) * (ball - _exact(m))
            mlo, mhi = bounds(mv)
            if math.isfinite(mlo) and math.isfinite(mhi):
                lo, hi = max(lo, mlo), min(hi, mhi)
        return lo, hi


#: Public name of the enclosure (``proofs.controllability._rank_certificate`` evaluates factors with it).
Enclosure = _Enclosure


def _sign_at(enc: _Enclosure, pt) -> int | None:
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
            pts.append(mid[:i] + (end,) + mid[i + 1:])
    if n <= 4:  # all corners for small dimension
        for k in range(2 ** n):
            pts.append(tuple(box.highs[i] if k >> i & 1 else box.lows[i] for i in range(n)))
    return pts


def _find_zero(enc: _Enclosure, expr, symbols, names, box: Box,
               continuous: bool) -> Zero | None:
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
        val = ArbFunction(expr, symbols)([_exact(v) for v in pt])
        text = val.str(20, radius=True)
    as_dict = lambda p: {n: float(v) for n, v in zip(names, p)}  # noqa: E731
    return Zero(as_dict(pt), text,
                None if bracket is None else (as_dict(bracket[0]), as_dict(bracket[1])), box)


def certify_sign(expr: sp.Expr, symbols: Sequence[sp.Symbol],
                 domain: Sequence[tuple[float, float]], *, max_boxes: int = 20_000,
                 min_width: float = 1e-9, time_limit: float | None = None,
                 mean_value: bool = True, max_zeros: int = 5,
                 on_progress: Callable[[int, float], None] | None = None) -> SignCertificate:
    """Prove the sign of ``expr`` over ``domain`` or localise where it vanishes.

    Parameters
    ----------
    expr :
        Real sympy expression in ``symbols`` (functions as in :mod:`proofs.intervals._enclosure`).
    domain :
        ``[(low, high), ...]``, one per symbol (a degenerate ``low == high`` is allowed).
    max_boxes, time_limit :
        Budget (box evaluations, seconds); leaves left when it runs out are undecided.
    min_width :
        Leaves narrower than this fraction of the domain (in every direction) are not
        split further.
    max_zeros :
        Stop looking for sign changes after this many.
    on_progress :
        Called every 200 boxes with ``(boxes, certified_fraction)``.
    """
    start = time.perf_counter()
    symbols = tuple(symbols)
    names = tuple(str(s) for s in symbols)
    enc = _Enclosure(sp.sympify(expr), symbols, mean_value)
    continuous = not expr.has(sp.sign)
    root = Box(tuple(float(lo) for lo, _ in domain), tuple(float(hi) for _, hi in domain))
    scale = [hi - lo for lo, hi in zip(root.lows, root.highs)]
    live = [i for i, w in enumerate(scale) if w > 0]  # degenerate dimensions carry no volume

    def volume(box: Box) -> float:
        return math.prod(box.highs[i] - box.lows[i] for i in live)
    total = volume(root)
    heap: list[tuple[float, int, Box]] = [(-total, 0, root)]
    counter = 1
    pos_vol = neg_vol = 0.0
    proved: list[tuple[Box, int]] = []
    leaves: list[Box] = []
    zeros: list[Zero] = []
    boxes = 0
    complete = True
    while heap:
        if boxes >= max_boxes or (time_limit is not None
                                  and time.perf_counter() - start > time_limit):
            complete = False
            leaves.extend(b for _, _, b in heap)
            break
        _, _, box = heapq.heappop(heap)
        lo, hi = enc.box(box)
        boxes += 1
        if lo > 0 or hi < 0:
            sign = 1 if lo > 0 else -1
            vol = volume(box)
            pos_vol, neg_vol = (pos_vol + vol, neg_vol) if sign > 0 else (pos_vol, neg_vol + vol)
            proved.append((box, sign))
        elif all((h - l) <= min_width * s for l, h, s in zip(box.lows, box.highs, scale)):
            leaves.append(box)
        else:
            for child in box.split(scale):
                heapq.heappush(heap, (-volume(child), counter, child))
                counter += 1
        if on_progress is not None and boxes % 200 == 0:
            on_progress(boxes, (pos_vol + neg_vol) / total if total else 0.0)
    # sign changes: look in the largest undecided leaves first
    for box in sorted(leaves, key=lambda b: -volume(b)):
        if len(zeros) >= max_zeros:
            break
        zero = _find_zero(enc, expr, symbols, names, box, continuous)
        if zero is not None:
            zeros.append(zero)
    if not leaves:
        signs = {s for _, s in proved}
        sign = signs.pop() if len(signs) == 1 else None
    else:
        sign = None
    if sign is None and not leaves:
        # proved positive somewhere and negative elsewhere with no undecided leaf is
        # impossible for a continuous f on a connected box; report it honestly
        complete = complete and continuous
    return SignCertificate(names, root, sign, pos_vol, neg_vol, tuple(leaves), tuple(zeros),
                           boxes, time.perf_counter() - start, complete, tuple(proved),
                           total_volume=total)
