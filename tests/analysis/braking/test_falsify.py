"""``workbench falsify`` on the chapter-3 loop: the committed counterexample replays."""
import subprocess
import sys
from pathlib import Path

import pytest

from vehicle_workbench.analysis import cli
from vehicle_workbench.analysis.braking.falsify_loop import BrakingLoop

DATA = Path(__file__).parent / "data"


def test_the_committed_slip_counterexample_replays_with_radau_and_is_violated():
    proc = subprocess.run([sys.executable, "-m", "vehicle_workbench.analysis.cli", "falsify",
                           "--replay", str(DATA / "slip_counterexample.toml")],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 1, proc.stderr
    assert "slip_tracking: VIOLATED, robustness -0.01" in proc.stdout
    assert "Radau" in proc.stdout


def test_the_nominal_road_tracks_the_slips():
    loop = BrakingLoop(t_end=3.0)
    point = loop.point({"road_adhesion": 1.0, "initial_speed": 30.0})
    sig, stops = loop.traces([point])
    assert stops == ["v_stop"]
    from vehicle_workbench.analysis.falsify.stl import parse_requirement

    req = parse_requirement("s", "always[0.5,3] ((V_x >= 5) implies ((abs(e5) <= 0.05) and "
                                 "(abs(e6) <= 0.05) and (abs(e7) <= 0.05)))",
                            signals=loop.signals, period=loop.period, horizon=loop.horizon)
    assert req.robustness(sig)[0] > 0.03


@pytest.mark.parametrize("text, message", [
    ("[space]\nmu = [0.5, 1]\n", "space: unknown keys ['mu']"),
    ("[space]\nroad_adhesion = [1.0, 0.5]\n", "space.road_adhesion"),
    ("[space]\ninitial_speed = [0, 30]\n", "space.initial_speed"),
    ("[space]\ndelta_G_scale = [0, 3]\n", "space.delta_G_scale"),
    ("[space]\ndisturbance_scale = [-1, 1]\n", "space.disturbance_scale"),
])
def test_a_bad_braking_space_is_exit_2(tmp_path, capsys, text, message):
    path = tmp_path / "r.toml"
    path.write_text("system = 'braking'\n[requirement]\nformula = 'always[0,1] (V_x >= 0)'\n"
                    + text)
    assert cli.main(["falsify", str(path), "--no-figures"]) == 2
    assert message in capsys.readouterr().err


def test_the_uncertainty_axes_at_zero_are_the_nominal_plant_bit_for_bit():
    """ΔG and d scaled to 0: the uncertain case's run is the nominal one's, exactly."""
    from vehicle_workbench.sim.braking.closed_loop import simulate

    loop = BrakingLoop(t_end=0.3, case="SDRE1")
    point = loop.point({"delta_G_scale": 0.0, "disturbance_scale": 0.0})
    config = loop.config(point)
    assert (config.delta_G_scale, config.disturbance_scale) == (0.0, 0.0)
    uncertain, nominal = simulate("SDRE1", config), simulate("SDRE0", config)
    assert uncertain.x.tobytes() == nominal.x.tobytes()
    seed = simulate("SDRE1", loop.config(loop.point({})))
    assert seed.x.tobytes() != nominal.x.tobytes()


def test_a_larger_uncertainty_is_a_larger_slip_error():
    """The ISMC keeps its gains: a disturbance ten times the seed's is tracked worse."""
    loop = BrakingLoop(t_end=1.0)
    points = [loop.point({"disturbance_scale": s}) for s in (1.0, 10.0)]
    sig, _ = loop.traces(points)
    worst = abs(sig["e7"][:, 200:]).max(axis=1)   # after the reaching phase
    assert worst[1] > 2 * worst[0]


def test_a_scale_outside_its_range_is_refused():
    from vehicle_workbench.proofs.infra.errors import OptionError
    from vehicle_workbench.sim.braking.config import BrakingConfig

    for field, value in (("delta_G_scale", -0.1), ("disturbance_scale", 21.0),
                         ("delta_G_scale", True)):
        with pytest.raises(OptionError, match=field):
            BrakingConfig(**{field: value})
