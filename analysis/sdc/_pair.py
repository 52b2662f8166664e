r"""The properties of the pair: ``controllability``, ``stabilizability``, ``detectability``.

``controllability``
    :math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on the domain, by the first
    of four paths that decides, in order of cost: strong structural controllability of
    the zero pattern; block forcing where the pattern stalls (square blocks of entries
    proved nonsingular on the box by interval arithmetic,
    :func:`proofs.controllability.certify_block_forcing`); exact minors
    (:func:`proofs.controllability._rank_certificate.certify_controllable`: their
    factors' signs by arb branch and bound, a covering for m > 1, refutation at a state);
    interval regularity of n Kalman columns where no minor can be expanded
    (:func:`proofs.controllability.certify_regular`).  The detail names the path.
``stabilizability``
    PBH: every eigenvalue with :math:`\operatorname{Re}\lambda \ge 0` controllable.
    ``proved`` when controllability is proved; ``refuted`` at a state where an unstable
    (or marginal) mode is uncontrollable at 50 digits; else ``unknown``
    (:func:`proofs.controllability.pbh_cascade`).
``detectability``
    :math:`(A, Q^{1/2})` by the dual test (``Q \succ 0`` gives observability at once).

The provers live in :mod:`proofs.controllability`; this module turns their certificates
and counterexamples into :class:`~analysis.sdc._result.PropertyResult` values.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from vehicle_workbench.analysis.sdc._model import SDCModel
from vehicle_workbench.analysis.sdc._result import (
    TIME_LIMIT,
    PropertyResult,
    not_finished,
    out_of_time,
    percent,
    timed,
)
from vehicle_workbench.proofs.controllability import (
    DPS,
    BlockForcingCertificate,
    FaceState,
    LocalPBH,
    PairEvaluator,
    RankCertificate,
    RankCounterexample,
    RankFacts,
    RegularityCertificate,
    StructuralCertificate,
    certify_block_forcing,
    certify_controllable,
    certify_hurwitz,
    certify_regular,
    certify_structurally_controllable,
    constant_invariant_split,
    face_refutation,
    kalman_label,
    left_null_split,
    pbh_cascade,
)
from vehicle_workbench.proofs.infra.budget import OBSERVABILITY_RANK, Budget
from vehicle_workbench.proofs.intervals import certify_sign, constant_sign, readable

__all__ = ["controllability", "stabilizability", "detectability", "dual_words", "local_how"]


@timed
def controllability(
    model: SDCModel,
    *,
    max_boxes: int = 20_000,
    time_limit: float | None = None,
    budget: Budget | None = None,
    on_progress: Callable[[int, float], None] | None = None,
) -> PropertyResult:
    r""":math:`\operatorname{rank}[B, AB, \dots, A^{n-1}B] = n` on the whole domain.

    The Kalman rank test at every state of the box, by
    :func:`~vehicle_workbench.proofs.controllability.certify_controllable`: ``proved``
    by exact minors whose factors' signs are proved with arb, ``refuted`` at a
    rank-deficient state, else ``unknown`` with the certified fraction.

    Parameters
    ----------
    model : SDCModel
        The plant and its factorisation; its ``A``, ``B``, ``states`` and domain are
        used.
    max_boxes : int
        Box evaluations of the branch and bound (used only when ``budget`` is None).
    time_limit : float or None
        Seconds for the whole test (None: no limit; used only when ``budget`` is None).
    budget : Budget or None
        The :class:`~vehicle_workbench.proofs.infra.budget.Budget` to draw on, in place of
        ``max_boxes`` and ``time_limit``: its deadline and box pool (and those of its
        ancestors) bound the test, and every box spent is charged to it, so one budget
        made at the top of ``check-sdc`` bounds all the properties.  Inside, the
        branch and bound gets the share
        :data:`~vehicle_workbench.proofs.infra.budget.RANK_BRANCH_AND_BOUND` of the time
        left, the search for a rank-deficient state the rest.  None: a fresh
        ``Budget(time_limit, max_boxes=max_boxes)``.
    on_progress : callable or None
        Called with ``(boxes, certified_fraction)`` now and then.

    Returns
    -------
    PropertyResult
        Named ``controllability``; ``extra["certificate"]`` holds the
        :class:`~vehicle_workbench.proofs.controllability.RankCertificate` (its hard
        states seed :func:`stabilizability`).

    Examples
    --------
    An oscillator whose input gain :math:`x_1` vanishes at :math:`x_1 = 0`:

    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc import sdc_model
    >>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
    >>> model = sdc_model("osc", [x1, x2], [u], f=[x2, -x1], B=[[0], [x1]],
    ...                   A=[[0, 1], [-1, 0]], domain={x1: (-1, 1), x2: (-1, 1)})
    >>> budget = Budget(10.0, max_boxes=500)
    >>> rank = controllability(model, budget=budget)
    >>> rank.status, rank.counterexample, budget.boxes == rank.boxes
    ('refuted', {'x1': 0.0, 'x2': 0.0}, True)
    """
    if budget is None:
        budget = Budget(time_limit, max_boxes=max_boxes)
    structural = _structural(model, budget)
    if structural is not None and structural.status == "controllable":
        return _from_structure(structural)
    if structural is not None and not budget.expired():
        # the pattern stalled: square blocks of entries proved nonsingular on the box
        # (a dense M(q)^-1 in B) force where no single entry can
        blocks = _blocks(model, structural, budget)
        if blocks.status == "controllable":
            return _from_blocks(blocks)
    # a coupling that vanishes on a face or corner of the box: a few exact ranks there
    face = face_refutation(model.A, model.B, model.states, list(model.domain))
    if face is not None:
        return _from_face(face)
    # the exact minors first: they give the determinant, and they can refute; where
    # they cannot decide (a minor too large to expand, a cover not closed), the interval
    # regularity of n Kalman columns, on a fixed number of boxes (a count, never a
    # time: the path that proves is the same on every machine)
    cert = certify_controllable(
        model.A,
        model.B,
        model.states,
        model.float_domain(),
        budget=budget,
        on_progress=on_progress,
    )
    result = _from_certificate("controllability", cert)
    if result.status == "unknown" and not budget.expired():
        again = _regularity(model, budget.child(max_boxes=INTERVAL_BOXES))
        if again.status == "proved":
            return _from_regularity(again)
        result = dataclasses.replace(
            result,
            detail=f"{result.detail}; interval regularity (no minor) certified "
            f"{percent(again.certified_fraction, False)} of the domain "
            f"({again.boxes} boxes)",
        )
    if structural is not None:
        # the pattern's witness (a rational realisation with an uncontrollable mode) is
        # another matrix than the user's: it stays in ``extra``, out of the detail, where
        # it read like a counterexample for the user's pair; the detail says that the
        # pattern did not decide only where nothing did
        tail = "; the zero pattern alone does not decide it" if result.status == "unknown" else ""
        result = dataclasses.replace(
            result,
            detail=f"{result.detail}{tail}",
            extra={**result.extra, "structural": structural},
        )
    if result.status == "unknown" and out_of_time(budget):
        result = dataclasses.replace(result, detail=f"{TIME_LIMIT}: {result.detail}")
    return result


def _from_face(face: FaceState) -> PropertyResult:
    """``refuted`` at the exact face state where an entry vanishes and the rank drops."""
    point = {k: float(sp.Rational(v)) for k, v in face.point.items()}
    how = f"exact Kalman rank {face.rank} < {len(point)} over the rationals at this state"
    cex = RankCounterexample(point, dict(face.point), 0.0, True, how)
    cert = RankCertificate("refuted", 0.0, (), cex, 0, 0.0, 0, how)
    exact = dict(face.point) if any(repr(v) != face.point[k] for k, v in point.items()) else None
    return PropertyResult(
        "controllability",
        "refuted",
        f"the structure points at this state ({face.entry} vanishes there, {face.where}) "
        f"and the Kalman matrix loses rank there: {how}",
        "exact rank over the rationals at a state the structure points at (a face, a corner or 0)",
        point,
        0.0,
        boxes=0,
        exact_counterexample=exact,
        extra={"boxes": 0, "boxes_per_second": 0.0, "undecided": 0, "certificate": cert},
    )


#: Box evaluations of all the block regularity proofs of block forcing (an allowance of
#: their own, beside the rank test's pool).
BLOCK_FORCING_BOXES = 2000


def _blocks(
    model: SDCModel | ReducedPair, structural: StructuralCertificate, budget: Budget
) -> BlockForcingCertificate:
    """Block forcing on the pattern the structural test read.  Its boxes are an allowance
    of their own (a count: the same steps on every machine) under the budget's deadline,
    not drawn from the pool of the paths after it, so that trying blocks does not move
    what the minors prove or where they refute."""
    return certify_block_forcing(
        model.A,
        model.B,
        model.states,
        model.float_domain(),
        pattern=structural.pattern,
        budget=Budget(budget.remaining(), max_boxes=BLOCK_FORCING_BOXES),
    )


def _from_blocks(cert: BlockForcingCertificate) -> PropertyResult:
    """``proved`` by block forcing (blocks of entries nonsingular on the box)."""
    return PropertyResult(
        "controllability",
        "proved",
        f"{cert.detail}; every other force by an entry proved nonzero on the domain",
        "block forcing (colour change with square blocks proved nonsingular by interval "
        "regularity) + PBH",
        None,
        1.0,
        boxes=cert.boxes,
        extra={
            "boxes": cert.boxes,
            "boxes_per_second": 0.0,
            "undecided": 0,
            "certificate": None,
            "blocks": cert,
            "path": "block-forcing",
        },
    )


#: Box evaluations of the interval-regularity proof, after the exact minors.
INTERVAL_BOXES = 1000


def _regularity(model: SDCModel | ReducedPair, budget: Budget) -> RegularityCertificate:
    """:func:`~vehicle_workbench.proofs.controllability.certify_regular` on the model."""
    return certify_regular(model.A, model.B, model.states, model.float_domain(), budget=budget)


def _from_regularity(cert: RegularityCertificate) -> PropertyResult:
    """``proved`` from an interval regularity certificate of n Kalman columns."""
    return PropertyResult(
        "controllability",
        "proved",
        cert.reason,
        "interval regularity of n Kalman columns (arb enclosures; Rump's test or "
        "interval Gaussian elimination) by branch and bound",
        None,
        1.0,
        boxes=cert.boxes,
        extra={
            "boxes": cert.boxes,
            "boxes_per_second": 0.0,
            "undecided": 0,
            "certificate": None,
            "regularity": cert,
            "path": "interval",
        },
    )


#: Seconds (at most, and at most this share of the time left) for the sign of one entry
#: of the three-valued pattern.
_ENTRY_SECONDS, _ENTRY_SHARE = 2.0, 0.05


def _structural(model: SDCModel | ReducedPair, budget: Budget) -> StructuralCertificate | None:
    """The strong structural certificate of the pair over the domain (None: no time)."""
    left = budget.remaining()
    if left is not None and left <= 0:
        return None
    seconds = _ENTRY_SECONDS if left is None else min(_ENTRY_SECONDS, _ENTRY_SHARE * left)
    cert = certify_structurally_controllable(
        model.A, model.B, model.states, model.float_domain(), max_boxes=500, time_limit=seconds
    )
    # the pattern's sign proofs are bounded by their own time limit, not the box pool
    return cert


def _pattern_boxes(cert: StructuralCertificate) -> int:
    """Boxes the sign proofs of the pattern's entries took (read from their notes)."""
    found = (re.search(r"\((\d+) boxes\)", e.note) for e in cert.pattern.entries if e.how == "sign")
    return sum(int(m.group(1)) for m in found if m)


