"""Soundness of ``check_sdc`` against an exact oracle, on random small models.

Every proof of controllability, stabilizability or detectability must hold at every point
of an exact grid over the domain (and at every refuting state the checker reported), and
every refutation must fail at its reported state, by the oracle of ``oracle.py`` (exact
rational arithmetic, written apart from the checker).  The judging is :func:`run.audit`,
shared with the standalone runner ``run.py`` (many models, a JSON summary).

``SOUNDNESS_EXAMPLES`` sets the number of models (150 by default); the run is
derandomised, so the same models every time unless ``SOUNDNESS_SEED`` picks others.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import HealthCheck, Phase, event, example, given, seed, settings

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from models import SoundnessModel, models  # noqa: E402
from run import JUDGED, audit, run_checker  # noqa: E402

EXAMPLES = int(os.environ.get("SOUNDNESS_EXAMPLES", "150"))
#: ``@seed(SOUNDNESS_SEED)`` when it is set; otherwise hypothesis's derandomised seed.
SEEDED = seed(int(os.environ["SOUNDNESS_SEED"])) if "SOUNDNESS_SEED" in os.environ \
    else (lambda test: test)


def _known(name: str, A, B, Q=None) -> SoundnessModel:
    """A hand-written model on [-2, 2]^n (polynomial entries only)."""
    A, B = sp.ImmutableMatrix(A), sp.ImmutableMatrix(B)
    n, m = B.shape
    return SoundnessModel(
        name=name, states=tuple(sp.Symbol(f"x{i + 1}", real=True) for i in range(n)),
        inputs=tuple(sp.Symbol(f"u{j + 1}", real=True) for j in range(m)), A=A, B=B,
        Q=sp.ImmutableMatrix(Q if Q is not None else sp.eye(n)),
        R=sp.ImmutableMatrix(sp.eye(m)), domain=((-2, 2),) * n, trig_states=(),
        family="hand-written")


X1 = sp.Symbol("x1", real=True)
#: x1' = x1 is not reached by the input: not stabilizable anywhere.
UNREACHED_UNSTABLE = _known("unreached_unstable", [[1, 0], [X1, -1]], [[0], [1]])


@pytest.mark.slow
@SEEDED
@settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
          phases=[Phase.explicit, Phase.generate],
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                 HealthCheck.filter_too_much])
@example(UNREACHED_UNSTABLE)
@given(models())
def test_check_sdc_agrees_with_the_exact_oracle(model):
    report = run_checker(model)
    found = audit(model, report)
    for prop in JUDGED:
        status = found["statuses"].get(prop, "absent")
        event(f"{prop}: {status}")
    for item in found["confirmed_refutations"]:
        event(f"{item['property']}: refutation confirmed by the oracle")
    for item in found["unchecked_refutations"]:
        event("refutation not exactly checkable")
        event(f"{item['property']}: refutation not exactly checkable ({item['reason']})")
    if found["grid"]["judged"]:
        event("proof checked on the exact grid")
    problems = []
    for item in found["false_proofs"]:
        problems.append(f"FALSE PROOF of {item['property']}: the oracle finds it fails at "
                        f"{item['state']} (A={item['A']}, B={item['B']}); checker said: "
                        f"{item['detail']}")
    for item in found["false_refutations"]:
        problems.append(f"FALSE REFUTATION of {item['property']} at {item['state']}: "
                        f"{item['reason']} ({item.get('kind', '')}); checker said: "
                        f"{item.get('detail', '')}")
    for item in found["construction_refutations"]:
        problems.append(f"REFUTATION of {item['property']}, which holds by construction: "
                        f"{item['detail']}")
    assert not problems, f"model {model}\n" + "\n".join(problems)


def _fake_report(**statuses):
    """A stand-in report: {property: (status, counterexample)}."""
    from types import SimpleNamespace

    return SimpleNamespace(verdict="?", properties=tuple(
        SimpleNamespace(name=name, status=status, counterexample=cex,
                        exact_counterexample=None, detail="fake", extra={})
        for name, (status, cex) in statuses.items()))


def test_the_audit_catches_false_proofs_and_false_refutations():
    """The judge is not vacuous: planted wrong claims on a model with known answers."""
    found = audit(UNREACHED_UNSTABLE, _fake_report(
        controllability=("refuted", {"x1": 0.5, "x2": -1.0}),
        stabilizability=("proved", None),
        detectability=("refuted", {"x1": 0.0, "x2": 0.0}),
        identity=("refuted", {"x1": 0.0, "x2": 0.0})))
    assert [f["property"] for f in found["false_proofs"]] == ["stabilizability"]
    assert [f["property"] for f in found["false_refutations"]] == ["detectability"]
    assert [f["property"] for f in found["confirmed_refutations"]] == ["controllability"]
    assert [f["property"] for f in found["construction_refutations"]] == ["identity"]
    outside = audit(UNREACHED_UNSTABLE, _fake_report(
        controllability=("refuted", {"x1": 3.0, "x2": 0.0})))
    assert outside["false_refutations"][0]["reason"] == "outside the domain"
    right = audit(UNREACHED_UNSTABLE, _fake_report(
        controllability=("refuted", {"x1": 0.0, "x2": 0.0}),
        stabilizability=("refuted", {"x1": 0.0, "x2": 0.0}),
        detectability=("proved", None)))
    assert not right["false_proofs"] and not right["false_refutations"]
    assert right["grid"]["judged"] == 25
