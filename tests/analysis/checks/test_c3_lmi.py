"""C3.lmi.common_lyapunov: the frozen SDRE loops and the replayed witness."""
from __future__ import annotations

import numpy as np
import pytest

from vehicle_workbench.analysis.checks.c3_lmi import (
    common_lyapunov_claim,
    common_lyapunov_detail,
    common_lyapunov_facts,
    common_lyapunov_status,
    envelope_sample,
    frozen_loops,
)
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.analysis.lmi._certificates import convex_combination_witness
from vehicle_workbench.proofs.braking.parameters import ENVELOPE
from vehicle_workbench.proofs.controllability._hurwitz import is_hurwitz
from vehicle_workbench.proofs.options import default_interpretation


def test_sample_is_deterministic_and_inside_the_envelope():
    xs = envelope_sample()
    assert np.array_equal(xs, envelope_sample())
    lo, hi = ENVELOPE["V_x"]
    assert xs[:, 0].min() >= lo and xs[:, 0].max() <= hi
    assert np.abs(xs[:, 3]).max() <= ENVELOPE["delta"][1]


def test_every_frozen_loop_is_hurwitz_yet_no_common_p():
    loops, failures = frozen_loops("lambda_v", "chord", "cancel")
    assert not failures and len(loops) == len(envelope_sample())
    assert max(np.linalg.eigvals(A).real.max() for A in loops) < 0
    found = common_lyapunov_claim(CheckContext(default_interpretation()))
    assert found.status == "gap" and found.value["feasible"] is False
    # replay the witness: an unstable convex combination of two Hurwitz loops
    worst, i, j, theta = convex_combination_witness(loops)
    combo = theta * loops[i] + (1 - theta) * loops[j]
    assert np.linalg.eigvals(combo).real.max() == pytest.approx(worst)
    # exact: both loops Hurwitz, their combination not (Routh-Hurwitz on rationals)
    assert is_hurwitz(loops[i]) and is_hurwitz(loops[j]) and not is_hurwitz(combo)
    assert found.value["witness_proved_exactly"] is True
    assert isinstance(found.value["trajectory_feasible"], bool)
    assert "SDRE0 run (100 frozen loops" in found.detail


def test_routh_hurwitz_agrees_with_eigenvalues():
    rng = np.random.default_rng(3)
    outcomes = set()
    for _ in range(30):
        M = rng.normal(size=(4, 4)) - rng.uniform(0, 3) * np.eye(4)
        stable = bool(np.linalg.eigvals(M).real.max() < 0)
        assert is_hurwitz(M) == stable
        outcomes.add(stable)
    assert outcomes == {True, False}  # both cases were exercised


def test_common_lyapunov_facts_hold_the_witness_and_the_margin_at_the_target():
    facts = common_lyapunov_facts(default_interpretation())
    assert facts.samples == len(envelope_sample()) and not facts.care_failures
    assert not facts.feasible and facts.lmi.status == "infeasible"
    w = facts.witness
    assert w is not None and w.max_real_eig > 0 and w.proved_exactly
    assert facts.v_c == pytest.approx(13.7249713224, abs=1e-9)
    assert facts.margin_at_target == pytest.approx(0.0, abs=1e-6)
    assert common_lyapunov_status(facts) == "gap"
    text = common_lyapunov_detail(facts)
    assert f"real part {w.max_real_eig:.3g} > 0" in text
    assert "at V_c = 13.725 m/s" in text and "(the uncontrollable V_x mode at s = 0)" in text