def _from_structure(cert: StructuralCertificate) -> PropertyResult:
    """``proved`` from a strongly structurally controllable pattern."""
    signs = sum(e.how == "sign" for e in cert.pattern.entries)
    boxes = _pattern_boxes(cert)
    n = len(cert.pattern.a)
    detail = (
        f"every pair with the zero pattern of (A(x), B(x)) on the domain is "
        f"controllable: colour change blackens all {n} rows of [A B] and of "
        f"[A - λI B] (λ ≠ 0); {signs} entries proved nonzero by arb branch and bound "
        f"({boxes} boxes), the others zero or nonzero constants"
    )
    return PropertyResult(
        "controllability",
        "proved",
        detail,
        f"strong structural controllability (colour change) + arb sign of {signs} entries",
        None,
        1.0,
        boxes=boxes,
        extra={
            "boxes": boxes,
            "boxes_per_second": 0.0,
            "undecided": 0,
            "certificate": None,
            "structural": cert,
            "path": "structural",
        },
    )


def _from_certificate(name: str, cert: RankCertificate) -> PropertyResult:
    # the rate (boxes/s) is a timing: in extra and the benchmarks, never in the detail
    rate = f" ({cert.boxes} boxes)" if cert.boxes else ""
    share = percent(cert.certified_fraction, complete=cert.status == "proved")
    if cert.status == "refuted":  # the share is the rank's, not the property's
        where = "nowhere" if cert.certified_fraction <= 0 else f"on {share} of the domain"
        lost = "" if "the state below" in cert.reason else ", lost at the state below"
        detail = f"{cert.reason}; full rank certified {where}{rate}{lost}"
    else:
        detail = f"{cert.reason}; certified on {share}{rate}"
    if cert.minors and cert.status != "proved":
        detail += f"; minors used: {len(cert.minors)}"
    extra = {
        "boxes": cert.boxes,
        "boxes_per_second": cert.boxes_per_second,
        "undecided": cert.undecided,
        "certificate": cert,
    }
    cex = cert.counterexample
    if cert.status == "refuted":
        assert cex is not None  # a refuted rank certificate always carries its state
        detail += f". {cex.how}"
        method = "arb branch and bound + " + (
            "certified zero (intermediate value theorem)"
            if cex.certified
            else f"{DPS}-digit rank test at the state"
        )
        exact = cex.exact if any(repr(v) != cex.exact[k] for k, v in cex.point.items()) else None
        return PropertyResult(
            name,
            "refuted",
            detail,
            method,
            cex.point,
            cert.certified_fraction,
            boxes=cert.boxes,
            exact_counterexample=exact,
            extra=extra,
        )
    if cert.status == "proved":
        extra["path"] = "minors"
    return PropertyResult(
        name,
        cert.status,
        detail,
        "symbolic minors + arb branch and bound",
        None,
        cert.certified_fraction if cert.status != "proved" else 1.0,
        boxes=cert.boxes,
        extra=extra,
    )


