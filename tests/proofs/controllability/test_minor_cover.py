"""The covering by pieces (vehicle_workbench.proofs.controllability._minor_cover) on a
two-input pair whose minors are known: ``cos^2 x1``, ``sin^2 x1`` and ``sin x1 cos x1``.

On ``x1 in [-3, 3]`` each minor vanishes somewhere (``cos`` at ``±pi/2``, ``sin`` at 0),
but never two of ``cos^2``/``sin^2`` at once, so the box is covered by pieces.
"""
from __future__ import annotations

import math

import sympy as sp

from vehicle_workbench.proofs.controllability import _minor_cover as mc
from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors
from vehicle_workbench.proofs.infra.budget import Budget
from vehicle_workbench.proofs.intervals._sign import Box

x1, x2 = sp.symbols("x1 x2", real=True)
A = sp.Matrix([[0, 0], [1, 0]])
B = sp.Matrix([[sp.cos(x1), sp.sin(x1)], [0, 0]])
TOTAL = Box((-3.0, -1.0), (3.0, 1.0))


def _problem():
    return KalmanMinors(A, B, (x1, x2), [(-3, 3), (-1, 1)])


def _cover(problem, minors, budget, max_minors=4):
    return mc.cover(problem, minors, set(), lambda f: False, budget, TOTAL, Box.volume,
                    None, max_minors)


def test_cos_squared_and_sin_squared_cover_the_box_together():
    problem = _problem()
    cos2, sin2 = problem.minor((0, 2)), problem.minor((1, 3))
    assert cos2.numerator_factors == (sp.cos(x1),)
    assert sin2.numerator_factors == (sp.sin(x1),)
    done = _cover(problem, [cos2, sin2], Budget(max_boxes=20_000), max_minors=2)
    assert done.fraction == 1.0 and done.leaves == ()
    assert set(done.minors) == {cos2, sin2}


def test_one_minor_alone_cannot_cover_it_and_leaves_pieces_at_its_zeros():
    problem = _problem()
    cos2 = problem.minor((0, 2))
    done = _cover(problem, [cos2], Budget(max_boxes=3000), max_minors=1)
    assert done.leaves and 0.99 < done.fraction < 1.0
    for leaf in done.leaves:  # every undecided piece sits at a zero of cos x1, ±pi/2
        zero = math.copysign(math.pi / 2, leaf.lows[0])
        assert leaf.lows[0] - 1e-9 <= zero <= leaf.highs[0] + 1e-9


def test_new_minors_are_found_at_hard_pieces():
    problem = _problem()
    done = _cover(problem, [problem.minor((0, 2))], Budget(max_boxes=20_000), max_minors=4)
    assert done.fraction == 1.0 and len(done.minors) >= 2


def test_progress_is_reported_every_200_boxes():
    problem = _problem()
    seen = []
    mc.cover(problem, [problem.minor((0, 2))], set(), lambda f: False,
             Budget(max_boxes=1000), TOTAL, Box.volume,
             lambda boxes, fraction: seen.append((boxes, fraction)), 1)
    assert [b for b, _ in seen] == [200, 400, 600, 800, 1000]
    assert all(0 <= f <= 1 for _, f in seen)


def test_factor_enclosures_use_their_own_variables_and_memoise_projections():
    enc = mc.FactorEnclosure(sp.cos(x1), (x1, x2))
    assert enc.index == [0]
    lo, hi = enc.bounds(Box((0.0, -1.0), (1.0, 1.0)))
    assert lo <= math.cos(1.0) and hi >= 1.0 and enc.nonzero(Box((0.0, -1.0), (1.0, 1.0)))
    enc.bounds(Box((0.0, 0.0), (1.0, 0.5)))  # same x1 interval: the same entry
    assert len(enc._cache) == 1
    assert not enc.nonzero(Box((1.0, -1.0), (2.0, 1.0)))  # pi/2 inside
    constant = mc.FactorEnclosure(sp.Integer(3), (x1, x2))
    assert constant.nonzero(TOTAL) and constant.smear(TOTAL, 2) == [0.0, 0.0]


def test_failing_factors_score_near_misses_lower():
    near = mc.FactorEnclosure(x1 + sp.Rational(99, 100), (x1, x2))  # barely reaches 0
    mid = mc.FactorEnclosure(x1, (x1, x2))                          # 0 in the middle
    box = Box((-1.0, -1.0), (1.0, 1.0))
    s_near, f_near = mc._failing_factors([near], box)
    s_mid, f_mid = mc._failing_factors([mid], box)
    assert f_near == [near] and f_mid == [mid] and s_near < s_mid
    assert mc._failing_factors([mc.FactorEnclosure(x1 + 2, (x1, x2))], box) == (0.0, [])


def test_a_piece_is_split_along_the_state_its_failing_factors_depend_on():
    problem = KalmanMinors(A, B, (x1, x2), [(-3, 3), (-100, 100)])
    box = Box((-1.0, -100.0), (1.0, 100.0))  # x2 is much wider, but no factor uses it
    scale = mc._split_scale(problem, box, [mc.FactorEnclosure(sp.sin(x1), (x1, x2))])
    left, right = box.split(scale)
    assert left.highs[0] == 0.0 and left.highs[1] == 100.0
