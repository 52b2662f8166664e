"""C3.reaching: the proof, the premises and the sampled margins as facts."""
from __future__ import annotations

from vehicle_workbench.analysis.checks import c3_reaching
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.sim.braking.closed_loop import BrakingConfig


def test_reaching_facts_prove_and_sample_the_condition():
    facts = c3_reaching.reaching_facts(BrakingConfig.from_interpretation(default_interpretation()))
    assert facts.proof.proved and facts.premises.holds
    assert facts.sampled.n == c3_reaching.SAMPLES and facts.sampled.skipped == 0
    assert facts.sampled.worst >= 0 and facts.holds_sampled
    # without its reaching term the gain fails at the aligned third of the draws
    assert facts.lowered.negative == 50 and facts.lowered.worst < 0
    assert c3_reaching.reaching_status(facts) == "reproduced"
    text = c3_reaching.reaching_detail(facts)
    assert f"worst margin {facts.sampled.worst:.4g}" in text
    assert "50 of 150 margins negative" in text
    assert "150 envelope states" in c3_reaching.reaching_method(facts)