def _pbh_property(
    name: str, rank: PropertyResult, pair: PairEvaluator, dual: bool, budget: Budget
) -> PropertyResult:
    """Stabilizability (or, with ``dual``, detectability) from the rank property's result;
    where the rank is not proved, the PBH cascade of
    :func:`~vehicle_workbench.proofs.controllability.pbh_cascade`, which stops at
    ``budget``'s deadline."""
    word = "observability" if dual else "controllability"
    mode_word = "unobservable" if dual else "uncontrollable"
    if rank.status == "proved":
        # the rank certificate itself is the proof: controllability implies
        # stabilizability; for the dual pair, observability is its controllability
        path = ("dual-" + rank.extra.get("path", "minors")) if dual else "implication"
        return PropertyResult(
            name,
            "proved",
            f"{word} is proved on the whole domain, which implies it",
            rank.method,
            None,
            1.0,
            extra={
                "path": path,
                **(
                    {"certificate": rank.extra["certificate"]}
                    if dual and "certificate" in rank.extra
                    else {}
                ),
            },
        )
    if budget.out_of_time():
        return not_finished(
            name,
            TIME_LIMIT,
            f"{word} is {rank.status} and the PBH test did not start before the deadline",
            "PBH (not started)",
            rank.certified_fraction,
        )
    split = _by_invariant_split(name, pair, dual, budget)
    if split is not None:
        return split
    cert: RankCertificate | None = rank.extra.get("certificate")
    facts = RankFacts(
        rank.status,
        rank.certified_fraction,
        rank.counterexample,
        rank.exact_counterexample,
        tuple(cert.hard_states) if cert is not None else (),
    )
    decision, notes = pbh_cascade(pair, facts, budget, dual=dual)
    if decision is not None:
        return PropertyResult(
            name,
            decision.status,
            decision.detail,
            decision.method,
            decision.counterexample,
            decision.certified_fraction,
            exact_counterexample=decision.exact_counterexample,
            extra=dict(decision.extra),
        )
    if rank.status == "refuted" and rank.certified_fraction == 0 and not rank.boxes:
        # refuted at once (a face, a corner): no share of the domain was measured, and
        # "certified on 0 %" would read as if the rank were lost everywhere
        notes.append(
            f"{word} fails at the state where its rank drops (found first, so its share "
            f"of the domain was not measured); no state with an unstable {mode_word} "
            "mode was found"
        )
    else:
        notes.append(
            f"{word} is certified on {percent(rank.certified_fraction, False)} of the "
            "domain (which implies it there); no state with an unstable "
            f"{mode_word} mode was found elsewhere"
        )
    if budget.out_of_time():
        notes.insert(
            0,
            f"{TIME_LIMIT}: the PBH search used all the time this property is given (a "
            "share of --time-limit; a longer limit gives it more)",
        )
    return PropertyResult(
        name,
        "unknown",
        "; ".join(notes),
        f"from {word} + PBH search at {DPS} digits",
        None,
        rank.certified_fraction,
    )


