r"""One budget for a computation: an absolute deadline (or none) and a pool of boxes.

A :class:`Budget` is handed down a computation in place of float time limits.  Each
step asks it whether to go on (:meth:`Budget.expired`) and how long is left
(:meth:`Budget.remaining`), and hands a part of it to a sub-step
(:meth:`Budget.share`, :meth:`Budget.child`).  For a budget :math:`b` with deadline
:math:`d_b` (a reading of the monotonic clock :func:`time.perf_counter`, or
:math:`+\infty`), a sub-budget asked for :math:`s` seconds at time :math:`t` gets

.. math::

    d_{\text{child}} = \min(d_b,\; t + s),

so no sub-budget outlives its parent, and one budget made at the top of a run bounds
every step below it.  Boxes (evaluations of a branch and bound) are counted with
:meth:`Budget.spend`, which charges the budget and each of its ancestors; a budget is
out of boxes when it or an ancestor has spent its own ``max_boxes``.

The module also names, once, every share in which the workbench splits a time budget
(the constants below), with the reason for each.

Examples
--------
>>> run = Budget(10.0, max_boxes=100)
>>> step = run.share(RANK_BRANCH_AND_BOUND)
>>> step.deadline <= run.deadline
True
>>> step.spend(100)
>>> run.boxes, step.expired()
(100, True)
"""

from __future__ import annotations

import time

__all__ = [
    "Budget",
    "MIN_SECONDS",
    "RANK_BRANCH_AND_BOUND",
    "FACTOR_SIGN",
    "CHECK_IDENTITY",
    "CHECK_DEFINEDNESS",
    "CHECK_CONTROLLABILITY",
    "CHECK_STABILIZABILITY",
    "CHECK_DETECTABILITY",
    "CHECK_RICCATI",
    "OBSERVABILITY_RANK",
]

# -- the shares -------------------------------------------------------------------------
# Every split of a time budget, named here once.  A share is a fraction of the time
# *left* when the step starts, not of the original limit: what a step leaves unused
# passes on to the steps after it.  No share passes its parent's deadline.

#: A step given a share gets at least this many seconds (while the parent has them), so
#: one that starts late can still settle its cheap cases (a constant factor, a first PBH
#: start) instead of stopping before its first box.
MIN_SECONDS = 0.05
#: Rank certificate: the branch and bound (signs of the minors' factors, the covering)
#: takes this share; the rest is kept for the search of a rank-deficient state from the
#: pieces it leaves undecided, which is what turns ``unknown`` into ``refuted``.
RANK_BRANCH_AND_BOUND = 0.8
#: One factor's sign certificate inside that branch and bound: a quarter of what is
#: left, so the other factors of the minor, and further minors, still get time.
FACTOR_SIGN = 0.25
#: check-sdc, identity: the symbolic zero test (bounded by the growth limits of the
#: checker) and its 50-digit sampling; at most a quarter, so that a residual that does
#: not simplify cannot starve the rank certificates after it.
CHECK_IDENTITY = 0.25
#: check-sdc, definedness of A(x) and B(x) (sign proofs of denominators, radicands):
#: usually instant; a quarter at most, for the same reason.
CHECK_DEFINEDNESS = 0.25
#: check-sdc, controllability: the costliest step (minors, covering, refutation) and the
#: one stabilizability builds on, so it comes first and takes most.
CHECK_CONTROLLABILITY = 0.6
#: check-sdc, stabilizability: only a PBH search from the states controllability left
#: undecided, so a small share.
CHECK_STABILIZABILITY = 0.3
#: check-sdc, detectability: a second rank certificate (the dual pair) and its PBH
#: search; the time left after it is the margin for the Riccati sampling.
CHECK_DETECTABILITY = 0.7
#: check-sdc, riccati, when ``--lmi`` follows it: half of what is left, the other half for
#: the LMIs (without ``--lmi`` the sampling takes all that is left).
CHECK_RICCATI = 0.5
#: Detectability: the observability rank certificate's share; the rest is for the PBH
#: search for an unobservable unstable mode.
OBSERVABILITY_RANK = 0.7


