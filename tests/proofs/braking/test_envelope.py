"""The slope zeros, the envelope certificate, its counterexamples (replayed), and the
chapter-3 ledger rows."""
from __future__ import annotations

import control
import numpy as np
import pytest
import sympy as sp

from vehicle_workbench.analysis.checks import c3_proofs
from vehicle_workbench.analysis.ledger import CheckContext
from vehicle_workbench.proofs.braking.chord_slope import (
    enclose_root,
    slip_symbol,
    slope_function,
    zero_set,
)
from vehicle_workbench.proofs.braking.envelope import (
    envelope_certificate,
    replay_counterexample,
    speed_profile,
    union_fraction,
)
from vehicle_workbench.proofs.braking.friction import v_critical
from vehicle_workbench.proofs.braking.model import braking_model
from vehicle_workbench.proofs.braking.parameters import braking_parameters, braking_symbols
from vehicle_workbench.proofs.intervals._enclosure import high_precision_value
from vehicle_workbench.proofs.intervals._sign import certify_sign
from vehicle_workbench.proofs.options import default_interpretation
from vehicle_workbench.sim.braking.functions import braking_functions

LAM_STAR = braking_parameters()[braking_symbols()["lambda_star"]]


@pytest.fixture(scope="module")
def chord():
    return envelope_certificate("lambda_v", "chord")


@pytest.mark.parametrize("friction", ["lambda_v", "v"])
def test_one_zero_per_speed_and_the_roots_are_replayed(friction):
    z = zero_set(friction, "chord")
    assert z.has_zeros and z.decreasing and z.one_root_per_speed
    assert z.v_independent == (friction == "v")
    expr = slope_function(friction, "chord")
    Vx = braking_model().states[0]
    for root in z.roots:
        assert root.isolated and root.hi - root.lo < 1e-14
        assert z.lambda_hull[0] <= root.lo <= root.hi <= z.lambda_hull[1]
        # replay: the slope changes sign across the enclosure, at 50 digits
        at = {Vx: root.speed_expr}
        below = high_precision_value(expr.xreplace(at), {slip_symbol(): sp.Rational(root.lo)})
        above = high_precision_value(expr.xreplace(at), {slip_symbol(): sp.Rational(root.hi)})
        assert below > 0 > above
        centre = high_precision_value(expr.xreplace(at), {slip_symbol(): root.value})
        assert abs(float(centre.mid())) < 1e-45


def test_the_zero_reaches_lambda_star_at_v_critical():
    vc = v_critical().xreplace(braking_parameters())
    root = enclose_root("lambda_v", vc)
    assert root.lo <= LAM_STAR <= root.hi
    Vx = braking_model().states[0]
    exact = slope_function("lambda_v").xreplace({slip_symbol(): LAM_STAR, Vx: vc})
    assert sp.simplify(exact) == 0
    assert enclose_root("v", vc).mid > 0.19  # no such crossing under option v


def test_secant_slope_has_no_zero():
    for friction in ("lambda_v", "v"):
        z = zero_set(friction, "secant")
        assert z.certificate.sign == 1 and not z.has_zeros and z.roots == ()


def test_union_fraction_on_a_known_profile():
    profile = ((0.0, 1.0, 1.0), (1.0, 3.0, 0.5))
    seed = [frozenset({0, 1, 2})]
    pairs = [frozenset(s) for s in ({1, 2}, {0, 2}, {0, 1})]
    assert union_fraction(profile, seed) == pytest.approx((1 + 2 * 0.125) / 3)
    assert union_fraction(profile, pairs) == pytest.approx((1 + 2 * 0.5) / 3)
    assert union_fraction(profile, []) == 0.0


def test_speed_profile_measures_the_proved_share():
    lam, v = sp.symbols("lam v", real=True)
    cert = certify_sign(lam - sp.Rational(1, 4), (lam, v), [(0, 1), (0, 2)], max_boxes=500)
    profile = speed_profile(cert)
    assert profile[0][0] == 0 and profile[-1][1] == 2
    assert all(0 <= p <= 1 for _, _, p in profile) and max(p for *_, p in profile) > 0.9
    share = sum((hi - lo) * p for lo, hi, p in profile) / 2
    assert share == pytest.approx(cert.certified_fraction, rel=1e-12)