@dataclass(frozen=True)
class ReducedPair:
    r"""A pair on the model's states and domain that is not the model's own: the part
    :math:`(A_{11}(x), B_1(x))` of a split (what :func:`controllability` reads)."""

    A: sp.Matrix
    B: sp.Matrix
    states: tuple[sp.Symbol, ...]
    floats: tuple[tuple[float, float], ...]

    @property
    def names(self) -> tuple[str, ...]:
        """The state names."""
        return tuple(str(s) for s in self.states)

    @property
    def domain(self) -> tuple[tuple[sp.Rational, sp.Rational], ...]:
        """The float box (which encloses the model's exact domain), as exact rationals."""
        return tuple((sp.Rational(lo), sp.Rational(hi)) for lo, hi in self.floats)

    def float_domain(self) -> list[tuple[float, float]]:
        """The box, as the floats it was given (outward-rounded from the model's)."""
        return list(self.floats)


#: Share of the time left for the controllability of the split's reduced pair.
SPLIT_SHARE = 0.3


def _by_invariant_split(
    name: str, pair: PairEvaluator, dual: bool, budget: Budget
) -> PropertyResult | None:
    r"""Stabilizability from a constant uncontrollable subspace, before any search: refuted
    where the lost part :math:`A_{22}(x)` is not Hurwitz, proved where it is Hurwitz on
    the whole domain and the reduced pair :math:`(A_{11}, B_1)` is controllable there
    (:mod:`~vehicle_workbench.proofs.controllability._invariant`); None otherwise."""
    mode_word = "unobservable" if dual else "uncontrollable"
    split = constant_invariant_split(pair.A, pair.B)
    if split is None:
        return _by_left_null(name, pair, dual, budget)
    lost = split.A22.rows
    where = (
        f"a constant {lost}-dimensional left subspace W (the last {lost} rows of T⁻¹, T = "
        f"{_rational_rows(split.T)}) has W B ≡ 0 and W A(x) = A22(x) W at every state, "
        f"A22 = {_matrix_text(split.A22)}: its modes are {mode_word} everywhere"
    )
    hurwitz = certify_hurwitz(
        split.A22, pair.symbols, pair.domain, time_limit=_hurwitz_seconds(budget)
    )
    if hurwitz.status == "refuted":
        return PropertyResult(
            name,
            "refuted",
            f"{where}; A22 is not Hurwitz at the state below: {hurwitz.why}",
            "constant uncontrollable subspace (exact) + Routh-Hurwitz of its part",
            hurwitz.point,
            0.0,
            exact_counterexample=_as_tested(hurwitz.point),
            extra={"split": split},
        )
    if hurwitz.status != "proved" or budget.out_of_time() or split.rank == 0:
        return None  # (no input reaches any direction: left to the cascade)
    reduced = ReducedPair(split.A11, split.B1, tuple(pair.symbols), tuple(pair.domain))
    sub = _reduced_controllability(reduced, budget.share(SPLIT_SHARE))
    if sub is None:
        return None
    reach = "observable" if dual else "controllable"
    sub_detail = dual_words(sub.detail) if dual else sub.detail
    return PropertyResult(
        name,
        "proved",
        f"{where}; A22 is Hurwitz on the whole domain ({hurwitz.why}) and the reduced pair "
        f"(A11, B1) of the other {split.rank} coordinates is {reach} there: {sub_detail}",
        "constant uncontrollable subspace (exact) + Routh-Hurwitz + rank of the reduced pair",
        None,
        1.0,
        extra={"path": "invariant-split", "split": split, "reduced": reduced, "reduced_rank": sub},
    )


