"""Block forcing through check-sdc on the models an adversarial run built against it
(a zero entry written as a polynomial identity, a block that needs the mean-value form),
and a recheck that does not confirm a proof: the property is left unknown with the
reason, never proved and never an internal error."""

from __future__ import annotations

import dataclasses

import sympy as sp

from vehicle_workbench.analysis.sdc import check_sdc, sdc_model
from vehicle_workbench.analysis.sdc._recheck import gate

p1, p2, p3, v1, v2, v3 = S = sp.symbols("p1 p2 p3 v1 v2 v3", real=True)
u1, u2, u3 = sp.symbols("u1 u2 u3", real=True)


def _double_integrators(k: int, B: sp.Matrix, extra_A=None):
    states = list(S[:k]) + list(S[3 : 3 + k])
    A = sp.zeros(2 * k, 2 * k)
    for i in range(k):
        A[i, k + i] = 1
    if extra_A is not None:
        for (i, j), e in extra_A.items():
            A[i, j] = e
    f = list(A * sp.Matrix(states))
    return sdc_model("blocks", states, [u1, u2, u3][: B.cols], f=f, B=B, A=A,
                     domain={s: (-1, 1) for s in states})


def _controllability(model):
    return check_sdc(model, samples=4, workers=1, time_limit=60)["controllability"]


def test_an_entry_that_is_a_polynomial_identity_reads_0_for_the_prover_and_the_recheck():
    identity = (p1 + p2 + v1 + 1) ** 6 - sp.expand((p1 + p2 + v1 + 1) ** 6)
    B = sp.Matrix([[0, 0], [0, 0], [1, p1 / 2], [p2 / 2, 1]])
    model = _double_integrators(2, B, {(2, 2): identity})
    rank = _controllability(model)
    assert rank.status == "proved" and rank.extra["path"] == "block-forcing"
    assert "replayed step by step" in rank.extra["certificate_json"]["rechecked"]


def test_a_block_whose_natural_enclosure_is_too_wide_is_rechecked_by_its_mean_value_form():
    # a = (sin x - x)/3 summed over six states: |a| <= 0.48, but its natural enclosure
    # on the box reaches 4: only a centred form shows [[1, a], [a, 1]] regular
    a = sum(sp.sin(s) - s for s in S) / 3
    B = sp.Matrix([[0, 0, 0], [0, 0, 0], [0, 0, 0], [1, a, 0], [a, 1, 0], [0, 0, 1]])
    rank = _controllability(_double_integrators(3, B))
    assert rank.status == "proved" and rank.extra["path"] == "block-forcing"


def test_a_proof_its_recheck_does_not_confirm_is_unknown_with_the_reason():
    B = sp.Matrix([[0, 0], [0, 0], [1, p1 / 2], [p2 / 2, 1]])
    model = _double_integrators(2, B)
    rank = _controllability(model)
    assert rank.status == "proved"
    other = _double_integrators(2, sp.Matrix([[0, 0], [0, 0], [1, 2 * p1], [2 * p2, 1]]))
    raw = dataclasses.replace(rank, extra={k: v for k, v in rank.extra.items()
                                           if not k.startswith("certificate_")})
    out = gate(raw, other, {})  # the steps of one pair on another: det 1 - 4 p1 p2
    assert out.status == "unknown" and out.extra["defect"].startswith("recheck failed")


def test_a_rotation_block_is_never_refuted_at_a_state_where_it_is_nonsingular():
    """B's block [[cos p1, sin p1], [sin p2, cos p2]] has det cos(p1 + p2): singular on the
    line p1 + p2 = pi/2, which no rational state meets.  Once the refutation named a
    rational state there as exact; now an exact state must make the block singular, or
    the 50-digit finding is not reported as a refutation."""
    B = sp.Matrix([[0, 0], [0, 0], [sp.cos(p1), sp.sin(p1)], [sp.sin(p2), sp.cos(p2)]])
    rank = _controllability(_double_integrators(2, B))
    assert rank.status in ("refuted", "unknown")
    if "exact_state" in rank.extra:
        state = {s: sp.sympify(v) for s, v in rank.extra["exact_state"].items()}
        assert sp.simplify(sp.cos(state["p1"] + state["p2"])) == 0


def test_hurwitz_conditions_of_a_trigonometric_part_never_raise():
    from vehicle_workbench.proofs.controllability import certify_hurwitz
    from vehicle_workbench.proofs.controllability._invariant import hurwitz_conditions

    M = sp.Matrix([[-sp.cos(p1), 0, 0], [1, -1 - p2**2, 0], [0, sp.sin(p1), -2]])
    deltas = hurwitz_conditions(M)
    assert len(deltas) == 3 and sp.simplify(deltas[0] - (sp.cos(p1) + 3 + p2**2)) == 0
    assert certify_hurwitz(M, (p1, p2), [(-1, 1), (-1, 1)]).status == "proved"
