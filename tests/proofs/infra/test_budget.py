"""The budget (vehicle_workbench.proofs.infra.budget): deadlines, shares, box pools.

Oracles: the rule ``deadline(child) = min(deadline(parent), now + seconds)`` and box
counts done by hand; a branch and bound given a spent budget must stop with its pieces
undecided, never proved.
"""
from __future__ import annotations

import time

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors
from vehicle_workbench.proofs.controllability._minor_cover import cover
from vehicle_workbench.proofs.controllability._rank_certificate import certify_controllable
from vehicle_workbench.proofs.infra.budget import MIN_SECONDS, Budget
from vehicle_workbench.proofs.intervals._sign import Box

x1, x2 = sp.symbols("x1 x2", real=True)


def test_no_deadline_and_no_box_limit_never_expire():
    budget = Budget()
    budget.spend(10**9)
    assert budget.deadline is None and budget.remaining() is None
    assert budget.boxes_left() is None and not budget.expired()
    assert budget.share(0.5).deadline is None and budget.child().deadline is None


def test_a_deadline_is_absolute_and_remaining_never_negative():
    before = time.perf_counter()
    budget = Budget(5.0)
    after = time.perf_counter()
    assert before + 5.0 <= budget.deadline <= after + 5.0
    assert 0 < budget.remaining() <= 5.0 and not budget.expired()
    late = Budget(-1.0)
    assert late.remaining() == 0.0 and late.expired() and late.out_of_time()


def test_a_child_never_outlives_its_parent():
    parent = Budget(1.0)
    assert parent.child(100.0).deadline == parent.deadline
    assert parent.child().deadline == parent.deadline
    assert parent.child(0.5).deadline < parent.deadline
    assert Budget().child(2.0).deadline is not None
    # the floor of a share stops at the parent's deadline too
    assert parent.share(0.0, floor=50.0).deadline == parent.deadline


def test_a_share_is_a_fraction_of_what_is_left_with_a_floor():
    parent = Budget(10.0)
    half = parent.share(0.5)
    assert 4.9 < half.remaining() <= 5.0
    floored = parent.share(0.0, floor=MIN_SECONDS)
    assert 0 < floored.remaining() <= MIN_SECONDS
    with pytest.raises(ValueError):
        parent.share(1.5)


@given(st.lists(st.tuples(st.booleans(), st.floats(0, 1), st.floats(0, 20)), max_size=8),
       st.one_of(st.none(), st.floats(0.001, 10)))
def test_deadlines_only_shrink_down_a_chain(steps, seconds):
    budget = Budget(seconds)
    for is_share, fraction, length in steps:
        child = budget.share(fraction, floor=length / 10) if is_share else budget.child(length)
        if budget.deadline is not None:
            assert child.deadline is not None and child.deadline <= budget.deadline
        budget = child


def test_boxes_are_charged_up_the_chain_and_a_spent_pool_expires_its_children():
    top = Budget(max_boxes=10)
    mid = top.child()                   # draws on the parent's pool
    own = mid.child(max_boxes=100)      # its own limit, and still the parent's
    own.spend(4)
    assert (own.boxes, mid.boxes, top.boxes) == (4, 4, 4)
    assert own.boxes_left() == 6 and mid.boxes_left() == 6
    mid.spend(6)
    assert top.expired() and mid.expired() and own.expired()
    assert own.boxes_left() == 0
    side = Budget().child(max_boxes=3)
    side.spend(2)
    assert not side.expired() and side.boxes_left() == 1


def _two_inputs():
    A = sp.Matrix([[0, 0], [1, 0]])
    B = sp.Matrix([[sp.cos(x1), sp.sin(x1)], [0, 0]])
    return A, B, [(-3, 3), (-1, 1)]


def test_an_expired_budget_leaves_the_cover_undecided():
    A, B, domain = _two_inputs()
    problem = KalmanMinors(A, B, (x1, x2), domain)
    minors = [problem.minor(c) for c in [(0, 2), (1, 3)]]
    total = Box((-3.0, -1.0), (3.0, 1.0))
    for budget in (Budget(0.0), Budget(max_boxes=0)):
        done = cover(problem, minors, set(), lambda f: False, budget, total, Box.volume,
                     None, 4)
        assert done.fraction == 0.0 and done.leaves == (total,) and budget.boxes == 0
    few = Budget(max_boxes=3)
    done = cover(problem, minors, set(), lambda f: False, few, total, Box.volume, None, 4)
    assert few.boxes == 3 and done.leaves and done.fraction < 1.0


def test_an_expired_budget_makes_the_rank_certificate_unknown_not_proved():
    A, B, domain = _two_inputs()
    assert certify_controllable(A, B, (x1, x2), domain).status == "proved"
    for budget in (Budget(0.0), Budget(max_boxes=5)):
        cert = certify_controllable(A, B, (x1, x2), domain, budget=budget)
        assert cert.status == "unknown" and cert.certified_fraction < 1.0


def test_the_certificate_counts_its_own_boxes_and_charges_the_caller():
    A, B, domain = _two_inputs()
    caller = Budget(max_boxes=50_000)
    caller.spend(100)
    cert = certify_controllable(A, B, (x1, x2), domain, budget=caller)
    assert cert.status == "proved" and cert.boxes > 0
    assert caller.boxes == 100 + cert.boxes