def _by_left_null(
    name: str, pair: PairEvaluator, dual: bool, budget: Budget
) -> PropertyResult | None:
    r"""Stabilizability where the Kalman rank is :math:`r < n` at every state and the left
    null space has a basis rational in the state
    (:func:`~vehicle_workbench.proofs.controllability.left_null_split`): proved when
    :math:`\det M \ne 0` and the lost part :math:`\bar A(x)` is Hurwitz on the domain,
    refuted at a state with :math:`\det M \ne 0` where it is not; else None."""
    mode_word = "unobservable" if dual else "uncontrollable"
    if budget.out_of_time():
        return None
    split = left_null_split(pair.A, pair.B, pair.symbols, pair.domain)
    if split is None:
        return None
    seconds = _hurwitz_seconds(budget)
    own = [s for s in pair.symbols if s in split.det.free_symbols]
    sub = [pair.domain[list(pair.symbols).index(s)] for s in own]
    nonsingular = (
        constant_sign(split.det) in (1, -1)
        if not own
        else certify_sign(split.det, own, sub, max_boxes=2000, time_limit=seconds).sign in (1, -1)
    )
    if not nonsingular:
        return None
    lost = split.lost.rows
    m = pair.B.shape[1]
    columns = ", ".join(kalman_label(c, m) for c in split.columns)
    where = (
        f"the Kalman matrix has rank {len(split.columns)} < {pair.A.rows} at every state: "
        f"its columns {columns} have the block of rows {list(split.rows)} with determinant "
        f"{readable(split.det)} ≠ 0 on the domain (arb), and the rows of N = [-K_r[J] M⁻¹ | I] "
        f"annihilate every Kalman column (symbolically); the {mode_word} part is "
        f"N A[:, J] = {_matrix_text(split.lost)}, {lost} mode(s) at every state"
    )
    hurwitz = certify_hurwitz(split.lost, pair.symbols, pair.domain, time_limit=seconds)
    if hurwitz.status == "refuted":
        return PropertyResult(
            name,
            "refuted",
            f"{where}; it is not Hurwitz at the state below: {hurwitz.why}",
            "left null space of the Kalman matrix rational in the state + Routh-Hurwitz",
            hurwitz.point,
            0.0,
            exact_counterexample=_as_tested(hurwitz.point),
            extra={"left_null": split},
        )
    if hurwitz.status != "proved":
        return None
    return PropertyResult(
        name,
        "proved",
        f"{where}; it is Hurwitz on the whole domain ({hurwitz.why})",
        "left null space of the Kalman matrix rational in the state + Routh-Hurwitz",
        None,
        1.0,
        extra={"path": "left-null", "left_null": split},
    )


