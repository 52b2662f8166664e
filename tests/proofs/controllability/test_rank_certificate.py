"""The rank certificate (vehicle_workbench.proofs.controllability._rank_certificate) and its
steps, on small pairs whose Kalman determinant is known in closed form.

Oracles: ``det K`` computed by hand (``x1``, ``x1 - 1/3``, ``cos(x1)^2`` ...), sympy's
exact rank of ``K`` at the counterexample state, and the budget's deadlines.
"""
from __future__ import annotations

import sympy as sp

from vehicle_workbench.proofs.controllability import _rank_certificate as rc
from vehicle_workbench.proofs.controllability._kalman_minors import KalmanMinors
from vehicle_workbench.proofs.controllability._rank_certificate import certify_controllable
from vehicle_workbench.proofs.infra.budget import RANK_BRANCH_AND_BOUND, Budget

x1, x2 = sp.symbols("x1 x2", real=True)
BOX = [(-1, 1), (-1, 1)]
#: det [B, AB] = x1 (and x1 - 1/3 for A_THIRD): zero on a line through the box
A_X1 = sp.Matrix([[0, 0], [x1, 0]])
A_THIRD = sp.Matrix([[0, 0], [x1 - sp.Rational(1, 3), 0]])
B_E1 = sp.Matrix([[1], [0]])
#: two inputs: the minors cos^2, sin^2, sin cos each vanish somewhere on [-3, 3]
A_TWO = sp.Matrix([[0, 0], [1, 0]])
B_TWO = sp.Matrix([[sp.cos(x1), sp.sin(x1)], [0, 0]])
BOX_TWO = [(-3, 3), (-1, 1)]


def kalman(A, B):
    return B.row_join(A * B)


def replay_rank(A, B, point):
    at = {x1: sp.Rational(point["x1"]), x2: sp.Rational(point["x2"])}
    return kalman(A, B).subs(at).rank()


def _run(A, B, domain, budget=None):
    budget = Budget(max_boxes=20_000) if budget is None else budget
    own = budget.child()
    return rc._Run(KalmanMinors(A, B, (x1, x2), domain), own,
                   own.share(RANK_BRANCH_AND_BOUND), 0.0)


def test_det_k_equal_to_x1_is_refuted_at_its_certified_zero():
    cert = certify_controllable(A_X1, B_E1, (x1, x2), BOX)
    assert cert.status == "refuted" and cert.counterexample.certified
    assert abs(cert.counterexample.point["x1"]) < 1e-12
    assert replay_rank(A_X1, B_E1, cert.counterexample.point) == 1
    assert [str(f) for f in cert.minors[0].numerator_factors] == ["x1"]


def test_a_sign_change_is_bisected_to_the_zero_and_the_rank_drops_there():
    cert = certify_controllable(A_THIRD, B_E1, (x1, x2), BOX)
    cex = cert.counterexample
    assert cert.status == "refuted" and cex.certified and "intermediate value" in cex.how
    assert abs(sp.Rational(cex.exact["x1"]) - sp.Rational(1, 3)) < sp.Rational(1, 10**45)
    assert cex.gap < 1e-40


def test_det_k_equal_to_x1_is_proved_where_x1_keeps_its_sign():
    cert = certify_controllable(A_X1, B_E1, (x1, x2), [(0.5, 1), (-1, 1)])
    assert cert.status == "proved" and cert.certified_fraction == 1.0


def test_a_constant_pair_is_decided_exactly():
    proved = certify_controllable(sp.Matrix([[0, 1], [0, 0]]), sp.Matrix([[0], [1]]),
                                  (x1, x2), BOX)
    assert proved.status == "proved" and "exact rank 2" in proved.reason
    lost = certify_controllable(sp.Matrix([[1, 0], [0, 2]]), sp.Matrix([[1], [0]]),
                                (x1, x2), BOX)
    assert lost.status == "refuted" and lost.counterexample.certified
    assert "exact rank 1" in lost.reason and lost.boxes == 0