def test_chord_certificate(chord):
    assert 0.999 < chord.fraction_seed < chord.fraction < 1
    assert chord.requirements["delta_S"] == {0, 1, 2}
    assert chord.requirements["T_f"] == {1, 2}
    assert chord.delta0_speed_factor.certificate.sign == 1
    assert chord.bias_first_row.certificate.sign == -1
    assert chord.slope_range[0] < 0 < chord.slope_range[1]
    assert {c.family for c in chord.counterexamples} == {
        "E1=E2=0", "E1=E3=0", "E2=E3=0", "E1=E2=E3=0"}


def _scaled_ctrb_sv(A, B):
    C = control.ctrb(A, B)
    m = B.shape[1]
    C = np.hstack([C[:, k:k + m] / np.linalg.norm(C[:, k:k + m])
                   for k in range(0, C.shape[1], m)])
    s = np.linalg.svd(C, compute_uv=False)
    return s[-1] / s[0], s[-2] / s[0]


def test_counterexamples_are_replayed(chord):
    fn = braking_functions("lambda_v", "chord")
    fz = [float(braking_parameters()[braking_symbols()[f"F_z{w}"]]) for w in ("f", "rr", "rl")]
    for c in chord.counterexamples:
        # 50 digits: the PBH witness annihilates [A1 - sI, G1] at the state
        assert replay_counterexample("lambda_v", "chord", c.family, c.state) < 1e-45
        assert replay_counterexample("lambda_v", "chord", c.family, c.state,
                                     bias="augment") < 1e-45
        x = np.array([float(v) for v in c.state.values()])
        assert 0.5 <= x[0] <= 35 and abs(x[3]) <= 0.2
        assert all(0 <= LAM_STAR + e <= 1 for e in x[4:])
        zero = [k for k in range(3) if f"E{k + 1}" in c.family]
        assert all(abs(fn.slopes(x)[k] / fz[k]) < 1e-13 for k in zero)
        # float replay: the column-scaled Kalman matrix loses exactly one rank
        smallest, second = _scaled_ctrb_sv(*fn.pair(x))
        assert smallest < 1e-13 and second > 1e-3
        # the uncontrollable eigenvalue is an eigenvalue of A1
        eig = np.linalg.eigvals(fn.A1(x))
        assert np.min(np.abs(eig - c.eigenvalue)) < 1e-6 * max(1, abs(c.eigenvalue))
        assert c.stabilizable == (c.eigenvalue < 0)


def test_secant_is_certified_everywhere():
    cert = envelope_certificate("lambda_v", "secant")
    assert cert.fraction == cert.fraction_seed == 1.0 and cert.counterexamples == ()
    assert cert.slope_range[0] > 0


def _finding(name, **opts):
    interp = default_interpretation()
    for k, v in opts.items():
        interp = interp.with_setting(f"braking.{k}={v}")
    return getattr(c3_proofs, name)(CheckContext(interp))


def test_ledger_rows_follow_the_computation(chord):
    assert _finding("identity").value == "0"
    assert _finding("zero_block").status == "reproduced"
    assert _finding("m21").status == "reproduced"
    assert _finding("det_m12").status == "reproduced"
    delta0 = _finding("det_delta0")
    assert delta0.status == "differs" and "E2*E3" in delta0.value
    e_nz = _finding("e_nonzero")
    assert e_nz.status == "gap"
    assert e_nz.value["lambda_zero"] == pytest.approx(enclose_root("lambda_v", 30).mid)
    ctrl = _finding("controllable")
    assert ctrl.status == "gap" and ctrl.value["counterexamples"] == len(chord.counterexamples)
    assert ctrl.value["fraction_certified"] == chord.fraction
    stab = _finding("stabilizable")
    assert stab.status == "gap" and "eigenvalue 0" in stab.value and "gamma=0" in stab.value


def test_ledger_rows_under_the_secant_option():
    assert _finding("e_nonzero", sdc_force="secant").value == {"lambda_zero": None}
    assert _finding("e_nonzero", sdc_force="secant").status == "reproduced"
    ctrl = _finding("controllable", sdc_force="secant")
    assert ctrl.status == "reproduced" and ctrl.value["fraction_certified"] == 1.0
    stab = _finding("stabilizable", sdc_force="secant", bias="augment")
    assert stab.status == "reproduced" and stab.value == "0"
    v = _finding("e_nonzero", friction_velocity="v")
    assert v.status == "gap" and v.value["lambda_zero"] == pytest.approx(
        v.value["lambda_zero_at_v_max"], abs=1e-15)


def test_envelope_figure_is_written(tmp_path, chord):
    found = c3_proofs.controllable(CheckContext(default_interpretation(), tmp_path))
    path, caption = found.figures[0]
    assert caption and (tmp_path / path).stat().st_size > 10_000