def _reduced_controllability(reduced: ReducedPair, budget: Budget) -> PropertyResult | None:
    """Controllability of the reduced pair (fewer rows than states) proved by the paths
    that take any number of rows: the zero pattern, block forcing, interval regularity
    (the exact minors' search scales rows by the states' widths and needs one per state).
    None when none proves it."""
    structural = _structural(reduced, budget)
    if structural is None:
        return None
    if structural.status == "controllable":
        return _from_structure(structural)
    blocks = _blocks(reduced, structural, budget)
    if blocks.status == "controllable":
        return _from_blocks(blocks)
    if budget.expired():
        return None
    regularity = _regularity(reduced, budget.child(max_boxes=INTERVAL_BOXES))
    return _from_regularity(regularity) if regularity.status == "proved" else None


def _as_tested(point: dict[str, float] | None) -> dict[str, str] | None:
    """The refuting state as the decimal strings of its floats (each float exactly)."""
    if point is None:
        return None
    return {k: str(sp.Rational(v)) for k, v in point.items()}


def _hurwitz_seconds(budget: Budget) -> float:
    left = budget.remaining()
    return 5.0 if left is None else max(min(5.0, 0.1 * left), 0.0)


def _matrix_text(M: sp.Matrix) -> str:
    return (
        "["
        + ", ".join("[" + ", ".join(readable(v) for v in M.row(i)) + "]" for i in range(M.rows))
        + "]"
    )