def test_two_inputs_need_a_cover_by_pieces():
    cert = certify_controllable(A_TWO, B_TWO, (x1, x2), BOX_TWO)
    assert cert.status == "proved" and "covered by pieces" in cert.reason
    assert len(cert.minors) >= 2
    # on [-1, 1] cos x1 > 0: one minor, cos^2, suffices
    one = certify_controllable(A_TWO, B_TWO, (x1, x2), [(-1, 1), (-1, 1)])
    assert one.status == "proved" and len(one.minors) == 1


def test_candidate_subsets_take_the_shortest_full_rank_prefix():
    problem = KalmanMinors(A_X1, B_E1, (x1, x2), BOX)
    assert rc._candidate_subsets(problem, problem.sample_points(16)) == (2, [(0, 1)])
    problem = KalmanMinors(A_TWO, B_TWO, (x1, x2), BOX_TWO)
    prefix, subsets = rc._candidate_subsets(problem, problem.sample_points(16))
    assert prefix == 4 and len(subsets) == 6  # B alone has rank 1: [B, AB], all 2 of 4
    square = KalmanMinors(A_TWO, sp.eye(2), (x1, x2), BOX)
    assert rc._candidate_subsets(square, square.sample_points(16)) == (2, [(0, 1)])


def test_factor_signs_prove_refute_and_skip_constants():
    run = _run(A_X1, B_E1, BOX)
    problem = run.problem
    signs = rc._FactorSigns(problem, problem.sample_points(16), run.search, run.total)
    assert signs.nonzero(x1**2 + 1)
    assert not signs.nonzero(x1)                  # changes sign between two samples
    assert signs.certificate(x1) is None          # ... so no certificate is tried
    assert signs.nonzero(sp.pi) and not signs.nonzero(sp.Integer(0))
    cert = signs.certificate(x1, zeros=True)
    assert cert.sign is None and cert.zeros and abs(cert.zeros[0].point["x1"]) < 1e-12
    assert signs.certificate(x1, zeros=True) is cert   # memoised
    assert run.budget.boxes == run.search.boxes > 0   # the boxes were charged


def test_a_factor_certificate_never_runs_past_the_branch_and_bound(monkeypatch):
    seen = []
    real = rc.certify_sign

    def spy(*args, **kwargs):
        seen.append(kwargs["time_limit"])
        return real(*args, **kwargs)
    monkeypatch.setattr(rc, "certify_sign", spy)
    run = _run(A_X1, B_E1, BOX, Budget(30.0, max_boxes=20_000))
    signs = rc._FactorSigns(run.problem, run.problem.sample_points(16), run.search, run.total)
    signs.certificate(x1**2 + 1)
    assert 0 < seen[0] <= run.search.remaining() + 1e-3
    assert run.search.deadline < run.budget.deadline


def test_the_refutation_search_gets_the_whole_deadline(monkeypatch):
    deadlines = []

    def no_mode(problem, starts, *, deadline=None, **kwargs):
        deadlines.append(deadline)
        return None
    monkeypatch.setattr(rc, "find_uncontrollable_mode", no_mode)
    budget = Budget(60.0, max_boxes=3)
    cert = certify_controllable(A_TWO, B_TWO, (x1, x2), BOX_TWO, budget=budget)
    assert cert.status == "unknown" and deadlines == [budget.deadline]


def test_scalar_conditions_stop_at_the_first_minor_proved_everywhere():
    run = _run(A_TWO, B_TWO, [(-1, 1), (-1, 1)])
    problem = run.problem
    signs = rc._FactorSigns(problem, problem.sample_points(16), run.search, run.total)
    _, subsets = rc._candidate_subsets(problem, problem.sample_points(16))
    minors, proved = rc._scalar_conditions(problem, subsets, signs, run.search, 16)
    assert proved is minors[-1] and str(proved.numerator_factors[0]) == "cos(x1)"
    none, proved = rc._scalar_conditions(problem, subsets, signs, Budget(0.0), 16)
    assert none == [] and proved is None
