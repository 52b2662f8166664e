"""Pointwise PBH at 50 digits (proofs.controllability._pbh)."""
from __future__ import annotations


def test_pbh_modes_of_a_one_state_pair():
    import mpmath

    from vehicle_workbench.proofs.controllability import uncontrollable_modes

    lost, = uncontrollable_modes(mpmath.matrix([[2]]), mpmath.matrix([[0]]))
    kept, = uncontrollable_modes(mpmath.matrix([[2]]), mpmath.matrix([[1]]))
    assert not lost.controllable and kept.controllable