def _rational_rows(T: sp.Matrix) -> str:
    return (
        "["
        + ", ".join("[" + ", ".join(str(v) for v in T.row(i)) + "]" for i in range(T.rows))
        + "]"
    )


def local_how(local: LocalPBH | None) -> str:
    return "A or B is not finite there" if local is None else local.how


@timed
def stabilizability(
    model: SDCModel,
    rank: PropertyResult,
    time_limit: float | None = None,
    budget: Budget | None = None,
) -> PropertyResult:
    r"""PBH stabilizability of (A(x), B(x)) over the domain, given the controllability result.

    Stabilizable at :math:`x` iff every eigenvalue :math:`\lambda` of :math:`A(x)` with
    :math:`\operatorname{Re}\lambda \ge 0` has :math:`\operatorname{rank}[A - \lambda I,\
    B] = n` (PBH).  ``proved`` when controllability is proved (it implies it) or, for a
    constant pair, exactly (Kalman decomposition, Routh-Hurwitz); ``refuted`` at a state
    with an unstable (or marginal) uncontrollable mode confirmed at 50 digits; else
    ``unknown``.

    Parameters
    ----------
    model : SDCModel
        The plant and its factorisation.
    rank : PropertyResult
        The result of :func:`controllability` for the same model: its counterexample
        and hard states are where the PBH search starts.
    time_limit : float or None
        Seconds for the PBH search (None: no limit; used only when ``budget`` is None).
    budget : Budget or None
        The :class:`~vehicle_workbench.proofs.infra.budget.Budget` to draw on, in place of
        ``time_limit``: the PBH search from the hard states stops at its deadline
        (no boxes are spent here).  None: a fresh ``Budget(time_limit)``.

    Returns
    -------
    PropertyResult
        Named ``stabilizability``.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc import sdc_model
    >>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
    >>> model = sdc_model("osc", [x1, x2], [u], f=[x2, -x1], B=[[0], [x1]],
    ...                   A=[[0, 1], [-1, 0]], domain={x1: (-1, 1), x2: (-1, 1)})
    >>> rank = controllability(model, max_boxes=500)
    >>> result = stabilizability(model, rank, budget=Budget(10.0))
    >>> result.status          # at x1 = 0 the modes +-1j (Re = 0) are uncontrollable
    'refuted'
    """
    if budget is None:
        budget = Budget(time_limit)
    pair = PairEvaluator(model.A, model.B, model.states, model.float_domain(), model.domain)
    return _pbh_property("stabilizability", rank, pair, False, budget)


def _output_matrix(Q: sp.MatrixBase) -> sp.Matrix:
    """C with ker C = ker Q^{1/2} = ker Q (rows: a basis of Q's row space, exact)."""
    rows = sp.Matrix(Q).rowspace()
    return sp.Matrix.vstack(*rows) if rows else sp.zeros(1, Q.shape[0])