class Budget:
    r"""An absolute deadline (or none) and a box budget, shared down a computation.

    The deadline of a budget made with ``seconds`` :math:`s` at time :math:`t` under a
    parent with deadline :math:`d_p` is :math:`\min(d_p, t + s)` (either term left out
    when it is absent).  It is expired once :math:`t \ge d` or a box pool on its chain
    of ancestors is spent: :math:`\text{boxes}_a \ge \text{max\_boxes}_a` for itself or an
    ancestor :math:`a`.

    Parameters
    ----------
    seconds : float or None
        Time from now to the deadline; ``None``: no deadline of its own (the parent's,
        if any, still applies).
    max_boxes : int or None
        Boxes this budget may spend; ``None``: no limit of its own (an ancestor's, if
        any, still applies).
    parent : Budget or None
        The budget this one is part of; its deadline caps this one's, and every box
        spent here is also charged to it.

    Attributes
    ----------
    deadline : float or None
        The absolute deadline, a :func:`time.perf_counter` reading; ``None``: none.
    max_boxes : int or None
        This budget's own box limit.
    boxes : int
        Boxes spent by this budget and its sub-budgets.
    parent : Budget or None
        The enclosing budget.
    start : float
        When it was made (:func:`time.perf_counter`).

    Examples
    --------
    >>> top = Budget(2.0)
    >>> child = top.child(60.0, max_boxes=10)
    >>> child.deadline == top.deadline           # never past the parent
    True
    >>> child.spend(4); child.boxes_left(), top.boxes
    (6, 4)
    >>> Budget(None).remaining() is None, Budget(0.0).expired()
    (True, True)
    """

    __slots__ = ("deadline", "max_boxes", "boxes", "parent", "start")
    deadline: float | None
    max_boxes: int | None
    boxes: int
    parent: Budget | None
    start: float

    def __init__(
        self,
        seconds: float | None = None,
        *,
        max_boxes: int | None = None,
        parent: Budget | None = None,
    ):
        self.start = time.perf_counter()
        deadline: float | None = None if seconds is None else self.start + seconds
        if parent is not None and parent.deadline is not None:
            deadline = parent.deadline if deadline is None else min(deadline, parent.deadline)
        self.deadline = deadline
        self.max_boxes = max_boxes
        self.boxes = 0
        self.parent = parent

    def __repr__(self) -> str:
        left = self.remaining()
        when = "no deadline" if left is None else f"{left:.3g} s left"
        limit = "" if self.max_boxes is None else f" of {self.max_boxes}"
        return f"Budget({when}, {self.boxes}{limit} boxes spent)"

    def _chain(self):
        budget = self
        while budget is not None:
            yield budget
            budget = budget.parent

    def remaining(self) -> float | None:
        r"""Seconds to the deadline, :math:`\max(d - t, 0)`; ``None`` without a deadline.

        Returns
        -------
        float or None
            What is left, never negative.
        """
        if self.deadline is None:
            return None
        return max(self.deadline - time.perf_counter(), 0.0)

    def elapsed(self) -> float:
        """Seconds since the budget was made.

        Returns
        -------
        float
            :func:`time.perf_counter` now minus :attr:`start`.
        """
        return time.perf_counter() - self.start

    def out_of_time(self) -> bool:
        r"""Whether the deadline has come, :math:`t \ge d`.

        Returns
        -------
        bool
            ``False`` without a deadline.
        """
        return self.deadline is not None and time.perf_counter() >= self.deadline

    def boxes_left(self) -> int | None:
        r"""Boxes that may still be spent, :math:`\min_a(\text{max\_boxes}_a - \text{boxes}_a)`.

        Returns
        -------
        int or None
            The least over this budget and its ancestors with a box limit (never
            negative); ``None`` when none has one.
        """
        left = [b.max_boxes - b.boxes for b in self._chain() if b.max_boxes is not None]
        return max(min(left), 0) if left else None

    def expired(self) -> bool:
        """Whether the computation should stop: out of time or out of boxes.

        Returns
        -------
        bool
            ``True`` once the deadline has come or a box pool on the chain is spent.
        """
        return self.out_of_time() or self.boxes_left() == 0

    def spend(self, boxes: int = 1) -> None:
        """Count ``boxes`` evaluations here and in every ancestor.

        Parameters
        ----------
        boxes : int
            How many were spent.
        """
        for budget in self._chain():
            budget.boxes += boxes

    def child(self, seconds: float | None = None, *, max_boxes: int | None = None) -> Budget:
        r"""A sub-budget of at most ``seconds`` and ``max_boxes`` of its own.

        Parameters
        ----------
        seconds : float or None
            Its deadline is :math:`\min(d, t + \text{seconds})`; ``None``: this budget's.
        max_boxes : int or None
            Its own box limit; ``None``: it draws on this budget's pool only.

        Returns
        -------
        Budget
            The sub-budget; what it spends is charged here too.
        """
        return Budget(seconds, max_boxes=max_boxes, parent=self)

    def share(self, fraction: float, *, floor: float = 0.0, max_boxes: int | None = None) -> Budget:
        r"""A sub-budget with ``fraction`` of the time left, at least ``floor`` seconds.

        With :math:`r` seconds left it gets :math:`\min(r, \max(\text{fraction}\cdot r,
        \text{floor}))`: the floor never carries it past this budget's deadline.
        Without a deadline the share has none either.

        Parameters
        ----------
        fraction : float
            Share of the remaining time, in ``[0, 1]``.
        floor : float
            Seconds it gets at least, while this budget has them.
        max_boxes : int or None
            Its own box limit, as in :meth:`child`.

        Returns
        -------
        Budget
            The sub-budget.
        """
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"a share is a fraction in [0, 1], got {fraction}")
        left = self.remaining()
        if left is None:
            return self.child(None, max_boxes=max_boxes)
        return self.child(max(fraction * left, floor), max_boxes=max_boxes)
