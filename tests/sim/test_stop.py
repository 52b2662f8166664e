"""The stop record shared by both closed loops."""
from __future__ import annotations

import numpy as np
import pytest

from vehicle_workbench.sim.stop import NORMAL_ENDS, Stop


def test_only_the_normal_ends_are_ok():
    assert NORMAL_ENDS == {"horizon", "v_stop"}
    for kind in ("non_finite", "integrator", "riccati", "blown_up", "V_to_zero",
                 "singular_G_H", "no_healthy"):
        assert not Stop(kind, 1.0, (0.0,), "").ok
    assert all(Stop(kind, 1.0, (0.0,), "").ok for kind in NORMAL_ENDS)


def test_of_stores_plain_floats_and_describe_names_the_state():
    stop = Stop.of("horizon", np.float64(3.0), np.array([[1.5, np.nan]]), "done", ["a", "b"])
    assert stop.t == 3.0 and type(stop.t) is float
    assert stop.state[0] == 1.5 and np.isnan(stop.state[1])
    assert all(type(v) is float for v in stop.state) and stop.names == ("a", "b")
    assert stop.describe() == "horizon at t = 3.0000 s (done); state [a=1.5, b=nan]"
    assert Stop.of("horizon", 3, [1.5], "done").describe().endswith("state [1.5]")


def test_names_must_match_the_state():
    with pytest.raises(ValueError):
        Stop("horizon", 0.0, (1.0, 2.0), "", ("a",))
