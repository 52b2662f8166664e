"""The stabilizability-margin map of the braking pair: the E = 0 curve and the critical
speed show up in it, and the map is LMI-certified where it is sampled."""
from __future__ import annotations

import numpy as np
import pytest

from vehicle_workbench.analysis.braking.margin_map import DEFAULT_SLIPS, margin_map, scaled_pair
from vehicle_workbench.analysis.lmi._certificates import certify_margin, stabilizability_margin
from vehicle_workbench.proofs.braking.chord_slope import enclose_root
from vehicle_workbench.proofs.braking.oversteer import critical_speed
from vehicle_workbench.sim.braking.functions import braking_functions

FRICTION = "lambda_v"


def _root(speed: float) -> float:
    r = enclose_root(FRICTION, speed)
    return (r.lo + r.hi) / 2


@pytest.mark.parametrize("speed", [2.0, 13.72497, 20.0])
def test_margin_is_zero_on_the_e0_curve_and_positive_beside_it(speed):
    fn = braking_functions(FRICTION, "chord")
    lam0 = _root(speed)
    A, B = scaled_pair(fn, speed, lam0)
    # all three chord slopes vanish: V_x is an uncontrollable mode at s = 0
    assert np.abs(fn.slopes([speed, 0, 0, 0, lam0 - 0.15, lam0 - 0.15, lam0 - 0.15])
                  ).max() < 1e-6
    on = stabilizability_margin(A, B)
    assert on.status == "feasible" and abs(on.alpha) < 1e-6
    assert certify_margin(A, B, 1e-3).status != "feasible"
    for step in (2.5e-3, -2.5e-3):  # one grid step of the notebook's map away
        assert stabilizability_margin(*scaled_pair(fn, speed, lam0 + step)).alpha > 0.01


def test_map_valley_tracks_the_e0_curve_without_being_told():
    speeds = [2.0, 8.0, 14.0, 20.0, 26.0, 32.0]
    m = margin_map(FRICTION, "chord", speeds=speeds, certify_every=0)
    step = DEFAULT_SLIPS[1] - DEFAULT_SLIPS[0]
    for v, found in zip(speeds, m.valley()):
        # the grid minimum of every column is a grid neighbour of lambda0(V), also past
        # the critical speed where the whole column is negative
        assert abs(found - _root(v)) <= step + 1e-12, (v, found, _root(v))


def test_map_drops_below_zero_past_the_critical_speed():
    v_crit = float(critical_speed().value)
    assert v_crit == pytest.approx(26.0537, abs=1e-4) and critical_speed().oversteer
    fn = braking_functions(FRICTION, "chord")
    x = [v_crit, 0, 0, 0, 0, 0, 0]
    lateral = fn.A1(x)[1:3, 1:3]
    assert abs(np.linalg.det(lateral)) < 1e-9 * np.abs(lateral).max() ** 2
    m = margin_map(FRICTION, "chord", speeds=[v_crit - 1, v_crit + 1], slips=[0.05, 0.3],
                   certify_every=0)
    assert (m.alpha[:, 0] > 0).all() and (m.alpha[:, 1] < 0).all()


def test_map_is_certified_by_the_lmi_where_sampled():
    # the rows past V = 21 are where a warm-started solver once returned bad answers
    m = margin_map(FRICTION, "chord", speeds=[21.0, 25.0, 29.0], slips=DEFAULT_SLIPS[::4],
                   certify_every=1, slack=0.01)
    assert m.attempted.all()
    assert m.certified_fraction() >= 0.95
    ok = ~np.isnan(m.certified)
    gap = (m.alpha[ok] - m.certified[ok]) / np.abs(m.alpha[ok])
    assert (gap >= -1e-9).all() and (gap <= 0.01 + 1e-6).all()