@timed
def detectability(
    model: SDCModel,
    *,
    max_boxes: int = 20_000,
    time_limit: float | None = None,
    budget: Budget | None = None,
    on_progress: Callable[[int, float], None] | None = None,
) -> PropertyResult:
    r"""Detectability of :math:`(A(x), Q^{1/2})` (dual PBH), observability first.

    :math:`(A, C)` is detectable iff :math:`(A^\top, C^\top)` is stabilizable, with
    :math:`C` a rational basis of the row space of :math:`Q` (:math:`\ker C = \ker
    Q^{1/2}`).  :math:`Q \succ 0` proves it at once; otherwise observability is
    certified as the controllability of the dual pair, then the dual PBH search looks
    for an unobservable mode with :math:`\operatorname{Re}\lambda \ge 0`.

    Parameters
    ----------
    model : SDCModel
        The plant, its factorisation and its weight ``Q``.
    max_boxes : int
        Box evaluations of the observability branch and bound (used only when
        ``budget`` is None).
    time_limit : float or None
        Seconds for the whole test (None: no limit; used only when ``budget`` is None).
    budget : Budget or None
        The :class:`~vehicle_workbench.proofs.infra.budget.Budget` to draw on, in place of
        ``max_boxes`` and ``time_limit``.  The observability rank certificate gets the
        share :data:`~vehicle_workbench.proofs.infra.budget.OBSERVABILITY_RANK` of the time
        left (and the budget's box pool); the dual PBH search stops at the budget's
        own deadline.  None: a fresh ``Budget(time_limit, max_boxes=max_boxes)``.
    on_progress : callable or None
        Called with ``(boxes, certified_fraction)`` by the observability certificate.

    Returns
    -------
    PropertyResult
        Named ``detectability``.

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc import sdc_model
    >>> x1, x2, u = sp.symbols("x1 x2 u", real=True)
    >>> model = sdc_model("osc", [x1, x2], [u], f=[x2, -x1], B=[[0], [x1]],
    ...                   A=[[0, 1], [-1, 0]], domain={x1: (-1, 1), x2: (-1, 1)})
    >>> result = detectability(model, budget=Budget(10.0))     # Q = I by default
    >>> result.status, result.method
    ('proved', 'exact rank of Q')
    """
    C = _output_matrix(model.Q)
    if C.rank() == model.n:
        return PropertyResult(
            "detectability",
            "proved",
            "Q ≻ 0, so Q^½ is invertible and (A, Q^½) is observable at every state",
            "exact rank of Q",
            None,
            1.0,
            extra={"path": "positive-definite-Q"},
        )
    if budget is None:
        budget = Budget(time_limit, max_boxes=max_boxes)
    if budget.out_of_time():
        return not_finished(
            "detectability",
            TIME_LIMIT,
            "Q is singular and the observability test did not start before the deadline",
        )
    cert = certify_controllable(
        model.A.T,
        C.T,
        model.states,
        model.float_domain(),
        budget=budget.share(OBSERVABILITY_RANK),
        on_progress=on_progress,
    )
    rank = _from_certificate("observability", cert)
    pair = PairEvaluator(model.A.T, C.T, model.states, model.float_domain(), model.domain)
    result = _pbh_property("detectability", rank, pair, True, budget)
    if rank.status != "proved":
        result = dataclasses.replace(
            result,
            detail=f"Q is singular (rank {C.rank()}); observability of (A, Q^½) "
            "(O = [Q^½; Q^½A; …] of rank n, tested as controllability of "
            f"the dual pair (Aᵀ, Q^½)): {rank.status}, "
            f"{dual_words(rank.detail)}. {dual_words(result.detail)}",
            method=dual_words(result.method),
        )
    return result


_DUAL_WORDS = (
    (r"\buncontrollable\b", "unobservable"),
    (r"\bcontrollability\b", "observability"),
    (r"\bcontrollable\b", "observable"),
    (r"\bdet K\b", "det O"),
    (r"\bKalman matrix\b", "observability matrix O"),
    (r"\bKalman gap\b", "observability gap"),
    (r"\bσ_min\(K\)", "σ_min(O)"),
)


def dual_words(text: str) -> str:
    r"""A controllability message about the dual pair :math:`(A^\top, Q^{1/2})`, told as
    observability of :math:`(A, Q^{1/2})`: its Kalman matrix is their observability
    matrix transposed, an uncontrollable mode of the one an unobservable mode of the other.

    Parameters
    ----------
    text : str
        A detail or method written for controllability.

    Returns
    -------
    str
        The same text in the words of observability.

    Examples
    --------
    >>> dual_words("det K = x1: the mode 0 is uncontrollable (Kalman gap 0)")
    'det O = x1: the mode 0 is unobservable (observability gap 0)'
    """
    for pattern, word in _DUAL_WORDS:
        text = re.sub(pattern, word, text)
    return text
