"""The batched chapter-4 loop against the single-run simulator (held controller)."""
import numpy as np
import pytest

from vehicle_workbench.sim.yaw.batch import simulate_batch
from vehicle_workbench.sim.yaw.closed_loop import initial_state, simulate
from vehicle_workbench.sim.yaw.config import YawConfig
from vehicle_workbench.sim.yaw.faults import Fault
from vehicle_workbench.sim.yaw.scenarios import SCENARIOS, YawScenario

T_END = 3.0
CONFIG = YawConfig(controller="held", t_end=T_END)
FAST = tuple(v * 1.1 if i in (0, 3, 4, 5, 6, 8, 9, 10, 11) else v
             for i, v in enumerate(initial_state()))
CASES = (
    SCENARIOS["one_fault"],                                    # an outage on a tick
    YawScenario("split", (Fault(2, 1.2345, 0.3), Fault(3, 2.0005, 1.1)), steering_gain=1.3),
    YawScenario("same_hold", (Fault(1, 1.70004, 0.5), Fault(4, 1.70071, 0.0)), z0=FAST),
    YawScenario("fault_free"),
    YawScenario("road", (Fault(4, 2.5),), road_adhesion=1.1),   # the plant on a road of its own
)


@pytest.fixture(scope="module")
def runs():
    batch = simulate_batch(CASES, CONFIG, substeps=2)
    singles = [simulate(sc, CONFIG) for sc in CASES]
    return batch, singles


def _on_grid(run, grid):
    rows = [np.flatnonzero(np.abs(run.t - g) <= 1e-9)[-1] for g in grid]
    return run.z[rows], run.wheels("T_cmd")[rows]


def test_the_batch_matches_the_single_runs_on_the_requirements_signals(runs):
    batch, singles = runs
    for b, run in enumerate(singles):
        z, _ = _on_grid(run, batch.t)
        zb = batch.z[b]
        assert run.stop.kind == batch.stops[b].kind == "horizon"
        # beta, gamma, gamma_d: what the requirements read (1e-3 asked; measured ~3e-5)
        for col in (1, 2, 7):
            assert np.abs(z[:, col] - zb[:, col]).max() < 1e-4
        # robustness of a bound on |beta| and of the tracking error: within 1e-4
        assert abs(np.abs(z[:, 1]).max() - np.abs(zb[:, 1]).max()) < 1e-4
        e, eb = z[:, 2] - z[:, 7], zb[:, 2] - zb[:, 7]
        assert abs(np.abs(e[200:]).max() - np.abs(eb[200:]).max()) < 1e-4
        assert sorted(run.alarms) == sorted(batch.alarms[b])
        for w, t in run.alarms.items():
            assert abs(t - batch.alarms[b][w]) < 1e-3   # located within the 1 ms hold


def test_a_run_does_not_depend_on_the_batch_it_is_in():
    config = CONFIG.with_(t_end=2.2)     # past every onset of CASES
    batch = simulate_batch(CASES, config, substeps=2)
    for idx in ([1], [3, 2, 0]):
        part = simulate_batch([CASES[i] for i in idx], config, substeps=2)
        for j, i in enumerate(idx):
            assert np.array_equal(part.z[j], batch.z[i])
            assert np.array_equal(part.T_cmd[j], batch.T_cmd[i])


def test_a_stopped_run_is_frozen_and_says_why():
    # kappa = 10 on two wheels: the loop cannot hold the lane change; whatever stops it,
    # the run records where, and its samples after the stop repeat the last state
    sc = YawScenario("wild", (Fault(1, 1.0, 10.0), Fault(2, 1.0, 10.0)), steering_gain=4.0)
    out = simulate_batch([sc, SCENARIOS["one_fault"]], CONFIG, substeps=2)
    stop = out.stops[0]
    if stop.kind != "horizon":
        k = int(np.searchsorted(out.t, stop.t))
        assert np.all(out.z[0, k + 1:] == out.z[0, -1])
    assert out.stops[1].kind == "horizon"


def test_only_the_held_controller_is_batched():
    from vehicle_workbench.proofs.infra.errors import InvalidArgument

    with pytest.raises(InvalidArgument, match="held controller"):
        simulate_batch(CASES, YawConfig(controller="continuous", t_end=1.0))
